"""The dispersion catalogue's models: wheel friction (physics), actuator and sensor errors drawn per
case, the inertia and epoch dispersions, the local time of the node; each reaches the built model."""

import textwrap

import numpy as np
import pytest
from pydantic import ValidationError

from gnbverify.config.errors import ConfigError
from gnbverify.config.scenario import Scenario, load_scenario_file
from gnbverify.config.sweep import Dispersion, epoch_from_seconds, epoch_seconds
from gnbverify.dynamics.rigid_body import kinetic_energy, platform_inertia, total_momentum_eci
from gnbverify.dynamics.truth import I_H, I_Q, I_W, TruthModel, TruthOptions
from gnbverify.execution.plan import dispersed_inertia, draw, expand, expected_parameters, make_case
from gnbverify.execution.runner import parameter_mismatches
from gnbverify.execution.scenarios import load_scenarios
from gnbverify.orbit.elements import brite_orbit_elements, elements_to_state
from gnbverify.orbit.geometry import ltan_hours, mean_sun_right_ascension, node_minus_mean_sun, raan_from_ltan
from gnbverify.sensors.magnetometer import Magnetometer, MagnetometerParams
from gnbverify.sensors.sun_sensors import SunSensorArray, SunSensorParams
from gnbverify.simulation.build import ActuatorErrorParams, build_case, built_parameters, with_actuator_errors
from gnbverify.spacecraft import GNB, INERTIA_GNB, ReactionWheels

EPOCH = "2025-03-01T00:00:00"
R0, V0 = (np.asarray(x, float) for x in elements_to_state(*brite_orbit_elements()))
I_W_GNB = 5.12e-5
DIAG_J = np.diag([0.0465, 0.0486, 0.0482])


def _model(wheels: ReactionWheels, inertia=INERTIA_GNB, duration=2000.0) -> TruthModel:
    sc = GNB.with_overrides(inertia_body=inertia, wheels=wheels)
    return TruthModel(EPOCH, duration, sc, TruthOptions.none())


def _rotor_rates(tm: TruthModel, omega, h) -> np.ndarray:
    """Rotor rates relative to the body, ``h / I_w - a . omega`` (the tachometer's reading)."""
    axes = tm.spacecraft.wheels.axes_body
    return h / tm.spacecraft.wheels.inertia - omega @ axes


# ------------------------------------------------------------------ wheel friction (truth model)

def test_viscous_friction_spins_a_wheel_down_exponentially():
    """One wheel on a principal axis, body free: J_p w' = -tau, h' = tau, tau = -b Omega give
    Omega(t) = Omega_0 exp(-b (1/I_w + 1/J_p) t) exactly (J_p the platform moment about the axis)."""
    b = 2e-8
    tm = _model(ReactionWheels(viscous_friction=b), inertia=DIAG_J)
    omega0 = 500.0
    s0 = tm.initial_state(R0, V0, [0, 0, 0, 1], np.zeros(3), [I_W_GNB * omega0, 0.0, 0.0])
    res = tm.propagate(s0, 1000.0, dt=0.1, output_step=100.0)
    got = _rotor_rates(tm, res.omega_body, res.h_wheels)[:, 0]
    j_p = DIAG_J[0, 0] - I_W_GNB
    want = omega0 * np.exp(-b * (1 / I_W_GNB + 1 / j_p) * res.t)
    # RK4 at 0.1 s on a decay constant of 3.9e-4 /s: truncation ~1e-17 relative; round-off dominates
    np.testing.assert_allclose(got, want, rtol=1e-10)
    assert got[-1] < 0.7 * omega0  # it did decelerate (by 32 %)


def test_coulomb_friction_decelerates_a_fast_wheel_at_a_constant_rate():
    """Far above the regularisation speed tanh(Omega / Omega_c) = 1 to double precision, so the
    rotor's absolute momentum falls linearly, h(t) = h0 - c t, and the body takes up what it loses."""
    c = 2e-5
    tm = _model(ReactionWheels(coulomb_friction=c, friction_speed=1.0))
    h0 = I_W_GNB * np.array([400.0, -300.0, 250.0])
    s0 = tm.initial_state(R0, V0, [0, 0, 0, 1], np.zeros(3), h0)
    res = tm.propagate(s0, 100.0, dt=0.1, output_step=10.0)
    want = h0 - np.sign(h0) * c * res.t[:, None]
    # RK4 is exact for a constant torque; 1,000 steps accumulate ~1000 eps |h| = 5e-15 of round-off
    np.testing.assert_allclose(res.h_wheels, want, rtol=0, atol=2e-14)


