"""Attitude kinematics utilities (scalar-last quaternions, ECI-to-body attitude matrices).

Conventions (Markley & Crassidis, *Fundamentals of Spacecraft Attitude Determination and
Control*, Springer 2014, ch. 2), used everywhere in gnbverify:

* ``q = [q1, q2, q3, q4]``, ``q4`` the scalar part.
* ``A(q)`` maps ECI components into body components: ``b_body = A(q) @ r_eci`` (eq. 2.125).
* Quaternion product ``p ⊗ q`` (eq. 2.82a) composes like matrices: ``A(p ⊗ q) = A(p) A(q)``.
* Kinematics ``q' = 1/2 U(omega) q = 1/2 Xi(q) omega`` with ``omega`` the body rate in body
  axes (paper eqs. for U(omega) and Xi(q); M&C eqs. 3.20-3.21).

Every function accepts a leading batch axis (``(..., 4)``, ``(..., 3)``, ``(..., 3, 3)``).
"""

from __future__ import annotations

import numpy as np

ArrayLike = np.ndarray


def skew(v: ArrayLike) -> np.ndarray:
    """Cross-product matrix ``[v x]`` so that ``skew(v) @ w == cross(v, w)`` (paper, M&C eq. 2.55)."""
    v = np.asarray(v, dtype=float)
    z = np.zeros(v.shape[:-1])
    x, y, w = v[..., 0], v[..., 1], v[..., 2]
    return np.stack(
        [np.stack([z, -w, y], -1), np.stack([w, z, -x], -1), np.stack([-y, x, z], -1)], -2
    )


def vee(p: ArrayLike) -> np.ndarray:
    """The paper's "vee" operator ``(P)^V = [P32, P13, P21]`` (eq. Vop); inverse of :func:`skew`."""
    p = np.asarray(p, dtype=float)
    return np.stack([p[..., 2, 1], p[..., 0, 2], p[..., 1, 0]], -1)


def quat_normalize(q: ArrayLike) -> np.ndarray:
    """Unit quaternion along ``q``; raises ``ValueError`` on a zero or non-finite quaternion."""
    q = np.asarray(q, dtype=float)
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    if not np.all(np.isfinite(n)) or np.any(n == 0.0):
        raise ValueError("cannot normalise a zero or non-finite quaternion")
    return q / n


def quat_conjugate(q: ArrayLike) -> np.ndarray:
    """Conjugate ``[-q1, -q2, -q3, q4]``; the inverse of a unit quaternion (M&C eq. 2.84)."""
    q = np.asarray(q, dtype=float)
    return np.concatenate([-q[..., :3], q[..., 3:]], axis=-1)


def quat_multiply(p: ArrayLike, q: ArrayLike) -> np.ndarray:
    """Quaternion product ``p ⊗ q`` (M&C eq. 2.82a), with ``A(p ⊗ q) = A(p) A(q)``.

    ``p ⊗ q = [p4 q_v + q4 p_v - p_v x q_v,  p4 q4 - p_v . q_v]``.
    """
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    pv, p4 = p[..., :3], p[..., 3:]
    qv, q4 = q[..., :3], q[..., 3:]
    vec = p4 * qv + q4 * pv - np.cross(pv, qv)
    sca = p4 * q4 - np.sum(pv * qv, axis=-1, keepdims=True)
    return np.concatenate([vec, sca], axis=-1)


def quat_to_dcm(q: ArrayLike) -> np.ndarray:
    """Attitude matrix ``A(q)`` mapping ECI to body (M&C eq. 2.125).

    ``A = (q4^2 - |q_v|^2) I + 2 q_v q_v^T - 2 q4 [q_v x]``. ``q`` is normalised first.
    """
    q = quat_normalize(q)
    qv, q4 = q[..., :3], q[..., 3]
    eye = np.broadcast_to(np.eye(3), q.shape[:-1] + (3, 3))
    return (
        (q4**2 - np.sum(qv * qv, -1))[..., None, None] * eye
        + 2.0 * qv[..., :, None] * qv[..., None, :]
        - 2.0 * q4[..., None, None] * skew(qv)
    )


