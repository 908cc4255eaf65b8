"""Coupled orbit + attitude truth model and its fixed-step RK4 integrator (numba).

State of one case (the ODE state vector; layout fixed by the ``I_*`` constants below)::

    [ r_eci (3) | v_eci (3) | q (4, scalar-last, ECI->body) | omega_body (3) | h_wheels (N) ]

Dynamics (paper sections 3.1-3.2):

* translation: ``r'' = -mu r/|r|^3 + a_J2 + a_Moon + (F_drag + F_SRP)/m`` (paper eq. 2bp), the one
  assembly :func:`gnbverify.orbit.accelerations.orbit_acceleration_into_nb` with the facet model of
  :mod:`gnbverify.spacecraft.surface` at the current attitude (the same evaluation gives the drag
  and SRP torques);
* rotation: Euler's equations with wheels (:func:`~gnbverify.dynamics.rigid_body.euler_rate_into_nb`)
  driven by gravity-gradient, drag, SRP and residual-dipole torques plus the magnetorquer torque
  ``m_cmd x B_body`` and the wheel motor torques; quaternion kinematics ``q' = 1/2 U(omega) q``.

Actuator commands are held constant over a call of :func:`integrate_nb` (zero-order hold) and
limited like the hardware: wheel torque to +-``wheel_torque_max`` and never past +-``wheel_h_max``
(:func:`~gnbverify.dynamics.rigid_body.wheel_torque_limited_into_nb`, evaluated at the start of
every step), dipole to +-``dipole_max`` per axis.

Kernel inputs (built by :class:`TruthModel`): ``flags`` (int, bit mask of ``FLAG_*``: models
on/off, the shadow model), ``params`` (a :data:`TRUTH_PARAMS` record), ``eph``
(:class:`~gnbverify.environment.tables.Ephemeris`, the Sun, Moon and GMST tabulated over the run;
the field comes from the IGRF record in ``params``) and ``atm`` (:class:`~gnbverify.orbit.accelerations.AtmosphereTable`, the density
against altitude; the exponential model by default). A derivative evaluation reports what it applied in a :data:`DIAGNOSTICS` record.

Many cases are run by calling the per-case kernels once per case (all parameters are per-case
arrays, so Monte Carlo dispersions cost nothing extra); cases are independent and go to
separate processes for multi-core runs.
"""

from __future__ import annotations

import enum
import warnings
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from ..attitude import matvec3_into_nb, quat_to_dcm_into_nb
from ..constants import MU_EARTH
from ..environment.igrf import IGRF_MODEL, MAX_DEGREE, igrf_field_eci_into_nb, igrf_model
from ..environment.tables import build_ephemeris, gmst_nb
from ..orbit.accelerations import (
    EVAL_DRAG,
    EVAL_SRP,
    FLAG_DRAG,
    FLAG_J2,
    FLAG_MOON,
    FLAG_SRP,
    ORBIT_PARAMS,
    ORBIT_WORK,
    SHADOW_CONICAL,
    SHADOW_CYLINDRICAL,
    SHADOW_NONE,
    SHADOW_SHIFT,
    SURFACE_FORCES,
    orbit_acceleration_into_nb,
)
from ..orbit.density import EXPONENTIAL_ATMOSPHERE, AtmosphereTable
from ..spacecraft import GNB, Spacecraft
from .rigid_body import (
    dipole_limited_into_nb,
    euler_rate_into_nb,
    platform_inertia,
    quat_rate_into_nb,
    wheel_torque_limited_into_nb,
)
from .torques import gravity_gradient_torque_into_nb, magnetic_torque_into_nb

# The truth's records extend the orbit's (TRUTH_PARAMS ORBIT_PARAMS, DIAGNOSTICS SURFACE_FORCES,
# _WORK ORBIT_WORK) with the orbit's fields first, at the same offsets: numba may then run a
# kernel compiled for the orbit's record on the truth's, which it notes as an experimental
# record subtype. The layout is what makes that exact (tests/test_simulation_records.py).
warnings.filterwarnings("ignore", message=r".*has been considered a subtype of Record")

# --- state layout -------------------------------------------------------------------------
I_R = 0
"""Index of r_eci [m] (3 entries)."""
I_V = 3
"""Index of v_eci [m/s] (3 entries)."""
I_Q = 6
"""Index of the quaternion q (4 entries, scalar-last, ECI to body)."""
I_W = 10
"""Index of omega_body [rad/s] (3 entries)."""
I_H = 13
"""Index of the wheel momenta h [N m s] (N entries)."""


def state_size(n_wheels: int) -> int:
    """Length of the state vector for ``n_wheels`` wheels."""
    return I_H + n_wheels


# --- model switches (bit mask; the orbit's own are in gnbverify.orbit.accelerations) ---------
FLAG_GG_TORQUE = 16
FLAG_DRAG_TORQUE = 32
FLAG_SRP_TORQUE = 64
FLAG_MAG_TORQUE = 128
"""Torque of the residual magnetic dipole."""
_FLAG_MTQ = 1024
"""Set internally when the magnetorquer torque (hence B) is needed: non-zero dipole, diagnostics."""


MAX_WHEELS = 6
"""Most reaction wheels a spacecraft may have (the records below have fixed sizes)."""

