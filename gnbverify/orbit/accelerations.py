"""Translational accelerations of the spacecraft's centre of mass, ECI (J2000) axes, SI units.

Every model is a numba kernel on plain float64 arrays so that the orbit-only propagator
(:mod:`gnbverify.orbit.propagate`) and the coupled orbit + attitude truth integrator
(:mod:`gnbverify.dynamics`) run one single implementation. Two forms of each, as in
:mod:`gnbverify.dynamics.surface`:

* ``accel_*_into_nb(..., out)`` overwrites a caller-owned 3-vector (no allocation; for the
  truth integrator's derivative);
* ``accel_*_nb(...)`` returns a new 3-vector (calls the ``_into`` form).

Paper section 3.1 ("Orbital Motion"): the restricted two-body problem (eq. 2bp) perturbed by
J2 (Curtis 2013 eq. 10.30), drag (Markley & Crassidis 2014 eq. 3.163), solar radiation
pressure (M&C eq. 3.167) and the Moon (Curtis eq. 10.117).

Attitude enters the surface forces as the ECI-to-body attitude matrix ``A`` (``b_body = A
r_eci``, M&C eq. 2.125); the facets are the spacecraft's outward unit normals ``(n, 3)``,
areas ``(n,)`` [m^2] and centres of pressure ``(n, 3)`` [m] in body axes (see
:class:`gnbverify.spacecraft.Spacecraft`).

The functions that take the ephemeris and atmosphere tables (:func:`orbit_acceleration_into_nb`,
:func:`surface_acceleration_into_nb`, :func:`atmosphere_density_nb`) are inlined into their
callers (``inline="always"``, as the table look-ups of :mod:`gnbverify.environment.tables`): a
compiled call that receives the tables updates the reference counts of their four arrays on
entry and exit (atomic operations), which made up ~0.13 us of the truth derivative's 0.23 us with
every model off (``benchmarks/README.md``, "The truth derivative's fixed cost").
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..attitude import matvec3_into_nb, matvec3_t_into_nb
from ..constants import AU, J2_EARTH, MU_EARTH, MU_MOON, MU_SUN, OMEGA_EARTH, R_EARTH, SOLAR_PRESSURE_1AU
from ..environment.atmosphere import WGS84_F, exponential_density_nb
from ..environment.eclipse import illumination_conical_nb, illumination_cylindrical_nb
from ..environment.tables import Ephemeris, moon_eci_into_nb, sun_eci_into_nb
from ..spacecraft import FACETS, Spacecraft
from ..spacecraft.surface import drag_force_torque_into_nb, srp_force_torque_into_nb
from .density import EXPONENTIAL_ATMOSPHERE, AtmosphereTable, table_density_nb

SHADOW_NONE = 0
"""``shadow_model`` flag: always fully lit."""
SHADOW_CYLINDRICAL = 1
"""``shadow_model`` flag: the paper's cylindrical shadow (eq. ``eclipse``, dot-product form)."""
SHADOW_CONICAL = 2
"""``shadow_model`` flag: umbra + penumbra (Montenbruck & Gill 2000, sec. 3.4.2)."""

# --- perturbation switches of :func:`orbit_acceleration_into_nb` (bit mask) -------------------
FLAG_J2 = 1
FLAG_DRAG = 2
"""Drag force on the orbit."""
FLAG_SRP = 4
"""SRP force on the orbit."""
FLAG_MOON = 8
"""The Moon's third-body attraction."""
SHADOW_SHIFT = 8
"""Bits 8-9 of the flags hold the Earth-shadow model code (``SHADOW_*``)."""
FLAG_SUN = 4096
"""The Sun's third-body attraction (not in the paper's list; ~0.46 of the Moon's tidal term in LEO)."""
EVAL_DRAG = 8192
"""Evaluate the drag force and torque into the surface record even if drag does not act on the
orbit (a truth model with the drag torque on and the drag force off)."""
EVAL_SRP = 16384
"""As :data:`EVAL_DRAG` for solar radiation pressure."""

ORBIT_PARAMS = np.dtype([("mass", np.float64), ("density_scale", np.float64), ("drag_area", np.float64),
                         ("facets", FACETS)])
"""What the orbit right-hand side needs of the spacecraft: mass [kg], the factor on the
atmospheric density, a mean projected area [m^2] for attitude-independent ("cannonball") drag
(0: the facets at the attitude) and the facet model (:data:`gnbverify.spacecraft.FACETS`). The
truth model's parameter record extends it."""



