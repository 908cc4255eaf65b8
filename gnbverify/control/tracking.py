"""Slew and tracking: the paper's Lyapunov PD law with feedback linearisation.

Paper section "Slew and Tracking Maneuvers", eqs. (trackinglaw) and (pluto), Lyapunov
function eq. (pip); Markley & Crassidis sec. 7.4 (eq. 7.15 ff.). ``A_e = A A_d^T`` is the
attitude of the body relative to the desired frame, ``omega_e = omega - A_e omega_d``.

    L = -k_w omega_e + omega x (J omega) + J (A_e omega_d' - [omega_e x] A_e omega_d)
        - k_A (A_e^T - A_e)^V

For small errors ``A_e ~ I - [theta x]`` and ``(A_e^T - A_e)^V ~ 2 theta``, so the closed
loop is ``J theta'' + k_w theta' + 2 k_A theta = 0``: natural frequency
``sqrt(2 k_A / J)``, damping ``k_w / (2 sqrt(2 k_A J))`` (see :func:`gains_for`).
With quaternions, ``(A_e^T - A_e)^V = 4 dq4 dq_v`` for ``dq = q ⊗ q_d^-1``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..attitude import (quat_conjugate_into_nb, quat_conjugate_nb, quat_multiply_into_nb, quat_multiply_nb,
                        quat_to_dcm_into_nb, quat_to_dcm_nb)


def gains_for(natural_frequency: float, damping: float, inertia: float) -> tuple[float, float]:
    """``(k_omega, k_A)`` that give the small-angle loop the requested natural frequency
    [rad/s] and damping ratio for a body of scalar inertia ``inertia`` [kg m^2]."""
    k_a = 0.5 * inertia * natural_frequency**2
    k_w = 2.0 * damping * natural_frequency * inertia
    return k_w, k_a


@njit(cache=True)
def tracking_torque_into_nb(
    q: np.ndarray,
    omega_body: np.ndarray,
    q_d: np.ndarray,
    omega_d: np.ndarray,
    omega_d_dot: np.ndarray,
    inertia: np.ndarray,
    k_omega: float,
    k_a: float,
    max_slew_rate: float,
    out: np.ndarray,
) -> None:
    """Commanded control torque [N m], body axes, of paper eq. (pluto), into ``out``.

    ``omega_d`` and ``omega_d_dot`` are the desired rate and its derivative in the desired
    frame; with both zero this is eq. (trackinglaw).

    ``max_slew_rate`` > 0 [rad/s] (beyond the paper) scales the attitude term down so that
    ``k_A |(A_e^T - A_e)^V| <= k_omega max_slew_rate``: a large slew then proceeds at about that
    rate about the eigenaxis instead of the PD's peak rate (the rate-limited quaternion feedback of
    Wie, Weiss & Arapostathis, J. Guid. 12(3), 1989). Small errors are unaffected, so the tracking
    loop keeps its designed bandwidth. Zero gives the paper's law exactly.
    """
    # the closed loop calls this at every tick: its vectors in two blocks (a heap allocation costs
    # about 30 ns), the arithmetic componentwise
    quats = np.empty((2, 4))
    vecs = np.empty((6, 3))
    q_d_inv, dq = quats[0], quats[1]
    a_e, w_d, acc_d, jw = vecs[:3], vecs[3], vecs[4], vecs[5]  # A_e, A_e omega_d, A_e omega_d', J omega
    quat_conjugate_into_nb(q_d, q_d_inv)
    quat_multiply_into_nb(q, q_d_inv, dq)  # A(dq) = A(q) A(q_d)^T = A_e
    quat_to_dcm_into_nb(dq, a_e)
    for i in range(3):
        w_d[i] = a_e[i, 0] * omega_d[0] + a_e[i, 1] * omega_d[1] + a_e[i, 2] * omega_d[2]
        acc_d[i] = a_e[i, 0] * omega_d_dot[0] + a_e[i, 1] * omega_d_dot[1] + a_e[i, 2] * omega_d_dot[2]
    ex, ey, ez = omega_body[0] - w_d[0], omega_body[1] - w_d[1], omega_body[2] - w_d[2]
    scale = 4.0 * dq[3]
    if max_slew_rate > 0.0:
        vn = abs(scale) * np.sqrt(dq[0] ** 2 + dq[1] ** 2 + dq[2] ** 2)
        if k_a * vn > k_omega * max_slew_rate:
            scale *= k_omega * max_slew_rate / (k_a * vn)
    # the bracket of the feed-forward term, A_e omega_d' - omega_e x (A_e omega_d)
    fx = acc_d[0] - (ey * w_d[2] - ez * w_d[1])
    fy = acc_d[1] - (ez * w_d[0] - ex * w_d[2])
    fz = acc_d[2] - (ex * w_d[1] - ey * w_d[0])
    wx, wy, wz = omega_body[0], omega_body[1], omega_body[2]
    for i in range(3):
        jw[i] = inertia[i, 0] * wx + inertia[i, 1] * wy + inertia[i, 2] * wz
    for i in range(3):
        out[i] = inertia[i, 0] * fx + inertia[i, 1] * fy + inertia[i, 2] * fz
    gx, gy, gz = wy * jw[2] - wz * jw[1], wz * jw[0] - wx * jw[2], wx * jw[1] - wy * jw[0]  # omega x J omega
    out[0] += -k_omega * ex + gx - k_a * scale * dq[0]
    out[1] += -k_omega * ey + gy - k_a * scale * dq[1]
    out[2] += -k_omega * ez + gz - k_a * scale * dq[2]


def lyapunov(q: np.ndarray, omega_body: np.ndarray, q_d: np.ndarray, inertia: np.ndarray, k_a: float) -> float:
    """Paper eq. (pip) for ``omega_d = 0``: ``V = 1/2 w^T J w + k_A tr(I - A_e)``."""
    q, q_d = np.asarray(q, float), np.asarray(q_d, float)
    a_e = quat_to_dcm_nb(quat_multiply_nb(q, quat_conjugate_nb(q_d)))
    return float(0.5 * omega_body @ inertia @ omega_body + k_a * np.trace(np.eye(3) - a_e))