def dcm_to_quat(a: ArrayLike) -> np.ndarray:
    """Quaternion of an attitude matrix, by Shepperd's method (M&C eqs. 2.134-2.135).

    Picks the best-conditioned of the four candidate formulas, so it is accurate for every
    rotation including 180 deg. Returns the representative with ``q4 >= 0``.
    """
    a = np.asarray(a, dtype=float)
    tr = np.trace(a, axis1=-2, axis2=-1)
    diag = np.stack([a[..., 0, 0], a[..., 1, 1], a[..., 2, 2], tr], -1)
    i = np.argmax(diag, axis=-1)
    a12, a21 = a[..., 0, 1], a[..., 1, 0]
    a13, a31 = a[..., 0, 2], a[..., 2, 0]
    a23, a32 = a[..., 1, 2], a[..., 2, 1]
    a11, a22, a33 = a[..., 0, 0], a[..., 1, 1], a[..., 2, 2]
    cands = np.stack(
        [
            np.stack([1 + 2 * a11 - tr, a12 + a21, a13 + a31, a23 - a32], -1),
            np.stack([a21 + a12, 1 + 2 * a22 - tr, a23 + a32, a31 - a13], -1),
            np.stack([a31 + a13, a32 + a23, 1 + 2 * a33 - tr, a12 - a21], -1),
            np.stack([a23 - a32, a31 - a13, a12 - a21, 1 + tr], -1),
        ],
        -2,
    )
    q = np.take_along_axis(cands, i[..., None, None], axis=-2)[..., 0, :]
    q = quat_normalize(q)
    return np.where(q[..., 3:] < 0, -q, q)


def axis_angle_to_quat(axis: ArrayLike, angle: ArrayLike) -> np.ndarray:
    """Quaternion ``[e sin(theta/2), cos(theta/2)]`` of a rotation by ``angle`` [rad] about unit ``axis`` (M&C eq. 2.124)."""
    axis = np.asarray(axis, dtype=float)
    n = np.linalg.norm(axis, axis=-1, keepdims=True)
    if np.any(n == 0.0):
        raise ValueError("rotation axis must be non-zero")
    half = 0.5 * np.asarray(angle, dtype=float)[..., None]
    return np.concatenate([axis / n * np.sin(half), np.cos(half)], axis=-1)