ORBIT_WORK = np.dtype([(name, np.float64, 3) for name in ("tmp", "v_body", "sun", "moon", "force", "surface")])
"""Scratch 3-vectors of :func:`orbit_acceleration_into_nb` (a record: no allocation, no
reference counting in the hot loop). The truth model's scratch record extends it."""

SURFACE_FORCES = np.dtype([
    ("force_drag", np.float64, 3), ("torque_drag", np.float64, 3),
    ("force_srp", np.float64, 3), ("torque_srp", np.float64, 3),
    ("s_body", np.float64, 3), ("illumination", np.float64), ("density", np.float64),
])
"""What :func:`orbit_acceleration_into_nb` reports of the surface forces (body axes, SI): the drag
and SRP force and torque about the centre of mass, the unit vector to the Sun, the visible solar
fraction and the atmospheric density. Zero where not evaluated (the Sun vector and the
illumination are filled whenever SRP is)."""



@njit(cache=True)
def accel_two_body_into_nb(r_eci: np.ndarray, out: np.ndarray) -> None:
    """Keplerian acceleration ``-mu r / |r|^3`` [m/s^2] (paper eq. 2bp, Curtis eq. 2.22), into ``out``."""
    r2 = r_eci[0] * r_eci[0] + r_eci[1] * r_eci[1] + r_eci[2] * r_eci[2]
    k = -MU_EARTH / (r2 * np.sqrt(r2))
    out[0] = k * r_eci[0]
    out[1] = k * r_eci[1]
    out[2] = k * r_eci[2]


@njit(cache=True)
def accel_two_body_nb(r_eci: np.ndarray) -> np.ndarray:
    """Keplerian acceleration ``-mu r / |r|^3`` [m/s^2] (paper eq. 2bp, Curtis eq. 2.22)."""
    out = np.empty(3)
    accel_two_body_into_nb(r_eci, out)
    return out


@njit(cache=True)
def accel_j2_into_nb(r_eci: np.ndarray, out: np.ndarray) -> None:
    """J2 (oblateness) perturbing acceleration [m/s^2] (Curtis 3rd ed. eq. 10.30), into ``out``.

    ``p = 3/2 J2 mu R^2 / r^4 [x/r (5 z^2/r^2 - 1), y/r (5 z^2/r^2 - 1), z/r (5 z^2/r^2 - 3)]``.
    The Earth's symmetry axis is taken as the J2000 z axis; the true pole of date is within
    0.4 deg of it until 2030 (precession), a < 1 % change of the J2 force direction.
    """
    x, y, z = r_eci[0], r_eci[1], r_eci[2]
    r2 = x * x + y * y + z * z
    k = 1.5 * J2_EARTH * MU_EARTH * R_EARTH * R_EARTH / (r2 * r2 * np.sqrt(r2))
    zz = 5.0 * z * z / r2
    out[0] = k * x * (zz - 1.0)
    out[1] = k * y * (zz - 1.0)
    out[2] = k * z * (zz - 3.0)


@njit(cache=True)
def accel_j2_nb(r_eci: np.ndarray) -> np.ndarray:
    """J2 perturbing acceleration [m/s^2] (Curtis eq. 10.30); see :func:`accel_j2_into_nb`."""
    out = np.empty(3)
    accel_j2_into_nb(r_eci, out)
    return out


@njit(cache=True)
def accel_third_body_into_nb(r_eci: np.ndarray, r_body_eci: np.ndarray, mu_body: float, out: np.ndarray) -> None:
    """Third-body (e.g. Moon) perturbing acceleration [m/s^2], cancellation-free form, into ``out``.

    Curtis eq. 10.117 is ``p = mu_b (r_bs / |r_bs|^3 - r_b / |r_b|^3)`` with ``r_bs = r_b - r``
    (spacecraft to body) and ``r_b`` (Earth to body). For a LEO spacecraft and the Moon
    ``|r| / |r_b| ~ 0.018``: the two terms agree to ~2 digits and the direct difference
    loses ~2 significant digits (and more for larger ratios of |r_b| to |r|, e.g. the Sun, where
    ``|r|/|r_b| ~ 5e-5`` leaves only ~11 digits). Following Curtis eqs. 10.118-10.121
    (Battin's F(q)) it is evaluated as

    ``p = mu_b / |r_bs|^3 (F(q) r_b - r)``, ``q = r . (2 r_b - r) / |r_b|^2``,
    ``F(q) = q (q^2 - 3 q + 3) / (1 + (1 - q)^(3/2))``,

    algebraically identical (``F = 1 - (|r_bs| / |r_b|)^3``) but with no subtraction of
    nearly equal numbers.
    """
    rbs0 = r_body_eci[0] - r_eci[0]
    rbs1 = r_body_eci[1] - r_eci[1]
    rbs2 = r_body_eci[2] - r_eci[2]
    rbs = np.sqrt(rbs0 * rbs0 + rbs1 * rbs1 + rbs2 * rbs2)
    rb2 = r_body_eci[0] * r_body_eci[0] + r_body_eci[1] * r_body_eci[1] + r_body_eci[2] * r_body_eci[2]
    q = (
        r_eci[0] * (2.0 * r_body_eci[0] - r_eci[0])
        + r_eci[1] * (2.0 * r_body_eci[1] - r_eci[1])
        + r_eci[2] * (2.0 * r_body_eci[2] - r_eci[2])
    ) / rb2
    f = q * (q * q - 3.0 * q + 3.0) / (1.0 + (1.0 - q) ** 1.5)
    k = mu_body / (rbs * rbs * rbs)
    out[0] = k * (f * r_body_eci[0] - r_eci[0])
    out[1] = k * (f * r_body_eci[1] - r_eci[1])
    out[2] = k * (f * r_body_eci[2] - r_eci[2])


