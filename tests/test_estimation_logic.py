"""The paper's sensor-selection logic: star tracker (QUEST) > Sun + magnetometer (TRIAD) > propagation."""

import numpy as np
import pytest
from numba import njit

from gnbverify.attitude import quat_multiply_nb, quat_to_dcm_nb
from gnbverify import attitude as att
from gnbverify.estimation import TRIAD_MIN_SEPARATION_RAD, Source, determine_attitude, propagate_quaternion
from gnbverify.estimation.triad import triad
from gnbverify.estimation.logic import determine_attitude_into_nb
from gnbverify.estimation.wahba import quest_work_size
from gnbverify.estimation.rates import propagate_quat_nb

Q_TRUE = att.quat_normalize(np.array([0.3, -0.5, 0.2, 0.78]))
A_TRUE = att.quat_to_dcm(Q_TRUE)
S_ECI = np.array([0.6, 0.8, 0.0])
B_ECI = 3e-5 * np.array([0.0, 0.6, -0.8])  # field model [T]: the scale is irrelevant
STARS_ECI = np.array([[0.0, 0.0, 1.0], [0.1, 0.0, 0.995], [0.0, 0.12, 0.993], [-0.08, 0.05, 0.996]])
STARS_ECI = STARS_ECI / np.linalg.norm(STARS_ECI, axis=1, keepdims=True)
Q_PREV = att.quat_normalize(np.array([0.0, 0.0, 0.0, 1.0]))
OMEGA = np.array([0.001, -0.002, 0.0005])


def _call(**kw):
    args = dict(
        s_body=A_TRUE @ S_ECI,
        sun_valid=True,
        s_eci=S_ECI,
        b_body=A_TRUE @ B_ECI,
        b_eci=B_ECI,
        star_body=STARS_ECI @ A_TRUE.T,
        star_eci=STARS_ECI,
        star_valid=True,
        q_prev=Q_PREV,
        omega_body=OMEGA,
        dt=1.0,
    )
    args.update(kw)
    return determine_attitude(**args)


def test_star_tracker_preferred_when_valid():
    q, source = _call()
    assert source == Source.QUEST
    assert att.quat_angle_between(q, Q_TRUE) < 1e-10


@pytest.mark.parametrize(
    "kw",
    [
        {"star_valid": False},  # start-up, failure or Sun/Earth/Moon exclusion
        {"star_tracker_enabled": False},  # detumbling
        {"star_body": STARS_ECI[:1] @ A_TRUE.T, "star_eci": STARS_ECI[:1]},  # one star: not enough
    ],
)
def test_triad_when_star_tracker_unavailable(kw):
    q, source = _call(**kw)
    assert source == Source.TRIAD
    assert att.quat_angle_between(q, Q_TRUE) < 1e-12


def test_triad_anchors_on_the_magnetometer():
    """With noisy vectors the logic's TRIAD matches the magnetometer direction exactly."""
    rng = np.random.default_rng(11)
    s_body = A_TRUE @ S_ECI + 0.02 * rng.normal(size=3)
    b_body = A_TRUE @ B_ECI * (1 + 0.01 * rng.normal(size=3))
    q, source = _call(s_body=s_body, b_body=b_body, star_valid=False)
    assert source == Source.TRIAD
    b_hat_est = att.quat_to_dcm(q) @ B_ECI / np.linalg.norm(B_ECI)
    np.testing.assert_allclose(b_hat_est, b_body / np.linalg.norm(b_body), atol=1e-12)
    np.testing.assert_allclose(q, triad(b_body, s_body, B_ECI, S_ECI))


@pytest.mark.parametrize(
    "kw",
    [
        {"sun_valid": False},  # eclipse
        {"mag_valid": False},
        # Sun and field closer than the accuracy threshold
        {"s_eci": B_ECI / np.linalg.norm(B_ECI), "s_body": A_TRUE @ B_ECI / np.linalg.norm(B_ECI)},
    ],
)
def test_propagates_without_a_measurement_pair(kw):
    q, source = _call(star_valid=False, **kw)
    assert source == Source.PROPAGATED
    np.testing.assert_allclose(q, propagate_quaternion(Q_PREV, OMEGA, 1.0), atol=1e-15)


def test_separation_threshold_is_applied():
    """Just above TRIAD_MIN_SEPARATION_RAD TRIAD is used, just below the estimate is propagated."""
    b_hat = B_ECI / np.linalg.norm(B_ECI)
    perp = np.cross(b_hat, [1.0, 0, 0])
    perp /= np.linalg.norm(perp)
    for factor, expected in ((1.01, Source.TRIAD), (0.99, Source.PROPAGATED)):
        ang = factor * TRIAD_MIN_SEPARATION_RAD
        s_eci = np.cos(ang) * b_hat + np.sin(ang) * perp
        assert _call(star_valid=False, s_eci=s_eci, s_body=A_TRUE @ s_eci)[1] == expected


def test_no_estimate_without_measurements_or_history():
    q, source = _call(star_valid=False, sun_valid=False, prev_valid=False)
    assert source == Source.NONE
    np.testing.assert_array_equal(q, Q_PREV)


@njit
def _eclipse_pass(q0, omega_true, omega_est, s_eci, b_eci, stars_eci, n, eclipse_from, eclipse_to):
    """Compiled loop over ticks: truth at constant rate; Sun lost in eclipse; star tracker off."""
    q_true = q0.copy()
    q_est = q0.copy()
    q_new = np.empty(4)
    work = np.empty(stars_eci.shape[0] + quest_work_size(stars_eci.shape[0]))
    sources = np.zeros(n, dtype=np.int64)
    errors = np.zeros(n)
    for k in range(n):
        q_true = propagate_quat_nb(q_true, omega_true, 1.0)
        a = quat_to_dcm_nb(q_true)
        src = determine_attitude_into_nb(
            a @ s_eci, not (eclipse_from <= k < eclipse_to), s_eci, a @ b_eci, True, b_eci,
            stars_eci @ a.T, stars_eci, stars_eci.shape[0], False, True, q_est, True, omega_est, 1.0,
            TRIAD_MIN_SEPARATION_RAD, q_new, work,
        )
        q_est[:] = q_new
        sources[k] = src
        d = quat_multiply_nb(q_est, np.array([-q_true[0], -q_true[1], -q_true[2], q_true[3]]))
        errors[k] = 2.0 * np.arctan2(np.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2), abs(d[3]))
    return sources, errors


def test_eclipse_is_bridged_by_propagation_in_a_compiled_loop():
    """In eclipse the estimate is flagged propagated and drifts by |omega error| t; TRIAD resumes after.

    Rate error 1e-4 rad/s over 30 s of eclipse: drift 3e-3 rad (small-angle, rate along the spin axis).
    """
    omega_true = np.array([0.0, 0.0, 0.02])
    omega_est = omega_true + np.array([0.0, 0.0, 1e-4])
    sources, errors = _eclipse_pass(Q_TRUE, omega_true, omega_est, S_ECI, B_ECI, STARS_ECI, 60, 10, 40)
    assert np.all(sources[:10] == Source.TRIAD) and np.all(sources[40:] == Source.TRIAD)
    assert np.all(sources[10:40] == Source.PROPAGATED)
    assert np.max(errors[:10]) < 1e-12 and np.max(errors[40:]) < 1e-12
    np.testing.assert_allclose(errors[10:40], 1e-4 * np.arange(1, 31), rtol=1e-6)
