"""Cost of the report at the full profile's scale.

Run from the repository root:

* ``python benchmarks/bench_report.py [N]`` (default 852, the full profile's case count per
  scenario): writes a 2-minute variant of the tiny test scenario (tests/data/harness_scenarios)
  with N Monte Carlo cases and three requirements on it (one trivially met, one impossible, one
  whose threshold splits the cases, so every part of the report is built: groups, the
  failure-driver analysis with its permutations and scatter grid, the case table), runs them with
  ``gnbverify run`` and then times the report alone, rebuilt from the run folder (best of 2, the
  figures drawn by as many workers as this process has CPUs), and prints the size of each file.
* ``python benchmarks/bench_report.py --resume RUN_FOLDER [--code DIR ...] [--repeats 3]
  [--profile full]``: the serial part of a real run around its cases. A copy of a finished run
  folder (e.g. of ``gnbverify run requirements/ --profile full``) is resumed with nothing left to
  run, so what is timed is the start-up (imports), ``prepare`` (the plan, the life's epochs),
  reading the cases back and the report; wall and CPU seconds (this process's children: the
  command and its figure workers), best of ``--repeats``. Each ``--code DIR`` is a checkout whose
  ``gnbverify`` is put on ``PYTHONPATH`` (default: this one; ``python -P``, so that the working
  directory's own ``gnbverify`` does not come first); several are run interleaved, so
  that they share the machine's load. The copies are resumed from this directory under one
  path, so their reports can be compared with ``tools/same_report.py``.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

REQUIREMENTS = """\
requirements:
  - {id: BENCH-LOOSE-1, text: loose, level: shall, source: bench, method: analysis, check: pointing_error,
     params: {statistic: max, modes: [ACQUIRE, TRACK, REPOINT]}, threshold: 180 deg, scenarios: [bench]}
  - {id: BENCH-HARD-1, text: impossible, level: shall, source: bench, method: analysis, check: pointing_error,
     params: {statistic: max, modes: [ACQUIRE, TRACK, REPOINT]}, threshold: 0.0001 deg, scenarios: [bench]}
  - {id: BENCH-MID-1, text: splits the cases, level: shall, source: bench, method: analysis, check: pointing_error,
     params: {statistic: max, modes: [ACQUIRE, TRACK, REPOINT]}, threshold: 150 deg, scenarios: [bench]}
"""


def main(n: int) -> None:
    from gnbverify.cpus import default_workers
    from gnbverify.execution.harness import RunConfig, build, prepare
    from gnbverify.execution.store import RunFolder
    from gnbverify.reports import write_report

    scenario = (ROOT / "tests" / "data" / "harness_scenarios" / "tiny.yaml").read_text()
    scenario = scenario.replace("id: tiny_track", "id: bench").replace("duration: 20 min", "duration: 2 min")
    scenario = scenario.replace("{quick: 3, full: 5}", f"{{quick: {n}, full: {n}}}")
    scenario = scenario.replace("      dispersions:\n", "      dispersions:\n          - {path: orbit.raan, "
                                "distribution: uniform, low: 0 deg, high: 360 deg}\n")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "req").mkdir()
        (tmp / "scen").mkdir()
        (tmp / "req" / "r.yaml").write_text(REQUIREMENTS)
        (tmp / "scen" / "s.yaml").write_text(scenario)
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "gnbverify", "run", str(tmp / "req"), "--scenarios", str(tmp / "scen"),
                        "--out", str(tmp / "out"), "--quiet", "--keep-timeseries", "failing"], cwd=ROOT)
        print(f"{n} cases: whole run {time.perf_counter() - t0:.1f} s")
        folder = (tmp / "out" / "latest").resolve()
        cfg = RunConfig((str(tmp / "req"),), (str(tmp / "scen"),), str(folder.parent), resume=str(folder),
                        keep_timeseries="failing", workers=default_workers())
        plan = prepare(cfg)
        store = RunFolder(folder)
        best = float("inf")
        for _ in range(2):
            t0 = time.perf_counter()
            write_report(build(cfg, plan, store, store.manifest()))
            best = min(best, time.perf_counter() - t0)
        print(f"report alone (build + write_report), best of 2: {best:.1f} s")
        for name in ("traceability.html", "results.json", "cases.csv", "traceability.csv"):
            print(f"  {name}: {(folder / name).stat().st_size / 1e6:.2f} MB")


def resume(folder: Path, codes: list[Path], repeats: int, profile: str) -> None:
    """Time ``gnbverify run requirements/ --resume`` on copies of ``folder``, interleaved by code."""
    best: dict[Path, tuple[float, float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        for k in range(repeats):
            for code in codes:
                shutil.rmtree(out, ignore_errors=True)
                shutil.copytree(folder, out / folder.name, symlinks=True)
                load = os.getloadavg()[0]
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                t0 = time.perf_counter()
                subprocess.run([sys.executable, "-P", "-m", "gnbverify", "run", "requirements/", "--profile", profile,
                                "--out", str(out), "--resume", str(out / folder.name), "--quiet"], cwd=ROOT,
                               env={**os.environ, "PYTHONPATH": str(code)}, stdout=subprocess.DEVNULL)
                wall = time.perf_counter() - t0
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
                print(f"run {k + 1} {code}: {wall:.1f} s wall, {cpu:.1f} CPU s (load average before {load:.2f})")
                w, c = best.get(code, (float("inf"), float("inf")))
                best[code] = (min(w, wall), min(c, cpu))
    for code, (w, c) in best.items():
        print(f"best of {repeats} {code}: {w:.1f} s wall, {c:.1f} CPU s")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("cases", nargs="?", type=int, default=852)
    parser.add_argument("--resume", type=Path, help="a finished run folder to resume (copies of it)")
    parser.add_argument("--code", type=Path, action="append", help="a checkout to time (repeatable; default this one)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--profile", default="full")
    args = parser.parse_args()
    if args.resume is not None:
        resume(args.resume.resolve(), [c.resolve() for c in args.code or [ROOT]], args.repeats, args.profile)
    else:
        main(args.cases)