def test_friction_is_internal_conserves_momentum_and_dissipates_energy():
    """Every wheel spinning, the GNB tensor with its products of inertia, no external torque: total
    angular momentum (ECI) is conserved; the kinetic energy falls at the friction's power
    sum tau_f,k Omega_k (<= 0)."""
    wheels = ReactionWheels(coulomb_friction=2e-5, viscous_friction=2e-8, friction_speed=1.0)
    tm = _model(wheels)
    s0 = tm.initial_state(R0, V0, [0.1, -0.2, 0.3, 0.9], np.radians([0.5, -0.3, 0.2]),
                          I_W_GNB * np.array([300.0, -200.0, 0.4]))  # the third wheel near zero speed
    res = tm.propagate(s0, 200.0, dt=0.1, output_step=1.0)
    jp, axes = tm.inertia_body, wheels.axes_body
    h_eci = total_momentum_eci(res.q, res.omega_body, res.h_wheels, jp, axes)
    drift = np.max(np.linalg.norm(h_eci - h_eci[0], axis=1)) / np.linalg.norm(h_eci[0])
    assert drift < 1e-10  # internal torque: round-off only (the momentum moved from wheels to body is 5e-3 of it)
    assert np.max(np.abs(res.h_wheels[-1] - res.h_wheels[0])) > 1e-3 * np.max(np.abs(res.h_wheels[0]))
    energy = kinetic_energy(res.omega_body, res.h_wheels, jp, axes, wheels.inertia)
    assert np.all(np.diff(energy) < 0.0)
    rates = _rotor_rates(tm, res.omega_body, res.h_wheels)
    power = np.array([np.sum(tm.diagnostics(np.concatenate([R0, V0, q, w, h]), t).wheel_friction * om)
                      for t, q, w, h, om in zip(res.t, res.q, res.omega_body, res.h_wheels, rates)])
    assert np.all(power <= 0.0)
    # trapezoid over 1 s samples of a smooth power: relative error ~ (1 s)^2 / 12 x curvature, < 1e-4 here
    np.testing.assert_allclose(energy[-1] - energy[0], np.trapezoid(power, res.t), rtol=1e-4)


def test_regularised_friction_keeps_rk4_fourth_order_through_zero_speed():
    """A wheel braked by Coulomb friction to rest: with tanh the torque is smooth through zero speed,
    so halving the step cuts the error ~16-fold, and the rotor neither overshoots nor chatters."""
    wheels = ReactionWheels(coulomb_friction=2e-5, friction_speed=1.0)

    def final(dt: float) -> tuple[np.ndarray, np.ndarray]:
        tm = _model(wheels, inertia=DIAG_J, duration=30.0)
        s0 = tm.initial_state(R0, V0, [0, 0, 0, 1], np.zeros(3), [I_W_GNB * 3.0, 0.0, 0.0])
        res = tm.propagate(s0, 20.0, dt=dt, output_step=1.0)
        return _rotor_rates(tm, res.omega_body, res.h_wheels)[:, 0], res.h_wheels[-1, 0]

    ref = final(0.0125)[1]
    errors = [abs(final(dt)[1] - ref) for dt in (0.2, 0.1)]
    assert errors[0] / errors[1] > 12.0  # 16 for fourth order; 2 for a sign() discontinuity
    rates = final(0.1)[0]
    assert np.all(np.diff(rates) <= 0.0) and np.all(rates > 0.0) and rates[-1] < 0.3  # braked, never reversed


def test_friction_too_stiff_for_the_truth_step_is_refused():
    base = {"id": "x", "epoch": EPOCH, "duration": "60 s"}
    Scenario.model_validate(base)  # the defaults are well inside RK4's stability interval
    with pytest.raises(ValidationError, match="too stiff for the truth step"):
        Scenario.model_validate({**base, "spacecraft": {"wheel_friction_speed": "0.001 rad/s"}})


# ------------------------------------------------------------------ actuator errors (truth side)

