"""Quaternion kinematics kernels and body-rate estimation without gyros (paper sec. "Angular
Velocity Estimation").

The GNB has no rate sensor, so the flight software differentiates the determined attitude:

* from the quaternion, ``omega = 2 Xi(q)^T q'`` (paper eq. quat1 inverted; M&C eq. 3.21),
* from the attitude matrix, ``[omega x] = -A' A^T``, ``omega = (-A' A^T)^V`` (paper eq. Vop),

with ``q'`` / ``A'`` from finite differences. The kernels here (``_nb``) are the single
implementation; the numpy functions loop over a time series calling them.

Truncation error (derived in the tests, checked there):

* For a constant body rate both quaternion schemes return exactly
  ``omega * 2 sin(|omega| dt / 2) / (|omega| dt)``: relative error ``(|omega| dt)^2 / 24``, because
  ``Xi(q_k)^T (dq ⊗ q_k) = dq_v`` picks the vector part of the incremental rotation. The
  attitude-matrix schemes return ``omega * sin(|omega| dt) / (|omega| dt)``: error
  ``(|omega| dt)^2 / 6``.
* For a time-varying rate the backward difference estimates the mean rate over the last
  interval, i.e. ``omega(t_k - dt/2)``: error ``O(dt)`` (``-omega' dt / 2``, a half-sample delay);
  the central difference is ``O(dt^2)`` but needs the next sample (one-sample latency).

This module also holds the small quaternion kernels shared by ``gnbverify.estimation``
(product, attitude matrix, Shepperd's conversion, closed-form propagation). They follow the
conventions of :mod:`gnbverify.attitude` and are tested against it.
"""

from __future__ import annotations

import numpy as np
from numba import njit



@njit(cache=True)
def propagate_quat_into_nb(q: np.ndarray, omega_body: np.ndarray, dt: float, out: np.ndarray) -> None:
    """Exact solution of ``q' = 1/2 U(omega) q`` (paper) for a rate constant over ``dt`` [s], into
    ``out`` (which may be ``q``).

    ``q(t+dt) = exp(U(w) dt/2) q(t) = [cos(|w| dt/2) I4 + sin(|w| dt/2)/|w| U(w)] q(t)``, the
    closed form of the matrix exponential since ``U(w)^2 = -|w|^2 I4``. Renormalised.
    """
    wx, wy, wz = omega_body[0], omega_body[1], omega_body[2]
    wn = np.sqrt(wx * wx + wy * wy + wz * wz)
    half = 0.5 * wn * dt
    c = np.cos(half)
    # sin(half)/wn, with its limit dt/2 for a vanishing rate
    s = np.sin(half) / wn if wn * dt > 1e-8 else 0.5 * dt
    x, y, z, w = q[0], q[1], q[2], q[3]
    # U(w) q = [-w x q_v + q4 w, -w . q_v]
    out[0] = c * x + s * (-(wy * z - wz * y) + w * wx)
    out[1] = c * y + s * (-(wz * x - wx * z) + w * wy)
    out[2] = c * z + s * (-(wx * y - wy * x) + w * wz)
    out[3] = c * w - s * (wx * x + wy * y + wz * z)
    n = np.sqrt(out[0] ** 2 + out[1] ** 2 + out[2] ** 2 + out[3] ** 2)
    for i in range(4):
        out[i] /= n


@njit(cache=True)
def propagate_quat_nb(q: np.ndarray, omega_body: np.ndarray, dt: float) -> np.ndarray:
    """:func:`propagate_quat_into_nb` into a new quaternion."""
    out = np.empty(4)
    propagate_quat_into_nb(q, omega_body, dt, out)
    return out


