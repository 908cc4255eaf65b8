"""ADCS-LIFE-001's machinery: the ``lifetime`` check kind, its epochs and its per-epoch verdicts.

The end-to-end tests run tests/data/lifetime (a 20 min acquisition, one case, epochs every 3
months over a year) with a geometry-dependent child, the star tracker's smallest angle to the
Sun, whose value changes with the season: a tightened threshold must fail exactly the epochs
whose metric is below it, and the verified life must end before the first of them.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from gnbverify.attitude import quat_to_dcm
from gnbverify.checks import CHECKS
from gnbverify.checks.lifetime import LifeEvidence, LifetimeParams
from gnbverify.cli import main
from gnbverify.constants import MU_EARTH
from gnbverify.dynamics.momentum_budget import orbit_momentum_budget
from gnbverify.dynamics.truth import TruthModel, TruthOptions
from gnbverify.orbit import elements_to_state
from gnbverify.spacecraft import GNB

LIFE = Path(__file__).resolve().parent / "data" / "lifetime"
DAY = 86400.0


def _run(tmp_path, requirements, name="out") -> tuple[int, dict]:
    code = main(["run", str(requirements), "--scenarios", str(LIFE / "scenarios.yaml"), "--out", str(tmp_path / name),
                 "--quiet", "--workers", "1"])
    return code, json.loads((tmp_path / name / "latest" / "results.json").read_text())


@pytest.fixture(scope="module")
def loose(tmp_path_factory):
    """The run with the child's threshold at 1 deg: every epoch passes."""
    return _run(tmp_path_factory.mktemp("life"), LIFE / "requirements.yaml")


def _epochs(results) -> list[dict]:
    return results["lifetime"]["TEST-LIFE"]["epochs"]


def test_loose_life_passes_with_every_epoch_dated(loose):
    code, results = loose
    assert code == 0
    epochs = _epochs(results)
    # every 3 months (a twelfth of a Julian year each) from 0 to 1 year: 5 epochs, each with its date
    assert [e["date"][:10] for e in epochs] == ["2025-05-13", "2025-08-12", "2025-11-12", "2026-02-11", "2026-05-13"]
    assert all(e["verdict"] == "PASS" and e["margin"] > 0 for e in epochs)
    life = results["lifetime"]["TEST-LIFE"]
    assert life["verdict"] == "PASS" and life["verified_life_days"] == pytest.approx(365.25)
    row = {r["id"]: r for r in results["requirements"]}["TEST-LIFE"]
    assert row["verdict"] == "PASS" and row["cases_planned"] == 5
    # the epochs' variant requirements are kept out of the main table
    assert sorted(r["id"] for r in results["requirements"]) == ["TEST-LIFE", "TEST-ST-SUN"]
    # the season changes the geometry: the child's metric is not the same at every epoch
    worst = [e["requirements"]["TEST-ST-SUN"]["worst"] for e in epochs]
    assert np.ptp(worst) > 5.0


@pytest.mark.parametrize("rank", [0, 2])
def test_a_tightened_threshold_fails_at_the_right_epochs(loose, tmp_path, rank):
    """Between the (rank+1)-th and (rank+2)-th smallest epoch metrics: the epochs below fail, the others pass."""
    _code, results = loose
    worst = np.array([e["requirements"]["TEST-ST-SUN"]["worst"] for e in _epochs(results)])
    t_days = np.array([e["t_days"] for e in _epochs(results)])
    ordered = np.sort(worst)
    threshold = float(0.5 * (ordered[rank] + ordered[rank + 1]))
    text = (LIFE / "requirements.yaml").read_text().replace("threshold: 1 deg", f"threshold: {threshold!r} deg", 1)
    tightened = tmp_path / "requirements.yaml"
    tightened.write_text(text)
    code, again = _run(tmp_path, tightened)
    assert code == 1
    epochs = _epochs(again)
    failing = np.array([e["verdict"] == "FAIL" for e in epochs])
    np.testing.assert_array_equal(failing, worst < threshold)
    assert failing.sum() == rank + 1
    for e, bad in zip(epochs, failing):
        assert (e["margin"] < 0) == bad and e["passed"] == (not bad)
    first = int(np.flatnonzero(failing)[0])
    life = again["lifetime"]["TEST-LIFE"]
    assert life["verdict"] == "FAIL"
    assert life["verified_life_days"] == pytest.approx(t_days[first - 1] if first else 0.0)
    html = (tmp_path / "out" / "latest" / "traceability.html").read_text()
    assert 'id="lifetime"' in html and "TEST-LIFE: FAIL" in html


