"""Per-case set-up shared across cases (issue 12, speed): the shortcuts change no number.

The star tracker's onboard catalogue and sky index are built once per (catalogue, magnitude
limit, separation, field of view, cells) and shared by every case
(:func:`gnbverify.sensors.star_tracker.onboard_catalog`); a case built on the shared index must
give the same results, bit for bit, as one built on its own.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gnbverify.config.scenario import Scenario
from gnbverify.sensors import star_tracker as st_module
from gnbverify.sensors.catalog import load_catalog
from gnbverify.sensors.star_tracker import SkyIndex, StarTracker, StarTrackerParams
from gnbverify.simulation import simulate


def test_shared_index_is_the_one_a_case_would_build():
    p = StarTrackerParams()
    a, b = StarTracker(p, seed=1), StarTracker(p, seed=2)
    assert a.index is b.index  # shared
    own = StarTracker(p, seed=1, catalog=load_catalog(p.catalog))  # an explicit catalogue builds its own
    assert own.index is not a.index
    for name in ("star_eci", "cell_start", "cell_stars"):
        assert np.array_equal(getattr(own.index, name), getattr(a.index, name)), name
    assert np.array_equal(own.catalog.hr, a.catalog.hr)
    # a different field of view is another index, not the cached one
    wide = StarTracker(StarTrackerParams(fov=np.radians(40.0)), seed=1)
    assert wide.index is not a.index and wide.index.half_angle == np.radians(20.0)
    fresh = SkyIndex.build(wide.catalog.unit_vectors_eci, np.radians(20.0), p.index_cells_per_face)
    assert np.array_equal(fresh.cell_stars, wide.index.cell_stars)


def test_case_on_the_shared_index_is_bit_identical(monkeypatch):
    """The same case with the index built for it (the code before the cache) and with the shared
    one: every logged number, event and per-mode extreme identical."""
    s = Scenario(id="cache", epoch="2026-03-20T12:00:00Z", duration="12 min", orbit={"raan": "337.5 deg"},
                 initial={"quaternion": [0, 0, 0, 1], "rate": ["0.1 deg/s", "-0.05 deg/s", "0.05 deg/s"]},
                 sensors={"star_tracker": {"startup_time": "0 s"}}, flight_software={"initial_mode": "acquire"},
                 steps={"log": "1 s"}, targets=[{"name": "Alpha Circini"}])
    shared = simulate(s, case=3)
    monkeypatch.setattr(st_module, "onboard_catalog", st_module.onboard_catalog.__wrapped__)  # uncached
    own = simulate(s, case=3)
    assert (shared.timeseries["st_status"] == "OK").any()  # the index was used
    pd.testing.assert_frame_equal(shared.timeseries, own.timeseries, check_exact=True)
    pd.testing.assert_frame_equal(shared.events, own.events, check_exact=True)
    pd.testing.assert_frame_equal(shared.peaks, own.peaks, check_exact=True)


def test_cached_unit_conversion_gives_the_same_scenario_and_errors(monkeypatch):
    """A case's scenario is validated again from its YAML (so a drawn value is checked like a
    written one); the quantity strings' conversion to SI is cached. The same case's scenario with
    and without the cache is equal field for field, and a bad string is refused every time."""
    from pathlib import Path

    import pytest

    from gnbverify.config import units
    from gnbverify.execution.plan import case_scenario, case_spec
    from gnbverify.execution.scenarios import load_scenarios

    root = Path(__file__).resolve().parents[1]
    source = load_scenarios([root / "scenarios"])["pointing_mc"]
    spec = case_spec(source, 5, "full")
    cached = case_scenario(source, spec)
    monkeypatch.setattr(units, "_string_to_si", units._string_to_si.__wrapped__)
    assert case_scenario(source, spec).model_dump() == cached.model_dump()
    monkeypatch.undo()
    for _ in range(2):
        with pytest.raises(units.UnitError, match="not an angle"):
            units.to_si("3 m", "angle")


def _blas_threads() -> list[int]:
    from threadpoolctl import threadpool_info

    return sorted(i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas")


def test_a_worker_task_runs_blas_on_one_thread():
    """A worker runs its case with every BLAS library on one thread
    (:func:`gnbverify.execution.runner.single_thread_blas`): OpenBLAS's own threads would spin
    against the other workers. Checked in a fresh process (this checkout's package) that has
    first given BLAS two threads (which OpenBLAS accepts on one core too), so that the test fails
    without the limit on any machine."""
    import json
    import subprocess
    import sys

    code = """
import json
import numpy, scipy.linalg
from threadpoolctl import threadpool_info, threadpool_limits
threadpool_limits(2, user_api="blas")
from gnbverify.config.scenario import Scenario
from gnbverify.execution.plan import CaseSpec
from gnbverify.execution.runner import work
def threads():
    return sorted(i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas")
before = threads()
sc = Scenario.model_validate({"id": "blas", "epoch": "2024-03-20T00:00:00", "duration": "5 s",
                              "targets": [{"name": "Alpha Circini"}]})
out = work(CaseSpec("blas", 0, 0, 0, 0, 0, {}, {}), sc, [])
print(json.dumps({"error": out.error, "before": before, "after": threads()}))
"""
    root = Path(__file__).resolve().parents[1]
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600, cwd=root,
                         env={**os.environ, "PYTHONPATH": str(root)})
    assert res.returncode == 0, res.stderr
    got = json.loads(res.stdout.strip().splitlines()[-1])
    assert got["before"], "threadpoolctl sees no BLAS library (too old for scipy-openblas?)"
    if 2 not in got["before"]:
        pytest.skip(f"this BLAS cannot be given two threads ({got['before']}): nothing to limit")
    assert got["error"] is None
    assert got["after"] and set(got["after"]) == {1}, got


def test_a_two_target_case_is_the_same_with_one_or_two_blas_threads():
    """The limit changes how BLAS splits a product among threads, and for the products a case
    makes that changes no number: OpenBLAS splits the outputs among threads, not the sums, and the
    one product large enough to be split (the planner's nutation series, ``(2113, 5) @ (5, 63)``)
    sums 5 terms. A long sum would differ in the last bits. So one two-target case (planner,
    closed loop, checks' inputs) at two BLAS threads and at one: every logged number, event and
    slot identical. (``simulate`` and the Python API run without the limit; a worker with it.)"""
    from threadpoolctl import threadpool_limits

    from gnbverify.execution.scenarios import load_scenarios

    root = Path(__file__).resolve().parents[1]
    sc = load_scenarios([root / "scenarios"])["multi_target_mc"].scenario
    runs = []
    for n in (2, 1):
        with threadpool_limits(n, user_api="blas"):
            if n == 2 and 2 not in _blas_threads():
                pytest.skip("this BLAS cannot be given two threads")
            runs.append(simulate(sc, case=0, seed=7))
    a, b = runs
    pd.testing.assert_frame_equal(a.timeseries, b.timeseries, check_exact=True)
    pd.testing.assert_frame_equal(a.events, b.events, check_exact=True)
    pd.testing.assert_frame_equal(a.peaks, b.peaks, check_exact=True)
    pd.testing.assert_frame_equal(a.schedule, b.schedule, check_exact=True)
    assert len(a.schedule) >= 2  # the planner ran and planned more than one slot