@njit(cache=True)
def accel_third_body_nb(r_eci: np.ndarray, r_body_eci: np.ndarray, mu_body: float) -> np.ndarray:
    """Third-body perturbing acceleration [m/s^2] (Curtis eqs. 10.117-10.121); see the ``_into`` form."""
    out = np.empty(3)
    accel_third_body_into_nb(r_eci, r_body_eci, mu_body, out)
    return out


@njit(cache=True)
def altitude_nb(r_eci: np.ndarray) -> float:
    """Height [m] above the WGS-84 ellipsoid, ``|r| - R_E (1 - f sin^2 phi')``.

    ``phi'`` is the geocentric latitude; the formula is the first-order-in-f ellipsoid
    radius, accurate to ~10 m in LEO (the geodetic/geocentric distinction is O(f^2)). It
    matters for drag: between equator and pole the spherical height ``|r| - R_E`` is wrong by
    up to 21 km, a factor ~1.35 in density at 650 km. The pole is the J2000 z axis.
    """
    r2 = r_eci[0] * r_eci[0] + r_eci[1] * r_eci[1] + r_eci[2] * r_eci[2]
    r = np.sqrt(r2)
    s2 = r_eci[2] * r_eci[2] / r2
    return r - R_EARTH * (1.0 - WGS84_F * s2)


@njit(cache=True)
def density_nb(r_eci: np.ndarray) -> float:
    """Atmospheric density [kg/m^3] at ``r_eci``: Vallado's exponential model at :func:`altitude_nb`."""
    return exponential_density_nb(altitude_nb(r_eci))


@njit(cache=True, inline="always")
def atmosphere_density_nb(r_eci: np.ndarray, atm: AtmosphereTable) -> float:
    """Atmospheric density [kg/m^3] at ``r_eci`` from ``atm`` at :func:`altitude_nb` (the
    exponential model for an empty table)."""
    h = altitude_nb(r_eci)
    if atm.log_rho.size == 0:
        return exponential_density_nb(h)
    return table_density_nb(h, atm.h0, atm.step, atm.log_rho)


@njit(cache=True)
def accel_drag_cannonball_into_nb(r_eci: np.ndarray, v_eci: np.ndarray, rho: float, cd_area_over_mass: float,
                                  out: np.ndarray) -> None:
    """Drag acceleration [m/s^2] of an attitude-independent ("cannonball") body, into ``out``.

    ``a = -1/2 rho (C_d A / m) |v_rel| v_rel`` (Vallado 4th ed. eq. 8-30), ``v_rel = v - omega_E x r``
    (co-rotating atmosphere, :func:`relative_wind_eci_into_nb`), ``cd_area_over_mass`` =
    ``C_d A / m`` [m^2/kg]. For long-term propagation, where the attitude over months is unknown,
    ``A`` is a mean projected area (e.g. a quarter of the surface of a convex body tumbling or
    pointed at random, Cauchy's theorem).
    """
    relative_wind_eci_into_nb(r_eci, v_eci, out)
    k = -0.5 * rho * cd_area_over_mass * np.sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2])
    out[0] *= k
    out[1] *= k
    out[2] *= k


