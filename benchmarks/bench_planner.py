"""Cost of the target planner per case, against the case itself.

Run: ``python benchmarks/bench_planner.py [N] [--blas-threads K]``. For the first ``N`` (default 12) full-profile
draws of ``multi_target_mc`` (their node and phase spread over the circle), one core: the
planner (:func:`gnbverify.simulation.build.planned_schedule`: the ground's geometry, the roll law
per target and orbit, observability, the search, the holds), the time of its roll-law calls alone
(the per-slot cost a fixed schedule pays too), the whole build of the case, and the compiled loop.
Everything is run once first (numba compiles or loads its cache), then timed best of three. The
planner is timed in wall and in CPU seconds of the process (all its threads): with
``--blas-threads K`` BLAS runs on K threads (threadpoolctl; a worker runs on one,
``gnbverify.execution.runner.single_thread_blas``), and the CPU time shows what OpenBLAS's
spinning threads cost besides the wall time.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from gnbverify.control import pointing
from gnbverify.execution.plan import make_case
from gnbverify.execution.scenarios import load_scenarios
from gnbverify.simulation import build
from gnbverify.simulation.run import run_case

ROOT = Path(__file__).resolve().parents[1]


def main(n: int, blas_threads: int | None = None) -> None:
    if blas_threads is not None:
        threadpool_limits(blas_threads, user_api="blas")
    source = load_scenarios([ROOT / "scenarios"])["multi_target_mc"]
    law_time = [0.0]
    law = pointing.sun_earth_avoiding_quaternion

    def timed_law(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            return law(*args, **kwargs)
        finally:
            law_time[0] += time.perf_counter() - t0

    pointing.sun_earth_avoiding_quaternion = timed_law
    rows = []
    for i in range(n):
        spec, scenario = make_case(source, i, "full")
        case = build.build_case(scenario, spec.seed)
        r0, v0 = build.initial_orbit(scenario)
        element_set = build.ground_element_set(scenario, case.spacecraft, r0, v0)
        run_case(case)
        best = {"plan": np.inf, "plan_cpu": np.inf, "law": np.inf, "build": np.inf, "loop": np.inf}
        for _ in range(3):
            law_time[0] = 0.0
            t0, c0 = time.perf_counter(), time.process_time()
            plan = build.planned_schedule(scenario, case.star_tracker, case.fsw.boresight_body, element_set,
                                          case.orbit_period)
            t1, c1 = time.perf_counter(), time.process_time()
            best["plan"], best["law"] = min(best["plan"], t1 - t0), min(best["law"], law_time[0])
            best["plan_cpu"] = min(best["plan_cpu"], c1 - c0)
            t0 = time.perf_counter()
            case = build.build_case(scenario, spec.seed)
            t1 = time.perf_counter()
            run_case(case)
            t2 = time.perf_counter()
            best["build"], best["loop"] = min(best["build"], t1 - t0), min(best["loop"], t2 - t1)
        rows.append((i, len(plan.slots), sum(s.hold for s in plan.slots), best))
        print(f"case {i:3d}: {len(plan.slots):2d} slots ({rows[-1][2]} holds), planner {best['plan']:.3f} s "
              f"({best['plan_cpu']:.3f} CPU s) "
              f"(roll law {best['law']:.3f} s), build {best['build']:.3f} s, loop {best['loop']:.3f} s", flush=True)
    med = {k: float(np.median([r[3][k] for r in rows])) for k in ("plan", "plan_cpu", "law", "build", "loop")}
    print(f"median over {n} cases: planner {med['plan']:.3f} s ({med['plan_cpu']:.3f} CPU s; roll law "
          f"{med['law']:.3f} s), build {med['build']:.3f} s, "
          f"loop {med['loop']:.3f} s; planner / (build + loop) = {med['plan'] / (med['build'] + med['loop']):.0%}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("n", nargs="?", type=int, default=12, help="cases (default 12)")
    parser.add_argument("--blas-threads", type=int, default=None, help="BLAS threads (default: BLAS's own)")
    args = parser.parse_args()
    main(args.n, args.blas_threads)
