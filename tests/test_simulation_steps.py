"""The truth step per flight-software mode (issue 12: the convergence study sets the steps).

``steps.truth_by_mode`` gives a mode its own RK4 step; the step changes only at a tick, where the
commands change, so a case that stays in one mode is the same, bit for bit, as a case at that
mode's step everywhere. Inside the closed loop the truth integration error at the default step
is far below anything a requirement resolves (README, "Numerical convergence").
"""

from __future__ import annotations

import numpy as np
import pytest

from gnbverify.config.scenario import Scenario, StepsCfg
from gnbverify.simulation import simulate

BASE = dict(epoch="2026-03-20T12:00:00Z", orbit={"raan": "337.5 deg"})


def _track(**steps) -> Scenario:
    """Ten minutes of slewing to and holding Alpha Circini, star tracker running, a row per tick."""
    return Scenario(**BASE, id="steps", duration="10 min", initial={"quaternion": [0, 0, 0, 1]},
                    sensors={"star_tracker": {"startup_time": "0 s"}}, flight_software={"initial_mode": "acquire"},
                    targets=[{"name": "Alpha Circini"}], steps={"log": "1 s", **steps})


def test_default_steps():
    s = StepsCfg()
    assert (s.truth, s.flight_software) == (0.5, 1.0)
    assert s.truth_step("detumble") == pytest.approx(0.1) and s.truth_step("track") == 0.5


def test_step_of_the_mode_the_case_is_in():
    """A case that never leaves ACQUIRE/TRACK ignores the DETUMBLE step; one that starts in
    DETUMBLE takes the DETUMBLE step until it leaves it, then the other one."""
    per_mode = simulate(_track(truth="0.5 s", truth_by_mode={"detumble": "0.1 s"})).timeseries
    uniform = simulate(_track(truth="0.5 s", truth_by_mode={})).timeseries
    assert set(per_mode["mode"]) <= {"ACQUIRE", "TRACK"}
    assert np.array_equal(per_mode.filter(like="q_true").to_numpy(), uniform.filter(like="q_true").to_numpy())

    tumble = dict(id="det", duration="20 min", initial={"rate": ["0.3 deg/s", "-0.2 deg/s", "0.2 deg/s"]},
                  sensors={"star_tracker": {"startup_time": "0 s"}}, targets=[{"name": "Alpha Circini"}],
                  flight_software={"initial_mode": "detumble", "detumble_exit_hold": "10 s"})
    runs = {name: simulate(Scenario(**BASE, **tumble, steps={"log": "1 s", **st})).timeseries
            for name, st in (("mixed", {"truth": "0.5 s", "truth_by_mode": {"detumble": "0.1 s"}}),
                             ("fine", {"truth": "0.1 s", "truth_by_mode": {}}))}
    mode = np.asarray(runs["mixed"]["mode"], dtype=str)
    left = int(np.argmax(mode != "DETUMBLE"))
    assert 0 < left < len(mode) - 10  # it detumbles (about 6 min), then leaves DETUMBLE
    w = {k: v.filter(like="omega_true").to_numpy() for k, v in runs.items()}
    # identical while both detumble at 0.1 s (the row is logged before the tick's integration)
    assert np.array_equal(w["mixed"][: left + 1], w["fine"][: left + 1])
    assert not np.array_equal(w["mixed"][left + 2 :], w["fine"][left + 2 :])  # then 0.5 s against 0.1 s


def test_truth_integration_error_in_the_loop_is_tiny_and_converges():
    """The true attitude along the same closed-loop case (same noise draws, same tick times) at
    truth steps h = 0.5, 0.25, 0.125 s against 1/16 s. RK4 alone is fourth order (error / 16 per
    halving); the loop keeps parts of lower order: the field is interpolated linearly over each
    step (second order, :func:`gnbverify.dynamics.truth.integrate_nb`) and the wheel limit is
    re-evaluated per step, so the test asks for at least second order (/ 4 per halving; measured
    /9 and /6). The size matters most: at the 0.5 s default the attitude is off by ~1e-9 rad
    (0.0002 arcsec) after 10 min, against a 10 arcsec knowledge requirement."""
    q = {h: simulate(_track(truth=f"{h} s", truth_by_mode={})).timeseries.filter(like="q_true").to_numpy()
         for h in (0.5, 0.25, 0.125, 0.0625)}
    ref = q[0.0625]

    def err(h: float) -> float:  # ~ the attitude error angle / 2 [rad], sign of q ignored
        d = np.minimum(np.linalg.norm(q[h] - ref, axis=1), np.linalg.norm(q[h] + ref, axis=1))
        return float(np.max(d))

    e = [err(h) for h in (0.5, 0.25, 0.125)]
    assert e[0] < 1e-8
    for coarse, fine in zip(e, e[1:]):
        assert coarse / fine > 4.0, e
