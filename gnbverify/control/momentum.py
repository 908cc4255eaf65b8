"""Mapping the control torque onto the reaction wheels, and momentum management.

Paper eqs. (hrwd) and (satur); Markley & Crassidis sec. 7.6 (momentum dumping, eq. 7.60 ff.).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def clip_dipole_into_nb(m: np.ndarray, m_max: float, out: np.ndarray) -> None:
    """Scale a dipole command so that no magnetorquer axis exceeds ``m_max`` (keeps its
    direction), into ``out`` (which may be ``m``)."""
    peak = max(abs(m[0]), abs(m[1]), abs(m[2]))
    out[:] = m
    if peak > m_max:
        k = m_max / peak
        for i in range(3):
            out[i] *= k


@njit(cache=True)
def wheel_torque_command_into_nb(
    torque_cmd_body: np.ndarray, omega_body: np.ndarray, h_wheels: np.ndarray, axes_body: np.ndarray,
    axes_pinv: np.ndarray, out: np.ndarray,
) -> None:
    """Wheel torques ``h' = -A* [L + omega x (A h)]`` (paper eq. hrwd), into ``out`` (N,).

    ``axes_body`` is the 3 x N distribution matrix A (identity for the GNB), ``axes_pinv`` its
    N x 3 pseudo-inverse A*. The wheels then exert ``-A h'`` on the body, which with the
    gyroscopic term of Euler's equations leaves exactly ``L`` (see the paper's proof).
    """
    hx, hy, hz = 0.0, 0.0, 0.0  # A h, the wheels' momentum in body axes
    for j in range(h_wheels.shape[0]):
        hx += axes_body[0, j] * h_wheels[j]
        hy += axes_body[1, j] * h_wheels[j]
        hz += axes_body[2, j] * h_wheels[j]
    # L + omega x (A h), then -A* of it
    lx = torque_cmd_body[0] + omega_body[1] * hz - omega_body[2] * hy
    ly = torque_cmd_body[1] + omega_body[2] * hx - omega_body[0] * hz
    lz = torque_cmd_body[2] + omega_body[0] * hy - omega_body[1] * hx
    for j in range(axes_pinv.shape[0]):
        out[j] = -(axes_pinv[j, 0] * lx + axes_pinv[j, 1] * ly + axes_pinv[j, 2] * lz)


@njit(cache=True)
def desat_dipole_paper_into_nb(h_body: np.ndarray, b_body: np.ndarray, torque_max: float, out: np.ndarray) -> None:
    """Desaturation dipole demand of paper eq. (satur), into ``out``: ``m = M_max (sign(h) x b) / |B|``,
    unlimited (the flight software limits it with :func:`clip_dipole_into_nb`).

    Its torque ``m x B = -M_max [sign(h) - (sign(h).b) b]`` opposes the wheel momentum in the
    plane normal to the field. The paper also commands the wheels with
    ``T_rw = -M_max sign(h)``; that is not implemented as a separate command, on purpose:
    the magnetorquers can make at most ``m_max |B|`` (~5 uN m in a 40 uT field), while
    ``M_max`` = 2 mN m, so a direct wheel command of that size would torque the body ~400
    times harder than the field can absorb. Here the attitude loop keeps the attitude and so
    moves the momentum the magnetic torque removes out of the wheels, which is the physical
    way the paper's mechanism works.
    """
    bn = np.sqrt(b_body[0] ** 2 + b_body[1] ** 2 + b_body[2] ** 2)
    if bn == 0.0:
        out[:] = 0.0
        return
    sx, sy, sz = np.sign(h_body[0]), np.sign(h_body[1]), np.sign(h_body[2])
    ux, uy, uz = b_body[0] / bn, b_body[1] / bn, b_body[2] / bn
    out[0] = torque_max * (sy * uz - sz * uy) / bn
    out[1] = torque_max * (sz * ux - sx * uz) / bn
    out[2] = torque_max * (sx * uy - sy * ux) / bn


@njit(cache=True)
def desat_dipole_cross_into_nb(h_body: np.ndarray, b_body: np.ndarray, gain: float, out: np.ndarray) -> None:
    """Cross-product momentum dumping demand ``m = k (h x B) / |B|^2`` (M&C eq. 7.61), unlimited,
    into ``out``.

    Its torque ``m x B = -k [h - (h.b) b]`` removes the wheel momentum normal to the field
    at the rate ``k`` [1/s].
    """
    b2 = b_body[0] ** 2 + b_body[1] ** 2 + b_body[2] ** 2
    if b2 == 0.0:
        out[:] = 0.0
        return
    k = gain / b2
    out[0] = k * (h_body[1] * b_body[2] - h_body[2] * b_body[1])
    out[1] = k * (h_body[2] * b_body[0] - h_body[0] * b_body[2])
    out[2] = k * (h_body[0] * b_body[1] - h_body[1] * b_body[0])
