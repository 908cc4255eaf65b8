"""Speed of the coupled truth integrator: simulated seconds per wall-clock second, one core.

Run: ``python benchmarks/bench_truth.py``. Warms up (compiles or loads the numba cache) first,
then times, for each model set, best of three repetitions:

1. one long ``integrate_nb`` call at 0.1 s;
2. the closed-loop pattern: a numba loop calling ``integrate_with_scratch_nb`` once per 1 s tick
   with a new magnetorquer command every tick and one scratch for the whole run, as
   :func:`~gnbverify.simulation.closed_loop.run_closed_loop_nb` does: 10 steps of 0.1 s (the
   step while detumbling) and 2 steps of 0.5 s (the default step), the latter also in us per tick.
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit

from gnbverify.dynamics.truth import (I_R, TruthModel, TruthOptions, actuator_commands, field_eci_nb, integrate_nb,
                                      integrate_with_scratch_nb, truth_scratch_nb)
from gnbverify.orbit.elements import brite_orbit_elements, elements_to_state

EPOCH = "2025-03-01T00:00:00"
DT = 0.1
SIM_SECONDS = 20_000.0


@njit
def _ticks(state, n_ticks, steps, dt, cmd, flags, params, eph, atm):
    """Closed-loop pattern: one integrator call per 1 s tick, commands changing every tick."""
    scratch = truth_scratch_nb(state.shape[0])
    b_start = np.empty(3)
    t = 0.0
    for k in range(n_ticks):
        cmd.dipole[0] = 0.01 * np.sin(1e-3 * k)
        field_eci_nb(t, state[I_R : I_R + 3], params, eph, b_start)  # the loop has it from the magnetometer's truth
        t = integrate_with_scratch_nb(state, t, dt, steps, cmd, flags, params, eph, atm, scratch, b_start)
    return t


def _case(options: TruthOptions) -> tuple[TruthModel, np.ndarray, np.void]:
    tm = TruthModel(EPOCH, SIM_SECONDS + 100.0, options=options)
    r, v = (np.asarray(x, dtype=float) for x in elements_to_state(*brite_orbit_elements()))
    s0 = tm.initial_state(r, v, [0.1, 0.2, 0.3, 0.9], [0.01, -0.02, 0.005], [0.001, -0.002, 0.0])
    return tm, s0, actuator_commands([1e-5, -1e-5, 0.0], [0.01, 0.0, -0.01])


def _time(fn, repeats: int = 3) -> float:
    best = np.inf
    for _ in range(repeats):
        w = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - w)
    return best


def main() -> None:
    cases = {
        "torque-free + J2 + gravity gradient": TruthOptions.none(j2=True, gravity_gradient_torque=True),
        "all models (J2, drag, SRP, Moon; GG, drag, SRP, residual-dipole torques; MTQ)": TruthOptions(),
    }
    n_steps = int(SIM_SECONDS / DT)
    n_ticks = int(SIM_SECONDS)
    rows = []
    for name, opts in cases.items():
        tm, s0, cmd = _case(opts)
        args = (tm.flags, tm.params, tm.eph, tm.atm)
        # warm-up: compile / load from cache
        integrate_nb(s0.copy(), 0.0, DT, 10, cmd, *args)
        _ticks(s0.copy(), 2, 10, DT, cmd.copy(), *args)
        long_call = _time(lambda: integrate_nb(s0.copy(), 0.0, DT, n_steps, cmd, *args))
        ticks_fine = _time(lambda: _ticks(s0.copy(), n_ticks, 10, DT, cmd.copy(), *args))
        ticks_default = _time(lambda: _ticks(s0.copy(), n_ticks, 2, 0.5, cmd.copy(), *args))
        rows.append((name, SIM_SECONDS / long_call, SIM_SECONDS / ticks_fine, SIM_SECONDS / ticks_default,
                     ticks_default / n_ticks * 1e6))
    print(f"truth integrator, {SIM_SECONDS:.0f} simulated s per run, best of 3")
    print(f"{'model set':<80} {'one call':>10} {'10 x 0.1 s':>11} {'2 x 0.5 s':>10} {'us/tick':>8}")
    for name, a, b, c, d in rows:
        print(f"{name:<80} {a:>10,.0f} {b:>11,.0f} {c:>10,.0f} {d:>8.2f}")


if __name__ == "__main__":
    main()
