"""Star tracker of the AeroAstro Miniature Star Tracker (MST) class (paper sec. 4, table ``starssens``).

The paper gives mass, size, power, "accuracy +-70 arc seconds" and "stars tracked > 9", and a
start-up of at most 60 minutes (sec. "Detumbling Maneuver"). Everything else is an assumption,
stated on the parameter that carries it (:class:`StarTrackerParams`):

* Field of view: a 30 deg full-cone circular field. We found no published MST figure (the
  AeroAstro coarse-tracker papers, Zenick & McGuire and Seng et al. SSC05-XI-7, give mass, power
  and 100 arcsec accuracy but no FOV in the excerpts available); 30 deg is typical of the
  miniature "coarse" trackers of that generation and, with ``V <= 5.5``, puts >= 10 stars in view
  over most of the sky.
* Boresight: body +z (the camera looks along +x; -x is avoided because a camera kept away from the
  Sun would often put an anti-parallel tracker towards it; configurable).
* Error model, two output modes that agree:

  (a) vector mode (:meth:`StarTracker.measure`, what QUEST uses in the paper): each tracked star's
  measured body direction is the true one, rotated by the tracker's constant misalignment, then by
  an isotropic tangent error of ``star_sigma`` = 70 arcsec per axis (1 sigma). With the nominal
  9-10 tracked stars this gives the least-squares attitude a cross-boresight error of
  70/sqrt(9) = 23 arcsec (1 sigma), i.e. the paper's +-70 arcsec read as a 3-sigma
  cross-boresight figure. The roll (about-boresight) error follows from the geometry: for stars
  spread over a 15 deg half-angle field it is about 5x the cross-boresight error (Liebe 2002,
  "Accuracy performance of star trackers - a tutorial", IEEE TAES 38(2): ratio
  ``1 / (0.3825 FOV)``), which the paper does not mention. Given the observer's barycentric
  velocity, the true direction is the apparent one, aberrated (:mod:`gnbverify.sensors.aberration`).

  (b) quaternion mode (:meth:`StarTracker.measure_quaternion`, the MST's own output): the true
  attitude composed with the misalignment and a random rotation ``dtheta ~ N(0, P)``, ``P =
  star_sigma^2 [sum_i (I - b_i b_i^T)]^-1`` over the tracked stars ``b_i`` (the QUEST
  measurement-model covariance, Shuster & Oh 1981; M&C sec. 5.5), so it has the statistics of (a)
  solved optimally. It has no aberration (the closed loop uses the vector mode).

* Availability (:class:`TrackerStatus`): no output before ``startup_time`` (60 min) after
  power-on; above ``max_rate`` (1 deg/s, star smearing; the AeroAstro FAR-MST variant was developed
  precisely to extend this); when the Sun is within ``sun_exclusion`` (45 deg) of the boresight and
  the spacecraft is not in full shadow; when the Earth blinds or hides the field (below); when the
  Moon is within ``moon_exclusion`` (20 deg = 15 deg half-FOV + 5 deg baffle margin, phase
  neglected); with fewer than ``min_stars`` (4) identifiable stars (the paper: "at least eight stars
  to have 90 % of probability to find four stars in the FOV"). Typical nanosatellite trackers quote
  30-45 deg Sun and 15-30 deg Earth-limb exclusions; the MST's are not published.

* Earth, split by illumination (:func:`earth_blinds_nb`). The *sunlit* Earth and its bright
  atmosphere scatter light into the baffle: blinded when any sunlit point of the Earth raised by
  ``atmosphere_height`` (100 km) is seen within ``earth_exclusion`` (25 deg) of the boresight
  (:func:`sunlit_earth_in_cone_nb`; "sunlit" is the top of the air column in sunlight, i.e. the Sun
  less than ``acos(R_E / (R_E + atmosphere_height))`` = 10.1 deg below the local horizon). The
  *dark* Earth only occults stars: blinded when the Earth raised by ``dark_limb_height`` (0: the
  hard limb) is within ``dark_earth_exclusion`` of the boresight, by default the half field of view
  (15 deg): no part of the field lies on the disc. Stars behind that disc are never tracked, so a
  smaller ``dark_earth_exclusion`` leaves a partly occulted field with fewer stars. Source of the
  split: observatories in low orbit state the two limbs separately, the dark one much smaller --
  HST keeps 15.5 deg from any illuminated part of the Earth but only 7.6 deg from the dark limb
  (HST Primer, Cycle 11, sec. 2.4; 15 and 5 deg in Chaisson, *The Hubble Wars*, p. 72), Chandra
  10 deg from the bright Earth and nothing from the dark one (Proposers' Observatory Guide, ch. 3)
  -- and star-tracker stray-light analyses treat the Sun and the Earth's *albedo* as the sources
  (Appl. Opt. 56(15):4480, 2017; baffles sized for them: Arnoux, Proc. SPIE 2864, 1996).
  Plausible range of ``dark_earth_exclusion``: 5 deg (HST's dark-limb margin: an occulting edge,
  star identification on a partly occulted field) to 25 deg (the sunlit value: a baffle that
  cannot tell). ``dark_earth_exclusion = earth_exclusion`` with ``dark_limb_height =
  atmosphere_height`` is the former single test (the raised limb within 25 deg, night or day).

Star selection: the catalogue is cut at ``vmag_limit`` (5.5), close companions merged
(:data:`gnbverify.sensors.catalog.UNRESOLVED_SEPARATION`), sorted brightest first; the stars in view
are those within the FOV half-angle of the boresight (the paper's "sort of eclipse condition"),
and the ``max_tracked`` (10, the paper's "> 9") brightest are tracked. The search uses a sky index
(:class:`SkyIndex`): equal-angle cube-face cells, each listing the stars within FOV radius + cell
radius of its centre, so one call scans ~80 candidates instead of ~2,900 stars.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from numba import njit

from ..attitude import axis_angle_to_quat, quat_multiply_nb, quat_to_dcm, quat_to_dcm_nb
from ..constants import R_EARTH
from ..estimation.wahba import quest_covariance_nb
from .aberration import aberrate_into_nb
from .catalog import UNRESOLVED_SEPARATION, StarCatalog, load_catalog
from .exclusions import DARK_EARTH_EXCLUSION, DARK_LIMB_HEIGHT, DEFAULT_FOV_DEG, TrackerExclusions
from .sun_sensors import perturb_unit_vector_nb

DEG = np.pi / 180.0
ARCSEC = DEG / 3600.0

DEFAULT_FOV = DEFAULT_FOV_DEG * DEG
"""Default full cone angle of the field of view [rad] (assumption; module docstring)."""


class TrackerStatus(enum.IntEnum):
    """Availability status of the star tracker: its output is valid only when ``OK``."""

    OK = 0
    STARTING = 1
    """Still inside the start-up time after power-on."""
    RATE = 2
    """Angular rate above the tracking limit."""
    SUN = 3
    """Sun inside the Sun exclusion cone (and the spacecraft not in full shadow)."""
    EARTH = 4
    """Earth limb (plus atmosphere) inside the Earth exclusion angle."""
    MOON = 5
    """Moon inside the Moon exclusion cone."""
    FEW_STARS = 6
    """Fewer than ``min_stars`` catalogue stars in the field of view."""


@dataclass(frozen=True)
class StarTrackerParams:
    """Star-tracker model parameters (SI: radians, seconds, metres); see the module docstring."""

    fov: float = DEFAULT_FOV
    """Full cone angle of the circular field of view [rad] (30 deg; assumption)."""
    boresight_body: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    """Boresight unit vector in body axes (+z; the camera is +x)."""
    vmag_limit: float = 5.5
    """Faintest visual magnitude detected (assumption)."""
    max_tracked: int = 10
    """Most stars tracked at once, the brightest in view (paper: "> 9")."""
    min_stars: int = 4
    """Fewest stars for an output (paper sec. "Attitude Determination": four stars in the FOV)."""
    star_sigma: float = 70.0 * ARCSEC
    """Per-star, per-axis direction noise, 1 sigma [rad] (70 arcsec: +-70 arcsec as 3 sigma with 9 stars)."""
    misalignment_sigma: float = 10.0 * ARCSEC
    """Per-axis 1-sigma constant misalignment of the tracker in the body, drawn per instance [rad] (assumption)."""
    sun_exclusion: float = 45.0 * DEG
    """Sun exclusion half-angle from the boresight [rad] (assumption, typical)."""
    earth_exclusion: float = 25.0 * DEG
    """Smallest allowed angle from the boresight to the *sunlit* Earth and its bright atmosphere [rad]
    (assumption, typical)."""
    atmosphere_height: float = 100.0e3
    """Height of the bright atmosphere above the Earth's radius [m], for the sunlit test."""
    dark_earth_exclusion: float = DARK_EARTH_EXCLUSION
    """Smallest allowed angle from the boresight to the *dark* Earth's limb [rad] (half FOV; module docstring)."""
    dark_limb_height: float = DARK_LIMB_HEIGHT
    """Height of the dark limb above the Earth's radius [m]: the disc that occults stars (0: the hard limb)."""
    moon_exclusion: float = 20.0 * DEG
    """Moon exclusion half-angle from the boresight [rad] (15 deg half-FOV + 5 deg baffle margin)."""
    startup_time: float = 3600.0
    """Time from power-on to the first output [s] (paper: "maximum time 60 minutes"; worst case)."""
    max_rate: float = 1.0 * DEG
    """Largest angular rate at which it tracks [rad/s] (assumption)."""
    catalog: str = "bsc5"
    """Name of the onboard catalogue (:func:`gnbverify.sensors.catalog.load_catalog`)."""
    min_separation: float = UNRESOLVED_SEPARATION
    """Closer stars blend; the fainter is dropped from the onboard catalogue [rad]."""
    index_cells_per_face: int = 16
    """Resolution of the sky index: cells per cube-face edge (16: cells of about 5.6 deg)."""

    def __post_init__(self) -> None:
        if self.min_stars < 2 or self.max_tracked < self.min_stars:
            raise ValueError("need 2 <= min_stars <= max_tracked (two stars fix an attitude)")
        if not 0.0 < self.fov < np.pi:
            raise ValueError("the field of view must be a cone of full angle in (0, pi)")
        for name in ("sun_exclusion", "earth_exclusion", "dark_earth_exclusion", "moon_exclusion"):
            if not 0.0 <= getattr(self, name) < np.pi:
                raise ValueError(f"{name} must be an angle in [0, pi) rad, got {getattr(self, name)!r}")
        if self.atmosphere_height < 0.0 or self.dark_limb_height < 0.0:
            raise ValueError("atmosphere_height and dark_limb_height must be >= 0 m")

    @property
    def exclusions(self) -> TrackerExclusions:
        """The geometric exclusions (:class:`TrackerExclusions`)."""
        return TrackerExclusions(float(self.sun_exclusion), float(self.earth_exclusion),
                                 float(self.atmosphere_height), float(self.dark_earth_exclusion),
                                 float(self.dark_limb_height))


