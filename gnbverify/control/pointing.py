"""Desired attitude for pointing the camera at a fixed star.

Paper section "Slew and Tracking Maneuvers", eq. (desiredquaternion), and section
"Re-Pointing" (the targets themselves: :data:`gnbverify.sensors.catalog.TARGETS`). The camera
boresight is a body axis, +x by default: the paper's construction rotates the ECI x axis ``i``
onto the target, i.e. it puts body +x on the target.

The roll about the camera boresight is free; three laws choose it
(``flight_software.desired_attitude``): ``paper`` (:func:`paper_desired_quaternion`, the minimal
rotation, blind to the star tracker), ``sun_avoiding`` (:func:`desired_quaternion`, the tracker
turned as far from the Sun as the roll allows) and ``sun_earth_avoiding``
(:func:`sun_earth_avoiding_quaternion`, the tracker kept clear of the Sun, the sunlit Earth and
the dark Earth over the coming orbit where such a roll exists).
"""

from __future__ import annotations

from typing import Literal, NamedTuple

import numpy as np

from ..attitude import axis_angle_to_quat, dcm_to_quat, quat_multiply, quat_to_dcm
from ..constants import MU_EARTH, R_EARTH
from ..environment.eclipse import illumination
from ..orbit.elements import elements_to_state, mean_to_true_anomaly, state_to_elements, true_to_mean_anomaly
from ..sensors.exclusions import TrackerExclusions
from ..sensors.star_tracker import StarTrackerParams, TrackerStatus, sun_earth_status_batch_nb


def paper_desired_quaternion(target_eci: np.ndarray) -> np.ndarray:
    """Desired attitude of paper eq. (desiredquaternion): the rotation taking ``i`` onto the target.

    The paper writes ``q_d = [cos(psi/2), u sin(psi/2)]`` (scalar first, unlike the rest of
    the paper) and ``psi = acos(i x r / |r|)``, a cross product where the dot product is
    meant. Implemented correctly: ``u = i x r / |i x r|``, ``psi = acos(i . r / |r|)``, and in
    scalar-last form ``q_d = [u sin(psi/2), cos(psi/2)]``. With M&C's frame-rotation
    convention, ``A(q_d) r_hat = i``: body +x is on the target. The roll about the
    boresight is whatever this minimal rotation gives; undefined for ``r`` along ``-i``.
    """
    r = np.asarray(target_eci, float)
    r = r / np.linalg.norm(r)
    i = np.array([1.0, 0.0, 0.0])
    axis = np.cross(i, r)
    s = np.linalg.norm(axis)
    if s < 1e-12:
        if r[0] > 0:
            return np.array([0.0, 0.0, 0.0, 1.0])
        raise ValueError("paper_desired_quaternion: target along -x ECI, rotation axis undefined")
    psi = np.arccos(np.clip(r[0], -1.0, 1.0))
    return np.concatenate([axis / s * np.sin(psi / 2), [np.cos(psi / 2)]])


def desired_quaternion(
    target_eci: np.ndarray,
    sun_eci: np.ndarray,
    boresight_body: np.ndarray = np.array([1.0, 0.0, 0.0]),
    keep_away_body: np.ndarray = np.array([0.0, 0.0, 1.0]),
) -> np.ndarray:
    """Attitude that puts ``boresight_body`` on the target and turns ``keep_away_body``
    (e.g. the star-tracker boresight) as far from the Sun as the roll about the target allows.

    The component of ``keep_away_body`` normal to the boresight is aligned with the component
    of the anti-Sun direction normal to the target (this maximises the Sun angle of
    ``keep_away_body``). Built like TRIAD from the two body/ECI pairs. If the Sun is
    (anti-)parallel to the target, any roll is as good: a fixed fallback axis is used.
    """
    r = np.asarray(target_eci, float) / np.linalg.norm(target_eci)
    s = np.asarray(sun_eci, float) / np.linalg.norm(sun_eci)
    b1 = np.asarray(boresight_body, float) / np.linalg.norm(boresight_body)
    k = np.asarray(keep_away_body, float)
    k_perp = k - (k @ b1) * b1
    if np.linalg.norm(k_perp) < 1e-9:
        raise ValueError("keep_away_body must not be parallel to the boresight")
    anti = -s - (-s @ r) * r
    if np.linalg.norm(anti) < 1e-9:  # Sun on the boresight line: roll is free
        anti = np.cross(r, [0.0, 0.0, 1.0]) if abs(r[2]) < 0.9 else np.cross(r, [1.0, 0.0, 0.0])
    return _two_axis_attitude(b1, k_perp, r, anti)


