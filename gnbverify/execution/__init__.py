"""Sweep expansion, per-case seeds, the case backends (local pool, Dask), the run folder and the run."""

from .backends import DaskBackend, Job, LocalBackend
from .harness import RunConfig, RunData, execute, merge, prepare, run
from .plan import CaseSpec, case_count, draw, draw_streams, expand, make_case
from .runner import CaseOutcome, CheckCall, run_case, warm_up
from .scenarios import ScenarioSource, apply_values, load_scenarios, value_at
from .store import RunFolder

__all__ = ["CaseOutcome", "CaseSpec", "CheckCall", "DaskBackend", "Job", "LocalBackend", "RunConfig", "RunData",
           "RunFolder", "ScenarioSource", "apply_values", "case_count", "draw", "draw_streams",
           "execute", "expand", "load_scenarios", "make_case", "merge", "prepare", "run", "run_case", "value_at",
           "warm_up"]
