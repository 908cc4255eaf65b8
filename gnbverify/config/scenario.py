"""Scenario configuration: the YAML schema of one simulated mission phase (SI after loading).

A scenario names the spacecraft (GNB defaults with overrides), the orbit (elements or a
TLE), the epoch, the initial state, the truth models switched on, the sensors, the flight
software, the targets and their schedule, the duration and the steps. Every quantity in
YAML carries its unit (``"60 deg/s"``); after validation every number is SI.
"""

from __future__ import annotations

import datetime as dt
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator
from pydantic_core import InitErrorDetails, PydanticCustomError

from ..constants import MU_EARTH, R_EARTH
from ..sensors.catalog import TARGETS, radec_to_unit
from ..sensors.exclusions import DARK_EARTH_EXCLUSION_DEG
from .errors import ConfigError, ErrorCollector, LineIndex, line_of, load_yaml, validate
from .sweep import SweepCfg
from .units import Angle, AngularMomentum, AngularRate, Dipole, Duration, Length, Mass, RotationalDamping, Torque


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True, allow_inf_nan=False)


HILL_RADIUS = 1.5e9
"""Radius [m] of the Earth's Hill sphere, ``r_H = 1 AU (M_earth / 3 M_sun)^(1/3)``: beyond it the
Sun's tide exceeds the Earth's pull and no orbit about the Earth exists (the patched-conic sphere
of influence, 925,000 km, is smaller still)."""

MAX_DURATION = 10 * 365.25 * 86400.0
"""Longest scenario [s], ten years: the mission's two-year life with margin; the Sun/Moon almanac
series are checked over 2020-2040 only (README, Models)."""

RK4_STABILITY = 2.78
"""Real stability limit of classical RK4, ``|lambda| dt < 2.785`` (Hairer & Wanner, Solving ODEs II,
sec. IV.2): the bound on the friction torque's slope times the truth step over the rotor inertia."""

TRIANGLE_TOL = 1e-9
"""Relative slack in the inertia triangle inequality (a flat plate has ``J3 = J1 + J2`` exactly)."""