@njit(cache=True)
def _twice_xi_transpose_times_into_nb(q: np.ndarray, v: tuple, out: np.ndarray) -> None:
    """``out = 2 Xi(q)^T v`` for the 4-vector ``v`` (paper eq. quat1): ``2 (q4 v_v - q_v x v_v - v4 q_v)``."""
    out[0] = q[3] * v[0] - (q[1] * v[2] - q[2] * v[1]) - v[3] * q[0]
    out[1] = q[3] * v[1] - (q[2] * v[0] - q[0] * v[2]) - v[3] * q[1]
    out[2] = q[3] * v[2] - (q[0] * v[1] - q[1] * v[0]) - v[3] * q[2]
    for i in range(3):
        out[i] *= 2.0


@njit(cache=True)
def _hemisphere_sign_nb(q_ref: np.ndarray, q: np.ndarray) -> float:
    """1 or -1: the sign that puts ``q`` on the hemisphere of ``q_ref`` (q and -q are one attitude)."""
    d = q_ref[0] * q[0] + q_ref[1] * q[1] + q_ref[2] * q[2] + q_ref[3] * q[3]
    return 1.0 if d >= 0.0 else -1.0


# --------------------------------------------------------------------------- rate kernels


@njit(cache=True)
def rate_backward_quat_into_nb(q_prev: np.ndarray, q_curr: np.ndarray, dt: float, out: np.ndarray) -> None:
    """Body rate at ``t_k`` from ``omega = 2 Xi(q_k)^T (q_k - q_{k-1}) / dt`` (paper eq. quat1
    inverted), into ``out``.

    ``q_{k-1}`` is first put on the hemisphere of ``q_k``: differencing ``q`` against ``-q`` would
    produce a rate of order ``4/dt``. Causal; error O(dt) for varying rates (see module doc).
    """
    sp = _hemisphere_sign_nb(q_curr, q_prev)
    dq = ((q_curr[0] - sp * q_prev[0]) / dt, (q_curr[1] - sp * q_prev[1]) / dt,
          (q_curr[2] - sp * q_prev[2]) / dt, (q_curr[3] - sp * q_prev[3]) / dt)
    _twice_xi_transpose_times_into_nb(q_curr, dq, out)


@njit(cache=True)
def rate_backward_quat_nb(q_prev: np.ndarray, q_curr: np.ndarray, dt: float) -> np.ndarray:
    """:func:`rate_backward_quat_into_nb` into a new vector."""
    out = np.empty(3)
    rate_backward_quat_into_nb(q_prev, q_curr, dt, out)
    return out


@njit(cache=True)
def rate_central_quat_nb(q_prev: np.ndarray, q_curr: np.ndarray, q_next: np.ndarray, dt: float) -> np.ndarray:
    """Body rate at ``t_k`` from ``omega = 2 Xi(q_k)^T (q_{k+1} - q_{k-1}) / (2 dt)``; error O(dt^2).

    Both neighbours are put on the hemisphere of ``q_k`` first.
    """
    sp = _hemisphere_sign_nb(q_curr, q_prev)
    sn = _hemisphere_sign_nb(q_curr, q_next)
    h = 2.0 * dt
    dq = ((sn * q_next[0] - sp * q_prev[0]) / h, (sn * q_next[1] - sp * q_prev[1]) / h,
          (sn * q_next[2] - sp * q_prev[2]) / h, (sn * q_next[3] - sp * q_prev[3]) / h)
    out = np.empty(3)
    _twice_xi_transpose_times_into_nb(q_curr, dq, out)
    return out


@njit(cache=True)
def _vee_skew_part_nb(w: np.ndarray) -> np.ndarray:
    """Vee (paper eq. Vop) of the skew-symmetric part ``(W - W^T)/2`` of ``W``."""
    out = np.empty(3)
    out[0] = 0.5 * (w[2, 1] - w[1, 2])
    out[1] = 0.5 * (w[0, 2] - w[2, 0])
    out[2] = 0.5 * (w[1, 0] - w[0, 1])
    return out


