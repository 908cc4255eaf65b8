"""Star tracker: FOV search index, star selection, exclusions, start-up, noise and the two output modes."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import njit

from gnbverify import attitude as att
from gnbverify.constants import R_EARTH
from gnbverify.sensors import catalog as cat
from gnbverify.sensors.star_tracker import (
    ARCSEC,
    DEG,
    NO_EARTH_IN_CONE,
    SkyIndex,
    StarTracker,
    StarTrackerParams,
    TrackerStatus,
    _COS_EDGE_STEP,
    _N_EDGE,
    _SIN_EDGE_STEP,
    _unit_normal_nb,
    earth_blinds_nb,
    sunlit_earth_in_cone_nb,
)
from tests.strategies import unit_vectors

PARAMS = StarTrackerParams()
AFTER_STARTUP = PARAMS.startup_time + 1.0
R_ORBIT = R_EARTH + 700e3
ALPHA_CIR = cat.radec_to_unit(cat.ALPHA_CIRCINI_RA, cat.ALPHA_CIRCINI_DEC)
TANIA = cat.radec_to_unit(cat.TANIA_AUSTRALIS_RA, cat.TANIA_AUSTRALIS_DEC)


@pytest.fixture(scope="module")
def tracker():
    return StarTracker(seed=1)


def _normal_to(t):
    p = np.cross(t, [0.0, 0.0, 1.0] if abs(t[2]) < 0.9 else [1.0, 0.0, 0.0])
    return p / np.linalg.norm(p)


def _pointing(t, roll=0.0):
    """Attitude matrix whose body +z (the default boresight) points along unit ``t`` in ECI."""
    x = _normal_to(t)
    y = np.cross(t, x)
    x, y = np.cos(roll) * x + np.sin(roll) * y, -np.sin(roll) * x + np.cos(roll) * y
    return np.array([x, y, t])


def _at_angle(t, angle):
    """Unit vector at ``angle`` from unit ``t``."""
    return np.cos(angle) * t + np.sin(angle) * _normal_to(t)


def _clear_sky(t):
    """Truth arguments with Sun, Earth and Moon far from boresight ``t``: r above it, Sun and Moon 90 deg off."""
    return dict(r_eci=R_ORBIT * t, sun_eci=_at_angle(t, np.pi / 2), moon_eci=-t)


def _measure(trk, t, time=AFTER_STARTUP, omega=np.zeros(3), illumination=1.0, **over):
    truth = {**_clear_sky(t), **over}
    return trk.measure(time, _pointing(t), omega, truth["r_eci"], truth["sun_eci"], truth["moon_eci"], illumination)


def _brute_force(stars_eci, b, cos_half):
    d = stars_eci[:, 0] * b[0] + stars_eci[:, 1] * b[1] + stars_eci[:, 2] * b[2]
    return np.nonzero(d >= cos_half)[0]


# --- the FOV index -----------------------------------------------------------------------------

@settings(max_examples=300)
@given(unit_vectors())
def test_index_returns_exactly_the_brute_force_stars(tracker, b):
    got = tracker.index.cone(b)
    np.testing.assert_array_equal(got, _brute_force(tracker.catalog.unit_vectors_eci, b, np.cos(0.5 * PARAMS.fov)))


@pytest.mark.parametrize("half_angle_deg, n_side", [(10.0, 8), (15.0, 1), (40.0, 5)])
def test_index_is_exact_for_other_cones_and_grids(half_angle_deg, n_side):
    """Full BSC5 (9,096 stars), cube edges and corners included."""
    stars = cat.load_catalog("bsc5").unit_vectors_eci
    index = SkyIndex.build(stars, half_angle_deg * DEG, n_side)
    rng = np.random.default_rng(3)
    edges = np.array([[1, 1, 0], [1, 0, -1], [1, 1, 1], [-1, -1, -1], [0, 0, 1], [0, -1, 0]], float)
    for b in np.concatenate([edges, rng.normal(size=(200, 3))]):
        b = b / np.linalg.norm(b)
        np.testing.assert_array_equal(index.cone(b), _brute_force(stars, b, np.cos(half_angle_deg * DEG)))


def test_index_candidate_lists_are_short(tracker):
    """The point of the index: ~80 candidates per call instead of ~2,800 stars."""
    per_cell = np.diff(tracker.index.cell_start)
    assert per_cell.mean() < 0.05 * len(tracker.catalog)


# --- star selection ----------------------------------------------------------------------------

@pytest.mark.parametrize("name, t", [("Alpha Circini", ALPHA_CIR), ("Tania Australis", TANIA)])
def test_tracks_the_brightest_stars_toward_the_paper_targets(tracker, name, t):
    r = _measure(tracker, t)
    in_fov = tracker.stars_in_fov(t)
    assert len(in_fov) >= PARAMS.max_tracked, name  # both fields are rich enough
    assert r.status == TrackerStatus.OK and len(r.hr) == PARAMS.max_tracked >= 9
    np.testing.assert_array_equal(r.hr, tracker.catalog.hr[in_fov[: PARAMS.max_tracked]])
    assert np.all(np.diff(tracker.catalog.vmag[in_fov[: PARAMS.max_tracked]]) >= 0)
    assert np.all(r.stars_eci @ t >= np.cos(0.5 * PARAMS.fov))
    assert np.all(tracker.catalog.vmag[np.isin(tracker.catalog.hr, r.hr)] <= PARAMS.vmag_limit)


def test_star_count_over_random_pointings(tracker):
    """Tracks min(max_tracked, stars in view) wherever >= min_stars are in view; reports few-stars otherwise."""
    rng = np.random.default_rng(17)
    counts = []
    for b in rng.normal(size=(300, 3)):
        t = b / np.linalg.norm(b)
        n_fov = len(_brute_force(tracker.catalog.unit_vectors_eci, t, np.cos(0.5 * PARAMS.fov)))
        r = _measure(tracker, t)
        if n_fov >= PARAMS.min_stars:
            assert r.status == TrackerStatus.OK and len(r.hr) == min(n_fov, PARAMS.max_tracked)
        else:
            assert r.status == TrackerStatus.FEW_STARS and len(r.hr) == 0
        counts.append(n_fov)
    # with V <= 5.5 over a 30 deg field (about 50 stars on average) nearly every pointing has >= 10
    assert np.mean(np.array(counts) >= PARAMS.max_tracked) > 0.95


def test_paper8_catalogue_is_seen_only_around_alpha_circini():
    trk = StarTracker(seed=2, catalog=cat.load_catalog("paper8"))
    r = _measure(trk, ALPHA_CIR)
    assert r.status == TrackerStatus.OK and set(r.hr) == set(cat.load_catalog("paper8").hr)
    assert _measure(trk, TANIA).status == TrackerStatus.FEW_STARS


# --- availability ------------------------------------------------------------------------------

EPS = 0.01 * DEG


def test_sun_exclusion(tracker):
    t = ALPHA_CIR
    assert _measure(tracker, t, sun_eci=_at_angle(t, PARAMS.sun_exclusion - EPS)).status == TrackerStatus.SUN
    assert _measure(tracker, t, sun_eci=_at_angle(t, PARAMS.sun_exclusion + EPS)).status == TrackerStatus.OK
    # in the Earth's full shadow the Sun cannot blind the tracker
    assert _measure(tracker, t, sun_eci=_at_angle(t, 10 * DEG), illumination=0.0).status == TrackerStatus.OK


# --- the Earth: sunlit and dark -----------------------------------------------------------------

OLD_EARTH = StarTrackerParams(dark_earth_exclusion=PARAMS.earth_exclusion, dark_limb_height=PARAMS.atmosphere_height)
"""The former single Earth test expressed by the new parameters: the raised limb within 25 deg, night or day."""
AU_M = 1.496e11
TAU = np.arccos(R_EARTH / (R_EARTH + PARAMS.atmosphere_height))  # 10.1 deg: the sunlit air's margin


@pytest.fixture(scope="module")
def old_tracker():
    return StarTracker(OLD_EARTH, seed=1)


def _above_limb(t, angle, height=0.0):
    """Position (700 km) from which the unit boresight ``t`` is ``angle`` above the limb of the Earth
    raised by ``height``; and the nadir."""
    nadir = _at_angle(t, np.arcsin((R_EARTH + height) / R_ORBIT) + angle)
    return -R_ORBIT * nadir, nadir


def _night(t, r):
    """Truth arguments at local midnight: the Sun behind the Earth (spacecraft in shadow), Moon far."""
    return dict(r_eci=r, sun_eci=-AU_M * r / R_ORBIT, moon_eci=-t, illumination=0.0)


def _noon(t, r):
    """Truth arguments at local noon: the Sun at the zenith, so the whole visible Earth is lit."""
    return dict(r_eci=r, sun_eci=AU_M * r / R_ORBIT, moon_eci=-t, illumination=1.0)


def test_star_field_over_the_dark_earth_is_seen_with_the_split_and_hidden_with_the_old_exclusion(
        tracker, old_tracker):
    """Issue 9: at night, 20 deg above the hard limb (beyond the 15 deg half FOV, within 25 deg of the
    100 km raised limb) the dark Earth only occults stars; the old single test blinded the tracker."""
    t = ALPHA_CIR
    r, _ = _above_limb(t, 20.0 * DEG)
    assert np.degrees(np.arccos(-t @ r / R_ORBIT)) - np.degrees(np.arcsin((R_EARTH + 100e3) / R_ORBIT)) < 25.0
    new = _measure(tracker, t, **_night(t, r))
    assert new.status == TrackerStatus.OK
    np.testing.assert_array_equal(new.hr, _measure(tracker, t).hr)  # the same stars as in a clear sky
    assert _measure(old_tracker, t, **_night(t, r)).status == TrackerStatus.EARTH


def test_dark_limb_exclusion_is_the_half_field_above_the_hard_limb(tracker):
    t = ALPHA_CIR
    assert PARAMS.dark_earth_exclusion == pytest.approx(0.5 * PARAMS.fov)
    for d_angle, expected in ((-EPS, TrackerStatus.EARTH), (+EPS, TrackerStatus.OK)):
        r, nadir = _above_limb(t, PARAMS.dark_earth_exclusion + d_angle)
        reading = _measure(tracker, t, **_night(t, r))
        assert reading.status == expected
    # at the edge no tracked star is behind the disc
    assert np.all(np.arccos(reading.stars_eci @ nadir) > np.arcsin(R_EARTH / R_ORBIT))


@pytest.mark.parametrize("params", [PARAMS, OLD_EARTH], ids=["split", "old"])
def test_sunlit_limb_exclusion_is_unchanged_by_day(params):
    """Under a noon Sun both tests blind at 25 deg above the 100 km raised limb."""
    trk = StarTracker(params, seed=1)
    t = ALPHA_CIR
    for d_angle, expected in ((-EPS, TrackerStatus.EARTH), (+EPS, TrackerStatus.OK)):
        r, _ = _above_limb(t, PARAMS.earth_exclusion + d_angle, PARAMS.atmosphere_height)
        assert _measure(trk, t, **_noon(t, r)).status == expected


def _limb_frame(t, r):
    """Unit radial ``h``, the horizontal ``e1`` towards the boresight, the (raised) limb point
    nearest the boresight ``g0`` and the tangent ``t0`` at ``g0`` pointing away from the spacecraft."""
    h = r / np.linalg.norm(r)
    e1 = t - (t @ h) * h
    e1 /= np.linalg.norm(e1)
    sin_rho = (R_EARTH + PARAMS.atmosphere_height) / np.linalg.norm(r)
    cos_rho = np.sqrt(1 - sin_rho**2)
    return h, e1, sin_rho * h + cos_rho * e1, -cos_rho * h + sin_rho * e1


@pytest.mark.parametrize("d_angle, expected", [(-0.05 * DEG, TrackerStatus.EARTH), (0.05 * DEG, TrackerStatus.OK)])
def test_the_limb_is_sunlit_while_the_sun_is_less_than_tau_below_its_horizon(tracker, d_angle, expected):
    """The limb point nearest the boresight (20 deg above the raised limb) with the Sun 10.1 deg
    (+-0.05) below its horizon, beyond the limb: the top of the 100 km air column is lit until the
    Sun is acos(R_E / (R_E + 100 km)) below the horizon."""
    t = ALPHA_CIR
    r, _ = _above_limb(t, 20.0 * DEG, PARAMS.atmosphere_height)
    _, _, g0, t0 = _limb_frame(t, r)
    psi = 0.5 * np.pi + TAU + d_angle  # angle from g0 (its zenith) to the Sun
    sun = AU_M * (np.cos(psi) * g0 + np.sin(psi) * t0)
    assert _measure(tracker, t, r_eci=r, sun_eci=sun, moon_eci=-t, illumination=0.0).status == expected


def test_sunlit_ground_deeper_in_the_cone_blinds_though_the_limb_there_is_dark(tracker):
    """Near the terminator, the boresight 17 deg above the night-side raised limb (19 deg above the
    hard one, beyond the dark exclusion): every limb point within 25 deg of it has the Sun more than
    15 deg below its horizon, but the cone reaches the ground 10 deg from the subsatellite point,
    where the Sun is only 5 deg down: blinded. With the Sun 15 deg lower everything in the cone is dark."""
    t = ALPHA_CIR
    r, _ = _above_limb(t, 17.0 * DEG, PARAMS.atmosphere_height)
    h, e1, _, _ = _limb_frame(t, r)
    e2 = np.cross(h, e1)
    rho = np.arcsin((R_EARTH + PARAMS.atmosphere_height) / R_ORBIT)
    f = np.linspace(-np.pi, np.pi, 3601)[:, None]
    limb = np.sin(rho) * h + np.cos(rho) * (np.cos(f) * e1 + np.sin(f) * e2)
    los = (R_EARTH + PARAMS.atmosphere_height) * limb - r
    in_cone = los @ t >= np.cos(PARAMS.earth_exclusion) * np.linalg.norm(los, axis=1)
    for elevation, expected in ((5.0 * DEG, TrackerStatus.EARTH), (-10.0 * DEG, TrackerStatus.OK)):
        sun_dir = np.sin(elevation) * h - np.cos(elevation) * e1  # the boresight looks away from the Sun
        assert np.any(in_cone) and np.max(limb[in_cone] @ sun_dir) < -np.sin(15.0 * DEG)
        assert _measure(tracker, t, r_eci=r, sun_eci=AU_M * sun_dir, moon_eci=-t).status == expected


def _brute_force_sunlit(b, r, s, half, height, n_g=300, n_p=1440):
    """Largest g . s over a polar grid of the visible cap (dense at the limb) seen within ``half`` of ``b``."""
    r1 = R_EARTH + height
    h = r / np.linalg.norm(r)
    e1 = np.cross(h, [0.3, -0.5, 0.8])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(h, e1)
    gam, psi = np.meshgrid(np.arccos(r1 / np.linalg.norm(r)) * (1 - np.linspace(0, 1, n_g) ** 2),
                           np.linspace(0, 2 * np.pi, n_p, endpoint=False), indexing="ij")
    g = (np.cos(gam)[..., None] * h + np.sin(gam)[..., None] * (np.cos(psi)[..., None] * e1
                                                                 + np.sin(psi)[..., None] * e2)).reshape(-1, 3)
    los = r1 * g - r
    inside = los @ b >= np.cos(half) * np.linalg.norm(los, axis=1)
    best = (g[inside] @ s).max() if inside.any() else NO_EARTH_IN_CONE
    los = r1 * s - r
    if s @ h > r1 / np.linalg.norm(r) and los @ b >= np.cos(half) * np.linalg.norm(los):
        best = 1.0  # the subsolar point is in the cone
    return best


def test_sunlit_earth_search_agrees_with_brute_force():
    """The closed-form limb arc plus the sampled cone edge against a dense grid over the visible
    Earth (0.06 deg x 0.25 deg at the limb): within 2.5e-3 in g . s (0.15 deg of solar elevation),
    the grid's own error being about 1e-3; random altitudes, cones and Suns."""
    rng = np.random.default_rng(5)
    for _ in range(40):
        h = rng.normal(size=3)
        h /= np.linalg.norm(h)
        r = (R_EARTH + rng.uniform(400e3, 1000e3)) * h
        half = rng.uniform(5.0, 40.0) * DEG
        rho = np.arcsin((R_EARTH + 100e3) / np.linalg.norm(r))
        beta = rng.uniform(0.0, rho + half)
        f = np.cross(h, rng.normal(size=3))
        f /= np.linalg.norm(f)
        b = -np.cos(beta) * h + np.sin(beta) * f
        s = rng.normal(size=3)
        s /= np.linalg.norm(s)
        got = sunlit_earth_in_cone_nb(b[0], b[1], b[2], r, AU_M * s, half, 100e3)
        assert got == pytest.approx(_brute_force_sunlit(b, r, s, half, 100e3), abs=2.5e-3)
    # beyond the limb plus the cone: nothing
    assert sunlit_earth_in_cone_nb(*ALPHA_CIR, R_ORBIT * ALPHA_CIR, ALPHA_CIR, 0.4, 100e3) == NO_EARTH_IN_CONE