class SpacecraftCfg(_Model):
    """Overrides of the GNB defaults (:class:`gnbverify.spacecraft.Spacecraft`)."""

    mass: Mass = "7 kg"
    inertia_kg_m2: tuple[tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]] = (
        (0.0465, -0.0007, 0.0004),
        (-0.0007, 0.0486, -0.0021),
        (0.0004, -0.0021, 0.0482),
    )
    com_offset: tuple[Length, Length, Length] = ("2 mm", "-1 mm", "3 mm")
    drag_coefficient: float = 2.6
    specular_reflectivity: float = 0.05
    diffuse_reflectivity: float = 0.10
    residual_dipole: tuple[Dipole, Dipole, Dipole] = ("2e-3 A m^2", "-1e-3 A m^2", "3e-3 A m^2")
    wheel_axes: tuple[tuple[float, float, float], ...] = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    """Spin axis of each reaction wheel in body axes (the paper's three orthogonal wheels; give
    four rows for a pyramid)."""
    wheel_inertia: float = 5.12e-5
    wheel_momentum_max: AngularMomentum = "30 mNms"
    wheel_torque_max: Torque = "2 mNm"
    magnetorquer_dipole_max: Dipole = "0.12 A m^2"
    # --- truth-side actuator errors, drawn per case from the case seed (the flight software
    # commands with the nominal axes and gains); defaults: README "Dispersions"
    wheel_torque_scale_sigma: float = Field(0.01, ge=0.0, lt=0.5)
    """Relative 1-sigma error of each wheel's delivered torque (motor torque constant, drive
    current sense): 1 %, an assumption (typical 0.5-5 %); per wheel, per case."""
    wheel_misalignment_sigma: Angle = "0.2 deg"
    """1-sigma tilt of each wheel's spin axis about each of the two axes normal to it (mounting
    tolerance of a tray-mounted wheel): 0.2 deg, an assumption (typical 0.1-0.5 deg)."""
    magnetorquer_scale_sigma: float = Field(0.05, ge=0.0, lt=0.5)
    """Relative 1-sigma error of each torquer's dipole per commanded dipole (coil resistance with
    temperature under voltage drive, area and turns): 5 %, an assumption (typical 2-10 %)."""
    magnetorquer_misalignment_sigma: Angle = "1 deg"
    """1-sigma misalignment of the torquer triad, per off-diagonal element of its 3 x 3 matrix
    (panel-mounted coils): 1 deg, an assumption (typical 0.5-2 deg)."""
    wheel_coulomb_friction: Torque = "0.002 mNm"
    """Coulomb friction left on each rotor [N m], against its rate relative to the body: 2 uNm, an
    assumption: a bearing friction of ~20 uNm (1 % of the 2 mNm maximum torque; no figure of the
    Sinclair/SFL 30 mNms wheel was found) of which the wheel's own speed loop compensates ~90 %.
    The flight software does not model it. Uncompensated, 20 uNm makes the paper's PD law miss
    1 deg (README "Dispersions": the imaging verdict flips between 2 and 20 uNm)."""
    wheel_viscous_friction: RotationalDamping = "2e-9 N m s/rad"
    """Viscous friction left on each wheel [N m s/rad]: 2e-9, 1.2 uNm at the 5,600 rpm of a full
    30 mNms wheel (the same 10 % residual of an assumed 2e-8; plausible 0-1e-7)."""
    wheel_friction_speed: AngularRate = "1 rad/s"
    """Regularisation of the Coulomb term: ``tanh(Omega / wheel_friction_speed)`` in place of
    ``sign(Omega)`` (1 rad/s = 9.5 rpm): smooth, so RK4 keeps its order through a zero crossing."""

    @field_validator("wheel_axes")
    @classmethod
    def _axes_span(cls, v):
        a = np.array(v, dtype=float)
        scale = np.max(np.abs(a), axis=-1, keepdims=True) if a.ndim == 2 and len(a) >= 3 else np.zeros(1)
        if np.any(scale == 0):
            raise ValueError("wheel axes must be non-zero and span three dimensions")
        u = a / scale  # scaled first: no overflow or underflow in the norm
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        if np.linalg.matrix_rank(u) < 3:
            raise ValueError("wheel axes must be non-zero and span three dimensions")
        return tuple(tuple(float(x) for x in row) for row in u)

    @field_validator("inertia_kg_m2")
    @classmethod
    def _inertia_physical(cls, v):
        """Symmetric, positive definite, and principal moments obeying the triangle inequality.

        ``J_i = integral (r^2 - x_i^2) dm``, so ``J_1 + J_2 - J_3 = 2 integral x_3^2 dm >= 0``
        for every ordering (M&C sec. 3.3): no mass distribution has a principal moment larger
        than the sum of the other two.
        """
        j = np.array(v)
        if not np.allclose(j, j.T, rtol=1e-9, atol=1e-12 * np.max(np.abs(j))):
            raise ValueError("inertia must be symmetric (J_ij = J_ji)")
        moments = np.linalg.eigvalsh(0.5 * (j + j.T))
        shown = ", ".join(f"{m:.6g}" for m in moments)
        if np.any(moments <= 0):
            raise ValueError(f"inertia must be positive definite; its principal moments are {shown} kg m^2")
        if moments[2] > (moments[0] + moments[1]) * (1.0 + TRIANGLE_TOL):
            raise ValueError(f"principal moments {shown} kg m^2 violate the triangle inequality: the largest "
                             "exceeds the sum of the other two, which no mass distribution allows")
        return v

    @field_validator("mass", "wheel_inertia", "wheel_momentum_max", "wheel_torque_max", "wheel_friction_speed")
    @classmethod
    def _positive(cls, v: float, info) -> float:
        if not v > 0:
            raise ValueError(f"{info.field_name} must be positive")
        return v

    @field_validator("drag_coefficient", "magnetorquer_dipole_max", "wheel_misalignment_sigma",
                     "magnetorquer_misalignment_sigma", "wheel_coulomb_friction", "wheel_viscous_friction")
    @classmethod
    def _non_negative(cls, v: float, info) -> float:
        if v < 0:
            raise ValueError(f"{info.field_name} must not be negative")
        return v

    @model_validator(mode="after")
    def _optical(self):
        s, d = self.specular_reflectivity, self.diffuse_reflectivity
        if s < 0 or d < 0 or s + d > 1:
            raise ValueError(f"specular ({s:g}) and diffuse ({d:g}) reflectivity must be non-negative and sum "
                             "to at most 1 (the rest is absorbed)")
        return self