@njit(cache=True)
def rate_backward_dcm_nb(a_prev: np.ndarray, a_curr: np.ndarray, dt: float) -> np.ndarray:
    """Body rate from ``[omega x] = -A' A^T`` (paper eq. Vop), ``A' = (A_k - A_{k-1})/dt``.

    The finite-difference ``-A' A^T = (A_{k-1} A_k^T - I)/dt`` is not exactly skew-symmetric
    (its symmetric part is ``O(|omega|^2 dt)``); the vee of its skew-symmetric part is returned,
    which is also what the paper's ``(P)^V = [P32, P13, P21]`` would give for an exactly skew P.
    """
    w = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            s = 0.0
            for m in range(3):
                s += (a_curr[i, m] - a_prev[i, m]) * a_curr[j, m]
            w[i, j] = -s / dt
    return _vee_skew_part_nb(w)


@njit(cache=True)
def rate_central_dcm_nb(a_prev: np.ndarray, a_curr: np.ndarray, a_next: np.ndarray, dt: float) -> np.ndarray:
    """Body rate from ``-A' A^T`` with the central difference ``A' = (A_{k+1} - A_{k-1})/(2 dt)``."""
    w = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            s = 0.0
            for m in range(3):
                s += (a_next[i, m] - a_prev[i, m]) * a_curr[j, m]
            w[i, j] = -s / (2.0 * dt)
    return _vee_skew_part_nb(w)


# --------------------------------------------------------------------------- numpy wrappers


def _check_scheme(scheme: str) -> None:
    if scheme not in ("backward", "central"):
        raise ValueError(f"scheme must be 'backward' or 'central', got {scheme!r}")


def rates_from_quaternions(q: np.ndarray, dt: float, scheme: str = "backward") -> np.ndarray:
    """Body rates ``(N, 3)`` [rad/s] from a quaternion series ``(N, 4)`` sampled every ``dt`` [s].

    Uses :func:`rate_backward_quat_nb` or :func:`rate_central_quat_nb`. Samples without the
    neighbours a scheme needs (the first for ``backward``; first and last for ``central``) are NaN.
    Sign flips between samples are harmless.
    """
    _check_scheme(scheme)
    q = np.ascontiguousarray(q, dtype=float)
    if q.ndim != 2 or q.shape[1] != 4 or dt <= 0.0:
        raise ValueError("q must have shape (N, 4) and dt must be positive")
    out = np.full((q.shape[0], 3), np.nan)
    if scheme == "backward":
        for k in range(1, q.shape[0]):
            out[k] = rate_backward_quat_nb(q[k - 1], q[k], dt)
    else:
        for k in range(1, q.shape[0] - 1):
            out[k] = rate_central_quat_nb(q[k - 1], q[k], q[k + 1], dt)
    return out


def rates_from_dcms(a: np.ndarray, dt: float, scheme: str = "backward") -> np.ndarray:
    """Body rates ``(N, 3)`` [rad/s] from an attitude-matrix series ``(N, 3, 3)`` (paper eq. Vop).

    Same NaN convention as :func:`rates_from_quaternions`.
    """
    _check_scheme(scheme)
    a = np.ascontiguousarray(a, dtype=float)
    if a.ndim != 3 or a.shape[1:] != (3, 3) or dt <= 0.0:
        raise ValueError("a must have shape (N, 3, 3) and dt must be positive")
    out = np.full((a.shape[0], 3), np.nan)
    if scheme == "backward":
        for k in range(1, a.shape[0]):
            out[k] = rate_backward_dcm_nb(a[k - 1], a[k], dt)
    else:
        for k in range(1, a.shape[0] - 1):
            out[k] = rate_central_dcm_nb(a[k - 1], a[k], a[k + 1], dt)
    return out


def propagate_quaternion(q: np.ndarray, omega_body: np.ndarray, dt: float) -> np.ndarray:
    """Attitude after ``dt`` [s] at constant body rate ``omega_body`` [rad/s] (see :func:`propagate_quat_nb`)."""
    q = np.ascontiguousarray(q, dtype=float)
    w = np.ascontiguousarray(omega_body, dtype=float)
    return propagate_quat_nb(q, w, float(dt))
