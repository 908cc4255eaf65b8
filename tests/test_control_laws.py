"""Control laws: the paper's detumbling, tracking, wheel-mapping and desaturation equations."""

import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy.integrate import solve_ivp

from gnbverify import attitude as att
from gnbverify.sensors.catalog import TARGETS
from gnbverify.control import bdot_gain, desired_quaternion, gains_for, lyapunov, paper_desired_quaternion
from gnbverify.control.detumble import bang_bang_bdot_into_nb, bcross_dipole_into_nb, detumble_dipole_into_nb
from gnbverify.control.momentum import (clip_dipole_into_nb, desat_dipole_cross_into_nb, desat_dipole_paper_into_nb,
                                        wheel_torque_command_into_nb)
from gnbverify.control.pointing import sun_angle_of_axis
from gnbverify.control.tracking import tracking_torque_into_nb
from gnbverify.spacecraft import GNB
from tests.strategies import call_into, unit_quaternions, unit_vectors

DEG = np.pi / 180
J = GNB.inertia_body


def test_bdot_gain_markley_crassidis_7_55():
    # k = 2 omega_orb (1 + sin xi) J_min; hand value for T = 5890.7 s, xi = 90 deg.
    k = bdot_gain(5890.7, np.pi / 2, GNB.principal_moments[0])
    assert k == pytest.approx(2 * (2 * np.pi / 5890.7) * 2 * 0.046146, rel=1e-4)


def test_bang_bang_dipole_saturates_each_axis_against_b_dot():
    m = call_into(bang_bang_bdot_into_nb, np.array([1e-3, -2e-6, 0.0]), 0.12)
    np.testing.assert_allclose(m, [-0.12, 0.12, 0.0])


@given(unit_vectors(), unit_vectors(), st.floats(1e-5, 6e-5))
def test_bcross_torque_damps_rate_normal_to_field(w_dir, b_dir, b_mag):
    """m x B = -k_det (b x w) x b (paper eq. detumbling, low-rate branch), unclipped."""
    w = 0.5 * DEG * w_dir
    b = b_mag * b_dir
    k = 1e-4
    m = call_into(bcross_dipole_into_nb, w, b, k)
    torque = np.cross(m, b)
    expected = -k * np.cross(np.cross(b_dir, w), b_dir)
    np.testing.assert_allclose(torque, expected, atol=1e-15)
    assert torque @ w <= 1e-18  # never adds energy


def test_detumble_switches_at_one_degree_per_second_and_returns_the_demand():
    b = np.array([2e-5, -1e-5, 3e-5])
    b_dot = np.array([1e-6, 1e-6, -1e-6])
    fast = call_into(detumble_dipole_into_nb, np.array([2 * DEG, 0, 0]), b, b_dot, 1e-2, 0.12, 1 * DEG)
    np.testing.assert_allclose(np.abs(fast), 0.12)
    w = np.array([0.5 * DEG, 0.2 * DEG, 0])
    slow = call_into(detumble_dipole_into_nb, w, b, b_dot, 1e3, 0.12, 1 * DEG)
    np.testing.assert_allclose(slow, call_into(bcross_dipole_into_nb, w, b, 1e3))
    assert np.max(np.abs(slow)) > 1e3  # the demand of a huge gain, unlimited: the FSW limits it
    clipped = call_into(clip_dipole_into_nb, slow, 0.12)
    np.testing.assert_allclose(np.max(np.abs(clipped)), 0.12)
    np.testing.assert_allclose(np.cross(clipped, slow), 0.0, atol=1e-9)  # direction kept


def _closed_loop(q0, w0, q_d, k_w, k_a, t_end):
    def rhs(_, y):
        q, w = y[:4] / np.linalg.norm(y[:4]), y[4:]
        torque = call_into(tracking_torque_into_nb, q, w, q_d, np.zeros(3), np.zeros(3), J, k_w, k_a, 0.0)  # no rate limit
        w_dot = np.linalg.solve(J, np.cross(J @ w, w) + torque)
        return np.concatenate([att.quat_derivative(q, w), w_dot])

    return solve_ivp(rhs, (0, t_end), np.concatenate([q0, w0]), rtol=1e-10, atol=1e-12, dense_output=True)


@given(unit_quaternions(), unit_quaternions())
def test_tracking_law_is_lyapunov_stable_on_an_undisturbed_body(q0, q_d):
    """Paper eq. (trackinglaw) with eq. (pip): V never increases and the error goes to zero."""
    k_w, k_a = gains_for(0.1, 0.9, 0.047)
    if att.quat_angle_between(q0, q_d) > 170 * DEG:  # V' = 0 at the 180 deg equilibrium: slow escape
        return
    sol = _closed_loop(q0, np.array([0.01, -0.02, 0.015]), q_d, k_w, k_a, 400.0)
    t = np.linspace(0, 400, 401)
    y = sol.sol(t)
    v = np.array([lyapunov(y[:4, i] / np.linalg.norm(y[:4, i]), y[4:, i], q_d, J, k_a) for i in range(t.size)])
    assert np.all(np.diff(v) <= 1e-12 * v[0] + 1e-15)
    assert att.quat_angle_between(y[:4, -1] / np.linalg.norm(y[:4, -1]), q_d) < 1e-4


