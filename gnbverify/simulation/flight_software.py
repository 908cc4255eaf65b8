"""The flight software of the GNB as one compiled tick: estimate, decide the mode, control.

Runs at the flight-software period (1 s by default: the rate of the star tracker and of the
GNB's ADCS computer loop; the truth model integrates ``steps.truth_by_mode`` between ticks, by
default two steps of 0.5 s, ten of 0.1 s while detumbling). A tick
(:func:`flight_software_tick_nb`) takes only the tick's sensor outputs
(:data:`~gnbverify.simulation.sensing.SENSOR_OUTPUTS`), its own state (:data:`FSW_STATE`), its
parameters (:class:`FswParams`), its onboard models (:class:`Onboard`) and its scratch
(:data:`FSW_WORK`, its own buffers), and writes the actuator commands (:data:`COMMANDS`), held
until the next tick. Everything it does follows the
paper:

* **Onboard references** (:class:`Onboard`): the Sun ephemeris and GMST (the truth's tables), its
  own geomagnetic field model (the paper's tilted dipole by default, while the truth has the full
  IGRF: TRIAD sees the model error), the position and velocity from the configured orbit
  knowledge, the star catalogue the tracker's ids refer to (its directions aberrated for the
  onboard velocity, ``aberration_correction``, to match the tracker's apparent stars), the nominal
  inertia, the wheel geometry. With the total inertia ``J`` (the paper's), the wheel momentum of eqs. pp and hrwd
  is the rotors' momentum relative to the body, ``h = I_w Omega`` from the tachometers (the truth
  model's absolute rotor momentum would count the rotors' axial inertia twice).
* **Attitude determination** (paper sec. "Attitude Determination"): star-tracker QUEST when the
  tracker outputs, otherwise Sun sensor + magnetometer TRIAD, otherwise the last estimate
  propagated with the last rate (:func:`gnbverify.estimation.logic.determine_attitude_into_nb`). The
  magnetometer is sampled with the torquers off (duty cycling), so it sees only the bus's
  residual dipole.
* **Rates** (paper sec. "Angular Velocity Estimation" and "Filtering"): backward differences of
  consecutive determined quaternions, ``omega = 2 Xi(q)^T q'``, low-pass filtered (F1 or F2); a
  difference is skipped when the source changes (TRIAD -> QUEST would otherwise be read as a
  rate spike) or when the estimate was propagated, and the filter restarts on the first
  difference of a new source or after a gap (its memory holds another sensor's or an old rate). While propagating in a wheel mode, the rate
  is carried forward with Euler's equation and the commanded torque (holding it frozen would let
  the slew law keep torquing against a rate it never sees change); in detumbling it is held.
  Optionally (``estimator = mekf``) the multiplicative EKF of :mod:`gnbverify.estimation.mekf`
  replaces differencing outside detumbling; it predicts with the commanded control torque.
* **Modes** (:class:`~gnbverify.simulation.modes.Mode`): DETUMBLE / SAFE_HOLD run the detumbling
  law (paper eq. detumbling); when the estimated rate has stayed below ``detumble_exit_rate`` for
  ``detumble_exit_hold`` the software goes to ACQUIRE (slew to the scheduled target) provided the
  total body momentum ``|J omega + A h|`` is below ``detumble_exit_momentum`` (80 % of one wheel's
  capacity by default, so the wheels can absorb it), then TRACK once the boresight error
  estimated from star-tracker attitudes (QUEST, not TRIAD nor propagated) has stayed below
  ``track_enter_angle`` for ``track_enter_hold`` (back to ACQUIRE if it
  grows above ``track_exit_angle``: target lost); a newly scheduled target starts a REPOINT
  (slew) that ends in TRACK likewise; an estimated rate above ``safe_hold_rate`` for
  ``safe_hold_persistence`` in any wheel mode drops to SAFE_HOLD.
* **Control**: slew and track with the Lyapunov law (paper eq. trackinglaw), its attitude term
  limited so that slews run at most at ``max_slew_rate`` (below the star tracker's rate limit),
  with the fine gains while the star tracker drives the estimate and lower "coarse" gains on
  TRIAD (whose degree-level, white errors, differenced into rates, would otherwise be fed
  through the fine loop's rate gain and spin the body up), mapped onto the wheels (eq. hrwd);
  momentum dumping with the magnetorquers (eq. satur or the cross-product law). While no
  attitude is measured and the rate carried forward came from TRIAD differencing, the paper's
  propagation steers on it (``blind_rate: keep``), which drives the true rate to minus that rate's
  error (0.5 deg/s within 100 s of an eclipse entry in the paper's Alpha Circini case);
  ``zero`` and ``hold_wheels`` are the alternatives (none is clearly better over a sweep: the
  attitude drifts unobserved either way). The dipole laws
  return their demand; the software limits it to the torquers' range and keeps the demand in its
  state for the observer.
"""

