"""Numerical convergence of every requirement metric in the truth step and the flight-software period.

Run: ``python benchmarks/convergence.py [--workers 2] [--csv FILE]`` (about 5 min of CPU).

Reruns the paper scenarios and a few sweep cases (the first cases of ``pointing_mc``,
``multi_target_mc`` and ``detumble_mc`` of the full profile, with their drawn values and seeds)
on a grid of steps: the truth step (RK4, :func:`gnbverify.dynamics.truth.integrate_nb`) at
0.05, 0.1, 0.2, 0.5 and 1 s and the flight-software period at 0.5, 1 and 2 s (every pair whose
period is a whole multiple of the truth step: not 0.2 or 1 s at 0.5 s). Each run evaluates every requirement metric of the
case's scenario (a paper scenario takes the requirements of its verification analogue:
``paper-detumble`` those of ``detumble_mc``, the two pointing scenarios those of ``pointing_mc``).

Two comparisons per metric, each as a fraction of the requirement's margin at the reference:

* truth step: the metric at truth step ``h`` minus the metric at 0.05 s, at the same
  flight-software period (the same noise draws, the same commands' tick times: a purely
  numerical difference);
* flight-software period: the metric at period ``T`` minus the metric at 0.5 s, both at the
  0.05 s truth step. This is a change of the flight software's design (its sampling, the rate
  filter's discretisation, the B-dot gain, and the number of sensor-noise draws), not an
  integration error, so part of it is the case's randomness.

The fraction's denominator is the margin held between a tenth of the threshold and the whole
threshold, ``min(max(|margin|, 0.1 |threshold|), |threshold|)``: a metric at its threshold would
otherwise give any change an infinite fraction, and one failing far past it (the paper's design
fails several pointing requirements by orders of magnitude) would hide a change that flips a
case nearer the threshold. A metric the case leaves undefined (no complete orbit after the window's
start in a 200 min scenario, say) is left out.

The log step is the scenario's, rounded up to a whole multiple of the period where it is not one
(1 s -> 2 s and 5 s -> 6 s at the 2 s period): percentiles and RMS are taken on the log.

Each case also runs at the default steps (:class:`~gnbverify.config.scenario.StepsCfg`: a
longer truth step in every mode but DETUMBLE), compared like the truth steps.

Output: the per-run CSV (``--csv``) and Markdown tables on stdout: for each requirement and
step, the largest fraction over the cases, the detumbling cases (they start in DETUMBLE) and the
pointing cases apart, and the CPU seconds of the runs (after each worker's warm-up).
"""

from __future__ import annotations

import argparse
import math
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

from gnbverify.checks.registry import CHECKS, MetricUndefined
from gnbverify.config.scenario import StepsCfg
from gnbverify.execution.harness import load_configuration
from gnbverify.execution.plan import make_case
from gnbverify.execution.runner import warm_up

ROOT = Path(__file__).resolve().parents[1]
TRUTH_STEPS = (0.05, 0.1, 0.2, 0.5, 1.0)
FSW_PERIODS = (0.5, 1.0, 2.0)
PAPER_ANALOGUE = {
    "paper-detumble": "detumble_mc",
    "paper-track-alpha-circini": "pointing_mc",
    "paper-repoint-tania-australis": "pointing_mc",
}
"""The verification scenario whose requirements a paper scenario is measured against."""
SWEEP_CASES = (("pointing_mc", 0), ("pointing_mc", 1), ("multi_target_mc", 0), ("detumble_mc", 0))
"""(scenario id, case index in the full profile) of the sweep cases rerun."""
DENOMINATOR_FLOOR = 0.1
"""The fraction's denominator is at least this share of the threshold, at most the threshold
(module docstring)."""


def _cases(sources) -> list[tuple[str, object, int, str]]:
    """(case label, scenario, seed, scenario id whose requirements apply)."""
    out = [(sid, sources[sid].scenario, 0, ana) for sid, ana in PAPER_ANALOGUE.items()]
    for sid, index in SWEEP_CASES:
        spec, scenario = make_case(sources[sid], index, "full")
        out.append((f"{sid}/{index}", scenario, spec.seed, sid))
    return out


DEFAULT = 0.0
"""``truth_s`` of the runs at the schema's default steps (:class:`StepsCfg`: per mode)."""


def with_steps(scenario, truth: float, fsw: float):
    """The scenario at one truth step in every mode (``DEFAULT``: the default steps per mode) and
    the given flight-software period (log step: module docstring)."""
    log = fsw * math.ceil(scenario.steps.log / fsw - 1e-9)
    if truth == DEFAULT:
        steps = StepsCfg(flight_software=f"{fsw!r} s", log=f"{log!r} s")
    else:
        steps = StepsCfg(truth=f"{truth!r} s", truth_by_mode={}, flight_software=f"{fsw!r} s", log=f"{log!r} s")
    return scenario.model_copy(update={"steps": steps})


def _run(job: tuple) -> list[dict]:
    """One case at one pair of steps: every applicable requirement's metric (SI)."""
    from gnbverify.simulation import simulate

    label, group, scenario, seed, calls, truth, fsw = job
    c0 = time.process_time()
    result = simulate(with_steps(scenario, truth, fsw), case=0, seed=seed)
    cpu = time.process_time() - c0
    rows = []
    for rid, check, params in calls:
        try:
            metric = CHECKS[check].evaluate(result, params)
        except MetricUndefined:
            metric = np.nan
        rows.append({"case": label, "group": group, "requirement": rid, "truth_s": truth, "fsw_s": fsw,
                     "metric_si": metric, "cpu_s": cpu})
    return rows


