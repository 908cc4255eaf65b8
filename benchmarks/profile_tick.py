"""Where a closed-loop tick goes: the cost of each part of the compiled loop, per tick.

Run: ``python benchmarks/profile_tick.py [SCENARIO_ID/INDEX | PAPER_SCENARIO]`` (default
``pointing_mc/0``, case 0 of the full profile). The case is run once through
:func:`~gnbverify.simulation.closed_loop.run_closed_loop_nb`'s own parts while every tick's true
state, sensor record, flight-software state (before the tick) and commands are recorded; each part
is then timed alone over the recorded ticks in a compiled loop (no Python per tick), best of three:

* ``truth at tick``: :func:`~gnbverify.simulation.sensing.truth_at_tick_nb` (the true attitude
  matrix, Sun, Moon, illumination and field, once per tick for the sensors, observer and log);
* ``sense``: :func:`~gnbverify.simulation.sensing.sense_nb` (every sensor on the true state);
* ``flight software``: :func:`~gnbverify.simulation.flight_software.flight_software_tick_nb` on
  the recorded sensor records, from the power-on state (the same sequence of ticks);
* ``observer``: :func:`~gnbverify.simulation.closed_loop.observe_nb`;
* ``truth``: :func:`~gnbverify.dynamics.truth.integrate_with_scratch_nb` from each recorded state
  (one scratch, as the loop);
* ``log rows``: :func:`~gnbverify.simulation.closed_loop.log_row_nb` at the case's log step;
* ``whole loop``: :func:`~gnbverify.simulation.run.run_case`.

With ``NUMBA_NRT_STATS=1`` (and a fresh ``NUMBA_CACHE_DIR``: the statistics are compiled in) it
also counts the heap allocations per tick of each part, a large share of the flight software's
cost (a small array costs ~25-35 ns to allocate and free).
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

from gnbverify.config.scenario import load_scenario_file
from gnbverify.dynamics.truth import integrate_with_scratch_nb, truth_scratch_nb
from gnbverify.execution.harness import load_configuration
from gnbverify.execution.plan import make_case
from gnbverify.simulation import closed_loop as cl
from gnbverify.simulation.build import build_case
from gnbverify.simulation.flight_software import COMMANDS, flight_software_tick_nb, initial_state, new_work
from gnbverify.simulation.run import run_case
from gnbverify.simulation.sensing import SENSOR_OUTPUTS, TRUTH_AT_TICK, sense_nb, sense_scratch_nb, truth_at_tick_nb

ROOT = Path(__file__).resolve().parents[1]


@njit
def _record(state, truth, sensors, noise, fsw, mission, log, n, states, at_ticks, senses, cmds, fss):
    fs = fsw.state[0]
    cmd = fsw.commands[0]
    work = fsw.work[0]
    scratch = truth_scratch_nb(state.shape[0])
    sense_scratch = sense_scratch_nb(sensors, noise)
    for k in range(n):
        t = k * truth.dt_fsw
        states[k, :] = state
        truth_at_tick_nb(t, state, truth, at_ticks[k])
        sense_nb(t, k, state, at_ticks[k], truth, sensors, noise, cmd, senses[k], sense_scratch)
        fss[k] = fs
        flight_software_tick_nb(senses[k], fs, fsw.params, fsw.onboard, cmd, work)
        cmds[k] = cmd
        cl.observe_nb(t, state, at_ticks[k], truth, sensors, fs, cmd, mission, log.peaks, log.hold)
        integrate_with_scratch_nb(state, t, truth.dt[fs.mode], truth.n_sub[fs.mode], cmd, truth.flags, truth.params,
                                  truth.eph, truth.atm, scratch, at_ticks[k].b_eci)


@njit
def _truth_at_tick(states, truth, out, n):
    for k in range(n):
        truth_at_tick_nb(k * truth.dt_fsw, states[k], truth, out[0])


@njit
def _sense(states, at_ticks, truth, sensors, noise, cmds, out, n):
    scratch = sense_scratch_nb(sensors, noise)
    for k in range(n):
        sense_nb(k * truth.dt_fsw, k, states[k], at_ticks[k], truth, sensors, noise, cmds[max(k - 1, 0)], out[0],
                 scratch)


@njit
def _flight_software(senses, fsw, n):
    fs = fsw.state[0]
    cmd = fsw.commands[0]
    work = fsw.work[0]
    for k in range(n):
        flight_software_tick_nb(senses[k], fs, fsw.params, fsw.onboard, cmd, work)


@njit
def _observer(states, at_ticks, truth, sensors, fss, cmds, mission, log, n):
    for k in range(n):
        cl.observe_nb(k * truth.dt_fsw, states[k], at_ticks[k], truth, sensors, fss[k], cmds[k], mission, log.peaks,
                      log.hold)


@njit
def _truth(states, at_ticks, truth, cmds, fss, n):
    s = states[0].copy()
    scratch = truth_scratch_nb(s.shape[0])
    for k in range(n):
        s[:] = states[k]
        m = fss[k].mode
        integrate_with_scratch_nb(s, k * truth.dt_fsw, truth.dt[m], truth.n_sub[m], cmds[k], truth.flags, truth.params,
                                  truth.eph, truth.atm, scratch, at_ticks[k].b_eci)


@njit
def _log_rows(rows, states, at_ticks, truth, sensors, senses, fss, cmds, mission, log, n, every):
    j = 0
    scratch = cl.log_scratch_nb(truth_scratch_nb(states.shape[1]))
    for k in range(0, n, every):
        cl.log_row_nb(rows[j], states[k], at_ticks[k], truth, sensors, senses[k], fss[k], cmds[k], mission, log.hold,
                      scratch)
        j += 1


def _case(name: str):
    if "/" in name:
        sid, index = name.split("/")
        _, sources = load_configuration([str(ROOT / "requirements")], [str(ROOT / "scenarios")])
        spec, scenario = make_case(sources[sid], int(index), "full")
        return build_case(scenario, spec.seed)
    return build_case(load_scenario_file(ROOT / "scenarios" / f"{name}.yaml")[0], 0)


def main() -> None:
    name = sys.argv[1] if len(sys.argv) > 1 else "pointing_mc/0"
    case = _case(name)
    n = case.n_ticks

    def software():
        return cl.FlightSoftware(case.fsw, case.onboard, initial_state(case.initial_mode, case.initial_target),
                                 np.zeros(1, dtype=COMMANDS), new_work())

    def log():
        return cl.Log(np.zeros(n, dtype=cl.LOG_ROW), np.zeros(1000, dtype=cl.EVENT), np.zeros(1, dtype=cl.COUNTS),
                      case.log_every, cl.new_peaks(), np.zeros(1, dtype=cl.HOLD))

    states = np.zeros((n, case.state0.shape[0]))
    at_ticks = np.zeros(n, dtype=TRUTH_AT_TICK)
    senses = np.zeros(n, dtype=SENSOR_OUTPUTS)
    cmds = np.zeros(n, dtype=COMMANDS)
    fss = np.zeros(n, dtype=initial_state(case.initial_mode, 0).dtype)
    _record(case.state0.copy(), case.truth, case.sensors, case.noise, software(), case.mission, log(), n, states,
            at_ticks, senses, cmds, fss)
    out, rows, lg = np.zeros(1, dtype=SENSOR_OUTPUTS), np.zeros(n, dtype=cl.LOG_ROW), log()
    at_tick = np.zeros(1, dtype=TRUTH_AT_TICK)
    parts = {
        "truth at tick": lambda: _truth_at_tick(states, case.truth, at_tick, n),
        "sense": lambda: _sense(states, at_ticks, case.truth, case.sensors, case.noise, cmds, out, n),
        "flight software": lambda: _flight_software(senses, software(), n),
        "observer": lambda: _observer(states, at_ticks, case.truth, case.sensors, fss, cmds, case.mission, lg, n),
        "truth": lambda: _truth(states, at_ticks, case.truth, cmds, fss, n),
        "log rows": lambda: _log_rows(rows, states, at_ticks, case.truth, case.sensors, senses, fss, cmds, case.mission,
                                      lg, n, case.log_every),
        "whole loop": lambda: run_case(case),
    }
    stats = os.environ.get("NUMBA_NRT_STATS") == "1"
    if stats:
        from numba.core.runtime import rtsys
    print(f"{name}: {n} ticks of {case.truth.dt_fsw:g} s, log every {case.log_every} ticks; load average "
          f"{os.getloadavg()[0]:.2f}")
    print(f"{'part':<16} {'us per tick':>12}" + (f" {'allocations per tick':>21}" if stats else ""))
    for label, f in parts.items():
        f()  # compile, or load the cache
        best = float("inf")
        for _ in range(3):
            t0 = time.perf_counter()
            f()
            best = min(best, time.perf_counter() - t0)
        line = f"{label:<16} {best / n * 1e6:>12.2f}"
        if stats:
            a0 = rtsys.get_allocation_stats().alloc
            f()
            line += f" {(rtsys.get_allocation_stats().alloc - a0) / n:>21.1f}"
        print(line)


if __name__ == "__main__":
    main()
