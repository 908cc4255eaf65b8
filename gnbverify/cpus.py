"""How many processes to run by default: the CPUs this process may use. Shared by the case
backends (:mod:`gnbverify.execution.backends`) and the report's figure pool
(:mod:`gnbverify.reports.writer`), which cannot import each other's packages."""

from __future__ import annotations

import os


def default_workers() -> int:
    """The CPUs this process may run on (``os.sched_getaffinity``; ``os.cpu_count`` where it does not exist)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1
