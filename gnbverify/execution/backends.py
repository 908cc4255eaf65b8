"""Where cases run: a local pool of worker processes, or a Dask distributed cluster.

Both take the cases lazily from an iterator and keep a bounded number in flight (twice the
workers), so the parent's memory does not grow with the number of cases, and both yield each
case's outcome as soon as it finishes. A case whose worker dies (segfault, out of memory,
killed) or that runs past ``case_timeout`` costs only that case: it is tried again up to
``max_tries`` times in all, then reported as an ERROR with the reason; the dead worker is
replaced and every other case goes on.

* :class:`LocalBackend`: a `pebble <https://pebble.readthedocs.io>`_ process pool (pebble kills
  a timed-out worker and replaces dead ones, and tells which task's worker died). Workers are
  forked where the platform can (Linux), so they inherit the kernels the parent compiled.
* :class:`DaskBackend`: ``--cluster local:N`` (a ``LocalCluster`` of N one-thread worker
  processes on this machine) or ``--scheduler tcp://HOST:PORT`` (an existing cluster). Needs the
  ``dask`` extra.
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import signal
import sys
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass

from ..config.errors import ConfigError
from ..config.scenario import Scenario
from .plan import CaseSpec
from .runner import CaseOutcome, CheckCall, work


@dataclass
class Job:
    """One case to run: its position in the plan, spec, scenario and checks, and its tries so far."""

    ordinal: int
    spec: CaseSpec
    scenario: Scenario
    calls: Sequence[CheckCall]
    tries: int = 0
    keep: bool = False
    """Return the case's whole time series (``--keep-timeseries``)."""


def _signal_name(code: int | None) -> str:
    if code is not None and code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit code {code}"


class _Retrying:
    """The retry rule shared by the backends: a lost try is repeated until ``max_tries``, then
    the case is an ERROR that says why every try was lost."""

    def __init__(self, max_tries: int) -> None:
        self.max_tries = max_tries

    def lost(self, job: Job, reason: str) -> CaseOutcome | None:
        """None when the job should be tried again, else its ERROR outcome."""
        if job.tries < self.max_tries:
            print(f"gnbverify: case {job.spec.case_id}: {reason}; trying it again "
                  f"(try {job.tries + 1} of {self.max_tries})", file=sys.stderr)
            return None
        tries = "the only try" if job.tries == 1 else f"each of {job.tries} tries"
        return CaseOutcome(job.spec, error=f"{reason} ({tries})", tries=job.tries)


def _worker_init() -> None:
    # Ctrl-C and SIGTERM are the parent's to handle: it stops the pool and writes what finished
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


class LocalBackend:
    """Cases in ``workers`` local processes (see the module docstring)."""

    def __init__(self, workers: int, *, case_timeout: float | None = None, max_tries: int = 2) -> None:
        self.workers, self.case_timeout, self.retry = workers, case_timeout, _Retrying(max_tries)
        self.description = f"local pool of {workers} worker process{'es' if workers > 1 else ''}"

    def run(self, jobs: Iterable[Job]) -> Iterator[tuple[Job, CaseOutcome]]:
        import pebble

        methods = multiprocessing.get_all_start_methods()
        ctx = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
        pool = pebble.ProcessPool(max_workers=self.workers, initializer=_worker_init, context=ctx)
        source = iter(jobs)
        running: dict[cf.Future, Job] = {}
        retry: list[Job] = []
        limit = 2 * self.workers

        def fill() -> None:
            while len(running) < limit:
                job = retry.pop() if retry else next(source, None)
                if job is None:
                    return
                running[pool.schedule(work, (job.spec, job.scenario, job.calls, None, job.keep),
                                      timeout=self.case_timeout)] = job

        try:
            fill()
            while running:
                done, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
                for fut in done:
                    job = running.pop(fut)
                    job.tries += 1
                    try:
                        outcome = fut.result()
                        outcome.tries = job.tries
                    except cf.TimeoutError:
                        outcome = self.retry.lost(job, f"timed out after {self.case_timeout:g} s (--case-timeout)")
                    except pebble.ProcessExpired as exc:
                        outcome = self.retry.lost(job, f"worker process died ({_signal_name(exc.exitcode)})")
                    except Exception as exc:  # the task could not be sent or its result not received
                        outcome = CaseOutcome(job.spec, error=f"worker failed: {type(exc).__name__}: {exc}",
                                              tries=job.tries)
                    if outcome is None:
                        retry.append(job)
                    else:
                        yield job, outcome
                fill()
        finally:
            if running:  # interrupted, or the consumer stopped early: end the workers now
                pool.stop()
            else:
                pool.close()
            pool.join()


def parse_cluster(text: str) -> int:
    """The worker count of ``--cluster local:N``."""
    kind, sep, n = text.partition(":")
    if kind != "local" or not sep or not n.isdigit() or int(n) < 1:
        raise ConfigError(f"--cluster takes local:N (N worker processes on this machine), got '{text}'",
                          field="cluster")
    return int(n)


