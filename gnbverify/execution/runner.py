"""Running one case: simulated and checked on its own (in a worker process; see :mod:`.backends`).

A case that raises is an ERROR with its exception, never dropped. So is a case whose built
model does not carry a value the case set: every drawn (and numeric grid) value is compared
with the value read back from the model that was built (``SimResult.parameters_built``).

Test-only hook: the environment variable ``GNBVERIFY_TEST_FAULT`` (``CASE_ID=KIND``, several
separated by commas; KIND ``segfault`` or ``hang``) makes the worker running that case die of
SIGSEGV or sleep forever, so the tests can show that a dead or hung worker costs one case. It is
read once per case by :func:`work` (a dictionary look-up) and is not meant for users.
"""

from __future__ import annotations

import dataclasses
import faulthandler
import functools
import os
import signal
import threading
import time
import traceback
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from threadpoolctl import threadpool_limits

from ..checks import CHECKS, CheckParams, MetricUndefined
from ..checks.metrics import runs
from ..config.scenario import Scenario
from ..config.sweep import EPOCH_KIND, resolve_path
from .plan import CaseSpec, expected_parameters

SERIES_POINTS = 1500
"""Samples kept of a case's plotted time series (every k-th log row)."""


@dataclass(frozen=True)
class CheckCall:
    """A requirement's check as a worker runs it."""

    requirement_id: str
    check: str
    params: CheckParams
    series: bool = True
    """Return the time series that shows the metric (the report plots the worst case's)."""


@dataclass
class CaseOutcome:
    """What one case gave: a metric (SI) or an error per requirement, and the case's provenance."""

    spec: CaseSpec
    metrics: dict[str, float] = field(default_factory=dict)
    companions: dict[str, dict[str, float]] = field(default_factory=dict)
    """Per requirement: the check's companion values (label -> SI), shown beside the metric."""
    errors: dict[str, str] = field(default_factory=dict)
    error: str | None = None
    """Why the whole case failed to run (then every requirement on it is an ERROR)."""
    built: dict[str, object] = field(default_factory=dict)
    wall_time_s: float = 0.0
    sim_duration_s: float = 0.0
    series: dict[str, tuple[np.ndarray, np.ndarray, str, dict]] = field(default_factory=dict)
    """Per requirement: (t [s], values in the series' unit, label, shading), thinned to
    SERIES_POINTS; shading ``{"modes": {name: [[t0, t1], ...]}, "windows": {...}}`` gives the
    time intervals the plot shades (:class:`Shading`)."""
    tries: int = 1
    """Attempts it took (more than one when a worker died or timed out on an earlier try)."""
    result: object = None
    """The whole simulated case (a :class:`~gnbverify.simulation.result.SimResult`: log, events,
    per-mode extremes, schedule) when the run keeps time series (``--keep-timeseries``); never
    written to ``cases.jsonl``."""


def _describe(exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)
    where = f" (at {frames[-1].filename.rsplit('/', 1)[-1]}:{frames[-1].lineno})" if frames else ""
    return f"{type(exc).__name__}: {exc}{where}".replace("\n", " ")


WRAPS = {"orbit.ltan": 86400.0}
"""Scalar paths compared modulo a period besides the angles (a time of day: the LTAN in s)."""


def _same(a: object, b: object, kind: str, path: str = "") -> bool:
    """Equal to round-off (rtol 1e-9: orbit elements are read back from the built state vector);
    angles modulo a full turn, a time of day modulo a day; an epoch (seconds since J2000) to 1 ms."""
    try:
        x, y = np.asarray(a, float), np.asarray(b, float)
        if x.shape != y.shape:
            return False
        period = 2 * np.pi if kind == "angle" else WRAPS.get(path)
        if period is not None:
            y = x + (y - x + 0.5 * period) % period - 0.5 * period
        if kind == EPOCH_KIND:
            return bool(np.all(np.abs(x - y) <= 1e-3))
        return bool(np.allclose(x, y, rtol=1e-9, atol=1e-12))
    except (TypeError, ValueError):
        return False


def parameter_mismatches(expected: Mapping[str, object], built: Mapping[str, object]) -> list[str]:
    """Descriptions of the expected parameters the built model does not carry (empty if all do)."""
    out = []
    for path, value in expected.items():
        if path not in built:
            out.append(f"'{path}' is not read back from the built model")
        elif not _same(value, built[path], resolve_path(path).kind, path):
            out.append(f"'{path}' was set to {value} but the model was built with {built[path]}")
    return out


class Shading:
    """The intervals the plots of one case's checks shade (:class:`~gnbverify.checks.SeriesView`), at
    full resolution: each run of True samples ``[t0, t1]``, widened by half a log step on either
    side (the span its samples stand for) and clipped to the log. The runs of each distinct mask
    are found once per case: the checks of a case shade the same modes and windows."""

    def __init__(self, t: np.ndarray):
        self.t = np.asarray(t, float)
        self.half = 0.5 * float(np.median(np.diff(self.t))) if self.t.size > 1 else 0.0
        self._spans: dict[bytes, list[list[float]]] = {}

    def intervals(self, mask: np.ndarray) -> list[list[float]]:
        """The intervals of the runs of True samples of ``mask`` (a new list each call)."""
        mask = np.asarray(mask, bool)
        key = mask.tobytes()
        if key not in self._spans:
            t, half = self.t, self.half
            self._spans[key] = [[max(float(t[i0]) - half, float(t[0])), min(float(t[i1]) + half, float(t[-1]))]
                                for i0, i1 in runs(mask)]
        return [list(span) for span in self._spans[key]]

    def of(self, modes: Mapping[str, np.ndarray], windows: Mapping[str, np.ndarray]) -> dict:
        """``{"modes": {name: intervals}, "windows": {name: intervals}}`` of a check's view."""
        return {"modes": {k: self.intervals(m) for k, m in modes.items()},
                "windows": {k: self.intervals(m) for k, m in windows.items()}}


