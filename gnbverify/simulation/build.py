"""From a validated :class:`~gnbverify.config.scenario.Scenario` to the compiled inputs of one case.

Every random stream of a case (sensor biases, misalignments and noise) is drawn from
``numpy.random.SeedSequence(seed)`` children in a fixed order, so a case is reproducible from
its seed alone. :func:`built_parameters` reads the scenario's numeric parameters back from the
records that were actually built (what the compiled loop will use), by field name, so a sweep
can check that every dispersed value reached the model.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq
from scipy.signal import freqz

from .. import frames, timebase
from ..config.scenario import FlightSoftwareCfg, Scenario, SpacecraftCfg, StarTrackerCfg
from ..config.sweep import epoch_seconds
from ..constants import MU_EARTH
from ..control.detumble import bdot_gain, geomagnetic_inclination
from ..control.pointing import roll_law_quaternion
from ..control.tracking import gains_for
from ..dynamics.truth import I_H, I_Q, I_R, I_V, I_W, EclipseModel, TruthModel, TruthOptions
from ..environment import earth_dipole_ecef, magnetic_field_eci, sun_position_eci
from ..environment.igrf import igrf_model
from ..estimation.filters import first_order_coefficients, second_order_coefficients
from ..estimation.logic import TRIAD_MIN_SEPARATION_RAD
from ..environment.tables import EMPTY_VECTOR_TABLE, VectorTable, vector_table
from ..orbit import elements_to_state, state_to_elements, tle_to_state
from ..orbit.geometry import ltan_hours, raan_from_ltan
from ..orbit.tle import fit_tle, sgp4_states_eci
from ..planning.observability import Geometry
from ..planning.scheduler import Plan, PlannerOptions, Pointing, plan_schedule
from ..sensors.magnetometer import Magnetometer, MagnetometerParams
from ..sensors.star_tracker import StarTracker, StarTrackerParams
from ..sensors.sun_sensors import SunSensorArray, SunSensorParams
from ..spacecraft import Magnetorquers, ReactionWheels, Spacecraft
from .closed_loop import Mission
from .flight_software import (
    BlindRate,
    DetumbleBlind,
    Desaturation,
    Estimator,
    FswParams,
    Onboard,
    OrbitKnowledge,
    scheduled_target_nb,
)
from .modes import Mode
from .sensing import MAX_TRACKED, SensorModels, SensorNoise, Truth

MAX_EVENTS = 10_000


@dataclass(frozen=True)
class ActuatorErrorParams:
    """Standard deviations of the truth-side actuator errors drawn per case (SI; the scenario's
    ``spacecraft.*_sigma`` fields, :class:`gnbverify.config.scenario.SpacecraftCfg`)."""

    wheel_torque_scale_sigma: float = 0.0
    wheel_misalignment_sigma: float = 0.0
    magnetorquer_scale_sigma: float = 0.0
    magnetorquer_misalignment_sigma: float = 0.0

    @classmethod
    def from_config(cls, c: SpacecraftCfg) -> "ActuatorErrorParams":
        return cls(**{f.name: getattr(c, f.name) for f in fields(cls)})


def _normal_pair(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing ``axis`` to a right-handed orthonormal triad."""
    e = np.eye(3)[int(np.argmin(np.abs(axis)))]
    p1 = np.cross(axis, e)
    p1 /= np.linalg.norm(p1)
    return p1, np.cross(axis, p1)