def _fractions(df: pd.DataFrame, reqs: dict) -> pd.DataFrame:
    """Each run's reference metric, change and fraction of the margin, for both comparisons."""
    finest, fastest = min(TRUTH_STEPS), min(FSW_PERIODS)
    out = []
    for (_, rid), g in df.groupby(["case", "requirement"]):
        req = reqs[rid]
        for _, row in g.iterrows():
            refs = [("truth", g[(g.fsw_s == row.fsw_s) & (g.truth_s == finest)])]
            if row.truth_s == finest:
                refs.append(("fsw", g[(g.truth_s == finest) & (g.fsw_s == fastest)]))
            for study, ref in refs:
                if ref.empty:
                    continue
                m_ref = float(ref.metric_si.iloc[0])
                margin = req.check.margin(m_ref, req.threshold)
                denom = min(max(abs(margin), DENOMINATOR_FLOOR * abs(req.threshold)), abs(req.threshold))
                change = row.metric_si - m_ref
                fraction = 0.0 if change == 0 else abs(change) / denom  # an unchanged inf is no change
                out.append({**row.to_dict(), "study": study, "unit": req.unit or "-",
                            "metric": req.to_unit(row.metric_si), "reference": req.to_unit(m_ref),
                            "change": req.to_unit(change), "margin": req.to_unit(margin), "fraction": fraction})
    return pd.DataFrame(out)


def _markdown(table: pd.DataFrame) -> str:
    cols = list(table.columns)
    lines = ["| " + " | ".join(map(str, cols)) + " |",
             "|" + "|".join("---" if not i else "---:" for i in range(len(cols))) + "|"]
    for _, r in table.iterrows():
        lines.append("| " + " | ".join(v if isinstance(v, str) else f"{v:.2g}" for v in r) + " |")
    return "\n".join(lines)


def _label(truth: float) -> str:
    return "default" if truth == DEFAULT else f"{truth:g} s"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--csv", type=Path, default=None, help="write every run's metrics and fractions here")
    args = ap.parse_args()

    requirements, sources = load_configuration([str(ROOT / "requirements")], [str(ROOT / "scenarios")])
    reqs = {r.id: r for r in requirements if r.active}
    jobs = []
    for label, scenario, seed, applies in _cases(sources):
        group = "detumbling" if scenario.flight_software.initial_mode == "detumble" else "pointing"
        calls = [(r.id, r.check.name, r.params) for r in reqs.values() if applies in r.cfg.scenarios]
        pairs = [(h, f) for f in FSW_PERIODS for h in TRUTH_STEPS if abs(f / h - round(f / h)) < 1e-9]
        for truth, fsw in pairs + [(DEFAULT, StepsCfg().flight_software)]:
            jobs.append((label, group, scenario, seed, calls, truth, fsw))
    jobs.sort(key=lambda j: j[5] or 1.0)  # finest (slowest) first, so the pool ends on short jobs
    load0 = os.getloadavg()
    w0 = time.perf_counter()
    with ProcessPoolExecutor(args.workers, initializer=warm_up) as pool:
        rows = [r for rs in pool.map(_run, jobs) for r in rs]
    wall = time.perf_counter() - w0
    df = _fractions(pd.DataFrame(rows), reqs)
    if args.csv is not None:
        df.to_csv(args.csv, index=False)

    default = StepsCfg()
    print(f"{len(jobs)} runs, {wall:.0f} s wall on {args.workers} workers; load average "
          f"{load0[0]:.1f} at start, {os.getloadavg()[0]:.1f} at end. 'default': the default steps "
          f"(truth {default.truth:g} s, {', '.join(f'{m} {h:g} s' for m, h in default.truth_by_mode.items())}; "
          f"period {default.flight_software:g} s)\n")
    truth = df[(df.study == "truth") & (df.fsw_s == 1.0)].copy()
    fsw = df[df.study == "fsw"].copy()
    for title, d, key, order in (
            (f"truth step against {min(TRUTH_STEPS):g} s, period 1 s", truth, "truth_s",
             [*TRUTH_STEPS[1:], DEFAULT]),
            (f"flight-software period against {min(FSW_PERIODS):g} s, truth step {min(TRUTH_STEPS):g} s", fsw,
             "fsw_s", list(FSW_PERIODS[1:]))):
        pivot = d.pivot_table(index=["group", "requirement"], columns=key, values="fraction", aggfunc="max")
        pivot = pivot[[c for c in order if c in pivot.columns]]
        pivot.columns = [_label(c) for c in pivot.columns]
        print(f"### Largest |change| / margin (within [{DENOMINATOR_FLOOR:g}, 1] x threshold) over the cases: {title}\n")
        print(_markdown(pivot.reset_index()))
        print()
    print("### Reference metrics and margins (truth step 0.05 s, period 1 s)\n")
    ref = truth[truth.truth_s == min(TRUTH_STEPS)]
    print(_markdown(ref[["requirement", "case", "unit", "reference", "margin"]].sort_values(["requirement", "case"])))
    print()
    cpu = df.drop_duplicates(["case", "truth_s", "fsw_s"]).pivot_table(index="case", columns=["fsw_s", "truth_s"],
                                                                         values="cpu_s", aggfunc="first")
    cpu.columns = [f"{f:g} / {_label(t)}" for f, t in cpu.columns]
    print("### CPU s per run (columns: period [s] / truth step)\n")
    print(_markdown(cpu.reset_index()))


if __name__ == "__main__":
    main()
