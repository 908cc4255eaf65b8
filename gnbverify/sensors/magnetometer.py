"""Three-axis magnetometer on a boom (paper sec. 4: "attitude knowledge in the range of +-1 deg").

Measurement model (body axes, SI tesla):

    b_meas = (I + E) (A B_eci + B_dip(r_mag, m_bus)) + bias + sigma_n w,    w ~ N(0, I3) per sample,

* ``A B_eci``: the true field (``A`` the ECI-to-body attitude matrix, M&C eq. 2.125);
* ``B_dip``: the field of the spacecraft's own magnetic dipole ``m_bus`` (the residual dipole
  :attr:`gnbverify.spacecraft.Spacecraft.residual_dipole_body`, plus any commanded magnetorquer
  dipole passed at the call) at the sensor's position ``r_mag`` on the boom, the point-dipole
  field ``mu0/(4 pi) (3 (m.r_hat) r_hat - m) / |r|^3`` (Jackson, *Classical Electrodynamics*,
  3rd ed., eq. 5.56; the same form as M&C eq. 11.5). The dipole sits at the centre of mass. For
  the GNB defaults (2, -1, 3) mA m^2 at 0.30 m it is a constant 24 nT; a 0.12 A m^2 torquer
  would add up to 0.9 uT, which is why real flight software samples with the torquers off;
* ``I + E``: the constant calibration residual of the sensor's 3 x 3 response (Springmann & Cutler
  2012's linear model: scale factors on the diagonal of ``E``, ``N(0, scale_factor_sigma^2)``;
  axis misalignment and non-orthogonality off it, ``N(0, misalignment_sigma^2)`` [rad]), drawn per
  instance from a child stream (the noise stream is the same whatever their sigma);
* ``bias``: a constant per-instance calibration residual, ``N(0, bias_sigma^2)`` per axis;
* white noise ``sigma_n`` per axis.

Choice of ``sigma_n`` and ``bias_sigma`` (assumptions that reproduce the paper's +-1 deg): the
angular error of the measured direction about an axis normal to B is ``e_perp / |B|``, ``e_perp``
the error component along the other normal axis. We read +-1 deg as the 3-sigma bound of that
per-axis direction error at the weakest field on the orbit, |B| = 20 uT (600-730 km, dipole
equator about 21 uT, lower only in the South Atlantic Anomaly): ``3 sqrt(sigma_n^2 +
bias_sigma^2) / 20 uT = 1 deg``, i.e. 116 nT in total per axis, split equally into 80 nT white
noise and 80 nT bias. At |B| = 45 uT (near the poles) the same errors give 0.44 deg (3 sigma).
Quantisation (a 16-bit converter over +-100 uT resolves 3 nT) is far below the noise and not
modelled.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numba import njit

from ..spacecraft import GNB, Spacecraft

MU0_OVER_4PI = 1.0e-7
"""Vacuum permeability over 4 pi [T m / A] (CODATA 2018: 1.00000000055e-7)."""


@dataclass(frozen=True)
class MagnetometerParams:
    """Magnetometer error model and placement (SI)."""

    noise_sigma: float = 80e-9
    """White noise per axis [T] (80 nT; see the module docstring for the +-1 deg budget)."""
    bias_sigma: float = 80e-9
    """Per-axis standard deviation of the constant calibration bias, drawn per instance [T] (80 nT)."""
    scale_factor_sigma: float = 0.0
    """Relative 1-sigma scale-factor error per axis, drawn per instance (0: ideal; the scenario
    default is 0.5 %, :class:`gnbverify.config.scenario.MagnetometerCfg`)."""
    misalignment_sigma: float = 0.0
    """1-sigma off-diagonal element of the response matrix [rad], drawn per instance (0: ideal;
    scenario default 0.2 deg)."""
    position_body: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, -0.30]))
    """Sensor position relative to the centre of mass [m]: a 20 cm boom beyond the -z face (assumption)."""


class MagnetometerConfig(NamedTuple):
    """What :func:`magnetometer_measure_nb` reads (body axes, SI; built by :class:`Magnetometer`)."""

    residual_dipole_body: np.ndarray
    """The bus's residual dipole [A m^2] (the torquers' dipole is an input of each sample)."""
    position_body: np.ndarray
    """Sensor position relative to the centre of mass [m]."""
    bias_body: np.ndarray
    """This instance's constant calibration bias [T]."""
    response: np.ndarray
    """This instance's 3 x 3 response ``I + E`` (scale factors and misalignment)."""
    noise_sigma: float
    """White noise per axis [T]."""


@njit(cache=True)
def dipole_field_body_nb(position_body: np.ndarray, dipole_body: np.ndarray, out: np.ndarray) -> None:
    """Field [T] at ``position_body`` [m] of a point dipole ``dipole_body`` [A m^2] at the origin, into ``out``
    (which may be ``dipole_body`` itself: each component of the dipole is read before it is overwritten).

    ``B = mu0/(4 pi) (3 (m . r_hat) r_hat - m) / |r|^3`` (Jackson eq. 5.56).
    """
    r = np.sqrt(position_body[0] ** 2 + position_body[1] ** 2 + position_body[2] ** 2)
    ux = position_body[0] / r
    uy = position_body[1] / r
    uz = position_body[2] / r
    k = 3.0 * (dipole_body[0] * ux + dipole_body[1] * uy + dipole_body[2] * uz)
    scale = MU0_OVER_4PI / (r * r * r)
    out[0] = scale * (k * ux - dipole_body[0])
    out[1] = scale * (k * uy - dipole_body[1])
    out[2] = scale * (k * uz - dipole_body[2])


