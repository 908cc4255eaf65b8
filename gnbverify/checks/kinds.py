"""The check kinds shipped with gnbverify (each one function and one registration line).

Pointing and knowledge follow ECSS-E-ST-60-10C ("Control performance"): the absolute
performance error (APE) is the difference between the target and the actual pointing (here the
true angle between the camera boresight and the target star), the absolute knowledge error
(AKE) the difference between the actual and the estimated attitude. The standard leaves the
statistic's time window open, so a windowed statistic (``rms``) must state its ``window``.

Two readings of "while pointing" (``during``): ``modes`` takes the samples the flight software
labelled with the given modes (TRACK by default), which drops whatever it judged bad (it leaves
TRACK when its own estimate says the target is lost); ``scheduled`` takes the target slots of the
schedule, from each slot's start plus the stated ``acquisition`` allowance to its end, whatever
the software did meanwhile.

Maxima and minima are exact at the flight-software tick: the loop keeps running extremes per mode
(:attr:`SimResult.peaks`) and, for the log, the largest pointing and knowledge errors since the
previous row (``*_peak`` columns). Percentiles, RMS and windows are computed on the log (the
scenario's log step).

The checks read the log as numpy columns (``result.log``, a
:class:`~gnbverify.simulation.result.TimeSeries`); a mask several checks of a case ask for (the
modes, the scheduled time after an allowance) is computed once per case
(:meth:`~gnbverify.simulation.result.TimeSeries.isin`, :meth:`SimResult.shared`).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import pandas as pd
from pydantic import Field, model_validator

from ..config.units import Angle, AngularMomentum, Duration
from ..estimation.sources import SOURCES
from ..simulation.modes import MODES
from ..simulation.result import SimResult, TimeSeries, column_si_scale, read_only
from . import metrics
from .registry import CheckParams, MetricUndefined, check

Mode = Literal[MODES]


class _Statistic(CheckParams):
    """A temporal statistic of an error over the samples in ``modes`` or over the scheduled time."""

    statistic: Literal["max", "rms", "percentile"]
    """Temporal statistic of the error over the samples that count."""
    percentile: float | None = Field(None, gt=0.0, le=100.0)
    """The percentile, in (0, 100], for statistic ``percentile`` (and only then)."""
    window: Duration | None = None
    """RMS window length (mandatory for ``rms``: ECSS-E-ST-60-10C leaves it to the requirement)."""
    during: Literal["modes", "scheduled"] = "modes"
    """``modes``: the samples in ``modes``; ``scheduled``: each target slot from its start plus
    ``acquisition`` to its end (module docstring)."""
    modes: tuple[Mode, ...] | None = None
    """With ``during: modes`` (default TRACK)."""
    acquisition: Duration | None = None
    """With ``during: scheduled`` (mandatory): allowance from a slot's start (the switch to its
    target, by acquisition or re-pointing) before the requirement applies."""
    sources: tuple[Literal[SOURCES], ...] | None = None
    """Only samples whose attitude estimate came from these sources (default: any)."""

    @model_validator(mode="after")
    def _complete(self):
        if (self.statistic == "percentile") != (self.percentile is not None):
            raise ValueError("percentile is given exactly when statistic is 'percentile'")
        if self.statistic == "rms" and self.window is None:
            raise ValueError("statistic 'rms' is windowed: give its window length (e.g. window: '15 min')")
        if self.window is not None and (self.statistic != "rms" or self.window <= 0):
            raise ValueError("window is a positive length, used only by statistic 'rms'")
        if self.during == "scheduled":
            if self.modes is not None:
                raise ValueError("during 'scheduled' takes the schedule's time, not modes: drop 'modes'")
            if self.acquisition is None or self.acquisition < 0:
                raise ValueError("during 'scheduled' needs the acquisition allowance (e.g. acquisition: '10 min')")
        elif self.acquisition is not None:
            raise ValueError("acquisition is used only with during: scheduled")
        if self.statistic == "max" and self.sources is not None:
            raise ValueError("statistic 'max' is taken at every tick per mode; it cannot be limited to sources")
        return self

    @property
    def mode_set(self) -> tuple[str, ...]:
        return ("TRACK",) if self.modes is None else self.modes

    @property
    def reading(self) -> str:
        """How the samples were chosen, for the report."""
        if self.during == "scheduled":
            return f"scheduled time after {self.acquisition / 60:g} min acquisition"
        return "/".join(self.mode_set)


def scheduled_mask(t: np.ndarray, schedule: pd.DataFrame, acquisition: float) -> np.ndarray:
    """Samples inside a target slot of ``schedule`` (``start_s``; a slot ends at the next start, the
    last at the end of the log) at or after its start plus ``acquisition``."""
    t = np.asarray(t, float)
    starts = np.asarray(schedule["start_s"], float)
    mask = np.zeros(t.shape, bool)
    for i, t0 in enumerate(starts):
        t1 = starts[i + 1] if i + 1 < starts.size else np.inf
        mask |= (t >= t0 + acquisition - 1e-9) & (t < t1 - 1e-9)
    return mask


def _scheduled(result: SimResult, acquisition: float) -> np.ndarray:
    """:func:`scheduled_mask` of the case's log and schedule (computed once per case and allowance)."""
    return result.shared(("scheduled", acquisition),
                         lambda: scheduled_mask(result.log.values("t_s"), result.schedule, acquisition))