TRUTH_PARAMS = np.dtype(ORBIT_PARAMS.descr + [
    ("inertia", np.float64, (3, 3)),
    ("inertia_inv", np.float64, (3, 3)),
    ("inertia_total", np.float64, (3, 3)),
    ("n_wheels", np.int64),
    ("wheel_axes", np.float64, (3, MAX_WHEELS)),
    ("wheel_h_max", np.float64),
    ("wheel_torque_max", np.float64),
    ("wheel_inertia", np.float64),
    ("wheel_torque_scale", np.float64, MAX_WHEELS),
    ("wheel_coulomb", np.float64),
    ("wheel_viscous", np.float64),
    ("wheel_friction_speed", np.float64),
    ("dipole_max", np.float64),
    ("dipole_matrix", np.float64, (3, 3)),
    ("residual_dipole", np.float64, 3),
    ("field", IGRF_MODEL),
])
"""Physical parameters of the truth model (SI, body axes), as the kernels read them: the orbit's
(:data:`~gnbverify.orbit.accelerations.ORBIT_PARAMS`: mass, density factor, facets), the platform
inertia J of Euler's equations (:func:`~gnbverify.dynamics.rigid_body.platform_inertia`) and its
inverse, the total inertia (rotors included: the mass distribution the gravity gradient acts on;
for three orthogonal wheels the difference is isotropic and gives no torque, for a pyramid it is
~0.1 % of it), the wheels' spin axes (3 x ``n_wheels`` used of :data:`MAX_WHEELS` columns), momentum and
torque limits, the rotor inertia, each wheel's torque scale factor (delivered / commanded), the
bearing friction (Coulomb [N m], viscous [N m s/rad], the Coulomb term's regularisation speed
[rad/s]: :func:`wheel_friction_nb`), the magnetorquer dipole limit per axis [A m^2] and the
torquers' 3 x 3 dipole matrix (true dipole = matrix @ clipped command: scale factors and
misalignment), the residual dipole [A m^2] and the geomagnetic field model (:data:`~gnbverify.environment.igrf.IGRF_MODEL`: the full IGRF, or its
degree 1, the tilted dipole)."""

DIAGNOSTICS = np.dtype(SURFACE_FORCES.descr + [
    ("torque_gg", np.float64, 3), ("torque_mag", np.float64, 3), ("torque_mtq", np.float64, 3),
    ("b_body", np.float64, 3), ("wheel_friction", np.float64, MAX_WHEELS),
])
"""What one derivative evaluation applied (body axes, SI): the surface record of
:data:`~gnbverify.orbit.accelerations.SURFACE_FORCES` (drag and SRP forces and torques, Sun
direction, illumination, density) plus the gravity-gradient, residual-dipole and magnetorquer
torques, the geomagnetic field and the bearing friction torque on each rotor. A torque that is
switched off reads zero."""

ACTUATOR_COMMANDS = np.dtype([
    ("wheel_torque", np.float64, MAX_WHEELS),
    ("dipole", np.float64, 3),
    ("dipole_on_fraction", np.float64),
])
"""What the actuators are commanded to do, held over a call of :func:`integrate_nb`: wheel motor
torques [N m] (the first ``n_wheels``), the magnetorquer dipole [A m^2], and the fraction of the
time the magnetorquers are on (the rest they are off while the magnetometer samples: duty
cycling). The truth limits the torques and the dipole like the hardware and applies the
time-averaged dipole ``dipole_on_fraction * clip(dipole)`` (the field turns by < 0.1 deg in a 1 s
tick, so the average torque equals the switched one to 1e-3)."""


def actuator_commands(wheel_torque=None, dipole=None, dipole_on_fraction: float = 1.0, n_wheels: int = 3) -> np.void:
    """An :data:`ACTUATOR_COMMANDS` record (idle actuators by default)."""
    c = np.zeros(1, dtype=ACTUATOR_COMMANDS)[0]
    if wheel_torque is not None:
        tau = np.asarray(wheel_torque, dtype=float).reshape(-1)
        if tau.shape != (n_wheels,):
            raise ValueError(f"expected {n_wheels} wheel torques")
        c["wheel_torque"][:n_wheels] = tau
    if dipole is not None:
        m = np.asarray(dipole, dtype=float)
        if m.shape != (3,):
            raise ValueError("the dipole command is a 3-vector")
        c["dipole"] = m
    if not 0.0 <= dipole_on_fraction <= 1.0:
        raise ValueError("dipole_on_fraction must be in [0, 1]")
    c["dipole_on_fraction"] = dipole_on_fraction
    return c


_WORK = np.dtype(ORBIT_WORK.descr + [
    ("r", np.float64, 3), ("v", np.float64, 3), ("q", np.float64, 4), ("omega", np.float64, 3),
    ("h", np.float64, MAX_WHEELS), ("tau", np.float64, MAX_WHEELS), ("tau_cmd", np.float64, MAX_WHEELS),
    ("tau_total", np.float64, MAX_WHEELS), ("dipole", np.float64, 3), ("dipole_cmd", np.float64, 3),
    ("a", np.float64, (3, 3)), ("acc", np.float64, 3), ("r_body", np.float64, 3), ("torque", np.float64, 3),
    ("b_eci", np.float64, 3), ("b_start", np.float64, 3), ("b_end", np.float64, 3), ("r_end", np.float64, 3),
    ("omega_dot", np.float64, 3), ("q_dot", np.float64, 4),
])
"""Scratch of the derivative: the state split by name, the held actuator outputs, the geomagnetic
field in ECI for the stage (``b_eci``, set by the caller) and at the step's ends, intermediate
vectors (a record: no allocation and no reference counting in the hot loop)."""