from __future__ import annotations

import enum
from typing import NamedTuple

import numpy as np
from numba import njit

from ..attitude import cross3_into_nb, matvec3_into_nb, matvec_into_nb, quat_to_dcm_into_nb
from ..control.detumble import bang_bang_bdot_into_nb, bdot_dipole_into_nb, detumble_dipole_into_nb
from ..control.momentum import (clip_dipole_into_nb, desat_dipole_cross_into_nb, desat_dipole_paper_into_nb,
                                wheel_torque_command_into_nb)
from ..control.tracking import tracking_torque_into_nb
from ..dynamics.rigid_body import euler_rate_into_nb
from ..dynamics.truth import ACTUATOR_COMMANDS, MAX_WHEELS
from ..environment.igrf import igrf_field_eci_into_nb
from ..environment.tables import (
    Ephemeris,
    VectorTable,
    earth_velocity_eci_into_nb,
    gmst_nb,
    sun_eci_into_nb,
    vector_table_into_nb,
    vector_table_rate_into_nb,
)
from ..estimation.filters import lowpass_reset_nb, lowpass_step_into_nb
from ..estimation.logic import determine_attitude_into_nb
from ..estimation.mekf import mekf_predict_nb, mekf_update_nb
from ..estimation.rates import rate_backward_quat_into_nb
from ..estimation.sources import Source
from ..estimation.triad import triad_covariance_nb
from ..estimation.wahba import QUEST_WORK_FIXED, QUEST_WORK_PER_VECTOR, quest_covariance_nb
from ..sensors.aberration import aberrate_into_nb
from ..sensors.star_tracker import TrackerStatus
from .modes import Mode, Reason
from .sensing import MAX_TRACKED, unit_from_to_into_nb


class Desaturation(enum.IntEnum):
    """Momentum-dumping law (``flight_software.desaturation``)."""

    OFF = 0
    PAPER = 1
    """Paper eq. (satur)."""
    CROSS_PRODUCT = 2
    """``m = k h x B / |B|^2`` (M&C eq. 7.61)."""


class Estimator(enum.IntEnum):
    """Attitude and rate estimator (``flight_software.estimator``)."""

    PAPER = 0
    """Static determination, differenced rates, F1/F2 filter (the paper)."""
    MEKF = 1
    """Gyro-less multiplicative EKF (beyond the paper)."""


class OrbitKnowledge(enum.IntEnum):
    """Where the flight software's spacecraft position comes from (``flight_software.orbit_knowledge``)."""

    TRUTH = 0
    """The sensor record's position fix: exact."""
    TLE = 1
    """An SGP4 element set fitted to the orbit at the epoch, propagated on board (``Onboard.orbit``)."""


class BlindRate(enum.IntEnum):
    """What a wheel mode does with no attitude measured when its rate came from differenced TRIAD
    attitudes (tenths of a deg/s of noise against a controlled body's hundredths):
    ``flight_software.blind_rate``."""

    KEEP = 0
    """Steer on the TRIAD rate carried forward (the paper's propagation; it drives the true rate to
    minus the rate's error)."""
    ZERO = 1
    """The rate estimate is reset to zero and the attitude held on the propagated estimate."""
    HOLD_WHEELS = 2
    """The wheels hold (no torque) until a rate is measured again."""


class DetumbleBlind(enum.IntEnum):
    """What detumbling does while the rate is not measured (eclipse, no star tracker): ``flight_software.detumble_blind``."""

    BDOT = 0
    """The magnetometer alone: bang-bang B-dot while the field turns in the body at or above the
    switch rate (``|b'| = |omega x b|``, the rate normal to the field), below it the proportional
    B-dot on the low-passed field derivative."""
    HOLD = 1
    """Torquers off until the rate is measured again."""