class OrbitCfg(_Model):
    """Classical elements (period and eccentricity primary, as the paper's table) or a TLE."""

    period: Duration = "98.18 min"
    eccentricity: float = 0.0085944
    inclination: Angle = "97.73 deg"
    raan: Angle = "0 deg"
    arg_perigee: Angle = "0 deg"
    true_anomaly: Angle = "0 deg"
    ltan: Duration | None = None
    """Local (mean solar) time of the ascending node, e.g. ``2.35 h``; when given, the node is
    ``alpha_mean_sun(epoch) + (ltan - 12 h) 15 deg/h`` (:func:`gnbverify.orbit.geometry.raan_from_ltan`),
    so it follows the epoch's season, and ``raan`` must not be given."""
    tle: tuple[str, str] | None = None

    @field_validator("eccentricity")
    @classmethod
    def _ecc(cls, v: float) -> float:
        if not 0.0 <= v < 1.0:
            raise ValueError(f"eccentricity must be in [0, 1) for a closed orbit, got {v:g}")
        return v

    @field_validator("period")
    @classmethod
    def _period(cls, v: float) -> float:
        if not v > 0:
            raise ValueError("period must be positive")
        return v

    @field_validator("ltan")
    @classmethod
    def _ltan(cls, v: float | None) -> float | None:
        if v is not None and not 0.0 <= v < 86400.0:
            raise ValueError(f"ltan is a local time in [0 h, 24 h), got {v / 3600.0:g} h")
        return v

    @model_validator(mode="after")
    def _node_once(self):
        if self.ltan is not None and "raan" in self.model_fields_set:
            raise ValueError("give the node as orbit.raan or as orbit.ltan (local time of the ascending node), "
                             "not both")
        if self.ltan is not None and self.tle is not None:
            raise ValueError("orbit.ltan cannot be combined with a TLE (the element set fixes the node)")
        return self

    @field_validator("tle")
    @classmethod
    def _tle(cls, v):
        if v is None:
            return v
        from ..orbit.tle import parse_tle

        try:
            sat = parse_tle(*v)
        except (ValueError, IndexError) as exc:
            raise ValueError(f"unreadable TLE: {exc}") from None
        if not (sat.no_kozai > 0 and 0.0 <= sat.ecco < 1.0):
            raise ValueError(f"TLE elements are not a closed orbit (mean motion {sat.no_kozai:g} rad/min, "
                             f"eccentricity {sat.ecco:g})")
        return v

    @model_validator(mode="after")
    def _above_surface(self):
        """Perigee radius ``a (1 - e)`` at least the Earth's equatorial radius (WGS-84).

        ``a`` from the period (Curtis eq. 2.83) or from the TLE's mean motion (Kozai, WGS-84
        mu: within kilometres of SGP4's, enough to tell an orbit through the Earth).
        """
        if self.tle is None:
            period, e, source = self.period, self.eccentricity, "period"
        else:
            from ..orbit.tle import parse_tle

            sat = parse_tle(*self.tle)
            period, e, source = 2.0 * np.pi * 60.0 / sat.no_kozai, sat.ecco, "TLE"
        a = np.cbrt(MU_EARTH) * (period / (2.0 * np.pi)) ** (2.0 / 3.0)  # no overflow for absurd periods
        perigee, apogee = a * (1.0 - e), a * (1.0 + e)
        if perigee < R_EARTH:
            raise ValueError(f"perigee {perigee / 1e3:.1f} km from the Earth's centre (altitude "
                             f"{(perigee - R_EARTH) / 1e3:.1f} km, from the {source} and eccentricity) is below "
                             f"the surface (equatorial radius {R_EARTH / 1e3:.3f} km)")
        if apogee > HILL_RADIUS:
            raise ValueError(f"apogee {apogee / 1e3:.4g} km from the Earth's centre (from the {source} and "
                             f"eccentricity) is beyond the Earth's Hill sphere ({HILL_RADIUS / 1e3:,.0f} km), "
                             "where the Sun, not the Earth, holds the spacecraft")
        if self.tle is not None and sat.error != 0:
            from sgp4.api import SGP4_ERRORS

            raise ValueError(f"SGP4 cannot initialise the TLE: {SGP4_ERRORS.get(sat.error, sat.error)}")
        return self


class InitialCfg(_Model):
    """Initial attitude (scalar-last, ECI to body), body rate and wheel momenta."""

    quaternion: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    rate: tuple[AngularRate, AngularRate, AngularRate] = ("0 deg/s", "0 deg/s", "0 deg/s")
    wheel_momentum: tuple[AngularMomentum, ...] = ("0 mNms", "0 mNms", "0 mNms")
    """One momentum per wheel (as many as ``spacecraft.wheel_axes``)."""

    @field_validator("quaternion")
    @classmethod
    def _unit(cls, v):
        scale = max(abs(x) for x in v)  # components are finite (allow_inf_nan=False)
        if scale == 0.0:
            raise ValueError("quaternion must be non-zero")
        u = np.array(v) / scale
        return tuple(float(x) for x in u / np.linalg.norm(u))


class ModelsCfg(_Model):
    """Truth models switched on (:class:`gnbverify.dynamics.truth.TruthOptions`)."""

    j2: bool = True
    drag: bool = True
    srp: bool = True
    moon: bool = True
    gravity_gradient_torque: bool = True
    drag_torque: bool = True
    srp_torque: bool = True
    magnetic_torque: bool = True
    eclipse: Literal["cylindrical", "conical"] = "cylindrical"
    density_scale: float = Field(1.0, ge=0.0)
    magnetic_field: Literal["igrf", "dipole"] = "igrf"
    """The true geomagnetic field: the full IGRF-14 (``field_degree``), or its tilted dipole."""
    field_degree: int = Field(13, ge=1, le=13)
    """Degree of the true IGRF."""


FSW_MODES = ("detumble", "acquire", "track", "repoint", "safe_hold")
"""The flight-software modes by name (:class:`gnbverify.simulation.modes.Mode`, lower case)."""


