"""What ``runner.run_case`` returns, dumped and compared bit for bit between two checkouts.

For a change that must not change a number (a speed pass): dump with the code before and with
the code after, then compare::

    git archive <before> | tar -x -C /tmp/before
    (cd /tmp/before && PYTHONPATH=$PWD python /path/to/tools/compare_run_case.py dump /tmp/dump-before)
    PYTHONPATH=$PWD python tools/compare_run_case.py dump /tmp/dump-after
    python tools/compare_run_case.py compare /tmp/dump-before /tmp/dump-after

``dump`` runs (from the checkout's root) ``pointing_mc`` 0-19, ``multi_target_mc`` 0-9 and
``detumble_mc`` 0-2 of the full profile and the three paper scenarios through ``run_case``, each
with its requirements' checks plus :data:`EXTRA` (every check kind in further readings), once
without and once with ``keep``, and pickles per case: metrics, companions, errors (without the
``(at file:line)`` of an exception, which moves with any edit), the built parameters, the series
(values, label, shading) and, kept, the result's tables. ``compare`` reports every difference:
values bit for bit (NaN where NaN, the sign of zero), dtypes, key order, table dtypes; exit 1 if any.
"""

from __future__ import annotations

import math
import pickle
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd

CASES = (("pointing_mc", 20), ("multi_target_mc", 10), ("detumble_mc", 3))
PAPER = ("scenarios/paper_detumble.yaml", "scenarios/paper_repoint_tania_australis.yaml",
         "scenarios/paper_track_alpha_circini.yaml")

EXTRA = (
    ("X-PNT-max-track", "pointing_error", {"statistic": "max"}),
    ("X-PNT-max-acq-track", "pointing_error", {"statistic": "max", "modes": ["ACQUIRE", "TRACK"]}),
    ("X-PNT-p95-quest", "pointing_error", {"statistic": "percentile", "percentile": 95.0, "sources": ["QUEST"]}),
    ("X-PNT-rms-track", "pointing_error", {"statistic": "rms", "window": "15 min"}),
    ("X-PNT-rms-sched-src", "pointing_error", {"statistic": "rms", "window": "5 min", "during": "scheduled",
                                               "acquisition": "0 s", "sources": ["QUEST", "TRIAD"]}),
    ("X-PNT-p50-sched", "pointing_error", {"statistic": "percentile", "percentile": 50.0, "during": "scheduled",
                                           "acquisition": "20 min"}),
    ("X-PNT-max-sched", "pointing_error", {"statistic": "max", "during": "scheduled", "acquisition": "0 s"}),
    ("X-AD-max", "knowledge_error", {"statistic": "max", "modes": ["TRACK", "REPOINT"]}),
    ("X-AD-about", "knowledge_error", {"statistic": "percentile", "percentile": 99.0,
                                       "component": "about_boresight"}),
    ("X-AD-cross-rms-sched", "knowledge_error", {"statistic": "rms", "window": "10 min",
                                                 "component": "cross_boresight", "during": "scheduled",
                                                 "acquisition": "5 min"}),
    ("X-AD-total-src", "knowledge_error", {"statistic": "percentile", "percentile": 90.0, "sources": ["QUEST"],
                                           "modes": ["TRACK", "ACQUIRE"]}),
    ("X-AD-total-max-sched", "knowledge_error", {"statistic": "max", "during": "scheduled",
                                                 "acquisition": "10 min"}),
    ("X-OBS-0", "continuous_window", {"pointing_bound": "1 deg"}),
    ("X-OBS-tgt", "continuous_window", {"pointing_bound": "0.5 deg", "start": "10 min", "target": "Alpha Circini"}),
    ("X-OBS-tgt2", "continuous_window", {"pointing_bound": "2 deg", "target": "Tania Australis"}),
    ("X-TPO", "targets_per_orbit", {"pointing_bound": "1 deg", "min_window": "5 min"}),
    ("X-DET", "detumble_time", {"momentum_max": "3 mN m s"}),
    ("X-DET-tight", "detumble_time", {"momentum_max": "0.1 mN m s"}),
    ("X-RW-track", "wheel_momentum_peak", {"modes": ["TRACK"]}),
    ("X-RWT-det", "wheel_torque_peak", {"modes": ["DETUMBLE"]}),
    ("X-MTQ", "dipole_peak", {}),
    ("X-ST", "star_tracker_sun_angle", {}),
    ("X-ST-all", "star_tracker_sun_angle", {"sunlit_only": False, "modes": ["TRACK"]}),
)
"""Further readings of every check kind (requirement id, kind, parameters as in YAML)."""