class FswParams(NamedTuple):
    """Tuning, laws and the uplinked target schedule of the flight software (SI)."""

    dt: float
    """Tick period [s]."""
    detumble_switch_rate: float
    detumble_exit_rate: float
    detumble_exit_hold: float
    detumble_exit_momentum: float
    safe_hold_rate: float
    safe_hold_persistence: float
    max_slew_rate: float
    track_enter_angle: float
    track_enter_hold: float
    track_exit_angle: float
    k_omega: float
    """Rate gain of the Lyapunov law with the star tracker [N m s]."""
    k_a: float
    """Attitude gain of the Lyapunov law with the star tracker [N m]."""
    k_omega_coarse: float
    k_a_coarse: float
    k_det: float
    """B-cross gain of paper eq. (par1) [N m s]."""
    dipole_max: float
    """Magnetorquer limit per axis [A m^2]."""
    wheel_torque_max: float
    """The wheels' torque limit [N m] (M_max of paper eq. satur)."""
    desaturation: int
    """:class:`Desaturation` code."""
    desaturation_gain: float
    estimator: int
    """:class:`Estimator` code."""
    mekf_torque_psd: float
    dipole_on_fraction: float
    """Fraction of each tick the magnetorquers are on (1 - ``magnetometer_duty``)."""
    detumble_blind: int
    """:class:`DetumbleBlind` code."""
    damp_without_estimate: bool
    blind_rate: int
    """:class:`BlindRate` code: a wheel mode with no measurement after a TRIAD-differenced rate."""
    """While ACQUIRE/REPOINT waits for a first attitude: damp the rate with B-dot (else torquers off)."""
    star_sigma: float
    """Per-star direction error the estimator assumes [rad]."""
    sun_sigma: float
    """Per-axis Sun-sensor direction error the estimator assumes [rad]."""
    mag_sigma: float
    """Per-axis magnetometer direction error the estimator assumes [rad]."""
    triad_min_separation: float
    rate_filter: bool
    """Low-pass filter the differenced rates."""
    filter_b: np.ndarray
    """Rate-filter numerator (3,) (:mod:`gnbverify.estimation.filters`)."""
    filter_a: np.ndarray
    """Rate-filter denominator (3,)."""
    boresight_body: np.ndarray
    """Camera boresight, body axes."""
    target_eci: np.ndarray
    """Target directions (n, 3), J2000."""
    target_start: np.ndarray
    """When each target's slot starts [s] (n,)."""
    q_desired: np.ndarray
    """Desired attitude for each target (n, 4)."""
    aberration_correction: bool
    """Aberrate the catalogue's star directions for the onboard velocity before QUEST."""


class Onboard(NamedTuple):
    """The flight software's own models of the world (module docstring)."""

    ephemeris: Ephemeris
    """Sun ephemeris and GMST tables."""
    field: np.void
    """Onboard geomagnetic field model (:data:`~gnbverify.environment.igrf.IGRF_MODEL`: the
    tilted dipole, degree 1, by default; or the IGRF to a chosen degree)."""
    orbit_knowledge: int
    """:class:`OrbitKnowledge` code."""
    orbit: VectorTable
    """Onboard position [m], J2000, against time: SGP4 of the onboard element set (``TLE``)."""
    position_error_rsw: np.ndarray
    """The constant radial / along-track / cross-track error [m] included in ``orbit``."""
    star_eci: np.ndarray
    """Onboard star catalogue (m, 3), J2000; the tracker's ids index it."""
    inertia: np.ndarray
    """Nominal inertia of the spacecraft [kg m^2]."""
    inertia_inv: np.ndarray
    wheel_axes: np.ndarray
    """Wheel spin axes, 3 x N."""
    wheel_axes_pinv: np.ndarray
    """Pseudo-inverse of ``wheel_axes``, N x 3."""
    wheel_inertia: float
    """Rotor inertia about its spin axis [kg m^2]."""