class StepsCfg(_Model):
    """Truth integration step (per flight-software mode), flight-software period and logging period.

    The truth model takes ``truth_by_mode[mode]`` RK4 steps while the flight software is in that
    mode and ``truth`` in the other modes; the mode of a tick is the one the flight software
    leaves it in, so the step changes only at tick boundaries, where the commands change (they
    are held over the tick). The defaults are the convergence study's (README, "Numerical
    convergence"; ``benchmarks/convergence.py``): 0.5 s, and 0.1 s while detumbling.
    """

    truth: Duration = "0.5 s"
    truth_by_mode: dict[Literal[FSW_MODES], Duration] = {"detumble": "0.1 s"}
    flight_software: Duration = "1 s"
    log: Duration = "10 s"

    def truth_step(self, mode: str) -> float:
        """The truth step [s] in flight-software mode ``mode`` (a name of :data:`FSW_MODES`)."""
        return self.truth_by_mode.get(mode, self.truth)

    @model_validator(mode="after")
    def _multiples(self):
        for name in ("truth", "flight_software", "log"):
            if not getattr(self, name) > 0:
                raise ValueError(f"steps.{name} must be positive, got {getattr(self, name):g} s")
        for mode, step in self.truth_by_mode.items():
            ratio = self.flight_software / step if step > 0 else 0.0
            if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
                raise ValueError(f"steps.flight_software must be a positive whole multiple of steps.truth_by_mode."
                                 f"{mode} (a positive step), got {step:g} s")
        for name in ("flight_software", "log"):
            ratio = getattr(self, name) / (self.truth if name == "flight_software" else self.flight_software)
            if getattr(self, name) <= 0 or abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
                base = "truth" if name == "flight_software" else "flight_software"
                raise ValueError(f"steps.{name} must be a positive whole multiple of steps.{base}")
        return self


class SunSensorsCfg(_Model):
    accuracy_rms: Angle = "1.25 deg"
    resolution: Angle = "0.422 deg"
    fov_min: Angle = "90.62 deg"
    fov_max: Angle = "107.92 deg"
    bias_sigma: Angle = "0.3 deg"
    """Per-axis 1-sigma misalignment of each sensor (its face), drawn per case (assumption)."""
    scale_factor_sigma: float = Field(0.01, ge=0.0, lt=0.5)
    """Relative 1-sigma error of each sensor's focal-plane scale (pinhole height over the detector,
    calibration residual), drawn per sensor and case: 1 %, an assumption (no effect at the
    boresight; 0.29 deg at 45 deg off-axis)."""


class MagnetometerCfg(_Model):
    noise_sigma_nT: float = Field(80.0, ge=0.0)
    bias_sigma_nT: float = Field(80.0, ge=0.0)
    scale_factor_sigma: float = Field(0.005, ge=0.0, lt=0.5)
    """Relative 1-sigma scale-factor error per axis (diagonal of the 3 x 3 calibration residual
    ``I + E``), drawn per case: 0.5 %, an assumption for a calibrated magnetometer."""
    misalignment_sigma: Angle = "0.2 deg"
    """1-sigma off-diagonal element of ``E`` (axis misalignment and non-orthogonality), drawn per
    case: 0.2 deg, an assumption for a calibrated, boom-mounted sensor."""

    @field_validator("misalignment_sigma")
    @classmethod
    def _non_negative(cls, v: float) -> float:
        if v < 0:
            raise ValueError("misalignment_sigma must not be negative")
        return v


class StarTrackerCfg(_Model):
    fov: Angle = "30 deg"
    boresight: tuple[float, float, float] = (0.0, 0.0, 1.0)
    star_sigma: Angle = "70 arcsec"
    misalignment_sigma: Angle = "10 arcsec"
    vmag_limit: float = 5.5
    max_tracked: int = Field(10, ge=2)
    min_stars: int = Field(4, ge=2)
    sun_exclusion: Angle = "45 deg"
    earth_exclusion: Angle = "25 deg"
    """Smallest angle from the boresight to the sunlit Earth raised by ``atmosphere_height``."""
    atmosphere_height: Length = "100 km"
    dark_earth_exclusion: Angle = f"{DARK_EARTH_EXCLUSION_DEG:g} deg"
    """Smallest angle from the boresight to the dark Earth raised by ``dark_limb_height`` (default
    the half field of view; plausible 5-25 deg, :mod:`gnbverify.sensors.star_tracker`)."""
    dark_limb_height: Length = "0 km"
    moon_exclusion: Angle = "20 deg"
    startup_time: Duration = "60 min"
    max_rate: AngularRate = "1 deg/s"
    catalog: Literal["bsc5", "paper8"] = "bsc5"


class SensorsCfg(_Model):
    sun_sensors: SunSensorsCfg = SunSensorsCfg()
    magnetometer: MagnetometerCfg = MagnetometerCfg()
    star_tracker: StarTrackerCfg = StarTrackerCfg()