@settings(max_examples=400)
@given(unit_vectors(), unit_vectors(), st.floats(300e3, 2000e3), st.floats(5.0, 40.0), st.floats(0.0, 1.2),
       st.floats(-1.0, 0.99))
def test_the_search_stopped_above_a_level_tells_the_same_as_the_full_search(up, sun, altitude, half_deg, depth,
                                                                             level):
    """``stop_above`` only shortens the search: whether the result exceeds the level is the full
    search's answer, and a stopped search returns a lower bound of the full result above the level."""
    r = (R_EARTH + altitude) * up
    half = half_deg * DEG
    rho = np.arcsin((R_EARTH + 100e3) / np.linalg.norm(r))
    beta = depth * (rho + half)  # from the nadir to just past the limb plus the cone
    f = np.cross(up, sun if abs(up @ sun) < 0.99 else np.array([1.0, 0.0, 0.0]) if abs(up[0]) < 0.9 else np.array(
        [0.0, 1.0, 0.0]))
    f /= np.linalg.norm(f)
    b = -np.cos(beta) * up + np.sin(beta) * f
    full = sunlit_earth_in_cone_nb(*b, r, AU_M * sun, half, 100e3)
    stopped = sunlit_earth_in_cone_nb(*b, r, AU_M * sun, half, 100e3, level)
    assert (stopped > level) == (full > level)
    if stopped != full:
        assert level < stopped <= full


