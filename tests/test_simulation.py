"""The closed-loop simulation: detumbling physics, tracking on estimates, saturation, modes, CLI."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gnbverify.config.scenario import Scenario, load_scenario_file
from gnbverify.simulation import simulate
from gnbverify.simulation.build import build_case
from gnbverify.simulation.modes import REASON_TEXT, Reason

ROOT = Path(__file__).resolve().parents[1]
EPOCH = "2026-03-20T12:00:00Z"
BASE = dict(epoch=EPOCH, orbit={"raan": "337.5 deg"})


IDEAL_WHEELS = {"wheel_coulomb_friction": "0 mNm", "wheel_viscous_friction": "0 N m s", "wheel_torque_scale_sigma": 0,
                "wheel_misalignment_sigma": "0 deg"}
"""Wheels without friction or torque errors, for tests of one other effect in the loop."""


def scenario(**kw) -> Scenario:
    return Scenario(**{**BASE, **kw})


@pytest.mark.parametrize("axis", [[1, 1, 1], [1, -0.3, 0.2], [-0.2, 0.1, 1.0]])
def test_detumble_from_60_deg_s_is_physical(axis):
    """Momentum falls overall, the dipole stays within what coils driven at 0.12 A m^2 per axis
    can give through the case's dipole matrix (scale factors, misalignment), and the time to
    halve the momentum is never shorter than the bound |dH| / (|m|max |B|max)."""
    w = 60.0 * np.asarray(axis) / np.linalg.norm(axis)
    s = scenario(id="det", duration="5 h", initial={"rate": [f"{x} deg/s" for x in w]})
    ts = simulate(s, seed=3).timeseries
    h = ts["h_body_Nms"].to_numpy()
    assert h[-1] < 0.5 * h[0]
    dip = ts[["dipole_x_Am2", "dipole_y_Am2", "dipole_z_Am2"]].to_numpy()
    m = build_case(s, seed=3).truth.params["dipole_matrix"]
    per_axis = 0.12 * np.sum(np.abs(m), axis=1)  # |(M c)_i| <= sum_j |M_ij| 0.12 for |c_j| <= 0.12
    assert np.all(np.max(np.abs(dip), axis=0) <= per_axis + 1e-12)
    # physical bound: |dH/dt| <= |m| |B| <= |M| sqrt(3) m_max B_max
    t_half = ts["t_s"].to_numpy()[np.argmax(h < 0.5 * h[0])]
    bound = 0.5 * h[0] / (np.linalg.norm(per_axis) * ts["b_field_uT"].max() * 1e-6)
    assert t_half >= bound


def test_tracking_runs_on_estimates_not_truth():
    """A 0.5 deg star-tracker misalignment is invisible to the flight software: the control
    drives the *estimated* error to zero, so the true pointing error equals the knowledge error
    (ideal wheels here: their friction and torque errors would add a control error of their own)."""
    s = scenario(
        id="mis", duration="40 min", initial={"quaternion": [0, 0, 0, 1]}, steps={"log": "1 s"}, spacecraft=IDEAL_WHEELS,
        sensors={"star_tracker": {"startup_time": "0 s", "misalignment_sigma": "0.5 deg"}},
        flight_software={"initial_mode": "acquire"}, targets=[{"name": "Alpha Circini"}],
    )
    ts = simulate(s, seed=1).timeseries
    track = ts[(ts["mode"] == "TRACK") & (ts["ad_source"] == "QUEST")]
    assert len(track) > 300
    cross = np.median(track["knowledge_cross_arcsec"]) / 3600
    point = np.median(track["pointing_error_deg"])
    assert cross > 0.2  # the misalignment is really there
    assert point == pytest.approx(cross, rel=0.1)


def test_wheel_saturation_is_shown_not_exceeded():
    """With a 0.2 mNms wheel limit a large slew saturates the wheels: the log shows |h| pinned at
    the limit and never above it."""
    s = scenario(
        id="sat", duration="20 min", spacecraft={"wheel_momentum_max": "0.2 mNms"}, steps={"log": "1 s"},
        sensors={"star_tracker": {"startup_time": "0 s"}}, flight_software={"initial_mode": "acquire"},
        targets=[{"name": "Alpha Circini"}],
    )
    ts = simulate(s).timeseries
    h = ts["h_wheel_max_Nms"].to_numpy()
    assert np.max(h) <= 0.2e-3 * (1 + 1e-12)
    # pinned: within what the bearing friction (2 uNm) takes off a saturated wheel in one 1 s tick
    assert np.mean(h >= 0.2e-3 - 2e-6 * 1.0) > 0.05


def test_mode_transitions_and_their_reasons():
    s = load_scenario_file(ROOT / "scenarios" / "paper_repoint_tania_australis.yaml")[0]
    ev = simulate(s).events
    pairs = list(zip(ev["from_mode"], ev["to_mode"]))
    on_target = REASON_TEXT[Reason.ON_TARGET]
    assert pairs[0] == ("ACQUIRE", "TRACK") and ev["reason"].iloc[0] == on_target
    k = pairs.index(("TRACK", "REPOINT"))
    assert ev["t_s"].iloc[k] == pytest.approx(45 * 60)  # the schedule
    assert "scheduled" in ev["reason"].iloc[k]
    assert pairs[k + 1] == ("REPOINT", "TRACK") and ev["reason"].iloc[k + 1] == on_target
    lost = ev[(ev["from_mode"] == "TRACK") & (ev["to_mode"] == "ACQUIRE")]
    assert len(lost) >= 1  # this case loses its target (the tracker is blinded, the estimate drifts)
    assert (lost["reason"] == REASON_TEXT[Reason.LOST]).all()


def test_safe_hold_on_a_rate_above_the_limit_then_recovery():
    """45 deg/s is more momentum (35 mNms) than a 30 mNms wheel can absorb: safe hold, detumble."""
    s = scenario(
        id="safe", duration="8 h", initial={"rate": ["45 deg/s", "0 deg/s", "0 deg/s"]},
        flight_software={"initial_mode": "acquire"}, targets=[{"name": "Alpha Circini"}],
    )
    ev = simulate(s).events
    assert ev["to_mode"].iloc[0] == "SAFE_HOLD" and "safe-hold" in ev["reason"].iloc[0]
    assert ev["t_s"].iloc[0] >= 10.0  # the persistence time
    assert "ACQUIRE" in set(ev["to_mode"])  # detumbled again and went back to the target


def test_a_case_is_reproducible_from_its_seed():
    s = scenario(id="rep", duration="10 min", sensors={"star_tracker": {"startup_time": "0 s"}},
                 flight_software={"initial_mode": "acquire"}, targets=[{"name": "Alpha Circini"}])
    a, b, c = simulate(s, seed=7), simulate(s, seed=7), simulate(s, seed=8)
    assert a.timeseries.equals(b.timeseries)
    assert not a.timeseries["knowledge_error_arcsec"].equals(c.timeseries["knowledge_error_arcsec"])


def test_built_parameters_read_back_the_scenario():
    s = scenario(id="b", duration="1 min", spacecraft={"mass": "7.5 kg"}, initial={"rate": ["1 deg/s", "0 deg/s", "0 deg/s"]})
    p = simulate(s).parameters_built
    assert p["spacecraft.mass"] == pytest.approx(7.5)
    assert p["initial.rate"] == pytest.approx((np.radians(1.0), 0.0, 0.0))
    assert p["orbit.inclination"] == pytest.approx(np.radians(97.73), abs=1e-9)
    assert p["orbit.period"] == pytest.approx(98.18 * 60, rel=1e-9)
    assert p["sensors.star_tracker.fov"] == pytest.approx(np.radians(30.0))


@pytest.mark.parametrize("name", ["paper_detumble", "paper_track_alpha_circini", "paper_repoint_tania_australis"])
def test_paper_scenarios_run_from_the_cli(name, tmp_path):
    out = tmp_path / name
    proc = subprocess.run(
        [sys.executable, "-m", "gnbverify", "simulate", str(ROOT / "scenarios" / f"{name}.yaml"), "--out", str(out), "--quiet"],
        capture_output=True, text=True, cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    files = {p.name for p in out.iterdir()}
    assert {"timeseries.csv", "events.csv", "schedule.csv", "angular_velocity.png", "dipole.png", "control_torque.png",
            "wheel_momentum.png"} <= files
    if name != "paper_detumble":
        assert {"pointing_accuracy.png", "attitude_error.png"} <= files


def test_cli_rejects_a_bad_scenario(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("id: x\nepoch: 2026-03-20T12:00:00Z\nduration: 10 arcsec\n")
    proc = subprocess.run([sys.executable, "-m", "gnbverify", "simulate", str(bad)], capture_output=True, text=True)
    assert proc.returncode == 2
    assert "bad.yaml:3" in proc.stderr and "duration" in proc.stderr and "is not a time" in proc.stderr


def test_mekf_estimator_beats_single_frame_quest_in_the_loop():
    """The MEKF (beyond the paper) filters the star-tracker noise: a smaller knowledge error than
    the paper's per-tick QUEST while tracking."""
    base = dict(id="est", duration="40 min", steps={"log": "1 s"}, sensors={"star_tracker": {"startup_time": "0 s"}},
                targets=[{"name": "Alpha Circini"}], spacecraft=IDEAL_WHEELS)  # the MEKF's torque model exact
    med = {}
    for est in ("paper", "mekf"):
        s = scenario(**base, flight_software={"initial_mode": "acquire", "estimator": est})
        ts = simulate(s, seed=2).timeseries
        q = ts[(ts["mode"] == "TRACK") & (ts["ad_source"] == "QUEST")]
        assert len(q) > 300
        med[est] = q["knowledge_error_arcsec"].median()
    assert med["mekf"] < 0.7 * med["paper"]


