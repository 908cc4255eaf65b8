"""Speed of the full closed loop: simulated seconds per wall-clock second, one case, one core.

Run: ``python benchmarks/bench_closed_loop.py``. Every truth model on (J2, drag, SRP, Moon;
gravity-gradient, drag, SRP and residual-dipole torques), the scenarios' steps (the defaults:
RK4 at 0.5 s, 0.1 s while detumbling; 1 Hz flight software) (sensors, TRIAD/QUEST, rates and filter, mode logic, control). The shipped paper
scenarios are run once to compile (or load numba's cache), then timed best of three; the
build (catalogue index, noise draws) is timed separately.
"""

from __future__ import annotations

import time
from pathlib import Path

from gnbverify.config.scenario import load_scenario_file
from gnbverify.simulation.build import build_case
from gnbverify.simulation.run import run_case

ROOT = Path(__file__).resolve().parents[1]
CASES = ("paper_detumble", "paper_track_alpha_circini", "paper_repoint_tania_australis")


def main() -> None:
    print(f"{'scenario':<32} {'sim s':>8} {'log step':>9} {'build s':>8} {'run s':>7} {'sim s / wall s':>15}")
    for name in CASES:
        scenario = load_scenario_file(ROOT / "scenarios" / f"{name}.yaml")[0]
        run_case(build_case(scenario, 0))  # compile / load the cache
        best_run, best_build = float("inf"), float("inf")
        for _ in range(3):
            w = time.perf_counter()
            case = build_case(scenario, 0)
            w1 = time.perf_counter()
            run_case(case)
            w2 = time.perf_counter()
            best_build, best_run = min(best_build, w1 - w), min(best_run, w2 - w1)
        print(f"{scenario.id:<32} {scenario.duration:>8.0f} {scenario.steps.log:>8.0f}s {best_build:>8.2f} "
              f"{best_run:>7.2f} {scenario.duration / best_run:>15,.0f}")


if __name__ == "__main__":
    main()