class StarTrackerConfig(NamedTuple):
    """What the star-tracker kernels read (body axes, SI; built by :class:`StarTracker` from
    :class:`StarTrackerParams`, its misalignment draw, its onboard catalogue and sky index)."""

    boresight_body: np.ndarray
    x_sensor_body: np.ndarray
    """Detector x axis (the noise axes)."""
    misalignment: np.ndarray
    """Constant misalignment ``M`` (3, 3): measured body vectors are ``M A r``."""
    q_misalignment: np.ndarray
    """The same as a quaternion ``q_M``."""
    star_eci: np.ndarray
    """Catalogue unit vectors (m, 3), brightest first (:attr:`SkyIndex.star_eci`)."""
    cell_start: np.ndarray
    """Sky-index cell offsets (:class:`SkyIndex`)."""
    cell_stars: np.ndarray
    """Sky-index candidate lists (:class:`SkyIndex`)."""
    n_side: int
    fov: float
    sun_exclusion: float
    earth_exclusion: float
    atmosphere_height: float
    dark_earth_exclusion: float
    dark_limb_height: float
    moon_exclusion: float
    startup_time: float
    max_rate: float
    min_stars: int
    star_sigma: float


# --- sky index -------------------------------------------------------------------------------

@njit(cache=True)
def sky_cell_nb(v: np.ndarray, n_side: int) -> int:
    """Cell of direction ``v`` in the equal-angle cube-face grid of ``6 n_side^2`` cells.

    Face ``2k`` (``2k+1``) is centred on body/ECI axis ``+e_k`` (``-e_k``); on it the two in-face
    coordinates are ``atan(v_a / |v_k|)`` and ``atan(v_b / |v_k|)`` in [-pi/4, pi/4], ``a = k+1``,
    ``b = k+2`` (mod 3), each split into ``n_side`` equal intervals.
    """
    ax, ay, az = abs(v[0]), abs(v[1]), abs(v[2])
    if ax >= ay and ax >= az:
        k = 0
    elif ay >= az:
        k = 1
    else:
        k = 2
    major = v[k]
    face = 2 * k + (0 if major >= 0.0 else 1)
    scale = 2.0 / np.pi  # maps [-pi/4, pi/4] to [-0.5, 0.5]
    xa = np.arctan(v[(k + 1) % 3] / abs(major)) * scale + 0.5
    xb = np.arctan(v[(k + 2) % 3] / abs(major)) * scale + 0.5
    i = min(max(int(xa * n_side), 0), n_side - 1)
    j = min(max(int(xb * n_side), 0), n_side - 1)
    return (face * n_side + i) * n_side + j