class DaskBackend:
    """Cases as tasks of a Dask distributed cluster (see the module docstring).

    Each worker should run one case at a time (one thread per worker process, as ``local:N``
    starts them): a worker that dies then takes only its own case with it. The cluster's own
    retry of tasks on dead workers is switched off for ``local:N``
    (``distributed.scheduler.allowed-failures: 0``) so ``max_tries`` decides; on an existing
    cluster, set the same in the scheduler's configuration for the same behaviour.
    ``case_timeout`` is enforced by the task itself: a case past it kills its worker process,
    which the worker's nanny replaces.
    """

    def __init__(self, *, cluster: str | None = None, scheduler: str | None = None,
                 case_timeout: float | None = None, max_tries: int = 2) -> None:
        if (cluster is None) == (scheduler is None):
            raise ConfigError("give one of --cluster local:N and --scheduler tcp://HOST:PORT", field="cluster")
        try:
            import distributed  # noqa: F401
        except ImportError:
            raise ConfigError("the Dask backend needs the optional extra: pip install -e \".[dask]\"",
                              field="cluster" if cluster else "scheduler") from None
        self.n_local = parse_cluster(cluster) if cluster is not None else None
        self.scheduler = scheduler
        self.case_timeout, self.retry = case_timeout, _Retrying(max_tries)
        self.description = (f"Dask LocalCluster of {self.n_local} worker processes" if cluster
                            else f"Dask cluster at {scheduler}")

    def _client(self):
        import dask
        from distributed import Client, LocalCluster

        if self.n_local is not None:
            with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
                cluster = LocalCluster(n_workers=self.n_local, threads_per_worker=1, processes=True,
                                       host="127.0.0.1", dashboard_address=None)
            return Client(cluster), cluster
        try:
            return Client(self.scheduler, timeout="30s"), None
        except (OSError, TimeoutError) as exc:
            raise ConfigError(f"cannot reach the Dask scheduler at {self.scheduler}: {exc}",
                              field="scheduler") from None

    def _check_versions(self, client) -> None:
        from .. import __version__

        versions = client.run(_version)
        bad = {w: v for w, v in versions.items() if v != __version__}
        if bad:
            raise ConfigError(f"Dask workers run another gnbverify version than this one ({__version__}): "
                              + ", ".join(f"{w} has {v}" for w, v in sorted(bad.items())), field="scheduler")

    def run(self, jobs: Iterable[Job]) -> Iterator[tuple[Job, CaseOutcome]]:
        from distributed import as_completed
        from distributed.scheduler import KilledWorker

        client, cluster = self._client()
        try:
            self._check_versions(client)
            # one case in flight per worker thread: a task queued behind a running one would go down
            # with its worker too (seen under load: a segfault cost two cases)
            limit = max(1, sum(client.nthreads().values()))
            source = iter(jobs)
            running: dict[object, Job] = {}
            queue = as_completed()

            def submit(job: Job) -> None:
                fut = client.submit(work, job.spec, job.scenario, job.calls, self.case_timeout, job.keep, pure=False,
                                    key=f"case-{job.spec.case_id}-try{job.tries + 1}-{os.urandom(4).hex()}")
                running[fut] = job
                queue.add(fut)

            def fill() -> None:
                while len(running) < limit and (job := next(source, None)) is not None:
                    submit(job)

            fill()
            for fut in queue:
                job = running.pop(fut)
                job.tries += 1
                try:
                    outcome = fut.result()
                    outcome.tries = job.tries
                except KilledWorker as exc:
                    why = f"the Dask worker running it died ({type(exc).__name__}"
                    why += f"; or it ran past --case-timeout {self.case_timeout:g} s)" if self.case_timeout else ")"
                    outcome = self.retry.lost(job, why)
                except Exception as exc:
                    outcome = CaseOutcome(job.spec, error=f"Dask task failed: {type(exc).__name__}: {exc}",
                                          tries=job.tries)
                fut.release()
                if outcome is None:
                    submit(job)
                else:
                    yield job, outcome
                fill()
        finally:
            for fut in running:
                fut.cancel()
            client.close()
            if cluster is not None:
                cluster.close()


def _version() -> str:
    from .. import __version__

    return __version__


def make_backend(*, workers: int, cluster: str | None, scheduler: str | None, case_timeout: float | None,
                 max_tries: int) -> LocalBackend | DaskBackend:
    """The backend the run options ask for."""
    if cluster is not None or scheduler is not None:
        return DaskBackend(cluster=cluster, scheduler=scheduler, case_timeout=case_timeout, max_tries=max_tries)
    return LocalBackend(workers, case_timeout=case_timeout, max_tries=max_tries)


__all__ = ["DaskBackend", "Job", "LocalBackend", "make_backend", "parse_cluster"]