def _two_axis_attitude(b1: np.ndarray, b2: np.ndarray, r1: np.ndarray, r2: np.ndarray) -> np.ndarray:
    """Attitude with ``A r1 = b1`` exactly and ``A r2`` in the plane of ``b1, b2`` (TRIAD frames)."""

    def frame(v1, v2):
        t1 = v1 / np.linalg.norm(v1)
        t2 = np.cross(t1, v2)
        t2 /= np.linalg.norm(t2)
        return np.column_stack([t1, t2, np.cross(t1, t2)])

    return dcm_to_quat(frame(b1, b2) @ frame(r1, r2).T)


def sun_angle_of_axis(q: np.ndarray, axis_body: np.ndarray, sun_eci: np.ndarray) -> float:
    """Angle [rad] between a body axis and the Sun direction at attitude ``q``."""
    s_body = quat_to_dcm(q) @ (np.asarray(sun_eci, float) / np.linalg.norm(sun_eci))
    a = np.asarray(axis_body, float) / np.linalg.norm(axis_body)
    return float(np.arccos(np.clip(a @ s_body, -1.0, 1.0)))


class RollChoice(NamedTuple):
    """The roll chosen by :func:`sun_earth_avoiding_quaternion`."""

    q_body_eci: np.ndarray
    """Desired attitude (scalar last, ECI to body)."""
    roll: float
    """Its roll about the camera boresight from the ``sun_avoiding`` attitude [rad], in [0, 2 pi)."""
    availability: float
    """Fraction of the coming orbit (its samples) with the tracker clear of the Sun and the Earth."""
    margin_availability: float
    """The same, counting a sample clear only if every roll within the margin is clear there."""
    sun_angle: float
    """Angle from the tracker boresight to the Sun [rad]."""


def orbit_samples(r_eci: np.ndarray, v_eci: np.ndarray, n: int, fraction: float = 1.0) -> np.ndarray:
    """``n`` positions ``(n, 3)`` [m] over ``fraction`` (at most 1) of a Keplerian period from the
    state ``r_eci, v_eci`` (equal steps of mean anomaly, the first at the state; Curtis Algs. 3.1,
    4.2, 4.5)."""
    el = state_to_elements(r_eci, v_eci)
    m0 = true_to_mean_anomaly(el.nu, el.e)
    nu = mean_to_true_anomaly(m0 + 2.0 * np.pi * min(1.0, fraction) * np.arange(n) / n, el.e)
    r, _ = elements_to_state(el.a, el.e, el.i, el.raan, el.argp, nu)
    return r


def tracker_boresights_eci(q_body_eci: np.ndarray, st_boresight_body: np.ndarray) -> np.ndarray:
    """Tracker boresights in ECI ``A(q)^T b`` for attitudes ``(..., 4)``, shape ``(..., 3)``."""
    b = np.asarray(st_boresight_body, float) / np.linalg.norm(st_boresight_body)
    return np.einsum("...ji,j->...i", quat_to_dcm(q_body_eci), b)


def tracker_sun_earth_status(boresight_eci: np.ndarray, r_eci: np.ndarray, sun_eci: np.ndarray,
                             exclusions: TrackerExclusions, eclipse: str = "conical") -> np.ndarray:
    """:class:`~gnbverify.sensors.star_tracker.TrackerStatus` (``OK``, ``SUN`` or ``EARTH``) of each
    ECI tracker boresight ``(m, 3)`` at each position ``(n, 3)`` [m], shape ``(m, n)``, by the
    star tracker's own exclusion kernel
    (:func:`~gnbverify.sensors.star_tracker.sun_earth_status_batch_nb`). ``sun_eci`` the
    Earth-to-Sun vector [m] (one, or one per position); the Sun blinds only outside the
    ``eclipse`` model's full shadow."""
    b = np.ascontiguousarray(np.atleast_2d(boresight_eci), dtype=float)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    r = np.ascontiguousarray(np.atleast_2d(r_eci), dtype=float)
    sun = np.broadcast_to(np.asarray(sun_eci, float), r.shape)
    sun_dir = np.ascontiguousarray(sun - r)
    illum = np.ascontiguousarray(illumination(r, sun, eclipse), dtype=float)
    out = np.empty((b.shape[0], r.shape[0]), dtype=np.int64)
    sun_earth_status_batch_nb(b, r, sun_dir, illum, exclusions, out)
    return out