def test_a_pyramid_of_four_wheels_tracks_too():
    """eq. (hrwd) with the 3 x 4 distribution matrix of a pyramid at the magic angle."""
    b = np.arccos(1 / np.sqrt(3))
    axes = [[np.sin(b) * np.cos(a), np.sin(b) * np.sin(a), np.cos(b)] for a in np.radians([45, 135, 225, 315])]
    s = scenario(id="pyr", duration="30 min", steps={"log": "1 s"}, spacecraft={"wheel_axes": axes},
                 initial={"wheel_momentum": ["0 mNms"] * 4}, sensors={"star_tracker": {"startup_time": "0 s"}},
                 flight_software={"initial_mode": "acquire"}, targets=[{"name": "Alpha Circini"}])
    r = simulate(s)
    assert {f"h_wheel_{j}_Nms" for j in range(1, 5)} <= set(r.timeseries.columns)
    assert "TRACK" in set(r.events["to_mode"])
    np.testing.assert_allclose(r.parameters_built["spacecraft.wheel_axes"], axes, atol=1e-12)


def test_wheel_momentum_count_must_match_the_wheels():
    with pytest.raises(ValueError, match="4 wheels"):
        scenario(id="x", duration="1 min", spacecraft={"wheel_axes": [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]]})


def _paper_metrics(name: str) -> dict[str, float]:
    ts = simulate(load_scenario_file(ROOT / "scenarios" / f"{name}.yaml")[0]).timeseries
    track = ts["mode"] == "TRACK"
    h, t = ts["h_body_Nms"].to_numpy(), ts["t_s"].to_numpy()
    above = np.flatnonzero(h > 3e-3)
    out = {"track_fraction": float(track.mean()), "wheel_peak_mNms": float(ts["h_wheel_max_Nms"].max() * 1e3),
           "detumbled_after_h": float(t[above[-1] + 1] / 3600) if above.size else 0.0}
    if track.any():
        pe = ts.loc[track, "pointing_error_deg"]
        out.update(pointing_rms_deg=float(np.sqrt(np.mean(pe**2))), pointing_max_deg=float(pe.max()),
                   knowledge_p9973_arcsec=float(np.percentile(ts.loc[track, "knowledge_error_arcsec"], 99.73)))
    return out