def _cell_direction(face: int, xa: np.ndarray, xb: np.ndarray) -> np.ndarray:
    """Unit direction on ``face`` at in-face angles ``xa``, ``xb`` [rad] (inverse of :func:`sky_cell_nb`)."""
    k, sign = face // 2, (1.0 if face % 2 == 0 else -1.0)
    v = np.zeros(np.broadcast(xa, xb).shape + (3,))
    v[..., k] = sign
    v[..., (k + 1) % 3] = np.tan(xa)
    v[..., (k + 2) % 3] = np.tan(xb)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


@dataclass(frozen=True, eq=False)
class SkyIndex:
    """Per-cell candidate lists (CSR form) for a cone search of fixed half-angle.

    Cell ``c`` lists, in ascending star order, every star within ``half_angle + radius_c`` of the
    cell centre, ``radius_c`` the largest centre-to-corner angle (a cell is a geodesic
    quadrilateral, so its farthest point from the centre is a corner). A cone of ``half_angle``
    around any direction of the cell therefore holds only listed stars (triangle inequality).
    """

    star_eci: np.ndarray
    """Star unit vectors (m, 3), the order the candidate lists refer to."""
    cell_start: np.ndarray
    """Candidates of cell ``c`` are ``cell_stars[cell_start[c]:cell_start[c + 1]]``, (6 n^2 + 1,) int64."""
    cell_stars: np.ndarray
    """Concatenated candidate lists, int64."""
    n_side: int
    half_angle: float
    """Cone half-angle the index was built for [rad]."""

    @classmethod
    def build(cls, star_eci: np.ndarray, half_angle: float, n_side: int) -> "SkyIndex":
        """Index the unit vectors ``star_eci`` (m, 3) for cones of ``half_angle`` [rad]."""
        stars = np.ascontiguousarray(star_eci, dtype=float)
        edges = np.linspace(-0.25 * np.pi, 0.25 * np.pi, n_side + 1)
        mids = 0.5 * (edges[:-1] + edges[1:])
        centres, radii = [], []
        for face in range(6):
            ia, ib = np.meshgrid(np.arange(n_side), np.arange(n_side), indexing="ij")
            c = _cell_direction(face, mids[ia], mids[ib])
            r = np.zeros((n_side, n_side))
            for da in (0, 1):
                for db in (0, 1):
                    corner = _cell_direction(face, edges[ia + da], edges[ib + db])
                    r = np.maximum(r, np.arccos(np.clip(np.sum(c * corner, -1), -1.0, 1.0)))
            centres.append(c.reshape(-1, 3))
            radii.append(r.ravel())
        centre = np.concatenate(centres)
        reach = np.minimum(half_angle + np.concatenate(radii) + 1e-9, np.pi)
        member = (centre @ stars.T) >= np.cos(reach)[:, None]
        cell, star = np.nonzero(member)
        start = np.zeros(centre.shape[0] + 1, dtype=np.int64)
        np.cumsum(np.bincount(cell, minlength=centre.shape[0]), out=start[1:])
        return cls(stars, start, star.astype(np.int64), int(n_side), float(half_angle))

    def cone(self, boresight_eci: np.ndarray) -> np.ndarray:
        """Indices of all stars within ``half_angle`` of the unit ``boresight_eci``, ascending."""
        out = np.empty(self.star_eci.shape[0], dtype=np.int64)
        b = np.ascontiguousarray(boresight_eci, dtype=float)
        n = stars_in_cone_nb(b, self.star_eci, self.cell_start, self.cell_stars, self.n_side, np.cos(self.half_angle),
                             out, b, 2.0)
        return out[:n].copy()


@njit(cache=True)
def stars_in_cone_nb(
    boresight_eci: np.ndarray,
    star_eci: np.ndarray,
    cell_start: np.ndarray,
    cell_stars: np.ndarray,
    n_side: int,
    cos_half_angle: float,
    out_index: np.ndarray,
    occulter_eci: np.ndarray,
    cos_occulter: float,
) -> int:
    """Write into ``out_index`` the first ``len(out_index)`` stars (in index order) with
    ``star . boresight >= cos_half_angle`` and not hidden by an occulting disc, ``star .
    occulter_eci <= cos_occulter`` (``cos_occulter >= 1``: none); return how many were written.

    With the catalogue sorted brightest first, these are the brightest visible stars in the cone.
    """
    c = sky_cell_nb(boresight_eci, n_side)
    bx, by, bz = boresight_eci[0], boresight_eci[1], boresight_eci[2]
    ox, oy, oz = occulter_eci[0], occulter_eci[1], occulter_eci[2]
    cap = out_index.shape[0]
    n = 0
    for p in range(cell_start[c], cell_start[c + 1]):
        if n >= cap:
            break
        s = cell_stars[p]
        if (star_eci[s, 0] * bx + star_eci[s, 1] * by + star_eci[s, 2] * bz >= cos_half_angle
                and star_eci[s, 0] * ox + star_eci[s, 1] * oy + star_eci[s, 2] * oz <= cos_occulter):
            out_index[n] = s
            n += 1
    return n


# --- availability ------------------------------------------------------------------------------

_N_EDGE = 32
"""Samples of the exclusion cone's edge over the Earth in :func:`sunlit_earth_in_cone_nb`."""
_COS_EDGE_STEP = float(np.cos(2.0 * np.pi / _N_EDGE))
_SIN_EDGE_STEP = float(np.sin(2.0 * np.pi / _N_EDGE))
NO_EARTH_IN_CONE = -2.0
"""What :func:`sunlit_earth_in_cone_nb` returns when no point of the Earth is in the cone."""