class FlightSoftwareCfg(_Model):
    """Flight-software modes, laws and tuning (the paper's design plus documented choices)."""

    initial_mode: Literal["detumble", "acquire"] = "detumble"
    boresight: tuple[float, float, float] = (1.0, 0.0, 0.0)
    """Camera boresight in body axes (+x: the paper's desired-quaternion construction)."""
    desired_attitude: Literal["paper", "sun_avoiding", "sun_earth_avoiding"] = "sun_earth_avoiding"
    """Roll about the boresight (the paper gives no roll law): ``paper`` (eq. desiredquaternion, the
    minimal rotation from ECI x, blind to the star tracker), ``sun_avoiding`` (star tracker turned
    as far from the Sun as the roll allows) or ``sun_earth_avoiding`` (the roll that keeps the
    tracker clear of the Sun, the sunlit and the dark Earth over most of the coming orbit, planned
    on the ground from the element set: :func:`gnbverify.control.pointing.sun_earth_avoiding_quaternion`)."""
    estimator: Literal["paper", "mekf"] = "paper"
    rate_filter: Literal["first_order", "second_order", "none"] = "first_order"
    rate_filter_cutoff_hz: float = Field(0.1, gt=0.0)
    rate_filter_damping: float = Field(0.7071, gt=0.0)
    detumble_switch_rate: AngularRate = "1 deg/s"
    detumble_exit_rate: AngularRate = "0.2 deg/s"
    detumble_exit_hold: Duration = "60 s"
    detumble_exit_momentum: AngularMomentum = "24 mNms"
    """Leave detumbling only when the total body momentum ``|J omega + h|`` is below this: 80 % of
    one wheel's 30 mNms, so the wheels can absorb it with margin for the slew."""
    safe_hold_rate: AngularRate = "3 deg/s"
    safe_hold_persistence: Duration = "10 s"
    max_slew_rate: AngularRate = "0.8 deg/s"
    """Slew-rate limit of the attitude term (0: the paper's unlimited law); below the star
    tracker's 1 deg/s so it keeps tracking through a slew."""
    track_enter_angle: Angle = "0.5 deg"
    track_enter_hold: Duration = "10 s"
    track_exit_angle: Angle = "2 deg"
    """TRACK falls back to ACQUIRE when the *estimated* boresight error exceeds this."""
    natural_frequency: AngularRate = "0.1 rad/s"
    damping: float = Field(0.9, gt=0.0)
    coarse_natural_frequency: AngularRate = "0.02 rad/s"
    """Slew/track loop bandwidth while the attitude comes from TRIAD (star tracker unavailable)."""
    desaturation: Literal["paper", "cross_product", "off"] = "cross_product"
    desaturation_gain: float = Field(1e-3, ge=0.0)
    """Cross-product law gain k [1/s]."""
    mekf_torque_psd: float = Field(1e-12, ge=0.0)
    """MEKF process noise: unmodelled torque power spectral density [N^2 m^2 s]."""
    orbit_knowledge: Literal["truth", "tle"] = "tle"
    """Where the onboard position comes from: ``tle``, an SGP4 element set fitted to the orbit at the
    epoch and propagated on board (the paper's "TLEs"); ``truth``, an exact position fix."""
    position_error_rsw: tuple[Length, Length, Length] = ("0 m", "0 m", "0 m")
    """A constant error added to the onboard position, radial / along-track / cross-track."""
    field_model: Literal["dipole", "igrf"] = "dipole"
    """Onboard geomagnetic reference for TRIAD: ``dipole``, the tilted IGRF dipole of the paper (M&C
    eq. 11.5); ``igrf``, the IGRF to ``field_degree``."""
    field_degree: int = Field(13, ge=1, le=13)
    """Degree of the onboard IGRF (``field_model: igrf``)."""
    aberration_correction: bool = True
    """Aberrate the onboard catalogue's star directions for the spacecraft's velocity (the Earth's
    about the Sun plus the onboard orbit's) before matching them with the tracker's apparent ones;
    ``false`` leaves the ~20 arcsec annual and ~5 arcsec orbital aberration in the attitude."""
    sun_ephemeris: Literal["almanac"] = "almanac"
    """Onboard Sun ephemeris: ``almanac``, the Astronomical Almanac low-precision series (the truth's)."""
    magnetometer_duty: float = Field(0.1, ge=0.0, lt=1.0)
    """Fraction of each tick the magnetorquers are off while the magnetometer samples (0: always on,
    and then the magnetometer sees their field); the truth applies the dipole for the rest."""
    detumble_blind: Literal["bdot", "hold"] = "bdot"
    """Detumbling while the rate is not measured (eclipse, no star tracker): ``bdot`` on the
    magnetometer's field derivative (bang-bang while it turns at or above ``detumble_switch_rate``,
    proportional on its low-passed value below), or ``hold`` (torquers off)."""
    blind_rate: Literal["keep", "zero", "hold_wheels"] = "keep"
    """ACQUIRE/REPOINT/TRACK with no measurement (eclipse, tracker blinded) when the rate came from
    differenced TRIAD attitudes: ``keep`` steers on the carried rate (the paper's "last estimate
    propagated with the last rate"; it can pump the body to minus the rate's error), ``zero``
    resets the rate estimate and holds the propagated attitude, ``hold_wheels`` stops torquing.
    Over 16 pointing cases none is clearly better (imaging 49 / 46 / 46 % of the time)."""
    damp_without_estimate: bool = True
    """ACQUIRE/REPOINT with no attitude yet: wheels at zero torque, and B-dot damping (``false``: torquers off)."""
    inertia_kg_m2: tuple[tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]] | None = None
    """Onboard inertia (control law, rate propagation, MEKF); default: the spacecraft's."""