def test_small_angle_loop_has_the_designed_frequency():
    """J theta'' + k_w theta' + 2 k_A theta = 0: a critically damped design settles like exp(-wn t)."""
    wn = 0.1
    k_w, k_a = gains_for(wn, 1.0, 0.0465)  # J_xx
    q0 = att.axis_angle_to_quat([1, 0, 0], 1e-3)
    sol = _closed_loop(q0, np.zeros(3), np.array([0, 0, 0, 1.0]), k_w, k_a, 60.0)
    theta = att.quat_angle_between(sol.sol(60.0)[:4] / np.linalg.norm(sol.sol(60.0)[:4]), [0, 0, 0, 1.0])
    expected = 1e-3 * (1 + wn * 60) * np.exp(-wn * 60)  # critically damped response, zero initial rate
    assert theta == pytest.approx(expected, rel=0.05)  # 5 %: the cross-axis products of inertia couple


@given(unit_vectors(), unit_vectors(), unit_vectors())
def test_wheel_mapping_delivers_the_commanded_torque(w_dir, h_dir, l_dir):
    """Paper proof under eq. (hrwd): with h' = -(L + w x h), J w' = (J w) x w + L."""
    w, h, torque = 0.05 * w_dir, 0.01 * h_dir, 1e-3 * l_dir
    h_dot = call_into(wheel_torque_command_into_nb, torque, w, h, np.eye(3), np.eye(3))
    jw_dot = np.cross(J @ w + h, w) - h_dot
    np.testing.assert_allclose(jw_dot, np.cross(J @ w, w) + torque, atol=1e-15)


def test_wheel_mapping_for_a_pyramid_of_four():
    beta = np.radians(54.74)
    axes = np.array(
        [[np.sin(beta) * np.cos(a), np.sin(beta) * np.sin(a), np.cos(beta)] for a in np.radians([0, 90, 180, 270])]
    ).T
    torque = np.array([1e-4, -2e-4, 3e-4])
    h_dot = call_into(wheel_torque_command_into_nb, torque, np.zeros(3), np.zeros(4), axes, np.linalg.pinv(axes), size=4)
    np.testing.assert_allclose(-axes @ h_dot, torque, atol=1e-16)


@given(unit_vectors(), unit_vectors())
def test_desaturation_torques_oppose_the_wheel_momentum(h_dir, b_dir):
    h, b = 0.02 * h_dir, 4e-5 * b_dir
    h_perp = h - (h @ b_dir) * b_dir
    m = call_into(desat_dipole_cross_into_nb, h, b, 1e-3)
    np.testing.assert_allclose(np.cross(m, b), -1e-3 * h_perp, atol=1e-14)
    m = call_into(desat_dipole_paper_into_nb, h, b, 2e-3)
    assert np.cross(m, b) @ np.sign(h) <= 1e-18  # eq. (satur) never adds momentum along sign(h)


def test_paper_desired_quaternion_puts_plus_x_on_target():
    for t in TARGETS.values():
        q = paper_desired_quaternion(t.direction_eci)
        np.testing.assert_allclose(att.quat_to_dcm(q) @ t.direction_eci, [1, 0, 0], atol=1e-12)


@given(unit_vectors(), unit_vectors())
def test_general_desired_attitude_keeps_the_tracker_away_from_the_sun(target, sun):
    if abs(target @ sun) > 0.999:
        return
    keep = np.array([0.0, 0.0, 1.0])
    q = desired_quaternion(target, sun, keep_away_body=keep)
    np.testing.assert_allclose(att.quat_to_dcm(q) @ target, [1, 0, 0], atol=1e-9)
    best = sun_angle_of_axis(q, keep, sun)
    rolls = np.linspace(0, 2 * np.pi, 361)
    for roll in rolls[::10]:
        q_roll = att.quat_multiply(att.axis_angle_to_quat([1, 0, 0], roll), q)
        assert sun_angle_of_axis(q_roll, keep, sun) <= best + 1e-6  # arccos near pi: ~1e-8 rad noise


def test_rate_limited_slew_stays_below_its_limit_and_converges():
    """The slew-rate limit (beyond the paper) caps a 170 deg slew near the limit; small errors are
    untouched, so it still converges."""
    k_w, k_a = gains_for(0.1, 0.9, 0.047)
    limit = np.radians(0.8)
    q_d = np.array([0.0, 0.0, 0.0, 1.0])
    q0 = att.axis_angle_to_quat([0.3, -0.5, 0.8], np.radians(170))

    def rhs(_, y):
        q, w = y[:4] / np.linalg.norm(y[:4]), y[4:]
        torque = call_into(tracking_torque_into_nb, q, w, q_d, np.zeros(3), np.zeros(3), J, k_w, k_a, limit)
        return np.concatenate([att.quat_derivative(q, w), np.linalg.solve(J, np.cross(J @ w, w) + torque)])

    sol = solve_ivp(rhs, (0, 600), np.concatenate([q0, np.zeros(3)]), rtol=1e-9, atol=1e-12, max_step=1.0)
    rates = np.linalg.norm(sol.y[4:], axis=0)
    assert rates.max() <= 1.05 * limit  # eigenaxis slew at ~the limit (5 %: the gyroscopic cross-coupling)
    assert rates.max() >= 0.9 * limit
    assert att.quat_angle_between(sol.y[:4, -1] / np.linalg.norm(sol.y[:4, -1]), q_d) < 1e-3