@njit(cache=True)
def wheel_friction_nb(rotor_rate, coulomb, viscous, speed):
    """Bearing friction torque [N m] on a rotor turning at ``rotor_rate`` [rad/s] relative to the body.

    ``-(coulomb tanh(Omega / speed) + viscous Omega)``: Coulomb plus viscous friction (the
    classical model without stiction, e.g. Bialke's wheel model; Simscape's Rotational Friction
    block regularises its Coulomb term the same way, with ``tanh``), ``tanh`` standing in for
    ``sign`` so that the torque is smooth through zero speed: RK4 then keeps its order, and is
    stable while ``dt (coulomb / speed + viscous) / I_w < 2.78`` (the largest slope of the torque
    over the rotor inertia times the step, inside RK4's real stability interval). The torque acts
    between rotor and body (internal): it changes the wheel's momentum and, through ``-A_w tau``,
    the body's, never their sum.
    """
    return -(coulomb * np.tanh(rotor_rate / speed) + viscous * rotor_rate)


@njit(cache=True)
def derivative_nb(t, y, flags, params, eph, atm, dy, diags, works):
    """Time derivative ``dy`` of the coupled state ``y`` at ``t`` [s since the epoch].

    ``diags`` and ``works`` are one-element :data:`DIAGNOSTICS` and :data:`_WORK` arrays: a record
    taken out of an array numba created does not keep the array alive, so records travel as the
    arrays that own them and are taken out where they are used.

    The limited actuator outputs are ``work.tau`` (wheel motor torques) and ``work.dipole``, the
    geomagnetic field in ECI at the stage is ``work.b_eci`` (:func:`field_eci_nb`, once per step
    in :func:`integrate_with_scratch_nb`); ``diag`` receives what was applied (:data:`DIAGNOSTICS`),
    ``params`` is a :data:`TRUTH_PARAMS` record, ``eph`` the tabulated ephemerides and ``atm`` the
    atmosphere (:class:`~gnbverify.orbit.accelerations.AtmosphereTable`).
    """
    diag = diags[0]
    work = works[0]
    nw = params.n_wheels
    for i in range(3):
        work.r[i] = y[I_R + i]
        work.v[i] = y[I_V + i]
        work.omega[i] = y[I_W + i]
    for i in range(4):
        work.q[i] = y[I_Q + i]
    for k in range(nw):
        work.h[k] = y[I_H + k]
    r = work.r
    q = work.q

    # attitude matrix, exact for a non-unit quaternion (RK4 stage values): A(q) / |q|^2
    a = work.a
    quat_to_dcm_into_nb(q, a)
    qn2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]
    for i in range(3):
        for j in range(3):
            a[i, j] /= qn2

    orbit_flags = flags
    if flags & FLAG_DRAG_TORQUE:
        orbit_flags |= EVAL_DRAG
    if flags & FLAG_SRP_TORQUE:
        orbit_flags |= EVAL_SRP
    orbit_acceleration_into_nb(t, r, work.v, a, orbit_flags, params, eph, atm, diag, work, work.acc)
    if not flags & FLAG_DRAG_TORQUE:
        for i in range(3):
            diag.torque_drag[i] = 0.0
    if not flags & FLAG_SRP_TORQUE:
        for i in range(3):
            diag.torque_srp[i] = 0.0

    if flags & FLAG_GG_TORQUE:
        matvec3_into_nb(a, r, work.r_body)
        gravity_gradient_torque_into_nb(work.r_body, params.inertia_total, diag.torque_gg)
    else:
        for i in range(3):
            diag.torque_gg[i] = 0.0

    if flags & (FLAG_MAG_TORQUE | _FLAG_MTQ):
        matvec3_into_nb(a, work.b_eci, diag.b_body)
    else:
        for i in range(3):
            diag.b_body[i] = 0.0
    if flags & FLAG_MAG_TORQUE:
        magnetic_torque_into_nb(params.residual_dipole, diag.b_body, diag.torque_mag)
    else:
        for i in range(3):
            diag.torque_mag[i] = 0.0
    if flags & _FLAG_MTQ:
        magnetic_torque_into_nb(work.dipole, diag.b_body, diag.torque_mtq)
    else:
        for i in range(3):
            diag.torque_mtq[i] = 0.0

    torque = work.torque
    for i in range(3):
        torque[i] = diag.torque_gg[i] + diag.torque_drag[i] + diag.torque_srp[i] + diag.torque_mag[i] + diag.torque_mtq[i]
    # torque on each rotor: the motor's plus the bearings' friction against its rate relative to the body
    friction = params.wheel_coulomb != 0.0 or params.wheel_viscous != 0.0
    for k in range(nw):
        f = 0.0
        if friction:
            along = (params.wheel_axes[0, k] * work.omega[0] + params.wheel_axes[1, k] * work.omega[1]
                     + params.wheel_axes[2, k] * work.omega[2])
            f = wheel_friction_nb(work.h[k] / params.wheel_inertia - along, params.wheel_coulomb,
                                  params.wheel_viscous, params.wheel_friction_speed)
        diag.wheel_friction[k] = f
        work.tau_total[k] = work.tau[k] + f
    euler_rate_into_nb(work.omega, work.h[:nw], params.inertia, params.inertia_inv, params.wheel_axes[:, :nw], torque,
                       work.tau_total[:nw], work.omega_dot)
    quat_rate_into_nb(q, work.omega, work.q_dot)
    for i in range(3):
        dy[I_R + i] = work.v[i]
        dy[I_V + i] = work.acc[i]
        dy[I_W + i] = work.omega_dot[i]
    for i in range(4):
        dy[I_Q + i] = work.q_dot[i]
    for k in range(nw):
        dy[I_H + k] = work.tau_total[k]


