"""Rigid spacecraft with reaction wheels: Euler's equations, quaternion kinematics, actuator limits.

Paper eq. ``euler`` extended with the wheels as in the proof under eq. ``hrwd``: with
``H = J omega + A_w h`` the total angular momentum in body axes (eq. ``pp``),

    J omega' = (J omega + A_w h) x omega + M_d + L_ext - A_w h',     h' = tau_w,

(M&C eqs. 3.147-3.149 / 7.3). ``A_w`` (3 x N) holds the wheel spin axes, ``h`` the N wheel
momenta and ``tau_w`` the motor torques acting on the rotors.

Which ``J`` and which ``h``: here ``h_k`` is the *absolute* axial angular momentum of rotor k,
``I_w (Omega_k + a_k . omega)`` (``Omega_k`` the rotor rate relative to the body), so that
``h_k' = tau_k`` holds exactly, and ``J`` is the inertia of the spacecraft with the rotors'
axial inertias removed, ``J = J_total - I_w A_w A_w^T`` (:func:`platform_inertia`). The paper
writes ``J`` for the total inertia and ``h' = tau`` together, which neglects the rotor coupling
term ``I_w a_k . omega'`` (0.1 % for the GNB); the form above has no such approximation.

Kinematics ``q' = 1/2 U(omega) q = 1/2 Xi(q) omega`` (paper; M&C eq. 3.20-3.21).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..attitude import quat_to_dcm


@njit(cache=True, inline="always")
def euler_rate_into_nb(omega, h_wheels, inertia, inertia_inv, axes, torque_body, wheel_torque, out):
    """Body angular acceleration ``omega'`` [rad/s^2] from Euler's equations with wheels, into ``out``.

    ``J omega' = (J omega + A_w h) x omega + L - A_w tau_w`` (paper eqs. euler, pp; see module
    docstring). ``torque_body`` is the sum of disturbance and external control torques [N m],
    ``wheel_torque`` the N motor torques on the rotors [N m], ``axes`` the 3 x N matrix ``A_w``.
    Inlined into its callers: the call with its eight array arguments cost about as much as the
    arithmetic (~15 ns per truth derivative, ``benchmarks/README.md``).
    """
    wx = omega[0]
    wy = omega[1]
    wz = omega[2]
    hx = inertia[0, 0] * wx + inertia[0, 1] * wy + inertia[0, 2] * wz
    hy = inertia[1, 0] * wx + inertia[1, 1] * wy + inertia[1, 2] * wz
    hz = inertia[2, 0] * wx + inertia[2, 1] * wy + inertia[2, 2] * wz
    rx = torque_body[0]
    ry = torque_body[1]
    rz = torque_body[2]
    for k in range(axes.shape[1]):
        ax = axes[0, k]
        ay = axes[1, k]
        az = axes[2, k]
        hx += ax * h_wheels[k]
        hy += ay * h_wheels[k]
        hz += az * h_wheels[k]
        rx -= ax * wheel_torque[k]
        ry -= ay * wheel_torque[k]
        rz -= az * wheel_torque[k]
    rx += hy * wz - hz * wy
    ry += hz * wx - hx * wz
    rz += hx * wy - hy * wx
    out[0] = inertia_inv[0, 0] * rx + inertia_inv[0, 1] * ry + inertia_inv[0, 2] * rz
    out[1] = inertia_inv[1, 0] * rx + inertia_inv[1, 1] * ry + inertia_inv[1, 2] * rz
    out[2] = inertia_inv[2, 0] * rx + inertia_inv[2, 1] * ry + inertia_inv[2, 2] * rz


@njit(cache=True)
def quat_rate_into_nb(q, omega, out):
    """Quaternion rate ``q' = 1/2 U(omega) q`` (paper; M&C eq. 3.20), scalar-last, into ``out``."""
    q1 = q[0]
    q2 = q[1]
    q3 = q[2]
    q4 = q[3]
    w1 = 0.5 * omega[0]
    w2 = 0.5 * omega[1]
    w3 = 0.5 * omega[2]
    out[0] = w3 * q2 - w2 * q3 + w1 * q4
    out[1] = -w3 * q1 + w1 * q3 + w2 * q4
    out[2] = w2 * q1 - w1 * q2 + w3 * q4
    out[3] = -w1 * q1 - w2 * q2 - w3 * q3


@njit(cache=True)
def wheel_torque_limited_into_nb(cmd, h_wheels, h_max, torque_max, dt, out):
    """Motor torques the wheels actually deliver over a step of ``dt`` seconds, into ``out``.

    Each command is clipped to ``[-torque_max, torque_max]``; then a wheel is not driven past
    its momentum capacity: the torque is limited so that ``h + tau dt`` stays in
    ``[-h_max, h_max]`` (a wheel at ``+h_max`` accepts only spin-down commands, and vice
    versa). Held over the step, ``h' = tau`` integrates exactly, so ``|h| <= h_max`` always.
    """
    for k in range(cmd.shape[0]):
        tau = min(max(cmd[k], -torque_max), torque_max)
        up = max((h_max - h_wheels[k]) / dt, 0.0)
        down = min((-h_max - h_wheels[k]) / dt, 0.0)
        out[k] = min(max(tau, down), up)


@njit(cache=True)
def dipole_limited_into_nb(cmd, m_max, out):
    """Magnetorquer dipole clipped per body axis to ``[-m_max, m_max]`` [A m^2], into ``out``."""
    for k in range(3):
        out[k] = min(max(cmd[k], -m_max), m_max)


def platform_inertia(inertia_total: np.ndarray, axes_body: np.ndarray, wheel_inertia: float) -> np.ndarray:
    """``J_total - I_w A_w A_w^T``: the inertia to use with absolute wheel momenta (module docstring)."""
    a = np.asarray(axes_body, dtype=float)
    return np.asarray(inertia_total, dtype=float) - wheel_inertia * a @ a.T


def total_momentum_eci(
    q: np.ndarray, omega_body: np.ndarray, h_wheels: np.ndarray, inertia: np.ndarray, axes_body: np.ndarray
) -> np.ndarray:
    """Total angular momentum in ECI ``A(q)^T (J omega + A_w h)`` [N m s] (paper eq. pp), batched."""
    h_body = np.einsum("ij,...j->...i", inertia, omega_body) + np.einsum("ij,...j->...i", axes_body, h_wheels)
    return np.einsum("...ji,...j->...i", quat_to_dcm(q), h_body)


def kinetic_energy(
    omega_body: np.ndarray, h_wheels: np.ndarray, inertia: np.ndarray, axes_body: np.ndarray, wheel_inertia: float
) -> np.ndarray:
    """Rotational kinetic energy [J] of platform + rotors, batched.

    With absolute rotor momenta ``h`` and platform inertia ``J`` (module docstring), the energy
    is ``1/2 omega^T J omega + sum_k h_k^2 / (2 I_w)``; it is constant for a torque-free body
    with idle wheels and changes by ``sum tau_k Omega_k`` when the motors work.
    """
    w = np.asarray(omega_body, dtype=float)
    h = np.asarray(h_wheels, dtype=float)
    return 0.5 * np.einsum("...i,ij,...j->...", w, inertia, w) + 0.5 * np.sum(h * h, axis=-1) / wheel_inertia