def test_wheel_torque_scale_and_misaligned_axes_act_in_the_truth():
    scale = np.array([1.02, 0.97, 1.0])
    axes = np.eye(3)
    axes[:, 0] = [np.cos(0.01), np.sin(0.01), 0.0]  # wheel 1 tilted 0.57 deg towards +y
    tm = _model(ReactionWheels(axes_body=axes, torque_scale=scale), inertia=DIAG_J)
    s = tm.initial_state(R0, V0, [0, 0, 0, 1], np.zeros(3))
    cmd = np.array([1e-3, -5e-3, 0.5e-3])  # the second beyond the 2 mNm rating: clipped, then scaled
    dy = tm.derivative(s, 0.0, cmd_wheel_torque=cmd)
    tau = scale * np.clip(cmd, -2e-3, 2e-3)
    np.testing.assert_allclose(dy[I_H:], tau, rtol=1e-15)
    # body at rest: J_p w' = -A_w tau along the true axes
    np.testing.assert_allclose(dy[I_W : I_W + 3], np.linalg.solve(tm.inertia_body, -axes @ tau), rtol=1e-12)


def test_magnetorquer_dipole_goes_through_the_coils_matrix_after_the_clip():
    m = np.eye(3) + np.array([[0.05, 0.01, -0.02], [0.0, -0.04, 0.015], [0.01, 0.0, 0.03]])
    sc = GNB.with_overrides(magnetorquers=GNB.magnetorquers.__class__(m_max=0.12, dipole_matrix=m))
    tm = TruthModel(EPOCH, 100.0, sc, TruthOptions.none())
    s = tm.initial_state(R0, V0, [0, 0, 0, 1], np.zeros(3))
    d = tm.diagnostics(s, 0.0, cmd_dipole=[0.2, -0.05, 0.0])
    want = m @ np.array([0.12, -0.05, 0.0])
    np.testing.assert_allclose(d.dipole, want, rtol=1e-15)
    np.testing.assert_allclose(d.l_magnetorquer_body, np.cross(want, d.b_body), rtol=1e-12)


def test_actuator_error_draws_have_their_sigmas():
    sig = ActuatorErrorParams(wheel_torque_scale_sigma=0.01, wheel_misalignment_sigma=np.radians(0.2),
                              magnetorquer_scale_sigma=0.05, magnetorquer_misalignment_sigma=np.radians(1.0))
    rng = np.random.default_rng(5)
    n = 3000
    scale, tilt, diag, off = [], [], [], []
    for _ in range(n):
        sc = with_actuator_errors(GNB, sig, rng)
        w = sc.wheels
        scale.append(w.torque_scale)
        tilt.append(np.arccos(np.clip(np.sum(w.axes_body * np.eye(3), axis=0), -1, 1)))
        assert np.allclose(np.linalg.norm(w.axes_body, axis=0), 1.0)
        e = sc.magnetorquers.dipole_matrix - np.eye(3)
        diag.append(np.diag(e))
        off.append(e[~np.eye(3, dtype=bool)])
    # 9,000 samples each: sample sigma within 3 %; the tilt of a 2-D normal is Rayleigh, mean sigma sqrt(pi/2)
    assert np.std(scale) == pytest.approx(0.01, rel=0.03) and np.mean(scale) == pytest.approx(1.0, abs=5e-4)
    assert np.mean(tilt) == pytest.approx(np.radians(0.2) * np.sqrt(np.pi / 2), rel=0.03)
    assert np.std(diag) == pytest.approx(0.05, rel=0.03)
    assert np.std(off) == pytest.approx(np.radians(1.0), rel=0.03)


def test_the_flight_software_keeps_the_nominal_actuators():
    sc = Scenario.model_validate({"id": "x", "epoch": EPOCH, "duration": "20 s",
                                  "targets": [{"name": "Alpha Circini"}]})
    case = build_case(sc, seed=11)
    truth_axes = case.truth.params["wheel_axes"][:, :3]
    assert not np.allclose(truth_axes, np.eye(3), atol=1e-6)  # the truth's are tilted
    np.testing.assert_array_equal(case.onboard.wheel_axes, np.eye(3))
    # the platform inertia is built with the true axes, so the total inertia reads back unchanged
    np.testing.assert_allclose(built_parameters(case)["spacecraft.inertia_kg_m2"], INERTIA_GNB, rtol=1e-12)
    assert not np.allclose(case.truth.params["wheel_torque_scale"][:3], 1.0)
    assert not np.allclose(case.truth.params["dipole_matrix"], np.eye(3))


