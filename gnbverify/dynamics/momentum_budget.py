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
component along a unit direction ``u`` is ``m . (B x u)``. The torquers are limited per axis
(``|m_i| <= m_max``), so the largest unloading rate along ``u`` is ``m_max ||B x u||_1`` (the
1-norm: the box's corner), times the fraction ``f`` of each tick the torquers are on
(``flight_software.magnetometer_duty``: off while the magnetometer samples). The **capacity** per
orbit, ``C = f m_max int_0^T ||B(t) x u||_1 dt`` with ``u = Delta H / |Delta H|`` (the
orbit-averaged form of the unloading laws, Camillo & Markley, "Orbit-averaged behavior of
magnetic control laws for momentum unloading", J. Guidance and Control 3(6), 1980), bounds what
any law can remove; it is necessary, not sufficient. What the flight software's law removes:

* ``off``: nothing; the budget fails whenever the orbit leaves secular momentum.
* ``cross_product`` (``m = k h x B / |B|^2``, M&C eq. 7.61): the torque is ``-f k h_perp``, the
  stored momentum's part across the field, so the momentum settles where one orbit's removal
  equals its load: ``|h_eq| = |Delta H| / (f k int_0^T (1 - (b . u)^2) dt)`` (``b`` the field's
  direction; while the demand stays within the limit, ``k |h_eq| <= m_max |B|``).
* ``paper`` (eq. satur, ``m = M_max sign(h) x b / |B|``): dumps at the limit whenever momentum is
  stored, so the stored momentum stays at about one orbit's load (``h_eq = 0`` here).

The budget holds when ``C >= |Delta H|``, the law removes momentum at all, and the wheels hold the
equilibrium plus one orbit's load (cyclic part and secular growth, no dumping within it):
``|W^+ u| h_eq + max_t |W^+ H(t)|_inf < h_max`` (``W`` the wheel distribution matrix, as the flight
software maps momentum to wheels).

The disturbance torques are the truth model's (:meth:`~gnbverify.dynamics.truth.TruthModel.diagnostics`:
gravity gradient, drag, solar radiation pressure with the shadow, residual dipole in the IGRF
field), evaluated along the orbit from :func:`gnbverify.orbit.propagate` with J2 (the attitude
does not change the orbit noticeably over one revolution).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import cumulative_trapezoid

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
    """``C``: what the torquers can at most remove per orbit along ``Delta H`` (0 with the law ``off``)."""
    peak_wheel_Nms: float
    """Largest momentum any wheel stores: the law's equilibrium plus one orbit's load without dumping."""
    equilibrium_Nms: float
    """``|h_eq|``: the stored momentum at which the law removes one orbit's load per orbit (inf: never)."""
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
        """The torquers keep up and the wheels hold the equilibrium plus one orbit's load."""
        return self.removable_Nms >= self.accumulated_Nms and self.peak_wheel_Nms < self.h_max_Nms


LAWS = ("cross_product", "paper", "off")
"""The flight software's desaturation laws (``flight_software.desaturation``)."""


def orbit_momentum_budget(truth: TruthModel, r0_eci: np.ndarray, v0_eci: np.ndarray, q_eci_to_body: np.ndarray,
                          period: float, t0: float = 0.0, samples: int = SAMPLES_PER_ORBIT, *,
                          law: str = "cross_product", gain: float = 1e-3, on_fraction: float = 1.0) -> MomentumBudget:
    """The budget over the orbit ``[t0, t0 + period]`` from ``(r0_eci, v0_eci)`` at ``t0``, the
    attitude ``q_eci_to_body`` (scalar-last) held fixed; the truth model gives the torques, its
    spacecraft the torquers' ``m_max`` and the wheels; ``law``, ``gain`` [1/s] and ``on_fraction``
    the flight software's desaturation (module docstring)."""
    if not period > 0.0 or samples < 8:
        raise ValueError("period must be positive and samples >= 8")
    if law not in LAWS or not 0.0 <= on_fraction <= 1.0 or gain < 0.0:
        raise ValueError(f"law must be one of {LAWS}, 0 <= on_fraction <= 1 and gain >= 0")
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
    h = cumulative_trapezoid(total, t, axis=0, initial=0.0)  # int_0^t of the total torque
    delta = h[-1]
    accumulated = float(np.linalg.norm(delta))
    sc = truth.spacecraft
    wheels = np.linalg.pinv(np.asarray(sc.wheels.axes_body, float))
    if accumulated > 0.0:
        u = delta / accumulated
        lever = np.sum(np.abs(np.cross(b_body, u)), axis=1)  # ||B x u||_1: the per-axis limit's best
        removable = 0.0 if law == "off" else float(on_fraction * sc.magnetorquers.m_max * np.trapezoid(lever, t))
        b_hat = b_body / np.linalg.norm(b_body, axis=1)[:, None]
        across = float(np.trapezoid(1.0 - (b_hat @ u) ** 2, t))
        if law == "cross_product":
            rate = on_fraction * gain * across
            equilibrium = accumulated / rate if rate > 0.0 else float("inf")
        else:
            equilibrium = 0.0 if law == "paper" else float("inf")
        stored = equilibrium * float(np.max(np.abs(wheels @ u))) if np.isfinite(equilibrium) else float("inf")
    else:
        removable, equilibrium, stored = float("inf"), 0.0, 0.0
    peak = stored + float(np.max(np.abs(h @ wheels.T)))
    by_torque = {name: float(np.linalg.norm(np.trapezoid(torques[name], t, axis=0))) for name in TORQUES}
    return MomentumBudget(accumulated, removable, peak, equilibrium, float(sc.wheels.h_max), by_torque, float(period))
