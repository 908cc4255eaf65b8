"""The result of one simulated case: a time-series table, the mode transitions and provenance.

Column names carry their unit as a suffix (``_s``, ``_deg``, ``_arcsec``, ``_deg_s``, ``_Nms``,
``_Nm``, ``_Am2``; no suffix: dimensionless, boolean or a label). Angles are in degrees or
arcseconds because this table is an edge of the tool (CSV, plots, reports);
:func:`column_si_scale` converts any column back to SI.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

SI_PER_UNIT = {
    "arcsec": np.pi / (180.0 * 3600.0),
    "deg_s": np.pi / 180.0,
    "deg": np.pi / 180.0,
    "Nms": 1.0,
    "Nm": 1.0,
    "Am2": 1.0,
    "uT": 1e-6,
    "s": 1.0,
}
"""Size of each column unit suffix in SI (rad, rad/s, N m s, N m, A m^2, T, s)."""


def column_si_scale(name: str) -> float:
    """Factor that converts column ``name`` to SI (rad, rad/s, s, ...), from its unit suffix."""
    for unit in sorted(SI_PER_UNIT, key=len, reverse=True):
        if name.endswith("_" + unit):
            return SI_PER_UNIT[unit]
    return 1.0


@dataclass(frozen=True)
class SimResult:
    """One case of one scenario.

    ``timeseries`` (one row per log step) has the columns declared by
    :data:`gnbverify.simulation.closed_loop.LOG_FIELDS`:

    * ``t_s``; ``mode`` (a :class:`~gnbverify.simulation.modes.Mode` name); ``target`` (name, "" in detumbling);
    * ``q_true_1..4``, ``q_est_1..4`` (scalar-last, ECI to body);
    * ``omega_true_{x,y,z}_deg_s``, ``omega_est_{x,y,z}_deg_s``, ``rate_true_deg_s`` (norm);
    * ``pointing_error_deg``: angle between the camera boresight and the target (truth);
    * ``attitude_error_deg``: the paper's eq. (pointingerror), rotation angle of ``A A_d^T``;
    * ``knowledge_error_arcsec`` (true vs estimated attitude, total angle), split into
      ``knowledge_cross_arcsec`` (boresight direction error) and ``knowledge_about_arcsec``
      (rotation about the boresight);
    * ``h_wheel_{1..N}_Nms``, ``wheel_torque_{1..N}_Nm`` (applied, after limits),
      ``h_body_Nms`` (|J omega + A h|, total body-frame momentum), ``h_wheel_max_Nms``
      (largest wheel momentum magnitude);
    * ``dipole_{x,y,z}_Am2`` (applied), ``control_torque_{x,y,z}_Nm`` (commanded),
      ``torque_{gg,drag,srp,mag}_{x,y,z}_Nm`` (disturbances), ``b_field_uT`` (|B|);
    * ``eclipse`` (bool), ``illumination``, ``sun_valid`` (a sun sensor sees the Sun),
      ``st_status`` (star-tracker status name, "OK" when it outputs), ``ad_source`` (TRIAD /
      QUEST / PROPAGATED / NONE), ``target_visible`` (bool), ``st_sun_angle_deg`` (star-tracker
      boresight to Sun), ``camera_sun_angle_deg``.

    ``events`` has columns ``t_s``, ``from_mode``, ``to_mode``, ``reason``. ``peaks`` (index: the
    modes the case spent at least one tick in) holds the running extremes over *every* tick of each
    mode (:data:`gnbverify.simulation.closed_loop.PEAKS`): ``ticks``, ``wheel_momentum_Nms``,
    ``wheel_torque_demand_Nm``, ``dipole_demand_Am2``, ``dipole_Am2``, ``pointing_error_deg``,
    ``knowledge_error_arcsec``, ``st_sun_angle_deg``, ``st_sun_angle_sunlit_deg``. ``schedule``
    lists the target slots (``target``, ``start_s``; a slot ends where the next starts; a target may
    have several slots) with the planned imaging window (``imaging_start_s``, ``imaging_end_s``; NaN
    unless the scenario's schedule is ``planned``).
    ``parameters_drawn`` / ``parameters_built`` map dispersible parameter paths (e.g.
    ``"initial.rate"``) to the values requested and the values read back from the model that
    was actually built (SI).
    """

    scenario_id: str
    case: int
    seed: int
    timeseries: pd.DataFrame
    events: pd.DataFrame
    orbit_period_s: float
    peaks: pd.DataFrame = field(default_factory=pd.DataFrame)
    schedule: pd.DataFrame = field(default_factory=lambda: pd.DataFrame(
        {"target": [], "start_s": [], "imaging_start_s": [], "imaging_end_s": []}))
    parameters_drawn: dict[str, object] = field(default_factory=dict)
    parameters_built: dict[str, object] = field(default_factory=dict)
    wall_time_s: float = 0.0
