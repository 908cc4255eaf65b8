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

from ..attitude import dcm_scalars_nb, quat_conjugate_nb, quat_error_scalars_nb, quat_multiply_nb, quat_to_dcm_nb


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
    # the closed loop calls this at every tick: scalars throughout (a heap allocation costs about 30 ns)
    d0, d1, d2, d3 = quat_error_scalars_nb(q, q_d)  # dq = q ⊗ q_d^-1, A(dq) = A(q) A(q_d)^T = A_e
    a00, a01, a02, a10, a11, a12, a20, a21, a22 = dcm_scalars_nb(d0, d1, d2, d3)
    w, wd = omega_d, omega_d_dot
    w_d = (a00 * w[0] + a01 * w[1] + a02 * w[2], a10 * w[0] + a11 * w[1] + a12 * w[2],
           a20 * w[0] + a21 * w[1] + a22 * w[2])  # A_e omega_d
    acc_d = (a00 * wd[0] + a01 * wd[1] + a02 * wd[2], a10 * wd[0] + a11 * wd[1] + a12 * wd[2],
             a20 * wd[0] + a21 * wd[1] + a22 * wd[2])  # A_e omega_d'
    dq = (d0, d1, d2, d3)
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
    jw = (inertia[0, 0] * wx + inertia[0, 1] * wy + inertia[0, 2] * wz,
          inertia[1, 0] * wx + inertia[1, 1] * wy + inertia[1, 2] * wz,
          inertia[2, 0] * wx + inertia[2, 1] * wy + inertia[2, 2] * wz)  # J omega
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