@njit(cache=True)
def true_dipole_into_nb(cmd_dipole, params, out):
    """The dipole the torquers produce [A m^2] for a command: clipped per axis to
    ``dipole_max`` (the drive's limit), then through the coils' dipole matrix (scale factors and
    misalignment, :data:`TRUTH_PARAMS`), into ``out`` (not ``cmd_dipole`` itself)."""
    dipole_limited_into_nb(cmd_dipole, params.dipole_max, out)
    c0 = out[0]  # the clipped command, read before ``out`` is overwritten (no work array to allocate)
    c1 = out[1]
    c2 = out[2]
    m = params.dipole_matrix
    for i in range(3):
        out[i] = m[i, 0] * c0 + m[i, 1] * c1 + m[i, 2] * c2


@njit(cache=True, inline="always")
def field_eci_nb(t, r_eci, params, eph, out):
    """The truth's geomagnetic field [T], J2000 axes, at ``r_eci`` and ``t`` (``params.field``).

    Inlined, as every kernel that receives the ephemeris tables (:mod:`gnbverify.environment.tables`).
    """
    igrf_field_eci_into_nb(r_eci, gmst_nb(eph, t), params.field, out)


@njit(cache=True)
def _limit_commands_nb(state, cmd, dt, params, work):
    """The actuator outputs for a step (:data:`ACTUATOR_COMMANDS`): each wheel's command clipped to
    its rated torque and scaled by its torque scale factor (the motor delivers ``scale`` times the
    torque asked of the drive), then limited at the current momenta; the dipole clipped, through
    the torquers' dipole matrix (:func:`true_dipole_into_nb`) and time-averaged over its duty cycle."""
    for k in range(params.n_wheels):
        work.h[k] = state[I_H + k]
    nw = params.n_wheels
    t_max = params.wheel_torque_max
    for k in range(nw):
        work.tau_cmd[k] = min(max(cmd.wheel_torque[k], -t_max), t_max) * params.wheel_torque_scale[k]
    wheel_torque_limited_into_nb(work.tau_cmd[:nw], work.h[:nw], params.wheel_h_max, np.inf, dt, work.tau[:nw])
    true_dipole_into_nb(cmd.dipole, params, work.dipole)
    for i in range(3):
        work.dipole[i] *= cmd.dipole_on_fraction


class TruthScratch(NamedTuple):
    """Work arrays of :func:`integrate_with_scratch_nb` (:func:`truth_scratch_nb`), owned by the caller
    so that a loop calling the integrator once per tick allocates them once. Every entry a call
    reads it has written first in the same call: a reused scratch gives the same result as a new one."""

    stages: np.ndarray
    """``(5, n)``: the RK4 stage derivatives k1..k4 and the stage state, for a state of length n."""
    diags: np.ndarray
    """One-element :data:`DIAGNOSTICS` array: what the derivative applied (not read by the integrator)."""
    works: np.ndarray
    """One-element :data:`_WORK` array: the derivative's scratch record."""


@njit(cache=True)
def truth_scratch_nb(n_state):
    """A :class:`TruthScratch` for a state vector of length ``n_state``."""
    return TruthScratch(np.empty((5, n_state)), np.zeros(1, dtype=DIAGNOSTICS), np.zeros(1, dtype=_WORK))


@njit(cache=True)
def integrate_nb(state, t0, dt, n_steps, cmd, flags, params, eph, atm):
    """Advance ``state`` in place by ``n_steps`` RK4 steps of ``dt`` from ``t0``; returns the end time.

    :func:`integrate_with_scratch_nb` with a new scratch and the field at the start where a magnetic
    torque may act (four allocations per call; a loop calling once per tick passes its own scratch
    and field to that function instead).
    """
    b_start = np.zeros(3)
    if flags & FLAG_MAG_TORQUE or cmd.dipole[0] != 0.0 or cmd.dipole[1] != 0.0 or cmd.dipole[2] != 0.0:
        field_eci_nb(t0, state[I_R : I_R + 3], params, eph, b_start)
    return integrate_with_scratch_nb(state, t0, dt, n_steps, cmd, flags, params, eph, atm,
                                     truth_scratch_nb(state.shape[0]), b_start)