def _pack(outcome, kept: bool) -> dict:
    def strip(text):
        return None if text is None else re.sub(r" \(at [\w.]+:\d+\)", "", text)

    d = {"metrics": outcome.metrics, "companions": outcome.companions,
         "errors": {k: strip(v) for k, v in outcome.errors.items()}, "error": strip(outcome.error),
         "built": outcome.built, "sim_duration_s": outcome.sim_duration_s, "series": outcome.series,
         "tries": outcome.tries}
    if kept:
        r = outcome.result
        d["result"] = {"scenario_id": r.scenario_id, "case": r.case, "seed": r.seed, "timeseries": r.timeseries,
                       "events": r.events, "peaks": r.peaks, "schedule": r.schedule,
                       "orbit_period_s": r.orbit_period_s, "parameters_drawn": r.parameters_drawn,
                       "parameters_built": r.parameters_built}
    return d


def dump(out: Path) -> None:
    from gnbverify.checks import CHECKS
    from gnbverify.execution import harness
    from gnbverify.execution.plan import make_case
    from gnbverify.execution.runner import CheckCall, run_case
    from gnbverify.execution.scenarios import load_scenarios

    out.mkdir(parents=True, exist_ok=True)
    extra = [CheckCall(rid, kind, CHECKS[kind].params.model_validate(p)) for rid, kind, p in EXTRA]
    plan = harness.prepare(harness.RunConfig(paths=("requirements/",), profile="full"), lifetime=False)
    jobs = [(sid, i, plan.sources[sid], list(plan.calls[sid])) for sid, n in CASES for i in range(n)]
    jobs += [(sid, 0, source, []) for sid, source in load_scenarios(PAPER).items()]
    for sid, i, source, calls in jobs:
        spec, scenario = make_case(source, i, "full")
        plain = run_case(spec, scenario, calls + extra)
        kept = run_case(spec, scenario, calls + extra, keep=True)
        with open(out / f"{sid}_{i}.pkl", "wb") as f:
            pickle.dump({"plain": _pack(plain, False), "kept": _pack(kept, True)}, f)
        print(f"{sid}/{i}: {len(plain.metrics)} metrics, {len(plain.errors)} errors", flush=True)


def _differences(x, y, path: str) -> list[str]:
    if isinstance(x, pd.DataFrame) or isinstance(y, pd.DataFrame):
        try:
            pd.testing.assert_frame_equal(x, y, check_exact=True)
            for c in x.columns:
                assert x[c].dtype == y[c].dtype, f"column {c}: {x[c].dtype} != {y[c].dtype}"
        except AssertionError as exc:
            return [f"{path}: {str(exc)[:300]}"]
        return []
    if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
        x, y = np.asarray(x), np.asarray(y)
        if x.dtype != y.dtype or x.shape != y.shape:
            return [f"{path}: {x.dtype}{x.shape} != {y.dtype}{y.shape}"]
        if not np.array_equal(x, y, equal_nan=x.dtype.kind == "f") or (
                x.dtype.kind == "f" and not np.array_equal(np.signbit(x), np.signbit(y))):
            return [f"{path}: values differ"]
        return []
    if isinstance(x, dict) and isinstance(y, dict):
        if list(x) != list(y):
            return [f"{path}: keys {list(x)} != {list(y)}"]
        return [d for k in x for d in _differences(x[k], y[k], f"{path}/{k}")]
    if isinstance(x, (list, tuple)) and isinstance(y, (list, tuple)):
        if type(x) is not type(y) or len(x) != len(y):
            return [f"{path}: {type(x).__name__}[{len(x)}] != {type(y).__name__}[{len(y)}]"]
        return [d for j, (u, v) in enumerate(zip(x, y)) for d in _differences(u, v, f"{path}[{j}]")]
    if type(x) is not type(y):
        return [f"{path}: {type(x).__name__} {x!r} != {type(y).__name__} {y!r}"]
    if isinstance(x, float):
        same = (x == y or (math.isnan(x) and math.isnan(y))) and math.copysign(1, x) == math.copysign(1, y)
        return [] if same else [f"{path}: {x!r} != {y!r}"]
    return [] if x == y else [f"{path}: {x!r} != {y!r}"]


def compare(a: Path, b: Path) -> int:
    names = sorted(p.name for p in a.glob("*.pkl"))
    if not names or names != sorted(p.name for p in b.glob("*.pkl")):
        print("the two dumps hold different cases")
        return 1
    found, entries = [], 0
    for name in names:
        with open(a / name, "rb") as fa, open(b / name, "rb") as fb:
            x, y = pickle.load(fa), pickle.load(fb)
        found += _differences(x, y, name)
        entries += len(x["plain"]["metrics"]) + len(x["plain"]["errors"])
    for d in found:
        print("DIFF", d)
    print(f"{len(names)} cases, {entries} metric or error entries; {len(found)} differences")
    return 1 if found else 0


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "dump":
        dump(Path(sys.argv[2]))
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        sys.exit(compare(Path(sys.argv[2]), Path(sys.argv[3])))
    else:
        print(__doc__)
        sys.exit(2)
