"""Six two-axis Sun sensors, one per face of the GNB (paper sec. 4, table ``sussens``).

Geometry (one sensor): a pinhole over a square detector of 30 mm x 30 mm. In the sensor frame
``(u, v, n)`` (``n`` the outward face normal, ``u``, ``v`` along the detector edges) the Sun spot
falls at the focal-plane coordinates ``(t_u, t_v) = (s.u / s.n, s.v / s.n)`` (tangents of the two
Sun angles). Interpretation of the paper's "FOV 90.62 deg (min) - 107.92 deg (max)": the full cone
angle of one sensor varies with azimuth, as a square field does. It is 90.62 deg along the detector
axes and 107.92 deg along the diagonals, so the field is ``|t_u|, |t_v| <= tan(45.31 deg)`` clipped
by ``t_u^2 + t_v^2 <= tan^2(53.96 deg)`` (a bare square of half-width 45.31 deg would reach 55.0 deg
on its diagonals; the circular clip is the sensor housing's aperture). The six fields cover
99.94 % of the sphere (tested against an analytic integral); the paper quotes 99.8 %, which a
53.34 deg diagonal half-angle would give (ours is 53.96 deg: close, not equal). The gaps are the
eight cube-corner directions, 54.74 deg from every face normal.

Error model of one sensor, applied in this order (all documented defaults of :class:`SunSensorParams`):

* misalignment bias: a constant small rotation of the sensor frame, drawn once per instance,
  ``N(0, bias_sigma^2)`` about each body axis (calibration and mounting residual);
* white noise: the measured direction is the true one rotated by an isotropic random angle,
  ``N(0, noise_sigma^2)`` along each of two tangent axes (``u``-aligned and its normal);
* scale factor: ``t_u``, ``t_v`` multiplied by ``1 + k``, ``k ~ N(0, scale_factor_sigma^2)`` drawn
  once per sensor (the pinhole's height over the detector known to a calibration residual): no
  error at the boresight, ``k t / (1 + t^2)`` rad off-axis (0.29 deg at 45 deg for k = 1 %);
* quantisation: ``t_u``, ``t_v`` rounded to the pixel pitch ``tan(0.422 deg)`` (0.422 deg per
  pixel at the boresight, finer off-axis as for any flat detector).

The paper's "accuracy < 1.25 deg RMS" is read as the RMS of the total angle between measured and
true Sun direction of one sensor, all three terms included, at the boresight. ``noise_sigma`` is
derived from it: ``2 sigma_n^2 + 2 sigma_b^2 + 2 p^2/12 = 1.25^2`` (p = pitch). The split of
the budget (``bias_sigma`` = 0.3 deg per axis) is our assumption: the paper gives only the total.

Availability: no output from a sensor when the illumination fraction (an input, e.g. from
:mod:`gnbverify.environment.eclipse`) is below ``min_illumination`` or the Sun is outside its
field. Earth albedo is neglected (in LEO it can bias a coarse Sun sensor by several degrees
when the lit Earth fills its field; not in the paper's model).

Combined output: the unit vector along the sum of the measured unit vectors of the sensors that
see the Sun, the maximiser of ``sum_i s . s_i`` (Wahba's loss, M&C eq. 5.3, for one direction with
equal weights), which is the maximum-likelihood combination for equal, independent, isotropic
errors. At most two faces see the Sun at once (a direction within 53.96 deg of three orthogonal
axes does not exist).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from ..attitude import axis_angle_to_quat, quat_to_dcm
from ..spacecraft import FACE_NORMALS_BODY

DEG = np.pi / 180.0


@dataclass(frozen=True)
class SunSensorParams:
    """Parameters of the six identical Sun sensors (SI: radians)."""

    fov_min: float = 90.62 * DEG
    """Full field-of-view angle along the detector axes [rad] (90.62 deg, paper table ``sussens``)."""
    fov_max: float = 107.92 * DEG
    """Full field-of-view angle along the detector diagonals [rad] (107.92 deg, paper table ``sussens``)."""
    accuracy_rms: float = 1.25 * DEG
    """RMS total angular error of one sensor at the boresight [rad] (1.25 deg, paper table ``sussens``)."""
    resolution: float = 0.422 * DEG
    """Angular size of one pixel at the boresight [rad] (0.422 deg/pixel, paper table ``sussens``)."""
    bias_sigma: float = 0.3 * DEG
    """Per-axis standard deviation of each sensor's constant misalignment [rad] (0.3 deg; assumption)."""
    min_illumination: float = 0.1
    """Smallest visible fraction of the solar disc that gives an output (assumption: 10 %)."""
    scale_factor_sigma: float = 0.0
    """Relative 1-sigma focal-plane scale error of each sensor, drawn per instance (0: ideal; the
    scenario default is 1 %, :class:`gnbverify.config.scenario.SunSensorsCfg`)."""

    @property
    def tan_half_min(self) -> float:
        """``tan(fov_min / 2)``: half-width of the square field in focal-plane units."""
        return float(np.tan(0.5 * self.fov_min))

    @property
    def tan_half_max(self) -> float:
        """``tan(fov_max / 2)``: radius of the circular clip in focal-plane units."""
        return float(np.tan(0.5 * self.fov_max))

    @property
    def pixel_pitch(self) -> float:
        """Pixel pitch in focal-plane units, ``tan(resolution)``."""
        return float(np.tan(self.resolution))

    @property
    def noise_sigma(self) -> float:
        """Per-axis white-noise standard deviation [rad] that closes the accuracy budget.

        ``sigma_n = sqrt((accuracy^2 - 2 bias_sigma^2 - resolution^2 / 6) / 2)``: at the boresight
        the misalignment acts through its two tilt components and each quantised axis adds a
        uniform error of variance ``resolution^2 / 12``. Raises ``ValueError`` if bias and
        quantisation alone exceed the accuracy.
        """
        var = self.accuracy_rms**2 - 2.0 * self.bias_sigma**2 - self.resolution**2 / 6.0
        if var < 0.0:
            raise ValueError("bias and quantisation exceed the stated Sun-sensor accuracy")
        return float(np.sqrt(0.5 * var))


