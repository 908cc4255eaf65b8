"""The registry of requirement check kinds.

A check kind is one function from a :class:`~gnbverify.simulation.result.SimResult` and its
validated parameters to a per-case metric in SI units, plus one registration line that says
what the metric is (its unit kind), how it is compared with the requirement's threshold and
which time series shows it (a function of the case's log, ``result.log``: a
:class:`~gnbverify.simulation.result.TimeSeries`, read as numpy columns)::

    @check("pointing_error", PointingParams, kind="angle", compare="<", series=pointing_series)
    def pointing_error(result: SimResult, p: PointingParams) -> float: ...

The requirement YAML then names the kind (``check: pointing_error``), its parameters
(``params:``, validated against the parameter model) and a ``threshold`` whose unit must fit
``kind``. A case passes when ``metric <compare> threshold`` holds. A kind may also name
``companions``: further per-case values the report shows beside the metric (e.g. the same
statistic over TRACK alone next to the scheduled reading); they never enter the verdict.

**Which samples count, for the plots.** The report's time-series plot of a check shades the modes
its ``modes:`` parameter names (read from the parameters, no code needed; none when it reads
``during: scheduled``) and hatches each of its *windows*: a kind may name ``windows``, a function
of the case and the parameters returning ``{name: boolean array, one entry per log row}`` of the
further conditions a sample must meet to count (``{"sunlit": ...}``, the scheduled observation
time). The plot also draws the threshold when the series' unit (in brackets at the end of its
label) fits it. :meth:`CheckKind.view` gives all of it as a :class:`SeriesView`.

**Aggregate kinds.** A kind registered with ``aggregate=True`` (``lifetime``) is not evaluated on
one case: its function judges the verdicts of *other* requirements re-verified on variants of
their scenarios (:mod:`gnbverify.execution.lifetime`), so it names no series, companions nor
windows, and the harness sends it no case.
"""

from __future__ import annotations

import operator
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from pydantic import BaseModel, ConfigDict

from ..config.units import SI_UNITS

if TYPE_CHECKING:
    from ..simulation.result import TimeSeries

COMPARE = {"<": operator.lt, "<=": operator.le, ">=": operator.ge, ">": operator.gt}
"""Comparison of a case's metric with the threshold; a case passes when it holds."""


class CheckParams(BaseModel):
    """Base of every check's parameter model (unknown fields are errors; quantities in SI).

    A field's docstring (the string literal under it) is its description in ``gnbverify checks``."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True, use_attribute_docstrings=True)


class MetricUndefined(Exception):
    """The metric cannot be computed from this case (e.g. no complete orbit): the case is an ERROR."""


Series = Callable[["TimeSeries", BaseModel], tuple[np.ndarray, str]]
"""A function of the case's log (``result.log``) giving the time series that shows a check's
metric: (values in display units, label)."""

Companions = Callable[..., dict[str, float]]
"""A function giving a case's companion values (label -> SI value) for the report."""

Windows = Callable[..., dict[str, np.ndarray]]
"""A function of the case and the parameters giving the further conditions a sample must meet to
count: name -> boolean array with one entry per log row (see the module docstring)."""


def _no_companions(_result, _params) -> dict[str, float]:
    return {}


def _no_windows(_result, _params) -> dict[str, np.ndarray]:
    return {}


@dataclass(frozen=True)
class SeriesView:
    """The time series of a check on one case, with the samples that count (see the module docstring)."""

    values: np.ndarray
    label: str
    modes: dict[str, np.ndarray]
    """Mode name -> log rows in that mode, for each mode the check's ``modes:`` names."""
    windows: dict[str, np.ndarray]
    """Name -> log rows inside that further condition (the kind's ``windows``)."""


@dataclass(frozen=True)
class CheckKind:
    """A registered check kind."""

    name: str
    function: Callable[..., float]
    params: type[CheckParams]
    kind: str
    """Unit kind of the metric and threshold (a key of :data:`~gnbverify.config.units.SI_UNITS`)."""
    compare: str
    series: Series
    description: str
    companions: Companions = _no_companions
    windows: Windows = _no_windows
    aggregate: bool = False
    """Judged over other requirements' verdicts, not per case (module docstring)."""

    def evaluate(self, result, params: CheckParams) -> float:
        """The case's metric (SI)."""
        return float(self.function(result, params))

    def companion_values(self, result, params: CheckParams) -> dict[str, float]:
        """The case's companion values (label -> SI), shown beside the metric, never judged."""
        return {k: float(v) for k, v in self.companions(result, params).items()}

    def view(self, result, params: CheckParams) -> SeriesView:
        """The series of this check on a case, with the modes and windows its plot shades."""
        values, label = self.series(result.log, params)
        if getattr(params, "during", "modes") != "modes":
            modes = None
        else:
            modes = getattr(params, "mode_set", None) or getattr(params, "modes", None)
        shaded = {} if modes is None else {m: result.log.isin("mode", (m,)) for m in modes}
        windows = {str(k): np.asarray(v, bool) for k, v in self.windows(result, params).items()}
        return SeriesView(np.asarray(values, float), label, shaded, windows)

    def passes(self, metric: float, threshold: float) -> bool:
        """Whether a metric meets the threshold (NaN never does)."""
        return bool(COMPARE[self.compare](metric, threshold)) and not np.isnan(metric)

    def margin(self, metric: float, threshold: float) -> float:
        """Signed distance to the threshold, positive on the compliant side (SI)."""
        return threshold - metric if self.compare in ("<", "<=") else metric - threshold

    def worst(self, metrics: np.ndarray) -> int:
        """Index of the worst metric (largest for upper bounds, smallest for lower bounds; NaN first)."""
        m = np.asarray(metrics, float)
        if np.isnan(m).any():
            return int(np.flatnonzero(np.isnan(m))[0])
        return int(np.argmax(m) if self.compare in ("<", "<=") else np.argmin(m))


CHECKS: dict[str, CheckKind] = {}
"""Every registered check kind by name."""


def check(name: str, params: type[CheckParams], *, kind: str, compare: str, series: Series | None,
          companions: Companions = _no_companions, windows: Windows = _no_windows, aggregate: bool = False):
    """Register the decorated function as check kind ``name`` (see the module docstring)."""
    if (series is None) != aggregate:
        raise ValueError("a per-case kind names its series; an aggregate kind has none")
    if kind not in SI_UNITS:
        raise ValueError(f"unknown metric kind {kind!r}")
    if compare not in COMPARE:
        raise ValueError(f"unknown comparison {compare!r}")

    def register(function: Callable[..., float]) -> Callable[..., float]:
        if name in CHECKS:
            raise ValueError(f"check kind {name!r} registered twice")
        doc = (function.__doc__ or "").strip().split("\n\n")[0].replace("\n", " ")
        CHECKS[name] = CheckKind(name, function, params, kind, compare, series, " ".join(doc.split()), companions,
                                 windows, aggregate)
        return function

    return register