# ------------------------------------------------------------------ sensor errors (per case)

def _noise_free_sun(scale_sigma: float, seed: int) -> SunSensorArray:
    res = 1e-9  # no visible quantisation; accuracy chosen so the white noise is exactly zero
    return SunSensorArray(SunSensorParams(resolution=res, accuracy_rms=res / np.sqrt(6.0), bias_sigma=0.0,
                                          scale_factor_sigma=scale_sigma), seed=seed)


def test_sun_sensor_scale_factor_scales_the_focal_plane_tangent():
    sun = _noise_free_sun(0.02, seed=4)
    k = sun.scale_factor[0]
    assert abs(k - 1.0) > 1e-4
    off_axis = np.radians(30.0)
    s = np.array([np.cos(off_axis), np.sin(off_axis), 0.0])  # +x face, 30 deg along its detector's +y axis
    m = sun.measure(np.eye(3), s).sensor_s_body[0]
    assert m[1] / m[0] == pytest.approx(k * np.tan(off_axis), rel=1e-8)
    m0 = sun.measure(np.eye(3), np.array([1.0, 0.0, 0.0])).sensor_s_body[0]
    np.testing.assert_allclose(m0, [1.0, 0.0, 0.0], atol=1e-9)  # no error at the boresight


def test_sun_sensor_scale_factors_are_drawn_apart_from_the_noise():
    a, b = _noise_free_sun(0.0, seed=9), _noise_free_sun(0.02, seed=9)
    np.testing.assert_array_equal(a.scale_factor, 1.0)
    np.testing.assert_array_equal(a.draw_noise(5), b.draw_noise(5))  # the noise stream does not depend on them
    draws = np.concatenate([_noise_free_sun(0.02, seed=s).scale_factor for s in range(1000)])
    assert np.std(draws) == pytest.approx(0.02, rel=0.04)  # 6,000 samples: sigma within 4 %


def test_magnetometer_response_matrix_applies_and_has_its_sigmas():
    sc = GNB.with_overrides(residual_dipole_body=np.zeros(3))
    params = MagnetometerParams(noise_sigma=0.0, bias_sigma=0.0, scale_factor_sigma=0.01,
                                misalignment_sigma=np.radians(0.2))
    mag = Magnetometer(params, spacecraft=sc, seed=3)
    b = np.array([2e-5, -1e-5, 3e-5])
    np.testing.assert_allclose(mag.measure(np.eye(3), b), mag.response @ b, rtol=1e-14)
    e = np.array([Magnetometer(params, spacecraft=sc, seed=s).response - np.eye(3) for s in range(2000)])
    off = ~np.eye(3, dtype=bool)
    assert np.std(e[:, ~off]) == pytest.approx(0.01, rel=0.04)
    assert np.std(e[:, off]) == pytest.approx(np.radians(0.2), rel=0.04)
    ideal = Magnetometer(MagnetometerParams(), spacecraft=sc, seed=3)
    np.testing.assert_array_equal(ideal.response, np.eye(3))
    # the bias and the noise streams do not depend on the response's sigmas
    other = Magnetometer(MagnetometerParams(scale_factor_sigma=0.01, misalignment_sigma=0.003), spacecraft=sc, seed=3)
    np.testing.assert_array_equal(ideal.bias_body, other.bias_body)
    np.testing.assert_array_equal(ideal.draw_noise(4), other.draw_noise(4))


# ------------------------------------------------------------------ inertia dispersion

def test_dispersed_inertia_scales_the_principal_moments_and_turns_the_axes():
    from scipy.spatial.transform import Rotation

    lam, v = np.linalg.eigh(INERTIA_GNB)
    scale, phi = np.array([1.05, 0.97, 1.02]), np.radians([1.0, -2.0, 0.5])
    j = dispersed_inertia(INERTIA_GNB, scale, phi)
    r = Rotation.from_rotvec(phi).as_matrix()
    for k in range(3):
        axis = r @ v[:, k]
        np.testing.assert_allclose(j @ axis, lam[k] * scale[k] * axis, rtol=1e-12, atol=1e-16)


