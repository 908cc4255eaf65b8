"""The result of one simulated case: a time-series table, the mode transitions and provenance.

Column names carry their unit as a suffix (``_s``, ``_deg``, ``_arcsec``, ``_deg_s``, ``_Nms``,
``_Nm``, ``_Am2``; no suffix: dimensionless, boolean or a label). Angles are in degrees or
arcseconds because this table is an edge of the tool (CSV, plots, reports);
:func:`column_si_scale` converts any column back to SI.

The checks read the time series as numpy columns (:class:`TimeSeries`, ``SimResult.log``); the
pandas table (``SimResult.timeseries``) is built from them the first time something asks for it
(writing the case out, plotting it), so a case that is only checked never builds it.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import NamedTuple, TypeVar

import numpy as np
import pandas as pd

from .modes import REASON_TEXT, Mode, Reason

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


class Labels(NamedTuple):
    """A label column of the log as integer codes: ``names[code]`` is the label (mode, target,
    tracker status or estimate source name); the table shows it as a categorical column with
    ``categories`` when they are given, else as text."""

    codes: np.ndarray
    names: Mapping[int, str]
    categories: tuple[str, ...] | None = None


T = TypeVar("T")

Column = np.ndarray | Labels
"""One time-series column: a numeric or boolean array, or the codes of a label column."""


class TimeSeries:
    """The log of one case, column by column: the columns of ``SimResult.timeseries``, in its order.

    Made from the log's arrays (``columns``: name -> a :data:`Column`, or a function giving it,
    called the first time the column is read: a case's checks read a third of its columns) or
    from a table (:meth:`of_frame`: a case read back from its files, a hand-made series). The
    readers give what the table would give: ``values(name, dtype)`` is
    ``frame[name].to_numpy(dtype)`` and ``isin(name, labels)`` is
    ``frame[name].isin(labels).to_numpy()``; on the log's arrays a label test compares integer
    codes, no text, and is kept per column and labels (the checks of a case ask for the same
    modes). The arrays handed out are read-only: several checks share them.
    """

    def __init__(self, columns: Mapping[str, Column | Callable[[], Column]]):
        self._columns: dict[str, Column | Callable[[], Column]] | None = {
            name: col if callable(col) else _frozen(col) for name, col in columns.items()}
        self._frame: pd.DataFrame | None = None
        self._masks: dict[tuple, np.ndarray] = {}

    @classmethod
    def of_frame(cls, frame: pd.DataFrame) -> TimeSeries:
        """The time series of a table (every reader reads the table, which must not change
        afterwards: the label masks are kept)."""
        ts = cls({})
        ts._columns, ts._frame = None, frame
        return ts

    def _column(self, name: str) -> Column:
        col = self._columns[name]
        if callable(col):
            col = self._columns[name] = _frozen(col())
        return col

    @property
    def columns(self) -> list[str]:
        """Column names, in the table's order."""
        return list(self._frame.columns) if self._columns is None else list(self._columns)

    def __len__(self) -> int:
        if self._columns is None:
            return len(self._frame)
        if not self._columns:
            return 0
        col = self._column(next(iter(self._columns)))
        return len(col.codes if isinstance(col, Labels) else col)

    def values(self, name: str, dtype: type = float) -> np.ndarray:
        """Column ``name`` as an array of ``dtype`` (a numeric or boolean column)."""
        if self._columns is None:
            return self._frame[name].to_numpy(dtype)
        col = self._column(name)
        if isinstance(col, Labels):
            raise TypeError(f"column {name!r} holds labels: test them with isin()")
        return np.asarray(col, dtype)

    def isin(self, name: str, labels: Iterable[str]) -> np.ndarray:
        """Rows whose label in column ``name`` is one of ``labels`` (read-only)."""
        key = (name, tuple(labels))
        if key not in self._masks:
            if self._columns is None:
                mask = self._frame[name].isin(key[1]).to_numpy()
            else:
                col = self._column(name)
                mask = np.isin(col.codes, [code for code, label in col.names.items() if label in key[1]])
            self._masks[key] = read_only(mask)
        return self._masks[key]

    def labels_present(self, name: str) -> set[str]:
        """The distinct labels column ``name`` holds."""
        if self._columns is None:
            return set(self._frame[name].to_numpy())
        col = self._column(name)
        return {col.names[int(code)] for code in np.unique(col.codes)}

    @property
    def frame(self) -> pd.DataFrame:
        """The table (built on first use from the columns: labels as text, categorical where
        the :class:`Labels` name categories)."""
        if self._frame is None:
            d: dict[str, object] = {}
            for name in self._columns:
                col = self._column(name)
                if isinstance(col, Labels):
                    text = [col.names[c] for c in col.codes.tolist()]
                    d[name] = text if col.categories is None else pd.Categorical(text, categories=col.categories)
                else:
                    d[name] = col
            self._frame = pd.DataFrame(d)
        return self._frame

    def __getstate__(self) -> dict:
        # pickled as its columns, every one computed (the table and the masks are rebuilt from them)
        if self._columns is None:
            return dict(self.__dict__, _masks={})
        return dict(self.__dict__, _columns={name: self._column(name) for name in self._columns}, _frame=None,
                    _masks={})