def with_actuator_errors(sc: Spacecraft, errors: ActuatorErrorParams, rng: np.random.Generator) -> Spacecraft:
    """The spacecraft as flown: each wheel's torque scaled by ``1 + sigma N(0, 1)``, its spin axis
    tilted by ``N(0, sigma^2)`` about each of the two axes normal to it (Rodrigues' rotation), and
    the torquers' dipole through ``I + E`` (scale factors ``N(0, sigma_s^2)`` on the diagonal,
    misalignment ``N(0, sigma_m^2)`` [rad] off it). The flight software keeps ``sc`` (nominal)."""
    from scipy.spatial.transform import Rotation

    w = sc.wheels
    n = w.count
    scale = w.torque_scale_array * (1.0 + errors.wheel_torque_scale_sigma * rng.standard_normal(n))
    tilt = errors.wheel_misalignment_sigma * rng.standard_normal((n, 2))
    axes = np.empty_like(np.asarray(w.axes_body, float))
    for k in range(n):
        a = np.asarray(w.axes_body[:, k], float)
        p1, p2 = _normal_pair(a)
        axes[:, k] = Rotation.from_rotvec(tilt[k, 0] * p1 + tilt[k, 1] * p2).apply(a)
    z = rng.standard_normal((3, 3))
    e = np.where(np.eye(3, dtype=bool), errors.magnetorquer_scale_sigma * z, errors.magnetorquer_misalignment_sigma * z)
    return replace(sc, wheels=replace(w, axes_body=axes, torque_scale=scale),
                   magnetorquers=replace(sc.magnetorquers, dipole_matrix=sc.magnetorquers.dipole_matrix @ (np.eye(3) + e)))


@dataclass
class CaseModel:
    """Everything one compiled closed-loop run needs, plus the built objects it came from."""

    scenario: Scenario
    seed: int
    spacecraft: Spacecraft
    """As flown (truth): with the case's actuator errors (:func:`with_actuator_errors`)."""
    actuator_errors: ActuatorErrorParams
    truth_model: TruthModel
    truth: Truth
    state0: np.ndarray
    sun_sensors: SunSensorArray
    magnetometer: Magnetometer
    star_tracker: StarTracker
    sensors: SensorModels
    noise: SensorNoise
    fsw: FswParams
    onboard: Onboard
    mission: Mission
    n_ticks: int
    log_every: int
    orbit_period: float
    initial_mode: Mode
    initial_target: int
    slot_names: tuple[str, ...]
    """The target of each slot of the flight software's schedule."""
    plan: Plan | None
    """The planner's schedule (``schedule: planned``), else None."""


def build_spacecraft(s: Scenario) -> Spacecraft:
    """The :class:`Spacecraft` of a scenario (GNB defaults with its overrides)."""
    c = s.spacecraft
    wheels = ReactionWheels(axes_body=np.array(c.wheel_axes, dtype=float).T, inertia=c.wheel_inertia,
                            h_max=c.wheel_momentum_max, torque_max=c.wheel_torque_max,
                            coulomb_friction=c.wheel_coulomb_friction, viscous_friction=c.wheel_viscous_friction,
                            friction_speed=c.wheel_friction_speed)
    return Spacecraft(
        mass=c.mass,
        inertia_body=np.array(c.inertia_kg_m2, dtype=float),
        com_offset_body=np.array(c.com_offset, dtype=float),
        drag_coefficient=c.drag_coefficient,
        specular_reflectivity=np.full(6, c.specular_reflectivity),
        diffuse_reflectivity=np.full(6, c.diffuse_reflectivity),
        residual_dipole_body=np.array(c.residual_dipole, dtype=float),
        wheels=wheels,
        magnetorquers=Magnetorquers(m_max=c.magnetorquer_dipole_max),
    )