# The paper scenarios' metrics, pinned. A change of models or laws changes them on purpose:
# update the numbers and say why in the commit. History: issue 8 (named records) pinned them;
# issue 9: the 10 % magnetometer duty cycle, B-dot while the rate is not measured and the onboard
# TLE orbit moved the paper detumble from 3.08 h to 3.93 h; the full IGRF as the true field (the
# dipole stays on board) made the TRIAD phases ~7x worse (TRACK RMS 0.19 -> 1.55 deg on Alpha
# Circini); then the split Earth exclusion, the sun_earth_avoiding roll, aberration, and TRACK
# entered on star-tracker attitudes only: TRACK no longer holds dead-reckoned spells 30-170 deg
# off (Alpha Circini's TRACK RMS 1.55 -> 0.03 deg); blind B-dot switched on the field's own
# turning rate and low-passed (detumble 3.96 -> 3.91 h). Issue 10's dispersion catalogue: 2 uNm
# of uncompensated wheel friction (and the per-case wheel, torquer and sensor errors) leave the
# PD law a standing error of c / k_p ~ 0.24 deg (TRACK RMS 0.03 -> 0.22 deg on both targets);
# idle rotors dragged by the tumbling body read 0.05 mNms in detumbling. The tolerance is not the
# model's accuracy: the closed loop amplifies last-bit differences (another CPU's floating-point
# contraction) at its thresholds, and 1 % covers that. Issue 12's default truth step of 0.5 s
# outside DETUMBLE (0.1 s before) moved none of them by more than 1.2e-5 (relative): within their
# five digits, so they stay (benchmarks/convergence.py: at most 1.3e-5 of any margin).
PINNED = {
    "paper_detumble": {"track_fraction": 0.0, "wheel_peak_mNms": 0.04822, "detumbled_after_h": 3.55},
    "paper_track_alpha_circini": {"track_fraction": 0.28392, "wheel_peak_mNms": 0.56446, "detumbled_after_h": 0.0,
                                  "pointing_rms_deg": 0.31579, "pointing_max_deg": 0.36378,
                                  "knowledge_p9973_arcsec": 467.43},
    "paper_repoint_tania_australis": {"track_fraction": 0.77367, "wheel_peak_mNms": 0.53867, "detumbled_after_h": 0.0,
                                      "pointing_rms_deg": 0.21266, "pointing_max_deg": 0.32338,
                                      "knowledge_p9973_arcsec": 438.31},
}