def test_inertia_draws_have_their_sigmas():
    rng = np.random.default_rng(8)
    lam, v = np.linalg.eigh(INERTIA_GNB)
    d = Dispersion.model_validate({"path": "spacecraft.inertia_kg_m2", "distribution": "inertia",
                                   "moment_sigma": 0.05, "axis_sigma": "1.5 deg"})
    traces = [np.trace(draw(d, INERTIA_GNB, rng)) for _ in range(4000)]
    # the trace is rotation-invariant: sum lambda_i (1 + 0.05 n_i), sigma 0.05 |lambda|
    assert np.std(traces) == pytest.approx(0.05 * np.linalg.norm(lam), rel=0.04)
    d0 = Dispersion.model_validate({"path": "spacecraft.inertia_kg_m2", "distribution": "inertia",
                                    "moment_sigma": 0.0, "axis_sigma": "1.5 deg"})
    angles = []
    for _ in range(3000):
        lam2, v2 = np.linalg.eigh(np.array(draw(d0, INERTIA_GNB, rng)))
        np.testing.assert_allclose(lam2, lam, rtol=1e-12)  # a pure rotation keeps the moments
        angles.append(np.arccos(np.clip(np.abs(np.sum(v2 * v, axis=0)), 0, 1)))
    # each axis turns by the rotation vector's component normal to it: Rayleigh, mean sigma sqrt(pi/2)
    assert np.mean(angles) == pytest.approx(np.radians(1.5) * np.sqrt(np.pi / 2), rel=0.03)


SWEEP = """\
id: s1
epoch: 2024-03-20T00:00:00
duration: 30 s
targets:
  - name: Alpha Circini
flight_software:
  initial_mode: acquire
{extra}
sweep:
  seed: 4
  monte_carlo:
    cases: {{quick: 3, full: 3}}
    dispersions:
{dispersions}
"""


def _write(tmp_path, dispersions: str, extra: str = ""):
    (tmp_path / "s.yaml").write_text(SWEEP.format(extra=extra, dispersions=textwrap.indent(
        textwrap.dedent(dispersions), "      ")))
    return tmp_path / "s.yaml"


def _first_dispersion_line(path) -> int:
    return 1 + next(k for k, line in enumerate(path.read_text().splitlines()) if line.strip().startswith("- {path"))


def test_a_dispersed_inertia_reaches_the_truth_and_not_the_flight_software(tmp_path):
    path = _write(tmp_path, "- {path: spacecraft.inertia_kg_m2, distribution: inertia, moment_sigma: 0.05, "
                            "axis_sigma: 1.5 deg}\n")
    src = load_scenarios([path])["s1"]
    seen = []
    for spec, sc in expand(src, "quick"):
        case = build_case(sc, seed=spec.seed)
        built = built_parameters(case)
        assert parameter_mismatches(expected_parameters(spec, sc), built) == []
        np.testing.assert_allclose(built["spacecraft.inertia_kg_m2"], spec.drawn["spacecraft.inertia_kg_m2"],
                                   rtol=1e-12)
        np.testing.assert_array_equal(case.onboard.inertia, INERTIA_GNB)  # the FSW knows the design value
        seen.append(np.array(built["spacecraft.inertia_kg_m2"]))
    assert not np.allclose(seen[0], INERTIA_GNB, rtol=1e-3) and not np.allclose(seen[0], seen[1], rtol=1e-3)
    # an onboard inertia the scenario gives itself is kept
    path = _write(tmp_path, "- {path: spacecraft.inertia_kg_m2, distribution: inertia, moment_sigma: 0.05, "
                            "axis_sigma: 1.5 deg}\n",
                  "  inertia_kg_m2: [[0.05, 0, 0], [0, 0.05, 0], [0, 0, 0.05]]")
    spec, sc = make_case(load_scenarios([path])["s1"], 0, "quick")
    np.testing.assert_array_equal(build_case(sc, seed=spec.seed).onboard.inertia, 0.05 * np.eye(3))


