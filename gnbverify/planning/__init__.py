"""Target planning on the ground: when each target can be imaged, and a schedule of the targets.

It sits between the control laws and the simulation in the data's path: it uses the roll laws
(:mod:`gnbverify.control.pointing`), the star tracker's own exclusion kernels
(:mod:`gnbverify.sensors`), the ground's orbit (:mod:`gnbverify.orbit`) and the Sun and Moon
(:mod:`gnbverify.environment`), and never imports the simulation or the execution layer.
:mod:`.observability` gives the intervals in which a target can be imaged at the attitude it
needs; :mod:`.scheduler` chooses the slots (a scenario's ``schedule: planned``).
"""

from .._lazy import lazy_exports

__getattr__, __all__ = lazy_exports(__name__, {
    "Geometry": ".observability",
    "Observability": ".observability",
    "OrbitPlan": ".scheduler",
    "Plan": ".scheduler",
    "PlannerOptions": ".scheduler",
    "Pointing": ".scheduler",
    "Slot": ".scheduler",
    "target_observability": ".observability",
    "plan_schedule": ".scheduler",
})