@pytest.mark.parametrize("name", sorted(PINNED))
def test_paper_scenario_metrics_are_pinned(name):
    got = _paper_metrics(name)
    assert set(got) == set(PINNED[name])
    for key, want in PINNED[name].items():
        assert got[key] == pytest.approx(want, rel=0.01, abs=1e-4), key


def test_no_wheel_torque_without_an_attitude_estimate():
    """Start in ACQUIRE in eclipse with the star tracker still starting up: nothing measures the
    attitude, so the pointing law must not run on the default identity quaternion. The wheels are
    held at zero torque until the first estimate (the Sun rises, TRIAD), and both events are
    logged with their own reasons."""
    s = scenario(id="wait", duration="50 min", orbit={"raan": "337.5 deg", "true_anomaly": "140 deg"},
                 initial={"rate": ["0.1 deg/s", "-0.05 deg/s", "0.05 deg/s"]}, steps={"log": "1 s"},
                 sensors={"star_tracker": {"startup_time": "60 min"}},
                 flight_software={"initial_mode": "acquire"}, targets=[{"name": "Alpha Circini"}])
    r = simulate(s, seed=2)
    ts, ev = r.timeseries, r.events
    assert ev["reason"].iloc[0].startswith("no attitude estimate yet")
    assert "first attitude estimate" in ev["reason"].iloc[1]
    t_wait_end = ev["t_s"].iloc[1]
    assert t_wait_end > 300.0  # a long eclipse first
    waiting = ts["t_s"] < t_wait_end
    torque = ts[[f"wheel_torque_{j}_Nm" for j in (1, 2, 3)]].to_numpy()
    assert np.all(torque[waiting.to_numpy()] == 0.0)
    assert np.all(ts.loc[waiting, "ad_source"] == "NONE")
    assert np.any(np.abs(torque[~waiting.to_numpy()]) > 0.0)  # then the slew starts


def test_detumbled_rate_stays_at_its_floor_through_eclipses():
    """After detumbling, eclipses without the star tracker leave the rate estimate stale; the
    law must not feed back on it (it pumped a case from 0.09 to 3 deg/s). Over the first four
    cases of the detumble sweep the rate in the last 3 of 10 hours stays at the B-dot floor:
    below 0.3 deg/s (about twice the field's own turning rate, 2 n = 0.12 deg/s, plus the noise
    of the differenced magnetometer), eclipses included."""
    from gnbverify.execution.plan import make_case
    from gnbverify.execution.scenarios import load_scenarios

    src = load_scenarios([ROOT / "scenarios"])["detumble_mc"]
    eclipsed = blind = 0
    for i in range(4):
        spec, sc = make_case(src, i, "quick")
        ts = simulate(sc, case=spec.index, seed=spec.seed).timeseries
        late = ts["t_s"] >= 7 * 3600
        eclipsed += int(ts.loc[late, "eclipse"].sum())
        blind += int((ts.loc[late, "ad_source"] == "PROPAGATED").sum())
        assert ts.loc[late, "rate_true_deg_s"].max() < 0.3, i
    assert eclipsed > 100 and blind > 100  # the window holds eclipses and phases with no attitude measurement


