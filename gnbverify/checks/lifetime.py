"""The aggregate check kind ``lifetime``: requirements re-verified at epochs across the mission life.

A ``lifetime`` requirement names the requirements it re-verifies (``requirements:``) and the
scenarios they run on; its threshold is the life to verify (``2 year``). The harness
(:mod:`gnbverify.execution.lifetime`) samples epochs over ``[0, threshold]`` (every ``step``,
plus the days of extreme beta angle and longest eclipse of the propagated orbit), re-runs the
named requirements' scenarios at each epoch from the long-term propagated orbit and judges each
requirement there with its own criterion. An epoch passes when every re-verified requirement
does not FAIL there (PASS or INCONCLUSIVE), it gave no ERROR, and the momentum budget of that
epoch holds; the mean perigee must stay above ``altitude_min`` over the life at
``altitude_activity``. The metric is the *verified life*: the mission time of the last epoch
before the first one that does not pass (the whole span when none fails), cut at the day the
perigee first falls below ``altitude_min``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from ..config.units import Duration, Length
from ..constants import JULIAN_YEAR
from .registry import CheckParams, check

Activity = Literal["low", "nominal", "high"]

MONTH = JULIAN_YEAR / 12.0
"""A month of the life: a twelfth of a Julian year, as pint's ``month`` [s]."""


class LifetimeParams(CheckParams):
    requirements: tuple[str, ...] = Field(min_length=1)
    """The requirements re-verified at every epoch (their scenarios must be among this one's)."""
    step_quick: Duration = "3 month"
    """Epoch spacing in profile ``quick`` (from mission time 0 to the threshold)."""
    step_full: Duration = "1 month"
    """Epoch spacing in profile ``full``."""
    extremes: bool = True
    """Also the days of the largest and smallest beta angle, smallest |beta| and longest eclipse."""
    cases_quick: int = Field(1, ge=1)
    """Monte Carlo cases per scenario and epoch in profile ``quick`` (at most the scenario's own count)."""
    cases_full: int = Field(8, ge=1)
    """Monte Carlo cases per scenario and epoch in profile ``full`` (at most the scenario's own count)."""
    activity: Activity = "nominal"
    """Solar activity of the long-term orbit the epochs start from."""
    altitude_min: Length
    """The lowest mean perigee altitude allowed over the life."""
    altitude_activity: Activity = "high"
    """Solar activity of the altitude budget."""

    @model_validator(mode="after")
    def _positive(self):
        if not (self.step_quick > 0 and self.step_full > 0):
            raise ValueError("step_quick and step_full are positive durations (e.g. '1 month')")
        if len(set(self.requirements)) != len(self.requirements):
            raise ValueError("requirements lists each requirement once")
        return self

    def step(self, profile: str) -> float:
        return self.step_quick if profile == "quick" else self.step_full

    def cases(self, profile: str) -> int:
        return self.cases_quick if profile == "quick" else self.cases_full


@dataclass(frozen=True)
class LifeEvidence:
    """What a ``lifetime`` requirement is judged on (built by :mod:`gnbverify.execution.lifetime`)."""

    t_s: np.ndarray
    """Mission time of each sampled epoch [s], increasing."""
    passed: np.ndarray
    """Whether each epoch passes (module docstring)."""
    span_s: float
    """The life to verify (the threshold) [s]."""
    altitude_below_s: float | None
    """Mission time the mean perigee first falls below ``altitude_min`` (None: never in the span)."""


@check("lifetime", LifetimeParams, kind="time", compare=">=", series=None, aggregate=True)
def lifetime(evidence: LifeEvidence, _p: LifetimeParams) -> float:
    """Verified life: the mission time of the last sampled epoch before the first one at which a
    re-verified requirement fails (or errs) or the momentum budget does not hold, the whole span
    when none does, cut at the day the mean perigee falls below ``altitude_min``. The epochs run
    the named requirements' scenarios from the long-term propagated orbit of that date (README,
    "Verification across the life")."""
    t = np.asarray(evidence.t_s, float)
    ok = np.asarray(evidence.passed, bool)
    if not ok.all():
        first = int(np.flatnonzero(~ok)[0])
        life = float(t[first - 1]) if first > 0 else 0.0
    else:
        life = float(evidence.span_s)
    if evidence.altitude_below_s is not None:
        life = min(life, float(evidence.altitude_below_s))
    return life