def quat_to_axis_angle(q: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Unit axis and angle in [0, pi] of a unit quaternion (the shorter of ``q`` and ``-q``)."""
    q = quat_normalize(q)
    q = np.where(q[..., 3:] < 0, -q, q)
    s = np.linalg.norm(q[..., :3], axis=-1)
    angle = 2.0 * np.arctan2(s, q[..., 3])
    safe = np.where(s > 0, s, 1.0)[..., None]
    axis = np.where(s[..., None] > 0, q[..., :3] / safe, np.array([1.0, 0.0, 0.0]))
    return axis, angle


def quat_angle_between(p: ArrayLike, q: ArrayLike) -> np.ndarray:
    """Angle [rad] of the rotation taking attitude ``q`` to ``p``: ``2 atan2(|dq_v|, |dq4|)``.

    Numerically robust equivalent of the paper's ``acos((tr(A_e) - 1) / 2)`` (eq. pointingerror)
    with ``A_e = A(p) A(q)^T``, which loses all precision near zero.
    """
    dq = quat_multiply(p, quat_conjugate(q))
    return 2.0 * np.arctan2(np.linalg.norm(dq[..., :3], axis=-1), np.abs(dq[..., 3]))


def u_matrix(omega: ArrayLike) -> np.ndarray:
    """The paper's ``U(omega)`` (M&C ``Omega(omega)``, eq. 3.20): ``q' = 1/2 U(omega) q``.

    ``U = [[-[omega x], omega], [-omega^T, 0]]``.
    """
    w = np.asarray(omega, dtype=float)
    top = np.concatenate([-skew(w), w[..., :, None]], axis=-1)
    bottom = np.concatenate([-w, np.zeros(w.shape[:-1] + (1,))], axis=-1)[..., None, :]
    return np.concatenate([top, bottom], axis=-2)


def xi_matrix(q: ArrayLike) -> np.ndarray:
    """The paper's ``Xi(q)`` (M&C eq. 3.21b), 4x3: ``q' = 1/2 Xi(q) omega``, ``omega = 2 Xi(q)^T q'``.

    ``Xi = [[q4 I + [q_v x]], [-q_v^T]]``.
    """
    q = np.asarray(q, dtype=float)
    qv, q4 = q[..., :3], q[..., 3]
    eye = np.broadcast_to(np.eye(3), q.shape[:-1] + (3, 3))
    top = q4[..., None, None] * eye + skew(qv)
    return np.concatenate([top, -qv[..., None, :]], axis=-2)


def quat_derivative(q: ArrayLike, omega_body: ArrayLike) -> np.ndarray:
    """Quaternion rate ``q' = 1/2 Xi(q) omega`` for body rate ``omega_body`` [rad/s]."""
    return 0.5 * np.einsum("...ij,...j->...i", xi_matrix(q), np.asarray(omega_body, dtype=float))


# --- compiled twins for the numba hot loop (one quaternion, no batch axis) -------------------

from numba import njit  # noqa: E402


@njit(cache=True, inline="always")
def dcm_scalars_nb(q1: float, q2: float, q3: float, q4: float) -> tuple:
    """The nine entries of ``A(q)`` (M&C eq. 2.125), row by row, as scalars (no array)."""
    return (q1 * q1 - q2 * q2 - q3 * q3 + q4 * q4, 2.0 * (q1 * q2 + q3 * q4), 2.0 * (q1 * q3 - q2 * q4),
            2.0 * (q1 * q2 - q3 * q4), -q1 * q1 + q2 * q2 - q3 * q3 + q4 * q4, 2.0 * (q2 * q3 + q1 * q4),
            2.0 * (q1 * q3 + q2 * q4), 2.0 * (q2 * q3 - q1 * q4), -q1 * q1 - q2 * q2 + q3 * q3 + q4 * q4)


@njit(cache=True)
def quat_to_dcm_into_nb(q: np.ndarray, a: np.ndarray) -> None:
    """Compiled :func:`quat_to_dcm` for one unit quaternion (M&C eq. 2.125), into the 3x3 ``a``."""
    (a[0, 0], a[0, 1], a[0, 2], a[1, 0], a[1, 1], a[1, 2],
     a[2, 0], a[2, 1], a[2, 2]) = dcm_scalars_nb(q[0], q[1], q[2], q[3])


@njit(cache=True)
def quat_to_dcm_nb(q: np.ndarray) -> np.ndarray:
    """Compiled :func:`quat_to_dcm` for one unit quaternion (M&C eq. 2.125), a new matrix."""
    a = np.empty((3, 3))
    quat_to_dcm_into_nb(q, a)
    return a


@njit(cache=True)
def quat_multiply_into_nb(p: np.ndarray, q: np.ndarray, out: np.ndarray) -> None:
    """Compiled :func:`quat_multiply` (``p ⊗ q``, M&C eq. 2.82a) for one pair, into ``out``
    (which must not alias ``p`` or ``q``)."""
    out[0] = p[3] * q[0] + q[3] * p[0] - (p[1] * q[2] - p[2] * q[1])
    out[1] = p[3] * q[1] + q[3] * p[1] - (p[2] * q[0] - p[0] * q[2])
    out[2] = p[3] * q[2] + q[3] * p[2] - (p[0] * q[1] - p[1] * q[0])
    out[3] = p[3] * q[3] - (p[0] * q[0] + p[1] * q[1] + p[2] * q[2])


@njit(cache=True)
def quat_multiply_nb(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Compiled :func:`quat_multiply` (``p ⊗ q``, M&C eq. 2.82a) for one pair, a new quaternion."""
    out = np.empty(4)
    quat_multiply_into_nb(p, q, out)
    return out


@njit(cache=True)
def quat_conjugate_into_nb(q: np.ndarray, out: np.ndarray) -> None:
    """Compiled :func:`quat_conjugate` for one quaternion, into ``out``."""
    out[0], out[1], out[2], out[3] = -q[0], -q[1], -q[2], q[3]


@njit(cache=True)
def quat_conjugate_nb(q: np.ndarray) -> np.ndarray:
    """Compiled :func:`quat_conjugate` for one quaternion, a new quaternion."""
    out = np.empty(4)
    quat_conjugate_into_nb(q, out)
    return out


@njit(cache=True)
def dcm_to_quat_into_nb(a: np.ndarray, q: np.ndarray) -> None:
    """Compiled :func:`dcm_to_quat` (Shepperd, M&C eqs. 2.134-2.135), ``q4 >= 0``, into ``q``."""
    tr = a[0, 0] + a[1, 1] + a[2, 2]
    best = max(a[0, 0], a[1, 1], a[2, 2], tr)
    if best == tr:
        q[0], q[1], q[2], q[3] = a[1, 2] - a[2, 1], a[2, 0] - a[0, 2], a[0, 1] - a[1, 0], 1.0 + tr
    elif best == a[0, 0]:
        q[0], q[1], q[2], q[3] = 1.0 + 2.0 * a[0, 0] - tr, a[0, 1] + a[1, 0], a[0, 2] + a[2, 0], a[1, 2] - a[2, 1]
    elif best == a[1, 1]:
        q[0], q[1], q[2], q[3] = a[1, 0] + a[0, 1], 1.0 + 2.0 * a[1, 1] - tr, a[1, 2] + a[2, 1], a[2, 0] - a[0, 2]
    else:
        q[0], q[1], q[2], q[3] = a[2, 0] + a[0, 2], a[2, 1] + a[1, 2], 1.0 + 2.0 * a[2, 2] - tr, a[0, 1] - a[1, 0]
    n = np.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
    if q[3] < 0.0:
        n = -n
    for i in range(4):
        q[i] /= n


@njit(cache=True, inline="always")
def quat_error_scalars_nb(p: np.ndarray, q: np.ndarray) -> tuple[float, float, float, float]:
    """``dq = p ⊗ q^-1`` as four scalars: :func:`quat_multiply_into_nb` of ``p`` and
    :func:`quat_conjugate_into_nb` of ``q``, the same operations in the same order, without arrays."""
    c0, c1, c2, c3 = -q[0], -q[1], -q[2], q[3]
    d0 = p[3] * c0 + c3 * p[0] - (p[1] * c2 - p[2] * c1)
    d1 = p[3] * c1 + c3 * p[1] - (p[2] * c0 - p[0] * c2)
    d2 = p[3] * c2 + c3 * p[2] - (p[0] * c1 - p[1] * c0)
    d3 = p[3] * c3 - (p[0] * c0 + p[1] * c1 + p[2] * c2)
    return d0, d1, d2, d3


@njit(cache=True)
def quat_error_rotvec_into_nb(p: np.ndarray, q: np.ndarray, out: np.ndarray) -> None:
    """Rotation vector [rad] of ``dq = p ⊗ q^-1`` (the rotation taking attitude ``q`` to ``p``,
    in body axes), the shorter of ``dq`` and ``-dq``: ``theta = 2 atan2(|dq_v|, |dq4|) dq_v / |dq_v|``,
    into ``out``.

    The compiled twin of :func:`quat_angle_between` (its norm); robust near zero, where the
    paper's ``acos((tr A_e - 1) / 2)`` (eq. pointingerror) loses all precision.
    """
    d0, d1, d2, d3 = quat_error_scalars_nb(p, q)
    s = np.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    out[0] = 0.0
    out[1] = 0.0
    out[2] = 0.0
    if s > 0.0:
        k = (2.0 * np.arctan2(s, abs(d3)) / s) * (1.0 if d3 >= 0.0 else -1.0)
        out[0] = k * d0
        out[1] = k * d1
        out[2] = k * d2


@njit(cache=True)
def quat_error_angle_nb(p: np.ndarray, q: np.ndarray) -> float:
    """Angle [rad] of the rotation taking attitude ``q`` to ``p`` (norm of :func:`quat_error_rotvec_into_nb`)."""
    d0, d1, d2, d3 = quat_error_scalars_nb(p, q)
    return 2.0 * np.arctan2(np.sqrt(d0 * d0 + d1 * d1 + d2 * d2), abs(d3))


@njit(cache=True)
def matvec3_into_nb(m: np.ndarray, v: np.ndarray, out: np.ndarray) -> None:
    """``out = m @ v`` for a 3x3 matrix (no BLAS call, no allocation; ``out`` must not alias ``v``)."""
    for k in range(3):
        out[k] = m[k, 0] * v[0] + m[k, 1] * v[1] + m[k, 2] * v[2]


@njit(cache=True)
def matvec3_nb(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``m @ v`` for a 3x3 matrix, a new vector."""
    out = np.empty(3)
    matvec3_into_nb(m, v, out)
    return out


@njit(cache=True)
def matvec3_t_into_nb(m: np.ndarray, v: np.ndarray, scale: float, out: np.ndarray) -> None:
    """``out = scale * m^T @ v`` for a 3x3 matrix (body to ECI with ``m = A``)."""
    for k in range(3):
        out[k] = scale * (m[0, k] * v[0] + m[1, k] * v[1] + m[2, k] * v[2])


@njit(cache=True)
def matvec_into_nb(m: np.ndarray, v: np.ndarray, out: np.ndarray) -> None:
    """``out = m @ v`` for a small ``(r, c)`` matrix by loops (``out`` must not alias ``v``):
    numba's ``@`` calls BLAS, which for a 3 x 3 product costs about six times the arithmetic."""
    for k in range(m.shape[0]):
        s = 0.0
        for j in range(m.shape[1]):
            s += m[k, j] * v[j]
        out[k] = s


@njit(cache=True)
def cross3_into_nb(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> None:
    """``out = a x b`` for two 3-vectors (``out`` must not alias ``a`` or ``b``)."""
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@njit(cache=True)
def dot3_nb(a: np.ndarray, b: np.ndarray) -> float:
    """``a . b`` for two 3-vectors (numba's 1-D ``@`` calls BLAS)."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
