"""When each target can be imaged: the ground's sampled geometry and the observability of targets.

A target can be imaged at a sample when (a) the camera can see it: its line of sight clears the
Earth raised by ``earth_limb_margin`` and the Sun is more than ``camera_sun_exclusion`` from it
(:func:`gnbverify.control.pointing.target_observable`, the geometry of the closed loop's
``target_visible``), and (b) the star tracker gives an attitude at the desired attitude the target
needs: its status by the tracker's own kernel
(:func:`gnbverify.sensors.star_tracker.star_tracker_vectors_nb`) in the order the closed loop
applies it: start-up since power-on at ``t = 0``, the Sun (outside the full shadow of the
scenario's eclipse model), the sunlit and the dark Earth, the Moon, and at least ``min_stars``
catalogue stars in the field and above the dark limb. Ignored: the body rate (the attitude is
inertially fixed while imaging; the tracker's rate limit bites only in slews), the attitude error
(the status is taken at the desired attitude: the ``sun_earth_avoiding`` roll keeps 3 deg off the
edge of a clear interval for it), the tracker's 10 arcsec misalignment, aberration in the choice of
stars (it changes the tracked set in 0.45 % of pointings, availability practically never) and the
error of the ground's orbit (SGP4 of the element set against the truth model: ~0.3 km after an
hour, which moves a window edge by well under a second at 7 km/s).

Everything is sampled on one time grid (:class:`Geometry`, step ``step``): an interval's edges are
known to one step (the true edge lies between the last sample in and the first sample out), and a
dip shorter than a step between two clear samples would be missed (the exclusions are smooth in
the position, so none is: tested against the closed loop at a finer step).
"""

from __future__ import annotations

import datetime as dt
from dataclasses import dataclass

import numpy as np
from numba import njit
from sgp4.api import Satrec

from ..attitude import quat_to_dcm
from ..control.pointing import target_observable, tracker_boresights_eci
from ..environment.eclipse import illumination
from ..environment.ephemeris import moon_position_eci, sun_position_eci
from ..orbit.tle import fit_tle, sgp4_states_eci
from ..sensors.star_tracker import StarTracker, StarTrackerConfig, TrackerStatus, star_tracker_vectors_nb


@dataclass(frozen=True)
class Geometry:
    """The ground's view of a run, sampled every ``step`` seconds from the epoch: the spacecraft's
    position and velocity from the element set it plans with (SGP4, J2000), the Sun and the Moon
    (Earth-to-body vectors [m], J2000)."""

    epoch: dt.datetime
    element_set: Satrec
    t: np.ndarray
    """Sample times [s] since the epoch, ``(n,)``: ``0, step, 2 step, ...`` up to the span."""
    r_eci: np.ndarray
    v_eci: np.ndarray
    sun_eci: np.ndarray
    moon_eci: np.ndarray

    @classmethod
    def from_element_set(cls, element_set: Satrec, epoch: dt.datetime, span: float, step: float) -> Geometry:
        """Sample ``[0, span]`` every ``step`` [s] (the last sample at or before ``span``)."""
        if not (step > 0.0 and span >= 0.0):
            raise ValueError(f"need step > 0 and span >= 0, got step {step!r}, span {span!r}")
        t = np.arange(int(np.floor(span / step + 1e-9)) + 1) * step
        r, v = sgp4_states_eci(element_set, epoch, t)
        return cls(epoch, element_set, t, r, v, sun_position_eci(epoch, t), moon_position_eci(epoch, t))

    @classmethod
    def from_state(cls, r_eci: np.ndarray, v_eci: np.ndarray, epoch: dt.datetime, span: float, step: float,
                   bstar: float = 0.0) -> Geometry:
        """As :meth:`from_element_set`, with the element set fitted to the state ``(r_eci, v_eci)`` at
        the epoch (:func:`gnbverify.orbit.tle.fit_tle`; ``bstar`` its drag term)."""
        return cls.from_element_set(fit_tle(r_eci, v_eci, epoch, bstar), epoch, span, step)

    @property
    def step(self) -> float:
        return float(self.t[1] - self.t[0]) if self.t.size > 1 else 0.0

    def state_at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """The element set's position and velocity at ``t`` [s] (exact, not sampled)."""
        r, v = sgp4_states_eci(self.element_set, self.epoch, np.array([t], float))
        return r[0], v[0]


@njit(cache=True)
def _tracker_status_along_nb(a_body_eci, r_eci, sun_dir, moon_dir, illum, t, cfg, out):
    """The tracker's status (its own kernel) at the attitude ``a_body_eci[j]`` at each sample (fixed
    for an imaging attitude, changing along a slew's path), at zero body rate; it looks for
    ``min_stars`` stars, which decides ``FEW_STARS`` as tracking the ``max_tracked`` brightest would."""
    n_stars = cfg.min_stars
    noise = np.zeros((n_stars, 2))
    out_body = np.empty((n_stars, 3))
    out_eci = np.empty((n_stars, 3))
    out_index = np.empty(n_stars, dtype=np.int64)
    omega = np.zeros(3)
    for j in range(r_eci.shape[0]):
        status, _ = star_tracker_vectors_nb(a_body_eci[j], omega, r_eci[j], sun_dir[j], moon_dir[j], illum[j], t[j],
                                            cfg, noise, out_body, out_eci, out_index)
        out[j] = status


