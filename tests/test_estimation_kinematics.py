"""The numba quaternion kernels of gnbverify.estimation against gnbverify.attitude and an ODE solver."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import solve_ivp

from gnbverify import attitude as att
from gnbverify.attitude import dcm_to_quat_into_nb, quat_multiply_nb, quat_to_dcm_nb
from gnbverify.estimation import propagate_quaternion
from gnbverify.estimation.rates import propagate_quat_nb
from tests.strategies import call_into, unit_quaternions, unit_vectors

rates = st.floats(-0.5, 0.5, allow_nan=False)


@settings(deadline=None)
@given(unit_quaternions(), unit_quaternions())
def test_product_matches_attitude_module(p, q):
    np.testing.assert_allclose(quat_multiply_nb(p, q), att.quat_multiply(p, q), atol=1e-15)


@settings(deadline=None)
@given(unit_quaternions())
def test_dcm_round_trip_matches_attitude_module(q):
    a = quat_to_dcm_nb(q)
    np.testing.assert_allclose(a, att.quat_to_dcm(q), atol=1e-15)
    q2 = call_into(dcm_to_quat_into_nb, a, size=4)
    assert q2[3] >= 0.0
    # Shepperd's method is accurate to rounding for every rotation, including 180 deg
    np.testing.assert_allclose(q2, att.dcm_to_quat(att.quat_to_dcm(q)), atol=1e-14)


@settings(deadline=None)
@given(unit_vectors())
def test_dcm_to_quat_at_180_deg(axis):
    q = np.append(axis, 0.0)
    assert att.quat_angle_between(call_into(dcm_to_quat_into_nb, att.quat_to_dcm(q), size=4), q) < 1e-14  # Shepperd picks the large component


@settings(deadline=None, max_examples=30)
@given(unit_quaternions(), rates, rates, rates, st.floats(0.01, 20.0))
def test_closed_form_propagation_matches_ode_solution(q0, wx, wy, wz, dt):
    """exp(U dt/2) q0 against a tight RK45 solution of q' = 1/2 Xi(q) omega (independent integrator)."""
    w = np.array([wx, wy, wz])
    sol = solve_ivp(lambda t, q: att.quat_derivative(q, w), (0.0, dt), q0, rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(propagate_quaternion(q0, w, dt), sol.y[:, -1], atol=1e-9)


def test_propagation_with_zero_rate_is_identity():
    q = att.quat_normalize(np.array([0.1, -0.4, 0.3, 0.8]))
    np.testing.assert_allclose(propagate_quat_nb(q, np.zeros(3), 5.0), q, atol=1e-16)


def test_propagation_is_a_body_rotation_about_the_rate():
    """With A' = -[w x] A, after dt the body frame has turned by |w| dt about w: A(dt) = R_w(|w| dt) A(0)."""
    q0 = att.quat_normalize(np.array([0.3, 0.1, -0.2, 0.9]))
    w = np.array([0.0, 0.0, 0.1])
    q1 = propagate_quat_nb(q0, w, 3.0)
    expected = att.quat_multiply(att.axis_angle_to_quat([0, 0, 1], 0.3), q0)
    assert att.quat_angle_between(q1, expected) == pytest.approx(0.0, abs=1e-14)