FSW_STATE = np.dtype([
    ("q_est", np.float64, 4),
    ("omega_est", np.float64, 3),
    ("estimate_valid", np.bool_),
    ("q_meas_prev", np.float64, 4),
    ("q_meas_prev_valid", np.bool_),
    ("source", np.int64),
    ("source_prev", np.int64),
    ("b_prev", np.float64, 3),
    ("b_prev_valid", np.bool_),
    ("b_dot_valid", np.bool_),
    ("b_dot_filter", np.float64, (3, 2)),
    ("mode", np.int64),
    ("hold", np.float64),
    ("safe_timer", np.float64),
    ("rate_age", np.float64),
    ("rate_source", np.int64),
    ("waiting", np.bool_),
    ("target", np.int64),
    ("torque_cmd", np.float64, 3),
    ("dipole_cmd", np.float64, 3),
    ("dipole_demand", np.float64, 3),
    ("mekf_on", np.bool_),
    ("filter_state", np.float64, (3, 2)),
    ("p_cov", np.float64, (6, 6)),
], align=True)
"""The flight software's memory: attitude and rate estimate, the previous determined quaternion
and its source (for differencing), the previous unit field and the low-pass filter state of its
derivative (for B-dot), the mode with its hold
and safe-hold timers [s], the time since the rate was last measured [s] and the source of the
attitudes it was measured from (:class:`~gnbverify.estimation.sources.Source`), whether the pointing
control waits for a first estimate, the target index (-1: none), the last commanded torque
[N m] and dipole [A m^2] (within the torquers' limit) with the control law's dipole demand before
that limit (what the observer checks against the torquers), the MEKF state and covariance, the rate filter's state."""

FSW_WORK = np.dtype([
    ("r_onboard_eci", np.float64, 3),
    ("v_onboard_eci", np.float64, 3),
    ("sun_eci", np.float64, 3),
    ("s_ref", np.float64, 3),
    ("b_ref", np.float64, 3),
    ("v_obs", np.float64, 3),
    ("st_eci", np.float64, (MAX_TRACKED, 3)),
    ("q_meas", np.float64, 4),
    ("r_meas", np.float64, (3, 3)),
    ("known_torque", np.float64, 3),
    ("w_raw", np.float64, 3),
    ("w_dot", np.float64, 3),
    ("h_wheels_tach", np.float64, MAX_WHEELS),
    ("b_unit", np.float64, 3),
    ("b_dot", np.float64, 3),
    ("b_dot_smooth", np.float64, 3),
    ("j_omega", np.float64, 3),
    ("h_body", np.float64, 3),
    ("a_est", np.float64, (3, 3)),
    ("attitude_work", np.float64, MAX_TRACKED + QUEST_WORK_PER_VECTOR * MAX_TRACKED + QUEST_WORK_FIXED),
], align=True)
"""The flight software's scratch for one tick (:func:`new_work`), kept so that a tick allocates
almost nothing on the heap: the onboard references (position, velocity, Sun, field, the
catalogue stars aberrated for the observer), the determined quaternion and its covariance, the
torque the software knows it applied, the raw differenced rate and the propagated rate's
derivative, the wheel momenta, the field direction and its derivatives, the body momentum,
the estimate's attitude matrix and attitude determination's work array (the stars' equal weights
and QUEST's vectors and matrices). Nothing in it survives a tick: every field is
written before it is read."""

COMMANDS = ACTUATOR_COMMANDS
"""The actuator commands a tick writes, held until the next: the truth model's input record
(:data:`gnbverify.dynamics.truth.ACTUATOR_COMMANDS`), which applies the hardware limits."""


def initial_state(initial_mode: Mode, target: int) -> np.ndarray:
    """The :data:`FSW_STATE` at power-on (a one-element array): no estimate yet, ``initial_mode``."""
    fs = np.zeros(1, dtype=FSW_STATE)
    fs[0]["q_est"][3] = 1.0
    fs[0]["mode"] = initial_mode
    fs[0]["target"] = target
    fs[0]["source"] = Source.NONE
    fs[0]["source_prev"] = Source.NONE
    fs[0]["rate_age"] = np.inf
    fs[0]["rate_source"] = Source.NONE
    return fs


_ZERO3 = np.zeros(3)
"""The inertially fixed target's desired rate and its derivative (a constant of the compiled code)."""


def new_work() -> np.ndarray:
    """A one-element :data:`FSW_WORK` array, created once per run."""
    return np.zeros(1, dtype=FSW_WORK)