@njit(cache=True)
def relative_wind_eci_into_nb(r_eci: np.ndarray, v_eci: np.ndarray, out: np.ndarray) -> None:
    """Velocity relative to a co-rotating atmosphere ``v - omega_E x r`` [m/s] (M&C sec. 3.4.3), into ``out``.

    M&C eq. 3.163 uses the velocity relative to the atmosphere, which rotates with the Earth
    (``omega_E = OMEGA_EARTH`` about the z axis; winds neglected). In LEO ``|omega_E x r|``
    is up to 0.5 km/s, ~7 % of the orbital speed.
    """
    out[0] = v_eci[0] + OMEGA_EARTH * r_eci[1]
    out[1] = v_eci[1] - OMEGA_EARTH * r_eci[0]
    out[2] = v_eci[2]


@njit(cache=True)
def illumination_nb(r_eci: np.ndarray, sun_eci: np.ndarray, shadow_model: int) -> float:
    """Visible fraction of the solar disc with the chosen Earth-shadow model (``SHADOW_*``)."""
    if shadow_model == SHADOW_CONICAL:
        return illumination_conical_nb(r_eci, sun_eci)
    if shadow_model == SHADOW_CYLINDRICAL:
        return illumination_cylindrical_nb(r_eci, sun_eci)
    return 1.0


@njit(cache=True)
def srp_pressure_nb(r_eci: np.ndarray, sun_eci: np.ndarray, shadow_model: int) -> float:
    """Solar radiation pressure [N/m^2] at the spacecraft: ``P_1AU (AU / |r_sun - r|)^2`` times the lit fraction.

    ``sun_eci`` is the Earth-to-Sun vector [m]. ``P_1AU = 1361 W/m^2 / c = 4.54e-6 N/m^2``;
    the inverse-square distance factor varies by +-3.4 % over the year. ``shadow_model`` is
    :data:`SHADOW_NONE`, :data:`SHADOW_CYLINDRICAL` (paper eq. ``eclipse``) or
    :data:`SHADOW_CONICAL` (penumbra).
    """
    dx = sun_eci[0] - r_eci[0]
    dy = sun_eci[1] - r_eci[1]
    dz = sun_eci[2] - r_eci[2]
    return illumination_nb(r_eci, sun_eci, shadow_model) * SOLAR_PRESSURE_1AU * AU * AU / (dx * dx + dy * dy + dz * dz)


@njit(cache=True, inline="always")
def surface_acceleration_into_nb(t, r_eci, v_eci, a_body_eci, flags, params, eph, atm, surf, work, out):
    """Drag plus SRP acceleration [m/s^2], ECI, of the spacecraft's facets at the attitude
    ``a_body_eci`` (``b = A r``), into ``out``; their forces, torques, the Sun direction, the
    illumination and the density into the :data:`SURFACE_FORCES` record ``surf``.

    Drag: M&C eq. 3.163, velocity relative to the co-rotating atmosphere, the density of ``atm``
    (:class:`AtmosphereTable`) at the ellipsoidal height times ``params.density_scale``; with
    ``params.drag_area`` > 0 the attitude-independent form of
    :func:`accel_drag_cannonball_into_nb` (no torque) instead of the facets. SRP: M&C eq. 3.167 with the
    shadow model in bits ``SHADOW_SHIFT`` of ``flags``. Each acts on the orbit when ``FLAG_DRAG``
    / ``FLAG_SRP`` is set and is only evaluated into ``surf`` with ``EVAL_DRAG`` / ``EVAL_SRP``.
    The body-frame force is taken back to ECI with ``A^T`` and divided by the mass. ``params``
    is an :data:`ORBIT_PARAMS` record (or one extending it), ``work`` an :data:`ORBIT_WORK` one.
    """
    tmp = work.tmp
    f = work.force
    f[0] = 0.0
    f[1] = 0.0
    f[2] = 0.0
    fac = params.facets
    if flags & (FLAG_DRAG | EVAL_DRAG):
        rho = params.density_scale * atmosphere_density_nb(r_eci, atm)
        surf.density = rho
        if params.drag_area > 0.0:
            accel_drag_cannonball_into_nb(r_eci, v_eci, rho, fac.cd * params.drag_area / params.mass, tmp)
            matvec3_into_nb(a_body_eci, tmp, surf.force_drag)
            for i in range(3):
                surf.force_drag[i] *= params.mass
                surf.torque_drag[i] = 0.0
        else:
            relative_wind_eci_into_nb(r_eci, v_eci, tmp)
            matvec3_into_nb(a_body_eci, tmp, work.v_body)
            drag_force_torque_into_nb(work.v_body, rho, fac.normals, fac.areas, fac.cp, fac.cd, surf.force_drag,
                                      surf.torque_drag)
        if flags & FLAG_DRAG:
            for i in range(3):
                f[i] += surf.force_drag[i]
    else:
        surf.density = 0.0
        for i in range(3):
            surf.force_drag[i] = 0.0
            surf.torque_drag[i] = 0.0
    if flags & (FLAG_SRP | EVAL_SRP):
        sun = work.sun
        sun_eci_into_nb(eph, t, sun)
        for i in range(3):
            tmp[i] = sun[i] - r_eci[i]
        matvec3_into_nb(a_body_eci, tmp, surf.s_body)
        d = np.sqrt(tmp[0] * tmp[0] + tmp[1] * tmp[1] + tmp[2] * tmp[2])
        for i in range(3):
            surf.s_body[i] /= d
        illum = illumination_nb(r_eci, sun, (flags >> SHADOW_SHIFT) & 3)
        surf.illumination = illum
        pressure = illum * srp_pressure_nb(r_eci, sun, SHADOW_NONE)
        srp_force_torque_into_nb(surf.s_body, pressure, fac.normals, fac.areas, fac.cp, fac.c_spec, fac.c_diff,
                                 surf.force_srp, surf.torque_srp)
        if flags & FLAG_SRP:
            for i in range(3):
                f[i] += surf.force_srp[i]
    else:
        surf.illumination = 1.0
        for i in range(3):
            surf.s_body[i] = 0.0
            surf.force_srp[i] = 0.0
            surf.torque_srp[i] = 0.0
    matvec3_t_into_nb(a_body_eci, f, 1.0 / params.mass, out)