@njit(cache=True)
def _reference_sunlit_nb(bx, by, bz, r_eci, sun_dir, half_angle, height):
    """The search as first written (commit bff99e4): arccos/arcsin limits, every edge sample kept in
    an array, the parabolic refinement on the best one and its neighbours. A frozen copy, so that
    the faster search (cosine limits, early exit, the neighbours in locals) is pinned to it exactly."""
    r1 = R_EARTH + height
    rn = np.sqrt(r_eci[0] ** 2 + r_eci[1] ** 2 + r_eci[2] ** 2)
    if rn <= r1:
        return 1.0
    hx, hy, hz = r_eci[0] / rn, r_eci[1] / rn, r_eci[2] / rn
    sin_rho = r1 / rn
    cos_rho = np.sqrt(1.0 - sin_rho * sin_rho)
    cos_beta = -(bx * hx + by * hy + bz * hz)
    beta = np.arccos(min(max(cos_beta, -1.0), 1.0))
    if beta >= np.arcsin(sin_rho) + half_angle:
        return NO_EARTH_IN_CONE
    sn = np.sqrt(sun_dir[0] ** 2 + sun_dir[1] ** 2 + sun_dir[2] ** 2)
    sx, sy, sz = sun_dir[0] / sn, sun_dir[1] / sn, sun_dir[2] / sn
    cos_h, sin_h = np.cos(half_angle), np.sin(half_angle)
    sr = sx * hx + sy * hy + sz * hz
    if sr > sin_rho:
        lx, ly, lz = r1 * sx - r_eci[0], r1 * sy - r_eci[1], r1 * sz - r_eci[2]
        if lx * bx + ly * by + lz * bz >= cos_h * np.sqrt(lx * lx + ly * ly + lz * lz):
            return 1.0
    best = NO_EARTH_IN_CONE
    e1x, e1y, e1z = bx + cos_beta * hx, by + cos_beta * hy, bz + cos_beta * hz
    sin_beta = np.sqrt(e1x * e1x + e1y * e1y + e1z * e1z)
    if sin_beta > 1e-12:
        e1x, e1y, e1z = e1x / sin_beta, e1y / sin_beta, e1z / sin_beta
    else:
        e1x, e1y, e1z = _unit_normal_nb(hx, hy, hz)
    e2x, e2y, e2z = hy * e1z - hz * e1y, hz * e1x - hx * e1z, hx * e1y - hy * e1x
    num = cos_h - cos_rho * cos_beta
    den = sin_rho * sin_beta
    c_star = num / den if den > 1e-15 else (-2.0 if num <= 0.0 else 2.0)
    if c_star <= 1.0:
        c_star = max(c_star, -1.0)
        s1 = sx * e1x + sy * e1y + sz * e1z
        s2 = abs(sx * e2x + sy * e2y + sz * e2z)
        if np.arctan2(s2, s1) <= np.arccos(c_star):
            best = sin_rho * sr + cos_rho * np.sqrt(s1 * s1 + s2 * s2)
        else:
            best = sin_rho * sr + cos_rho * (c_star * s1 + np.sqrt(1.0 - c_star * c_star) * s2)
    f1x, f1y, f1z = _unit_normal_nb(bx, by, bz)
    f2x, f2y, f2z = by * f1z - bz * f1y, bz * f1x - bx * f1z, bx * f1y - by * f1x
    vals = np.empty(_N_EDGE)
    c, s = 1.0, 0.0
    c_rr = rn * rn - r1 * r1
    k_best = -1
    for k in range(_N_EDGE):
        ux = cos_h * bx + sin_h * (c * f1x + s * f2x)
        uy = cos_h * by + sin_h * (c * f1y + s * f2y)
        uz = cos_h * bz + sin_h * (c * f1z + s * f2z)
        ru = r_eci[0] * ux + r_eci[1] * uy + r_eci[2] * uz
        disc = ru * ru - c_rr
        vals[k] = np.nan
        if ru < 0.0 and disc >= 0.0:
            t = -ru - np.sqrt(disc)
            v = ((r_eci[0] + t * ux) * sx + (r_eci[1] + t * uy) * sy + (r_eci[2] + t * uz) * sz) / r1
            vals[k] = v
            if v > best:
                best = v
                k_best = k
        c, s = c * _COS_EDGE_STEP - s * _SIN_EDGE_STEP, s * _COS_EDGE_STEP + c * _SIN_EDGE_STEP
    if k_best >= 0:
        vm, vp = vals[(k_best - 1) % _N_EDGE], vals[(k_best + 1) % _N_EDGE]
        curv = 2.0 * vals[k_best] - vm - vp
        if not (np.isnan(vm) or np.isnan(vp)) and curv > 0.0:
            best = min(vals[k_best] + (vp - vm) ** 2 / (8.0 * curv), 1.0)
    return best