@njit(cache=True)
def _norm3(v):
    return np.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])


@njit(cache=True)
def scheduled_target_nb(t: float, target_start: np.ndarray) -> int:
    """Index of the target whose slot contains ``t`` (the last one started), -1 before the first."""
    k = -1
    for i in range(target_start.shape[0]):
        if target_start[i] <= t + 1e-9:
            k = i
    return k


@njit(cache=True)
def boresight_error_nb(q: np.ndarray, boresight_body: np.ndarray, target_eci: np.ndarray, a: np.ndarray) -> float:
    """Angle [rad] between the body boresight at attitude ``q`` and a target direction (``a``: a
    3 x 3 scratch for the attitude matrix)."""
    quat_to_dcm_into_nb(q, a)
    c = 0.0
    for i in range(3):
        c += (a[0, i] * boresight_body[0] + a[1, i] * boresight_body[1] + a[2, i] * boresight_body[2]) * target_eci[i]
    return np.arccos(min(1.0, max(-1.0, c)))


@njit(cache=True)
def _known_torque_into(fs, fp, b_body, out):
    """The torque the software knows it applied over the last tick [N m], into ``out``: the
    commanded control torque plus its magnetorquer dipole (time-averaged over the duty cycle)
    crossed with the measured field."""
    cross3_into_nb(fs.dipole_cmd, b_body, out)
    for i in range(3):
        out[i] = fs.torque_cmd[i] + fp.dipole_on_fraction * out[i]


@njit(cache=True)
def _estimate(fs, fp, onboard, q_meas, r_meas, src, mode, b_body, work):
    """Update the attitude and rate estimate from this tick's determination (module doc); where
    it predicts (the MEKF, a propagated rate), with the torque it knows it applied
    (:func:`_known_torque_into`, into ``work``)."""
    dt = fp.dt
    fs.rate_age += dt
    use_mekf = fp.estimator == Estimator.MEKF and mode != Mode.DETUMBLE and mode != Mode.SAFE_HOLD
    measured = src == Source.TRIAD or src == Source.QUEST
    if use_mekf:
        if not fs.mekf_on:
            if not measured:
                return
            fs.mekf_on = True
            for i in range(4):
                fs.q_est[i] = q_meas[i]
            fs.p_cov[:, :] = 0.0
            for i in range(3):
                fs.p_cov[i, i] = (1.0 * np.pi / 180.0) ** 2
                fs.p_cov[3 + i, 3 + i] = (0.1 * np.pi / 180.0) ** 2
        else:
            psd = np.full(3, fp.mekf_torque_psd)
            torque = work.known_torque
            _known_torque_into(fs, fp, b_body, torque)
            q, w, p = mekf_predict_nb(fs.q_est.copy(), fs.omega_est.copy(), fs.p_cov.copy(), onboard.inertia,
                                      onboard.inertia_inv, torque, psd, dt, dt)
            fs.q_est[:] = q
            fs.omega_est[:] = w
            fs.p_cov[:, :] = p
            if measured and r_meas[0, 0] > 0.0:
                q, w, p, _nis, ok = mekf_update_nb(fs.q_est.copy(), fs.omega_est.copy(), fs.p_cov.copy(), q_meas,
                                                   r_meas)
                if ok:
                    fs.q_est[:] = q
                    fs.omega_est[:] = w
                    fs.p_cov[:, :] = p
                    fs.rate_age = 0.0
                    fs.rate_source = src
        fs.estimate_valid = True
        return
    fs.mekf_on = False
    if measured:
        if fs.q_meas_prev_valid and fs.source_prev == src:
            w_raw = work.w_raw
            rate_backward_quat_into_nb(fs.q_meas_prev, q_meas, dt, w_raw)
            if fp.rate_filter and (fs.rate_source != src or fs.rate_age > 2.0 * dt + 1e-9):
                # a new source or a gap: the filter restarts on this difference (its memory holds
                # another sensor's, or an old, rate)
                lowpass_reset_nb(fp.filter_b, fp.filter_a, fs.filter_state, w_raw)
                fs.omega_est[:] = w_raw
            elif fp.rate_filter:
                lowpass_step_into_nb(fp.filter_b, fp.filter_a, fs.filter_state, w_raw, fs.omega_est)
            else:
                fs.omega_est[:] = w_raw
            fs.rate_age = 0.0
            fs.rate_source = src
        fs.q_meas_prev[:] = q_meas
        fs.q_meas_prev_valid = True
        fs.source_prev = src
    else:
        fs.q_meas_prev_valid = False
        if (src == Source.PROPAGATED and fp.blind_rate == BlindRate.ZERO and fs.rate_source == Source.TRIAD
                and mode != Mode.DETUMBLE and mode != Mode.SAFE_HOLD):
            fs.omega_est[:] = 0.0
            fs.rate_source = Source.NONE
        if src == Source.PROPAGATED and mode != Mode.DETUMBLE and mode != Mode.SAFE_HOLD:
            # no measurement in a wheel mode: carry the rate forward with Euler's equation and the
            # known torque, so the loop does not keep pushing against a frozen rate estimate
            # (in detumbling the paper's "last rate estimate" is held: the magnetic torque is tiny
            # and an explicit Euler step of the gyroscopic term is unstable at tens of deg/s)
            w = fs.omega_est
            w_dot = work.w_dot
            _known_torque_into(fs, fp, b_body, work.known_torque)
            euler_rate_into_nb(w, np.zeros(0), onboard.inertia, onboard.inertia_inv, np.zeros((3, 0)),
                               work.known_torque, np.zeros(0), w_dot)
            for i in range(3):  # w_dot is complete, so w may be updated in place
                w[i] = w[i] + dt * w_dot[i]
    if src != Source.NONE:
        fs.q_est[:] = q_meas
        fs.estimate_valid = True


