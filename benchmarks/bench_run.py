"""Wall time of ``gnbverify run requirements/`` per profile, as a user runs it.

Run from the repository root: ``python benchmarks/bench_run.py [quick|full|sensitivity ...]``
(default: quick). Each profile runs once as a subprocess (``--quiet``, all CPUs, reports into a temporary
folder) and the script prints the wall time, the number of cases, the simulated seconds per wall
second over the run and the verdict per requirement. The numba cache is warmed first by a
one-case run, so the times are those of a user with the cache in place.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(profile: str, out: Path, *extra: str) -> tuple[float, int]:
    """(wall time [s], exit code) of one ``gnbverify run``."""
    cmd = [sys.executable, "-m", "gnbverify", "run", "requirements/", "--profile", profile, "--out", str(out),
           "--quiet", *extra]
    t0 = time.perf_counter()
    code = subprocess.run(cmd, cwd=ROOT).returncode
    return time.perf_counter() - t0, code


def main(profiles: list[str]) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        run("quick", Path(tmp) / "warm", "--case", "pointing_mc/0", "--workers", "1")
        for profile in profiles:
            out = Path(tmp) / profile
            wall, code = run(profile, out)
            results = json.loads((out / "latest" / "results.json").read_text())
            # every case of the run folder (the sensitivity profile's variants too)
            cases = [json.loads(line) for line in (out / "latest" / "cases.jsonl").read_text().splitlines()]
            simulated = sum(float(c["simulated_s"]) for c in cases)
            print(f"profile {profile}: {wall:.1f} s wall, {len(cases)} cases, exit code {code}, "
                  f"{simulated / wall:,.0f} simulated s per wall s (all workers)")
            for r in results["requirements"]:
                print(f"  {r['verdict']:<13} {r['id']:<14} worst {r['worst']} {r['unit']}  margin {r['margin']}  "
                      f"[{r['cases_failed']}/{r['cases_run']} failed]")
            for s in results.get("sensitivity", {}).get("summary", []):
                print(f"  sensitivity: {s['requirement']:<14} {s['statement']}")


if __name__ == "__main__":
    main(sys.argv[1:] or ["quick"])
