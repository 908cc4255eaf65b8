"""The closed loop: truth dynamics between flight-software ticks, with logging, in one compiled loop.

Per tick ``k`` at ``t_k = k * dt_fsw``: evaluate the truth's environment at the tick once
(:func:`~gnbverify.simulation.sensing.truth_at_tick_nb`: attitude matrix, Sun, Moon, shadow,
field, for the sensors, the observer, the log and the integrator's first field), sample the
sensors on the true state (:func:`~gnbverify.simulation.sensing.sense_nb`), run the flight software on that record alone
(:func:`~gnbverify.simulation.flight_software.flight_software_tick_nb`), log a row every
``log_every`` ticks, then integrate the truth model over ``n_sub`` RK4 steps with the commands
held (zero-order hold), ``n_sub`` and the step being those of the mode the tick leaves the
software in (``steps.truth_by_mode``: the step changes only at a tick, with the commands). One call runs a whole case, so a case costs no Python overhead per tick.

The log row (:data:`LOG_ROW`) is the observer's view: it may compare truth and estimate
(pointing, knowledge and attitude errors); it is declared once, by :data:`LOG_FIELDS`, from which
the time-series columns of :class:`~gnbverify.simulation.result.SimResult` and their units follow.

Peaks are not read on logged samples: at every tick the observer (:func:`observe_nb`) updates
running extremes per mode (:data:`PEAKS`: wheel momentum, the wheel-torque and dipole demands of
the control laws, the applied dipole, the pointing and knowledge errors, the star tracker's
smallest Sun angle) and, for the log, the largest pointing and knowledge errors since the
previous row (``pointing_error_peak``, ``knowledge_error_peak``), so a maximum over any logged
interval misses no tick.
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache, partial
from typing import NamedTuple

import numpy as np
from numba import njit

from ..attitude import dot3_nb, quat_error_angle_nb, quat_error_rotvec_into_nb, quat_to_dcm_into_nb
from ..constants import R_EARTH
from ..dynamics.truth import (I_H, I_Q, I_R, I_W, MAX_WHEELS, TruthScratch, diagnostics_into_nb,
                              integrate_with_scratch_nb, true_dipole_into_nb, truth_scratch_nb)
from ..estimation.sources import Source
from ..sensors.star_tracker import TrackerStatus
from .flight_software import FswParams, Onboard, flight_software_tick_nb, scheduled_target_nb
from .modes import Mode
from .result import SI_PER_UNIT, Column, Labels
from .sensing import SENSOR_OUTPUTS, TRUTH_AT_TICK, sense_nb, sense_scratch_nb, truth_at_tick_nb

XYZ = ("x", "y", "z")
QUAT = ("1", "2", "3", "4")
WHEELS = "wheels"
"""Marker for per-wheel components (``1..N``; the record holds :data:`MAX_WHEELS`)."""


@dataclass(frozen=True)
class LogField:
    """One quantity of the log row and how it becomes time-series columns.

    ``unit`` is the column's unit suffix (a key of :data:`~gnbverify.simulation.result.SI_PER_UNIT`;
    the record holds SI, the column SI divided by the unit's size); ``components`` name the
    columns of a vector (``name_x_unit``...); ``labels`` turns integer codes into names;
    ``categorical`` shows such a column as a categorical whose categories are every name of its
    enum (:attr:`categories`), whether or not the case met them; ``boolean`` makes a 0/1 column a
    bool.
    """

    name: str
    unit: str = ""
    components: tuple[str, ...] | str = ()
    labels: type[enum.IntEnum] | str | None = None
    categorical: bool = False
    boolean: bool = False
    doc: str = ""

    def __post_init__(self) -> None:
        if self.categorical and not (isinstance(self.labels, type) and issubclass(self.labels, enum.Enum)):
            raise ValueError(f"log field {self.name}: only a field labelled by an enum can be categorical")

    @property
    def categories(self) -> tuple[str, ...] | None:
        """The categories of a ``categorical`` field's column: its enum's names, in declaration order."""
        return tuple(m.name for m in self.labels) if self.categorical else None

    @property
    def size(self) -> int:
        if self.components == WHEELS:
            return MAX_WHEELS
        return max(1, len(self.components))


LOG_FIELDS = (
    LogField("t", "s", doc="time since the epoch"),
    LogField("mode", labels=Mode, categorical=True, doc="flight-software mode"),
    LogField("target", labels="targets", doc="scheduled target ('' before the first slot)"),
    LogField("q_true", components=QUAT, doc="true attitude quaternion (scalar-last, ECI to body)"),
    LogField("q_est", components=QUAT, doc="estimated attitude quaternion"),
    LogField("omega_true", "deg_s", XYZ, doc="true body rate"),
    LogField("omega_est", "deg_s", XYZ, doc="estimated body rate"),
    LogField("rate_true", "deg_s", doc="|true body rate|"),
    LogField("pointing_error", "deg", doc="true angle between the camera boresight and the scheduled target (APE)"),
    LogField("pointing_error_peak", "deg", doc="largest pointing error at any tick since the previous row"),
    LogField("attitude_error", "deg", doc="rotation angle of A A_d^T, paper eq. (pointingerror)"),
    LogField("knowledge_error", "arcsec", doc="rotation angle between true and estimated attitude (AKE)"),
    LogField("knowledge_error_peak", "arcsec", doc="largest knowledge error at any tick since the previous row"),
    LogField("knowledge_cross", "arcsec", doc="its part across the camera boresight (boresight direction error)"),
    LogField("knowledge_about", "arcsec", doc="its part about the camera boresight"),
    LogField("h_wheel", "Nms", WHEELS, doc="wheel momentum (absolute axial)"),
    LogField("wheel_torque", "Nm", WHEELS, doc="wheel motor torque applied (after limits)"),
    LogField("h_body", "Nms", doc="|J omega + A h|, total body momentum"),
    LogField("h_wheel_max", "Nms", doc="largest wheel momentum magnitude"),
    LogField("dipole", "Am2", XYZ, doc="magnetorquer dipole while the torquers are on (after limits)"),
    LogField("dipole_demand", "Am2", XYZ, doc="dipole the control law asks for, before the torquers' limit"),
    LogField("control_torque", "Nm", XYZ, doc="control torque commanded by the flight software"),
    LogField("torque_gg", "Nm", XYZ, doc="gravity-gradient torque"),
    LogField("torque_drag", "Nm", XYZ, doc="drag torque"),
    LogField("torque_srp", "Nm", XYZ, doc="solar-radiation-pressure torque"),
    LogField("torque_mag", "Nm", XYZ, doc="residual-dipole torque"),
    LogField("b_field", "uT", doc="|B| at the spacecraft"),
    LogField("illumination", doc="visible fraction of the solar disc"),
    LogField("eclipse", boolean=True, doc="illumination below 1"),
    LogField("sun_valid", boolean=True, doc="a Sun sensor sees the Sun"),
    LogField("st_status", labels=TrackerStatus, doc="star-tracker status ('OK' when it outputs)"),
    LogField("ad_source", labels=Source, doc="attitude-determination source of the tick"),
    LogField("target_visible", boolean=True, doc="the scheduled target is observable"),
    LogField("st_sun_angle", "deg", doc="star-tracker boresight to the Sun"),
    LogField("camera_sun_angle", "deg", doc="camera boresight to the Sun"),
)
"""The log row, declared once: :data:`LOG_ROW` and the time-series columns follow from it."""

LOG_ROW = np.dtype([(f.name, np.float64) if f.size == 1 else (f.name, np.float64, f.size) for f in LOG_FIELDS])
"""One logged sample (SI; codes as numbers), built from :data:`LOG_FIELDS`."""

EVENT = np.dtype([("t", np.float64), ("from_mode", np.int64), ("to_mode", np.int64), ("reason", np.int64)])
"""A mode transition: time [s], modes (:class:`~gnbverify.simulation.modes.Mode`), reason
(:class:`~gnbverify.simulation.modes.Reason`)."""

COUNTS = np.dtype([("rows", np.int64), ("events", np.int64)])
"""Rows logged and events seen so far (events beyond the buffer are counted, not stored)."""

PEAKS = np.dtype([
    ("ticks", np.int64),
    ("wheel_momentum", np.float64),
    ("wheel_torque_demand", np.float64),
    ("dipole_demand", np.float64),
    ("dipole", np.float64),
    ("pointing_error", np.float64),
    ("knowledge_error", np.float64),
    ("st_sun_angle", np.float64),
    ("st_sun_angle_sunlit", np.float64),
])
"""Running extremes of one mode over every tick spent in it (SI; :func:`observe_nb`): ticks;
largest wheel momentum magnitude [N m s] (absolute axial, as the truth model limits it); largest
commanded wheel torque [N m] (the demand, before the truth model's torque limit); largest dipole
component the control law demanded and the one applied after every limit [A m^2]; largest
pointing error (ticks with a scheduled target) and knowledge error [rad]; smallest star-tracker
boresight-to-Sun angle, at any tick and at ticks with any part of the Sun visible [rad]."""

HOLD = np.dtype([("pointing_error", np.float64), ("knowledge_error", np.float64)])
"""The largest pointing and knowledge errors [rad] since the last logged row (the log's peak hold)."""


class Mission(NamedTuple):
    """What the observer measures the case against (truth side): the camera and the targets."""

    camera_boresight_body: np.ndarray
    target_eci: np.ndarray
    """Target directions (n, 3), J2000."""
    target_start: np.ndarray
    """When each target's slot starts [s] (n,): the uplinked schedule, which the observer knows too."""
    q_desired: np.ndarray
    """Desired attitude per target (n, 4) (for the paper's attitude error)."""
    camera_sun_exclusion: float
    """Smallest camera-to-Sun angle at which a target is observable [rad]."""
    earth_limb_margin: float
    """Height above the surface a target's line of sight must clear [m]."""


class FlightSoftware(NamedTuple):
    """The flight software of a case: parameters, onboard models, state and commands (records)."""

    params: FswParams
    onboard: Onboard
    state: np.ndarray
    """One-element :data:`~gnbverify.simulation.flight_software.FSW_STATE` array."""
    commands: np.ndarray
    """One-element :data:`~gnbverify.simulation.flight_software.COMMANDS` array."""
    work: np.ndarray
    """One-element :data:`~gnbverify.simulation.flight_software.FSW_WORK` array: the tick's scratch."""


class Log(NamedTuple):
    """Where the loop writes: rows every ``every`` ticks, mode transitions, counters."""

    rows: np.ndarray
    """:data:`LOG_ROW` records."""
    events: np.ndarray
    """:data:`EVENT` records."""
    counts: np.ndarray
    """One-element :data:`COUNTS` array."""
    every: int
    peaks: np.ndarray
    """:data:`PEAKS` records, one per :class:`~gnbverify.simulation.modes.Mode` (index = code)."""
    hold: np.ndarray
    """One-element :data:`HOLD` array."""


def new_peaks() -> np.ndarray:
    """The :data:`PEAKS` array before the first tick (maxima 0, minima pi)."""
    peaks = np.zeros(len(Mode), dtype=PEAKS)
    peaks["st_sun_angle"] = np.pi
    peaks["st_sun_angle_sunlit"] = np.pi
    return peaks


class LogScratch(NamedTuple):
    """Work arrays of :func:`log_row_nb`, made once per run by the loop. Every entry a row reads it has
    written first for that row, so the integrator's scratch can serve as ``truth``."""

    truth: TruthScratch
    """The work arrays of :func:`~gnbverify.dynamics.truth.diagnostics_into_nb`."""
    wheel_torque: np.ndarray
    """``(MAX_WHEELS,)``: the wheel torques the actuators deliver."""
    dipole: np.ndarray
    """``(3,)``: the dipole they deliver."""
    theta: np.ndarray
    """``(3,)``: the knowledge error's rotation vector."""
    a_desired: np.ndarray
    """``(3, 3)``: the desired attitude matrix."""


@njit(cache=True)
def log_scratch_nb(truth: TruthScratch) -> LogScratch:
    """A :class:`LogScratch` around the truth's work arrays ``truth``."""
    return LogScratch(truth, np.empty(MAX_WHEELS), np.empty(3), np.empty(3), np.empty((3, 3)))


@njit(cache=True, inline="always")
def _angle3(x, y, z, v):
    """Angle [rad] between the vector ``(x, y, z)`` and ``v`` (no array)."""
    c = (x * v[0] + y * v[1] + z * v[2]) / np.sqrt((x * x + y * y + z * z) * dot3_nb(v, v))
    return np.arccos(min(1.0, max(-1.0, c)))


@njit(cache=True)
def _angle(u, v):
    """Angle [rad] between the vectors ``u`` and ``v``."""
    return _angle3(u[0], u[1], u[2], v)


@njit(cache=True, inline="always")
def _body_to_eci(a, v_body):
    """``A^T v`` as three scalars (the operations of ``matvec3_into_nb(a.T, v)``)."""
    return (a[0, 0] * v_body[0] + a[1, 0] * v_body[1] + a[2, 0] * v_body[2],
            a[0, 1] * v_body[0] + a[1, 1] * v_body[1] + a[2, 1] * v_body[2],
            a[0, 2] * v_body[0] + a[1, 2] * v_body[1] + a[2, 2] * v_body[2])


@njit(cache=True)
def target_visible_nb(r_eci, sun_dir, target_eci, q_desired, st_boresight_body, st_sun_exclusion, mission,
                      a_desired):
    """Is the target observable: line of sight clears the Earth + ``earth_limb_margin``, the Sun is
    outside the camera's exclusion angle, and outside the star tracker's at the desired attitude
    (its matrix into the work array ``a_desired``)."""
    rn = np.sqrt(dot3_nb(r_eci, r_eci))
    limb = np.arcsin(min(1.0, (R_EARTH + mission.earth_limb_margin) / rn))
    if _angle3(-r_eci[0] / rn, -r_eci[1] / rn, -r_eci[2] / rn, target_eci) <= limb:
        return False
    if _angle(target_eci, sun_dir) <= mission.camera_sun_exclusion:
        return False
    quat_to_dcm_into_nb(q_desired, a_desired)
    x, y, z = _body_to_eci(a_desired, st_boresight_body)
    return _angle3(x, y, z, sun_dir) > st_sun_exclusion


@njit(cache=True)
def observe_nb(t, state, at_tick, truth, sensors, fs, cmd, mission, peaks, hold):
    """Update the running extremes of the tick's mode (:data:`PEAKS`) and the log's peak hold
    (:data:`HOLD`) from the true state, its environment ``at_tick``
    (:data:`~gnbverify.simulation.sensing.TRUTH_AT_TICK`) and the flight software's commands at
    time ``t``."""
    p = peaks[fs.mode]
    p.ticks += 1
    nw = truth.params.n_wheels
    for j in range(nw):
        p.wheel_momentum = max(p.wheel_momentum, abs(state[I_H + j]))
        p.wheel_torque_demand = max(p.wheel_torque_demand, abs(cmd.wheel_torque[j]))
    m_max = truth.params.dipole_max
    for i in range(3):
        p.dipole_demand = max(p.dipole_demand, abs(fs.dipole_demand[i]))
        p.dipole = max(p.dipole, min(abs(cmd.dipole[i]), m_max))
    q = state[I_Q : I_Q + 4]
    a = at_tick.a_body_eci
    k = scheduled_target_nb(t, mission.target_start)
    if k >= 0:
        x, y, z = _body_to_eci(a, mission.camera_boresight_body)
        e = _angle3(x, y, z, mission.target_eci[k])
        p.pointing_error = max(p.pointing_error, e)
        hold[0].pointing_error = max(hold[0].pointing_error, e)
    ke = quat_error_angle_nb(fs.q_est, q)
    p.knowledge_error = max(p.knowledge_error, ke)
    hold[0].knowledge_error = max(hold[0].knowledge_error, ke)
    x, y, z = _body_to_eci(a, sensors.star_tracker.boresight_body)
    st_angle = _angle3(x, y, z, at_tick.sun_dir)
    p.st_sun_angle = min(p.st_sun_angle, st_angle)
    if st_angle < p.st_sun_angle_sunlit and at_tick.illumination > 0.0:
        p.st_sun_angle_sunlit = st_angle


@njit(cache=True)
def log_row_nb(row, state, at_tick, truth, sensors, so, fs, cmd, mission, hold, scratch):
    """Fill the :data:`LOG_ROW` record ``row`` at the sensor record's time (the observer's view;
    ``at_tick`` the state's environment at that time, :data:`~gnbverify.simulation.sensing.TRUTH_AT_TICK`,
    whose field the diagnostics take), in the work arrays ``scratch`` (:class:`LogScratch`)."""
    t = so.t
    nw = truth.params.n_wheels
    diags = scratch.truth.diags
    tau = scratch.wheel_torque
    diagnostics_into_nb(t, state, cmd, truth.dt[fs.mode], truth.flags, truth.params, truth.eph, truth.atm, diags,
                        tau, scratch.dipole, at_tick.b_eci, scratch.truth)
    r = state[I_R : I_R + 3]
    q = state[I_Q : I_Q + 4]
    w = state[I_W : I_W + 3]
    h = state[I_H:]
    sun_dir = at_tick.sun_dir
    illumination = at_tick.illumination

    k = scheduled_target_nb(t, mission.target_start)
    row.t = t
    row.mode = fs.mode
    row.target = k
    row.q_true[:] = q
    row.q_est[:] = fs.q_est
    row.omega_true[:] = w
    row.omega_est[:] = fs.omega_est
    row.rate_true = np.sqrt(dot3_nb(w, w))
    true_dipole_into_nb(cmd.dipole, truth.params, row.dipole)  # the coils' dipole while on
    row.dipole_demand[:] = fs.dipole_demand
    row.control_torque[:] = fs.torque_cmd
    diag = diags[0]  # valid while `diags` is used below
    row.torque_gg[:] = diag.torque_gg
    row.torque_drag[:] = diag.torque_drag
    row.torque_srp[:] = diag.torque_srp
    row.torque_mag[:] = diag.torque_mag
    row.b_field = np.sqrt(dot3_nb(diags[0].b_body, diags[0].b_body))
    row.illumination = illumination
    row.eclipse = 1.0 if illumination < 1.0 else 0.0
    row.sun_valid = 1.0 if so.sun_valid else 0.0
    row.st_status = so.st_status
    row.ad_source = fs.source

    cam = mission.camera_boresight_body
    st_boresight = sensors.star_tracker.boresight_body
    a = at_tick.a_body_eci
    cx, cy, cz = _body_to_eci(a, cam)
    x, y, z = _body_to_eci(a, st_boresight)
    row.st_sun_angle = _angle3(x, y, z, sun_dir)
    row.camera_sun_angle = _angle3(cx, cy, cz, sun_dir)

    # knowledge error: rotation A_est A_true^T, split about / across the camera boresight
    theta = scratch.theta
    quat_error_rotvec_into_nb(fs.q_est, q, theta)
    about = dot3_nb(theta, cam)
    x, y, z = theta[0] - about * cam[0], theta[1] - about * cam[1], theta[2] - about * cam[2]
    row.knowledge_error = np.sqrt(dot3_nb(theta, theta))
    row.knowledge_about = abs(about)
    row.knowledge_cross = np.sqrt(x * x + y * y + z * z)

    row.knowledge_error_peak = hold[0].knowledge_error
    row.pointing_error_peak = hold[0].pointing_error if k >= 0 else np.nan
    hold[0].knowledge_error = 0.0
    hold[0].pointing_error = 0.0
    if k >= 0:
        row.pointing_error = _angle3(cx, cy, cz, mission.target_eci[k])
        row.attitude_error = quat_error_angle_nb(q, mission.q_desired[k])
        row.target_visible = 1.0 if target_visible_nb(r, sun_dir, mission.target_eci[k], mission.q_desired[k],
                                                      st_boresight, sensors.star_tracker.sun_exclusion,
                                                      mission, scratch.a_desired) else 0.0
    else:
        row.pointing_error = np.nan
        row.attitude_error = np.nan
        row.target_visible = 0.0
    inertia = truth.params.inertia
    axes = truth.params.wheel_axes
    hx = inertia[0, 0] * w[0] + inertia[0, 1] * w[1] + inertia[0, 2] * w[2]
    hy = inertia[1, 0] * w[0] + inertia[1, 1] * w[1] + inertia[1, 2] * w[2]
    hz = inertia[2, 0] * w[0] + inertia[2, 1] * w[1] + inertia[2, 2] * w[2]
    for j in range(nw):
        hx += axes[0, j] * h[j]
        hy += axes[1, j] * h[j]
        hz += axes[2, j] * h[j]
    row.h_body = np.sqrt(hx * hx + hy * hy + hz * hz)
    hmax = 0.0
    for j in range(MAX_WHEELS):
        row.h_wheel[j] = h[j] if j < nw else np.nan
        row.wheel_torque[j] = tau[j] if j < nw else np.nan
        if j < nw:
            hmax = max(hmax, abs(h[j]))
    row.h_wheel_max = hmax


@njit(cache=True)
def run_closed_loop_nb(state, truth, sensors, noise, fsw, mission, log, k0, k1):
    """Run flight-software ticks ``k0 .. k1-1``, each followed by ``truth.n_sub[mode]`` truth steps.

    ``state`` (truth, :mod:`gnbverify.dynamics.truth` layout) and ``fsw.state`` are advanced in
    place; ``log`` receives a row every ``log.every`` ticks, the mode transitions and, at every
    tick, the running extremes (:func:`observe_nb`). Calling it
    over consecutive tick ranges is identical to one call over their union.
    """
    fs = fsw.state[0]
    cmd = fsw.commands[0]
    work = fsw.work[0]
    counts = log.counts[0]
    # the sensor record is taken out of its array at every use: a record does not keep the array
    # numba made for it alive
    sensed = np.zeros(1, dtype=SENSOR_OUTPUTS)
    at_tick = np.zeros(1, dtype=TRUTH_AT_TICK)
    scratch = truth_scratch_nb(state.shape[0])  # the integrator's work arrays, reused by every tick
    sense_scratch = sense_scratch_nb(sensors, noise)
    log_scratch = log_scratch_nb(scratch)
    dt_fsw = truth.dt_fsw
    for k in range(k0, k1):
        t = k * dt_fsw
        truth_at_tick_nb(t, state, truth, at_tick[0])
        sense_nb(t, k, state, at_tick[0], truth, sensors, noise, cmd, sensed[0], sense_scratch)
        previous = fs.mode
        reason = flight_software_tick_nb(sensed[0], fs, fsw.params, fsw.onboard, cmd, work)
        if reason >= 0:
            if counts.events < log.events.shape[0]:
                ev = log.events[counts.events]
                ev.t = t
                ev.from_mode = previous
                ev.to_mode = fs.mode
                ev.reason = reason
            counts.events += 1
        observe_nb(t, state, at_tick[0], truth, sensors, fs, cmd, mission, log.peaks, log.hold)
        if k % log.every == 0 and counts.rows < log.rows.shape[0]:
            log_row_nb(log.rows[counts.rows], state, at_tick[0], truth, sensors, sensed[0], fs, cmd, mission,
                       log.hold, log_scratch)
            counts.rows += 1
        # the truth step of the mode the tick left the software in (it changes only here, at a tick)
        integrate_with_scratch_nb(state, t, truth.dt[fs.mode], truth.n_sub[fs.mode], cmd, truth.flags, truth.params,
                                  truth.eph, truth.atm, scratch, at_tick[0].b_eci)


def column_names(field: LogField, n_wheels: int) -> list[str]:
    """The time-series columns of one log field."""
    unit = f"_{field.unit}" if field.unit else ""
    if not field.components:
        return [field.name + unit]
    comps = [str(j + 1) for j in range(n_wheels)] if field.components == WHEELS else list(field.components)
    return [f"{field.name}_{c}{unit}" for c in comps]


def timeseries_columns(rows: np.ndarray, n_wheels: int, target_names: list[str]) -> dict[str, Callable[[], Column]]:
    """The log records as time-series columns, mechanically from :data:`LOG_FIELDS`: name -> a
    function giving the column (:class:`~gnbverify.simulation.result.TimeSeries` calls it when
    the column is first read). A label field gives its integer codes and their names
    (:class:`~gnbverify.simulation.result.Labels`, with :attr:`LogField.categories`; target ``-1``,
    before the first slot, is ``""``), a boolean field a bool array, the others their values in
    the column's unit."""
    out: dict[str, Callable[[], Column]] = {}
    for f in LOG_FIELDS:
        names = column_names(f, n_wheels)
        if f.labels == "targets":
            out[names[0]] = partial(_label_column, rows, f.name, {-1: "", **dict(enumerate(target_names))})
        elif f.labels is not None:
            out[names[0]] = partial(_label_column, rows, f.name, {int(m): m.name for m in f.labels}, f.categories)
        elif f.boolean:
            out[names[0]] = partial(_boolean_column, rows, f.name)
        else:
            block = cache(partial(_unit_block, rows, f.name, 1.0 / SI_PER_UNIT[f.unit] if f.unit else 1.0))
            out.update({name: partial(_component, block, j) for j, name in enumerate(names)})
    return out


def _label_column(rows: np.ndarray, name: str, names: dict[int, str],
                  categories: tuple[str, ...] | None = None) -> Labels:
    return Labels(np.asarray(rows[name], dtype=float).astype(np.int64), names, categories)


def _boolean_column(rows: np.ndarray, name: str) -> np.ndarray:
    return np.asarray(rows[name], dtype=float) > 0.5


def _unit_block(rows: np.ndarray, name: str, scale: float) -> np.ndarray:
    """A field's components as the columns of one array, in the column unit (SI times ``scale``)."""
    return np.asarray(rows[name], dtype=float).reshape(len(rows), -1) * scale


def _component(block: Callable[[], np.ndarray], j: int) -> np.ndarray:
    return block()[:, j]