def tracker_status_along(q_desired: np.ndarray, geometry: Geometry, tracker: StarTracker, samples: np.ndarray, *,
                         eclipse: str = "cylindrical") -> np.ndarray:
    """The star tracker's status (:class:`~gnbverify.sensors.star_tracker.TrackerStatus` codes) at the
    attitude ``q_desired[j]`` ``(n, 4)`` (scalar last, ECI to body) at sample ``samples[j]`` of
    ``geometry``: the same kernel and order as :func:`target_observability`, at zero body rate (a
    slew at the rate limit stays below the tracker's own rate limit)."""
    idx = np.asarray(samples, np.int64)
    q = np.atleast_2d(np.asarray(q_desired, float))
    if q.shape[0] != idx.size:
        raise ValueError(f"{q.shape[0]} attitudes for {idx.size} samples")
    r = np.ascontiguousarray(geometry.r_eci[idx])
    sun = geometry.sun_eci[idx]
    sun_dir = np.ascontiguousarray(sun - r)
    moon_dir = np.ascontiguousarray(geometry.moon_eci[idx] - r)
    illum = np.ascontiguousarray(illumination(r, sun, eclipse), dtype=float)
    a = np.ascontiguousarray(quat_to_dcm(q).reshape(-1, 3, 3))
    out = np.empty(idx.size, np.int64)
    _tracker_status_along_nb(a, r, sun_dir, moon_dir, illum, np.ascontiguousarray(geometry.t[idx], float),
                             tracker.config, out)
    return out


@dataclass(frozen=True)
class Observability:
    """Per target ``k`` and sample ``j`` of a :class:`Geometry`: whether the camera can see the
    target, the star tracker's status at the target's desired attitude, and its Sun angle there."""

    t: np.ndarray
    """Sample times [s], ``(n,)``."""
    camera: np.ndarray
    """``(m, n)`` bool: line of sight clear of the Earth + margin, Sun outside the camera's exclusion."""
    tracker: np.ndarray
    """``(m, n)`` :class:`~gnbverify.sensors.star_tracker.TrackerStatus` codes at the desired attitude."""
    tracker_sun_angle: np.ndarray
    """``(m, n)`` angle [rad] from the tracker boresight (at the desired attitude) to the Sun."""

    @property
    def observable(self) -> np.ndarray:
        """``(m, n)`` bool: the target can be imaged (camera clear and tracker ``OK``)."""
        return self.camera & (self.tracker == TrackerStatus.OK)

    def intervals(self, k: int) -> list[tuple[float, float]]:
        """Target ``k``'s runs of observable samples as (first, last sample time) [s]."""
        return runs(self.t, self.observable[k])


def runs(t: np.ndarray, mask: np.ndarray) -> list[tuple[float, float]]:
    """The runs of true samples of ``mask`` as (first, last sample time)."""
    d = np.diff(np.concatenate([[0], np.asarray(mask, np.int8), [0]]))
    return [(float(t[a]), float(t[b - 1])) for a, b in zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1))]


def target_observability(targets_eci: np.ndarray, q_desired: np.ndarray, geometry: Geometry, tracker: StarTracker, *,
                  camera_sun_exclusion: float, earth_limb_margin: float, eclipse: str = "cylindrical",
                  samples: slice = slice(None)) -> Observability:
    """Observability (module docstring) of the unit ``targets_eci`` ``(m, 3)``, each at its desired
    attitude ``q_desired`` ``(m, 4)`` (scalar last, ECI to body), over the samples ``samples`` of
    ``geometry``. ``tracker`` supplies the exclusions, the catalogue, the boresight and the start-up
    time; ``eclipse`` is the truth's shadow model (``cylindrical`` or ``conical``)."""
    u = np.atleast_2d(np.asarray(targets_eci, float))
    q = np.atleast_2d(np.asarray(q_desired, float))
    if u.shape[0] != q.shape[0]:
        raise ValueError(f"{u.shape[0]} targets but {q.shape[0]} desired attitudes")
    t = geometry.t[samples]
    r = np.ascontiguousarray(geometry.r_eci[samples])
    sun = geometry.sun_eci[samples]
    sun_dir = np.ascontiguousarray(sun - r)
    moon_dir = np.ascontiguousarray(geometry.moon_eci[samples] - r)
    illum = np.ascontiguousarray(illumination(r, sun, eclipse), dtype=float)
    cfg: StarTrackerConfig = tracker.config
    st_eci = tracker_boresights_eci(q, tracker.boresight_body)
    sun_unit = sun_dir / np.linalg.norm(sun_dir, axis=1, keepdims=True)
    camera = np.empty((u.shape[0], t.size), bool)
    status = np.empty((u.shape[0], t.size), np.int64)
    for k in range(u.shape[0]):
        camera[k] = target_observable(u[k], r, sun, camera_sun_exclusion, earth_limb_margin)
        a_fixed = np.ascontiguousarray(np.broadcast_to(quat_to_dcm(q[k]), (t.size, 3, 3)))
        _tracker_status_along_nb(a_fixed, r, sun_dir, moon_dir, illum, np.ascontiguousarray(t, float), cfg, status[k])
    sun_angle = np.arccos(np.clip(st_eci @ sun_unit.T, -1.0, 1.0))
    return Observability(t, camera, status, sun_angle)