@njit(cache=True)
def magnetometer_measure_nb(
    a_body_eci: np.ndarray,
    b_eci: np.ndarray,
    torquer_dipole_body: np.ndarray,
    cfg: MagnetometerConfig,
    noise: np.ndarray,
    out_b_body: np.ndarray,
) -> None:
    """Measured field in body axes [T] into ``out_b_body`` (model in the module docstring).

    ``a_body_eci`` (3, 3) true attitude matrix, ``b_eci`` (3,) true field [T], ``torquer_dipole_body``
    (3,) the magnetorquer dipole during the sample [A m^2] (zero when they are off), ``cfg`` the
    sensor (:class:`MagnetometerConfig`), ``noise`` (3,) standard normals. ``out_b_body`` holds
    the dipole and then the field at the sensor on the way (no arrays of their own).
    """
    b = out_b_body
    for i in range(3):
        b[i] = cfg.residual_dipole_body[i] + torquer_dipole_body[i]
    dipole_field_body_nb(cfg.position_body, b, b)
    for i in range(3):
        b[i] += a_body_eci[i, 0] * b_eci[0] + a_body_eci[i, 1] * b_eci[1] + a_body_eci[i, 2] * b_eci[2]
    b0, b1, b2 = b[0], b[1], b[2]
    e = cfg.response
    for i in range(3):
        out_b_body[i] = e[i, 0] * b0 + e[i, 1] * b1 + e[i, 2] * b2 + cfg.bias_body[i] + cfg.noise_sigma * noise[i]


@njit(cache=True)
def _magnetometer_batch_nb(a_body_eci, b_eci, torquer_dipole_body, cfg, noise, out):
    for k in range(a_body_eci.shape[0]):
        magnetometer_measure_nb(a_body_eci[k], b_eci[k], torquer_dipole_body[k], cfg, noise[k], out[k])


class Magnetometer:
    """The boom magnetometer with its seeded random stream (thin wrapper over :func:`magnetometer_measure_nb`).

    ``seed`` (int or ``numpy.random.Generator``) draws the bias at construction, then three
    standard normals per sample in :meth:`measure` (or in bulk by :meth:`draw_noise` for a
    compiled loop that calls the kernel itself).
    """

    def __init__(
        self,
        params: MagnetometerParams = MagnetometerParams(),
        spacecraft: Spacecraft = GNB,
        seed: int | np.random.Generator | None = None,
    ) -> None:
        self.params = params
        self.rng = np.random.default_rng(seed)
        self.position_body = np.ascontiguousarray(params.position_body, dtype=float)
        self.residual_dipole_body = np.ascontiguousarray(spacecraft.residual_dipole_body, dtype=float)
        self.bias_body = self.rng.normal(0.0, params.bias_sigma, size=3)
        """Constant calibration bias of this instance [T], body axes."""
        z = self.rng.spawn(1)[0].standard_normal((3, 3))
        off = ~np.eye(3, dtype=bool)
        self.response = np.ascontiguousarray(np.eye(3) + np.where(off, params.misalignment_sigma * z,
                                                                  params.scale_factor_sigma * z))
        """This instance's response ``I + E`` (module docstring)."""

    @property
    def residual_dipole_field_body(self) -> np.ndarray:
        """Constant field of the residual dipole at the sensor [T] (torquers off)."""
        out = np.empty(3)
        dipole_field_body_nb(self.position_body, self.residual_dipole_body, out)
        return out

    @property
    def config(self) -> MagnetometerConfig:
        """The :class:`MagnetometerConfig` the kernel reads."""
        return MagnetometerConfig(self.residual_dipole_body, self.position_body, self.bias_body, self.response,
                                  float(self.params.noise_sigma))

    def draw_noise(self, n: int | None = None) -> np.ndarray:
        """Standard normals for ``n`` samples, ``(n, 3)`` (``(3,)`` for ``n=None``)."""
        return self.rng.standard_normal(3 if n is None else (n, 3))

    def measure(
        self, a_body_eci: np.ndarray, b_eci: np.ndarray, torquer_dipole_body: np.ndarray | None = None
    ) -> np.ndarray:
        """Measured field(s) [T] ``(..., 3)`` for attitude(s) ``(..., 3, 3)`` and true field(s) ``b_eci`` ``(..., 3)``.

        ``torquer_dipole_body`` ``(..., 3)`` [A m^2] is the commanded magnetorquer dipole during
        the sample (default: torquers off).
        """
        a = np.asarray(a_body_eci, dtype=float)
        b = np.asarray(b_eci, dtype=float)
        m_tq = np.zeros(3) if torquer_dipole_body is None else np.asarray(torquer_dipole_body, dtype=float)
        shape = np.broadcast_shapes(a.shape[:-2], b.shape[:-1], m_tq.shape[:-1])
        n = int(np.prod(shape))
        af = np.ascontiguousarray(np.broadcast_to(a, shape + (3, 3)).reshape(n, 3, 3))
        bf = np.ascontiguousarray(np.broadcast_to(b, shape + (3,)).reshape(n, 3))
        mf = np.ascontiguousarray(np.broadcast_to(m_tq, shape + (3,)).reshape(n, 3))
        out = np.empty((n, 3))
        _magnetometer_batch_nb(af, bf, mf, self.config, self.draw_noise(n), out)
        return out.reshape(shape + (3,))