@njit(cache=True)
def _unit_normal_nb(x: float, y: float, z: float) -> tuple[float, float, float]:
    """A unit vector normal to the unit vector ``(x, y, z)``."""
    if abs(z) < 0.9:  # (x, y, z) x e_z
        n = np.sqrt(x * x + y * y)
        return y / n, -x / n, 0.0
    n = np.sqrt(y * y + z * z)  # (x, y, z) x e_x
    return 0.0, z / n, -y / n


@njit(cache=True)
def _cos_of_limit_nb(limit: float) -> float:
    """``cos(limit)`` for an angular limit [rad], so that ``angle < limit`` reads ``cos(angle) >
    _cos_of_limit_nb(limit)`` for an angle in [0, pi] without an arccos; -2 (always) past pi."""
    return np.cos(limit) if limit <= np.pi else -2.0


@njit(cache=True)
def sunlit_earth_in_cone_nb(bx: float, by: float, bz: float, r_eci: np.ndarray, sun_dir: np.ndarray,
                            half_angle: float, height: float, stop_above: float = np.inf) -> float:
    """Largest ``g . s`` over the points of the sphere of radius ``R_E + height`` that the spacecraft
    at ``r_eci`` sees within ``half_angle`` of the unit direction ``b``; ``g`` the point's unit
    geocentric vector, ``s`` the unit Sun direction (``sun_dir``, any length; its parallax, below
    5e-5 rad, is neglected). It is the sine of the Sun's elevation at the most sunlit point in the
    cone; :data:`NO_EARTH_IN_CONE` if no point of the sphere is in it.

    The points in the cone form a region ``S`` of the sphere; ``g . s`` has one maximum on the whole
    sphere, the subsolar point, so its maximum on ``S`` is there if ``S`` holds it, otherwise on
    the boundary of ``S``: (a) the arc of the limb circle inside the cone, exactly: the tangent
    point at azimuth ``phi`` about the nadir is ``g = sin(rho) r_hat + cos(rho) (cos(phi) e1 +
    sin(phi) e2)`` (``sin(rho) = (R_E + height) / |r|``, ``e1`` towards the boresight), a sinusoid
    in ``phi`` maximised in closed form over ``|phi| <= phi_max``, ``cos(phi_max) = (cos(half_angle)
    - cos(rho) cos(beta)) / (sin(rho) sin(beta))``, ``beta`` the boresight's nadir angle; (b) the
    cone's edge where it lies on the disc, sampled at 32 azimuths (ray-sphere intersections) with
    a parabolic refinement of the best sample. Against a dense brute-force search over 150 random
    geometries it is within 2e-3 in ``g . s`` (0.12 deg of solar elevation at the terminator;
    ``tests/test_sensors_star_tracker.py`` checks 2.5e-3).

    Every candidate (the arc's maximum, an edge sample) is a lower bound of the result, since the
    refinement only raises the best sample; so with ``stop_above`` the search returns the first
    candidate above it (a lower bound, still above ``stop_above``), and whether the result exceeds
    ``stop_above`` is exactly as without it.
    """
    r1 = R_EARTH + height
    rn = np.sqrt(r_eci[0] ** 2 + r_eci[1] ** 2 + r_eci[2] ** 2)
    if rn <= r1:
        return 1.0  # inside the sphere: treated as looking at sunlit air
    hx, hy, hz = r_eci[0] / rn, r_eci[1] / rn, r_eci[2] / rn
    sin_rho = r1 / rn
    cos_rho = np.sqrt(1.0 - sin_rho * sin_rho)
    cos_beta = -(bx * hx + by * hy + bz * hz)
    if cos_beta <= _cos_of_limit_nb(np.arcsin(sin_rho) + half_angle):  # beta >= the limit
        return NO_EARTH_IN_CONE
    sn = np.sqrt(sun_dir[0] ** 2 + sun_dir[1] ** 2 + sun_dir[2] ** 2)
    sx, sy, sz = sun_dir[0] / sn, sun_dir[1] / sn, sun_dir[2] / sn
    cos_h, sin_h = np.cos(half_angle), np.sin(half_angle)
    sr = sx * hx + sy * hy + sz * hz
    # the subsolar point, if visible (s . r_hat > R1 / |r|) and in the cone
    if sr > sin_rho:
        lx, ly, lz = r1 * sx - r_eci[0], r1 * sy - r_eci[1], r1 * sz - r_eci[2]
        if lx * bx + ly * by + lz * bz >= cos_h * np.sqrt(lx * lx + ly * ly + lz * lz):
            return 1.0
    best = NO_EARTH_IN_CONE
    # (a) the limb arc, in closed form
    e1x, e1y, e1z = bx + cos_beta * hx, by + cos_beta * hy, bz + cos_beta * hz
    sin_beta = np.sqrt(e1x * e1x + e1y * e1y + e1z * e1z)
    if sin_beta > 1e-12:
        e1x, e1y, e1z = e1x / sin_beta, e1y / sin_beta, e1z / sin_beta
    else:
        e1x, e1y, e1z = _unit_normal_nb(hx, hy, hz)
    e2x, e2y, e2z = hy * e1z - hz * e1y, hz * e1x - hx * e1z, hx * e1y - hy * e1x
    num = cos_h - cos_rho * cos_beta
    den = sin_rho * sin_beta
    if den > 1e-15:
        c_star = num / den
    else:
        c_star = -2.0 if num <= 0.0 else 2.0
    if c_star <= 1.0:
        c_star = max(c_star, -1.0)
        s1 = sx * e1x + sy * e1y + sz * e1z
        s2 = abs(sx * e2x + sy * e2y + sz * e2z)
        if np.arctan2(s2, s1) <= np.arccos(c_star):
            best = sin_rho * sr + cos_rho * np.sqrt(s1 * s1 + s2 * s2)
        else:
            best = sin_rho * sr + cos_rho * (c_star * s1 + np.sqrt(1.0 - c_star * c_star) * s2)
        if best > stop_above:
            return best
    # (b) the cone's edge over the disc, sampled; NaN where the edge misses the disc. Kept of the
    # samples: the first, the previous, the best and its neighbours (for the refinement)
    f1x, f1y, f1z = _unit_normal_nb(bx, by, bz)
    f2x, f2y, f2z = by * f1z - bz * f1y, bz * f1x - bx * f1z, bx * f1y - by * f1x
    c, s = 1.0, 0.0
    c_rr = rn * rn - r1 * r1
    k_best = -1
    v_first = v_prev = v_best = vm = vp = np.nan
    for k in range(_N_EDGE):
        ux = cos_h * bx + sin_h * (c * f1x + s * f2x)
        uy = cos_h * by + sin_h * (c * f1y + s * f2y)
        uz = cos_h * bz + sin_h * (c * f1z + s * f2z)
        ru = r_eci[0] * ux + r_eci[1] * uy + r_eci[2] * uz
        disc = ru * ru - c_rr
        v = np.nan
        if ru < 0.0 and disc >= 0.0:
            t = -ru - np.sqrt(disc)
            v = ((r_eci[0] + t * ux) * sx + (r_eci[1] + t * uy) * sy + (r_eci[2] + t * uz) * sz) / r1
        if k == k_best + 1:
            vp = v
        if v > best:
            best = v
            if best > stop_above:
                return best
            k_best, v_best, vm = k, v, v_prev
        if k == 0:
            v_first = v
        v_prev = v
        c, s = c * _COS_EDGE_STEP - s * _SIN_EDGE_STEP, s * _COS_EDGE_STEP + c * _SIN_EDGE_STEP
    if k_best >= 0:
        if k_best == 0:
            vm = v_prev  # the last sample, the first one's neighbour round the edge
        if k_best == _N_EDGE - 1:
            vp = v_first
        curv = 2.0 * v_best - vm - vp
        if not (np.isnan(vm) or np.isnan(vp)) and curv > 0.0:
            best = min(v_best + (vp - vm) ** 2 / (8.0 * curv), 1.0)
    return best