@njit(cache=True)
def integrate_with_scratch_nb(state, t0, dt, n_steps, cmd, flags, params, eph, atm, scratch, b_start_eci):
    """:func:`integrate_nb` in the caller's work arrays ``scratch`` (:class:`TruthScratch`, for this state's length).

    The commands (an :data:`ACTUATOR_COMMANDS` record) are held over the call (zero-order hold)
    and limited as the hardware does (module docstring); the wheel limit is re-evaluated at the
    start of every step. The quaternion is renormalised after every step. ``b_start_eci`` is the
    field at ``t0`` at the state's position (:func:`field_eci_nb`), which the caller has already
    evaluated (the closed loop, for the magnetometer: :func:`~gnbverify.simulation.sensing.truth_at_tick_nb`);
    it is read only when a magnetic torque acts.
    """
    n = state.shape[0]
    stages = scratch.stages
    k1 = stages[0]
    k2 = stages[1]
    k3 = stages[2]
    k4 = stages[3]
    ytmp = stages[4]
    diags = scratch.diags
    works = scratch.works
    work = works[0]  # valid while the caller holds `scratch`
    _limit_commands_nb(state, cmd, dt, params, work)
    fl = flags
    if work.dipole[0] != 0.0 or work.dipole[1] != 0.0 or work.dipole[2] != 0.0:
        fl = flags | _FLAG_MTQ
    t = t0
    half = 0.5 * dt
    field = fl & (FLAG_MAG_TORQUE | _FLAG_MTQ)
    if field:
        for i in range(3):
            work.b_end[i] = b_start_eci[i]
    for step in range(n_steps):
        if step > 0:
            _limit_commands_nb(state, cmd, dt, params, work)
        if field:
            # the field once per step, linear in time between the step's ends (0.4 pT from the
            # exact field at every stage on the paper's orbit, benchmarks/bench_igrf.py); the end
            # at the Kepler-predicted position, the next step's start
            r3 = (state[I_R] ** 2 + state[I_R + 1] ** 2 + state[I_R + 2] ** 2) ** 1.5
            for i in range(3):
                work.b_start[i] = work.b_end[i]
                work.r_end[i] = state[I_R + i] + dt * state[I_V + i] - 0.5 * dt * dt * MU_EARTH * state[I_R + i] / r3
            field_eci_nb(t + dt, work.r_end, params, eph, work.b_end)
            for i in range(3):
                work.b_eci[i] = work.b_start[i]
        derivative_nb(t, state, fl, params, eph, atm, k1, diags, works)
        for i in range(n):
            ytmp[i] = state[i] + half * k1[i]
        if field:
            for i in range(3):
                work.b_eci[i] = 0.5 * (work.b_start[i] + work.b_end[i])
        derivative_nb(t + half, ytmp, fl, params, eph, atm, k2, diags, works)
        for i in range(n):
            ytmp[i] = state[i] + half * k2[i]
        derivative_nb(t + half, ytmp, fl, params, eph, atm, k3, diags, works)
        for i in range(n):
            ytmp[i] = state[i] + dt * k3[i]
        if field:
            for i in range(3):
                work.b_eci[i] = work.b_end[i]
        derivative_nb(t + dt, ytmp, fl, params, eph, atm, k4, diags, works)
        for i in range(n):
            state[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])
        qn = np.sqrt(state[I_Q] ** 2 + state[I_Q + 1] ** 2 + state[I_Q + 2] ** 2 + state[I_Q + 3] ** 2)
        for i in range(4):
            state[I_Q + i] /= qn
        t = t0 + (step + 1) * dt
    return t


@njit(cache=True)
def diagnostics_nb(t, state, cmd, dt, flags, params, eph, atm, diags, wheel_torque, dipole):
    """Evaluate the models at ``(t, state)`` into the one-element :data:`DIAGNOSTICS` array ``diags``, with the
    limited ``wheel_torque`` and (time-averaged) ``dipole`` the actuators deliver for ``cmd``.

    Unlike a derivative evaluation, ``b_body``, the Sun direction ``s_body``, the illumination
    (with the configured shadow model) and the density are filled whichever models are on.
    :func:`diagnostics_into_nb` with the field evaluated here and new work arrays.
    """
    b_eci = np.empty(3)
    field_eci_nb(t, state[I_R : I_R + 3], params, eph, b_eci)
    diagnostics_into_nb(t, state, cmd, dt, flags, params, eph, atm, diags, wheel_torque, dipole, b_eci,
                        truth_scratch_nb(state.shape[0]))


@njit(cache=True)
def diagnostics_into_nb(t, state, cmd, dt, flags, params, eph, atm, diags, wheel_torque, dipole, b_eci, scratch):
    """:func:`diagnostics_nb` with the field at ``(t, state)`` given (``b_eci``, :func:`field_eci_nb`;
    the closed loop has it for the tick, :data:`~gnbverify.simulation.sensing.TRUTH_AT_TICK`) and in
    the caller's work arrays ``scratch`` (:class:`TruthScratch`, for this state's length)."""
    works = scratch.works
    work = works[0]  # valid while the caller holds `scratch`
    _limit_commands_nb(state, cmd, dt, params, work)
    for k in range(params.n_wheels):
        wheel_torque[k] = work.tau[k]
    for i in range(3):
        dipole[i] = work.dipole[i]
        work.b_eci[i] = b_eci[i]
    derivative_nb(t, state, flags | _FLAG_MTQ | EVAL_DRAG | EVAL_SRP, params, eph, atm, scratch.stages[0], diags,
                  works)
    diag = diags[0]
    if not flags & (FLAG_DRAG | FLAG_DRAG_TORQUE):
        for i in range(3):
            diag.force_drag[i] = 0.0
    if not flags & (FLAG_SRP | FLAG_SRP_TORQUE):
        for i in range(3):
            diag.force_srp[i] = 0.0