def test_an_unphysical_inertia_draw_is_reported_at_the_dispersion(tmp_path):
    path = _write(tmp_path, "- {path: spacecraft.inertia_kg_m2, distribution: inertia, moment_sigma: 0.15, "
                            "axis_sigma: 0 deg}\n",
                  "spacecraft:\n  inertia_kg_m2: [[0.01, 0, 0], [0, 0.01, 0], [0, 0, 0.0199]]")
    src = load_scenarios([path])["s1"]
    errors = []
    for k in range(3):
        try:
            make_case(src, k, "quick")
        except ConfigError as exc:
            errors.append(exc)
    assert errors, "a 15 % draw of a nearly flat inertia must break the triangle inequality in some case"
    assert "triangle inequality" in str(errors[0]) and "Monte Carlo draw" in str(errors[0])
    assert errors[0].line == _first_dispersion_line(path)


@pytest.mark.parametrize(("dispersion", "message"), [
    ("- {path: spacecraft.inertia_kg_m2, distribution: normal, sigma: 0.001}", "dispersed by distribution 'inertia'"),
    ("- {path: spacecraft.mass, distribution: inertia, moment_sigma: 0.05, axis_sigma: 1 deg}",
     "dispersed by distribution 'inertia'"),
    ("- {path: spacecraft.inertia_kg_m2, distribution: inertia, moment_sigma: 0.05}", "non-negative axis_sigma"),
    ("- {path: spacecraft.inertia_kg_m2, distribution: inertia, moment_sigma: 0.05, axis_sigma: 1 mm}",
     "is not an angle"),
    ("- {path: spacecraft.inertia_kg_m2, distribution: inertia, moment_sigma: 5, axis_sigma: 1 deg}",
     "not a small relative error"),
    ("- {path: epoch, distribution: normal, sigma: 1 d}", "the epoch takes distribution 'uniform'"),
    ("- {path: epoch, distribution: uniform, low: 2025-01-01T00:00:00, high: 2024-01-01T00:00:00}", "low <= high"),
    ("- {path: epoch, distribution: uniform, low: 2024-01-01, high: tomorrow}", "is not a date"),
    ("- {path: epoch, distribution: uniform, half_width: 3 deg}", "is not a time"),
])
def test_bad_inertia_and_epoch_dispersions_name_file_line_and_field(tmp_path, dispersion, message):
    path = _write(tmp_path, dispersion + "\n")
    with pytest.raises(ConfigError, match=message) as exc:
        load_scenario_file(path)
    assert exc.value.item_id == "s1" and exc.value.line == _first_dispersion_line(path)
    assert exc.value.field.startswith("sweep.monte_carlo.dispersions.0")


# ------------------------------------------------------------------ season: epoch and LTAN

def test_raan_from_ltan_inverts_ltan_hours():
    for epoch in ("2024-03-20T00:00:00", "2024-12-21T06:00:00", "2025-06-21T18:30:00"):
        for ltan in (0.0, 2.35, 10.5, 13.75, 23.99):
            assert float(ltan_hours(raan_from_ltan(ltan, epoch), epoch)) == pytest.approx(ltan, abs=1e-9)


def test_epoch_over_a_year_at_a_fixed_ltan_moves_the_node_with_the_sun(tmp_path):
    path = _write(tmp_path, "- {path: epoch, distribution: uniform, low: 2024-03-20T00:00:00, "
                            "high: 2025-03-20T00:00:00}\n- {path: orbit.true_anomaly, distribution: uniform, "
                            "low: 0 deg, high: 360 deg}\n", "orbit:\n  ltan: 2.35 h")
    src = load_scenarios([path])["s1"]
    nodes, epochs = [], []
    for spec, sc in expand(src, "quick"):
        assert sc.epoch == epoch_from_seconds(spec.drawn["epoch"])
        case = build_case(sc, seed=spec.seed)
        built = built_parameters(case)
        assert parameter_mismatches(expected_parameters(spec, sc), built) == []
        assert built["orbit.ltan"] == pytest.approx(2.35 * 3600.0, abs=1e-6)
        raan = built["orbit.raan"]
        # the node sits 9.65 h (144.75 deg) west of the mean Sun at every drawn date
        assert float(node_minus_mean_sun(raan, sc.epoch)) == pytest.approx(np.radians((2.35 - 12.0) * 15.0),
                                                                           abs=1e-9)
        nodes.append(raan)
        epochs.append(sc.epoch)
    assert len({e.date() for e in epochs}) == 3 and np.ptp(nodes) > np.radians(10.0)  # different seasons
    # the mean Sun sets the node: its right ascension moves ~0.9856 deg a day
    d_days = (epochs[1] - epochs[0]).total_seconds() / 86400.0
    d_sun = float(mean_sun_right_ascension(epochs[1]) - mean_sun_right_ascension(epochs[0]))
    assert np.mod(nodes[1] - nodes[0] - d_sun + np.pi, 2 * np.pi) - np.pi == pytest.approx(0.0, abs=1e-9)
    assert np.mod(d_sun - np.radians(0.98565 * d_days) + np.pi, 2 * np.pi) - np.pi == pytest.approx(0.0, abs=0.01)


