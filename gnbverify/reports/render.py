"""Drawing the report's figures in worker processes while the parent writes the other files.

:class:`Renderer` takes each :class:`~.plots.FigureJob` as the report finds it and returns a
:class:`Png` for it. With more than one worker it draws the jobs in a pool of forked processes
(``concurrent.futures``, forked as the case workers are, :mod:`gnbverify.execution.backends`;
matplotlib is imported there, on the CPUs that are idle while the parent analyses the cases and
writes ``results.json`` and the CSVs); with one worker or where the platform cannot fork, the
parent draws each figure itself when its PNG is asked for. A PNG asked for before a worker has
started it is drawn by the parent too (the job taken back from the queue: the parent would only
wait), and a worker that dies, or has not delivered a figure after :data:`FIGURE_TIMEOUT` (a hung
worker), costs nothing but time: the parent draws that figure itself, and a hung worker is
stopped when the report is done. The PNGs are the same either way (the same code draws them from
the same data).
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import signal
from concurrent.futures.process import BrokenProcessPool

from .plots import FigureJob, draw

FIGURE_TIMEOUT = 120.0
"""Seconds the parent waits for a figure a worker has started (one takes well under a second,
a few seconds on a loaded machine) before it draws the figure itself."""


def _ignore_interrupts() -> None:
    # Ctrl-C and SIGTERM are the parent's: it stops the pool and keeps the finished cases
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


class Png:
    """One figure's base64 PNG, drawn in a worker or, when asked for, in the parent."""

    def __init__(self, job: FigureJob | None, future: cf.Future | None = None) -> None:
        self._job, self._future, self._value = job, future, None
        self.timed_out = False

    def get(self) -> str | None:
        """The PNG (None for no figure), waiting for its worker if it is drawing it."""
        if self._job is None:
            return None
        if self._value is None:
            if self._future is None or self._future.cancel():  # no worker, or none has started it yet
                self._value = draw(self._job)
            else:
                try:
                    self._value = self._future.result(timeout=FIGURE_TIMEOUT)
                except BrokenProcessPool:  # the worker died (killed, out of memory): draw it here
                    self._value = draw(self._job)
                except cf.TimeoutError:  # the worker hangs: draw it here, stop the pool at the end
                    self.timed_out = True
                    self._value = draw(self._job)
        return self._value


class Renderer:
    """Figures drawn by ``workers`` processes (see the module docstring); a context manager that
    ends its workers on exit."""

    def __init__(self, workers: int) -> None:
        self._pool = None
        self._pngs: list[Png] = []
        if workers > 1 and "fork" in multiprocessing.get_all_start_methods():
            self._pool = cf.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork"),
                                                initializer=_ignore_interrupts)
        self.workers = workers if self._pool is not None else 1

    def submit(self, job: FigureJob | None) -> Png:
        """Start drawing ``job`` (None: no figure); its PNG is the result's :meth:`Png.get`."""
        if job is None or self._pool is None:
            return Png(job)
        try:
            png = Png(job, self._pool.submit(draw, job))
        except BrokenProcessPool:
            return Png(job)
        self._pngs.append(png)
        return png

    def close(self) -> None:
        if self._pool is None:
            return
        if any(png.timed_out for png in self._pngs):  # a hung worker would never let shutdown return
            for process in list(self._pool._processes.values()):  # noqa: SLF001 (no public way to stop one)
                process.terminate()
            self._pool.shutdown(wait=False, cancel_futures=True)
        else:
            self._pool.shutdown(wait=True, cancel_futures=True)

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
