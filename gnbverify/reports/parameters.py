"""The parameters each case was given, as an engineer reads them: one column per drawn component,
in the unit its dispersion was written in, plus a few derived quantities.

* **Drawn components**: ``initial.rate.0 [deg/s]`` ... (a vector's components by index, as a sweep
  path addresses them; a quaternion's four components scalar-last), in the unit of the first
  quantity in the dispersion's YAML (``sigma: 1 mm`` -> mm), SI when it gives none.
* **Derived**: the local time of the ascending node (``ltan [h]``, against the mean Sun) and the
  beta angle (``beta [deg]``, the Sun's elevation above the orbit plane) at the epoch, from the
  built orbit (:func:`gnbverify.orbit.geometry.ltan_hours`, :func:`~gnbverify.orbit.geometry.beta_angle`)
  when the sweep varies the orbit or the epoch; the magnitude of each drawn 3-vector
  (``|initial.rate| [deg/s]``).

A parameter is *circular* (its period given) when it is an angle drawn uniformly over a whole
turn, and so is the LTAN of a node drawn that way: the failure drivers then look for an arc, not
a threshold (:mod:`gnbverify.reports.drivers`). The scenario/grid group of each case is one more,
categorical, parameter (:func:`group_parameter`), for requirements checked on several.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..config.sweep import EPOCH_KIND, epoch_from_seconds, epoch_seconds, resolve_path
from ..config.units import SI_UNITS, UnitError, to_si

_QUANTITY_KEYS = ("sigma", "low", "high", "half_width", "magnitude", "mean", "clip")


@dataclass(frozen=True)
class Parameter:
    """One parameter across the cases of a run (values in ``unit``; NaN where a case lacks it)."""

    name: str
    """Sweep path (``orbit.raan``, ``initial.rate.2``) or derived name (``ltan``, ``|initial.rate|``)."""
    unit: str
    values: np.ndarray
    source: str
    """``drawn`` or ``derived``."""
    period: float | None = None
    """The period in ``unit`` of a circular parameter (360 for degrees), else None."""
    categories: tuple[str, ...] | None = None
    """For a categorical parameter (the scenario/grid group), the category of each code in ``values``."""

    @property
    def label(self) -> str:
        return f"{self.name} [{self.unit}]" if self.unit else self.name

    @property
    def column(self) -> str:
        """Its column in ``cases.csv``."""
        return f"{self.source}:{self.label}"


def _unit_of(text: object, kind: str) -> tuple[str, float] | None:
    """(unit as written, SI size of one unit) of a YAML quantity string, or None."""
    if not isinstance(text, str):
        return None
    m = re.match(r"^\s*[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?\s*(.+?)\s*$", text)
    if m is None:
        return None
    try:
        return m.group(1), to_si(f"1 {m.group(1)}", kind)
    except UnitError:
        return None


def display_unit(raw_dispersion: Mapping, kind: str) -> tuple[str, float]:
    """(unit, SI size of one unit) the drawn values of a dispersion are shown in: the unit of the
    first quantity written in its YAML, else the kind's SI unit ("" for a plain number)."""
    for key in _QUANTITY_KEYS:
        value = raw_dispersion.get(key)
        for v in value if isinstance(value, (list, tuple)) else [value]:
            found = _unit_of(v, kind)
            if found is not None:
                return found
    return ("", 1.0) if kind == "dimensionless" else (SI_UNITS[kind].replace("*", " ").replace("**", "^"), 1.0)


def _dispersions(source) -> list[tuple[object, Mapping]]:
    """(validated dispersion, its raw YAML mapping) of a scenario source."""
    sweep = source.scenario.sweep
    if sweep is None or sweep.monte_carlo is None:
        return []
    raw = source.raw.get("sweep", {}).get("monte_carlo", {}).get("dispersions", [])
    return [(d, raw[j] if j < len(raw) and isinstance(raw[j], Mapping) else {})
            for j, d in enumerate(sweep.monte_carlo.dispersions)]


def _full_turn(d) -> bool:
    return (d.distribution == "uniform" and d.low is not None and d.high is not None
            and d.high - d.low >= 2 * math.pi - 1e-9 and resolve_path(d.path).kind == "angle")


def _epoch(outcome, source):
    """The case's epoch: drawn (a Monte Carlo date), from its grid point, or the scenario's."""
    if "epoch" in outcome.spec.drawn:  # as the case's scenario takes it (execution.scenarios)
        return epoch_from_seconds(outcome.spec.drawn["epoch"])
    if "epoch" not in outcome.spec.grid_values:
        return source.scenario.epoch
    from ..execution.plan import case_scenario

    return case_scenario(source, outcome.spec).epoch