def test_onboard_orbit_from_an_element_set():
    """The default onboard orbit is SGP4 of an element set fitted at the epoch: it starts on the
    truth and drifts (SGP4's model is not the truth's) by well under 5 km within a day's run;
    position_error_rsw offsets it along the orbit frame."""
    from gnbverify.environment.tables import vector_table_into_nb
    from gnbverify.simulation.build import build_case

    case = build_case(scenario(id="orb", duration="6 h"))
    truth = case.truth_model.propagate(case.state0, 6 * 3600.0, dt=1.0, output_step=3600.0)

    out = np.empty(3)
    errors = []
    for t, r in zip(truth.t, truth.r_eci):
        vector_table_into_nb(case.onboard.orbit, float(t), out)
        errors.append(np.linalg.norm(out - r))
    assert errors[0] < 1e-2 and 10.0 < max(errors) < 5e3
    shifted = build_case(scenario(id="orb", duration="6 h",
                                  flight_software={"position_error_rsw": ["0 km", "2 km", "0 km"]}))
    vector_table_into_nb(shifted.onboard.orbit, 0.0, out)
    assert np.linalg.norm(out - truth.r_eci[0]) == pytest.approx(2000.0, rel=1e-6)
    v = case.state0[3:6]
    assert (out - truth.r_eci[0]) @ v > 0.99 * 2000.0 * np.linalg.norm(v)  # along-track


def test_field_model_error_reaches_the_triad_estimate():
    """TRIAD's reference field is the onboard model. With the full IGRF as the true field and the
    paper's tilted dipole on board (the defaults), the model's error (7 deg median at 671 km)
    reaches the attitude: the median TRIAD knowledge error is clearly larger than with the dipole
    on both sides, and an onboard IGRF removes it again."""
    def median_triad_error(**models) -> float:
        s = scenario(id="fld", duration="40 min", steps={"log": "5 s"}, initial={"quaternion": [0, 0, 0, 1]},
                     sensors={"star_tracker": {"startup_time": "2 h"}},
                     flight_software={"initial_mode": "acquire", **models.get("fsw", {})},
                     models=models.get("truth", {}), targets=[{"name": "Alpha Circini"}])
        ts = simulate(s, seed=4).timeseries
        triad = ts[ts["ad_source"] == "TRIAD"]
        assert len(triad) > 100
        return float(np.median(triad["knowledge_error_arcsec"]))

    both_dipole = median_triad_error(truth={"magnetic_field": "dipole"})
    model_error = median_triad_error()
    both_igrf = median_triad_error(fsw={"field_model": "igrf"})
    assert model_error > 2.0 * both_dipole
    assert both_igrf < 0.6 * model_error


def test_a_weaker_torquer_fails_the_dipole_demand_check_the_applied_dipole_never_could():
    """With 0.01 A m^2 torquers the B-cross rate feedback (0.8 deg/s, below the 1 deg/s switch)
    asks for more than they give: the demand exceeds the limit, the applied dipole never does."""
    from gnbverify.checks import CHECKS

    s = scenario(id="weak", duration="10 min", spacecraft={"magnetorquer_dipole_max": "0.01 A m^2",
                 "magnetorquer_scale_sigma": 0, "magnetorquer_misalignment_sigma": "0 deg"},  # coils exactly at their rating
                 initial={"rate": ["0.8 deg/s", "0.3 deg/s", "0 deg/s"]}, steps={"log": "10 s"})
    r = simulate(s, seed=1)
    applied = r.timeseries[[f"dipole_{a}_Am2" for a in "xyz"]].abs().to_numpy()
    assert applied.max() <= 0.01 + 1e-15 and r.peaks["dipole_Am2"].max() <= 0.01 + 1e-15
    k = CHECKS["dipole_peak"]
    demand = k.evaluate(r, k.params())
    assert demand > 0.02 and not k.passes(demand, 0.01)
    assert k.passes(r.peaks["dipole_Am2"].max(), 0.01)  # what the old check read: it could not fail


