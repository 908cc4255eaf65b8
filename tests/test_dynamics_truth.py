"""The coupled orbit + attitude truth integrator: limits, switches, environment tables, and an
end-to-end comparison with an independent numpy/scipy implementation of the same physics."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from gnbverify import timebase
from gnbverify.attitude import quat_angle_between, quat_derivative, quat_to_dcm
from gnbverify.constants import AU, J2_EARTH, MU_EARTH, MU_MOON, OMEGA_EARTH, R_EARTH, SOLAR_PRESSURE_1AU
from gnbverify.dynamics.truth import (
    I_H,
    I_Q,
    I_V,
    I_W,
    EclipseModel,
    TruthModel,
    TruthOptions,
    initial_state,
)
from gnbverify.environment import earth_dipole_ecef, magnetic_field_eci, moon_position_eci, sun_position_eci
from gnbverify.environment.atmosphere import WGS84_F, atmosphere_density
from gnbverify.orbit.elements import brite_orbit_elements, elements_to_state
from gnbverify.dynamics import truth as truth_records
from gnbverify.spacecraft import GNB, ReactionWheels

EPOCH = "2025-03-01T00:00:00"
_el = brite_orbit_elements(raan=np.radians(40.0), argp=np.radians(30.0), nu=np.radians(10.0))
R0, V0 = (np.asarray(x, dtype=float) for x in elements_to_state(*_el))
Q0 = np.array([0.2, -0.3, 0.5, 0.78])
Q0 /= np.linalg.norm(Q0)
W0 = np.array([0.01, -0.02, 0.015])


def _state(tm, omega=W0, h=None):
    return tm.initial_state(R0, V0, Q0, omega, h)


# --- actuator limits ---------------------------------------------------------------------------


def test_wheel_at_h_max_cannot_be_spun_further():
    tm = TruthModel(EPOCH, 400.0)
    h_max = GNB.wheels.h_max
    s = _state(tm, h=[h_max, -h_max, h_max - 1e-4])
    for k in range(30):  # 300 s of full torque the "wrong" way, in 10 s chunks
        tm.step(s, 10.0 * k, 100, cmd_wheel_torque=[0.002, -0.002, 0.002])
        assert np.all(np.abs(s[I_H:]) <= h_max)
    np.testing.assert_array_equal(s[I_H:], [h_max, -h_max, h_max])  # third wheel reached, not passed
    tm.step(s, 300.0, 10, cmd_wheel_torque=[-0.001, 0.001, 0.0])  # spin-down still allowed
    np.testing.assert_allclose(s[I_H:], [h_max - 1e-3, -h_max + 1e-3, h_max], rtol=0, atol=1e-15)


def test_wheel_torque_command_above_2_mNm_is_clipped():
    tm = TruthModel(EPOCH, 20.0)
    s = _state(tm, h=[0.0, 0.0, 0.0])
    tm.step(s, 0.0, 10, cmd_wheel_torque=[0.005, -0.010, 0.001])  # 1 s
    np.testing.assert_allclose(s[I_H:], [0.002, -0.002, 0.001], rtol=1e-13, atol=0)
    d = tm.diagnostics(s, 1.0, cmd_wheel_torque=[0.005, -0.010, 0.001])
    np.testing.assert_array_equal(d.wheel_torque, [0.002, -0.002, 0.001])


def test_magnetorquer_dipole_is_clipped_and_acts_as_m_cross_b():
    tm = TruthModel(EPOCH, 20.0, options=TruthOptions.none())
    s = _state(tm)
    d = tm.diagnostics(s, 5.0, cmd_dipole=[0.5, -0.05, -0.3])
    np.testing.assert_array_equal(d.dipole, [0.12, -0.05, -0.12])
    np.testing.assert_allclose(d.l_magnetorquer_body, np.cross(d.dipole, d.b_body), rtol=1e-12)
    # B_body equals the environment's IGRF (exact GMST, coefficients of the sample time) rotated into the body,
    # to the ~3e-9 rad float64 resolution of timebase.gmst (Julian date ~2.46e6 days).
    b_ref = quat_to_dcm(Q0) @ magnetic_field_eci(R0, EPOCH, 5.0, model="igrf")
    np.testing.assert_allclose(d.b_body, b_ref, rtol=2e-8)
    assert 1e-5 < np.linalg.norm(b_ref) < 6e-5  # LEO field magnitude sanity (~20-50 uT)


def test_quaternion_stays_unit_norm():
    tm = TruthModel(EPOCH, 3100.0)
    res = tm.propagate(_state(tm, omega=[0.3, -0.4, 0.2]), 3000.0, output_step=10.0, cmd_dipole=[0.1, 0.1, -0.1])
    assert np.max(np.abs(np.linalg.norm(res.q, axis=1) - 1.0)) < 4e-16  # renormalised every step


# --- switches ------------------------------------------------------------------------------------


def _dy(tm, s, t):
    """State derivative with idle actuators."""
    return tm.derivative(s, t)


ALL_OFF = dict(
    j2=False, drag=False, srp=False, moon=False,
    gravity_gradient_torque=False, drag_torque=False, srp_torque=False, magnetic_torque=False,
    eclipse=EclipseModel.NONE,
)  # fmt: skip


@pytest.mark.parametrize("name", ["j2", "drag", "srp", "moon"])
def test_orbit_perturbation_switches(name):
    # Turning one perturbation on adds exactly its acceleration and nothing else; off removes it.
    t = 100.0
    base = TruthModel(EPOCH, 200.0, options=TruthOptions(**ALL_OFF))
    one = TruthModel(EPOCH, 200.0, options=TruthOptions(**{**ALL_OFF, name: True}))
    s = _state(base)
    dy0 = _dy(base, s, t)
    dy1 = _dy(one, s, t)
    da = dy1[I_V : I_V + 3] - dy0[I_V : I_V + 3]
    a_mat = quat_to_dcm(Q0)
    sun = sun_position_eci(EPOCH, t)
    expected = {
        "j2": lambda: _accel_j2(R0),
        "drag": lambda: a_mat.T @ _drag_force_torque_body(a_mat, R0, V0)[0] / GNB.mass,
        "srp": lambda: a_mat.T @ _srp_force_body(a_mat, R0, sun) / GNB.mass,
        "moon": lambda: _accel_moon(R0, moon_position_eci(EPOCH, t)),
    }[name]()
    assert np.linalg.norm(expected) > 0
    np.testing.assert_allclose(da, expected, rtol=1e-6, atol=1e-22)
    np.testing.assert_array_equal(dy1[I_W : I_W + 3], dy0[I_W : I_W + 3])  # no torque switched on


@pytest.mark.parametrize(
    "name,field",
    [
        ("gravity_gradient_torque", "l_gravity_gradient_body"),
        ("drag_torque", "l_drag_body"),
        ("srp_torque", "l_srp_body"),
        ("magnetic_torque", "l_residual_magnetic_body"),
    ],
)
def test_torque_switches(name, field):
    t = 100.0
    base = TruthModel(EPOCH, 200.0, options=TruthOptions(**ALL_OFF))
    one = TruthModel(EPOCH, 200.0, options=TruthOptions(**{**ALL_OFF, name: True}))
    s = _state(base)
    dy0 = _dy(base, s, t)
    dy1 = _dy(one, s, t)
    torque = getattr(one.diagnostics(s, t), field)
    assert np.linalg.norm(torque) > 1e-11  # every disturbance is >= 1e-10 N m here
    np.testing.assert_allclose(one.inertia_body @ (dy1[I_W : I_W + 3] - dy0[I_W : I_W + 3]), torque, rtol=1e-9, atol=1e-24)
    np.testing.assert_array_equal(dy1[I_V : I_V + 3], dy0[I_V : I_V + 3])  # torques only
    for other in ("l_gravity_gradient_body", "l_drag_body", "l_srp_body", "l_residual_magnetic_body"):
        if other != field:
            assert np.all(getattr(one.diagnostics(s, t), other) == 0.0)


def test_all_disturbances_at_the_paper_orbit_have_the_expected_size():
    # Order-of-magnitude check at 671 km (GNB, default assumptions): gravity gradient <= 7.7e-9 N m
    # (nearly spherical inertia), drag ~1e-10 N m, SRP ~1e-10 N m (3 mm CoM offset), residual
    # dipole 3.7 mA m^2 in ~30 uT: ~1e-7 N m, the largest.
    tm = TruthModel(EPOCH, 200.0)
    d = tm.diagnostics(_state(tm), 50.0)
    assert 1e-10 < np.linalg.norm(d.l_gravity_gradient_body) < 7.8e-9
    assert 1e-12 < np.linalg.norm(d.l_drag_body) < 1e-9
    assert 1e-11 < np.linalg.norm(d.l_srp_body) < 1e-9
    assert 1e-8 < np.linalg.norm(d.l_residual_magnetic_body) < 3e-7
    np.testing.assert_allclose(
        d.l_gravity_gradient_body,
        _gg_torque(quat_to_dcm(Q0) @ R0, tm.inertia_body),
        rtol=1e-10,
    )


def test_options_flags_and_none():
    assert TruthOptions.none().flags == EclipseModel.CONICAL.value << 8
    assert TruthOptions.none(j2=True).j2 and not TruthOptions.none(j2=True).drag
    assert TruthOptions(eclipse=EclipseModel.CYLINDRICAL).flags != TruthOptions().flags
    with pytest.raises(TypeError):
        TruthOptions(eclipse="conical")
    with pytest.raises(ValueError):
        TruthOptions(density_scale=-1.0)


def test_density_scale_scales_drag():
    s = _state(TruthModel(EPOCH, 10.0))
    d1 = TruthModel(EPOCH, 10.0).diagnostics(s, 1.0)
    d2 = TruthModel(EPOCH, 10.0, options=TruthOptions(density_scale=2.5)).diagnostics(s, 1.0)
    np.testing.assert_allclose(d2.density, 2.5 * d1.density, rtol=1e-15)
    np.testing.assert_allclose(d2.f_drag_body, 2.5 * d1.f_drag_body, rtol=1e-14)
    np.testing.assert_allclose(d2.l_drag_body, 2.5 * d1.l_drag_body, rtol=1e-14)
    assert 1e-14 < d1.density < 1e-12  # 600-730 km, Vallado table 8-4


def test_eclipse_models_switch_srp_off_in_the_shadow():
    # Put the spacecraft on the anti-Sun line at 671 km: umbra for both shadow models.
    t = 100.0
    sun = sun_position_eci(EPOCH, t)
    r_shadow = -(R_EARTH + 671e3) * sun / np.linalg.norm(sun)
    v = np.cross([0, 0, 1.0], r_shadow)
    v *= 7500.0 / np.linalg.norm(v)
    for model, lit in ((EclipseModel.CONICAL, 0.0), (EclipseModel.CYLINDRICAL, 0.0), (EclipseModel.NONE, 1.0)):
        tm = TruthModel(EPOCH, 200.0, options=TruthOptions(eclipse=model))
        d = tm.diagnostics(tm.initial_state(r_shadow, v, Q0, W0), t)
        assert d.illumination == lit
        assert (np.linalg.norm(d.l_srp_body) > 0) == (lit == 1.0)
        s_ref = quat_to_dcm(Q0) @ (sun - r_shadow)
        np.testing.assert_allclose(d.s_body, s_ref / np.linalg.norm(s_ref), atol=1e-10)  # table vs ephemeris
    # reported even with SRP off
    tm = TruthModel(EPOCH, 200.0, options=TruthOptions.none(eclipse=EclipseModel.CYLINDRICAL))
    assert tm.diagnostics(tm.initial_state(r_shadow, v, Q0, W0), t).illumination == 0.0


# --- time span ----------------------------------------------------------------------------------


def test_time_outside_the_tables_is_refused():
    tm = TruthModel(EPOCH, 100.0)
    s = _state(tm)
    with pytest.raises(ValueError):
        tm.step(s, 90.0, 1000)
    with pytest.raises(ValueError):
        tm.propagate(s, 1000.0)


def test_propagate_equals_chunked_steps():
    tm = TruthModel(EPOCH, 200.0)
    s0 = _state(tm, h=[0.001, 0.0, -0.002])
    res = tm.propagate(s0, 100.0, output_step=10.0, cmd_wheel_torque=[1e-4, 0, 0], cmd_dipole=[0.05, 0, 0])
    s = s0.copy()
    t = 0.0
    for _ in range(10):
        t = tm.step(s, t, 100, cmd_wheel_torque=[1e-4, 0, 0], cmd_dipole=[0.05, 0, 0])
    np.testing.assert_array_equal(res.q[-1], s[I_Q : I_Q + 4])
    np.testing.assert_array_equal(res.h_wheels[-1], s[I_H:])
    assert res.t[-1] == pytest.approx(t) and res.r_eci.shape == (11, 3)


def test_a_reused_scratch_changes_no_result():
    """The closed loop's integrator reads nothing a previous call left in its scratch: one scratch
    filled with NaN and reused over ticks whose commands, steps and hence models change (the
    magnetorquer torque, and with it the field, on and off; the residual dipole's off, so the field
    is needed only while the torquers are on) gives bit for bit the trajectory of ``integrate_nb``,
    which makes new work arrays at every call."""
    from gnbverify.dynamics.truth import field_eci_nb, integrate_nb, integrate_with_scratch_nb, truth_scratch_nb

    tm = TruthModel(EPOCH, 100.0, options=TruthOptions(magnetic_torque=False))
    scratch = truth_scratch_nb(tm.state_size)
    scratch.stages[:] = np.nan
    for record in (scratch.diags, scratch.works):
        for name in record.dtype.names:
            record[name] = np.nan
    a = _state(tm, h=[0.001, 0.0, -0.002])
    b = a.copy()
    t = 0.0
    for k in range(12):
        cmd = truth_records.actuator_commands([2e-4 * (-1) ** k, 1e-4, 0.0], [0.05, -0.02, 0.0] if k % 3 else None)
        dt, n = (0.5, 2) if k % 2 else (0.1, 10)
        ta = integrate_nb(a, t, dt, n, cmd, tm.flags, tm.params, tm.eph, tm.atm)
        b_start = np.empty(3)
        field_eci_nb(t, b[:3], tm.params, tm.eph, b_start)
        tb = integrate_with_scratch_nb(b, t, dt, n, cmd, tm.flags, tm.params, tm.eph, tm.atm, scratch, b_start)
        assert ta == tb
        np.testing.assert_array_equal(a, b)
        t = float(k + 1)
    assert np.all(np.isfinite(b))


def test_initial_state_layout():
    s = initial_state([1, 2, 3], [4, 5, 6], [0, 0, 0, 2], [7, 8, 9], [10, 11])
    np.testing.assert_array_equal(s, [1, 2, 3, 4, 5, 6, 0, 0, 0, 1, 7, 8, 9, 10, 11])
    with pytest.raises(ValueError):
        TruthModel(EPOCH, 10.0).initial_state(R0, V0, Q0, W0, [0.05, 0, 0])  # above h_max


def test_two_body_circular_orbit_matches_kepler():
    # Point mass, circular orbit: after one period the analytic position is the initial one. RK4
    # at 0.1 s has a global error ~ a (n dt)^4 n T / 120 ~ 1e-12 m; rounding dominates (< 1e-5 m).
    a = R_EARTH + 671e3
    n = np.sqrt(MU_EARTH / a**3)
    period = 2 * np.pi / n
    steps = int(round(period / 0.1))
    dt = period / steps
    tm = TruthModel(EPOCH, period + 100.0, options=TruthOptions.none())
    s = tm.initial_state([a, 0, 0], [0, a * n * 0.6, a * n * 0.8], [0, 0, 0, 1], [0, 0, 0])
    tm.step(s, 0.0, steps, dt=dt)
    np.testing.assert_allclose(s[:3], [a, 0, 0], rtol=0, atol=1e-4)
    np.testing.assert_allclose(s[3:6], [0, a * n * 0.6, a * n * 0.8], rtol=0, atol=1e-7)


# --- independent reference (numpy + scipy DOP853) --------------------------------------------------


def _accel_j2(r):
    # Vallado eq. 8-31 / Montenbruck & Gill eq. 3.30 in Cartesian form.
    x, y, z = r
    rn = np.linalg.norm(r)
    k = -1.5 * J2_EARTH * MU_EARTH * R_EARTH**2 / rn**5
    f = 5 * z * z / rn**2
    return k * np.array([x * (1 - f), y * (1 - f), z * (3 - f)])


def _accel_moon(r, rm):
    # Curtis eq. 10.117, direct difference (2 digits lost, fine at 1e-6 relative).
    d = rm - r
    return MU_MOON * (d / np.linalg.norm(d) ** 3 - rm / np.linalg.norm(rm) ** 3)


def _gg_torque(r_body, j):
    rn = np.linalg.norm(r_body)
    n = r_body / rn
    return 3 * MU_EARTH / rn**3 * np.cross(n, j @ n)


def _drag_force_torque_body(a_mat, r, v):
    v_rel = a_mat @ (v - np.cross([0, 0, OMEGA_EARTH], r))
    h = np.linalg.norm(r) - R_EARTH * (1 - WGS84_F * r[2] ** 2 / (r @ r))
    rho = atmosphere_density(h)
    u = v_rel / np.linalg.norm(v_rel)
    c = np.maximum(GNB.face_normals_body @ u, 0.0)
    f_i = -0.5 * rho * GNB.drag_coefficient * (v_rel @ v_rel) * (GNB.face_areas * c)[:, None] * u
    return f_i.sum(0), np.cross(GNB.face_cp_body, f_i).sum(0)


def _srp_force_body(a_mat, r, sun, torque=False):
    d = sun - r
    p = SOLAR_PRESSURE_1AU * (AU / np.linalg.norm(d)) ** 2
    s = a_mat @ d / np.linalg.norm(d)
    c = np.maximum(GNB.face_normals_body @ s, 0.0)
    rs, rd = GNB.specular_reflectivity[:, None], GNB.diffuse_reflectivity[:, None]
    f_i = -p * (GNB.face_areas * c)[:, None] * (2 * (rd / 3 + rs * c[:, None]) * GNB.face_normals_body + (1 - rs) * s)
    return (f_i.sum(0), np.cross(GNB.face_cp_body, f_i).sum(0)) if torque else f_i.sum(0)


def _reference_rhs(t, y, j, tau, m_cmd):
    r, v, q, w, h = y[:3], y[3:6], y[6:10], y[10:13], y[13:]
    q = q / np.linalg.norm(q)
    a_mat = quat_to_dcm(q)
    sun, moon = sun_position_eci(EPOCH, t), moon_position_eci(EPOCH, t)
    f_d, l_d = _drag_force_torque_body(a_mat, r, v)
    f_s, l_s = _srp_force_body(a_mat, r, sun, torque=True)
    acc = -MU_EARTH * r / np.linalg.norm(r) ** 3 + _accel_j2(r) + _accel_moon(r, moon) + a_mat.T @ (f_d + f_s) / GNB.mass
    b_body = a_mat @ magnetic_field_eci(r, EPOCH, t, model="igrf")
    torque = _gg_torque(a_mat @ r, j) + l_d + l_s + np.cross(GNB.residual_dipole_body + m_cmd, b_body)
    w_dot = np.linalg.solve(j, np.cross(j @ w + h, w) + torque - tau)
    return np.concatenate([v, acc, quat_derivative(q, w), w_dot, tau])


def test_matches_an_independent_reference_with_every_model_on():
    # Same physics written again in plain numpy (exact ephemerides, dipole and GMST at every
    # evaluation, no tables), integrated by scipy's DOP853 at rtol 1e-13, with constant wheel and
    # magnetorquer commands. Measured: 9e-8 m, 1.9e-10 m/s, 1.4e-8 rad, 9e-11 rad/s after 600 s;
    # the attitude residual is DOP853's own integration error (DOP853 on the truth's own
    # derivative kernel differs from the RK4 by 6e-8 rad at rtol 1e-12 and 8e-9 rad at 1e-13,
    # while RK4 at 0.1 s and 0.05 s agree to 1e-10 rad). Dropping the
    # SRP torque (~1e-10 N m) changes the attitude by 1.7e-4 rad, so the 5e-8 rad
    # tolerance tests every model thousands of times over.
    tau = np.array([2e-7, -1e-7, 5e-8])
    m_cmd = np.array([0.01, -0.02, 0.005])
    tm = TruthModel(EPOCH, 700.0, options=TruthOptions(eclipse=EclipseModel.NONE))
    s0 = _state(tm, h=[0.001, -0.002, 0.0005])
    res = tm.propagate(s0, 600.0, output_step=600.0, cmd_wheel_torque=tau, cmd_dipole=m_cmd)
    ref = solve_ivp(
        _reference_rhs, (0.0, 600.0), s0, method="DOP853", rtol=1e-13, atol=1e-13,
        args=(tm.inertia_body, tau, m_cmd),
    )  # fmt: skip
    y = ref.y[:, -1]
    assert np.linalg.norm(res.r_eci[-1] - y[:3]) < 1e-6
    assert np.linalg.norm(res.v_eci[-1] - y[3:6]) < 2e-9
    assert quat_angle_between(res.q[-1], y[6:10] / np.linalg.norm(y[6:10])) < 5e-8
    np.testing.assert_allclose(res.omega_body[-1], y[10:13], rtol=0, atol=3e-10)
    np.testing.assert_allclose(res.h_wheels[-1], y[13:], rtol=0, atol=1e-15)


def test_gravity_gradient_acts_on_the_total_inertia():
    # A 4-wheel pyramid: the platform inertia of Euler's equations, J - I_w A A^T, differs from the
    # total inertia by a non-isotropic part, which would change the torque by ~0.1 %; the gravity
    # gradient acts on the whole mass distribution, rotors included (M&C eq. 3.155 with J total).
    beta = np.radians(30.0)  # not the magic angle 54.74 deg, at which A A^T is isotropic
    axes = np.array([[np.sin(beta) * np.cos(a), np.sin(beta) * np.sin(a), np.cos(beta)]
                     for a in np.radians([0.0, 90.0, 180.0, 270.0])]).T
    sc = GNB.with_overrides(wheels=ReactionWheels(axes_body=axes))
    tm = TruthModel(EPOCH, 200.0, spacecraft=sc, options=TruthOptions.none(gravity_gradient_torque=True))
    d = tm.diagnostics(tm.initial_state(R0, V0, Q0, W0), 10.0)
    r_body = quat_to_dcm(Q0) @ R0
    np.testing.assert_allclose(d.l_gravity_gradient_body, _gg_torque(r_body, sc.inertia_body), rtol=1e-12)
    assert np.linalg.norm(_gg_torque(r_body, tm.inertia_body) - d.l_gravity_gradient_body) > 1e-3 * np.linalg.norm(
        d.l_gravity_gradient_body)


def test_duty_cycled_magnetorquers_apply_the_torque_of_their_on_fraction():
    """With the magnetorquers on for a fraction f of the tick (off while the magnetometer
    samples), the truth applies the time-averaged dipole: the torque is f (m x B), exactly."""
    from gnbverify.dynamics.truth import actuator_commands, diagnostics_nb

    tm = TruthModel(EPOCH, 200.0, options=TruthOptions.none())
    s = _state(tm)
    m = np.array([0.05, -0.08, 0.02])
    full = tm.diagnostics(s, 10.0, cmd_dipole=m).l_magnetorquer_body
    diag = np.zeros(1, dtype=truth_records.DIAGNOSTICS)
    tau, dip = np.empty(3), np.empty(3)
    diagnostics_nb(10.0, s, actuator_commands(dipole=m, dipole_on_fraction=0.7), 0.1, tm.flags, tm.params, tm.eph,
                   tm.atm, diag, tau, dip)
    np.testing.assert_allclose(diag[0]["torque_mtq"], 0.7 * full, rtol=1e-14)
    np.testing.assert_allclose(dip, 0.7 * m, rtol=1e-15)
