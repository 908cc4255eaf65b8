"""Optimal attitude from n >= 2 weighted vector pairs: Wahba's problem (QUEST and Davenport's q-method).

Wahba's loss ``L(A) = 1/2 sum w_i |b_i - A r_i|^2`` is minimised by the quaternion maximising
``q^T K q`` with Davenport's matrix (M&C sec. 5.3.1)

    K = [[S - sigma I, z], [z^T, sigma]],  B = sum w_i b_i r_i^T,  S = B + B^T,
    sigma = tr B,  z = sum w_i b_i x r_i,

i.e. the eigenvector of its largest eigenvalue ``lambda_1`` (eigenvalues
``lambda_1 >= lambda_2 >= lambda_3 >= lambda_4``, all in [-1, 1] for weights summing to 1).

* :func:`davenport` takes that eigenvector from a symmetric eigen-decomposition
  (``np.linalg.eigh``, LAPACK), which is backward stable: the eigenvector is exact for a ``K``
  perturbed by ``O(eps)``, so the attitude carries a rounding error of order ``eps / gap`` with
  the eigen-gap ``gap = lambda_1 - lambda_2`` (Davis-Kahan). That is the problem's own
  precision. For two noise-free vectors ``gap = 1 - sqrt(1 - 4 w_1 w_2 sin^2(angle))
  ~ 2 w_1 w_2 sin^2(angle)``: the information about the rotation about the strong vector.
* :func:`quest` (Shuster & Oh 1981; M&C sec. 5.3.3) finds ``lambda_1`` by Newton-Raphson on the
  characteristic quartic ``f`` from ``lambda_0 = sum w_i = 1`` (monotone from above) and forms
  the eigenvector in closed form, ``q ∝ [(alpha I + beta S + S^2) z, gamma]``. That vector is
  ``adj(lambda I - K)`` applied to the 4th axis, proportional to ``q * q4``: it vanishes for
  180 deg rotations. The method of sequential rotations (Shuster & Oh) then solves in a reference
  frame turned by 180 deg about x, y or z (``B -> B T_i``), where ``|q4'| >= 1/2``, and turns
  back, ``q = q' ⊗ e_i``.

Why textbook QUEST fails, and what is done about it. The quartic's root is ill-conditioned where
the eigenvalue is not: rounding in ``f`` (``eps_f``, a few ``eps`` for weights summing to 1)
moves the Newton root by ``eps_f / f'(lambda_1)``, ``f'(lambda_1) = prod_{k>1} (lambda_1 -
lambda_k)``, and the closed form at a ``lambda`` off by ``d`` mixes in the second eigenvector in
the ratio ``d / gap``. Textbook QUEST therefore errs by ``eps_f / (f' gap)``, at least
``eps_f / (4 gap^2)``: for a 1 arcsec star-tracker vector and a 2 deg Sun-sensor vector
(weights 1/sigma^2, ratio 5e7, gap ~ 1e-8) that is of order one, and the attitude came out up to
180 deg from the optimum. Here

1. the Newton root is refined once by the Rayleigh quotient of the closed-form vector,
   ``lambda' = v^T K v / v^T v``. A symmetric matrix's eigenvalues are well conditioned, so
   ``lambda'`` is off by ``m^2 gap + O(eps)`` for a mixing ratio ``m``, and the closed form at
   ``lambda'`` has Davenport's ``eps / gap`` precision;
2. where the quartic is too flat for that, ``f'(lambda) < QUEST_MIN_SLOPE = 1e-3`` (weights
   summing to 1), QUEST falls back to the symmetric eigen-decomposition (Davenport). Above the
   threshold ``gap >= f' / 4`` (the other two factors of ``f'`` are at most 2 each), so the
   Newton mixing is ``m <= 4 eps_f / f'^2 < 1e-8`` and one refinement leaves ``m^2 < eps``.
   Star-tracker problems (3-10 equally weighted stars in a 30 deg field) stay on the fast path
   (smallest ``f'`` 6.6e-3 over 3,000 random fields); very unequal weights or nearly collinear
   vectors take the fallback.

Both solvers refuse (``ok`` False, ``ValueError`` in the wrappers) problems whose eigen-gap is at
most :data:`DEGENERATE_GAP` (``1e-12``, weights summing to 1): the optimum is then not unique to
working precision (rounding alone would move it by ``eps / gap >= 2e-4`` rad). They accept the
same problems: QUEST's fast path needs ``f' >= 1e-3``, hence a gap of at least ``2.5e-4``, and
below that runs Davenport's code.

QUEST is a fast way of computing Davenport's solution, not a different estimate: the paper's
claim that QUEST is "more precise but more computationally expensive" than the q-method is
backwards (it is cheaper, and equal to rounding: the tests check agreement with Davenport, with
SVD solutions and with the ``ahrs`` package within ``100 eps / gap``; measured against an
extended-precision solution QUEST and Davenport are within ``8 eps / gap``).

Weights are normalised to sum 1 internally (the solution does not depend on their scale).
Zero-weight pairs are ignored (their vectors may be NaN: handy for padded star lists).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from gnbverify.attitude import quat_multiply_into_nb
from gnbverify.estimation.triad import MIN_SEPARATION_RAD

DEGENERATE_GAP = 1.0e-12
"""Eigen-gap ``lambda_1 - lambda_2`` of ``K`` (weights summing to 1) at or below which both
solvers refuse the problem: its optimal attitude is not unique to working precision."""

QUEST_MIN_SLOPE = 1.0e-3
"""Slope ``f'(lambda_1) = prod_{k>1} (lambda_1 - lambda_k)`` of the characteristic quartic at the
Newton root below which :func:`quest_nb` falls back to the eigen-decomposition (module doc)."""

@njit(cache=True)
def _attitude_profile_into_nb(
    b: np.ndarray, r: np.ndarray, w: np.ndarray, min_separation_rad: float, bu: np.ndarray, ru: np.ndarray,
    bm: np.ndarray,
) -> bool:
    """Attitude profile matrix ``B = sum w_i b_i r_i^T`` (weights normalised, vectors unit), into ``bm``.

    ``bu``, ``ru`` (n, 3) receive the unit vectors (scratch). Returns False for negative/non-finite
    weights, a non-finite or zero vector with positive weight, or when no pair of weighted vectors
    is separated by ``min_separation_rad`` in both frames (the attitude is then unobservable).
    """
    n = b.shape[0]
    bm[:, :] = 0.0
    if r.shape[0] != n or w.shape[0] != n:
        return False
    wsum = 0.0
    for i in range(n):
        if not (np.isfinite(w[i]) and w[i] >= 0.0):
            return False
        if w[i] == 0.0:
            continue
        nb = np.sqrt(b[i, 0] ** 2 + b[i, 1] ** 2 + b[i, 2] ** 2)
        nr = np.sqrt(r[i, 0] ** 2 + r[i, 1] ** 2 + r[i, 2] ** 2)
        if not (nb > 0.0 and nr > 0.0 and np.isfinite(nb) and np.isfinite(nr)):
            return False
        for j in range(3):
            bu[i, j] = b[i, j] / nb
            ru[i, j] = r[i, j] / nr
        wsum += w[i]
    if not wsum > 0.0:
        return False
    smin2 = np.sin(min_separation_rad) ** 2
    observable = False
    for i in range(n):
        if w[i] == 0.0 or observable:
            continue
        for k in range(i + 1, n):
            if w[k] == 0.0:
                continue
            cb = (
                (bu[i, 1] * bu[k, 2] - bu[i, 2] * bu[k, 1]) ** 2
                + (bu[i, 2] * bu[k, 0] - bu[i, 0] * bu[k, 2]) ** 2
                + (bu[i, 0] * bu[k, 1] - bu[i, 1] * bu[k, 0]) ** 2
            )
            cr = (
                (ru[i, 1] * ru[k, 2] - ru[i, 2] * ru[k, 1]) ** 2
                + (ru[i, 2] * ru[k, 0] - ru[i, 0] * ru[k, 2]) ** 2
                + (ru[i, 0] * ru[k, 1] - ru[i, 1] * ru[k, 0]) ** 2
            )
            if cb >= smin2 and cr >= smin2:
                observable = True
                break
    if not observable:
        return False
    for i in range(n):
        if w[i] == 0.0:
            continue
        wi = w[i] / wsum
        for j in range(3):
            for m in range(3):
                bm[j, m] += wi * bu[i, j] * ru[i, m]
    return True


@njit(cache=True)
def _profile_invariants_into_nb(bm: np.ndarray, s: np.ndarray, zv: np.ndarray) -> tuple[float, float, float]:
    """``S = B + B^T`` into ``s`` and the rows ``z``, ``S z``, ``S^2 z`` into ``zv`` (3 x 3);
    returns ``(sigma = tr B, kappa = tr adj S, Delta = det S)``."""
    for i in range(3):
        for j in range(3):
            s[i, j] = bm[i, j] + bm[j, i]
    sigma = bm[0, 0] + bm[1, 1] + bm[2, 2]
    z, sz, ssz = zv[0], zv[1], zv[2]
    z[0], z[1], z[2] = bm[1, 2] - bm[2, 1], bm[2, 0] - bm[0, 2], bm[0, 1] - bm[1, 0]
    m00 = s[1, 1] * s[2, 2] - s[1, 2] * s[2, 1]
    m11 = s[0, 0] * s[2, 2] - s[0, 2] * s[2, 0]
    m22 = s[0, 0] * s[1, 1] - s[0, 1] * s[1, 0]
    m01 = s[1, 0] * s[2, 2] - s[1, 2] * s[2, 0]
    m02 = s[1, 0] * s[2, 1] - s[1, 1] * s[2, 0]
    delta = s[0, 0] * m00 - s[0, 1] * m01 + s[0, 2] * m02
    for i in range(3):
        sz[i] = s[i, 0] * z[0] + s[i, 1] * z[1] + s[i, 2] * z[2]
    for i in range(3):
        ssz[i] = s[i, 0] * sz[0] + s[i, 1] * sz[1] + s[i, 2] * sz[2]
    return sigma, m00 + m11 + m22, delta


@njit(cache=True)
def _quest_eigvec_into_nb(
    sigma: float, zv: np.ndarray, kappa: float, delta: float, lam: float, v: np.ndarray
) -> float:
    """Unnormalised optimal quaternion ``[x, gamma]`` for the profile invariants (``zv``: rows
    ``z``, ``S z``, ``S^2 z``) and eigenvalue ``lam``, into ``v``; returns its norm.

    Shuster's closed form (M&C sec. 5.3.3): ``alpha = lam^2 - sigma^2 + kappa``,
    ``beta = lam - sigma``, ``gamma = (lam + sigma) alpha - Delta``,
    ``x = (alpha I + beta S + S^2) z``.
    """
    alpha = lam * lam - sigma * sigma + kappa
    beta = lam - sigma
    for i in range(3):
        v[i] = alpha * zv[0, i] + beta * zv[1, i] + zv[2, i]
    v[3] = (lam + sigma) * alpha - delta
    return np.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2 + v[3] ** 2)


@njit(cache=True)
def _rayleigh_quotient_nb(s: np.ndarray, sigma: float, z: np.ndarray, v: np.ndarray) -> float:
    """``v^T K v / v^T v`` with ``K v = [(S - sigma I) x + z v4, z.x + sigma v4]`` (M&C eq. 5.17)."""
    num = 0.0
    for i in range(3):
        kvi = s[i, 0] * v[0] + s[i, 1] * v[1] + s[i, 2] * v[2] - sigma * v[i] + z[i] * v[3]
        num += v[i] * kvi
    num += v[3] * (z[0] * v[0] + z[1] * v[1] + z[2] * v[2] + sigma * v[3])
    return num / (v[0] ** 2 + v[1] ** 2 + v[2] ** 2 + v[3] ** 2)


@njit(cache=True)
def _quest_lambda_nb(
    sigma: float, z: np.ndarray, sz: np.ndarray, kappa: float, delta: float
) -> tuple[float, float]:
    """``(lambda_1, f'(lambda_1))`` by Newton-Raphson on Shuster's characteristic quartic from ``lambda = 1``.

    ``f = lam^4 - (a + b) lam^2 - c lam + (a b + c sigma - d)`` with ``a = sigma^2 - kappa``,
    ``b = sigma^2 + z.z``, ``c = Delta + z.S z``, ``d = z.S^2 z`` (M&C eq. 5.49, weights summing
    to 1). All roots are real and at most 1, so from 1 the iteration decreases monotonically to
    ``lambda_1``; it stops when the step drops to 1e-15 or stops being positive (``f`` at
    rounding level). The slope is the quartic's derivative at the last iterate.
    """
    a = sigma * sigma - kappa
    bq = sigma * sigma + z[0] * z[0] + z[1] * z[1] + z[2] * z[2]
    c = delta + z[0] * sz[0] + z[1] * sz[1] + z[2] * sz[2]
    d = sz[0] * sz[0] + sz[1] * sz[1] + sz[2] * sz[2]
    const = a * bq + c * sigma - d
    lam = 1.0
    fp = 0.0
    for _ in range(100):
        f = ((lam * lam - (a + bq)) * lam - c) * lam + const
        fp = (4.0 * lam * lam - 2.0 * (a + bq)) * lam - c
        if not fp > 0.0:  # above the largest root f' > 0: a (near-)multiple root at rounding level
            break
        step = f / fp
        if not step > 0.0:
            break
        lam -= step
        if step <= 1e-15:
            break
    return lam, fp


@njit(cache=True)
def _q_method_nb(bm: np.ndarray) -> tuple[np.ndarray, bool]:
    """Davenport's q-method on profile ``bm``: eigenvector of ``K``'s largest eigenvalue, ``q4 >= 0``.

    ``ok`` False (``q`` NaN) when the eigen-gap is at most :data:`DEGENERATE_GAP`.
    """
    q = np.full(4, np.nan)
    sigma = bm[0, 0] + bm[1, 1] + bm[2, 2]
    k = np.empty((4, 4))
    for i in range(3):
        for j in range(3):
            k[i, j] = bm[i, j] + bm[j, i]
        k[i, i] -= sigma
    k[0, 3] = k[3, 0] = bm[1, 2] - bm[2, 1]
    k[1, 3] = k[3, 1] = bm[2, 0] - bm[0, 2]
    k[2, 3] = k[3, 2] = bm[0, 1] - bm[1, 0]
    k[3, 3] = sigma
    vals, vecs = np.linalg.eigh(k)
    if not vals[3] - vals[2] > DEGENERATE_GAP:
        return q, False
    for i in range(4):
        q[i] = vecs[i, 3]
    if q[3] < 0.0:
        q = -q
    return q / np.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2), True


@njit(cache=True)
def _q_method_into_nb(bm: np.ndarray, q: np.ndarray) -> bool:
    """:func:`_q_method_nb` into ``q``."""
    qd, ok = _q_method_nb(bm)
    q[:] = qd
    return ok


QUEST_WORK_PER_VECTOR = 6
"""Floats of QUEST's work array per vector (its unit vectors in both frames)."""
QUEST_WORK_FIXED = 66
"""Floats of QUEST's work array for the matrices (6 x 3 x 3) and the quaternions (3 x 4)."""


@njit(cache=True)
def quest_work_size(n: int) -> int:
    """Length of the work array :func:`quest_in_work_nb` needs for ``n`` vectors."""
    return QUEST_WORK_PER_VECTOR * n + QUEST_WORK_FIXED


@njit(cache=True)
def quest_into_nb(b: np.ndarray, r: np.ndarray, w: np.ndarray, min_separation_rad: float, q: np.ndarray) -> bool:
    """QUEST quaternion (ECI to body) from body ``b`` (n,3), ECI ``r`` (n,3), weights ``w`` (n,), into ``q``.

    Shuster & Oh (1981), M&C sec. 5.3.3: Newton on the characteristic quartic, closed-form
    eigenvector, sequential rotations beyond 120 deg, one Rayleigh-quotient refinement of the
    eigenvalue; the symmetric eigen-decomposition instead where the quartic's slope at its root is
    below :data:`QUEST_MIN_SLOPE` (module doc). Writes ``q`` with ``q4 >= 0`` and returns ``ok``;
    ``ok`` False (``q`` NaN) on degenerate input, exactly as :func:`davenport_nb`.
    :func:`quest_in_work_nb` in a new work array.
    """
    return quest_in_work_nb(b, r, w, min_separation_rad, q, np.empty(quest_work_size(b.shape[0])))


@njit(cache=True)
def quest_in_work_nb(b: np.ndarray, r: np.ndarray, w: np.ndarray, min_separation_rad: float, q: np.ndarray,
                     work: np.ndarray) -> bool:
    """:func:`quest_into_nb` in the caller's ``work`` array (at least :func:`quest_work_size` of
    ``n``; the flight software's, made once per run), which it writes before it reads."""
    n = b.shape[0]
    # the solution's vectors and matrices as views of the work array: the unit vectors; the
    # profile B, and S and the rows z, S z, S^2 z of the frame solved in and of a frame turned by
    # 180 deg (with its B); the closed-form vectors of the two frames and the turn's quaternion
    o = QUEST_WORK_PER_VECTOR * n
    units = work[:o].reshape((2, n, 3))
    mats = work[o : o + 54].reshape((6, 3, 3))
    vecs = work[o + 54 : o + QUEST_WORK_FIXED].reshape((3, 4))
    bm, s, zv, bt, s_t, zv_t = mats[0], mats[1], mats[2], mats[3], mats[4], mats[5]
    v, v_t = vecs[0], vecs[1]
    if not _attitude_profile_into_nb(b, r, w, min_separation_rad, units[0], units[1], bm):
        q[:] = np.nan
        return False
    sigma, kappa, delta = _profile_invariants_into_nb(bm, s, zv)
    lam, slope = _quest_lambda_nb(sigma, zv[0], zv[1], kappa, delta)  # invariant under the frame turns below
    if not slope >= QUEST_MIN_SLOPE:
        return _q_method_into_nb(bm, q)
    nv = _quest_eigvec_into_nb(sigma, zv, kappa, delta, lam, v)
    # at the eigenvalue v = f'(lambda_1) q4 q, so |v| / f' estimates |q4| of this frame's solution
    # (robust where q4 ~ 0 and v is rounding noise, unlike |gamma| / |v|)
    best_ratio = nv / slope
    best_axis = -1
    if not best_ratio >= 0.5:  # rotation beyond 120 deg: solve in frames turned by 180 deg
        for axis in range(3):
            bt[:, :] = bm
            for col in range(3):
                if col != axis:  # B T_i with T_i = 2 e_i e_i^T - I
                    for row in range(3):
                        bt[row, col] = -bt[row, col]
            sigma_t, kappa_t, delta_t = _profile_invariants_into_nb(bt, s_t, zv_t)
            nt = _quest_eigvec_into_nb(sigma_t, zv_t, kappa_t, delta_t, lam, v_t)
            ratio = nt / slope
            if ratio > best_ratio:  # solve in the turned frame: swap the two frames' buffers
                best_ratio, best_axis = ratio, axis
                sigma, kappa, delta = sigma_t, kappa_t, delta_t
                s, zv, v, s_t, zv_t, v_t = s_t, zv_t, v_t, s, zv, v
            if ratio >= 0.5:  # max_i |q_i| >= 1/2 guarantees one of the three frames passes
                break
    lam = _rayleigh_quotient_nb(s, sigma, zv[0], v)
    nv = _quest_eigvec_into_nb(sigma, zv, kappa, delta, lam, v_t)
    if not (nv > 0.0 and np.isfinite(nv)):
        return _q_method_into_nb(bm, q)
    if best_axis >= 0:  # back from the turned frame: q = q' ⊗ e_i
        e = vecs[2]
        e[:] = 0.0
        e[best_axis] = 1.0
        for i in range(4):
            v[i] = v_t[i] / nv
        quat_multiply_into_nb(v, e, q)
    else:
        for i in range(4):
            q[i] = v_t[i] / nv
    if q[3] < 0.0:
        for i in range(4):
            q[i] = -q[i]
    return True


@njit(cache=True)
def quest_nb(
    b: np.ndarray, r: np.ndarray, w: np.ndarray, min_separation_rad: float = MIN_SEPARATION_RAD
) -> tuple[np.ndarray, bool]:
    """:func:`quest_into_nb` returning ``(q, ok)``, ``q`` a new array."""
    q = np.empty(4)
    ok = quest_into_nb(b, r, w, min_separation_rad, q)
    return q, ok


@njit(cache=True)
def davenport_nb(
    b: np.ndarray, r: np.ndarray, w: np.ndarray, min_separation_rad: float = MIN_SEPARATION_RAD
) -> tuple[np.ndarray, bool]:
    """Davenport's q-method (M&C sec. 5.3.1): eigenvector of the largest eigenvalue of ``K``.

    Same inputs and failure flag as :func:`quest_nb`; also fails if the eigen-gap is at most
    :data:`DEGENERATE_GAP` (optimum not unique to working precision).
    """
    n = b.shape[0]
    bm = np.empty((3, 3))
    if not _attitude_profile_into_nb(b, r, w, min_separation_rad, np.empty((n, 3)), np.empty((n, 3)), bm):
        return np.full(4, np.nan), False
    return _q_method_nb(bm)

@njit(cache=True)
def inv3_nb(m: np.ndarray) -> tuple[np.ndarray, float]:
    """Inverse of a 3 x 3 matrix by the adjugate, and its determinant (callers judge singularity)."""
    inv = np.empty((3, 3))
    inv[0, 0] = m[1, 1] * m[2, 2] - m[1, 2] * m[2, 1]
    inv[0, 1] = m[0, 2] * m[2, 1] - m[0, 1] * m[2, 2]
    inv[0, 2] = m[0, 1] * m[1, 2] - m[0, 2] * m[1, 1]
    inv[1, 0] = m[1, 2] * m[2, 0] - m[1, 0] * m[2, 2]
    inv[1, 1] = m[0, 0] * m[2, 2] - m[0, 2] * m[2, 0]
    inv[1, 2] = m[0, 2] * m[1, 0] - m[0, 0] * m[1, 2]
    inv[2, 0] = m[1, 0] * m[2, 1] - m[1, 1] * m[2, 0]
    inv[2, 1] = m[0, 1] * m[2, 0] - m[0, 0] * m[2, 1]
    inv[2, 2] = m[0, 0] * m[1, 1] - m[0, 1] * m[1, 0]
    det = m[0, 0] * inv[0, 0] + m[0, 1] * inv[1, 0] + m[0, 2] * inv[2, 0]
    if det != 0.0:
        for i in range(3):
            for j in range(3):
                inv[i, j] /= det
    return inv, det


@njit(cache=True)
def quest_covariance_nb(
    b: np.ndarray, sigmas: np.ndarray, min_separation_rad: float = MIN_SEPARATION_RAD
) -> tuple[np.ndarray, bool]:
    """Attitude-error covariance [rad^2] of the Wahba/QUEST solution (body axes), ``(P, ok)``.

    QUEST measurement model (Shuster & Oh 1981; M&C ch. 5): each unit ``b_i`` carries isotropic
    noise of ``sigmas[i]`` [rad] per axis in its tangent plane, the weights are ``1/sigma_i^2``,
    and to first order ``P = [sum sigma_i^-2 (I - b_i b_i^T)]^-1`` for the error angle ``dtheta``
    with ``A_true = (I - [dtheta x]) A_est``. For n vectors spread evenly ``P ~ 1.5 sigma^2/n I``.
    ``ok`` is False for a non-positive sigma, a zero/non-finite vector, or when no two vectors are
    ``min_separation_rad`` apart (collinear: the attitude about their axis is unobservable). The
    test is geometric, as in the solvers, so very unequal sigmas do not trip it.
    """
    n = b.shape[0]
    info = np.zeros((3, 3))
    u = np.empty((n, 3))
    for i in range(n):
        nb = np.sqrt(b[i, 0] ** 2 + b[i, 1] ** 2 + b[i, 2] ** 2)
        if not (sigmas[i] > 0.0 and np.isfinite(sigmas[i]) and nb > 0.0 and np.isfinite(nb)):
            return info, False
        for j in range(3):
            u[i, j] = b[i, j] / nb
    smin2 = np.sin(min_separation_rad) ** 2
    observable = False
    for i in range(n):
        for k in range(i + 1, n):
            c = u[i, 0] * u[k, 0] + u[i, 1] * u[k, 1] + u[i, 2] * u[k, 2]
            if 1.0 - c * c >= smin2:
                observable = True
                break
        if observable:
            break
    if not observable:
        return info, False
    for i in range(n):
        wi = 1.0 / (sigmas[i] * sigmas[i])
        for j in range(3):
            info[j, j] += wi
            for m in range(3):
                info[j, m] -= wi * u[i, j] * u[i, m]
    p, det = inv3_nb(info)
    return p, bool(det > 0.0 and np.isfinite(det))


# --------------------------------------------------------------------------- numpy wrappers


def _batched_problem(b_body: np.ndarray, r_eci: np.ndarray, weights: np.ndarray):
    b = np.asarray(b_body, dtype=float)
    r = np.asarray(r_eci, dtype=float)
    w = np.asarray(weights, dtype=float)
    if b.ndim < 2 or b.shape[-1] != 3 or r.shape != b.shape or w.shape != b.shape[:-1]:
        raise ValueError("need b_body and r_eci of shape (..., n, 3) and weights of shape (..., n)")
    shape, n = b.shape[:-2], b.shape[-2]
    return (
        shape,
        np.ascontiguousarray(b.reshape(-1, n, 3)),
        np.ascontiguousarray(r.reshape(-1, n, 3)),
        np.ascontiguousarray(w.reshape(-1, n)),
    )


def _solve(kernel, name: str, b_body, r_eci, weights, min_separation_rad: float) -> np.ndarray:
    shape, b, r, w = _batched_problem(b_body, r_eci, weights)
    out = np.empty((b.shape[0], 4))
    for k in range(b.shape[0]):
        q, ok = kernel(b[k], r[k], w[k], float(min_separation_rad))
        if not ok:
            raise ValueError(
                f"{name}: degenerate problem {k}: needs non-negative finite weights, finite non-zero "
                f"weighted vectors and at least two of them separated by more than "
                f"{min_separation_rad:.3g} rad in both frames"
            )
        out[k] = q
    return out.reshape(shape + (4,))


def quest(
    b_body: np.ndarray, r_eci: np.ndarray, weights: np.ndarray, min_separation_rad: float = MIN_SEPARATION_RAD
) -> np.ndarray:
    """QUEST attitude ``q`` (..., 4), ``b ≈ A(q) r``, from ``b_body``, ``r_eci`` (..., n, 3), ``weights`` (..., n).

    See :func:`quest_nb`. Raises ``ValueError`` on degenerate input (module doc). ``q4 >= 0``.
    """
    return _solve(quest_nb, "QUEST", b_body, r_eci, weights, min_separation_rad)


def davenport(
    b_body: np.ndarray, r_eci: np.ndarray, weights: np.ndarray, min_separation_rad: float = MIN_SEPARATION_RAD
) -> np.ndarray:
    """Davenport q-method attitude (..., 4); same interface and errors as :func:`quest`."""
    return _solve(davenport_nb, "Davenport", b_body, r_eci, weights, min_separation_rad)


def quest_covariance(
    b_body: np.ndarray, sigmas: np.ndarray, min_separation_rad: float = MIN_SEPARATION_RAD
) -> np.ndarray:
    """Attitude-error covariance (..., 3, 3) [rad^2] of the Wahba solution; see :func:`quest_covariance_nb`.

    ``b_body`` (..., n, 3), ``sigmas`` (..., n) [rad]. Raises ``ValueError`` for collinear vectors
    or non-positive sigmas.
    """
    b = np.asarray(b_body, dtype=float)
    s = np.asarray(sigmas, dtype=float)
    if b.ndim < 2 or b.shape[-1] != 3 or s.shape != b.shape[:-1]:
        raise ValueError("need b_body (..., n, 3) and sigmas (..., n)")
    shape, n = b.shape[:-2], b.shape[-2]
    bf = np.ascontiguousarray(b.reshape(-1, n, 3))
    sf = np.ascontiguousarray(s.reshape(-1, n))
    out = np.empty((bf.shape[0], 3, 3))
    for k in range(bf.shape[0]):
        p, ok = quest_covariance_nb(bf[k], sf[k], float(min_separation_rad))
        if not ok:
            raise ValueError(
                f"problem {k}: sigmas must be positive and finite and the vectors not collinear "
                "(the attitude about their common axis is unobservable)"
            )
        out[k] = p
    return out.reshape(shape + (3, 3))