@settings(max_examples=2000, deadline=None)
@given(unit_vectors(), unit_vectors(), st.floats(300e3, 2000e3), st.floats(5.0, 40.0),
       st.floats(0.0, 1.2).filter(lambda d: abs(d - 1.0) > 1e-9), st.floats(0.0, 2.0 * np.pi))
def test_the_sunlit_search_is_the_first_written_search_exactly(up, sun, altitude, half_deg, depth, azimuth):
    """The full search (no ``stop_above``) returns exactly what the first, array-based version
    returned (``_reference_sunlit_nb``), over boresights from the nadir to past the limb plus the cone
    at every azimuth, so the edge refinement's bookkeeping (the best sample's neighbours, the wrap
    around the circle) cannot drift. The two compare their angle limits differently (cosines
    against arccos/arcsin), which can disagree only within a rounding of a limit: a boresight
    exactly on the limb plus the cone (depth 1) is left out."""
    r = (R_EARTH + altitude) * up
    half = half_deg * DEG
    rho = np.arcsin((R_EARTH + 100e3) / np.linalg.norm(r))
    beta = depth * (rho + half)
    e1 = _normal_to(up)
    e2 = np.cross(up, e1)
    f = np.cos(azimuth) * e1 + np.sin(azimuth) * e2
    b = -np.cos(beta) * up + np.sin(beta) * f
    got = sunlit_earth_in_cone_nb(*b, r, AU_M * sun, half, 100e3)
    assert got == _reference_sunlit_nb(*b, r, AU_M * sun, half, 100e3)


