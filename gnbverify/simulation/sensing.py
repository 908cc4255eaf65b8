"""The truth side's output to the flight software: every sensor sampled on the true state, one
:data:`SENSOR_OUTPUTS` record per flight-software tick.

This record is the whole of what the flight software learns about the world (the hard line of
the closed loop): the combined Sun-sensor vector and its validity, the magnetometer reading,
the star tracker's status and tracked stars (body vectors and catalogue ids), the wheel
tachometers and a position fix. It carries no true attitude, rate, field or Sun vector.

* Sun sensors, magnetometer and star tracker: the models of :mod:`gnbverify.sensors`, with the
  case's pre-drawn standard normals (:class:`SensorNoise`, one row per tick, so a case is
  reproducible from its seed).
* Tachometers: the rotor rate *relative to the body*, ``Omega_k = h_k / I_w - a_k . omega``, as a
  wheel's tachometer or hall-sensor count reads it. The truth state carries the absolute axial
  momentum ``h_k = I_w (Omega_k + a_k . omega)`` (:mod:`gnbverify.dynamics.rigid_body`), which
  contains the true body rate and must not reach the flight software.
* Position fix: the true position and velocity. It stands for exact orbit knowledge (a GNSS
  receiver, which the GNB does not carry); the flight software uses it only with
  ``flight_software.orbit_knowledge: truth``; by default it propagates its own element set.
* The star tracker sees apparent star directions: aberrated for the spacecraft's velocity relative
  to the solar-system barycentre, the Earth's (the Sun spline's derivative,
  :func:`~gnbverify.environment.tables.earth_velocity_eci_into_nb`) plus the orbital velocity.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from ..attitude import quat_to_dcm_into_nb
from ..dynamics.truth import I_H, I_Q, I_R, I_V, I_W, MAX_WHEELS, field_eci_nb, true_dipole_into_nb
from ..environment.tables import Ephemeris, earth_velocity_eci_into_nb, moon_eci_into_nb, sun_eci_into_nb
from ..orbit.accelerations import SHADOW_SHIFT, illumination_nb
from ..orbit.density import AtmosphereTable
from ..sensors.magnetometer import MagnetometerConfig, magnetometer_measure_nb
from ..sensors.star_tracker import StarTrackerConfig, star_tracker_vectors_nb
from ..sensors.sun_sensors import SunSensorConfig, sun_sensors_measure_nb

MAX_TRACKED = 16
"""Most stars a star-tracker output holds (the paper's tracker tracks "> 9")."""

SENSOR_OUTPUTS = np.dtype([
    ("t", np.float64),
    ("sun_body", np.float64, 3),
    ("sun_valid", np.bool_),
    ("mag_body", np.float64, 3),
    ("st_status", np.int64),
    ("st_count", np.int64),
    ("st_body", np.float64, (MAX_TRACKED, 3)),
    ("st_id", np.int64, MAX_TRACKED),
    ("wheel_speed", np.float64, MAX_WHEELS),
    ("position_fix_eci", np.float64, 3),
    ("velocity_fix_eci", np.float64, 3),
], align=True)
"""One tick of sensor outputs (module docstring): time [s], combined measured unit Sun vector
(NaN when no sensor sees the Sun) and its validity, measured field [T], star-tracker status
(:class:`~gnbverify.sensors.star_tracker.TrackerStatus`), number of tracked stars, their measured
body unit vectors and onboard-catalogue ids (-1 past the count), rotor rates relative to the body
[rad/s], position and velocity fix [m, m/s, ECI]."""


class Truth(NamedTuple):
    """The truth model of a case as the compiled loop integrates it (:mod:`gnbverify.dynamics.truth`)."""

    flags: int
    params: np.void
    """A :data:`~gnbverify.dynamics.truth.TRUTH_PARAMS` record."""
    eph: Ephemeris
    atm: AtmosphereTable
    """Density against altitude."""
    dt: np.ndarray
    """Truth integration step [s] in each flight-software mode (index = :class:`~gnbverify.simulation.modes.Mode` code)."""
    n_sub: np.ndarray
    """Truth steps per flight-software tick in each mode (int64; ``n_sub * dt`` is the period)."""
    dt_fsw: float
    """Flight-software period [s]."""
    wheel_inertia: float
    """Rotor inertia about its spin axis [kg m^2] (for the tachometers)."""


class SensorModels(NamedTuple):
    """The sensors of a case."""

    sun: SunSensorConfig
    magnetometer: MagnetometerConfig
    star_tracker: StarTrackerConfig


class SensorNoise(NamedTuple):
    """The case's standard normals, one row per tick: Sun sensors (n, 6, 2), magnetometer
    (n, 3), star tracker (n, max_tracked, 2)."""

    sun: np.ndarray
    magnetometer: np.ndarray
    star_tracker: np.ndarray


TRUTH_AT_TICK = np.dtype([
    ("a_body_eci", np.float64, (3, 3)),
    ("sun_eci", np.float64, 3),
    ("sun_dir", np.float64, 3),
    ("moon_eci", np.float64, 3),
    ("moon_dir", np.float64, 3),
    ("illumination", np.float64),
    ("b_eci", np.float64, 3),
    ("v_obs_eci", np.float64, 3),
], align=True)
"""The truth's environment at a tick, evaluated once (:func:`truth_at_tick_nb`) for every reader
of it on the truth side (the sensors, the observer, the log): the true attitude matrix, the
Earth-to-Sun and Earth-to-Moon vectors [m], the unit Sun and Moon directions from the spacecraft, the visible solar
fraction, the true field [T] and the observer's velocity relative to the solar-system barycentre
[m/s] (the Earth's plus the orbital; for aberration). ECI (J2000) axes. It never reaches the flight
software."""


@njit(cache=True)
def unit_from_to_into_nb(origin: np.ndarray, target: np.ndarray, out: np.ndarray) -> None:
    """``out = (target - origin) / |target - origin|``."""
    for i in range(3):
        out[i] = target[i] - origin[i]
    n = np.sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2])
    for i in range(3):
        out[i] /= n