class TargetCfg(_Model):
    """A pointing target: a built-in star by name, or explicit J2000 coordinates. With ``schedule:
    fixed``, ``start`` is when the flight software switches to it (seconds after the epoch; the
    first target's defaults to 0 s, every later one must give it); with ``schedule: planned`` the
    targets are the planner's candidates and have no ``start``."""

    name: str
    ra: Angle | None = None
    dec: Angle | None = None
    start: Duration | None = None

    @model_validator(mode="after")
    def _known(self):
        if (self.ra is None) != (self.dec is None):
            raise ValueError("give both ra and dec, or neither")
        if self.ra is None and self.name not in TARGETS:
            raise ValueError(f"unknown target name {self.name!r}; built-in targets: {', '.join(TARGETS)}")
        return self

    @property
    def direction_eci(self) -> np.ndarray:
        if self.ra is None:
            return TARGETS[self.name].direction_eci
        return radec_to_unit(self.ra, self.dec)


MAX_PLANNER_SAMPLES = 2_000_000
"""Most observability samples a planned scenario may need (duration / ``planner.sample_step``):
a day at 0.05 s, or 230 days at the 10 s default."""


class PlannerCfg(_Model):
    """Options of the target planner (``schedule: planned``; :mod:`gnbverify.planning.scheduler`,
    where each default is derived)."""

    min_window: Duration = "15 min"
    """A target counts as served in an orbit when imaged this long in a window starting there
    (ADCS-OBS-002's 15 min)."""
    margin: Duration = "1 min"
    """Planned windows are ``min_window + margin`` long at least (log step, sample resolution)."""
    acquisition: Duration = "10 min"
    """The requirement's acquisition allowance after each switch (ADCS-PNT-001's 10 min)."""
    settle: Duration = "60 s"
    """Settling after a slew at the rate limit (measured in the closed loop: 39-41 s)."""
    blinded_track_delay: Duration = "10 min"
    """After a slew along which the star tracker is blinded the planned window begins at least this
    long after the rate-limit arrival, where ``acquisition`` is shorter. Default: the allowance (no
    longer lead); the measured 90th percentile of TRACK's delay (1,106 s) served fewer targets."""
    sample_step: Duration = "10 s"
    """Time step of the observability samples: window edges are known to one step."""
    orbits_from: Duration = "0 s"
    """Orbits are counted from this time, as the checks' ``start`` (ADCS-OBS-002: 30 min); no window
    starts before it."""

    @field_validator("min_window")
    @classmethod
    def _positive(cls, v: float) -> float:
        if not v > 0:
            raise ValueError(f"min_window must be positive, got {v:g} s")
        return v

    @field_validator("sample_step")
    @classmethod
    def _step(cls, v: float, info) -> float:
        window = info.data.get("min_window")
        if not 1.0 <= v or (window is not None and v > window):
            raise ValueError(f"sample_step must be at least 1 s and at most min_window"
                             f"{f' ({window:g} s)' if window is not None else ''}, got {v:g} s")
        return v

    @field_validator("margin", "acquisition", "settle", "blinded_track_delay", "orbits_from")
    @classmethod
    def _not_negative(cls, v: float, info) -> float:
        if v < 0:
            raise ValueError(f"{info.field_name} must not be negative, got {v:g} s")
        return v


