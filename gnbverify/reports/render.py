"""Drawing the report's figures in worker processes while the parent writes the other files.

:class:`Renderer` takes each :class:`~.plots.FigureJob` as the report finds it and returns a
:class:`Png` for it. With more than one worker it draws the jobs in a pool of forked processes
(``concurrent.futures``, forked as the case workers are, :mod:`gnbverify.execution.backends`;
matplotlib is imported there, on the CPUs that are idle while the parent analyses the cases and
writes ``results.json`` and the CSVs); with one worker or where the platform cannot fork, the
parent draws each figure itself when its PNG is asked for. A PNG asked for while its job still
waits in the parent's queue (not yet handed to the pool's call queue) is drawn by the parent too
(the job taken back: the parent would only wait). A worker that dies costs nothing but time: the
parent draws that figure itself. A worker that has not delivered a figure after
:data:`FIGURE_TIMEOUT` is taken as hung: the parent draws that figure and every later one itself,
without waiting again, and stops the pool's processes when the report is done (or at
:data:`FIGURE_TIMEOUT` after the last figure was asked for, if an unread one is still drawing).
The workers end with the parent (``PR_SET_PDEATHSIG`` on Linux) even when it is killed. The PNGs
are the same either way (the same code draws them from the same data).
"""

from __future__ import annotations

import concurrent.futures as cf
import ctypes
import multiprocessing
import os
import signal
import sys
from concurrent.futures.process import BrokenProcessPool

from .plots import FigureJob, draw

FIGURE_TIMEOUT = 120.0
"""Seconds the parent waits for a figure in the pool (one takes well under a second, a few
seconds on a loaded machine) before it takes the pool as hung and draws the figures itself."""

_PR_SET_PDEATHSIG = 1


def _worker_init(parent: int) -> None:
    # Ctrl-C and SIGTERM are the parent's: it stops the pool and keeps the finished cases
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if sys.platform.startswith("linux"):  # end with the parent, even when it is killed
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
        if os.getppid() != parent:  # the parent died before the request took effect
            os._exit(1)


class Png:
    """One figure's base64 PNG, drawn in a worker or, when asked for, in the parent."""

    def __init__(self, job: FigureJob | None, future: cf.Future | None = None,
                 renderer: Renderer | None = None) -> None:
        self._job, self._future, self._renderer, self._value = job, future, renderer, None

    def get(self) -> str | None:
        """The PNG (None for no figure), waiting for its worker if it is drawing it."""
        if self._job is None:
            return None
        if self._value is None:
            hung = self._renderer is not None and self._renderer.hung
            if self._future is None or hung or self._future.cancel():  # drawn here, not waited for
                self._value = draw(self._job)
            else:
                try:
                    self._value = self._future.result(timeout=FIGURE_TIMEOUT)
                except BrokenProcessPool:  # the worker died (killed, out of memory): draw it here
                    self._value = draw(self._job)
                except cf.TimeoutError:  # a worker hangs: this and every later figure drawn here
                    self._renderer.hung = True
                    self._value = draw(self._job)
        return self._value


class Renderer:
    """Figures drawn by ``workers`` processes (see the module docstring); a context manager that
    ends its workers on exit."""

    def __init__(self, workers: int) -> None:
        self._pool = None
        self._futures: list[cf.Future] = []
        self.hung = False
        """Whether a worker has kept a figure past :data:`FIGURE_TIMEOUT`."""
        if workers > 1 and "fork" in multiprocessing.get_all_start_methods():
            self._pool = cf.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork"),
                                                initializer=_worker_init, initargs=(os.getpid(),))
        self.workers = workers if self._pool is not None else 1

    def submit(self, job: FigureJob | None) -> Png:
        """Start drawing ``job`` (None: no figure); its PNG is the result's :meth:`Png.get`."""
        if job is None or self._pool is None or self.hung:
            return Png(job)
        try:
            future = self._pool.submit(draw, job)
        except BrokenProcessPool:
            return Png(job)
        self._futures.append(future)
        return Png(job, future, self)

    def close(self) -> None:
        if self._pool is None:
            return
        pool, self._pool = self._pool, None
        for future in self._futures:
            future.cancel()  # figures nobody asked for, still queued
        if not self.hung:
            _, running = cf.wait(self._futures, timeout=FIGURE_TIMEOUT)
            self.hung = bool(running)
        if self.hung:  # a hung worker would never let shutdown return
            for process in list((pool._processes or {}).values()):  # noqa: SLF001 (no public way to stop one)
                process.terminate()
            pool.shutdown(wait=False, cancel_futures=True)
        else:
            pool.shutdown(wait=True, cancel_futures=True)

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