def _mask(result: SimResult, p: _Statistic) -> np.ndarray:
    if p.during == "scheduled":
        if result.schedule.empty:
            raise MetricUndefined("during 'scheduled' needs a scenario with targets")
        mask = _scheduled(result, p.acquisition)
    else:
        mask = result.log.isin("mode", p.mode_set)
    if p.sources is not None:
        mask = mask & result.log.isin("ad_source", p.sources)
    return mask


def _peaks(result: SimResult, modes: tuple[str, ...], column: str) -> np.ndarray:
    """The per-mode running extremes of ``column`` (:attr:`SimResult.peaks`) of those of ``modes``
    the case spent a tick in (``peaks.loc[seen, column]``; the table read once per case)."""
    index, columns, values = result.shared(("peaks",), lambda: (
        tuple(result.peaks.index), tuple(result.peaks.columns), read_only(result.peaks.to_numpy(float))))
    rows = [index.index(m) for m in modes if m in index]
    return values[rows, columns.index(column)] if rows else np.empty(0)


def _temporal(result: SimResult, column: str, p: _Statistic) -> float:
    """The statistic of ``column`` (SI) over the chosen samples (:class:`_Statistic`); inf if there
    are none (the spacecraft never reached the state in which the requirement applies).

    ``max`` is exact at the tick: over modes, the per-mode running maxima
    (:attr:`SimResult.peaks`); over the scheduled time, the log's peak-hold column (a row holds the
    ticks since the previous row, so a slot's maximum may include up to one log step before the
    allowance ends: conservative by at most one log step)."""
    if p.statistic == "max" and p.during == "modes":
        peak = _peaks(result, p.mode_set, column)
        if not peak.size:
            return float("inf")
        return float(np.max(peak) * column_si_scale(column))
    mask = _mask(result, p)
    if not mask.any():
        return float("inf")
    name = column.replace("_deg", "_peak_deg").replace("_arcsec", "_peak_arcsec") if p.statistic == "max" else column
    x = result.log.values(name) * column_si_scale(name)
    counted = x[mask]
    if np.isnan(counted).any():
        raise MetricUndefined(f"{name} is NaN in the {p.reading}")
    if p.statistic == "max":
        return float(np.max(counted))
    if p.statistic == "percentile":
        return float(np.percentile(counted, p.percentile))
    return metrics.windowed_rms(result.log.values("t_s"), x, mask, p.window)


