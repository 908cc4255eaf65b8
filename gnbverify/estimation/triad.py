"""TRIAD attitude determination from two vector pairs (paper sec. "Attitude Determination").

The GNB flight software uses TRIAD on the Sun-sensor and magnetometer pair during detumbling
and whenever the star tracker is unavailable. TRIAD (Black 1964; Markley & Crassidis 2014,
sec. 5.2, eq. 5.11) builds orthonormal triads from both pairs,

    A = b1 r1^T + b_x r_x^T + (b1 x b_x)(r1 x r_x)^T,
    b_x = (b1 x b2)/|b1 x b2|,  r_x = (r1 x r2)/|r1 x r2|,

so the first ("anchor") pair is matched exactly, ``A r1 = b1``, and the second vector only fixes
the rotation about the anchor: the error about the anchor axis comes from the second vector's
noise, amplified by ``1/sin(angle(b1, b2))``. The anchor should therefore be the more accurate
sensor; for the GNB the flight-software logic anchors on the magnetometer (paper sec. 4: about
1 deg attitude knowledge, against 1.25 deg RMS for the Sun sensors).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from gnbverify.attitude import cross3_into_nb, dcm_to_quat_into_nb

MIN_SEPARATION_RAD = 1.0e-3
"""Smallest angle [rad] between the two vectors of a pair (or its supplement) that TRIAD and the
Wahba solvers accept. Below it the frame ``b1 x b2`` is ill defined: the noise on the second vector
is amplified more than 1000-fold about the anchor axis. The flight-software logic uses a larger,
accuracy-driven threshold (:data:`gnbverify.estimation.logic.TRIAD_MIN_SEPARATION_RAD`)."""


@njit(cache=True)
def _unit3_nb(v: np.ndarray, out: np.ndarray) -> bool:
    """Write ``v/|v|`` into ``out``; False for a zero or non-finite vector."""
    n = np.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    if not (n > 0.0 and np.isfinite(n)):
        return False
    for i in range(3):
        out[i] = v[i] / n
    return True


@njit(cache=True)
def triad_into_nb(
    b1: np.ndarray, b2: np.ndarray, r1: np.ndarray, r2: np.ndarray, min_separation_rad: float, q: np.ndarray
) -> bool:
    """TRIAD quaternion (ECI to body) with the first pair as anchor (M&C eq. 5.11), into ``q``.

    Returns ``ok``: False (and ``q`` NaN) for zero/non-finite vectors or when either pair is
    closer to (anti-)parallel than ``min_separation_rad``.
    """
    work = np.empty((11, 3))  # one block for the unit vectors, the two triads and the attitude matrix
    u1, u2, s1, s2, bx, rx, b3, r3 = work[0], work[1], work[2], work[3], work[4], work[5], work[6], work[7]
    a = work[8:]
    if not (_unit3_nb(b1, u1) and _unit3_nb(b2, u2) and _unit3_nb(r1, s1) and _unit3_nb(r2, s2)):
        q[:] = np.nan
        return False
    cross3_into_nb(u1, u2, bx)
    cross3_into_nb(s1, s2, rx)
    nb = np.sqrt(bx[0] ** 2 + bx[1] ** 2 + bx[2] ** 2)
    nr = np.sqrt(rx[0] ** 2 + rx[1] ** 2 + rx[2] ** 2)
    smin = np.sin(min_separation_rad)
    if nb < smin or nr < smin:
        q[:] = np.nan
        return False
    for i in range(3):
        bx[i] /= nb
        rx[i] /= nr
    cross3_into_nb(u1, bx, b3)
    cross3_into_nb(s1, rx, r3)
    for i in range(3):
        for j in range(3):
            a[i, j] = u1[i] * s1[j] + bx[i] * rx[j] + b3[i] * r3[j]
    dcm_to_quat_into_nb(a, q)
    return True


@njit(cache=True)
def triad_nb(
    b1: np.ndarray, b2: np.ndarray, r1: np.ndarray, r2: np.ndarray, min_separation_rad: float = MIN_SEPARATION_RAD
) -> tuple[np.ndarray, bool]:
    """:func:`triad_into_nb` returning ``(q, ok)``, ``q`` a new array."""
    q = np.empty(4)
    ok = triad_into_nb(b1, b2, r1, r2, min_separation_rad, q)
    return q, ok


@njit(cache=True)
def triad_covariance_nb(
    b1: np.ndarray, b2: np.ndarray, sigma1: float, sigma2: float, min_separation_rad: float = MIN_SEPARATION_RAD
) -> tuple[np.ndarray, bool]:
    """TRIAD attitude-error covariance [rad^2], anchor ``b1`` (Shuster & Oh 1981), ``(P, ok)``.

    ``P = sigma1^2 I + [(sigma2^2 - sigma1^2) b1 b1^T + sigma1^2 (b1.b2)(b1 b2^T + b2 b1^T)] / |b1 x b2|^2``
    for tangent-plane noise ``sigma1``, ``sigma2`` [rad] per axis (same convention as
    :func:`gnbverify.estimation.wahba.quest_covariance_nb`). Variance about the anchor: ``(sigma2^2 + (b1.b2)^2 sigma1^2)/|b1 x b2|^2``.
    """
    p = np.zeros((3, 3))
    u1, u2 = np.empty(3), np.empty(3)
    n1 = np.sqrt(b1[0] ** 2 + b1[1] ** 2 + b1[2] ** 2)
    n2 = np.sqrt(b2[0] ** 2 + b2[1] ** 2 + b2[2] ** 2)
    if not (n1 > 0.0 and n2 > 0.0 and np.isfinite(n1) and np.isfinite(n2)):
        return p, False
    if not (sigma1 > 0.0 and sigma2 > 0.0 and np.isfinite(sigma1) and np.isfinite(sigma2)):
        return p, False
    for i in range(3):
        u1[i], u2[i] = b1[i] / n1, b2[i] / n2
    c = u1[0] * u2[0] + u1[1] * u2[1] + u1[2] * u2[2]
    s2 = 1.0 - c * c
    if not s2 >= np.sin(min_separation_rad) ** 2:
        return p, False
    v1, v2 = sigma1 * sigma1, sigma2 * sigma2
    for i in range(3):
        p[i, i] = v1
        for j in range(3):
            p[i, j] += ((v2 - v1) * u1[i] * u1[j] + v1 * c * (u1[i] * u2[j] + u2[i] * u1[j])) / s2
    return p, True


def _batched_vectors(*vs: np.ndarray) -> tuple[tuple[int, ...], list[np.ndarray]]:
    arrs = np.broadcast_arrays(*[np.asarray(v, dtype=float) for v in vs])
    if arrs[0].shape[-1:] != (3,):
        raise ValueError("vectors must have a last axis of length 3")
    shape = arrs[0].shape[:-1]
    return shape, [np.ascontiguousarray(a.reshape(-1, 3)) for a in arrs]


def triad(
    b1: np.ndarray,
    b2: np.ndarray,
    r1: np.ndarray,
    r2: np.ndarray,
    anchor: int = 1,
    min_separation_rad: float = MIN_SEPARATION_RAD,
) -> np.ndarray:
    """TRIAD attitude ``q`` (..., 4) with ``b ≈ A(q) r`` from body ``b1, b2`` and ECI ``r1, r2`` (..., 3).

    ``anchor`` (1 or 2) is the pair matched exactly (M&C sec. 5.2): choose the more accurate
    sensor. Inputs need not be unit vectors. Raises ``ValueError`` for zero/NaN vectors or a pair
    closer to (anti-)parallel than ``min_separation_rad`` [rad]. Returns ``q4 >= 0``.
    """
    if anchor not in (1, 2):
        raise ValueError(f"anchor must be 1 or 2, got {anchor!r}")
    shape, (b1f, b2f, r1f, r2f) = _batched_vectors(b1, b2, r1, r2)
    if anchor == 2:
        b1f, b2f, r1f, r2f = b2f, b1f, r2f, r1f
    out = np.empty((b1f.shape[0], 4))
    for k in range(b1f.shape[0]):
        q, ok = triad_nb(b1f[k], b2f[k], r1f[k], r2f[k], float(min_separation_rad))
        if not ok:
            raise ValueError(
                "TRIAD is undefined: a vector is zero or not finite, or a pair is (anti-)parallel "
                f"within {min_separation_rad:.3g} rad (problem index {k})"
            )
        out[k] = q
    return out.reshape(shape + (4,))


def triad_covariance(
    b1: np.ndarray, b2: np.ndarray, sigma1: float, sigma2: float, min_separation_rad: float = MIN_SEPARATION_RAD
) -> np.ndarray:
    """TRIAD attitude-error covariance (..., 3, 3) [rad^2], anchor ``b1``; see :func:`triad_covariance_nb`."""
    shape, (b1f, b2f) = _batched_vectors(b1, b2)
    out = np.empty((b1f.shape[0], 3, 3))
    for k in range(b1f.shape[0]):
        p, ok = triad_covariance_nb(b1f[k], b2f[k], float(sigma1), float(sigma2), float(min_separation_rad))
        if not ok:
            raise ValueError(f"problem {k}: degenerate pair or non-positive sigma")
        out[k] = p
    return out.reshape(shape + (3, 3))