def test_running_maxima_cover_every_tick():
    """The per-mode running maxima and the peak-hold columns are at least the logged samples, and
    with a sparse log they see more than the rows do."""
    s = load_scenario_file(ROOT / "scenarios" / "paper_repoint_tania_australis.yaml")[0]
    s = s.model_copy(update={"duration": 60 * 60.0, "steps": s.steps.model_copy(update={"log": 60.0})})
    r = simulate(s)
    ts, pk = r.timeseries, r.peaks
    for mode, rows in ts.groupby("mode", observed=True):
        assert pk.loc[mode, "pointing_error_deg"] >= rows["pointing_error_deg"].max() - 1e-12
        assert pk.loc[mode, "wheel_momentum_Nms"] >= rows["h_wheel_max_Nms"].max() - 1e-15
        assert pk.loc[mode, "st_sun_angle_deg"] <= rows["st_sun_angle_deg"].min() + 1e-12
    assert (ts["pointing_error_peak_deg"] >= ts["pointing_error_deg"] - 1e-12).all()
    assert (ts["pointing_error_peak_deg"] > ts["pointing_error_deg"] + 1e-6).mean() > 0.2
    assert pk["ticks"].sum() == round(s.duration / s.steps.flight_software)


def test_a_triad_rate_carried_into_an_eclipse_pumps_unless_the_wheels_hold():
    """Alpha Circini from the paper's geometry: at 31 min the Sun sets while the tracker is
    blinded, and the last rate estimate is differenced TRIAD (tenths of a deg/s of noise).
    Steering on it (the paper's propagation, ``blind_rate: keep``) pumps the true rate from 0.02
    past 0.4 deg/s within two and a half minutes; with ``hold_wheels`` no torque is commanded and
    the rate stays near 0.02 deg/s; with ``zero`` the estimate's rate is reset."""
    base = load_scenario_file(ROOT / "scenarios" / "paper_track_alpha_circini.yaml")[0]

    def run(blind_rate: str):
        fsw = base.flight_software.model_copy(update={"blind_rate": blind_rate})
        return simulate(base.model_copy(update={"flight_software": fsw})).timeseries  # logged every tick

    assert base.flight_software.blind_rate == "keep"
    ts = run("hold_wheels")
    prop = (ts["ad_source"] == "PROPAGATED").to_numpy()
    entry = int(np.argmax(prop & (ts["t_s"].to_numpy() > 1500)))
    assert 1800 < ts["t_s"].iloc[entry] < 1900 and ts["ad_source"].iloc[entry - 1] == "TRIAD"
    dark = slice(entry, entry + 150)
    assert prop[dark].all()
    torque = ts[[f"wheel_torque_{j}_Nm" for j in (1, 2, 3)]].to_numpy()
    assert np.all(torque[dark] == 0.0)
    assert ts["rate_true_deg_s"].iloc[dark].max() < 0.1
    keep = run("keep")
    assert keep["rate_true_deg_s"].iloc[dark].max() > 0.4
    rate = [f"omega_est_{a}_deg_s" for a in "xyz"]
    carried = np.abs(keep[rate].to_numpy()[entry]).max()  # the TRIAD rate carried into the dark
    assert carried > 0.2 and np.abs(run("zero")[rate].to_numpy()[entry]).max() < 0.1 * carried


def test_track_is_entered_on_a_star_tracker_attitude_only():
    """Over the paper's Alpha Circini run (tracker blinded for much of each orbit) every entry
    into TRACK happens on a tick whose attitude came from the star tracker."""
    base = load_scenario_file(ROOT / "scenarios" / "paper_track_alpha_circini.yaml")[0]
    assert base.steps.log == base.steps.flight_software  # a row per tick
    r = simulate(base)
    ts, ev = r.timeseries.set_index("t_s"), r.events
    entries = ev[ev["to_mode"] == "TRACK"]
    assert len(entries) >= 2
    assert (ts.loc[entries["t_s"], "ad_source"] == "QUEST").all()