@njit(cache=True)
def earth_blinds_nb(bx: float, by: float, bz: float, r_eci: np.ndarray, sun_dir: np.ndarray,
                    earth_exclusion: float, atmosphere_height: float, dark_earth_exclusion: float,
                    dark_limb_height: float) -> bool:
    """Whether the Earth blinds a tracker with unit boresight ``b`` at ``r_eci`` (module docstring).

    Dark Earth: ``angle(b, nadir) < asin((R_E + dark_limb_height) / |r|) + dark_earth_exclusion``.
    Sunlit Earth: some point of the sphere of radius ``R1 = R_E + atmosphere_height`` seen within
    ``earth_exclusion`` of ``b`` has the top of its air column in sunlight, ``g . s > -sin(tau)``,
    ``cos(tau) = R_E / R1`` (the Sun less than ``tau`` below the local horizon;
    :func:`sunlit_earth_in_cone_nb`).
    """
    rn = np.sqrt(r_eci[0] ** 2 + r_eci[1] ** 2 + r_eci[2] ** 2)
    cos_nadir = -(bx * r_eci[0] + by * r_eci[1] + bz * r_eci[2]) / rn
    if cos_nadir > _cos_of_limit_nb(np.arcsin(min((R_EARTH + dark_limb_height) / rn, 1.0)) + dark_earth_exclusion):
        return True
    q = R_EARTH / (R_EARTH + atmosphere_height)
    lit = -np.sqrt(max(1.0 - q * q, 0.0))
    return sunlit_earth_in_cone_nb(bx, by, bz, r_eci, sun_dir, earth_exclusion, atmosphere_height, lit) > lit


@njit(cache=True)
def sun_earth_status_nb(bx: float, by: float, bz: float, r_eci: np.ndarray, sun_dir: np.ndarray,
                        illumination: float, ex: TrackerExclusions) -> int:
    """``SUN``, ``EARTH`` or ``OK`` for the unit boresight ``b`` (ECI): the Sun within
    ``sun_exclusion`` while the spacecraft is not in full shadow (``illumination > 0``), then
    :func:`earth_blinds_nb`. ``sun_dir`` the Sun direction from the spacecraft (any length)."""
    if illumination > 0.0:
        sn = np.sqrt(sun_dir[0] ** 2 + sun_dir[1] ** 2 + sun_dir[2] ** 2)
        if (bx * sun_dir[0] + by * sun_dir[1] + bz * sun_dir[2]) / sn > np.cos(ex.sun_exclusion):
            return TrackerStatus.SUN
    if earth_blinds_nb(bx, by, bz, r_eci, sun_dir, ex.earth_exclusion, ex.atmosphere_height,
                       ex.dark_earth_exclusion, ex.dark_limb_height):
        return TrackerStatus.EARTH
    return TrackerStatus.OK


@njit(cache=True)
def sun_earth_status_batch_nb(boresight_eci: np.ndarray, r_eci: np.ndarray, sun_dir: np.ndarray,
                              illumination: np.ndarray, ex: TrackerExclusions, out: np.ndarray) -> None:
    """:func:`sun_earth_status_nb` for every boresight ``(m, 3)`` (unit) at every sample ``(n, 3)``
    of position, Sun direction and illumination, into ``out`` ``(m, n)``.

    The same tests as :func:`sun_earth_status_nb`, each limit compared as a cosine there and here,
    with what depends on the sample alone (the norms, the cosines of the dark-Earth and
    Earth-in-cone limits) computed once per sample rather than once per boresight; only the boresights that have some of the Earth's sphere in their cone reach the
    sunlit-Earth search (:func:`sunlit_earth_in_cone_nb`, stopped at the first sunlit candidate)."""
    cos_sun = np.cos(ex.sun_exclusion)
    q = R_EARTH / (R_EARTH + ex.atmosphere_height)
    lit = -np.sqrt(max(1.0 - q * q, 0.0))
    r1 = R_EARTH + ex.atmosphere_height
    for k in range(r_eci.shape[0]):
        r = r_eci[k]
        s = sun_dir[k]
        sunlit = illumination[k] > 0.0
        sn = np.sqrt(s[0] ** 2 + s[1] ** 2 + s[2] ** 2)
        rn = np.sqrt(r[0] ** 2 + r[1] ** 2 + r[2] ** 2)
        cos_dark = _cos_of_limit_nb(np.arcsin(min((R_EARTH + ex.dark_limb_height) / rn, 1.0))
                                    + ex.dark_earth_exclusion)
        inside = rn <= r1
        hx, hy, hz = r[0] / rn, r[1] / rn, r[2] / rn
        cos_cone = _cos_of_limit_nb(np.arcsin(min(r1 / rn, 1.0)) + ex.earth_exclusion)
        for i in range(boresight_eci.shape[0]):
            bx, by, bz = boresight_eci[i, 0], boresight_eci[i, 1], boresight_eci[i, 2]
            if sunlit and (bx * s[0] + by * s[1] + bz * s[2]) / sn > cos_sun:
                out[i, k] = TrackerStatus.SUN
                continue
            cos_nadir = -(bx * r[0] + by * r[1] + bz * r[2]) / rn
            if cos_nadir > cos_dark or inside:
                out[i, k] = TrackerStatus.EARTH
                continue
            cos_beta = -(bx * hx + by * hy + bz * hz)
            if cos_beta <= cos_cone:
                out[i, k] = TrackerStatus.OK  # no point of the sphere in the cone
            elif sunlit_earth_in_cone_nb(bx, by, bz, r, s, ex.earth_exclusion, ex.atmosphere_height, lit) > lit:
                out[i, k] = TrackerStatus.EARTH
            else:
                out[i, k] = TrackerStatus.OK