@njit(cache=True, inline="always")
def orbit_acceleration_into_nb(t, r_eci, v_eci, a_body_eci, flags, params, eph, atm, surf, work, out):
    """The perturbed two-body acceleration ``r''`` [m/s^2], ECI, of paper eq. 2bp, into ``out``.

    ``-mu r / |r|^3`` (Curtis eq. 2.22) plus, as ``flags`` (``FLAG_*``) select: J2 (Curtis eq.
    10.30), the Moon's and the Sun's attraction (Curtis eqs. 10.117-10.121) from ``eph``
    (:class:`~gnbverify.environment.tables.Ephemeris`), and drag and SRP of
    :func:`surface_acceleration_into_nb` (same arguments). This one assembly serves the
    orbit-only propagator and the coupled truth model.
    """
    tmp = work.tmp
    accel_two_body_into_nb(r_eci, out)
    if flags & FLAG_J2:
        accel_j2_into_nb(r_eci, tmp)
        for i in range(3):
            out[i] += tmp[i]
    if flags & FLAG_MOON:
        moon_eci_into_nb(eph, t, work.moon)
        accel_third_body_into_nb(r_eci, work.moon, MU_MOON, tmp)
        for i in range(3):
            out[i] += tmp[i]
    if flags & FLAG_SUN:
        sun_eci_into_nb(eph, t, work.sun)
        accel_third_body_into_nb(r_eci, work.sun, MU_SUN, tmp)
        for i in range(3):
            out[i] += tmp[i]
    surface_acceleration_into_nb(t, r_eci, v_eci, a_body_eci, flags, params, eph, atm, surf, work, work.surface)
    for i in range(3):
        out[i] += work.surface[i]


def orbit_params(spacecraft: Spacecraft, density_scale: float = 1.0, drag_area: float = 0.0) -> np.void:
    """The :data:`ORBIT_PARAMS` record of a spacecraft."""
    p = np.zeros(1, dtype=ORBIT_PARAMS)[0]
    p["mass"] = spacecraft.mass
    p["density_scale"] = density_scale
    p["drag_area"] = drag_area
    p["facets"] = spacecraft.facets
    return p


def surface_acceleration_eci(r_eci: np.ndarray, v_eci: np.ndarray, a_body_eci: np.ndarray, flags: int,
                             spacecraft: Spacecraft, eph: Ephemeris, t: float = 0.0, density_scale: float = 1.0,
                             atm: AtmosphereTable = EXPONENTIAL_ATMOSPHERE) -> tuple[np.ndarray, np.void]:
    """Drag plus SRP acceleration [m/s^2], ECI, for one state (:func:`surface_acceleration_into_nb`),
    and its :data:`SURFACE_FORCES` record."""
    surf = np.zeros(1, dtype=SURFACE_FORCES)
    out = np.empty(3)
    surface_acceleration_into_nb(float(t), np.ascontiguousarray(r_eci, dtype=float),
                                 np.ascontiguousarray(v_eci, dtype=float), np.ascontiguousarray(a_body_eci, dtype=float),
                                 int(flags), orbit_params(spacecraft, density_scale), eph, atm, surf[0],
                                 np.zeros(1, dtype=ORBIT_WORK)[0], out)
    return out, surf[0]
