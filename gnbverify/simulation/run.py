"""``simulate(scenario, case)``: run one case of a scenario through the compiled closed loop."""

from __future__ import annotations

import time

import numpy as np
import pandas as pd
from tqdm import tqdm

from . import closed_loop as cl
from .build import MAX_EVENTS, CaseModel, build_case, built_parameters
from .flight_software import COMMANDS, initial_state, new_work
from .modes import Mode
from .result import SI_PER_UNIT, SimResult, TimeSeries

_CHUNK_TICKS = 3600


def run_case(case: CaseModel, progress: bool = False) -> tuple[np.ndarray, np.ndarray, int, np.ndarray]:
    """Run the compiled loop over the whole case; returns (log rows, events, event count, the
    per-mode running extremes :data:`~gnbverify.simulation.closed_loop.PEAKS`)."""
    state = case.state0.copy()
    fsw = cl.FlightSoftware(case.fsw, case.onboard, initial_state(case.initial_mode, case.initial_target),
                            np.zeros(1, dtype=COMMANDS), new_work())
    n_rows = (case.n_ticks + case.log_every - 1) // case.log_every
    log = cl.Log(np.zeros(n_rows, dtype=cl.LOG_ROW), np.zeros(MAX_EVENTS, dtype=cl.EVENT),
                 np.zeros(1, dtype=cl.COUNTS), case.log_every, cl.new_peaks(), np.zeros(1, dtype=cl.HOLD))
    bar = tqdm(total=case.n_ticks, unit="tick", disable=not progress, desc=case.scenario.id, leave=False)
    for k0 in range(0, case.n_ticks, _CHUNK_TICKS):
        k1 = min(case.n_ticks, k0 + _CHUNK_TICKS)
        cl.run_closed_loop_nb(state, case.truth, case.sensors, case.noise, fsw, case.mission, log, k0, k1)
        bar.update(k1 - k0)
    bar.close()
    counts = log.counts[0]
    return log.rows[: counts["rows"]], log.events[: min(counts["events"], MAX_EVENTS)], int(counts["events"]), log.peaks


def timeseries_log(case: CaseModel, rows: np.ndarray) -> TimeSeries:
    """The log as time-series columns with unit-suffixed names
    (:data:`~gnbverify.simulation.closed_loop.LOG_FIELDS`); its table shows ``mode`` as a categorical."""
    return TimeSeries(cl.timeseries_columns(rows, int(case.truth.params["n_wheels"]), list(case.slot_names)))


PEAK_COLUMNS = {
    "wheel_momentum": "wheel_momentum_Nms",
    "wheel_torque_demand": "wheel_torque_demand_Nm",
    "dipole_demand": "dipole_demand_Am2",
    "dipole": "dipole_Am2",
    "pointing_error": "pointing_error_deg",
    "knowledge_error": "knowledge_error_arcsec",
    "st_sun_angle": "st_sun_angle_deg",
    "st_sun_angle_sunlit": "st_sun_angle_sunlit_deg",
}
"""Columns of :attr:`SimResult.peaks` for the fields of :data:`~gnbverify.simulation.closed_loop.PEAKS`."""


def peaks_frame(peaks: np.ndarray) -> pd.DataFrame:
    """Per-mode running extremes, one row per mode that saw at least one tick (unit-suffixed columns)."""
    seen = peaks["ticks"] > 0
    d = {"ticks": peaks["ticks"][seen]}
    for name, col in PEAK_COLUMNS.items():
        d[col] = peaks[name][seen] / SI_PER_UNIT[col.rsplit("_", 1)[1]]
    return pd.DataFrame(d, index=pd.Index([Mode(k).name for k in np.flatnonzero(seen)], name="mode"))


def schedule_frame(case: CaseModel) -> pd.DataFrame:
    """The target slots: name, start [s] (each slot ends where the next starts, the last at the end)
    and, for a planned schedule, the planned imaging window [s] (NaN for a fixed schedule)."""
    n = len(case.slot_names)
    if case.plan is None:
        window = np.full((2, n), np.nan)
    else:
        window = np.array([[s.imaging_start for s in case.plan.slots], [s.imaging_end for s in case.plan.slots]])
    return pd.DataFrame({"target": list(case.slot_names), "start_s": np.asarray(case.fsw.target_start, float),
                         "imaging_start_s": window[0], "imaging_end_s": window[1]})


def simulate(scenario, case: int = 0, seed: int | None = None, *, progress: bool = False) -> SimResult:
    """Simulate one case of ``scenario`` (a :class:`~gnbverify.config.scenario.Scenario`).

    ``seed`` drives every random stream of the case (sensor biases, misalignments, noise); by
    default it is the case index. The scenario must already carry any dispersed values (the
    sweep layer applies them).
    """
    seed = case if seed is None else int(seed)
    wall = time.perf_counter()
    model = build_case(scenario, seed)
    rows, events, n_ev, peaks = run_case(model, progress=progress)
    if n_ev > MAX_EVENTS:
        raise RuntimeError(f"{scenario.id}: more than {MAX_EVENTS} mode transitions (mode chattering)")
    return SimResult(
        scenario_id=scenario.id,
        case=case,
        seed=seed,
        log=timeseries_log(model, rows),
        transitions=events,
        peaks=peaks_frame(peaks),
        schedule=schedule_frame(model),
        orbit_period_s=model.orbit_period,
        parameters_built=built_parameters(model),
        wall_time_s=time.perf_counter() - wall,
    )