class SunSensorConfig(NamedTuple):
    """What :func:`sun_sensors_measure_nb` reads of the six sensors (body axes, SI; built by
    :class:`SunSensorArray` from :class:`SunSensorParams` and its misalignment draw)."""

    normals_body: np.ndarray
    """Outward normal of each sensor, (k, 3)."""
    u_body: np.ndarray
    """Detector u axis of each sensor, (k, 3)."""
    v_body: np.ndarray
    """Detector v axis of each sensor, (k, 3)."""
    misalignment: np.ndarray
    """Constant rotation of each sensor, (k, 3, 3): measured direction = ``misalignment @ s_true``."""
    scale_factor: np.ndarray
    """Focal-plane scale of each sensor, (k,): measured tangents = ``scale_factor`` x true ones."""
    tan_half_min: float
    """:attr:`SunSensorParams.tan_half_min`."""
    tan_half_max: float
    """:attr:`SunSensorParams.tan_half_max`."""
    pixel_pitch: float
    """:attr:`SunSensorParams.pixel_pitch`."""
    noise_sigma: float
    """:attr:`SunSensorParams.noise_sigma` [rad]."""
    min_illumination: float


def detector_axes(normals_body: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Detector axes ``(u, v)`` of each sensor, ``(n, 3)`` each: ``u`` the next body axis, ``v = n x u``."""
    normals = np.asarray(normals_body, dtype=float)
    k = np.argmax(np.abs(normals), axis=1)
    u = np.eye(3)[(k + 1) % 3]
    return u, np.cross(normals, u)


@njit(cache=True)
def sun_sensor_in_fov_nb(
    s_body: np.ndarray, n: np.ndarray, u: np.ndarray, v: np.ndarray, tan_half_min: float, tan_half_max: float
) -> bool:
    """True if the unit direction ``s_body`` lies in the square, circle-clipped field of one sensor."""
    sn = s_body[0] * n[0] + s_body[1] * n[1] + s_body[2] * n[2]
    if sn <= 0.0:
        return False
    tu = (s_body[0] * u[0] + s_body[1] * u[1] + s_body[2] * u[2]) / sn
    tv = (s_body[0] * v[0] + s_body[1] * v[1] + s_body[2] * v[2]) / sn
    return abs(tu) <= tan_half_min and abs(tv) <= tan_half_min and tu * tu + tv * tv <= tan_half_max * tan_half_max


@njit(cache=True)
def perturb_unit_vector_nb(
    mx: float, my: float, mz: float, ref: np.ndarray, d1: float, d2: float
) -> tuple[float, float, float]:
    """Rotate the unit vector ``m`` by the tangent-plane error ``d = d1 e1 + d2 e2`` [rad], exactly.

    ``e1`` is ``ref`` projected normal to ``m`` (a detector axis; must not be parallel to ``m``),
    ``e2 = m x e1``; the result is ``cos|d| m + sin|d| d/|d|`` (the exponential map of the
    sphere), so with ``d1, d2 ~ N(0, sigma^2)`` the angular error is isotropic with
    ``E[angle^2] = 2 sigma^2`` exactly. Shared by the Sun-sensor and star-tracker models.
    """
    rm = ref[0] * mx + ref[1] * my + ref[2] * mz
    e1x, e1y, e1z = ref[0] - rm * mx, ref[1] - rm * my, ref[2] - rm * mz
    e1n = np.sqrt(e1x * e1x + e1y * e1y + e1z * e1z)
    e1x, e1y, e1z = e1x / e1n, e1y / e1n, e1z / e1n
    e2x = my * e1z - mz * e1y
    e2y = mz * e1x - mx * e1z
    e2z = mx * e1y - my * e1x
    theta = np.sqrt(d1 * d1 + d2 * d2)
    c = np.cos(theta)
    k = np.sin(theta) / theta if theta > 0.0 else 1.0
    return (
        c * mx + k * (d1 * e1x + d2 * e2x),
        c * my + k * (d1 * e1y + d2 * e2y),
        c * mz + k * (d1 * e1z + d2 * e2z),
    )


@njit(cache=True)
def _measure_one_face_nb(
    s_body: np.ndarray,
    n: np.ndarray,
    u: np.ndarray,
    v: np.ndarray,
    misalignment: np.ndarray,
    scale: float,
    pixel_pitch: float,
    noise_sigma: float,
    noise: np.ndarray,
    out: np.ndarray,
) -> bool:
    """Measured unit Sun vector of one sensor into ``out``: misalign, rotate by noise, scale, quantise.

    ``noise`` holds two standard normals. Returns False if the noisy spot leaves the detector
    plane (``s.n <= 0``, possible only for a Sun at the edge and a many-sigma draw).
    """
    r = misalignment
    mx = r[0, 0] * s_body[0] + r[0, 1] * s_body[1] + r[0, 2] * s_body[2]
    my = r[1, 0] * s_body[0] + r[1, 1] * s_body[1] + r[1, 2] * s_body[2]
    mz = r[2, 0] * s_body[0] + r[2, 1] * s_body[1] + r[2, 2] * s_body[2]
    mx, my, mz = perturb_unit_vector_nb(mx, my, mz, u, noise_sigma * noise[0], noise_sigma * noise[1])
    mn = mx * n[0] + my * n[1] + mz * n[2]
    if mn <= 0.0:
        return False
    tu = scale * (mx * u[0] + my * u[1] + mz * u[2]) / mn
    tv = scale * (mx * v[0] + my * v[1] + mz * v[2]) / mn
    if pixel_pitch > 0.0:
        tu = pixel_pitch * np.floor(tu / pixel_pitch + 0.5)
        tv = pixel_pitch * np.floor(tv / pixel_pitch + 0.5)
    norm = np.sqrt(1.0 + tu * tu + tv * tv)
    for i in range(3):
        out[i] = (n[i] + tu * u[i] + tv * v[i]) / norm
    return True


@njit(cache=True)
def sun_sensors_measure_nb(
    a_body_eci: np.ndarray,
    sun_eci: np.ndarray,
    illumination: float,
    cfg: SunSensorConfig,
    noise: np.ndarray,
    out_s_body: np.ndarray,
    out_face_s_body: np.ndarray,
    out_face_valid: np.ndarray,
) -> int:
    """Measure the Sun with every sensor and combine; return the number of sensors that see it.

    Inputs: ``a_body_eci`` (3, 3) true attitude matrix (M&C eq. 2.125), ``sun_eci`` (3,) direction
    from the spacecraft to the Sun (any length), ``illumination`` the visible fraction of the solar
    disc; ``cfg`` the sensors (:class:`SunSensorConfig`), ``noise`` (k, 2) standard normals. Outputs (overwritten): ``out_s_body`` (3,) the
    combined unit vector, NaN when no sensor sees the Sun; ``out_face_s_body`` (k, 3) per-sensor
    vectors (NaN where invalid); ``out_face_valid`` (k,) bool. While the sensors measure,
    ``out_s_body`` holds the true unit Sun vector in body axes (no array of its own); the combined
    vector replaces it at the end.
    """
    s = out_s_body
    for i in range(3):
        s[i] = a_body_eci[i, 0] * sun_eci[0] + a_body_eci[i, 1] * sun_eci[1] + a_body_eci[i, 2] * sun_eci[2]
    sn = np.sqrt(s[0] ** 2 + s[1] ** 2 + s[2] ** 2)
    for i in range(3):
        s[i] /= sn
    lit = illumination >= cfg.min_illumination
    ax = ay = az = 0.0
    count = 0
    for f in range(cfg.normals_body.shape[0]):
        n, u, v = cfg.normals_body[f], cfg.u_body[f], cfg.v_body[f]
        ok = lit and sun_sensor_in_fov_nb(s, n, u, v, cfg.tan_half_min, cfg.tan_half_max)
        if ok:
            ok = _measure_one_face_nb(s, n, u, v, cfg.misalignment[f], cfg.scale_factor[f], cfg.pixel_pitch,
                                      cfg.noise_sigma, noise[f], out_face_s_body[f])
        out_face_valid[f] = ok
        if ok:
            count += 1
            ax += out_face_s_body[f, 0]
            ay += out_face_s_body[f, 1]
            az += out_face_s_body[f, 2]
        else:
            out_face_s_body[f, :] = np.nan
    if count == 0:
        out_s_body[:] = np.nan
        return 0
    an = np.sqrt(ax * ax + ay * ay + az * az)
    out_s_body[0] = ax / an
    out_s_body[1] = ay / an
    out_s_body[2] = az / an
    return count


@njit(cache=True)
def _sun_sensors_batch_nb(a_body_eci, sun_eci, illumination, cfg, noise, out_s_body, out_face_s_body, out_face_valid,
                          out_count):
    for k in range(a_body_eci.shape[0]):
        out_count[k] = sun_sensors_measure_nb(a_body_eci[k], sun_eci[k], illumination[k], cfg, noise[k], out_s_body[k],
                                              out_face_s_body[k], out_face_valid[k])


@njit(cache=True)
def _fov_mask_batch_nb(s_body, normals_body, u_body, v_body, tan_half_min, tan_half_max, out):
    for k in range(s_body.shape[0]):
        for f in range(normals_body.shape[0]):
            out[k, f] = sun_sensor_in_fov_nb(
                s_body[k], normals_body[f], u_body[f], v_body[f], tan_half_min, tan_half_max
            )


@dataclass(frozen=True, eq=False)
class SunSensorReading:
    """Output of :meth:`SunSensorArray.measure` (leading batch shape ``(...)`` of the inputs)."""

    valid: np.ndarray
    """At least one sensor sees the Sun, ``(...)`` bool."""
    s_body: np.ndarray
    """Combined measured unit Sun vector in body axes, ``(..., 3)``; NaN where not valid."""
    n_sensors: np.ndarray
    """Number of sensors that see the Sun, ``(...)`` int."""
    sensor_valid: np.ndarray
    """Per-sensor availability, ``(..., k)`` bool (k = 6, face order of ``FACE_NORMALS_BODY``)."""
    sensor_s_body: np.ndarray
    """Per-sensor measured unit vectors, ``(..., k, 3)``; NaN where not valid."""


class SunSensorArray:
    """The six Sun sensors with their seeded random stream (thin wrapper over :func:`sun_sensors_measure_nb`).

    ``seed`` (an int or a ``numpy.random.Generator``) drives everything random: the misalignments
    are drawn at construction, the scale factors from a child stream (``Generator.spawn``, so the
    noise stream is the same whatever their sigma), then each :meth:`measure` draws ``(6, 2)``
    standard normals per sample. A compiled closed loop calls the kernel directly with :attr:`config` and noise
    pre-drawn by :meth:`draw_noise`.
    """

    def __init__(
        self,
        params: SunSensorParams = SunSensorParams(),
        seed: int | np.random.Generator | None = None,
        normals_body: np.ndarray = FACE_NORMALS_BODY,
    ) -> None:
        self.params = params
        self.rng = np.random.default_rng(seed)
        self.normals_body = np.ascontiguousarray(normals_body, dtype=float)
        u, v = detector_axes(self.normals_body)
        self.u_body = np.ascontiguousarray(u)
        self.v_body = np.ascontiguousarray(v)
        k = self.normals_body.shape[0]
        phi = self.rng.normal(0.0, params.bias_sigma, size=(k, 3))
        angle = np.linalg.norm(phi, axis=1)
        axis = np.where(angle[:, None] > 0.0, phi, np.array([1.0, 0.0, 0.0]))
        self.misalignment = np.ascontiguousarray(quat_to_dcm(axis_angle_to_quat(axis, angle)))
        """Constant rotation of each sensor (k, 3, 3): measured direction = ``misalignment @ s_true``."""
        self.scale_factor = 1.0 + params.scale_factor_sigma * self.rng.spawn(1)[0].standard_normal(k)
        """Focal-plane scale of each sensor (k,)."""

    @property
    def config(self) -> SunSensorConfig:
        """The :class:`SunSensorConfig` the kernel reads."""
        p = self.params
        return SunSensorConfig(self.normals_body, self.u_body, self.v_body, self.misalignment, self.scale_factor,
                               p.tan_half_min,
                               p.tan_half_max, p.pixel_pitch, p.noise_sigma, p.min_illumination)

    def draw_noise(self, n: int | None = None) -> np.ndarray:
        """Standard normals for ``n`` samples, ``(n, k, 2)`` (``(k, 2)`` for ``n=None``)."""
        k = self.normals_body.shape[0]
        return self.rng.standard_normal((k, 2) if n is None else (n, k, 2))

    def in_fov(self, s_body: np.ndarray) -> np.ndarray:
        """Which sensors have the unit direction(s) ``s_body`` ``(..., 3)`` in their field, ``(..., k)``."""
        s = np.asarray(s_body, dtype=float)
        flat = np.ascontiguousarray(s.reshape(-1, 3))
        out = np.empty((flat.shape[0], self.normals_body.shape[0]), dtype=np.bool_)
        p = self.params
        _fov_mask_batch_nb(flat, self.normals_body, self.u_body, self.v_body, p.tan_half_min, p.tan_half_max, out)
        return out.reshape(s.shape[:-1] + (self.normals_body.shape[0],))

    def measure(
        self, a_body_eci: np.ndarray, sun_eci: np.ndarray, illumination: np.ndarray | float = 1.0
    ) -> SunSensorReading:
        """Measure the Sun: true attitude(s) ``(..., 3, 3)``, Sun direction(s) ``(..., 3)``, illumination ``(...)``."""
        a = np.asarray(a_body_eci, dtype=float)
        s = np.asarray(sun_eci, dtype=float)
        lit = np.asarray(illumination, dtype=float)
        shape = np.broadcast_shapes(a.shape[:-2], s.shape[:-1], lit.shape)
        n = int(np.prod(shape))
        k = self.normals_body.shape[0]
        af = np.ascontiguousarray(np.broadcast_to(a, shape + (3, 3)).reshape(n, 3, 3))
        sf = np.ascontiguousarray(np.broadcast_to(s, shape + (3,)).reshape(n, 3))
        lf = np.ascontiguousarray(np.broadcast_to(lit, shape).reshape(n))
        noise = self.draw_noise(n)
        out_s = np.empty((n, 3))
        out_face = np.empty((n, k, 3))
        out_valid = np.empty((n, k), dtype=np.bool_)
        out_count = np.empty(n, dtype=np.int64)
        _sun_sensors_batch_nb(af, sf, lf, self.config, noise, out_s, out_face, out_valid, out_count)
        return SunSensorReading(
            valid=(out_count > 0).reshape(shape),
            s_body=out_s.reshape(shape + (3,)),
            n_sensors=out_count.reshape(shape),
            sensor_valid=out_valid.reshape(shape + (k,)),
            sensor_s_body=out_face.reshape(shape + (k, 3)),
        )