@settings(max_examples=300)
@given(unit_vectors(), unit_vectors(), unit_vectors(), st.floats(300e3, 2000e3))
def test_old_parameters_reproduce_the_single_limb_test_and_the_split_never_blinds_more(b, up, sun, altitude):
    r = (R_EARTH + altitude) * up
    rho_raised = np.arcsin((R_EARTH + 100e3) / np.linalg.norm(r))
    old_rule = np.arccos(np.clip(-b @ up, -1, 1)) < rho_raised + 25 * DEG
    old, new = (earth_blinds_nb(*b, r, sun, p.earth_exclusion, p.atmosphere_height, p.dark_earth_exclusion,
                                p.dark_limb_height) for p in (OLD_EARTH, PARAMS))
    assert old == old_rule
    assert old or not new


def test_a_partly_occulted_field_tracks_only_stars_above_the_dark_limb():
    """With a 5 deg dark exclusion (HST's dark-limb margin, the low end of its range) the field
    reaches 10 deg below the limb: the stars behind the disc are dropped, the brightest visible kept."""
    trk = StarTracker(StarTrackerParams(dark_earth_exclusion=5.0 * DEG), seed=1)
    t = ALPHA_CIR
    r, nadir = _above_limb(t, 6.0 * DEG)
    reading = _measure(trk, t, **_night(t, r))
    field = trk.stars_in_fov(t)
    stars = trk.catalog.unit_vectors_eci
    visible = field[stars[field] @ nadir <= np.sqrt(1 - (R_EARTH / R_ORBIT) ** 2)]
    assert len(visible) < len(field)  # some stars of the field are behind the Earth
    assert reading.status == TrackerStatus.OK
    np.testing.assert_array_equal(reading.hr, trk.catalog.hr[visible[: PARAMS.max_tracked]])
    r_closer, _ = _above_limb(t, 4.0 * DEG)
    assert _measure(trk, t, **_night(t, r_closer)).status == TrackerStatus.EARTH


