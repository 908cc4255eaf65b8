"""CPU time per case of what follows the closed loop: the time series, the checks, their series.

    python benchmarks/bench_post_loop.py [SCENARIO_ID] [CASES] [REPEATS]   # default pointing_mc 10 7
    python benchmarks/bench_post_loop.py pointing_mc 20 3 --whole          # the whole case, loop included

Cases 0..CASES-1 of the full profile go through ``gnbverify.execution.runner.run_case`` with
the requirements' checks, as a worker runs them. By default each case's model and closed loop
are run once and then replayed (``simulation.run.build_case`` and ``run_case`` memoised per
case), so the figure is the CPU time of everything else ``run_case`` does: the result's tables,
the read-back of the built parameters, every check's metric, companions and plotted series with
their shading. ``--whole`` times whole cases instead (build and loop included). Prints the
median and the smallest of REPEATS passes over the cases, in ms of CPU time per case.
"""

from __future__ import annotations

import argparse
import gc
import time

from gnbverify.execution import harness
from gnbverify.execution.plan import make_case
from gnbverify.execution.runner import run_case, warm_up
from gnbverify.simulation import run as simulation_run


def _memoise() -> None:
    build, loop = simulation_run.build_case, simulation_run.run_case
    models: dict = {}
    outputs: dict = {}

    def build_once(scenario, seed):
        key = (scenario.id, seed)
        if key not in models:
            models[key] = build(scenario, seed)
        return models[key]

    def loop_once(model, progress=False):
        if id(model) not in outputs:
            outputs[id(model)] = loop(model, progress=progress)
        return outputs[id(model)]

    simulation_run.build_case, simulation_run.run_case = build_once, loop_once


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario", nargs="?", default="pointing_mc")
    ap.add_argument("cases", nargs="?", type=int, default=10)
    ap.add_argument("repeats", nargs="?", type=int, default=7)
    ap.add_argument("--whole", action="store_true", help="time whole cases (build and loop included)")
    args = ap.parse_args()
    plan = harness.prepare(harness.RunConfig(paths=("requirements/",), profile="full"), lifetime=False)
    calls = plan.calls[args.scenario]
    jobs = [make_case(plan.sources[args.scenario], i, "full") for i in range(args.cases)]
    warm_up()
    if not args.whole:
        _memoise()
    for spec, scenario in jobs:  # compiles, fills numba's and the memo's caches
        run_case(spec, scenario, calls)
    per_case = []
    for _ in range(args.repeats):
        gc.collect()
        t0 = time.process_time()
        for spec, scenario in jobs:
            run_case(spec, scenario, calls)
        per_case.append((time.process_time() - t0) / len(jobs))
    per_case.sort()
    what = "whole case" if args.whole else "after the loop"
    print(f"{args.scenario}, {what}: {1e3 * per_case[len(per_case) // 2]:.2f} ms CPU per case (median of "
          f"{args.repeats} passes over {len(jobs)} cases; smallest {1e3 * per_case[0]:.2f} ms)")


if __name__ == "__main__":
    main()