@njit(cache=True)
def star_tracker_status_nb(
    a_body_eci: np.ndarray,
    omega_body: np.ndarray,
    r_eci: np.ndarray,
    sun_eci: np.ndarray,
    moon_eci: np.ndarray,
    illumination: float,
    time_since_power_on: float,
    cfg: StarTrackerConfig,
    out_boresight_eci: np.ndarray,
) -> int:
    """Availability status (:class:`TrackerStatus`) and the boresight in ECI (``A^T b``) into ``out_boresight_eci``.

    ``r_eci`` spacecraft position [m]; ``sun_eci``, ``moon_eci`` directions from the spacecraft
    (any length); ``illumination`` visible solar fraction (the Sun blinds only if > 0). In order:
    start-up, rate, Sun and Earth (:func:`sun_earth_status_nb`: the sunlit and the dark Earth),
    Moon.
    """
    b = cfg.boresight_body
    for i in range(3):
        out_boresight_eci[i] = a_body_eci[0, i] * b[0] + a_body_eci[1, i] * b[1] + a_body_eci[2, i] * b[2]
    bx, by, bz = out_boresight_eci[0], out_boresight_eci[1], out_boresight_eci[2]
    if time_since_power_on < cfg.startup_time:
        return TrackerStatus.STARTING
    if omega_body[0] ** 2 + omega_body[1] ** 2 + omega_body[2] ** 2 > cfg.max_rate * cfg.max_rate:
        return TrackerStatus.RATE
    ex = TrackerExclusions(cfg.sun_exclusion, cfg.earth_exclusion, cfg.atmosphere_height,
                           cfg.dark_earth_exclusion, cfg.dark_limb_height)
    status = sun_earth_status_nb(bx, by, bz, r_eci, sun_eci, illumination, ex)
    if status != TrackerStatus.OK:
        return status
    mn = np.sqrt(moon_eci[0] ** 2 + moon_eci[1] ** 2 + moon_eci[2] ** 2)
    if (bx * moon_eci[0] + by * moon_eci[1] + bz * moon_eci[2]) / mn > np.cos(cfg.moon_exclusion):
        return TrackerStatus.MOON
    return TrackerStatus.OK


@njit(cache=True)
def _stars_in_view_nb(cfg: StarTrackerConfig, boresight_eci: np.ndarray, r_eci: np.ndarray,
                      out_index: np.ndarray) -> int:
    """The brightest stars within the half FOV of ``boresight_eci`` and not behind the Earth raised
    by ``dark_limb_height`` seen from ``r_eci``, at most ``len(out_index)``."""
    rn = np.sqrt(r_eci[0] ** 2 + r_eci[1] ** 2 + r_eci[2] ** 2)
    nadir = np.empty(3)
    for i in range(3):
        nadir[i] = -r_eci[i] / rn
    sin_rho = min((R_EARTH + cfg.dark_limb_height) / rn, 1.0)
    return stars_in_cone_nb(boresight_eci, cfg.star_eci, cfg.cell_start, cfg.cell_stars, cfg.n_side,
                            np.cos(0.5 * cfg.fov), out_index, nadir, np.sqrt(1.0 - sin_rho * sin_rho))


# --- measurements ----------------------------------------------------------------------------