def test_moon_exclusion(tracker):
    t = ALPHA_CIR
    assert _measure(tracker, t, moon_eci=_at_angle(t, PARAMS.moon_exclusion - EPS)).status == TrackerStatus.MOON
    assert _measure(tracker, t, moon_eci=_at_angle(t, PARAMS.moon_exclusion + EPS)).status == TrackerStatus.OK


def test_startup_time(tracker):
    assert _measure(tracker, ALPHA_CIR, time=0.0).status == TrackerStatus.STARTING
    assert _measure(tracker, ALPHA_CIR, time=PARAMS.startup_time - 0.1).status == TrackerStatus.STARTING
    assert _measure(tracker, ALPHA_CIR, time=PARAMS.startup_time).status == TrackerStatus.OK
    quick = StarTracker(StarTrackerParams(startup_time=600.0), seed=1, catalog=cat.load_catalog("paper8"))
    assert _measure(quick, ALPHA_CIR, time=599.0).status == TrackerStatus.STARTING
    assert _measure(quick, ALPHA_CIR, time=601.0).status == TrackerStatus.OK


def test_rate_limit(tracker):
    axis = np.array([0.6, 0.0, 0.8])
    assert _measure(tracker, ALPHA_CIR, omega=axis * (PARAMS.max_rate * 1.01)).status == TrackerStatus.RATE
    assert _measure(tracker, ALPHA_CIR, omega=axis * (PARAMS.max_rate * 0.99)).status == TrackerStatus.OK