@njit(cache=True)
def truth_at_tick_nb(t: float, state: np.ndarray, truth: Truth, out: np.void) -> None:
    """Fill the :data:`TRUTH_AT_TICK` record ``out`` at time ``t`` from the true ``state``."""
    r = state[I_R : I_R + 3]
    quat_to_dcm_into_nb(state[I_Q : I_Q + 4], out.a_body_eci)
    eph = truth.eph
    earth_velocity_eci_into_nb(eph, t, out.v_obs_eci)
    for i in range(3):
        out.v_obs_eci[i] += state[I_V + i]
    sun_eci_into_nb(eph, t, out.sun_eci)
    moon_eci_into_nb(eph, t, out.moon_eci)
    unit_from_to_into_nb(r, out.sun_eci, out.sun_dir)
    unit_from_to_into_nb(r, out.moon_eci, out.moon_dir)
    out.illumination = illumination_nb(r, out.sun_eci, (truth.flags >> SHADOW_SHIFT) & 3)
    field_eci_nb(t, r, truth.params, eph, out.b_eci)


class SenseScratch(NamedTuple):
    """Work arrays of :func:`sense_nb` (:func:`sense_scratch_nb`), owned by the caller so that a loop
    sampling the sensors once per tick allocates them once. Every entry a call reads it has written
    first in the same call: a reused scratch gives the same record as a new one."""

    face_s_body: np.ndarray
    """``(k, 3)``: each Sun sensor's vector."""
    face_valid: np.ndarray
    """``(k,)`` bool: which Sun sensors see the Sun."""
    torquers: np.ndarray
    """``(3,)``: the torquers' dipole the magnetometer sees [A m^2]."""
    st_eci: np.ndarray
    """``(max_tracked, 3)``: the tracked stars' catalogue directions."""


@njit(cache=True)
def sense_scratch_nb(sensors: SensorModels, noise: SensorNoise) -> SenseScratch:
    """A :class:`SenseScratch` for these sensors and noise draws."""
    n_faces = sensors.sun.normals_body.shape[0]
    return SenseScratch(np.empty((n_faces, 3)), np.empty(n_faces, dtype=np.bool_), np.empty(3),
                        np.empty((noise.star_tracker.shape[1], 3)))


@njit(cache=True)
def sense_nb(t: float, k: int, state: np.ndarray, at_tick: np.void, truth: Truth, sensors: SensorModels,
             noise: SensorNoise, cmd: np.void, out: np.void, scratch: SenseScratch) -> None:
    """Sample every sensor at tick ``k`` (time ``t``) on the true ``state`` and its environment
    ``at_tick`` (:data:`TRUTH_AT_TICK`, :func:`truth_at_tick_nb`) into the :data:`SENSOR_OUTPUTS`
    record ``out`` (module docstring), in the work arrays ``scratch`` (:func:`sense_scratch_nb`).
    The magnetometer samples while the torquers are off when they are duty-cycled
    (``cmd.dipole_on_fraction < 1``, the commands held from the last tick); otherwise it sees
    their field."""
    r = state[I_R : I_R + 3]
    v = state[I_V : I_V + 3]
    omega = state[I_W : I_W + 3]
    a = at_tick.a_body_eci
    sun_dir = at_tick.sun_dir
    illumination = at_tick.illumination

    out.t = t
    n_sun = sun_sensors_measure_nb(a, sun_dir, illumination, sensors.sun, noise.sun[k], out.sun_body,
                                   scratch.face_s_body, scratch.face_valid)
    out.sun_valid = n_sun > 0
    torquers = scratch.torquers
    if cmd.dipole_on_fraction >= 1.0:
        true_dipole_into_nb(cmd.dipole, truth.params, torquers)
    else:
        for i in range(3):
            torquers[i] = 0.0
    magnetometer_measure_nb(a, at_tick.b_eci, torquers, sensors.magnetometer, noise.magnetometer[k], out.mag_body)
    m = noise.star_tracker.shape[1]
    st_eci = scratch.st_eci
    status, n_st = star_tracker_vectors_nb(a, omega, r, sun_dir, at_tick.moon_dir, illumination, t,
                                           sensors.star_tracker, noise.star_tracker[k], out.st_body[:m], st_eci,
                                           out.st_id[:m], at_tick.v_obs_eci)
    out.st_status = status
    out.st_count = n_st
    p = truth.params
    for j in range(p.n_wheels):
        w_along = p.wheel_axes[0, j] * omega[0] + p.wheel_axes[1, j] * omega[1] + p.wheel_axes[2, j] * omega[2]
        out.wheel_speed[j] = state[I_H + j] / truth.wheel_inertia - w_along
    for i in range(3):
        out.position_fix_eci[i] = r[i]
        out.velocity_fix_eci[i] = v[i]