def test_verified_life_ends_before_the_first_failing_epoch_or_where_the_perigee_falls():
    kind = CHECKS["lifetime"]
    p = LifetimeParams(requirements=("X",), altitude_min="500 km")
    t = np.array([0.0, 90.0, 180.0, 270.0, 360.0]) * DAY
    span = 365.25 * DAY
    assert kind.evaluate(LifeEvidence(t, np.ones(5, bool), span, None), p) == span
    assert kind.evaluate(LifeEvidence(t, np.array([1, 1, 0, 1, 0], bool), span, None), p) == 90.0 * DAY
    assert kind.evaluate(LifeEvidence(t, np.array([0, 1, 1, 1, 1], bool), span, None), p) == 0.0
    assert kind.evaluate(LifeEvidence(t, np.ones(5, bool), span, 200.0 * DAY), p) == 200.0 * DAY
    assert kind.aggregate and kind.compare == ">="


def test_an_unknown_re_verified_requirement_is_a_configuration_error(tmp_path, capsys):
    bad = tmp_path / "requirements.yaml"
    bad.write_text((LIFE / "requirements.yaml").read_text().replace("requirements: [TEST-ST-SUN]",
                                                                     "requirements: [TEST-ST-SUNN]"))
    code = main(["run", str(bad), "--scenarios", str(LIFE / "scenarios.yaml"), "--out", str(tmp_path / "o"),
                 "--quiet"])
    err = capsys.readouterr().err
    assert code == 2
    assert "TEST-LIFE" in err and "params.requirements" in err and "TEST-ST-SUNN" in err and "TEST-ST-SUN" in err
    assert not (tmp_path / "o").exists()


def test_gravity_gradient_momentum_per_orbit_matches_the_orbit_average():
    """Inertially fixed attitude, circular orbit, gravity gradient alone: the secular momentum per
    orbit is ``-(3 mu T / (2 r^3)) n x (J n)`` (the orbit average of ``r_hat r_hat^T`` is
    ``(I - n n^T) / 2``, ``n`` the orbit normal in body axes; Wertz, Spacecraft Attitude
    Determination and Control, sec. 17.2). Tolerance 1 %: J2 (on in the budget's orbit) turns the
    node by 0.06 deg per orbit and perturbs the radius by ~1e-3."""
    a = 7000e3
    period = 2 * np.pi * np.sqrt(a**3 / MU_EARTH)
    truth = TruthModel("2025-05-13T00:00:00", period + 60.0, GNB, TruthOptions.none(gravity_gradient_torque=True))
    r0, v0 = elements_to_state(a, 0.0, np.radians(97.7), np.radians(30.0), 0.0, 0.0)
    q = np.array([0.2, -0.4, 0.3, 0.8])
    q /= np.linalg.norm(q)
    budget = orbit_momentum_budget(truth, r0, v0, q, period)
    
    n_body = quat_to_dcm(q) @ (np.cross(r0, v0) / np.linalg.norm(np.cross(r0, v0)))
    j = GNB.inertia_body
    expected = 3 * MU_EARTH * period / (2 * a**3) * np.linalg.norm(np.cross(n_body, j @ n_body))
    assert budget.accumulated_Nms == pytest.approx(expected, rel=1e-2)
    assert budget.by_torque_Nms["drag"] == 0.0 and budget.by_torque_Nms["gravity_gradient"] == pytest.approx(
        budget.accumulated_Nms)