def test_invalid_reading_has_no_vectors(tracker):
    r = _measure(tracker, ALPHA_CIR, time=0.0)
    assert not r.valid and r.status_name == "STARTING"
    assert r.stars_body.shape == (0, 3) and r.hr.shape == (0,)


# --- noise and output modes --------------------------------------------------------------------

def test_per_star_noise_rms_and_isotropy():
    trk = StarTracker(StarTrackerParams(misalignment_sigma=0.0), seed=4)
    a = _pointing(ALPHA_CIR)
    errs = []
    for _ in range(1000):
        r = _measure(trk, ALPHA_CIR)
        truth = r.stars_eci @ a.T
        errs.append(np.arccos(np.clip(np.sum(r.stars_body * truth, 1), -1, 1)))
        np.testing.assert_allclose(np.linalg.norm(r.stars_body, axis=1), 1.0, atol=1e-14)
    err = np.concatenate(errs)
    assert err.size == 10000
    # E[theta^2] = 2 sigma^2; 1e4 samples give the RMS to 0.5 %; 2 % bound
    assert np.sqrt(np.mean(err**2)) == pytest.approx(np.sqrt(2) * PARAMS.star_sigma, rel=0.02)


def test_misalignment_is_drawn_per_instance():
    eight = cat.load_catalog("paper8")
    phi = []
    for s in range(1500):
        _, angle = att.quat_to_axis_angle(StarTracker(seed=s, catalog=eight).q_misalignment)
        phi.append(angle)
    # angle of an isotropic 3-D Gaussian rotation: RMS sqrt(3) sigma; 1500 draws, 1.5 % error; 5 % bound
    assert np.sqrt(np.mean(np.square(phi))) == pytest.approx(np.sqrt(3) * PARAMS.misalignment_sigma, rel=0.05)


def test_same_seed_same_output_different_seed_different():
    eight = cat.load_catalog("paper8")
    r1, r2, r3 = (_measure(StarTracker(seed=s, catalog=eight), ALPHA_CIR) for s in (5, 5, 6))
    np.testing.assert_array_equal(r1.stars_body, r2.stars_body)
    assert not np.any(np.all(r1.stars_body == r3.stars_body, axis=1))


def _wahba_svd(body, ref):
    """Optimal attitude of unit-weight vector pairs by SVD (Markley 1988; M&C sec. 5.3, eq. 5.42)."""
    u, _, vt = np.linalg.svd(body.T @ ref)
    return u @ np.diag([1.0, 1.0, np.linalg.det(u) * np.linalg.det(vt)]) @ vt


def _error_vector(a_est, a_true):
    """Small rotation dtheta with A_est = (I - [dtheta x]) A_true."""
    e = a_est @ a_true.T
    return 0.5 * np.array([e[1, 2] - e[2, 1], e[2, 0] - e[0, 2], e[0, 1] - e[1, 0]])