def run_case(spec: CaseSpec, scenario: Scenario, calls: Sequence[CheckCall], keep: bool = False) -> CaseOutcome:
    """Simulate one case and evaluate its checks; exceptions become errors of the outcome.

    ``keep`` returns the whole simulated case too (``--keep-timeseries``)."""
    from ..simulation import simulate

    out = CaseOutcome(spec)
    t0 = time.perf_counter()
    try:
        result = simulate(scenario, case=spec.index, seed=spec.seed)
        result = dataclasses.replace(result, parameters_drawn=dict(spec.drawn))
        out.built = dict(result.parameters_built)
        out.sim_duration_s = scenario.duration
        missing = parameter_mismatches(expected_parameters(spec, scenario), result.parameters_built)
        if missing:
            raise RuntimeError("dispersion did not reach the model: " + "; ".join(missing))
    except Exception as exc:  # a crashed case is reported, never dropped
        out.error = _describe(exc)
        out.wall_time_s = time.perf_counter() - t0
        return out
    stride = max(1, len(result.log) // SERIES_POINTS)
    t_full = result.log.values("t_s")
    t = t_full[::stride]
    shading = Shading(t_full)
    for call in calls:
        kind = CHECKS[call.check]
        try:
            out.metrics[call.requirement_id] = kind.evaluate(result, call.params)
            extra = kind.companion_values(result, call.params)
            if extra:
                out.companions[call.requirement_id] = extra
        except MetricUndefined as exc:
            out.errors[call.requirement_id] = f"metric undefined: {exc}"
        except Exception as exc:
            out.errors[call.requirement_id] = _describe(exc)
        if not call.series:
            continue
        try:
            view = kind.view(result, call.params)
            out.series[call.requirement_id] = (t, view.values[::stride], view.label,
                                               shading.of(view.modes, view.windows))
        except Exception as exc:
            out.errors.setdefault(call.requirement_id, f"series: {_describe(exc)}")
    if keep:
        out.result = result
    out.wall_time_s = time.perf_counter() - t0
    return out


FAULT_ENV = "GNBVERIFY_TEST_FAULT"
"""Test-only: ``CASE_ID=segfault`` or ``CASE_ID=hang`` (comma-separated) in the environment makes
the worker running that case die of SIGSEGV or hang (see the module docstring)."""


def _test_fault(case_id: str) -> None:
    faults = os.environ.get(FAULT_ENV)
    if not faults:
        return
    kind = dict(f.split("=", 1) for f in faults.split(",") if "=" in f).get(case_id)
    if kind == "segfault":
        faulthandler.disable()  # no traceback dump: the test expects this death
        os.kill(os.getpid(), signal.SIGSEGV)
    elif kind == "hang":
        while True:
            time.sleep(60)


def _kill_self() -> None:
    os.kill(os.getpid(), signal.SIGKILL)


@functools.cache
def single_thread_blas() -> None:
    """Run the BLAS libraries of this process on one thread, once per process.

    One product of a two-target case is large enough for OpenBLAS to split it among its threads
    (the planner's IAU-1980 nutation, ``(2113, 5) @ (5, 63)``); the other threads then spin waiting
    for more work, on the cores the other workers need: a two-target case took 0.35 s of CPU instead
    of 0.24 s (benchmarks/README.md). The workers are the parallelism; BLAS's own threads only
    compete with them. The numbers do not change: OpenBLAS splits a product's outputs among its
    threads, not its sums (tested on a two-target case).
    numpy and scipy each bring an OpenBLAS (scipy's serves ``scipy.linalg`` and the LAPACK calls
    of compiled kernels, ``np.linalg.eigh``); scipy's is loaded here so that both are limited.
    Dask's nanny already starts its workers with ``OPENBLAS_NUM_THREADS=1``; the local pool's
    forked workers, and Dask workers started otherwise, get the limit here."""
    import scipy.linalg  # noqa: F401  (loads scipy's BLAS before the limit is set)

    threadpool_limits(1, user_api="blas")


def work(spec: CaseSpec, scenario: Scenario, calls: Sequence[CheckCall],
         watchdog_s: float | None = None, keep: bool = False) -> CaseOutcome:
    """A worker's task: one case, with BLAS on one thread (:func:`single_thread_blas`). With
    ``watchdog_s`` the process kills itself when the case runs longer than that (the Dask
    backend's ``--case-timeout``: the worker's nanny replaces it); ``keep`` returns the whole time
    series (``--keep-timeseries``)."""
    single_thread_blas()
    timer = None
    if watchdog_s is not None:
        timer = threading.Timer(watchdog_s, _kill_self)
        timer.daemon = True
        timer.start()
    try:
        _test_fault(spec.case_id)
        return run_case(spec, scenario, calls, keep)
    finally:
        if timer is not None:
            timer.cancel()


def warm_up() -> float:
    """Simulate a few seconds of a default scenario so numba compiles (or loads from its cache)
    the closed-loop kernels once, in this process, before any worker starts; returns the wall time [s].

    Workers forked afterwards inherit the compiled kernels; workers started fresh load them from
    the on-disk cache this call filled, instead of all compiling at once on a cold cache.
    """
    from ..simulation import simulate

    t0 = time.perf_counter()
    scenario = Scenario.model_validate({"id": "warm-up", "epoch": "2024-03-20T00:00:00", "duration": "5 s",
                                        "targets": [{"name": "Alpha Circini"}]})
    simulate(scenario, case=0, seed=0)
    return time.perf_counter() - t0