def test_the_report_s_ltan_and_beta_are_at_each_case_s_drawn_epoch(tmp_path):
    """The report's derived LTAN and beta columns (reports.parameters.case_parameters) take each
    case's own drawn epoch: at a fixed LTAN the node moves with the Sun over the drawn dates, so
    the LTAN reads 2.35 h in every case (at the scenario's nominal epoch it would scatter by hours
    and show up as a spurious failure driver)."""
    from types import SimpleNamespace

    from gnbverify.environment.ephemeris import sun_position_eci
    from gnbverify.orbit.geometry import beta_angle
    from gnbverify.reports.parameters import case_parameters

    path = _write(tmp_path, "- {path: epoch, distribution: uniform, low: 2024-03-20T00:00:00, "
                            "high: 2025-03-20T00:00:00}\n", "orbit:\n  ltan: 2.35 h")
    src = load_scenarios([path])["s1"]
    outcomes, expected_beta = [], []
    for spec, sc in expand(src, "quick"):
        built = built_parameters(build_case(sc, seed=spec.seed))
        outcomes.append(SimpleNamespace(spec=spec, built=built))
        expected_beta.append(np.degrees(float(beta_angle(built["orbit.inclination"], built["orbit.raan"],
                                                         sun_position_eci(sc.epoch)))))
    columns = {p.name: p for p in case_parameters(outcomes, {"s1": src})}
    np.testing.assert_allclose(columns["ltan"].values, 2.35, atol=1e-9)
    np.testing.assert_allclose(columns["beta"].values, expected_beta, rtol=1e-12)
    assert np.ptp(columns["beta"].values) > 1.0  # the seasons differ


def test_a_case_whose_epoch_did_not_reach_the_model_is_a_mismatch(tmp_path):
    path = _write(tmp_path, "- {path: epoch, distribution: uniform, half_width: 182 d}\n", "orbit:\n  ltan: 2.35 h")
    spec, sc = make_case(load_scenarios([path])["s1"], 0, "quick")
    nominal = sc.model_copy(update={"epoch": epoch_from_seconds(epoch_seconds(sc.epoch) + 86400.0)})
    built = built_parameters(build_case(nominal, seed=spec.seed))
    assert any("'epoch' was set to" in m for m in parameter_mismatches(expected_parameters(spec, sc), built))


@pytest.mark.parametrize(("orbit", "message"), [
    ({"ltan": "2.35 h", "raan": "10 deg"}, "not both"),
    ({"ltan": "25 h"}, r"\[0 h, 24 h\)"),
    ({"ltan": "2 h", "tle": ["1 40020U 14033L   25133.10276999  .00001439  00000+0  22782-3 0  9994",
                             "2 40020  97.9215 266.0376 0081492 117.2103 243.7439 14.71560637583468"]},
     "cannot be combined with a TLE"),
])
def test_ltan_conflicts_are_refused(orbit, message):
    with pytest.raises(ValidationError, match=message):
        Scenario.model_validate({"id": "x", "epoch": EPOCH, "duration": "60 s", "orbit": orbit})


def test_a_dispersed_node_with_an_ltan_is_reported_at_the_dispersion(tmp_path):
    path = _write(tmp_path, "- {path: orbit.raan, distribution: uniform, low: 0 deg, high: 360 deg}\n",
                  "orbit:\n  ltan: 2.35 h")
    with pytest.raises(ConfigError, match="not both") as exc:
        make_case(load_scenarios([path])["s1"], 0, "quick")
    assert exc.value.line == _first_dispersion_line(path)
