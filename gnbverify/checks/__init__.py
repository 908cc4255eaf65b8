"""Requirement checks: a registry of check kinds, each a function from a simulated case to a metric.

See :mod:`gnbverify.checks.registry` for how to add a kind, :mod:`gnbverify.checks.kinds`
for the shipped ones and :mod:`gnbverify.checks.requirement` for the requirement YAML that maps
each requirement to a check.
"""

from . import kinds  # noqa: F401  (registers the shipped check kinds)
from . import lifetime  # noqa: F401  (registers the aggregate kind 'lifetime')
from .registry import CHECKS, CheckKind, CheckParams, MetricUndefined, SeriesView, check

__all__ = ["CHECKS", "CheckKind", "CheckParams", "MetricUndefined", "SeriesView", "check"]
