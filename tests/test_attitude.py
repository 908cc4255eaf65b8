"""Quaternion and attitude-matrix utilities: invariants, round trips, paper conventions."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

from gnbverify import attitude as att
from tests.strategies import call_into, unit_quaternions, unit_vectors


@given(unit_quaternions())
def test_dcm_is_proper_orthonormal(q):
    a = att.quat_to_dcm(q)
    np.testing.assert_allclose(a @ a.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(a) == pytest.approx(1.0, abs=1e-12)


@given(unit_quaternions())
def test_quat_dcm_round_trip_up_to_sign(q):
    q2 = att.dcm_to_quat(att.quat_to_dcm(q))
    assert np.linalg.norm(q2) == pytest.approx(1.0, abs=1e-12)
    assert min(np.linalg.norm(q2 - q), np.linalg.norm(q2 + q)) < 1e-10


@given(unit_quaternions(), unit_quaternions())
def test_product_composes_like_matrices(p, q):
    np.testing.assert_allclose(
        att.quat_to_dcm(att.quat_multiply(p, q)), att.quat_to_dcm(p) @ att.quat_to_dcm(q), atol=1e-12
    )
    assert np.linalg.norm(att.quat_multiply(p, q)) == pytest.approx(1.0, abs=1e-12)


@given(unit_quaternions())
def test_conjugate_is_inverse(q):
    np.testing.assert_allclose(att.quat_multiply(q, att.quat_conjugate(q)), [0, 0, 0, 1], atol=1e-12)


def test_frame_rotation_convention_matches_markley_crassidis():
    """A 90 deg rotation of the frame about +z maps the inertial x axis to body -y (M&C eq. 2.124)."""
    q = att.axis_angle_to_quat([0, 0, 1], np.pi / 2)
    np.testing.assert_allclose(q, [0, 0, np.sqrt(0.5), np.sqrt(0.5)], atol=1e-15)
    np.testing.assert_allclose(att.quat_to_dcm(q) @ [1, 0, 0], [0, -1, 0], atol=1e-15)


def test_dcm_to_quat_at_180_degrees():
    for axis in ([1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]):
        q = att.axis_angle_to_quat(axis, np.pi)
        q2 = att.dcm_to_quat(att.quat_to_dcm(q))
        assert min(np.linalg.norm(q2 - q), np.linalg.norm(q2 + q)) < 1e-12


@given(unit_vectors(), st.floats(0.0, np.pi))
def test_axis_angle_round_trip(axis, angle):
    ax2, ang2 = att.quat_to_axis_angle(att.axis_angle_to_quat(axis, angle))
    assert ang2 == pytest.approx(angle, abs=1e-9)
    if 1e-6 < angle < np.pi - 1e-6:
        np.testing.assert_allclose(ax2, axis, atol=1e-8)


@given(unit_vectors(), unit_vectors())
def test_skew_and_vee(v, w):
    np.testing.assert_allclose(att.skew(v) @ w, np.cross(v, w), atol=1e-15)
    np.testing.assert_allclose(att.vee(att.skew(v)), v)


@given(unit_quaternions(), unit_vectors())
def test_u_and_xi_give_the_same_kinematics(q, w):
    """Paper: q' = 1/2 U(omega) q = 1/2 Xi(q) omega, and omega = 2 Xi(q)^T q'."""
    qdot_u = 0.5 * att.u_matrix(w) @ q
    qdot_xi = 0.5 * att.xi_matrix(q) @ w
    np.testing.assert_allclose(qdot_u, qdot_xi, atol=1e-14)
    np.testing.assert_allclose(2.0 * att.xi_matrix(q).T @ qdot_xi, w, atol=1e-14)
    assert q @ qdot_u == pytest.approx(0.0, abs=1e-14)  # the norm is preserved


@given(unit_quaternions(), unit_vectors())
def test_kinematics_match_attitude_matrix_derivative(q, w):
    """A' = -[omega x] A (paper, eq. Vop) for the quaternion rate of U(omega)."""
    h = 1e-6
    qdot = att.quat_derivative(q, w)
    adot = (att.quat_to_dcm(q + h * qdot) - att.quat_to_dcm(q - h * qdot)) / (2 * h)
    np.testing.assert_allclose(adot, -att.skew(w) @ att.quat_to_dcm(q), atol=1e-8)


def test_batch_axis():
    rng = np.random.default_rng(1)
    q = att.quat_normalize(rng.normal(size=(5, 7, 4)))
    a = att.quat_to_dcm(q)
    assert a.shape == (5, 7, 3, 3)
    assert att.dcm_to_quat(a).shape == (5, 7, 4)
    assert att.quat_multiply(q, q).shape == (5, 7, 4)
    assert att.u_matrix(q[..., :3]).shape == (5, 7, 4, 4)
    assert att.xi_matrix(q).shape == (5, 7, 4, 3)


def test_angle_between_is_accurate_near_zero():
    q = att.axis_angle_to_quat([0, 1, 0], 0.3)
    p = att.quat_multiply(att.axis_angle_to_quat([1, 0, 0], 1e-9), q)
    assert att.quat_angle_between(p, q) == pytest.approx(1e-9, rel=1e-6)
    assert att.quat_angle_between(-p, q) == pytest.approx(1e-9, rel=1e-6)


def test_normalize_rejects_zero():
    with pytest.raises(ValueError):
        att.quat_normalize([0, 0, 0, 0])


@given(unit_quaternions(), unit_quaternions())
def test_compiled_twins_match_numpy(p, q):
    np.testing.assert_allclose(att.quat_to_dcm_nb(q), att.quat_to_dcm(q), atol=1e-14)
    np.testing.assert_allclose(att.quat_multiply_nb(p, q), att.quat_multiply(p, q), atol=1e-14)
    np.testing.assert_allclose(att.quat_conjugate_nb(q), att.quat_conjugate(q), atol=0)
    a = att.quat_to_dcm(q)
    np.testing.assert_allclose(call_into(att.dcm_to_quat_into_nb, a, size=4), att.dcm_to_quat(a), atol=1e-12)


def test_small_product_kernels_match_numpy():
    rng = np.random.default_rng(3)
    for shape in ((3, 3), (3, 4), (4, 3)):
        m = rng.normal(size=shape)
        v = rng.normal(size=shape[1])
        np.testing.assert_allclose(call_into(att.matvec_into_nb, m, v, size=shape[0]), m @ v, rtol=1e-14, atol=1e-15)
    a, b = rng.normal(size=3), rng.normal(size=3)
    np.testing.assert_allclose(call_into(att.cross3_into_nb, a, b), np.cross(a, b), rtol=1e-14, atol=1e-15)
    assert att.dot3_nb(a, b) == pytest.approx(float(a @ b), rel=1e-14)
    np.testing.assert_allclose(att.matvec3_nb(m[:3, :3], a), m[:3, :3] @ a, rtol=1e-14, atol=1e-15)