@njit(cache=True)
def propagate_nb(state, t0, dt, steps_per_output, n_outputs, cmd, flags, params, eph, atm, out):
    """Integrate ``n_outputs`` chunks of ``steps_per_output`` steps, writing ``state`` into ``out[k]`` after chunk k."""
    t = t0
    for k in range(n_outputs):
        t = integrate_nb(state, t, dt, steps_per_output, cmd, flags, params, eph, atm)
        out[k, :] = state
    return t


# --- Python-level API ---------------------------------------------------------------------


class EclipseModel(enum.Enum):
    """Earth-shadow model of the SRP force/torque (:mod:`gnbverify.environment.eclipse`)."""

    CONICAL = SHADOW_CONICAL
    """Umbra + penumbra (Montenbruck & Gill 3.4.2)."""
    CYLINDRICAL = SHADOW_CYLINDRICAL
    """The paper's eq. eclipse (0/1)."""
    NONE = SHADOW_NONE
    """Always lit (for tests and bounding cases)."""


@dataclass(frozen=True)
class TruthOptions:
    """Which perturbations and disturbance torques the truth model includes.

    The atmosphere is Vallado's exponential model (the compiled one,
    :func:`~gnbverify.environment.atmosphere.exponential_density_nb`), scaled by
    ``density_scale`` (e.g. 0.5-3 to bracket solar activity).
    """

    j2: bool = True
    drag: bool = True
    srp: bool = True
    moon: bool = True
    gravity_gradient_torque: bool = True
    drag_torque: bool = True
    srp_torque: bool = True
    magnetic_torque: bool = True
    """Torque of the spacecraft's residual magnetic dipole."""
    eclipse: EclipseModel = EclipseModel.CONICAL
    density_scale: float = 1.0
    magnetic_field: str = "igrf"
    """``igrf``: the full IGRF to ``field_degree`` (:mod:`gnbverify.environment.igrf`); ``dipole``: its
    degree 1, the tilted dipole (M&C eq. 11.5)."""
    field_degree: int = MAX_DEGREE

    def __post_init__(self) -> None:
        if not isinstance(self.eclipse, EclipseModel):
            raise TypeError("eclipse must be an EclipseModel")
        if not self.density_scale >= 0.0:
            raise ValueError("density_scale must be >= 0")
        if self.magnetic_field not in ("igrf", "dipole") or not 1 <= self.field_degree <= MAX_DEGREE:
            raise ValueError(f"magnetic_field is 'igrf' or 'dipole', field_degree in 1..{MAX_DEGREE}")

    @property
    def degree(self) -> int:
        """The truncation of the field expansion (1 for the dipole)."""
        return 1 if self.magnetic_field == "dipole" else self.field_degree

    @property
    def flags(self) -> int:
        """The kernel bit mask (``FLAG_*``)."""
        bits = (
            (self.j2, FLAG_J2),
            (self.drag, FLAG_DRAG),
            (self.srp, FLAG_SRP),
            (self.moon, FLAG_MOON),
            (self.gravity_gradient_torque, FLAG_GG_TORQUE),
            (self.drag_torque, FLAG_DRAG_TORQUE),
            (self.srp_torque, FLAG_SRP_TORQUE),
            (self.magnetic_torque, FLAG_MAG_TORQUE),
        )
        return int(sum(b for on, b in bits if on)) | (self.eclipse.value << SHADOW_SHIFT)

    @classmethod
    def none(cls, **overrides) -> "TruthOptions":
        """All perturbations and disturbance torques off, then ``overrides`` applied (e.g. ``j2=True``)."""
        off = dict(
            j2=False,
            drag=False,
            srp=False,
            moon=False,
            gravity_gradient_torque=False,
            drag_torque=False,
            srp_torque=False,
            magnetic_torque=False,
        )
        off.update(overrides)
        return cls(**off)


def initial_state(
    r_eci: np.ndarray,
    v_eci: np.ndarray,
    q: np.ndarray,
    omega_body: np.ndarray,
    h_wheels: np.ndarray | None = None,
    n_wheels: int = 3,
) -> np.ndarray:
    """Pack ``(r_eci [m], v_eci [m/s], q, omega_body [rad/s], h_wheels [N m s])`` into a state vector.

    ``q`` is normalised; ``h_wheels`` defaults to ``n_wheels`` idle wheels.
    """
    h = np.zeros(n_wheels) if h_wheels is None else np.asarray(h_wheels, dtype=float).reshape(-1)
    q = np.asarray(q, dtype=float).reshape(4)
    nq = np.linalg.norm(q)
    if not np.isfinite(nq) or nq == 0.0:
        raise ValueError("q must be a non-zero finite quaternion")
    return np.concatenate(
        [
            np.asarray(r_eci, dtype=float).reshape(3),
            np.asarray(v_eci, dtype=float).reshape(3),
            q / nq,
            np.asarray(omega_body, dtype=float).reshape(3),
            h,
        ]
    )


@dataclass(frozen=True)
class TruthResult:
    """Sampled truth trajectory: ``t (K,)`` [s since the epoch] and the state split by name."""

    t: np.ndarray
    r_eci: np.ndarray
    v_eci: np.ndarray
    q: np.ndarray
    omega_body: np.ndarray
    h_wheels: np.ndarray