def target_observable(target_eci: np.ndarray, r_eci: np.ndarray, sun_eci: np.ndarray,
                      camera_sun_exclusion: float, earth_limb_margin: float = 100.0e3) -> np.ndarray:
    """Whether the camera can see the unit ``target_eci`` from each position ``r_eci`` ``(n, 3)``
    [m]: its line of sight clears the Earth raised by ``earth_limb_margin`` [m] and the Sun
    (Earth-to-Sun ``sun_eci`` [m], one or one per position) is more than ``camera_sun_exclusion``
    [rad] from it. The geometry of the closed loop's ``target_visible`` without the star tracker
    (:func:`gnbverify.simulation.closed_loop.target_visible_nb`), shape ``(n,)``."""
    r = np.atleast_2d(np.asarray(r_eci, float))
    u = np.asarray(target_eci, float) / np.linalg.norm(target_eci)
    rn = np.linalg.norm(r, axis=1)
    limb = np.arcsin(np.minimum(1.0, (R_EARTH + earth_limb_margin) / rn))
    nadir_angle = np.arccos(np.clip(-(r @ u) / rn, -1.0, 1.0))
    sun_dir = np.asarray(sun_eci, float) - r
    sun_dir /= np.linalg.norm(sun_dir, axis=1, keepdims=True)
    sun_angle = np.arccos(np.clip(sun_dir @ u, -1.0, 1.0))
    return (nadir_angle > limb) & (sun_angle > camera_sun_exclusion)


def sun_earth_avoiding_quaternion(
    target_eci: np.ndarray,
    sun_eci: np.ndarray,
    r_eci: np.ndarray,
    v_eci: np.ndarray,
    boresight_body: np.ndarray = np.array([1.0, 0.0, 0.0]),
    st_boresight_body: np.ndarray = np.array([0.0, 0.0, 1.0]),
    exclusions: TrackerExclusions | None = None,
    *,
    camera_sun_exclusion: float | None = None,
    earth_limb_margin: float = 100.0e3,
    span: float | None = None,
    n_orbit: int = 360,
    roll_step: float = np.radians(1.0),
    roll_margin: float = np.radians(3.0),
) -> RollChoice:
    """Roll about the camera boresight that keeps the star tracker clear of the Sun and the Earth
    for as much of the coming orbit as possible (``flight_software.desired_attitude:
    sun_earth_avoiding``; beyond the paper, which gives no roll law).

    For an inertially fixed target the camera boresight is fixed; the free roll decides where the
    tracker looks. The coming orbit is sampled at ``n_orbit`` positions over one Keplerian period
    from ``r_eci, v_eci`` (:func:`orbit_samples`; J2 turns the plane by 0.07 deg per orbit), the
    Earth-to-Sun vector ``sun_eci`` [m] held fixed (0.07 deg per orbit). Every roll on a grid of
    ``roll_step`` over the full turn, from the ``sun_avoiding`` attitude
    (:func:`desired_quaternion`), is tested at every sample that counts (below) by the tracker's exclusion kernel
    (:func:`tracker_sun_earth_status`: Sun, sunlit Earth, dark Earth; ``exclusions`` default the
    :class:`~gnbverify.sensors.star_tracker.StarTrackerParams` defaults). A sample counts as clear
    for a roll only if every roll within ``roll_margin`` is clear there too, so the choice keeps
    off the edge of a clear interval (attitude error, orbit and ephemeris differences); the roll
    with the most such samples wins, then the one clear at most samples, then the larger Sun
    angle (the roll closest to ``sun_avoiding``). Where no roll is clear over the whole orbit,
    the best one is returned with its availability (:class:`RollChoice`). The Moon (20 deg,
    1 % of the sky) and the star count of the field are not considered.

    With ``camera_sun_exclusion`` [rad], only the samples where the camera can image the target
    count (:func:`target_observable`, Earth raised by ``earth_limb_margin``): the tracker matters
    while imaging, and a roll that wins over the whole orbit may lose over the imaging part of it
    (all samples count if the target is never observable). With ``span`` [s] (the target's slot),
    the samples cover only that much of the coming orbit (at most one period).
    """
    ex = StarTrackerParams().exclusions if exclusions is None else exclusions
    q0 = desired_quaternion(target_eci, sun_eci, boresight_body, st_boresight_body)
    b1 = np.asarray(boresight_body, float) / np.linalg.norm(boresight_body)
    n_roll = int(round(2.0 * np.pi / roll_step))
    rolls = 2.0 * np.pi * np.arange(n_roll) / n_roll
    q = quat_multiply(axis_angle_to_quat(np.broadcast_to(b1, (n_roll, 3)), rolls), q0)
    st_eci = tracker_boresights_eci(q, st_boresight_body)
    fraction = 1.0
    if span is not None:
        el = state_to_elements(r_eci, v_eci)
        fraction = span / (2.0 * np.pi * np.sqrt(el.a**3 / MU_EARTH))
    samples = orbit_samples(r_eci, v_eci, n_orbit, fraction)
    if camera_sun_exclusion is not None:
        seen = target_observable(target_eci, samples, sun_eci, camera_sun_exclusion, earth_limb_margin)
        if seen.any():
            samples = samples[seen]
    clear = tracker_sun_earth_status(st_eci, samples, sun_eci, ex) == TrackerStatus.OK
    width = int(round(roll_margin / (2.0 * np.pi / n_roll)))
    clear_margin = clear.copy()
    for j in range(1, width + 1):
        clear_margin &= np.roll(clear, j, axis=0) & np.roll(clear, -j, axis=0)
    s = np.asarray(sun_eci, float) / np.linalg.norm(sun_eci)
    sun_angle = np.arccos(np.clip(st_eci @ s, -1.0, 1.0))
    best = np.lexsort((sun_angle, clear.sum(1), clear_margin.sum(1)))[-1]
    return RollChoice(q[best], float(rolls[best]), float(clear[best].mean()), float(clear_margin[best].mean()),
                      float(sun_angle[best]))


