"""The paper's sensor-selection logic for attitude determination (sec. "Attitude Determination").

Per flight-software tick, in order of preference:

1. **Star tracker (QUEST)** on the tracked star vectors, equally weighted, when the tracker is
   enabled by the mode logic (not during detumbling), reports valid (started up, not failed, no
   Sun/Earth/Moon exclusion) and tracks at least two usable stars.
2. **Sun sensors + magnetometer (TRIAD)** otherwise, when both vectors are valid and separated by
   at least ``min_sun_mag_separation_rad``. The magnetometer is the anchor (matched exactly):
   the paper credits it with about 1 deg attitude knowledge against 1.25 deg RMS for the Sun
   sensors, and TRIAD's error is set by the non-anchor vector.
3. **Propagation** of the previous estimate with the last rate estimate,
   ``q_k = exp(U(omega) dt / 2) q_{k-1}`` (``q' = 1/2 Xi(q) omega``), when no measurement pair is
   available, e.g. in eclipse without the star tracker; the estimate is flagged as propagated.
4. **None** when nothing is measured and there is no previous estimate to propagate.

The source is a :class:`~gnbverify.estimation.sources.Source` code so the kernel runs inside the
compiled closed loop; callers that run an MEKF can use its prediction instead of step 3.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from gnbverify.estimation.rates import propagate_quat_into_nb
from gnbverify.estimation.sources import Source
from gnbverify.estimation.triad import MIN_SEPARATION_RAD, triad_into_nb
from gnbverify.estimation.wahba import quest_in_work_nb, quest_work_size


TRIAD_MIN_SEPARATION_RAD = float(np.deg2rad(5.0))
"""Smallest Sun-to-field angle [rad] at which the logic trusts TRIAD. Its error about the
magnetometer axis is about ``sigma_sun / sin(angle)``: 14 deg at 5 deg with the 1.25 deg Sun
sensors, beyond which propagating the last estimate for a few ticks is the better choice."""


@njit(cache=True)
def determine_attitude_into_nb(
    s_body: np.ndarray,
    sun_valid: bool,
    s_eci: np.ndarray,
    b_body: np.ndarray,
    mag_valid: bool,
    b_eci: np.ndarray,
    star_body: np.ndarray,
    star_eci: np.ndarray,
    star_count: int,
    star_valid: bool,
    star_tracker_enabled: bool,
    q_prev: np.ndarray,
    prev_valid: bool,
    omega_body: np.ndarray,
    dt: float,
    min_sun_mag_separation_rad: float,
    q: np.ndarray,
    work: np.ndarray,
) -> int:
    """One tick of the selection logic (module doc): writes the quaternion into ``q`` (not
    ``q_prev``: a solver that refuses its problem leaves NaN there) and returns its source.
    ``work``: scratch of at least ``k + quest_work_size(k)`` for ``k`` stars
    (:func:`~gnbverify.estimation.wahba.quest_work_size`; the equal weights and QUEST's arrays).

    ``s_body``/``s_eci``: measured and reference Sun directions; ``b_body``/``b_eci``: measured and
    model magnetic field (any scale); ``star_body``/``star_eci`` (k, 3): tracked star directions
    and their catalogue directions, the first ``star_count`` rows used; ``q_prev``/``prev_valid``:
    previous estimate; ``omega_body`` [rad/s]: last rate estimate; ``dt`` [s]: tick.
    """
    if star_tracker_enabled and star_valid and star_count >= 2:
        n = min(star_count, star_body.shape[0])
        weights = work[:n]
        weights[:] = 1.0
        if quest_in_work_nb(star_body[:n], star_eci[:n], weights, MIN_SEPARATION_RAD, q, work[n:]):
            return Source.QUEST
    if sun_valid and mag_valid:
        if triad_into_nb(b_body, s_body, b_eci, s_eci, min_sun_mag_separation_rad, q):
            return Source.TRIAD
    if prev_valid:
        propagate_quat_into_nb(q_prev, omega_body, dt, q)
        return Source.PROPAGATED
    q[:] = q_prev
    return Source.NONE


def determine_attitude(
    s_body: np.ndarray,
    sun_valid: bool,
    s_eci: np.ndarray,
    b_body: np.ndarray,
    b_eci: np.ndarray,
    star_body: np.ndarray,
    star_eci: np.ndarray,
    star_valid: bool,
    q_prev: np.ndarray,
    omega_body: np.ndarray,
    dt: float,
    *,
    mag_valid: bool = True,
    prev_valid: bool = True,
    star_tracker_enabled: bool = True,
    min_sun_mag_separation_rad: float = TRIAD_MIN_SEPARATION_RAD,
) -> tuple[np.ndarray, int]:
    """Python wrapper of :func:`determine_attitude_into_nb`; all stars in ``star_body`` (k, 3) are used."""
    star_body = np.ascontiguousarray(np.reshape(star_body, (-1, 3)), dtype=float)
    star_eci = np.ascontiguousarray(np.reshape(star_eci, (-1, 3)), dtype=float)
    if star_body.shape != star_eci.shape:
        raise ValueError("star_body and star_eci must have the same shape (k, 3)")
    vec = [np.ascontiguousarray(v, dtype=float) for v in (s_body, s_eci, b_body, b_eci, q_prev, omega_body)]
    if [v.shape for v in vec] != [(3,)] * 4 + [(4,), (3,)]:
        raise ValueError("vectors must have shape (3,) and q_prev shape (4,)")
    q = np.empty(4)
    k = star_body.shape[0]
    source = determine_attitude_into_nb(
        vec[0],
        bool(sun_valid),
        vec[1],
        vec[2],
        bool(mag_valid),
        vec[3],
        star_body,
        star_eci,
        star_body.shape[0],
        bool(star_valid),
        bool(star_tracker_enabled),
        vec[4],
        bool(prev_valid),
        vec[5],
        float(dt),
        float(min_sun_mag_separation_rad),
        q,
        np.empty(k + quest_work_size(k)),
    )
    return q, int(source)