class Scenario(_Model):
    """One mission phase to simulate (see the module docstring)."""

    id: str
    description: str = ""
    epoch: dt.datetime
    duration: Duration
    spacecraft: SpacecraftCfg = SpacecraftCfg()
    orbit: OrbitCfg = OrbitCfg()
    initial: InitialCfg = InitialCfg()
    models: ModelsCfg = ModelsCfg()
    steps: StepsCfg = StepsCfg()
    sensors: SensorsCfg = SensorsCfg()
    flight_software: FlightSoftwareCfg = FlightSoftwareCfg()
    targets: tuple[TargetCfg, ...] = ()
    schedule: Literal["fixed", "planned"] = "fixed"
    """``fixed``: the targets' slots start at their ``start`` times, in the listed order;
    ``planned``: the targets are candidates and the planner chooses the slots on the ground's orbit
    (:mod:`gnbverify.planning`), a target possibly in several slots."""
    planner: PlannerCfg | None = None
    """The planner's options (``schedule: planned`` only; defaults :class:`PlannerCfg`)."""
    camera_sun_exclusion: Angle = "30 deg"
    earth_limb_margin: Length = "100 km"
    """Height above the Earth's surface a target's line of sight must clear (atmosphere)."""
    sweep: SweepCfg | None = None
    """Grid and/or seeded Monte Carlo of this scenario (:mod:`gnbverify.config.sweep`)."""

    @field_validator("duration")
    @classmethod
    def _duration(cls, v: float) -> float:
        if v <= 0:
            raise ValueError("duration must be positive")
        if v > MAX_DURATION:
            raise ValueError(f"duration {v:.4g} s is longer than the {MAX_DURATION / 31_557_600:.0f}-year maximum "
                             "(gnbverify.config.scenario.MAX_DURATION)")
        return v

    @field_validator("epoch")
    @classmethod
    def _utc(cls, v: dt.datetime) -> dt.datetime:
        if v.tzinfo is not None:
            v = v.astimezone(dt.timezone.utc).replace(tzinfo=None)
        return v

    @model_validator(mode="after")
    def _consistent(self):
        c = self.spacecraft
        slope = c.wheel_coulomb_friction / c.wheel_friction_speed + c.wheel_viscous_friction
        step = max([self.steps.truth, *self.steps.truth_by_mode.values()])
        if step * slope / c.wheel_inertia >= RK4_STABILITY:
            raise ValueError(
                f"wheel friction too stiff for the truth step: the longest truth step x (wheel_coulomb_friction / "
                f"wheel_friction_speed + wheel_viscous_friction) / wheel_inertia = "
                f"{step * slope / c.wheel_inertia:.3g}, RK4 needs < {RK4_STABILITY} (raise "
                "spacecraft.wheel_friction_speed or shorten steps.truth / steps.truth_by_mode)")
        if len(self.initial.wheel_momentum) != len(self.spacecraft.wheel_axes):
            raise ValueError(
                f"initial.wheel_momentum has {len(self.initial.wheel_momentum)} entries for "
                f"{len(self.spacecraft.wheel_axes)} wheels (spacecraft.wheel_axes)"
            )
        _raise_at(self._schedule_errors())
        if self.sweep is not None:
            paths = list(self.sweep.grid)
            if self.sweep.monte_carlo is not None:
                paths += [d.path for d in self.sweep.monte_carlo.dispersions]
            for path in paths:
                _check_sweep_path(self, path)
        return self


    def _schedule_errors(self) -> list[tuple[tuple, str, object]]:
        """``(location, message, input)`` of every inconsistency of the targets and their schedule."""
        out: list[tuple[tuple, str, object]] = []
        if self.schedule == "fixed":
            if self.planner is not None:
                out.append((("planner",), "planner options apply only with schedule: planned", None))
            previous = None
            for k, tg in enumerate(self.targets):
                if tg.start is None and k > 0:
                    out.append((("targets", k), "with schedule: fixed every target after the first needs its "
                                "start (when the flight software switches to it)", tg.name))
                    continue
                start = 0.0 if tg.start is None else tg.start
                if previous is not None and start <= previous[1]:
                    out.append((("targets", k, "start"), f"{start:g} s is not after targets.{previous[0]}.start "
                                f"({previous[1]:g} s): fixed targets are listed in the order of their slots, "
                                "each starting later than the one before", start))
                if start >= self.duration:
                    out.append((("targets", k, "start"), f"{start:g} s is not before the end of the scenario "
                                f"(duration {self.duration:g} s)", start))
                previous = (k, start)
            return out
        if not self.targets:
            out.append((("schedule",), "schedule: planned needs candidate targets (targets: [...])", self.schedule))
        seen: dict[str, int] = {}
        for k, tg in enumerate(self.targets):
            if tg.start is not None:
                out.append((("targets", k, "start"), "with schedule: planned the planner chooses when each slot "
                            "starts: drop start (or use schedule: fixed)", tg.start))
            if tg.name in seen:
                out.append((("targets", k, "name"), f"candidate {tg.name!r} is listed twice (also targets."
                            f"{seen[tg.name]}); the log names slots by target", tg.name))
            seen.setdefault(tg.name, k)
        if not self.flight_software.max_slew_rate > 0:
            out.append((("flight_software", "max_slew_rate"), "schedule: planned needs a slew-rate limit > 0 (the "
                        "planner's slew time is the angle over it)", self.flight_software.max_slew_rate))
        planner = self.planner_options
        if planner.orbits_from >= self.duration:
            out.append((("planner", "orbits_from"), f"{planner.orbits_from:g} s is not before the end of the "
                        f"scenario (duration {self.duration:g} s)", planner.orbits_from))
        if self.duration / planner.sample_step > MAX_PLANNER_SAMPLES:
            out.append((("planner", "sample_step"), f"{planner.sample_step:g} s over the {self.duration:g} s run "
                        f"makes {self.duration / planner.sample_step:.3g} samples; at most {MAX_PLANNER_SAMPLES:,} "
                        "(gnbverify.config.scenario.MAX_PLANNER_SAMPLES)", planner.sample_step))
        return out

    @property
    def planner_options(self) -> PlannerCfg:
        """The planner's options (the defaults when none are given)."""
        return self.planner if self.planner is not None else PlannerCfg()