def test_aberration_is_seen_by_the_tracker_and_removed_on_board():
    """A nearly perfect tracker (1 arcsec stars, no misalignment): with the onboard correction the
    QUEST knowledge error is at the noise floor; without it the ~20 arcsec annual plus ~5 arcsec
    orbital aberration remains in the attitude."""
    def median_quest_error(correct: bool) -> float:
        s = scenario(id="ab", duration="60 min", steps={"log": "5 s"},
                     sensors={"star_tracker": {"startup_time": "0 s", "star_sigma": "1 arcsec",
                                               "misalignment_sigma": "0 arcsec"}},
                     flight_software={"initial_mode": "acquire", "aberration_correction": correct},
                     targets=[{"name": "Tania Australis"}])
        ts = simulate(s, seed=1).timeseries
        q = ts[(ts["ad_source"] == "QUEST") & (ts["mode"] == "TRACK")]
        assert len(q) > 300
        return float(np.median(q["knowledge_error_arcsec"]))

    corrected, raw = median_quest_error(True), median_quest_error(False)
    assert corrected < 3.0 and raw > 8.0 and raw > 5.0 * corrected


def test_the_sun_earth_avoiding_roll_is_what_the_flight_software_flies():
    """The default roll law is planned per target slot on the ground's element set; the built
    desired attitude is that law's choice, the boresight on the target either way, and the dark
    Earth exclusion reaches the built tracker."""
    from gnbverify.attitude import quat_to_dcm
    from gnbverify.simulation.build import build_case, built_parameters

    base = load_scenario_file(ROOT / "scenarios" / "paper_repoint_tania_australis.yaml")[0]
    st = base.sensors.star_tracker.model_copy(update={"dark_earth_exclusion": np.radians(10.0)})
    case = build_case(base.model_copy(update={"sensors": base.sensors.model_copy(update={"star_tracker": st})}))
    assert built_parameters(case)["sensors.star_tracker.dark_earth_exclusion"] == pytest.approx(np.radians(10.0))
    assert base.flight_software.desired_attitude == "sun_earth_avoiding"
    for k, q in enumerate(case.fsw.q_desired):
        np.testing.assert_allclose(quat_to_dcm(q) @ case.fsw.target_eci[k], [1.0, 0.0, 0.0], atol=1e-12)
    sun_only = build_case(base.model_copy(update={
        "flight_software": base.flight_software.model_copy(update={"desired_attitude": "sun_avoiding"})}))
    rolls = [np.degrees(np.arccos(np.clip(abs(a @ b), -1.0, 1.0))) * 2
             for a, b in zip(case.fsw.q_desired, sun_only.fsw.q_desired)]
    assert max(rolls) > 5.0  # a different roll about the boresight for at least one slot


def test_blind_detumbling_reads_the_rate_from_the_field():
    """With no rate measured the magnetometer alone decides: at 60 deg/s in the first eclipse (no
    estimate yet) the field turns far above the 1 deg/s switch, so B-dot is bang-bang at the
    limit (the stale zero estimate used to select the proportional law, which then asked for
    3.9 A m^2); at the detumbled floor the proportional law acts on the low-passed derivative, so
    the magnetometer's noise drives it much less (a raw 1 s difference asked for up to 0.23 A m^2
    at 0.1 deg/s in an 18 uT field and pumped the rate; low-passed: 0.056 measured)."""
    from gnbverify.execution.plan import make_case
    from gnbverify.execution.scenarios import load_scenarios

    dark = scenario(id="dark", duration="10 min", orbit={"raan": "337.5 deg", "true_anomaly": "140 deg"},
                    initial={"rate": ["40 deg/s", "30 deg/s", "-30 deg/s"]}, steps={"log": "1 s"})
    ts = simulate(dark, seed=2).timeseries
    demand = ts[[f"dipole_demand_{a}_Am2" for a in "xyz"]].abs().to_numpy()
    start = ((ts["t_s"] > 0) & (ts["ad_source"] == "NONE")).to_numpy()
    assert start.sum() > 300 and np.allclose(demand[start], 0.12)

    spec, sc = make_case(load_scenarios([ROOT / "scenarios"])["detumble_mc"], 0, "quick")
    ts = simulate(sc, case=spec.index, seed=spec.seed).timeseries
    demand = ts[[f"dipole_demand_{a}_Am2" for a in "xyz"]].abs().to_numpy()
    floor = ((ts["rate_true_deg_s"] < 0.2) & (ts["ad_source"] == "PROPAGATED")).to_numpy()
    assert floor.sum() > 50 and demand[floor].max() < 0.08