@njit(cache=True)
def star_tracker_vectors_nb(
    a_body_eci: np.ndarray,
    omega_body: np.ndarray,
    r_eci: np.ndarray,
    sun_eci: np.ndarray,
    moon_eci: np.ndarray,
    illumination: float,
    time_since_power_on: float,
    cfg: StarTrackerConfig,
    noise: np.ndarray,
    out_body: np.ndarray,
    out_eci: np.ndarray,
    out_index: np.ndarray,
    v_obs_eci: np.ndarray | None = None,
) -> tuple[int, int]:
    """Vector-mode measurement: ``(status, k)``, the first ``k`` rows of the outputs valid.

    Tracks the ``len(out_index)`` brightest catalogue stars in view; for each writes the measured
    body unit vector ``perturb(M A r')`` into ``out_body``, the catalogue ECI vector ``r`` into
    ``out_eci`` and its catalogue index into ``out_index`` (rows past ``k``: NaN and -1).
    ``noise`` (len(out_index), 2) standard normals. ``k = 0`` unless status is ``OK``.
    ``r'`` is the apparent direction: ``r`` aberrated for the observer's velocity relative to the
    solar-system barycentre ``v_obs_eci`` [m/s] (:func:`gnbverify.sensors.aberration.aberrate_into_nb`;
    Earth's velocity plus the orbital velocity); omitted (``None``): ``r' = r``. The stars in view
    are chosen on catalogue directions: the shift (at most 26 arcsec) only moves stars that lie
    within 26 arcsec of the 15 deg field edge across it. Measured at 37.3 km/s over 20,000 random
    pointings (bsc5, V <= 5.5): the number of stars in the field differs in 2.2 % of them, the
    tracked set (the 10 brightest of ~50) in 0.45 %, by one faint star at the edge; availability
    (``min_stars`` = 4) practically never. Every tracked star's vector is aberrated either way.
    """
    b_eci = np.empty(3)
    status = star_tracker_status_nb(a_body_eci, omega_body, r_eci, sun_eci, moon_eci, illumination,
                                    time_since_power_on, cfg, b_eci)
    k = 0
    if status == TrackerStatus.OK:
        k = _stars_in_view_nb(cfg, b_eci, r_eci, out_index)
        if k < cfg.min_stars:
            status = TrackerStatus.FEW_STARS
            k = 0
    a = a_body_eci
    m = cfg.misalignment
    star_eci = cfg.star_eci
    for p in range(k):
        s = out_index[p]
        rx, ry, rz = star_eci[s, 0], star_eci[s, 1], star_eci[s, 2]
        if v_obs_eci is None:
            ax, ay, az = rx, ry, rz
        else:
            app = out_body[p]  # the apparent direction, read below before the row is written
            aberrate_into_nb(star_eci[s], v_obs_eci, app)
            ax, ay, az = app[0], app[1], app[2]
        tx = a[0, 0] * ax + a[0, 1] * ay + a[0, 2] * az
        ty = a[1, 0] * ax + a[1, 1] * ay + a[1, 2] * az
        tz = a[2, 0] * ax + a[2, 1] * ay + a[2, 2] * az
        mx = m[0, 0] * tx + m[0, 1] * ty + m[0, 2] * tz
        my = m[1, 0] * tx + m[1, 1] * ty + m[1, 2] * tz
        mz = m[2, 0] * tx + m[2, 1] * ty + m[2, 2] * tz
        mx, my, mz = perturb_unit_vector_nb(
            mx, my, mz, cfg.x_sensor_body, cfg.star_sigma * noise[p, 0], cfg.star_sigma * noise[p, 1]
        )
        out_body[p, 0], out_body[p, 1], out_body[p, 2] = mx, my, mz
        out_eci[p, 0], out_eci[p, 1], out_eci[p, 2] = rx, ry, rz
    for p in range(k, out_index.shape[0]):
        out_body[p, :] = np.nan
        out_eci[p, :] = np.nan
        out_index[p] = -1
    return status, k


@njit(cache=True)
def star_tracker_quaternion_nb(
    q_body_eci: np.ndarray,
    omega_body: np.ndarray,
    r_eci: np.ndarray,
    sun_eci: np.ndarray,
    moon_eci: np.ndarray,
    illumination: float,
    time_since_power_on: float,
    cfg: StarTrackerConfig,
    noise: np.ndarray,
    work_index: np.ndarray,
    out_q: np.ndarray,
) -> tuple[int, int]:
    """Quaternion-mode measurement: ``(status, k)`` with ``k`` stars used; ``out_q`` NaN unless OK.

    ``q_meas = dq(dtheta) ⊗ q_misalignment ⊗ q_body_eci`` (M&C eq. 2.82a), ``dtheta = L w``,
    ``L L^T = P`` the QUEST covariance of the tracked stars' true body vectors
    (:func:`gnbverify.estimation.wahba.quest_covariance_nb`, M&C sec. 5.5), ``w`` = ``noise`` (3,)
    standard normals, ``dq = [sin(|dtheta|/2) dtheta/|dtheta|, cos(|dtheta|/2)]``
    (``A(dq) ~ I - [dtheta x]``). ``work_index`` (max_tracked,) int64 scratch sets how many stars
    are tracked.
    """
    a = quat_to_dcm_nb(q_body_eci)
    b_eci = np.empty(3)
    status = star_tracker_status_nb(a, omega_body, r_eci, sun_eci, moon_eci, illumination, time_since_power_on,
                                    cfg, b_eci)
    k = 0
    if status == TrackerStatus.OK:
        k = _stars_in_view_nb(cfg, b_eci, r_eci, work_index)
        if k < cfg.min_stars:
            status = TrackerStatus.FEW_STARS
            k = 0
    if status != TrackerStatus.OK:
        out_q[:] = np.nan
        return status, 0
    b = np.empty((k, 3))
    for p in range(k):
        s = work_index[p]
        for i in range(3):
            b[p, i] = a[i, 0] * cfg.star_eci[s, 0] + a[i, 1] * cfg.star_eci[s, 1] + a[i, 2] * cfg.star_eci[s, 2]
    cov, _ok = quest_covariance_nb(b, np.full(k, cfg.star_sigma))
    chol = np.linalg.cholesky(cov)
    d = np.zeros(3)
    for i in range(3):
        for j in range(i + 1):
            d[i] += chol[i, j] * noise[j]
    theta = np.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
    dq = np.empty(4)
    k_half = np.sin(0.5 * theta) / theta if theta > 0.0 else 0.5
    dq[0], dq[1], dq[2], dq[3] = k_half * d[0], k_half * d[1], k_half * d[2], np.cos(0.5 * theta)
    q = quat_multiply_nb(dq, quat_multiply_nb(cfg.q_misalignment, q_body_eci))
    out_q[:] = q
    return status, k


# --- Python front ----------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class StarTrackerReading:
    """Vector-mode output: the tracked stars (``k`` rows), brightest first."""

    status: int
    """:class:`TrackerStatus` code; the reading is valid only for ``OK``."""
    stars_body: np.ndarray
    """Measured unit vectors in body axes, (k, 3)."""
    stars_eci: np.ndarray
    """Matched catalogue unit vectors in ECI (J2000), (k, 3)."""
    hr: np.ndarray
    """BSC (HR) numbers of the tracked stars, (k,)."""

    @property
    def valid(self) -> bool:
        return self.status == TrackerStatus.OK

    @property
    def status_name(self) -> str:
        return TrackerStatus(self.status).name


@dataclass(frozen=True, eq=False)
class StarTrackerQuaternionReading:
    """Quaternion-mode output."""

    status: int
    q_body_eci: np.ndarray
    """Measured attitude quaternion (scalar last, ECI to body), NaN unless valid."""
    n_stars: int
    """Stars the solution used."""

    @property
    def valid(self) -> bool:
        return self.status == TrackerStatus.OK


@lru_cache(maxsize=16)
def onboard_catalog(name: str, vmag_limit: float, min_separation: float, half_angle: float,
                    n_side: int) -> tuple[StarCatalog, SkyIndex]:
    """The onboard catalogue of a named catalogue (:func:`load_catalog`: brighter than
    ``vmag_limit``, the fainter of every pair closer than ``min_separation`` dropped) and its
    :class:`SkyIndex` for cones of ``half_angle`` with ``n_side`` cells per cube face.

    Cached per argument set: every case of a run with the same star tracker shares one index
    (building it is most of a case's set-up). The arrays are shared, and nothing writes them."""
    cat = load_catalog(name).brighter_than(vmag_limit).without_close_companions(min_separation)
    return cat, SkyIndex.build(cat.unit_vectors_eci, half_angle, n_side)