def track_only(evaluate):
    """The companion of a statistic read over the scheduled time: the same statistic over TRACK
    alone (what the flight software itself labelled on target), for the report."""

    def companion(result: SimResult, p: _Statistic) -> dict[str, float]:
        if p.during != "scheduled":
            return {}
        return {"TRACK only": evaluate(result, p.model_copy(update={"during": "modes", "acquisition": None}))}

    return companion


def _statistic_windows(result: SimResult, p: _Statistic) -> dict[str, np.ndarray]:
    """The plot's windows of a statistic: the scheduled time it reads (``during: scheduled``) and
    the attitude sources it is limited to (the modes it reads are shaded from ``modes``)."""
    out = {}
    if p.during == "scheduled" and not result.schedule.empty:
        out[f"scheduled, after {p.acquisition / 60:g} min acquisition"] = _scheduled(result, p.acquisition)
    if p.sources is not None:
        out[f"estimate from {'/'.join(p.sources)}"] = result.log.isin("ad_source", p.sources)
    return out


def _column_series(column: str, label: str):
    def series(log: TimeSeries, _p: CheckParams) -> tuple[np.ndarray, str]:
        return log.values(column), label

    return series


class PointingParams(_Statistic):
    pass


def _pointing(result: SimResult, p: PointingParams) -> float:
    return _temporal(result, "pointing_error_deg", p)


@check("pointing_error", PointingParams, kind="angle", compare="<",
       series=_column_series("pointing_error_peak_deg", "pointing error (APE, largest since the previous row) [deg]"),
       companions=track_only(_pointing), windows=_statistic_windows)
def pointing_error(result: SimResult, p: PointingParams) -> float:
    """Absolute performance error (APE): statistic of the true boresight-to-target angle over the
    samples in ``modes`` (default TRACK) or over the scheduled time; inf if there is none."""
    return _pointing(result, p)


_KNOWLEDGE_COLUMNS = {
    "total": "knowledge_error_arcsec",
    "cross_boresight": "knowledge_cross_arcsec",
    "about_boresight": "knowledge_about_arcsec",
}


class KnowledgeParams(_Statistic):
    component: Literal["total", "cross_boresight", "about_boresight"] = "total"
    """Which part of the attitude error: the whole rotation, the camera boresight direction, or
    the rotation about the boresight."""

    @model_validator(mode="after")
    def _max_of_total(self):
        if self.statistic == "max" and self.component != "total":
            raise ValueError("statistic 'max' is kept at every tick for the total knowledge error only")
        return self


def _knowledge_series(log: TimeSeries, p: KnowledgeParams) -> tuple[np.ndarray, str]:
    col = _KNOWLEDGE_COLUMNS[p.component]
    return log.values(col), f"knowledge error (AKE, {p.component.replace('_', ' ')}) [arcsec]"


def _knowledge(result: SimResult, p: KnowledgeParams) -> float:
    return _temporal(result, _KNOWLEDGE_COLUMNS[p.component], p)


@check("knowledge_error", KnowledgeParams, kind="angle", compare="<", series=_knowledge_series,
       companions=track_only(_knowledge), windows=_statistic_windows)
def knowledge_error(result: SimResult, p: KnowledgeParams) -> float:
    """Absolute knowledge error (AKE): statistic of the true-vs-estimated attitude angle (total,
    boresight direction, or about the boresight) over the samples in ``modes`` or over the
    scheduled time; inf if none."""
    return _knowledge(result, p)


class WindowParams(CheckParams):
    pointing_bound: Angle
    """The boresight error under which the camera images the target."""
    start: Duration = "0 s"
    """Orbits are counted from this time (e.g. after the first acquisition)."""
    target: str | None = None
    """Only windows on this target (default: whichever target is scheduled)."""