@dataclass(frozen=True)
class TruthDiagnostics:
    """Model outputs at one instant (body axes, SI): disturbance torques, field, surface forces."""

    l_gravity_gradient_body: np.ndarray
    l_drag_body: np.ndarray
    l_srp_body: np.ndarray
    l_residual_magnetic_body: np.ndarray
    l_magnetorquer_body: np.ndarray
    b_body: np.ndarray
    """Geomagnetic field [T]."""
    s_body: np.ndarray
    """Unit vector from the spacecraft to the Sun."""
    f_drag_body: np.ndarray
    f_srp_body: np.ndarray
    illumination: float
    """Visible fraction of the solar disc (configured shadow model)."""
    density: float
    """Atmospheric density [kg/m^3] (scaled)."""
    wheel_torque: np.ndarray
    """Motor torques actually applied (after limiting and the scale factors) [N m]."""
    wheel_friction: np.ndarray
    """Bearing friction torque on each rotor [N m] (:func:`wheel_friction_nb`)."""
    dipole: np.ndarray
    """Magnetorquer dipole actually applied [A m^2]."""

    @property
    def l_disturbance_body(self) -> np.ndarray:
        """Sum of the environmental disturbance torques [N m]."""
        return self.l_gravity_gradient_body + self.l_drag_body + self.l_srp_body + self.l_residual_magnetic_body