def sensor_x_axis(boresight_body: np.ndarray) -> np.ndarray:
    """Detector x axis: the body axis least aligned with the boresight, made normal to it."""
    b = np.asarray(boresight_body, dtype=float)
    ref = np.eye(3)[int(np.argmin(np.abs(b)))]
    x = ref - (ref @ b) * b
    return x / np.linalg.norm(x)


class StarTracker:
    """One star tracker with its onboard catalogue, sky index and seeded random stream.

    Thin wrapper over :func:`star_tracker_vectors_nb` / :func:`star_tracker_quaternion_nb`.
    ``seed`` (int or ``numpy.random.Generator``) draws the misalignment at construction and
    ``(max_tracked, 2)`` (vector mode) or ``(3,)`` (quaternion mode) standard normals per call.
    ``catalog`` overrides ``params.catalog`` with an explicit :class:`StarCatalog`.
    """

    def __init__(
        self,
        params: StarTrackerParams = StarTrackerParams(),
        seed: int | np.random.Generator | None = None,
        catalog: StarCatalog | None = None,
    ) -> None:
        self.params = params
        self.rng = np.random.default_rng(seed)
        # the onboard catalogue, brightest first (the kernels' star indices refer to it), and its sky index
        if catalog is None:
            self.catalog, self.index = onboard_catalog(params.catalog, params.vmag_limit, params.min_separation,
                                                       0.5 * params.fov, params.index_cells_per_face)
        else:
            self.catalog = catalog.brighter_than(params.vmag_limit).without_close_companions(params.min_separation)
            self.index = SkyIndex.build(self.catalog.unit_vectors_eci, 0.5 * params.fov, params.index_cells_per_face)
        b = np.asarray(params.boresight_body, dtype=float)
        self.boresight_body = np.ascontiguousarray(b / np.linalg.norm(b))
        self.x_sensor_body = np.ascontiguousarray(sensor_x_axis(self.boresight_body))
        phi = self.rng.normal(0.0, params.misalignment_sigma, size=3)
        angle = float(np.linalg.norm(phi))
        self.q_misalignment = np.ascontiguousarray(
            axis_angle_to_quat(phi if angle > 0.0 else np.array([1.0, 0.0, 0.0]), angle)
        )
        """Constant misalignment ``q_M``: measured body vectors are ``A(q_M) A r``."""
        self.misalignment = np.ascontiguousarray(quat_to_dcm(self.q_misalignment))

    @property
    def config(self) -> StarTrackerConfig:
        """The :class:`StarTrackerConfig` the kernels read."""
        p = self.params
        return StarTrackerConfig(
            self.boresight_body, self.x_sensor_body, self.misalignment, self.q_misalignment, self.index.star_eci,
            self.index.cell_start, self.index.cell_stars, self.index.n_side, float(p.fov), float(p.sun_exclusion),
            float(p.earth_exclusion), float(p.atmosphere_height), float(p.dark_earth_exclusion),
            float(p.dark_limb_height), float(p.moon_exclusion), float(p.startup_time),
            float(p.max_rate), int(p.min_stars), float(p.star_sigma),
        )

    def draw_noise(self, n: int | None = None) -> np.ndarray:
        """Vector-mode standard normals, ``(n, max_tracked, 2)`` (``(max_tracked, 2)`` for ``n=None``)."""
        m = self.params.max_tracked
        return self.rng.standard_normal((m, 2) if n is None else (n, m, 2))

    def stars_in_fov(self, boresight_eci: np.ndarray) -> np.ndarray:
        """Onboard-catalogue indices of every star in the FOV around ``boresight_eci``, brightest first."""
        b = np.asarray(boresight_eci, dtype=float)
        return self.index.cone(b / np.linalg.norm(b))

    def measure(
        self,
        time_since_power_on: float,
        a_body_eci: np.ndarray,
        omega_body: np.ndarray,
        r_eci: np.ndarray,
        sun_eci: np.ndarray,
        moon_eci: np.ndarray,
        illumination: float = 1.0,
        v_obs_eci: np.ndarray | None = None,
    ) -> StarTrackerReading:
        """Vector-mode reading for the true state (see :func:`star_tracker_vectors_nb`);
        ``v_obs_eci`` the observer's barycentric velocity [m/s] for aberration (``None``: at rest)."""
        m = self.params.max_tracked
        out_body, out_eci = np.empty((m, 3)), np.empty((m, 3))
        out_index = np.empty(m, dtype=np.int64)
        args = [np.ascontiguousarray(x, dtype=float) for x in (a_body_eci, omega_body, r_eci, sun_eci, moon_eci)]
        rest = (float(illumination), float(time_since_power_on), self.config, self.draw_noise(),
                out_body, out_eci, out_index)
        if v_obs_eci is None:
            status, k = star_tracker_vectors_nb(*args, *rest)
        else:
            status, k = star_tracker_vectors_nb(*args, *rest, np.ascontiguousarray(v_obs_eci, dtype=float))
        return StarTrackerReading(int(status), out_body[:k], out_eci[:k], self.catalog.hr[out_index[:k]])

    def measure_quaternion(
        self,
        time_since_power_on: float,
        q_body_eci: np.ndarray,
        omega_body: np.ndarray,
        r_eci: np.ndarray,
        sun_eci: np.ndarray,
        moon_eci: np.ndarray,
        illumination: float = 1.0,
    ) -> StarTrackerQuaternionReading:
        """Quaternion-mode reading for the true state (see :func:`star_tracker_quaternion_nb`)."""
        out_q = np.empty(4)
        work = np.empty(self.params.max_tracked, dtype=np.int64)
        status, k = star_tracker_quaternion_nb(
            *(np.ascontiguousarray(x, dtype=float) for x in (q_body_eci, omega_body, r_eci, sun_eci, moon_eci)),
            float(illumination), float(time_since_power_on), self.config,
            self.rng.standard_normal(3), work, out_q,
        )
        return StarTrackerQuaternionReading(int(status), out_q, int(k))