@njit(cache=True)
def _transition(fs, to_mode, reason):
    """Switch mode (the hold timer restarts); returns the reason for the event log."""
    fs.mode = to_mode
    fs.hold = 0.0
    return reason


@njit(cache=True)
def flight_software_tick_nb(so, fs, fp, onboard, cmd, work) -> int:
    """One flight-software tick on the sensor record ``so`` (module doc).

    ``fs`` (:data:`FSW_STATE`) is advanced in place, the held commands are written into ``cmd``
    (:data:`COMMANDS`); ``work`` (:data:`FSW_WORK`) is the tick's scratch. Returns the
    :class:`~gnbverify.simulation.modes.Reason` of a mode change made in this tick, or -1.
    """
    dt = fp.dt
    t = so.t
    reason = -1
    nw = onboard.wheel_axes.shape[1]

    # --- onboard references -------------------------------------------------------------------
    r_eci = work.r_onboard_eci
    v_eci = work.v_onboard_eci
    if onboard.orbit_knowledge == OrbitKnowledge.TLE:
        vector_table_into_nb(onboard.orbit, t, r_eci)
        vector_table_rate_into_nb(onboard.orbit, t, v_eci)
    else:
        r_eci[:] = so.position_fix_eci
        v_eci[:] = so.velocity_fix_eci
    eph = onboard.ephemeris
    sun_eci = work.sun_eci
    sun_eci_into_nb(eph, t, sun_eci)
    s_ref = work.s_ref
    unit_from_to_into_nb(r_eci, sun_eci, s_ref)
    b_ref = work.b_ref
    igrf_field_eci_into_nb(r_eci, gmst_nb(eph, t), onboard.field, b_ref)
    n_st = so.st_count
    st_body = so.st_body[:n_st]
    st_eci = work.st_eci[:n_st]
    v_obs = work.v_obs
    v_obs[:] = 0.0
    if fp.aberration_correction:  # the catalogue's directions as the tracker sees them
        earth_velocity_eci_into_nb(eph, t, v_obs)
        for i in range(3):
            v_obs[i] += v_eci[i]
    for p in range(n_st):
        aberrate_into_nb(onboard.star_eci[so.st_id[p]], v_obs, st_eci[p])
    b_body = so.mag_body
    s_body = so.sun_body

    # --- attitude determination ------------------------------------------------------------------
    q_meas = work.q_meas
    src = determine_attitude_into_nb(
        s_body, so.sun_valid, s_ref, b_body, True, b_ref, st_body, st_eci, n_st, so.st_status == TrackerStatus.OK,
        True, fs.q_est, fs.estimate_valid, fs.omega_est, dt, fp.triad_min_separation, q_meas, work.attitude_work,
    )
    r_meas = work.r_meas
    r_meas[:, :] = 0.0
    if fp.estimator == Estimator.MEKF:
        if src == Source.QUEST:
            p_meas, ok = quest_covariance_nb(st_body, np.full(n_st, fp.star_sigma))
            if ok:
                r_meas[:, :] = p_meas
        elif src == Source.TRIAD:
            bn = b_body / _norm3(b_body)
            p_meas, ok = triad_covariance_nb(bn, s_body, fp.mag_sigma, fp.sun_sigma)
            if ok:
                r_meas[:, :] = p_meas
    mode = fs.mode
    _estimate(fs, fp, onboard, q_meas, r_meas, src, mode, b_body, work)
    fs.source = src
    q_est = fs.q_est  # neither is written again in this tick
    w_est = fs.omega_est
    w_norm = _norm3(w_est)

    # wheel momenta from the tachometers, relative to the body: with the total inertia J the
    # spacecraft's momentum is J omega + A h (paper eq. pp), h = I_w Omega
    h_wheels = work.h_wheels_tach[:nw]
    for j in range(nw):
        h_wheels[j] = onboard.wheel_inertia * so.wheel_speed[j]

    # field-direction derivative for B-dot
    b_unit = work.b_unit
    b_norm = _norm3(b_body)
    for i in range(3):
        b_unit[i] = b_body[i] / b_norm
    b_dot = work.b_dot
    b_dot[:] = 0.0
    b_dot_ok = fs.b_prev_valid
    if b_dot_ok:
        for i in range(3):
            b_dot[i] = (b_unit[i] - fs.b_prev[i]) / dt
    fs.b_prev[:] = b_unit
    fs.b_prev_valid = True
    # the proportional B-dot acts on the field derivative low-passed like the rates (a raw 1 s
    # difference of an 80 nT magnetometer in a 18 uT field is 0.006 rad/s of noise: it pumps)
    b_dot_smooth = work.b_dot_smooth
    b_dot_smooth[:] = b_dot
    if b_dot_ok and fp.rate_filter:
        if fs.b_dot_valid:
            lowpass_step_into_nb(fp.filter_b, fp.filter_a, fs.b_dot_filter, b_dot, b_dot_smooth)
        else:
            lowpass_reset_nb(fp.filter_b, fp.filter_a, fs.b_dot_filter, b_dot)
    fs.b_dot_valid = b_dot_ok

    # --- mode logic ----------------------------------------------------------------------------
    scheduled = scheduled_target_nb(t, fp.target_start)
    if mode == Mode.DETUMBLE or mode == Mode.SAFE_HOLD:
        h_body = work.h_body
        matvec3_into_nb(onboard.inertia, w_est, work.j_omega)
        matvec_into_nb(onboard.wheel_axes, h_wheels, h_body)
        for i in range(3):
            h_body[i] = work.j_omega[i] + h_body[i]
        if (fs.estimate_valid and w_norm < fp.detumble_exit_rate and scheduled >= 0
                and _norm3(h_body) < fp.detumble_exit_momentum):
            fs.hold += dt
            if fs.hold >= fp.detumble_exit_hold - 1e-9:
                reason = _transition(fs, Mode.ACQUIRE, Reason.RATE_LOW)
                fs.target = scheduled
        else:
            fs.hold = 0.0
    else:
        fs.safe_timer = fs.safe_timer + dt if w_norm > fp.safe_hold_rate else 0.0
        if fs.safe_timer >= fp.safe_hold_persistence - 1e-9:
            reason = _transition(fs, Mode.SAFE_HOLD, Reason.RATE_LIMIT)
            fs.safe_timer = 0.0
        elif scheduled != fs.target:
            reason = _transition(fs, Mode.REPOINT, Reason.SCHEDULE)
            fs.target = scheduled
        elif not fs.estimate_valid:
            if not fs.waiting:  # no attitude yet: no pointing command (the wheels hold)
                fs.waiting = True
                reason = Reason.NO_ESTIMATE
        elif fs.waiting:
            fs.waiting = False
            reason = Reason.ESTIMATE_VALID
        elif mode == Mode.TRACK and boresight_error_nb(q_est, fp.boresight_body, fp.target_eci[fs.target],
                                                       work.a_est) > fp.track_exit_angle:
            reason = _transition(fs, Mode.ACQUIRE, Reason.LOST)
        elif mode == Mode.ACQUIRE or mode == Mode.REPOINT:
            # on target by a measured star-tracker attitude only: TRIAD's degrees cannot tell
            # 0.5 deg, and a propagated attitude is dead reckoning
            if src == Source.QUEST and boresight_error_nb(q_est, fp.boresight_body, fp.target_eci[fs.target],
                                                          work.a_est) < fp.track_enter_angle:
                fs.hold += dt
                if fs.hold >= fp.track_enter_hold - 1e-9:
                    reason = _transition(fs, Mode.TRACK, Reason.ON_TARGET)
            else:
                fs.hold = 0.0
    mode = fs.mode

    # --- control -------------------------------------------------------------------------------
    rate_measured = fs.rate_age <= 2.0 * dt + 1e-9
    if mode == Mode.DETUMBLE or mode == Mode.SAFE_HOLD or fs.waiting:
        for j in range(MAX_WHEELS):
            cmd.wheel_torque[j] = 0.0
        fs.torque_cmd[:] = 0.0
        if not b_dot_ok or (fs.waiting and not fp.damp_without_estimate):
            fs.dipole_demand[:] = 0.0
        elif fs.waiting or not rate_measured:
            # no rate to feed back: what the magnetometer alone gives (the paper's switch on the
            # rate read from the field's own turning, |b'| = |omega x b|), or nothing
            if not fs.waiting and fp.detumble_blind == DetumbleBlind.HOLD:
                fs.dipole_demand[:] = 0.0
            elif _norm3(b_dot_smooth) >= fp.detumble_switch_rate:  # the smoothed one: noise spikes do not switch
                bang_bang_bdot_into_nb(b_dot, fp.dipole_max, fs.dipole_demand)
            else:
                bdot_dipole_into_nb(b_dot_smooth, b_body, fp.k_det, fs.dipole_demand)
        else:
            detumble_dipole_into_nb(w_est, b_body, b_dot, fp.k_det, fp.dipole_max, fp.detumble_switch_rate,
                                    fs.dipole_demand)
    else:
        k = fs.target
        zero = _ZERO3
        # fine gains only on a star-tracker attitude (measured or propagated) with a rate differenced
        # from star-tracker attitudes: a QUEST fix after an eclipse still carries the old rate
        fine = (src == Source.QUEST or src == Source.PROPAGATED) and fs.rate_source == Source.QUEST
        if src == Source.PROPAGATED and fs.rate_source != Source.QUEST and fp.blind_rate == BlindRate.HOLD_WHEELS:
            # no measurement, and the rate carried forward came from differenced TRIAD attitudes
            # (tenths of a deg/s of noise): the wheels hold until a rate is measured again
            fs.torque_cmd[:] = 0.0
            for j in range(nw):
                cmd.wheel_torque[j] = 0.0
        else:
            k_w = fp.k_omega if fine else fp.k_omega_coarse
            k_a = fp.k_a if fine else fp.k_a_coarse
            tracking_torque_into_nb(q_est, w_est, fp.q_desired[k], zero, zero, onboard.inertia, k_w, k_a,
                                    fp.max_slew_rate, fs.torque_cmd)
            wheel_torque_command_into_nb(fs.torque_cmd, w_est, h_wheels, onboard.wheel_axes, onboard.wheel_axes_pinv,
                                         cmd.wheel_torque[:nw])
        h_body = work.h_body
        matvec_into_nb(onboard.wheel_axes, h_wheels, h_body)
        if fp.desaturation == Desaturation.CROSS_PRODUCT:
            desat_dipole_cross_into_nb(h_body, b_body, fp.desaturation_gain, fs.dipole_demand)
        elif fp.desaturation == Desaturation.PAPER:
            desat_dipole_paper_into_nb(h_body, b_body, fp.wheel_torque_max, fs.dipole_demand)
        else:
            fs.dipole_demand[:] = 0.0
    clip_dipole_into_nb(fs.dipole_demand, fp.dipole_max, fs.dipole_cmd)
    cmd.dipole[:] = fs.dipole_cmd
    cmd.dipole_on_fraction = fp.dipole_on_fraction
    return reason