class TruthModel:
    """Compiled truth model of one spacecraft over a time span ``[0, duration]`` s after ``epoch`` (UTC).

    Owns the kernel inputs: ``flags``, ``params`` (a :data:`TRUTH_PARAMS` record) and ``eph`` (the
    tabulated ephemerides, module docstring), which a compiled closed loop passes straight to
    :func:`integrate_with_scratch_nb` / :func:`diagnostics_nb`. The inertia in Euler's equations is the platform
    inertia :func:`~gnbverify.dynamics.rigid_body.platform_inertia` (``inertia_body``).
    """

    def __init__(
        self,
        epoch,
        duration: float,
        spacecraft: Spacecraft = GNB,
        options: TruthOptions = TruthOptions(),
        atmosphere: AtmosphereTable = EXPONENTIAL_ATMOSPHERE,
    ) -> None:
        if duration <= 0.0:
            raise ValueError("duration must be positive")
        self.epoch = epoch
        self.duration = float(duration)
        self.spacecraft = spacecraft
        self.options = options
        self.flags = options.flags
        wheels = spacecraft.wheels
        self.n_wheels = wheels.count
        self.inertia_body = platform_inertia(spacecraft.inertia_body, wheels.axes_body, wheels.inertia)
        """Platform inertia J used in Euler's equations (rigid_body module docstring)."""
        if self.n_wheels > MAX_WHEELS:
            raise ValueError(f"at most {MAX_WHEELS} reaction wheels")
        p = np.zeros(1, dtype=TRUTH_PARAMS)[0]
        p["mass"] = spacecraft.mass
        p["density_scale"] = options.density_scale
        p["facets"] = spacecraft.facets
        p["inertia"] = self.inertia_body
        p["inertia_inv"] = np.linalg.inv(self.inertia_body)
        p["inertia_total"] = spacecraft.inertia_body
        p["n_wheels"] = self.n_wheels
        p["wheel_axes"][:, : self.n_wheels] = np.asarray(wheels.axes_body, dtype=float).reshape(3, self.n_wheels)
        p["wheel_h_max"] = wheels.h_max
        p["wheel_torque_max"] = wheels.torque_max
        p["wheel_inertia"] = wheels.inertia
        p["wheel_torque_scale"][: self.n_wheels] = wheels.torque_scale_array
        p["wheel_coulomb"] = wheels.coulomb_friction
        p["wheel_viscous"] = wheels.viscous_friction
        p["wheel_friction_speed"] = wheels.friction_speed
        p["dipole_max"] = spacecraft.magnetorquers.m_max
        p["dipole_matrix"] = spacecraft.magnetorquers.dipole_matrix
        p["residual_dipole"] = spacecraft.residual_dipole_body
        p["field"] = igrf_model(epoch, (0.0, self.duration), options.degree)
        self.params = p
        """The :data:`TRUTH_PARAMS` record."""
        self.eph = build_ephemeris(epoch, 0.0, self.duration)
        self.atm = atmosphere
        """Density against altitude (:class:`~gnbverify.orbit.accelerations.AtmosphereTable`)."""

    @property
    def state_size(self) -> int:
        return state_size(self.n_wheels)

    def initial_state(
        self, r_eci: np.ndarray, v_eci: np.ndarray, q: np.ndarray, omega_body: np.ndarray, h_wheels=None
    ) -> np.ndarray:
        """State vector for this spacecraft (see :func:`initial_state`); checks ``|h| <= h_max``."""
        s = initial_state(r_eci, v_eci, q, omega_body, h_wheels, self.n_wheels)
        if s.shape[0] != self.state_size:
            raise ValueError(f"expected {self.n_wheels} wheel momenta")
        if np.any(np.abs(s[I_H:]) > self.spacecraft.wheels.h_max):
            raise ValueError("initial wheel momentum exceeds h_max")
        return s

    def _commands(self, cmd_wheel_torque, cmd_dipole) -> np.void:
        return actuator_commands(cmd_wheel_torque, cmd_dipole, n_wheels=self.n_wheels)

    def _check_span(self, t0: float, t1: float) -> None:
        if t0 < 0.0 or t1 > self.duration * (1.0 + 1e-12):
            raise ValueError(f"time span [{t0}, {t1}] s outside the model span [0, {self.duration}] s")

    def step(
        self,
        state: np.ndarray,
        t: float,
        n_steps: int,
        cmd_wheel_torque: np.ndarray | None = None,
        cmd_dipole: np.ndarray | None = None,
        dt: float = 0.1,
    ) -> float:
        """Advance ``state`` (float64, modified in place) by ``n_steps`` steps of ``dt`` from ``t``; returns the end time."""
        cmd = self._commands(cmd_wheel_torque, cmd_dipole)
        if n_steps < 0 or dt <= 0.0:
            raise ValueError("n_steps must be >= 0 and dt > 0")
        self._check_span(t, t + n_steps * dt)
        if state.dtype != np.float64 or state.shape != (self.state_size,) or not state.flags.c_contiguous:
            raise ValueError("state must be a contiguous float64 vector of length state_size")
        return integrate_nb(state, float(t), float(dt), int(n_steps), cmd, self.flags, self.params, self.eph, self.atm)

    def propagate(
        self,
        state0: np.ndarray,
        duration: float,
        dt: float = 0.1,
        output_step: float = 10.0,
        cmd_wheel_torque: np.ndarray | None = None,
        cmd_dipole: np.ndarray | None = None,
        t0: float = 0.0,
    ) -> TruthResult:
        """Propagate from ``state0`` at ``t0`` for ``duration`` s with constant commands, sampling every ``output_step`` s."""
        steps_per_output = int(round(output_step / dt))
        n_out = int(round(duration / (steps_per_output * dt)))
        if steps_per_output < 1 or n_out < 1 or abs(n_out * steps_per_output * dt - duration) > 1e-9 * max(duration, 1):
            raise ValueError("duration must be a whole number of output steps, output_step a multiple of dt")
        cmd = self._commands(cmd_wheel_torque, cmd_dipole)
        self._check_span(t0, t0 + duration)
        state = np.array(state0, dtype=float)
        out = np.empty((n_out + 1, state.shape[0]))
        out[0] = state
        propagate_nb(state, float(t0), float(dt), steps_per_output, n_out, cmd, self.flags, self.params, self.eph,
                     self.atm, out[1:])
        t = t0 + np.arange(n_out + 1) * steps_per_output * dt
        return TruthResult(
            t=t,
            r_eci=out[:, I_R : I_R + 3],
            v_eci=out[:, I_V : I_V + 3],
            q=out[:, I_Q : I_Q + 4],
            omega_body=out[:, I_W : I_W + 3],
            h_wheels=out[:, I_H:],
        )

    def derivative(
        self,
        state: np.ndarray,
        t: float,
        cmd_wheel_torque: np.ndarray | None = None,
        cmd_dipole: np.ndarray | None = None,
        dt: float = 0.1,
    ) -> np.ndarray:
        """The state derivative at ``(t, state)`` with the commands limited as over a step of ``dt``."""
        cmd = self._commands(cmd_wheel_torque, cmd_dipole)
        self._check_span(t, t)
        s = np.ascontiguousarray(state, dtype=float)
        work = np.zeros(1, dtype=_WORK)
        _limit_commands_nb(s, cmd, float(dt), self.params, work[0])
        flags = self.flags | (_FLAG_MTQ if np.any(work[0]["dipole"] != 0.0) else 0)
        field_eci_nb(float(t), np.ascontiguousarray(s[I_R : I_R + 3]), self.params, self.eph, work[0]["b_eci"])
        dy = np.empty_like(s)
        derivative_nb(float(t), s, flags, self.params, self.eph, self.atm, dy, np.zeros(1, dtype=DIAGNOSTICS), work)
        return dy

    def diagnostics(
        self,
        state: np.ndarray,
        t: float,
        cmd_wheel_torque: np.ndarray | None = None,
        cmd_dipole: np.ndarray | None = None,
        dt: float = 0.1,
    ) -> TruthDiagnostics:
        """Disturbance torques, field and forces the model applies at ``(t, state)`` (``dt`` sets the wheel limit)."""
        cmd = self._commands(cmd_wheel_torque, cmd_dipole)
        self._check_span(t, t)
        diag = np.zeros(1, dtype=DIAGNOSTICS)
        tau_out = np.empty(self.n_wheels)
        m_out = np.empty(3)
        s = np.ascontiguousarray(state, dtype=float)
        diagnostics_nb(float(t), s, cmd, float(dt), self.flags, self.params, self.eph, self.atm, diag, tau_out, m_out)
        d = diag[0]

        def v(name: str) -> np.ndarray:
            return np.array(d[name])

        return TruthDiagnostics(
            l_gravity_gradient_body=v("torque_gg"),
            l_drag_body=v("torque_drag"),
            l_srp_body=v("torque_srp"),
            l_residual_magnetic_body=v("torque_mag"),
            l_magnetorquer_body=v("torque_mtq"),
            b_body=v("b_body"),
            s_body=v("s_body"),
            f_drag_body=v("force_drag"),
            f_srp_body=v("force_srp"),
            illumination=float(d["illumination"]),
            density=float(d["density"]),
            wheel_torque=tau_out,
            wheel_friction=np.array(d["wheel_friction"][: self.n_wheels]),
            dipole=m_out,
        )