def initial_orbit(s: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """Initial ``(r_eci, v_eci)`` from the scenario's TLE (SGP4 at the epoch) or elements; with
    ``orbit.ltan`` the node is the one of that local time at the epoch (:func:`raan_from_ltan`)."""
    o = s.orbit
    if o.tle is not None:
        _, r, v = tle_to_state(o.tle[0], o.tle[1], epoch=s.epoch)
        return np.asarray(r, float), np.asarray(v, float)
    a = (MU_EARTH * (o.period / (2.0 * np.pi)) ** 2) ** (1.0 / 3.0)
    raan = o.raan if o.ltan is None else float(raan_from_ltan(o.ltan / 3600.0, s.epoch))
    r, v = elements_to_state(a, o.eccentricity, o.inclination, raan, o.arg_perigee, o.true_anomaly)
    return np.asarray(r, float), np.asarray(v, float)


def _fixed_slots(s: Scenario, st: StarTracker, boresight: np.ndarray, ground_orbit) -> tuple[np.ndarray, ...]:
    """``schedule: fixed``: one slot per target at its start, the desired attitude by the scenario's
    roll law (``flight_software.desired_attitude``) planned at the slot's start for the slot's span.
    ``ground_orbit(t)`` gives the ``(r, v)`` the ground plans with at time ``t`` (the element set's)."""
    n = len(s.targets)
    target_eci = np.zeros((n, 3))
    target_start = np.array([0.0 if tg.start is None else tg.start for tg in s.targets])
    q_desired = np.zeros((n, 4))
    for k, tg in enumerate(s.targets):
        target_eci[k] = tg.direction_eci
        end = target_start[k + 1] if k + 1 < n else s.duration
        r, v = ground_orbit(target_start[k])
        q_desired[k] = roll_law_quaternion(
            s.flight_software.desired_attitude, target_eci[k], sun_position_eci(s.epoch, target_start[k]), r, v,
            end - target_start[k], boresight, st.boresight_body, st.params.exclusions,
            camera_sun_exclusion=float(s.camera_sun_exclusion), earth_limb_margin=float(s.earth_limb_margin))
    return target_eci, target_start, q_desired


def planner_options(s: Scenario) -> PlannerOptions:
    """The scenario's planner options (SI)."""
    c = s.planner_options
    return PlannerOptions(min_window=c.min_window, margin=c.margin, acquisition=c.acquisition, settle=c.settle,
                          blinded_track_delay=c.blinded_track_delay,
                          sample_step=c.sample_step, orbits_from=c.orbits_from)


def planned_schedule(s: Scenario, st: StarTracker, boresight: np.ndarray, element_set, period: float) -> Plan:
    """``schedule: planned``: the planner's slots (:func:`gnbverify.planning.scheduler.plan_schedule`)
    on the ground's element set, for the scenario's candidates, roll law, camera and star tracker."""
    options = planner_options(s)
    geometry = Geometry.from_element_set(element_set, s.epoch, s.duration, options.sample_step)
    pointing = Pointing(s.flight_software.desired_attitude, boresight, float(s.camera_sun_exclusion),
                        float(s.earth_limb_margin), float(s.flight_software.max_slew_rate), s.models.eclipse)
    return plan_schedule([tg.name for tg in s.targets], np.array([tg.direction_eci for tg in s.targets]), geometry,
                         st, pointing, options, period=period, duration=s.duration)


def _sensors(s: Scenario, sc: Spacecraft, seed: int, n_ticks: int) -> tuple[SunSensorArray, Magnetometer, StarTracker,
                                                                             SensorNoise]:
    """The three sensors of the case and their noise draws (``SeedSequence(seed)`` children 0-2)."""
    ss_sun, ss_mag, ss_st = np.random.SeedSequence(seed).spawn(3)
    c = s.sensors
    sun = SunSensorArray(
        SunSensorParams(fov_min=c.sun_sensors.fov_min, fov_max=c.sun_sensors.fov_max,
                        accuracy_rms=c.sun_sensors.accuracy_rms, resolution=c.sun_sensors.resolution,
                        bias_sigma=c.sun_sensors.bias_sigma, scale_factor_sigma=c.sun_sensors.scale_factor_sigma),
        seed=np.random.default_rng(ss_sun),
    )
    m = c.magnetometer
    mag = Magnetometer(
        MagnetometerParams(noise_sigma=m.noise_sigma_nT * 1e-9, bias_sigma=m.bias_sigma_nT * 1e-9,
                           scale_factor_sigma=m.scale_factor_sigma, misalignment_sigma=m.misalignment_sigma),
        spacecraft=sc, seed=np.random.default_rng(ss_mag),
    )
    t = c.star_tracker
    if t.max_tracked > MAX_TRACKED:
        raise ValueError(f"sensors.star_tracker.max_tracked: at most {MAX_TRACKED}")
    st = StarTracker(
        StarTrackerParams(fov=t.fov, boresight_body=np.array(t.boresight, float), vmag_limit=t.vmag_limit,
                          max_tracked=t.max_tracked, min_stars=t.min_stars, star_sigma=t.star_sigma,
                          misalignment_sigma=t.misalignment_sigma, sun_exclusion=t.sun_exclusion,
                          earth_exclusion=t.earth_exclusion, atmosphere_height=t.atmosphere_height,
                          dark_earth_exclusion=t.dark_earth_exclusion, dark_limb_height=t.dark_limb_height,
                          moon_exclusion=t.moon_exclusion,
                          startup_time=t.startup_time, max_rate=t.max_rate, catalog=t.catalog),
        seed=np.random.default_rng(ss_st),
    )
    noise = SensorNoise(sun.draw_noise(n_ticks), mag.draw_noise(n_ticks), st.draw_noise(n_ticks))
    return sun, mag, st, noise


def _flight_software(s: Scenario, sc: Spacecraft, st: StarTracker, truth_model: TruthModel, r0: np.ndarray,
                     v0: np.ndarray, period: float) -> tuple[FswParams, Onboard, tuple[str, ...], Plan | None]:
    """The flight software's parameters and onboard models, the target of each slot, and the
    planner's schedule (``schedule: planned``; else None)."""
    f = s.flight_software
    steps = s.steps
    inertia = np.ascontiguousarray(sc.inertia_body if f.inertia_kg_m2 is None else np.array(f.inertia_kg_m2, float))
    j_mean = float(np.mean(np.linalg.eigvalsh(inertia)))
    k_w, k_a = gains_for(f.natural_frequency, f.damping, j_mean)
    k_w_coarse, k_a_coarse = gains_for(f.coarse_natural_frequency, f.damping, j_mean)
    dip_eci = frames.rot3(-timebase.gmst(s.epoch)) @ earth_dipole_ecef(s.epoch)
    xi_m = geomagnetic_inclination(np.cross(r0, v0), dip_eci)
    b0 = float(np.linalg.norm(magnetic_field_eci(r0, s.epoch)))
    if f.rate_filter == "second_order":
        b, a = second_order_coefficients(f.rate_filter_cutoff_hz, f.rate_filter_damping, steps.flight_software)
    else:
        b, a = first_order_coefficients(f.rate_filter_cutoff_hz, steps.flight_software)
    boresight = np.array(f.boresight, float) / np.linalg.norm(f.boresight)
    element_set = ground_element_set(s, sc, r0, v0)

    def ground_orbit(t: float) -> tuple[np.ndarray, np.ndarray]:
        r, v = sgp4_states_eci(element_set, s.epoch, np.array([t]))
        return r[0], v[0]

    if s.schedule == "planned":
        plan = planned_schedule(s, st, boresight, element_set, period)
        target_eci = np.array([s.targets[slot.target].direction_eci for slot in plan.slots])
        target_start = np.array([slot.switch for slot in plan.slots])
        q_desired = np.array([slot.q_desired for slot in plan.slots])
        names = tuple(slot.name for slot in plan.slots)
    else:
        plan = None
        target_eci, target_start, q_desired = _fixed_slots(s, st, boresight, ground_orbit)
        names = tuple(tg.name for tg in s.targets)
    c = s.sensors
    params = FswParams(
        dt=float(steps.flight_software),
        detumble_switch_rate=f.detumble_switch_rate,
        detumble_exit_rate=f.detumble_exit_rate,
        detumble_exit_hold=f.detumble_exit_hold,
        detumble_exit_momentum=f.detumble_exit_momentum,
        safe_hold_rate=f.safe_hold_rate,
        safe_hold_persistence=f.safe_hold_persistence,
        max_slew_rate=f.max_slew_rate,
        track_enter_angle=f.track_enter_angle,
        track_enter_hold=f.track_enter_hold,
        track_exit_angle=f.track_exit_angle,
        k_omega=k_w,
        k_a=k_a,
        k_omega_coarse=k_w_coarse,
        k_a_coarse=k_a_coarse,
        k_det=bdot_gain(period, xi_m, float(np.linalg.eigvalsh(inertia)[0])),
        dipole_max=float(sc.magnetorquers.m_max),
        wheel_torque_max=float(sc.wheels.torque_max),
        desaturation=int(Desaturation[f.desaturation.upper()]),
        desaturation_gain=f.desaturation_gain,
        estimator=int(Estimator[f.estimator.upper()]),
        mekf_torque_psd=f.mekf_torque_psd,
        dipole_on_fraction=1.0 - f.magnetometer_duty,
        detumble_blind=int(DetumbleBlind[f.detumble_blind.upper()]),
        damp_without_estimate=bool(f.damp_without_estimate),
        blind_rate=int(BlindRate[f.blind_rate.upper()]),
        star_sigma=c.star_tracker.star_sigma,
        sun_sigma=c.sun_sensors.accuracy_rms / np.sqrt(2.0),
        mag_sigma=float(np.hypot(c.magnetometer.noise_sigma_nT, c.magnetometer.bias_sigma_nT) * 1e-9 / b0),
        triad_min_separation=TRIAD_MIN_SEPARATION_RAD,
        rate_filter=f.rate_filter != "none",
        filter_b=np.ascontiguousarray(b, float),
        filter_a=np.ascontiguousarray(a, float),
        boresight_body=boresight,
        target_eci=target_eci,
        target_start=target_start,
        q_desired=q_desired,
        aberration_correction=bool(f.aberration_correction),
    )
    axes = np.ascontiguousarray(sc.wheels.axes_body, dtype=float)
    knowledge = OrbitKnowledge[f.orbit_knowledge.upper()]
    onboard = Onboard(
        ephemeris=truth_model.eph,
        field=igrf_model(s.epoch, (0.0, truth_model.duration), 1 if f.field_model == "dipole" else f.field_degree),
        orbit_knowledge=int(knowledge),
        orbit=(onboard_orbit(s, element_set, truth_model.duration) if knowledge == OrbitKnowledge.TLE
               else EMPTY_VECTOR_TABLE),
        position_error_rsw=np.array(f.position_error_rsw, dtype=float),
        star_eci=st.index.star_eci,
        inertia=inertia,
        inertia_inv=np.linalg.inv(inertia),
        wheel_axes=axes,
        wheel_axes_pinv=np.ascontiguousarray(np.linalg.pinv(axes)),
        wheel_inertia=float(sc.wheels.inertia),
    )
    return params, onboard, names, plan


ORBIT_TABLE_STEP = 60.0
"""Spacing [s] of the onboard SGP4 positions the flight software interpolates (cubic spline:
error < 1 mm, far below the element set's own ~km)."""

RHO0_SGP4 = 2.461e-5
"""SGP4's reference density [kg/m^2/earth radius] in ``B* = rho0 C_d A / (2 m)`` (Vallado 2013 eq. 9-44)."""


def ground_element_set(s: Scenario, sc: Spacecraft, r0: np.ndarray, v0: np.ndarray):
    """The SGP4 element set fitted to the initial state: what the ground knows of the orbit (it
    plans with it and uploads it). B* from the spacecraft's ballistic coefficient with its mean
    projected area (a quarter of the cube's surface, Cauchy's theorem)."""
    area = 0.25 * float(np.sum(sc.face_areas))
    bstar = RHO0_SGP4 * sc.drag_coefficient * area / (2.0 * sc.mass)
    return fit_tle(r0, v0, s.epoch, bstar)


def onboard_orbit(s: Scenario, sat, span: float) -> VectorTable:
    """The flight software's position over the run: the uploaded element set
    (:func:`ground_element_set`) propagated by SGP4, plus the scenario's constant
    ``flight_software.position_error_rsw`` (radial, along-track, cross-track) [m]; the velocity is
    the table's derivative. SGP4 against the truth model drifts apart by ~0.3 km in an hour and
    ~4 km in a day on the paper's orbit (SGP4's drag and zonal terms differ from the truth's): the
    onboard orbit knowledge of a day-old TLE.
    """
    t = np.arange(-2.0, np.ceil(span / ORBIT_TABLE_STEP) + 3.0) * ORBIT_TABLE_STEP
    r, v = sgp4_states_eci(sat, s.epoch, t)
    err = np.asarray(s.flight_software.position_error_rsw, dtype=float)
    if np.any(err != 0.0):
        rad = r / np.linalg.norm(r, axis=1, keepdims=True)
        cross = np.cross(r, v)
        cross /= np.linalg.norm(cross, axis=1, keepdims=True)
        along = np.cross(cross, rad)
        r = r + err[0] * rad + err[1] * along + err[2] * cross
    return vector_table(t, r)


def build_case(s: Scenario, seed: int = 0) -> CaseModel:
    """Build every compiled input of one case of scenario ``s`` with per-case ``seed``.

    The truth flies the spacecraft with the case's actuator errors (``SeedSequence(seed)`` child 3,
    :func:`with_actuator_errors`); the flight software commands the nominal one."""
    nominal = build_spacecraft(s)
    errors = ActuatorErrorParams.from_config(s.spacecraft)
    sc = with_actuator_errors(nominal, errors, np.random.default_rng(np.random.SeedSequence(seed).spawn(4)[3]))
    steps = s.steps
    dt_mode = np.array([steps.truth_step(mode.name.lower()) for mode in Mode], dtype=float)
    n_sub = np.array([int(round(steps.flight_software / h)) for h in dt_mode], dtype=np.int64)
    log_every = int(round(steps.log / steps.flight_software))
    n_ticks = int(np.ceil(s.duration / steps.flight_software - 1e-9))
    m = s.models
    switches = {f.name: getattr(m, f.name) for f in fields(TruthOptions) if f.name != "eclipse"}
    options = TruthOptions(**switches, eclipse=EclipseModel[m.eclipse.upper()])
    truth_model = TruthModel(s.epoch, n_ticks * steps.flight_software + 120.0, sc, options)
    truth = Truth(truth_model.flags, truth_model.params, truth_model.eph, truth_model.atm, dt_mode, n_sub,
                  float(steps.flight_software), float(sc.wheels.inertia))
    r0, v0 = initial_orbit(s)
    ini = s.initial
    state0 = truth_model.initial_state(r0, v0, np.array(ini.quaternion), np.array(ini.rate),
                                       np.array(ini.wheel_momentum))
    sun, mag, st, noise = _sensors(s, sc, seed, n_ticks)
    el = state_to_elements(r0, v0)
    period = float(2.0 * np.pi * np.sqrt(el.a**3 / MU_EARTH))
    fsw, onboard, slot_names, plan = _flight_software(s, nominal, st, truth_model, r0, v0, period)
    mission = Mission(fsw.boresight_body, fsw.target_eci, fsw.target_start, fsw.q_desired,
                      float(s.camera_sun_exclusion), float(s.earth_limb_margin))
    mode = Mode[s.flight_software.initial_mode.upper()]
    target = scheduled_target_nb(0.0, fsw.target_start) if mode == Mode.ACQUIRE else -1
    return CaseModel(
        scenario=s, seed=seed, spacecraft=sc, actuator_errors=errors, truth_model=truth_model, truth=truth, state0=state0, sun_sensors=sun,
        magnetometer=mag, star_tracker=st, sensors=SensorModels(sun.config, mag.config, st.config), noise=noise,
        fsw=fsw, onboard=onboard, mission=mission, n_ticks=n_ticks, log_every=log_every, orbit_period=period,
        initial_mode=mode, initial_target=int(target), slot_names=slot_names, plan=plan,
    )


def _same_names(prefix: str, record: tuple, section: type) -> dict[str, object]:
    """``{prefix.name: record.name}`` for every numeric field the record and the scenario section share."""
    return {f"{prefix}.{n}": getattr(record, n) for n in record._fields
            if n in section.model_fields and isinstance(getattr(record, n), (int, float)) and not isinstance(
                getattr(record, n), bool)}


def built_parameters(case: CaseModel) -> dict[str, object]:
    """The scenario's numeric parameters read back from what was built (SI, scenario paths).

    Fields a built record shares with its scenario section are read by name; the others are
    derived from the kernel's values by the inverse of how they were built (named below).
    """
    p = case.truth.params
    el = state_to_elements(case.state0[I_R : I_R + 3], case.state0[I_V : I_V + 3])
    fsw = case.fsw
    sun_cfg = case.sensors.sun
    sun_params = case.sun_sensors.params
    mag = case.sensors.magnetometer
    st = case.sensors.star_tracker
    nw = int(p["n_wheels"])
    axes = p["wheel_axes"][:, :nw]
    face0_centre = 0.5 * case.spacecraft.edge * np.array([1.0, 0.0, 0.0])
    j_mean = float(np.mean(np.linalg.eigvalsh(case.onboard.inertia)))
    omega_n = float(np.sqrt(2.0 * fsw.k_a / j_mean))
    out: dict[str, object] = {
        "duration": case.n_ticks * fsw.dt,
        "spacecraft.mass": float(p["mass"]),
        "spacecraft.inertia_kg_m2": tuple(map(tuple, p["inertia"] + case.truth.wheel_inertia * axes @ axes.T)),
        "spacecraft.com_offset": tuple(face0_centre - p["facets"]["cp"][0]),
        "spacecraft.drag_coefficient": float(p["facets"]["cd"]),
        "spacecraft.specular_reflectivity": float(p["facets"]["c_spec"][0]),
        "spacecraft.diffuse_reflectivity": float(p["facets"]["c_diff"][0]),
        "spacecraft.residual_dipole": tuple(p["residual_dipole"]),
        # the design's wheel axes, as the flight software maps its torques onto them (the truth's are
        # these tilted by the case's misalignment draw)
        "spacecraft.wheel_axes": tuple(map(tuple, case.onboard.wheel_axes.T)),
        "spacecraft.wheel_inertia": case.truth.wheel_inertia,
        "spacecraft.wheel_momentum_max": float(p["wheel_h_max"]),
        "spacecraft.wheel_torque_max": float(p["wheel_torque_max"]),
        "spacecraft.magnetorquer_dipole_max": float(p["dipole_max"]),
        "spacecraft.wheel_coulomb_friction": float(p["wheel_coulomb"]),
        "spacecraft.wheel_viscous_friction": float(p["wheel_viscous"]),
        "spacecraft.wheel_friction_speed": float(p["wheel_friction_speed"]),
        "orbit.period": case.orbit_period,
        "orbit.eccentricity": float(el.e),
        "orbit.inclination": float(el.i),
        "orbit.raan": float(el.raan),
        "orbit.arg_perigee": float(el.argp),
        "orbit.true_anomaly": float(el.nu),
        "orbit.ltan": float(ltan_hours(el.raan, case.truth_model.epoch)) * 3600.0,
        "epoch": epoch_seconds(case.truth_model.epoch),
        "initial.quaternion": tuple(case.state0[I_Q : I_Q + 4]),
        "initial.rate": tuple(case.state0[I_W : I_W + 3]),
        "initial.wheel_momentum": tuple(case.state0[I_H:]),
        "models.density_scale": float(p["density_scale"]),
        # the step of the modes without their own (steps.truth_by_mode)
        "steps.truth": next((float(case.truth.dt[m]) for m in Mode if m.name.lower() not in
                             case.scenario.steps.truth_by_mode), case.scenario.steps.truth),
        **{f"steps.truth_by_mode.{mode}": float(case.truth.dt[Mode[mode.upper()]])
           for mode in case.scenario.steps.truth_by_mode},
        "steps.flight_software": fsw.dt,
        "steps.log": fsw.dt * case.log_every,
        # Sun sensors: the kernel's tangents, pixel pitch and noise, inverted (SunSensorParams)
        "sensors.sun_sensors.fov_min": 2.0 * float(np.arctan(sun_cfg.tan_half_min)),
        "sensors.sun_sensors.fov_max": 2.0 * float(np.arctan(sun_cfg.tan_half_max)),
        "sensors.sun_sensors.resolution": float(np.arctan(sun_cfg.pixel_pitch)),
        "sensors.sun_sensors.accuracy_rms": float(np.sqrt(2.0 * sun_cfg.noise_sigma**2 + 2.0 * sun_params.bias_sigma**2
                                                          + np.arctan(sun_cfg.pixel_pitch) ** 2 / 6.0)),
        "sensors.sun_sensors.bias_sigma": sun_params.bias_sigma,
        "sensors.sun_sensors.scale_factor_sigma": sun_params.scale_factor_sigma,
        "sensors.magnetometer.noise_sigma_nT": mag.noise_sigma * 1e9,
        "sensors.magnetometer.bias_sigma_nT": case.magnetometer.params.bias_sigma * 1e9,
        "sensors.magnetometer.scale_factor_sigma": case.magnetometer.params.scale_factor_sigma,
        "sensors.magnetometer.misalignment_sigma": case.magnetometer.params.misalignment_sigma,
        "sensors.star_tracker.boresight": tuple(st.boresight_body),
        "sensors.star_tracker.misalignment_sigma": case.star_tracker.params.misalignment_sigma,
        "sensors.star_tracker.vmag_limit": case.star_tracker.params.vmag_limit,
        "sensors.star_tracker.max_tracked": int(case.noise.star_tracker.shape[1]),
        # flight software: gains inverted (control.tracking.gains_for)
        "flight_software.boresight": tuple(fsw.boresight_body),
        "flight_software.natural_frequency": omega_n,
        "flight_software.coarse_natural_frequency": float(np.sqrt(2.0 * fsw.k_a_coarse / j_mean)),
        "flight_software.damping": float(fsw.k_omega / (2.0 * omega_n * j_mean)),
        "flight_software.magnetometer_duty": 1.0 - fsw.dipole_on_fraction,
        "flight_software.position_error_rsw": tuple(case.onboard.position_error_rsw),
        "flight_software.inertia_kg_m2": tuple(map(tuple, case.onboard.inertia)),
        "camera_sun_exclusion": case.mission.camera_sun_exclusion,
        "earth_limb_margin": case.mission.earth_limb_margin,
    }
    out.update({f"spacecraft.{f.name}": getattr(case.actuator_errors, f.name) for f in fields(ActuatorErrorParams)})
    out.update(_same_names("sensors.star_tracker", st, StarTrackerCfg))
    out.update(_same_names("flight_software", fsw, FlightSoftwareCfg))
    out.update(_filter_read_back(case))
    if case.plan is None:  # one slot per target
        for k in range(fsw.target_start.shape[0]):
            out[f"targets.{k}.start"] = float(fsw.target_start[k])
    else:  # the options the planner ran with, and its slots (no scenario path: the plan's output)
        o = case.plan.options
        out.update({f"planner.{name}": float(getattr(o, name)) for name in
                    ("min_window", "margin", "acquisition", "settle", "blinded_track_delay", "sample_step",
                     "orbits_from")})
        for k in range(fsw.target_start.shape[0]):
            out[f"slots.{k}.start"] = float(fsw.target_start[k])
    return out


def _filter_read_back(case: CaseModel) -> dict[str, float]:
    """Cut-off [Hz] (and F2 damping) of the discrete rate filter actually built (:func:`filter_read_back`)."""
    kind = case.scenario.flight_software.rate_filter
    if kind == "none":
        return {}
    return dict(filter_read_back(kind, tuple(case.fsw.filter_b.tolist()), tuple(case.fsw.filter_a.tolist()),
                                 float(case.fsw.dt)))


@lru_cache(maxsize=64)
def filter_read_back(kind: str, b: tuple[float, ...], a: tuple[float, ...], dt: float) -> tuple[tuple[str, float], ...]:
    """Cut-off [Hz] (and F2 damping) of the discrete filter ``b / a`` at step ``dt``, from its
    frequency response: F1's gain is 1/sqrt(2) at the cut-off; F2 (prewarped at its natural
    frequency) has a phase of -90 deg there and a gain of 1/(2 damping). Kept per filter: the
    cases of a sweep mostly share theirs."""
    b, a = np.array(b, float), np.array(a, float)

    def response(f_hz: float) -> complex:
        return complex(freqz(b, a, worN=[2.0 * np.pi * f_hz * dt])[1][0])

    nyquist = 0.5 / dt
    if kind == "first_order":
        f_c = brentq(lambda f: abs(response(f)) - np.sqrt(0.5), 1e-9 * nyquist, 0.999999 * nyquist)
        return (("flight_software.rate_filter_cutoff_hz", f_c),)
    f_n = brentq(lambda f: response(f).real, 1e-9 * nyquist, 0.999999 * nyquist)
    return (("flight_software.rate_filter_cutoff_hz", f_n),
            ("flight_software.rate_filter_damping", 0.5 / abs(response(f_n))))