def _drawn_columns(source) -> list[tuple[object, object, str, float, float | None]]:
    """(dispersion, its path's field spec, display unit, its SI size, period or None) of each
    dispersion of a scenario source: the same for all its cases."""
    out = []
    for d, raw in _dispersions(source):
        spec = resolve_path(d.path)
        unit, scale = ("day", 86400.0) if spec.kind == EPOCH_KIND else display_unit(raw, spec.kind)
        out.append((d, spec, unit, scale, 2 * math.pi / scale if _full_turn(d) else None))
    return out


def case_parameters(outcomes: Sequence, sources: Mapping) -> list[Parameter]:
    """Every drawn component and derived quantity over ``outcomes`` (:class:`~gnbverify.execution.runner.CaseOutcome`),
    in the order the scenarios list their dispersions; ``sources`` maps scenario ids to their
    :class:`~gnbverify.execution.scenarios.ScenarioSource`."""
    n = len(outcomes)
    columns: dict[tuple[str, str], dict] = {}

    def put(source: str, name: str, unit: str, k: int, value: float, period: float | None = None) -> None:
        col = columns.get((source, name))
        if col is None:
            col = columns[(source, name)] = {"unit": unit, "values": np.full(n, np.nan), "period": period}
        col["values"][k] = value

    drawn_columns: dict[str, tuple[list, bool]] = {}  # per scenario: its drawn columns, its node drawn over a turn
    nodes: dict[object, tuple] = {}  # epoch -> the cases' rows, their nodes, the Sun (the LTAN below)
    for k, o in enumerate(outcomes):
        src = sources.get(o.spec.scenario_id)
        if src is None:
            continue
        if o.spec.scenario_id not in drawn_columns:
            cols = _drawn_columns(src)
            circular = any(d.path == "orbit.raan" and period is not None for d, *_, period in cols)
            drawn_columns[o.spec.scenario_id] = (cols, circular)
        cols, circular = drawn_columns[o.spec.scenario_id]
        for d, spec, unit, scale, period in cols:
            if d.path not in o.spec.drawn:
                continue
            if spec.kind == EPOCH_KIND:  # a drawn date: days from the scenario's own epoch
                offset = float(o.spec.drawn[d.path]) - epoch_seconds(src.scenario.epoch)
                put("drawn", f"{d.path} - scenario epoch", unit, k, offset / scale)
                continue
            value = np.asarray(o.spec.drawn[d.path], float) / scale
            if value.ndim == 0:
                put("drawn", d.path, unit, k, float(value), period)
                continue
            for idx in np.ndindex(value.shape):  # a drawn tensor (the inertia): its upper triangle
                if value.ndim == 1 or idx[0] <= idx[1]:
                    put("drawn", f"{d.path}.{'.'.join(map(str, idx))}", unit, k, float(value[idx]))
            if value.size == 3 and d.distribution != "uniform_rotation":
                put("derived", f"|{d.path}|", unit, k, float(np.linalg.norm(value)))
        _put_orbit_geometry(o, src, k, put, nodes, circular)
    if nodes:
        from ..orbit.geometry import ltan_hours

        ltan = columns[("derived", "ltan")]["values"]
        for epoch, (rows, raan, _) in nodes.items():  # one mean Sun per epoch; elementwise the same arithmetic
            ltan[rows] = ltan_hours(np.array(raan), epoch)
    return [Parameter(name, c["unit"], c["values"], source, c["period"]) for (source, name), c in columns.items()]


def _put_orbit_geometry(outcome, source, k: int, put, nodes: dict, circular: bool) -> None:
    """LTAN and beta angle at the epoch, when the case's sweep varies the orbit or the epoch (the
    LTAN's value is left to the caller: ``nodes[epoch]`` collects the case's row and node);
    ``circular``: the node is drawn over a whole turn."""
    spec = outcome.spec
    varied = [p for p in (*spec.drawn, *spec.grid_values) if p.startswith("orbit.") or p == "epoch"]
    if not varied:
        return
    built = outcome.built
    raan = built.get("orbit.raan", spec.drawn.get("orbit.raan"))
    inc = built.get("orbit.inclination")
    if raan is None or inc is None:
        return
    from ..orbit.geometry import beta_angle

    epoch = _epoch(outcome, source)
    if epoch not in nodes:
        from ..environment.ephemeris import sun_position_eci

        nodes[epoch] = ([], [], sun_position_eci(epoch))
    rows, raans, sun = nodes[epoch]
    rows.append(k)
    raans.append(float(raan))
    put("derived", "ltan", "h", k, np.nan, 24.0 if circular else None)
    put("derived", "beta", "deg", k, math.degrees(float(beta_angle(float(inc), float(raan), sun))))


def group_parameter(outcomes: Sequence, labels: Mapping[str, str]) -> Parameter:
    """The scenario/grid group of each case as a categorical parameter (``labels``: group -> its label)."""
    groups = list(dict.fromkeys(o.spec.group for o in outcomes))
    codes = np.array([groups.index(o.spec.group) for o in outcomes], float)
    return Parameter("scenario/grid group", "", codes, "case", categories=tuple(labels.get(g, g) for g in groups))