def _raise_at(errors: list[tuple[tuple, str, object]]) -> None:
    """Raise the errors as one validation error, each at its own location in the scenario (so the
    configuration error names the field and its line, not only the scenario)."""
    if errors:
        raise ValidationError.from_exception_data("Scenario", [
            InitErrorDetails(type=PydanticCustomError("value_error", "{message}", {"message": msg}), loc=loc,
                             input=value) for loc, msg, value in errors])


def _check_sweep_path(scenario: Scenario, path: str) -> None:
    """A sweep path must address a value this scenario has (``targets.3`` needs four targets) and
    must not vary the sweep itself or the scenario's id, except that a grid may vary a Monte
    Carlo dispersion's own parameters (``sweep.monte_carlo.dispersions.1.magnitude``)."""
    from .sweep import dispersion_grid_path

    parts = path.split(".")
    if parts[0] == "sweep" and dispersion_grid_path(path) is not None:
        j = dispersion_grid_path(path)[0]
        mc = scenario.sweep.monte_carlo if scenario.sweep is not None else None
        n = 0 if mc is None else len(mc.dispersions)
        if j >= n:
            raise ValueError(f"sweep path '{path}': the Monte Carlo has {n} dispersion(s), so there is no dispersion {j}")
        if path in [d.path for d in mc.dispersions]:
            raise ValueError(f"sweep path '{path}': a dispersion's parameter is gridded, not dispersed")
        return
    if parts[0] in ("sweep", "id"):
        hint = (" (a grid may vary a dispersion's own parameters: sweep.monte_carlo.dispersions.N.PARAM, PARAM one of "
                "sigma, mean, low, high, half_width, magnitude, clip)" if parts[0] == "sweep" else "")
        raise ValueError(f"sweep path '{path}': a sweep cannot vary the scenario's {parts[0]}{hint}")
    obj: object = scenario
    for n, part in enumerate(parts):
        if isinstance(obj, BaseModel):
            obj = getattr(obj, part)
        elif isinstance(obj, tuple):
            if int(part) >= len(obj):
                raise ValueError(f"sweep path '{path}': '{'.'.join(parts[:n])}' has {len(obj)} entries, "
                                 f"so there is no entry {part}")
            obj = obj[int(part)]
        else:
            return


def read_scenario_file(path: str | Path) -> tuple[list[tuple[Scenario, dict, tuple]], LineIndex]:
    """Read one YAML file holding a scenario mapping, or a list of them under ``scenarios:``.

    Returns ``[(scenario, raw mapping, location in the file)]`` and the file's line index.
    Raises one :class:`ConfigError` with every error of every scenario in the file (ids
    repeated within the file included).
    """
    path = Path(path)
    data, node = load_yaml(path)
    if isinstance(data, dict) and "scenarios" in data and len(data) == 1:
        items, base = data["scenarios"], ("scenarios",)
    else:
        items, base = [data], ()
    if not isinstance(items, list) or not items:
        raise ConfigError("expected a scenario mapping or a non-empty 'scenarios:' list", file=path,
                          line=line_of(node, base))
    errors = ErrorCollector()
    out = []
    first: dict[str, int | None] = {}
    for k, item in enumerate(items):
        loc = base + (k,) if base else ()
        if not isinstance(item, dict):
            errors.add(ConfigError("a scenario must be a mapping", file=path, line=line_of(node, loc)))
            continue
        item_id = item.get("id") if isinstance(item.get("id"), str) else None
        try:
            scenario = validate(Scenario, item, file=path, node=node, item_id=item_id, base_loc=loc)
        except ConfigError as exc:
            errors.add(exc)
            continue
        line = line_of(node, loc + ("id",))
        if scenario.id in first:
            errors.add(ConfigError(f"duplicate scenario id (first defined at line {first[scenario.id]})", file=path,
                                   line=line, item_id=scenario.id, field="id"))
            continue
        first[scenario.id] = line
        out.append((scenario, item, loc))
    errors.raise_if_any()
    return out, node


def load_scenario_file(path: str | Path) -> list[Scenario]:
    """The scenarios of one YAML file (see :func:`read_scenario_file`)."""
    return [scenario for scenario, _, _ in read_scenario_file(path)[0]]