def _imaging(log: TimeSeries, p: WindowParams) -> np.ndarray:
    """Samples where the camera images: the target observable, the boresight error under the
    bound, and the attitude known from the star tracker."""
    ok = (
        log.values("target_visible", bool)
        & (np.radians(log.values("pointing_error_deg")) < p.pointing_bound)
        & log.isin("ad_source", ("QUEST",))
    )
    if getattr(p, "target", None) is not None:
        ok = ok & log.isin("target", (p.target,))
    return ok


def _imaging_series(log: TimeSeries, p: WindowParams) -> tuple[np.ndarray, str]:
    return _imaging(log, p).astype(float), "imaging possible (1) or not (0)"


@check("continuous_window", WindowParams, kind="time", compare=">=", series=_imaging_series)
def continuous_window(result: SimResult, p: WindowParams) -> float:
    """Shortest, over the complete orbits after ``start``, of the longest continuous imaging
    interval (target observable, boresight error under ``pointing_bound``, attitude from the star
    tracker) that *starts* in the orbit. A window counts wholly for the orbit it starts in, so one
    that straddles an orbit boundary is not cut there (:func:`metrics.window_lengths_per_orbit`)."""
    per_orbit = metrics.longest_window_per_orbit(result.log.values("t_s"), _imaging(result.log, p),
                                                 result.orbit_period_s, p.start)
    if per_orbit.size == 0:
        raise MetricUndefined(f"no complete orbit after {p.start:g} s in the log")
    return float(per_orbit.min())


class TargetsParams(CheckParams):
    pointing_bound: Angle
    """The boresight error under which the camera images the target."""
    min_window: Duration
    """A target counts as served in an orbit when imaged continuously for at least this long."""
    start: Duration = "0 s"
    """Orbits are counted from this time."""


@check("targets_per_orbit", TargetsParams, kind="dimensionless", compare=">=", series=_imaging_series)
def targets_per_orbit(result: SimResult, p: TargetsParams) -> float:
    """Smallest, over the complete orbits after ``start``, number of distinct targets each imaged
    continuously for at least ``min_window`` in a window that starts in the orbit (as in
    ``continuous_window``: a window counts wholly for the orbit it starts in)."""
    log = result.log
    t = log.values("t_s")
    ok = _imaging(log, p)
    per_target = {n: metrics.longest_window_per_orbit(t, ok & log.isin("target", (n,)), result.orbit_period_s, p.start)
                  for n in log.labels_present("target") - {""}}
    n_orbits = len(metrics.orbit_slices(t, result.orbit_period_s, p.start))
    if n_orbits == 0:
        raise MetricUndefined(f"no complete orbit after {p.start:g} s in the log")
    served = np.zeros(n_orbits)
    for longest in per_target.values():
        served += longest >= p.min_window
    return float(served.min())


class DetumbleParams(CheckParams):
    momentum_max: AngularMomentum
    """Body angular momentum the wheels can absorb (the detumbled state)."""


def _settled(result: SimResult, p: DetumbleParams) -> dict[str, np.ndarray]:
    return {f"|H| <= {p.momentum_max * 1e3:g} mNms": result.log.values("h_body_Nms") <= p.momentum_max}


@check("detumble_time", DetumbleParams, kind="time", compare="<=",
       series=_column_series("h_body_Nms", "body angular momentum |J w + A h| [N m s]"), windows=_settled)
def detumble_time(result: SimResult, p: DetumbleParams) -> float:
    """Time from the start after which the total body angular momentum stays at or below
    ``momentum_max`` to the end of the run; inf if the run ends above it."""
    return metrics.first_time_settled(result.log.values("t_s"), result.log.values("h_body_Nms"), p.momentum_max)


class PeakParams(CheckParams):
    modes: tuple[Mode, ...] = MODES
    """Modes in which the peak is taken (default: all)."""


def _peak(result: SimResult, column: str, modes: tuple[str, ...]) -> float:
    """The largest per-mode running maximum of ``column`` over ``modes`` (SI; every tick)."""
    peak = _peaks(result, modes, column)
    if not peak.size:
        raise MetricUndefined(f"no tick in modes {'/'.join(modes)}")
    return float(_skipna(np.max, peak) * column_si_scale(column))