RollLaw = Literal["paper", "sun_avoiding", "sun_earth_avoiding"]
"""The roll laws (``flight_software.desired_attitude``)."""


def roll_law_quaternion(law: RollLaw, target_eci: np.ndarray, sun_eci: np.ndarray, r_eci: np.ndarray,
                        v_eci: np.ndarray, span: float, boresight_body: np.ndarray, st_boresight_body: np.ndarray,
                        exclusions: TrackerExclusions, *, camera_sun_exclusion: float | None,
                        earth_limb_margin: float, n_samples: int = 360) -> np.ndarray:
    """The desired attitude (scalar last, ECI to body) for imaging ``target_eci`` from ``r_eci, v_eci``
    [m, m/s] (the ground's orbit at the start of the planned interval), with the Earth-to-Sun vector
    ``sun_eci`` [m] at that time, by the roll law ``law``: ``paper`` (:func:`paper_desired_quaternion`,
    +x boresight only), ``sun_avoiding`` (:func:`desired_quaternion`) or ``sun_earth_avoiding``
    (:func:`sun_earth_avoiding_quaternion` over the next ``span`` [s], at least 60 s, at ``n_samples``
    positions, counting the samples where the camera can image the target, or all of them with
    ``camera_sun_exclusion`` None)."""
    if law == "paper":
        if not np.allclose(boresight_body, [1.0, 0.0, 0.0]):
            raise ValueError("the paper's desired quaternion (eq. desiredquaternion) assumes the +x boresight")
        return paper_desired_quaternion(target_eci)
    if law == "sun_avoiding":
        return desired_quaternion(target_eci, sun_eci, boresight_body, st_boresight_body)
    if law != "sun_earth_avoiding":
        raise ValueError(f"unknown roll law {law!r}")
    return sun_earth_avoiding_quaternion(
        target_eci, sun_eci, r_eci, v_eci, boresight_body, st_boresight_body, exclusions,
        camera_sun_exclusion=camera_sun_exclusion, earth_limb_margin=earth_limb_margin, span=max(span, 60.0),
        n_orbit=n_samples,
    ).q_body_eci
