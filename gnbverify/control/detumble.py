"""Detumbling with magnetorquers: bang-bang B-dot and the rate-feedback "B-cross" law.

Paper section "Detumbling Maneuver", eqs. (detumbling) and (par1); Markley & Crassidis
sec. 7.5.2 (eqs. 7.48-7.55).

The proportional laws return their *demand*, unlimited: the flight software limits it to the
torquers' ``m_max`` (:func:`~gnbverify.control.momentum.clip_dipole_into_nb`) and records the demand,
so that a law asking for more than the torquers can give is seen (ADCS-MTQ-001). The bang-bang
branch asks for ``m_max`` by construction.

The torque of a dipole ``m`` in a field ``B`` is ``L = m x B`` (M&C eq. 3.159). The paper
writes the bang-bang branch as ``L = -b x m`` with the *unit* vector ``b``: that drops the
field magnitude (|B| ~ 20-50 uT, so it overstates the torque by a factor 2e4-5e4). Here the
laws return the commanded dipole; the truth model applies ``m x B`` with the true field, so
the torque is right by construction.
"""

from __future__ import annotations

import numpy as np
from numba import njit


DEG = np.pi / 180.0


def bdot_gain(orbit_period: float, xi_m: float, j_min: float) -> float:
    """``k_det = 4 pi / T_orb (1 + sin xi_m) J_min`` [N m s] (paper eq. par1, M&C eq. 7.55).

    ``xi_m`` [rad] is the inclination of the orbit to the geomagnetic equator, ``J_min`` the
    smallest principal moment of inertia [kg m^2].
    """
    return 4.0 * np.pi / orbit_period * (1.0 + np.sin(xi_m)) * j_min


def geomagnetic_inclination(orbit_normal_eci: np.ndarray, dipole_axis_eci: np.ndarray) -> float:
    """Inclination [rad] of the orbit plane to the geomagnetic equator: angle between the
    orbit normal and the dipole axis, folded into [0, pi/2] (only ``sin`` of it is used)."""
    n = orbit_normal_eci / np.linalg.norm(orbit_normal_eci)
    d = dipole_axis_eci / np.linalg.norm(dipole_axis_eci)
    ang = np.arccos(np.clip(abs(float(n @ d)), 0.0, 1.0))
    return float(ang)


@njit(cache=True)
def bang_bang_bdot_into_nb(b_dot_body: np.ndarray, m_max: float, out: np.ndarray) -> None:
    """Bang-bang B-dot dipole ``m = -m_max sign(b')`` (paper eq. par1), per axis, into ``out``."""
    for k in range(3):
        out[k] = -m_max * np.sign(b_dot_body[k])


@njit(cache=True)
def bcross_dipole_into_nb(omega_body: np.ndarray, b_body: np.ndarray, k_det: float, out: np.ndarray) -> None:
    """Rate-feedback dipole demand ``m = k_det (omega x b) / |B|`` (M&C eq. 7.48), unlimited, into ``out``.

    With ``b = B/|B|`` its torque is ``m x B = -k_det (b x omega) x b``, the paper's
    low-rate branch of eq. (detumbling): it damps the rate component normal to the field.
    """
    bn = np.sqrt(b_body[0] ** 2 + b_body[1] ** 2 + b_body[2] ** 2)
    if bn == 0.0:
        out[:] = 0.0
        return
    ux, uy, uz = b_body[0] / bn, b_body[1] / bn, b_body[2] / bn
    wx, wy, wz = omega_body[0], omega_body[1], omega_body[2]
    k = k_det / bn
    out[0] = k * (wy * uz - wz * uy)
    out[1] = k * (wz * ux - wx * uz)
    out[2] = k * (wx * uy - wy * ux)


@njit(cache=True)
def bdot_dipole_into_nb(b_dot_body: np.ndarray, b_body: np.ndarray, k_det: float, out: np.ndarray) -> None:
    """Proportional B-dot dipole demand ``m = -k_det b' / |B|`` (M&C eq. 7.49), unlimited, into ``out``.

    ``b'`` is the measured rate of change of the unit field direction in body axes. For a field
    fixed in inertial space ``b' = -omega x b``, so this is the B-cross law of
    :func:`bcross_dipole_into_nb` with the rate taken from the magnetometer alone (M&C sec. 7.5.2):
    it needs no rate estimate. The field's own rotation along the orbit (about twice the orbital
    rate) enters ``b'`` too, which sets the law's residual rate of ~2 n.
    """
    bn = np.sqrt(b_body[0] ** 2 + b_body[1] ** 2 + b_body[2] ** 2)
    if bn == 0.0:
        out[:] = 0.0
        return
    k = -k_det / bn
    for i in range(3):
        out[i] = k * b_dot_body[i]


@njit(cache=True)
def detumble_dipole_into_nb(
    omega_body: np.ndarray,
    b_body: np.ndarray,
    b_dot_body: np.ndarray,
    k_det: float,
    m_max: float,
    switch_rate: float,
    out: np.ndarray,
) -> None:
    """Paper eq. (detumbling), into ``out``: bang-bang B-dot while ``|omega| >= switch_rate``
    (1 deg/s in the paper), the B-cross rate feedback below it (its demand, unlimited; ``m_max``
    is the bang-bang level). Inputs are flight-software estimates."""
    w = np.sqrt(omega_body[0] ** 2 + omega_body[1] ** 2 + omega_body[2] ** 2)
    if w >= switch_rate:
        bang_bang_bdot_into_nb(b_dot_body, m_max, out)
    else:
        bcross_dipole_into_nb(omega_body, b_body, k_det, out)
