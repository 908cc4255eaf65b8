"""Long-term orbit evolution over the mission life: daily table, cross-checks, altitude budget.

:func:`orbit_lifetime` propagates an osculating initial state over years, either

* ``method="mean"`` (default, fast): the state is converted to mean elements
  (:func:`~gnbverify.orbit.mean_elements.osculating_to_mean`) and integrated with secular J2,
  orbit-averaged drag and the orbit-averaged Sun and Moon
  (:func:`~gnbverify.orbit.mean_elements.propagate_mean`); or
* ``method="numerical"``: the osculating state is integrated with DOP853
  (:func:`~gnbverify.orbit.propagate`: J2, drag, Sun, Moon) and each day's first revolution is
  sampled 64 times and averaged (:func:`~gnbverify.orbit.mean_elements.orbit_average`), so the
  daily rows are mean elements in both methods (osculating ones carry short-period J2 terms of
  ~10 km in ``a``, which would make perigee and apogee wiggle by km from one row to the next).

Both use the same drag (cannonball, ``C_d`` and mass of the spacecraft, area by default the
mean projected area of the convex body, a quarter of its surface: Cauchy's theorem; over months
the attitude relative to the wind is unknown) and the same density table per activity level
(:mod:`gnbverify.orbit.density`). Each daily row gives the mean perigee and apogee altitudes
(``a (1 -+ e) - R_E``), the inclination, the node, the node minus the mean Sun, the local time
of the ascending node, the beta angle and the longest eclipse of that day's revolutions
(:mod:`gnbverify.orbit.geometry`).

What J2 does (and does not): it turns the node (0.94 deg/day at the paper's orbit) and the
perigee (-3.2 deg/day); it has no secular effect on the inclination (nor on a or e). The
paper's section 3.1 says it changes "in particular the inclination": wrong. Over two years the
mean inclination does move, by up to ~0.1 deg (-0.08 deg from the paper scenario's node at
10:39), and that comes from the Sun and the Moon (and, negligibly, the co-rotating atmosphere),
not from J2.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import timebase
from ..constants import JULIAN_YEAR, MU_EARTH, R_EARTH, SECONDS_PER_DAY
from ..environment.ephemeris import sun_position_eci
from ..spacecraft import GNB, Spacecraft
from .accelerations import altitude_nb
from .density import ACTIVITY_LEVELS, DensityTable
from .elements import TWO_PI, elements_to_state
from .geometry import (
    beta_angle,
    longest_eclipse,
    ltan_hours,
    mean_sun_right_ascension,
    node_minus_mean_sun,
)
from .mean_elements import (
    MEAN_PERTURBATIONS,
    MeanElements,
    advance_secular,
    j2_mean_rates,
    king_hele_decay_rates,
    mean_period,
    mean_to_osculating,
    orbit_average,
    osculating_to_mean,
    propagate_mean,
)
from .propagate import propagate

LIFETIME_COLUMNS = ("t_days", "perigee_alt_km", "apogee_alt_km", "inclination_deg", "raan_deg",
                    "raan_minus_sun_deg", "ltan_h", "beta_deg", "eclipse_min")
"""Columns of the daily table of :func:`orbit_lifetime`."""

METHODS = ("mean", "numerical")
ATMOSPHERES = ("nrlmsise00", "exponential")
DEFAULT_PERTURBATIONS = ("j2", "drag", "sun", "moon")
SAMPLES_PER_REVOLUTION = 64
"""Samples of each averaged revolution in the numerical method."""


def mean_projected_area(spacecraft: Spacecraft) -> float:
    """Orientation-averaged projected area [m^2] of a convex spacecraft: a quarter of its surface (Cauchy)."""
    return float(np.sum(spacecraft.face_areas)) / 4.0


def density_model(activity: str = "nominal", atmosphere: str = "nrlmsise00", scale: float = 1.0) -> DensityTable:
    """The density table for an activity level (``atmosphere="nrlmsise00"``) or the exponential model, times ``scale``."""
    if atmosphere not in ATMOSPHERES:
        raise ValueError(f"unknown atmosphere {atmosphere!r}; choose from {ATMOSPHERES}")
    if activity not in ACTIVITY_LEVELS:
        raise ValueError(f"unknown solar activity {activity!r}; choose from {tuple(ACTIVITY_LEVELS)}")
    table = DensityTable.nrlmsise00(activity) if atmosphere == "nrlmsise00" else DensityTable.exponential()
    return table if scale == 1.0 else table.scaled(scale)


@dataclass(frozen=True)
class LifetimeRun:
    """Result of :func:`orbit_lifetime`."""

    epoch: np.datetime64
    """UTC epoch of ``t = 0``."""
    table: pd.DataFrame
    """One row per day, columns :data:`LIFETIME_COLUMNS`."""
    mean: MeanElements
    """The daily mean elements (arrays, one entry per row of ``table``)."""
    method: str
    activity: str
    perturbations: tuple[str, ...]
    wall_time_s: float
    """Wall-clock time of the propagation and the table [s]."""
    reentry_days: float | None
    """Day the mean perigee fell to 150 km (the table ends before it), or None (mean method only)."""
    _state_source: object
    """``MeanPropagation`` (mean) or the daily osculating states ``(t, r, v)`` (numerical)."""
    _propagate_kw: dict

    def dates(self) -> np.ndarray:
        """UTC date of each row (``datetime64[ns]``)."""
        return timebase.to_datetime64(self.epoch) + (self.table["t_days"].to_numpy() * 86400e9).astype("timedelta64[ns]")

    def mean_elements_at(self, t: float) -> MeanElements:
        """Mean elements at ``t`` seconds after the epoch (inside the span)."""
        if self.method == "mean":
            return self._state_source.at(t)
        t_rows = self.table["t_days"].to_numpy() * SECONDS_PER_DAY
        k = int(np.clip(np.searchsorted(t_rows, t, side="right") - 1, 0, t_rows.size - 1))
        return advance_secular(MeanElements(*(np.asarray(x)[k] for x in self.mean)), t - t_rows[k])

    def state_at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """An osculating ``(r_eci, v_eci)`` at ``t`` seconds after the epoch, e.g. to start an attitude run.

        Mean method: :func:`~gnbverify.orbit.mean_elements.mean_to_osculating` of the mean
        elements at ``t``. Numerical method: the stored state of the day, propagated to ``t``
        with the run's force model. (Where along the orbit the spacecraft is after months is
        set by the integral of the drag decay, i.e. known only as well as the density.)
        """
        if self.method == "mean":
            return mean_to_osculating(self.mean_elements_at(t))
        t_day, r_day, v_day = self._state_source
        k = int(np.clip(np.searchsorted(t_day, t, side="right") - 1, 0, t_day.size - 1))
        if t == t_day[k]:
            return r_day[k].copy(), v_day[k].copy()
        res = propagate(r_day[k], v_day[k], np.array([t_day[k], t]), **self._propagate_kw)
        return res.r_eci[-1], res.v_eci[-1]


def _check_perturbations(perturbations: Sequence[str]) -> tuple[str, ...]:
    if isinstance(perturbations, str):
        perturbations = (perturbations,)
    unknown = [p for p in perturbations if p not in MEAN_PERTURBATIONS]
    if unknown:
        raise ValueError(f"unknown perturbation(s) {unknown}; the lifetime propagators model {MEAN_PERTURBATIONS}")
    return tuple(p for p in MEAN_PERTURBATIONS if p in perturbations)


def _daily_table(mean: MeanElements, t: np.ndarray, epoch, eclipse: str | None) -> pd.DataFrame:
    """The daily rows from mean elements at the times ``t`` [s] (no eclipses: ``eclipse`` None)."""
    sun = sun_position_eci(epoch, t)
    longest = np.full(t.shape, np.nan) if eclipse is None else longest_eclipse(mean, epoch, t, SECONDS_PER_DAY, eclipse)
    return pd.DataFrame({
        "t_days": t / SECONDS_PER_DAY,
        "perigee_alt_km": mean.perigee_altitude / 1e3,
        "apogee_alt_km": mean.apogee_altitude / 1e3,
        "inclination_deg": np.degrees(mean.i),
        "raan_deg": np.mod(np.degrees(mean.raan), 360.0),
        "raan_minus_sun_deg": np.degrees(node_minus_mean_sun(mean.raan, epoch, t)),
        "ltan_h": ltan_hours(mean.raan, epoch, t),
        "beta_deg": np.degrees(beta_angle(mean.i, mean.raan, sun)),
        "eclipse_min": longest / 60.0,
    })


def _continuous(el: MeanElements, t: np.ndarray, use_j2: bool) -> MeanElements:
    """Remove the 2 pi jumps of node, perigee and mean anomaly between rows, predicting each row from the last."""
    angles = [np.array(el.raan, dtype=float), np.array(el.argp, dtype=float), np.array(el.m, dtype=float)]
    for k in range(1, t.size):
        prev = MeanElements(el.a[k - 1], el.e[k - 1], el.i[k - 1], angles[0][k - 1], angles[1][k - 1], angles[2][k - 1])
        pred = advance_secular(prev, t[k] - t[k - 1], use_j2)
        for x, p in zip(angles, (pred.raan, pred.argp, pred.m)):
            x[k] += TWO_PI * np.round((p - x[k]) / TWO_PI)
    return MeanElements(el.a, el.e, el.i, *angles)


def _numerical_daily_means(r0, v0, t_rows, period, kw) -> tuple[MeanElements, tuple[np.ndarray, ...]]:
    """Orbit-averaged elements at each ``t_rows`` from one numerical run (see the module docstring)."""
    offsets = period * np.arange(SAMPLES_PER_REVOLUTION) / SAMPLES_PER_REVOLUTION
    times = (t_rows[:, None] + offsets[None, :]).ravel()
    res = propagate(r0, v0, times, **kw)
    if not res.success:
        raise RuntimeError(f"numerical propagation failed: {res.message}")
    n = SAMPLES_PER_REVOLUTION
    rows = []
    for k, t_k in enumerate(t_rows):
        sl = slice(k * n, (k + 1) * n)
        t_mid, el = orbit_average(res.t[sl], res.r_eci[sl], res.v_eci[sl])
        rows.append(advance_secular(el, t_k - t_mid, "j2" in kw["perturbations"]))
    mean = _continuous(MeanElements(*(np.array([getattr(r, f) for r in rows], dtype=float)
                                      for f in MeanElements._fields)), t_rows, "j2" in kw["perturbations"])
    states = (t_rows.copy(), res.r_eci[::n].copy(), res.v_eci[::n].copy())
    return mean, states


def orbit_lifetime(
    r0_eci: np.ndarray,
    v0_eci: np.ndarray,
    epoch,
    *,
    years: float = 2.0,
    activity: str = "nominal",
    atmosphere: str = "nrlmsise00",
    perturbations: Sequence[str] = DEFAULT_PERTURBATIONS,
    method: str = "mean",
    spacecraft: Spacecraft | None = None,
    drag_area: float | None = None,
    density_scale: float = 1.0,
    eclipse: str | None = "cylindrical",
    step_days: float = 1.0,
) -> LifetimeRun:
    """Long-term evolution of the orbit from the osculating state ``(r0_eci, v0_eci)`` at UTC ``epoch``.

    * ``years``: span (Julian years); rows every ``step_days`` (<= 1) from 0 to the end.
    * ``activity``: ``low`` | ``nominal`` | ``high`` (ECSS levels, :data:`ACTIVITY_LEVELS`);
      ``atmosphere``: ``nrlmsise00`` (the orbit-averaged tables) or ``exponential`` (Vallado's
      model, activity-independent); ``density_scale`` multiplies either (0 switches drag off).
    * ``perturbations``: any of ``j2``, ``drag``, ``sun``, ``moon`` (default all four).
    * ``method``: ``mean`` or ``numerical`` (module docstring).
    * ``spacecraft`` (default the GNB) gives ``C_d`` and the mass; ``drag_area`` [m^2] the
      mean projected area (default :func:`mean_projected_area`: 0.06 m^2 for the GNB).
    * ``eclipse``: ``cylindrical`` (the paper's shadow) or ``conical`` (umbra + penumbra); None
      leaves the longest eclipse out (NaN), for a run that needs only the elements (an altitude
      budget: the eclipse search is most of the mean method's cost).

    The mean method stops at re-entry (``reentry_days``; mean perigee at 150 km); the
    numerical method has no such stop and is meant for spans the orbit survives.
    """
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; choose from {METHODS}")
    if not years > 0.0:
        raise ValueError(f"years must be positive, got {years}")
    if not 0.0 < step_days <= 1.0:
        raise ValueError(f"step_days must be in (0, 1], got {step_days}")
    active = _check_perturbations(perturbations)
    if density_scale == 0.0:
        active = tuple(p for p in active if p != "drag")
    sc = GNB if spacecraft is None else spacecraft
    area = mean_projected_area(sc) if drag_area is None else float(drag_area)
    if not area > 0.0:
        raise ValueError(f"drag_area must be positive, got {area}")
    density = density_model(activity, atmosphere, density_scale) if "drag" in active else None
    ep = timebase.to_datetime64(epoch)
    span = years * JULIAN_YEAR
    t_rows = np.arange(0.0, span + 1e-6, step_days * SECONDS_PER_DAY)
    start = time.perf_counter()
    kw = dict(perturbations=active, epoch=ep, spacecraft=sc, density=density, drag_area=area)
    mean0 = osculating_to_mean(r0_eci, v0_eci)
    if method == "mean":
        sol = propagate_mean(mean0, t_rows, active, epoch=ep, density=density,
                             cd_area_over_mass=sc.drag_coefficient * area / sc.mass)
        mean, source, reentry = sol.elements, sol, sol.reentry_t
        t_rows = t_rows[: sol.t.size]
    else:
        reentry = None
        if step_days * SECONDS_PER_DAY < 1.5 * mean_period(mean0):
            raise ValueError(f"the numerical method averages one revolution per row: step_days must exceed "
                             f"1.5 revolutions ({1.5 * mean_period(mean0) / SECONDS_PER_DAY:.3f} days)")
        mean, source = _numerical_daily_means(np.asarray(r0_eci, float), np.asarray(v0_eci, float),
                                                 t_rows, mean_period(mean0), kw)
    table = _daily_table(mean, t_rows, ep, eclipse)
    wall = time.perf_counter() - start
    reentry_days = None if reentry is None else reentry / SECONDS_PER_DAY
    return LifetimeRun(ep, table, mean, method, activity, active, wall, reentry_days, source, kw)


def lifetime_table(r0_eci: np.ndarray, v0_eci: np.ndarray, epoch, **kwargs) -> pd.DataFrame:
    """The daily table of :func:`orbit_lifetime` (same arguments)."""
    return orbit_lifetime(r0_eci, v0_eci, epoch, **kwargs).table


def scenario_lifetime(scenario, **kwargs) -> LifetimeRun:
    """:func:`orbit_lifetime` from a scenario's epoch, orbit (elements or TLE), spacecraft, eclipse model and density scale.

    The initial state is :func:`gnbverify.simulation.build.initial_orbit` (the scenario's
    elements as osculating elements, as the attitude simulations fly them); keyword arguments
    override the rest.
    """
    from ..simulation.build import build_spacecraft, initial_orbit

    r0, v0 = initial_orbit(scenario)
    kwargs.setdefault("spacecraft", build_spacecraft(scenario))
    kwargs.setdefault("eclipse", scenario.models.eclipse)
    kwargs.setdefault("density_scale", scenario.models.density_scale)
    return orbit_lifetime(r0, v0, scenario.epoch, **kwargs)


# --- epochs, budgets, cross-checks ---------------------------------------------------------


def extreme_epochs(run: LifetimeRun) -> pd.DataFrame:
    """The rows of a life with the largest and smallest beta angle, the smallest |beta| and the longest eclipse.

    Columns: ``kind`` (``beta_max``, ``beta_min``, ``beta_abs_min``, ``eclipse_max``),
    ``t_days``, ``utc`` and that row's ``beta_deg``, ``eclipse_min``, ``ltan_h``. The first
    row of a tie wins.
    """
    tab = run.table
    picks = {
        "beta_max": int(tab["beta_deg"].to_numpy().argmax()),
        "beta_min": int(tab["beta_deg"].to_numpy().argmin()),
        "beta_abs_min": int(np.abs(tab["beta_deg"].to_numpy()).argmin()),
        "eclipse_max": int(tab["eclipse_min"].to_numpy().argmax()),
    }
    dates = run.dates()
    return pd.DataFrame([
        {"kind": kind, "t_days": tab["t_days"].iloc[k], "utc": dates[k], "beta_deg": tab["beta_deg"].iloc[k],
         "eclipse_min": tab["eclipse_min"].iloc[k], "ltan_h": tab["ltan_h"].iloc[k]}
        for kind, k in picks.items()
    ])


def altitude_budget(r0_eci: np.ndarray, v0_eci: np.ndarray, epoch, *, years: float = 2.0,
                    levels: Sequence[str] = tuple(ACTIVITY_LEVELS), minimum_km: float | None = None,
                    **kwargs) -> pd.DataFrame:
    """Minimum mean perigee altitude over the life per activity level (mean-element method).

    One row per level: ``activity``, ``f107``, ``ap``, ``perigee_min_km`` and the day it is
    reached, the final mean perigee / apogee, the loss of mean altitude ``a - R_E`` and
    ``reentry_days`` (NaN when the orbit survives the span); with
    ``minimum_km`` also ``margin_km = perigee_min_km - minimum_km``. ``kwargs`` go to
    :func:`orbit_lifetime`.
    """
    rows = []
    for level in levels:
        run = orbit_lifetime(r0_eci, v0_eci, epoch, years=years, activity=level, **kwargs)
        tab = run.table
        k = int(tab["perigee_alt_km"].to_numpy().argmin())
        mean_alt = (tab["perigee_alt_km"] + tab["apogee_alt_km"]) / 2.0
        row = {
            "activity": level, "f107": ACTIVITY_LEVELS[level].f107, "ap": ACTIVITY_LEVELS[level].ap,
            "perigee_min_km": tab["perigee_alt_km"].iloc[k], "t_min_days": tab["t_days"].iloc[k],
            "perigee_end_km": tab["perigee_alt_km"].iloc[-1], "apogee_end_km": tab["apogee_alt_km"].iloc[-1],
            "mean_altitude_loss_km": mean_alt.iloc[0] - mean_alt.iloc[-1],
            "reentry_days": np.nan if run.reentry_days is None else run.reentry_days,
        }
        if minimum_km is not None:
            row["margin_km"] = row["perigee_min_km"] - minimum_km
        rows.append(row)
    return pd.DataFrame(rows)


def cross_check(
    r0_eci: np.ndarray,
    v0_eci: np.ndarray,
    epoch,
    *,
    days: float = 30.0,
    activity: str = "nominal",
    atmosphere: str = "nrlmsise00",
    perturbations: Sequence[str] = ("j2", "drag"),
    spacecraft: Spacecraft | None = None,
    drag_area: float | None = None,
    density_scale: float = 1.0,
) -> pd.DataFrame:
    """Mean-element against numerical propagation over ``days``, and both against the analytic rates.

    Both start from the same osculating state; the numerical elements are orbit averages at
    day 0 and at the end (:func:`~gnbverify.orbit.mean_elements.orbit_average`). One row per
    quantity (change over the span): ``node_drift_deg``, ``perigee_drift_deg``,
    ``node_minus_sun_drift_deg``, ``inclination_change_deg``, ``a_change_m``, ``e_change``;
    columns ``numerical``, ``mean``, ``analytic``, ``mean_minus_numerical``,
    ``relative_difference`` (``(mean - numerical) / numerical``). ``analytic``: the secular J2
    rates (Curtis eqs. 4.52, 4.53) at the initial mean elements for the angles (zero
    inclination change), the Sun's mean motion for the node against the Sun, and King-Hele's
    closed form (:func:`~gnbverify.orbit.mean_elements.king_hele_decay_rates`, constant scale
    height of the table at the perigee's ellipsoidal height) for ``a`` and ``e``; ``NaN`` where a
    perturbation without a closed form here (Sun, Moon) is on.
    """
    active = _check_perturbations(perturbations)
    sc = GNB if spacecraft is None else spacecraft
    area = mean_projected_area(sc) if drag_area is None else float(drag_area)
    density = density_model(activity, atmosphere, density_scale) if "drag" in active else None
    ep = timebase.to_datetime64(epoch)
    span = days * SECONDS_PER_DAY
    kw = dict(perturbations=active, epoch=ep, spacecraft=sc, density=density, drag_area=area)
    mean0 = osculating_to_mean(r0_eci, v0_eci)
    t_ends = np.array([0.0, span])
    num, _ = _numerical_daily_means(np.asarray(r0_eci, float), np.asarray(v0_eci, float), t_ends,
                                       mean_period(mean0), kw)
    cda_m = sc.drag_coefficient * area / sc.mass
    sol = propagate_mean(mean0, t_ends, active, epoch=ep, density=density, cd_area_over_mass=cda_m)
    mean = sol.elements

    raan_rate, argp_rate, _ = j2_mean_rates(mean0.a, mean0.e, mean0.i) if "j2" in active else (0.0, 0.0, 0.0)
    alpha_sun = np.unwrap(mean_sun_right_ascension(ep, np.linspace(0.0, span, int(np.ceil(days)) + 2)))
    sun_drift = -float(alpha_sun[-1] - alpha_sun[0])
    third = bool(set(active) & {"sun", "moon"})
    if "drag" in active:
        r_p, _ = elements_to_state(mean0.a, mean0.e, mean0.i, mean0.raan, mean0.argp, 0.0)
        h_p = altitude_nb(np.ascontiguousarray(r_p))
        da_dt, de_dt = king_hele_decay_rates(float(mean0.a), float(mean0.e), float(mean0.i), float(density(h_p)),
                                             density.scale_height(h_p), cda_m)
    else:
        da_dt = de_dt = 0.0

    def changes(el: MeanElements) -> dict[str, float]:
        return {
            "node_drift_deg": np.degrees(el.raan[1] - el.raan[0]),
            "perigee_drift_deg": np.degrees(el.argp[1] - el.argp[0]),
            "node_minus_sun_drift_deg": np.degrees(el.raan[1] - el.raan[0] + sun_drift),
            "inclination_change_deg": np.degrees(el.i[1] - el.i[0]),
            "a_change_m": el.a[1] - el.a[0],
            "e_change": el.e[1] - el.e[0],
        }

    c_num, c_mean = changes(num), changes(mean)
    nan = float("nan")
    analytic = {
        "node_drift_deg": nan if third else np.degrees(raan_rate * span),
        "perigee_drift_deg": nan if third else np.degrees(argp_rate * span),
        "node_minus_sun_drift_deg": nan if third else np.degrees(raan_rate * span + sun_drift),
        "inclination_change_deg": nan if third else 0.0,
        "a_change_m": da_dt * span,
        "e_change": de_dt * span,
    }
    rows = []
    for q in c_num:
        n_, m_ = float(c_num[q]), float(c_mean[q])
        rows.append({"quantity": q, "numerical": n_, "mean": m_, "analytic": float(analytic[q]),
                     "mean_minus_numerical": m_ - n_, "relative_difference": (m_ - n_) / n_ if n_ else nan})
    return pd.DataFrame(rows)


def tle_mean_altitudes(line1: str, line2: str) -> dict[str, float]:
    """Mean perigee and apogee altitudes [km] of a TLE, in the paper's convention and SGP4's.

    Paper convention (its table "OrbProp"): ``a`` from the TLE's (Kozai) mean motion by
    Kepler's third law, ``a (1 -+ e) - R_E``. SGP4's: its Brouwer mean ``a`` (``altp``,
    ``alta`` of :mod:`sgp4`), ~3 km lower at this orbit.
    """
    from .tle import parse_tle

    sat = parse_tle(line1, line2)
    n_kozai = sat.no_kozai / 60.0  # rad/s
    a_kepler = (MU_EARTH / n_kozai**2) ** (1.0 / 3.0)
    return {
        "perigee_km": (a_kepler * (1.0 - sat.ecco) - R_EARTH) / 1e3,
        "apogee_km": (a_kepler * (1.0 + sat.ecco) - R_EARTH) / 1e3,
        "perigee_sgp4_km": sat.altp * sat.radiusearthkm,
        "apogee_sgp4_km": sat.alta * sat.radiusearthkm,
        "eccentricity": sat.ecco,
        "inclination_deg": np.degrees(sat.inclo),
    }



def decay_comparison(
    mean0: MeanElements,
    epoch0,
    line1: str,
    line2: str,
    *,
    levels: Sequence[str] = tuple(ACTIVITY_LEVELS),
    perturbations: Sequence[str] = DEFAULT_PERTURBATIONS,
    spacecraft: Spacecraft | None = None,
    drag_area: float | None = None,
    fit_node: bool = True,
) -> pd.DataFrame:
    """Predicted against observed orbit after years: ``mean0`` at ``epoch0`` propagated to a TLE's epoch.

    One row per activity level (mean-element method), then the row ``observed`` from the
    TLE (:func:`tle_mean_altitudes`, the paper's convention). Columns: ``perigee_km``,
    ``apogee_km``, ``mean_altitude_km`` (``a - R_E``), their changes since ``epoch0``
    (``*_change_km``), ``eccentricity``, ``inclination_deg``, ``reentry_years``. With
    ``fit_node`` the initial node of each level is chosen so that the predicted node at the
    TLE epoch is the TLE's (two passes), i.e. the orbit keeps the real local time of its node
    over the span, which sets the solar drift of the inclination.
    """
    from .tle import parse_tle, tle_epoch

    active = _check_perturbations(perturbations)
    sc = GNB if spacecraft is None else spacecraft
    area = mean_projected_area(sc) if drag_area is None else float(drag_area)
    ep0 = timebase.to_datetime64(epoch0)
    sat = parse_tle(line1, line2)
    ep1 = timebase.to_datetime64(tle_epoch(sat))
    span = (ep1 - ep0) / np.timedelta64(1, "s")
    obs = tle_mean_altitudes(line1, line2)
    start = {"perigee_km": mean0.perigee_altitude / 1e3, "apogee_km": mean0.apogee_altitude / 1e3,
             "mean_altitude_km": (mean0.a - R_EARTH) / 1e3}
    rows = []
    for level in levels:
        density = density_model(level) if "drag" in active else None
        el0 = mean0
        for _ in range(2 if fit_node else 1):
            sol = propagate_mean(el0, np.array([0.0, span]), active, epoch=ep0, density=density,
                                 cd_area_over_mass=sc.drag_coefficient * area / sc.mass)
            if sol.reentry_t is not None:
                break
            miss = float(np.mod(sat.nodeo - sol.elements.raan[-1] + np.pi, TWO_PI) - np.pi)
            el0 = el0._replace(raan=float(el0.raan) + miss)
        if sol.reentry_t is None:
            end = MeanElements(*(float(np.asarray(x)[-1]) for x in sol.elements))
            rows.append({"case": level, "perigee_km": end.perigee_altitude / 1e3,
                         "apogee_km": end.apogee_altitude / 1e3, "mean_altitude_km": (end.a - R_EARTH) / 1e3,
                         "eccentricity": end.e, "inclination_deg": np.degrees(end.i), "reentry_years": np.nan})
        else:
            rows.append({"case": level, "perigee_km": np.nan, "apogee_km": np.nan, "mean_altitude_km": np.nan,
                         "eccentricity": np.nan, "inclination_deg": np.nan,
                         "reentry_years": sol.reentry_t / JULIAN_YEAR})
    rows.append({"case": "observed", "perigee_km": obs["perigee_km"], "apogee_km": obs["apogee_km"],
                 "mean_altitude_km": (obs["perigee_km"] + obs["apogee_km"]) / 2.0,
                 "eccentricity": obs["eccentricity"], "inclination_deg": obs["inclination_deg"],
                 "reentry_years": np.nan})
    out = pd.DataFrame(rows)
    for col in start:
        out[col.replace("_km", "_change_km")] = out[col] - start[col]
    out.attrs["span_years"] = span / JULIAN_YEAR
    return out