def _frozen(col: Column) -> Column:
    return Labels(read_only(col.codes), col.names, col.categories) if isinstance(col, Labels) else read_only(col)


def read_only(a: np.ndarray) -> np.ndarray:
    """``a`` as an array that cannot be written to (a read-only view when it could be)."""
    a = np.asarray(a)
    if a.flags.writeable:
        a = a.view()
        a.flags.writeable = False
    return a


def events_frame(events: np.ndarray) -> pd.DataFrame:
    """Mode transitions (:data:`~gnbverify.simulation.closed_loop.EVENT` records) with their reasons."""
    return pd.DataFrame(
        {
            "t_s": events["t"],
            "from_mode": [Mode(int(m)).name for m in events["from_mode"]],
            "to_mode": [Mode(int(m)).name for m in events["to_mode"]],
            "reason": [REASON_TEXT[Reason(int(r))] for r in events["reason"]],
        }
    )


@dataclass(frozen=True)
class SimResult:
    """One case of one scenario.

    ``log`` is the time series (:class:`TimeSeries`, what the checks read; a table given here is
    wrapped by :meth:`TimeSeries.of_frame`), ``timeseries`` the same as a table, built on first
    use. One row per log step, the columns declared by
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

    ``events`` (the table of ``transitions``: given as
    :data:`~gnbverify.simulation.closed_loop.EVENT` records, it is built on first use) has
    columns ``t_s``, ``from_mode``, ``to_mode``, ``reason``. ``peaks`` (index: the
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
    log: TimeSeries
    transitions: pd.DataFrame | np.ndarray
    orbit_period_s: float
    peaks: pd.DataFrame = field(default_factory=pd.DataFrame)
    schedule: pd.DataFrame = field(default_factory=lambda: pd.DataFrame(
        {"target": [], "start_s": [], "imaging_start_s": [], "imaging_end_s": []}))
    parameters_drawn: dict[str, object] = field(default_factory=dict)
    parameters_built: dict[str, object] = field(default_factory=dict)
    wall_time_s: float = 0.0
    _shared: dict[Hashable, object] = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self):
        if isinstance(self.log, pd.DataFrame):
            object.__setattr__(self, "log", TimeSeries.of_frame(self.log))

    def shared(self, key: Hashable, compute: Callable[[], T]) -> T:
        """``compute()``, evaluated once for this case and ``key`` (which must name every
        parameter the value depends on besides the case): what several checks of the case ask
        for (the scheduled time after an allowance). An array is kept read-only; give other
        values immutable (a tuple). A case does not change once made (``dataclasses.replace``
        makes a new one, which shares nothing)."""
        if key not in self._shared:
            value = compute()
            self._shared[key] = read_only(value) if isinstance(value, np.ndarray) else value
        return self._shared[key]

    @cached_property
    def events(self) -> pd.DataFrame:
        """The mode transitions as a table (``t_s``, ``from_mode``, ``to_mode``, ``reason``)."""
        if isinstance(self.transitions, pd.DataFrame):
            return self.transitions
        return events_frame(self.transitions)

    def __getstate__(self) -> dict:
        state = dict(self.__dict__, _shared={})
        state.pop("events", None)  # rebuilt from the transitions
        return state

    @property
    def timeseries(self) -> pd.DataFrame:
        """The time series as a table (unit-suffixed columns; ``mode`` categorical)."""
        return self.log.frame