def _skipna(reduce, x: np.ndarray) -> float:
    """``reduce`` over the values of ``x`` that are not NaN (NaN if there are none), as pandas' ``max``/``min``."""
    x = x[~np.isnan(x)]
    return reduce(x) if x.size else np.nan


def _peak_series(prefix: str, suffix: str, label: str):
    def series(log: TimeSeries, _p: CheckParams) -> tuple[np.ndarray, str]:
        cols = [c for c in log.columns if c.startswith(prefix) and c.endswith(suffix)]
        x = np.empty((len(log), len(cols)))
        for j, c in enumerate(cols):
            x[:, j] = log.values(c)
        return np.max(np.abs(x), axis=1), label

    return series


@check("wheel_momentum_peak", PeakParams, kind="angular_momentum", compare="<",
       series=_column_series("h_wheel_max_Nms", "largest wheel momentum [N m s]"))
def wheel_momentum_peak(result: SimResult, p: PeakParams) -> float:
    """Largest wheel momentum magnitude at any tick in ``modes``. The truth model stops a wheel at
    its capacity, so reaching the threshold (compare ``<``) means the wheel saturated."""
    return _peak(result, "wheel_momentum_Nms", p.modes)


@check("wheel_torque_peak", PeakParams, kind="torque", compare="<",
       series=_peak_series("wheel_torque_", "_Nm", "largest wheel torque applied [N m]"))
def wheel_torque_peak(result: SimResult, p: PeakParams) -> float:
    """Largest wheel torque the control law commanded at any tick in ``modes``, before the truth
    model's torque limit: reaching the limit (compare ``<``) means the law asked for more than the
    wheel gives."""
    return _peak(result, "wheel_torque_demand_Nm", p.modes)


@check("dipole_peak", PeakParams, kind="dipole", compare="<=",
       series=_peak_series("dipole_demand_", "_Am2", "largest dipole demand of the control law [A m^2]"))
def dipole_peak(result: SimResult, p: PeakParams) -> float:
    """Largest magnetorquer dipole component the control laws demanded at any tick in ``modes``,
    before any limit (so a law that asks for more than the torquers give is seen). Bang-bang
    detumbling asks for the limit by design, hence compare ``<=``."""
    return _peak(result, "dipole_demand_Am2", p.modes)


class SunAngleParams(CheckParams):
    modes: tuple[Mode, ...] = ("ACQUIRE", "TRACK", "REPOINT")
    """Modes in which the control chooses the attitude (every slew and the tracking; not
    DETUMBLE nor SAFE_HOLD, where it is not controlled)."""
    sunlit_only: bool = True
    """Only ticks with any part of the Sun's disc visible (in the Earth's full shadow the Sun
    cannot blind the tracker; in penumbra it can)."""


def _sunlit(result: SimResult, p: SunAngleParams) -> dict[str, np.ndarray]:
    return {"sunlit": result.log.values("illumination") > 0.0} if p.sunlit_only else {}


@check("star_tracker_sun_angle", SunAngleParams, kind="angle", compare=">=",
       series=_column_series("st_sun_angle_deg", "star-tracker boresight to Sun [deg]"), windows=_sunlit)
def star_tracker_sun_angle(result: SimResult, p: SunAngleParams) -> float:
    """Smallest angle between the star-tracker boresight and the Sun at any tick in ``modes``
    (sunlit ticks only by default)."""
    column = "st_sun_angle_sunlit_deg" if p.sunlit_only else "st_sun_angle_deg"
    peak = _peaks(result, p.modes, column)
    if not peak.size:
        raise MetricUndefined(f"no tick in modes {'/'.join(p.modes)}")
    return float(_skipna(np.min, peak) * column_si_scale(column))
