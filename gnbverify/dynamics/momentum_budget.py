"""Momentum budget over one orbit: what the disturbances load into the wheels against what the
magnetorquers can take out.

With the attitude held inertially fixed on a target (tracking a star: ``A`` constant, body rate
zero), the wheels absorb the whole external disturbance torque, so the momentum they store after
a time ``t`` is ``H(t) = int_0^t L_dist dt`` (body axes; Markley & Crassidis sec. 7.6, the
momentum-dumping problem). Over one orbit it splits into

* the **secular** part ``Delta H = H(T)``: what one orbit adds and dumping must remove, and
* the **cyclic** part, the excursion of ``H(t)`` inside the orbit, which the wheels must hold
  between dumps.

The torquers remove momentum only across the field: a dipole ``m`` gives ``L = m x B``, whose
component along a unit direction ``u`` is ``m . (B x u) <= |m| |B x u|``. The largest rate at
which a dipole of magnitude ``m_max`` (each axis within the torquers' per-axis limit) can unload
``Delta H`` is therefore ``m_max |B x u|`` with ``u = Delta H / |Delta H|``, and the removal
capacity per orbit is ``C = m_max int_0^T |B(t) x u| dt`` (the orbit-averaged form of the
unloading laws, Camillo & Markley, "Orbit-averaged behavior of magnetic control laws for momentum
unloading", J. Guidance and Control 3(6), 1980; the cross-product law of M&C eq. 7.61 reaches it
when its demand saturates). Both desaturation laws of the flight software (the paper's eq.
(satur) and the cross-product law) command dipoles perpendicular to ``B`` within this bound, so
``C`` is an upper bound on what either removes. The budget holds when ``C >= |Delta H|`` (the
stored momentum does not grow from orbit to orbit) and the wheels hold one orbit's load, cyclic
part plus the secular growth of that orbit, ``max_t |W^+ H(t)|_inf < h_max`` (``W`` the wheel
distribution matrix, as the flight software maps momentum to wheels).

The disturbance torques are the truth model's (:meth:`~gnbverify.dynamics.truth.TruthModel.diagnostics`:
gravity gradient, drag, solar radiation pressure with the shadow, residual dipole in the IGRF
field), evaluated along the orbit from :func:`gnbverify.orbit.propagate` with J2 (the attitude
does not change the orbit noticeably over one revolution).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..orbit.propagate import propagate
from .truth import I_R, I_V, TruthModel

SAMPLES_PER_ORBIT = 240
"""Samples of the orbit (25 s at the paper's period: the shortest disturbance period is half an orbit)."""

TORQUES = ("gravity_gradient", "drag", "srp", "residual_magnetic")
"""The disturbance torques of the budget, as named in :class:`~gnbverify.dynamics.truth.TruthDiagnostics`."""


@dataclass(frozen=True)
class MomentumBudget:
    """One orbit's momentum budget at one attitude (SI; module docstring)."""

    accumulated_Nms: float
    """``|Delta H|``: the secular momentum one orbit adds to the wheels."""
    removable_Nms: float
    """``C``: what the torquers can remove per orbit along ``Delta H``."""
    peak_wheel_Nms: float
    """Largest momentum any wheel stores over the orbit (from zero at its start, no dumping)."""
    h_max_Nms: float
    """Wheel capacity."""
    by_torque_Nms: dict[str, float]
    """``|Delta H|`` of each disturbance torque alone."""
    period_s: float

    @property
    def removal_ratio(self) -> float:
        """``C / |Delta H|``: above 1 the dumping keeps up (inf without secular momentum)."""
        return float("inf") if self.accumulated_Nms == 0.0 else self.removable_Nms / self.accumulated_Nms

    @property
    def holds(self) -> bool:
        """The torquers keep up and the wheels hold one orbit's load."""
        return self.removable_Nms >= self.accumulated_Nms and self.peak_wheel_Nms < self.h_max_Nms


def _trapezoid_cumulative(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``int_0^t y dt`` at every sample (trapezoid rule), first axis time."""
    out = np.zeros_like(y)
    out[1:] = np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t)[:, None], axis=0)
    return out


def orbit_momentum_budget(truth: TruthModel, r0_eci: np.ndarray, v0_eci: np.ndarray, q_eci_to_body: np.ndarray,
                          period: float, t0: float = 0.0, samples: int = SAMPLES_PER_ORBIT) -> MomentumBudget:
    """The budget over the orbit ``[t0, t0 + period]`` from ``(r0_eci, v0_eci)`` at ``t0``, the
    attitude ``q_eci_to_body`` (scalar-last) held fixed; the truth model gives the torques, its
    spacecraft the torquers' ``m_max`` and the wheels (module docstring)."""
    if not period > 0.0 or samples < 8:
        raise ValueError("period must be positive and samples >= 8")
    t = t0 + np.linspace(0.0, period, samples + 1)
    orbit = propagate(np.asarray(r0_eci, float), np.asarray(v0_eci, float), t, ("j2",))
    if not orbit.success:
        raise RuntimeError(f"orbit propagation failed: {orbit.message}")
    q = np.asarray(q_eci_to_body, float)
    q = q / np.linalg.norm(q)
    state = truth.initial_state(orbit.r_eci[0], orbit.v_eci[0], q, np.zeros(3))
    torques = {name: np.zeros((t.size, 3)) for name in TORQUES}
    b_body = np.zeros((t.size, 3))
    for k in range(t.size):
        state[I_R:I_R + 3], state[I_V:I_V + 3] = orbit.r_eci[k], orbit.v_eci[k]
        d = truth.diagnostics(state, float(t[k]))
        for name in TORQUES:
            torques[name][k] = getattr(d, f"l_{name}_body")
        b_body[k] = d.b_body
    total = sum(torques.values())
    h = _trapezoid_cumulative(t, total)
    delta = h[-1]
    accumulated = float(np.linalg.norm(delta))
    sc = truth.spacecraft
    if accumulated > 0.0:
        u = delta / accumulated
        lever = np.linalg.norm(np.cross(b_body, u), axis=1)
        removable = float(sc.magnetorquers.m_max * np.trapezoid(lever, t))
    else:
        removable = float("inf")
    wheels = np.linalg.pinv(np.asarray(sc.wheels.axes_body, float))
    peak = float(np.max(np.abs(h @ wheels.T)))
    by_torque = {name: float(np.linalg.norm(np.trapezoid(torques[name], t, axis=0))) for name in TORQUES}
    return MomentumBudget(accumulated, removable, peak, float(sc.wheels.h_max), by_torque, float(period))