def test_quaternion_mode_has_the_statistics_of_the_optimal_vector_solution():
    """Both modes, many draws at one pointing: same cross-boresight and roll errors, roll ~5x cross."""
    p = StarTrackerParams(misalignment_sigma=0.0)
    trk = StarTracker(p, seed=8)
    a = _pointing(ALPHA_CIR, roll=0.3)
    q = att.dcm_to_quat(a)
    truth = _clear_sky(ALPHA_CIR)
    vec, quat = [], []
    for _ in range(3000):
        r = trk.measure(AFTER_STARTUP, a, np.zeros(3), truth["r_eci"], truth["sun_eci"], truth["moon_eci"])
        vec.append(_error_vector(_wahba_svd(r.stars_body, r.stars_eci), a))
        rq = trk.measure_quaternion(AFTER_STARTUP, q, np.zeros(3), truth["r_eci"], truth["sun_eci"], truth["moon_eci"])
        assert rq.valid and rq.n_stars == p.max_tracked
        quat.append(_error_vector(att.quat_to_dcm(rq.q_body_eci), a))
    vec, quat = np.array(vec), np.array(quat)
    # body +z is the boresight: x, y cross-boresight, z roll
    rms_v, rms_q = np.sqrt(np.mean(vec**2, 0)), np.sqrt(np.mean(quat**2, 0))
    # 3000 draws: each RMS to 1.3 %; the two modes agree within 6 % (about 3 sigma of the difference)
    np.testing.assert_allclose(rms_q, rms_v, rtol=0.06)
    # 10 stars with 70" each: cross-boresight about 70/sqrt(10) = 22" (1 sigma, per axis);
    # the exact value depends on the star pattern, which is not uniform: 15 % band
    assert np.mean(rms_v[:2]) == pytest.approx(PARAMS.star_sigma / np.sqrt(10), rel=0.15)
    # the paper's +-70" as 3-sigma cross-boresight: met
    assert 3 * np.max(rms_q[:2]) < 75 * ARCSEC
    # roll about 1/(0.3825 FOV) = 5x cross for uniformly spread stars (Liebe 2002); pattern-dependent
    assert 3.0 < rms_v[2] / np.mean(rms_v[:2]) < 8.0


def test_quaternion_mode_availability_matches_vector_mode(tracker):
    t = ALPHA_CIR
    q = att.dcm_to_quat(_pointing(t))
    truth = _clear_sky(t)
    blinded = tracker.measure_quaternion(AFTER_STARTUP, q, np.zeros(3), truth["r_eci"], _at_angle(t, 0.1), truth["moon_eci"])
    assert blinded.status == TrackerStatus.SUN and np.all(np.isnan(blinded.q_body_eci))
    ok = tracker.measure_quaternion(AFTER_STARTUP, q, np.zeros(3), truth["r_eci"], truth["sun_eci"], truth["moon_eci"])
    assert ok.valid and np.linalg.norm(ok.q_body_eci) == pytest.approx(1.0, abs=1e-12)
    # within a few hundred arcsec of the truth (roll sigma ~ 100")
    assert att.quat_angle_between(ok.q_body_eci, q) < 600 * ARCSEC


@settings(max_examples=50)
@given(st.integers(0, 3), st.integers(3, 12))
def test_params_validation(min_stars, max_tracked):
    if 2 <= min_stars <= max_tracked:
        assert StarTrackerParams(min_stars=min_stars, max_tracked=max_tracked).min_stars == min_stars
    else:
        with pytest.raises(ValueError):
            StarTrackerParams(min_stars=min_stars, max_tracked=max_tracked)


def test_batch_status_is_the_single_kernel_at_every_pair():
    """The batch kernel (per-sample quantities hoisted) gives exactly the single-boresight kernel's
    status, over random boresights, positions inside and outside the sphere, Sun directions and
    illuminations (shadow, penumbra, sunlit)."""
    from gnbverify.sensors.star_tracker import (StarTrackerParams, sun_earth_status_batch_nb,
                                                sun_earth_status_nb)

    rng = np.random.default_rng(7)
    ex = StarTrackerParams().exclusions
    m, n = 60, 80
    b = rng.normal(size=(m, 3))
    b /= np.linalg.norm(b, axis=1, keepdims=True)
    r = rng.normal(size=(n, 3))
    r *= (R_EARTH + rng.uniform(-1.0e5, 3.0e6, size=(n, 1))) / np.linalg.norm(r, axis=1, keepdims=True)
    sun = rng.normal(size=(n, 3)) * 1.5e11
    illum = rng.choice([0.0, 0.4, 1.0], size=n)
    out = np.empty((m, n), np.int64)
    sun_earth_status_batch_nb(b, r, sun, illum, ex, out)
    single = np.array([[sun_earth_status_nb(*b[i], r[k], sun[k], illum[k], ex) for k in range(n)] for i in range(m)])
    np.testing.assert_array_equal(out, single)
    assert len(np.unique(out)) == 3  # SUN, EARTH and OK all occur