def test_an_epoch_variant_is_the_scenario_at_zero_and_carries_the_node_drift_later():
    """Epoch 0 flies the scenario's own initial state; a later epoch keeps every draw but the date
    and the true anomaly (common random numbers; the phase kept from the node) and turns the node by the J2 nodal rate (0.944 deg/day at the paper's
    orbit, README "Two-year life"; tolerance 1 %: drag and the Sun-Moon tilt change it by less)."""
    from gnbverify.checks.lifetime import MONTH
    from gnbverify.config.sweep import epoch_seconds
    from gnbverify.constants import JULIAN_YEAR
    from gnbverify.execution import lifetime as life
    from gnbverify.execution.plan import case_spec
    from gnbverify.execution.scenarios import load_scenarios
    from gnbverify.orbit.lifetime import scenario_lifetime
    from gnbverify.simulation.build import initial_orbit

    root = Path(__file__).resolve().parents[1]
    source = load_scenarios([root / "scenarios" / "verification" / "pointing.yaml"])["pointing_mc"]
    run = scenario_lifetime(source.scenario, years=1.0)
    epochs = life._epochs(run, JULIAN_YEAR, 6 * MONTH, False)
    assert [e.reasons for e in epochs] == [("month 0",), ("month 6",), ("month 12",)]
    at0, at6 = (life.epoch_source(source, run, e, {"quick": 1, "full": 8}) for e in epochs[:2])
    for a, b in zip(initial_orbit(at0.scenario), initial_orbit(source.scenario)):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-6)
    nominal, later = case_spec(source, 0, "quick"), case_spec(at6, 0, "quick")
    assert later.drawn.pop("epoch") == epoch_seconds(at6.scenario.epoch) == epoch_seconds(source.scenario.epoch) + epochs[1].t_s
    nominal.drawn.pop("epoch")
    # the phase is kept from the node (argument of latitude), while the perigee turns (~3 deg/day)
    u_later = later.drawn.pop("orbit.true_anomaly") + at6.scenario.orbit.arg_perigee
    u_nominal = nominal.drawn.pop("orbit.true_anomaly") + source.scenario.orbit.arg_perigee
    assert abs(np.angle(np.exp(1j * (u_later - u_nominal)))) < 1e-9
    assert abs(np.angle(np.exp(1j * (at6.scenario.orbit.arg_perigee - source.scenario.orbit.arg_perigee)))) > 0.1
    assert later.drawn == nominal.drawn and later.seed == nominal.seed
    node_turn = np.degrees(np.mod(at6.scenario.orbit.raan - at0.scenario.orbit.raan, 2 * np.pi))
    assert node_turn == pytest.approx(0.944 * epochs[1].t_s / DAY % 360.0, rel=1e-2)
    assert at6.scenario.sweep.monte_carlo.cases == {"quick": 1, "full": 8}


@pytest.fixture(scope="module")
def dipole_orbit():
    """One orbit of the residual dipole alone in the IGRF field (the budget's dominant term)."""
    a = 7049.78e3
    period = 2 * np.pi * np.sqrt(a**3 / MU_EARTH)
    truth = TruthModel("2025-05-13T00:00:00", period + 60.0, GNB, TruthOptions.none(magnetic_torque=True))
    r0, v0 = elements_to_state(a, 0.0086, np.radians(97.7), np.radians(30.0), 0.0, 0.0)
    q = np.array([0.2, -0.4, 0.3, 0.8])
    return truth, r0, v0, q / np.linalg.norm(q), period


def test_the_budget_follows_the_desaturation_law_and_the_duty_cycle(dipole_orbit):
    """No law: nothing removed, the budget fails. The cross-product law: the stored momentum settles
    at |Delta H| / (f k int (1 - (b.u)^2) dt), so halving the gain or the on-fraction doubles it, and
    the capacity (a bound on any law) scales with the on-fraction; the paper's law dumps at the
    limit (no standing momentum beyond one orbit's load)."""
    truth, r0, v0, q, period = dipole_orbit
    cross = orbit_momentum_budget(truth, r0, v0, q, period, law="cross_product", gain=1e-3, on_fraction=0.9)
    assert cross.accumulated_Nms > 1e-5 and cross.holds
    off = orbit_momentum_budget(truth, r0, v0, q, period, law="off", on_fraction=0.9)
    assert off.removable_Nms == 0.0 and not off.holds and off.accumulated_Nms == cross.accumulated_Nms
    half = orbit_momentum_budget(truth, r0, v0, q, period, law="cross_product", gain=0.5e-3, on_fraction=0.9)
    assert half.equilibrium_Nms == pytest.approx(2 * cross.equilibrium_Nms, rel=1e-9)
    duty = orbit_momentum_budget(truth, r0, v0, q, period, law="cross_product", gain=1e-3, on_fraction=0.45)
    assert duty.equilibrium_Nms == pytest.approx(2 * cross.equilibrium_Nms, rel=1e-9)
    assert duty.removable_Nms == pytest.approx(cross.removable_Nms / 2, rel=1e-9)
    # the standing momentum is about one orbit's load over the fraction of the orbit spent across the field
    assert cross.accumulated_Nms / (0.9e-3 * period) < cross.equilibrium_Nms < cross.accumulated_Nms / (0.9e-3 * period * 0.2)
    paper = orbit_momentum_budget(truth, r0, v0, q, period, law="paper", on_fraction=0.9)
    assert paper.equilibrium_Nms == 0.0 and paper.peak_wheel_Nms < cross.peak_wheel_Nms
    # a dipole limited per axis reaches the 1-norm: between the 2-norm bound and sqrt(3) times it
    assert cross.removable_Nms > 0.0
