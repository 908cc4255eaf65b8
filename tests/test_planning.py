"""The target planner (gnbverify.planning): observability against the closed loop's own visibility
and an independent truth-orbit evaluation, the slots' timing rules, what it finds for the paper's
geometry and what it says where nothing fits, optimality within an orbit, and a planned scenario
end to end through ``simulate`` and ADCS-OBS-002's check."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from gnbverify.attitude import quat_angle_between, quat_to_dcm
from gnbverify.checks.requirement import load_requirements
from gnbverify.config.errors import load_yaml
from gnbverify.config.scenario import Scenario
from gnbverify.environment import moon_position_eci, sun_position_eci
from gnbverify.environment.eclipse import illumination
from gnbverify.orbit.propagate import propagate
from gnbverify.planning import Geometry, target_observability
from gnbverify.planning import scheduler as sch
from gnbverify.sensors.star_tracker import TrackerStatus, star_tracker_status_nb
from gnbverify.simulation import simulate
from gnbverify.simulation.build import build_case, built_parameters, ground_element_set, initial_orbit
from gnbverify.simulation.closed_loop import target_visible_nb

ROOT = Path(__file__).resolve().parents[1]
MULTI = ROOT / "scenarios" / "verification" / "multi_target.yaml"


def planned(**update) -> Scenario:
    """multi_target_mc on the paper's geometry (its orbit, node and phase 0, 2024-03-20) without its
    sweep, with ``update`` applied to the YAML data (quantities as text)."""
    data, _ = load_yaml(MULTI)
    data.pop("sweep")
    data["orbit"].pop("ltan")  # the paper's geometry, not the mission's local time of the node
    data["epoch"] = "2024-03-20T00:00:00"
    for key, value in update.items():
        if isinstance(value, dict) and isinstance(data.get(key), dict):
            data[key] = {**data[key], **value}
        else:
            data[key] = value
    return Scenario.model_validate(data)


@pytest.fixture(scope="module")
def paper_case():
    """The built base case of multi_target_mc (its plan, mission and star tracker)."""
    return build_case(planned(), seed=0)


def _geometry(case, step: float) -> Geometry:
    s = case.scenario
    r0, v0 = initial_orbit(s)
    return Geometry.from_element_set(ground_element_set(s, case.spacecraft, r0, v0), s.epoch, s.duration, step)


def _imaging_slots(plan):
    return [(i, s) for i, s in enumerate(plan.slots) if not s.hold]


def test_the_paper_geometry_gets_both_targets_in_every_orbit(paper_case):
    """For the paper's orbit at the 2024 equinox both targets can be imaged for 15 min in each of
    the three orbits after 30 min (Alpha Circini from ~36 min of each orbit, Tania Australis from
    ~112 min, each observable ~55 min), and the planner finds a window of each in each orbit."""
    plan = paper_case.plan
    complete = [o for o in plan.orbits if o.complete]
    assert len(complete) == 3
    assert all(sorted(o.served) == ["Alpha Circini", "Tania Australis"] and not o.missed for o in complete)
    assert list(plan.served_per_orbit()) == [2, 2, 2]
    windows = {(s.name, s.orbit) for _, s in _imaging_slots(plan)}
    assert windows == {(n, o) for n in ("Alpha Circini", "Tania Australis") for o in range(3)}


def test_slots_never_overlap_and_leave_slew_settling_and_allowance(paper_case):
    """Every imaging window starts at least slew (angle between consecutive desired attitudes over
    the rate limit) + settling + acquisition after its switch, is at least min_window + margin
    long, ends at or before the next switch, and the star tracker is available at the slot's
    attitude from the arrival to the end of the window (the ground's geometry at the plan's step)."""
    case = paper_case
    plan, o = case.plan, case.plan.options
    rate = case.scenario.flight_software.max_slew_rate
    g = _geometry(case, o.sample_step)
    slots = plan.slots
    assert slots[0].switch == 0.0
    for prev, s in zip(slots, slots[1:]):
        assert s.switch > prev.switch
        if not prev.hold:
            assert s.switch >= prev.imaging_end - 1e-9
    for i, s in _imaging_slots(plan):
        slew = np.pi if i == 0 else float(quat_angle_between(slots[i - 1].q_desired, s.q_desired))
        assert s.slew_angle == pytest.approx(slew, abs=1e-12)
        wait = max(o.acquisition, o.blinded_track_delay) if s.blinded_slew else o.acquisition
        assert s.imaging_start >= s.switch + slew / rate + o.settle + wait - 1e-6
        assert s.imaging_end - s.imaging_start >= o.min_window + o.margin - 1e-6
        if i + 1 < len(slots):
            assert s.imaging_end <= slots[i + 1].switch + 1e-9
        ob = target_observability(case.fsw.target_eci[i][None], s.q_desired[None], g, case.star_tracker,
                                  camera_sun_exclusion=case.scenario.camera_sun_exclusion,
                                  earth_limb_margin=case.scenario.earth_limb_margin, eclipse=case.scenario.models.eclipse)
        inside = (g.t >= s.imaging_start - 1e-6) & (g.t <= s.imaging_end + 1e-6)
        on_target = (g.t >= s.arrival + o.sample_step - 1e-6) & (g.t <= s.imaging_end + 1e-6)  # to one sample
        assert ob.observable[0][inside].all()
        assert (ob.tracker[0][on_target] == TrackerStatus.OK).all()


def test_planned_windows_are_observable_along_the_truth_orbit(paper_case):
    """Independently of the planner's samples and orbit: the true orbit (numerical, J2 + drag + Sun
    + Moon + SRP) at 2 s, the closed loop's own visibility test (``target_visible_nb``) and the star
    tracker's full status kernel (Sun, sunlit and dark Earth, Moon, start-up, rate) at the slot's
    desired attitude: every planned window is observable at every instant. Edges are allowed one
    plan step (the plan's resolution; the truth and the ground's SGP4 orbit differ by ~0.3 km/h)."""
    case = paper_case
    s = case.scenario
    step = case.plan.options.sample_step
    r0, v0 = initial_orbit(s)
    t = np.arange(0.0, s.duration, 2.0)
    truth = propagate(r0, v0, t, ("j2", "drag", "sun", "moon", "srp"), epoch=s.epoch, spacecraft=case.spacecraft)
    r = truth.r_eci
    sun, moon = sun_position_eci(s.epoch, t), moon_position_eci(s.epoch, t)
    illum = illumination(r, sun, s.models.eclipse)
    cfg = case.star_tracker.config
    checked = 0
    for i, slot in _imaging_slots(case.plan):
        a = np.ascontiguousarray(quat_to_dcm(slot.q_desired))
        for j in np.flatnonzero((t >= slot.imaging_start + step) & (t <= slot.imaging_end - step)):
            sun_dir = sun[j] - r[j]
            assert target_visible_nb(r[j], sun_dir / np.linalg.norm(sun_dir), case.mission.target_eci[i],
                                     case.mission.q_desired[i], cfg.boresight_body, cfg.sun_exclusion, case.mission,
                                     np.empty((3, 3)))
            status = star_tracker_status_nb(a, np.zeros(3), r[j], sun_dir, moon[j] - r[j], illum[j], t[j], cfg,
                                            np.empty(3))
            assert status == TrackerStatus.OK, (slot.name, t[j], TrackerStatus(status).name)
            checked += 1
    assert checked > 6 * 400  # six windows of 15+ min at 2 s


def test_observability_agrees_with_the_closed_loops_target_visible():
    """The loop logs ``target_visible`` (camera line of sight above the Earth + 100 km, camera Sun
    exclusion, star-tracker Sun exclusion at the desired attitude) from the truth; the planner's
    observability on the ground's orbit gives the same at every logged sample of every slot, except
    within one sample of a change (the sample resolution), and the series do change."""
    s = planned(duration="130 min", steps={"log": "10 s"}, planner={"orbits_from": "0 s"})
    r = simulate(s)
    case = build_case(s, seed=0)
    g = _geometry(case, 10.0)
    ts = r.timeseries
    t = ts["t_s"].to_numpy()
    visible = ts["target_visible"].to_numpy(bool)
    starts = np.append(r.schedule["start_s"].to_numpy(), np.inf)
    sun_exclusion = case.star_tracker.params.sun_exclusion
    changes = 0
    for i in range(len(starts) - 1):
        rows = np.flatnonzero((t >= starts[i] - 1e-9) & (t < starts[i + 1] - 1e-9))
        ob = target_observability(case.fsw.target_eci[i][None], case.fsw.q_desired[i][None], g, case.star_tracker,
                                  camera_sun_exclusion=s.camera_sun_exclusion, earth_limb_margin=s.earth_limb_margin)
        idx = np.rint(t[rows] / 10.0).astype(int)
        planned_visible = ob.camera[0][idx] & (ob.tracker_sun_angle[0][idx] > sun_exclusion)
        got = visible[rows]
        edge = np.zeros(rows.size, bool)
        for series in (got, planned_visible):
            flip = np.flatnonzero(np.diff(series.astype(int)))
            changes += flip.size
            for f in flip:
                edge[max(0, f - 1) : f + 3] = True
        assert np.array_equal(got[~edge], planned_visible[~edge]), f"slot {i}"
    assert changes >= 4


def test_the_planner_says_why_when_nothing_fits():
    """A candidate on the Sun (camera exclusion all run) is never served, and the plan says there is
    no window, its longest run 0 min; with min_window 60 min no target fits anywhere (each is
    observable ~55 min per orbit), the plan keeps the spacecraft on the first candidate with no
    window and reports for each target its longest run, which the test recomputes."""
    sun = sun_position_eci(planned().epoch, 0.0)
    sun = sun / np.linalg.norm(sun)
    ra, dec = np.degrees(np.arctan2(sun[1], sun[0])) % 360.0, np.degrees(np.arcsin(sun[2]))
    s = planned(targets=[{"name": "Sunward", "ra": f"{ra} deg", "dec": f"{dec} deg"}, {"name": "Alpha Circini"}])
    plan = build_case(s, seed=0).plan
    for orbit in (o for o in plan.orbits if o.complete):
        assert orbit.served == ("Alpha Circini",)
        (name, why), = orbit.missed
        assert name == "Sunward" and "no window" in why and "longest 0.0 min" in why
    assert "Sunward" not in {x.name for x in plan.slots if not x.hold}

    s = planned(planner={"min_window": "60 min"})
    case = build_case(s, seed=0)
    plan = case.plan
    assert len(plan.slots) == 1 and np.isnan(plan.slots[0].imaging_start) and plan.slots[0].switch == 0.0
    assert list(plan.served_per_orbit()) == [0, 0, 0]
    g = _geometry(case, plan.options.sample_step)
    for orbit in (o for o in plan.orbits if o.complete):
        for name, why in orbit.missed:
            k = [tg.name for tg in s.targets].index(name)
            q = sch._Planner([tg.name for tg in s.targets], np.array([tg.direction_eci for tg in s.targets]), g,
                             case.star_tracker, _pointing(s), plan.options, plan.period, s.duration).orbital(k, orbit.orbit)
            ob = target_observability(s.targets[k].direction_eci[None], q.q[None], g, case.star_tracker,
                                      camera_sun_exclusion=s.camera_sun_exclusion, earth_limb_margin=s.earth_limb_margin,
                                      eclipse=s.models.eclipse)
            runs = [(a, b) for a, b in _runs(ob.observable[0]) if orbit.start <= g.t[a] < orbit.start + plan.period]
            longest = max(b - a for a, b in runs) * plan.options.sample_step / 60.0
            assert 40.0 < longest < 60.0 + 10.0 + 1.0  # observable, but shorter than allowance + window + margin
            assert "no window of min_window + margin (61 min)" in why


def _pointing(s: Scenario) -> sch.Pointing:
    f = s.flight_software
    return sch.Pointing(f.desired_attitude, np.array(f.boresight), s.camera_sun_exclusion, s.earth_limb_margin,
                        f.max_slew_rate, s.models.eclipse)


def _runs(mask):
    d = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1))


class _Synthetic(sch._Planner):
    """The planner on given observability runs (one orbit, the same attitude for every target, so
    slews take zero time): to test the search, not the geometry."""

    def __init__(self, masks, options, period):
        self.masks = masks
        n = masks.shape[1]
        geometry = Geometry(None, None, np.arange(n) * options.sample_step, *(np.zeros((n, 3)),) * 4)
        pointing = sch.Pointing("paper", np.array([1.0, 0.0, 0.0]), 0.5, 1e5, 1.0)
        super().__init__([f"T{k}" for k in range(len(masks))], np.tile([1.0, 0.0, 0.0], (len(masks), 1)), geometry,
                         None, pointing, options, period, float(geometry.t[-1]))

    def orbital(self, k, o):
        obs = self.masks[k]
        runs = np.array(_runs(obs), int).reshape(-1, 2)
        return sch._Orbital(np.array([0.0, 0.0, 0.0, 1.0]), obs, np.concatenate([[0], np.cumsum(~obs)]), runs,
                            runs[:, 0].copy())

    blind_switches = None
    """Switch samples from which the slew is blinded (a bool mask), or None: never."""

    def slew_time(self, slew):
        return self.o.settle  # no slew: the attitude is the same for every target

    def slew_blinded(self, q_from, q_to, j0):
        return self.blind_switches is not None and bool(self.blind_switches[j0])

    def attitude(self, k, t0):
        return np.array([0.0, 0.0, 0.0, 1.0])


def _best_count(masks, need, acq, period_samples, margin=0) -> int:
    """Brute force: the most targets with windows in orbit 0 over every order and every choice of
    start samples (not only the earliest), with the planner's rules on a zero-time slew (imaging
    begins at least ``margin`` samples before the orbit's end)."""
    best = 0

    def extend(done, free):
        nonlocal best
        best = max(best, len(done))
        for k in range(len(masks)):
            if k in done:
                continue
            for r0, r1 in _runs(masks[k]):
                if max(r0, free) >= period_samples - margin:  # imaging would begin (too) near the next orbit
                    continue
                for j in range(max(r0, free) + acq, r1 - need + 1):
                    extend(done | {k}, j + need)

    extend(frozenset(), 0)
    return best


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.lists(st.tuples(st.integers(0, 40), st.integers(1, 30)), min_size=1, max_size=2),
                min_size=2, max_size=3), st.integers(0, 3))
def test_within_an_orbit_the_search_serves_the_most_targets(intervals, margin):
    """On synthetic observability (runs of samples per target, zero-time slews) the number of targets
    the planner serves in the first orbit equals a brute force over every order and every start,
    earliest or not (a margin of 0-3 samples): placing each window as early as possible and trying
    every order is optimal. (A greedy earliest-finishing choice is not: target A observable 0-100,
    B 5-25 with 15-long windows needs B first.)"""
    n = 80
    masks = np.zeros((len(intervals), n), bool)
    for k, runs in enumerate(intervals):
        for a, length in runs:
            masks[k, a : a + length] = True
    options = sch.PlannerOptions(min_window=5.0, margin=float(margin), acquisition=2.0, settle=0.0, sample_step=1.0)
    planner = _Synthetic(masks, options, period=60.0)
    plan = planner.run()
    assert plan.orbits[0].complete
    assert len(plan.orbits[0].served) == _best_count(masks, need=5 + margin, acq=2, period_samples=60, margin=margin)


def _synthetic_masks(n, **runs):
    masks = np.zeros((len(runs), n), bool)
    for k, spans in enumerate(runs.values()):
        for a, b in spans:
            masks[k, a : b + 1] = True
    return masks


def _counted_per_orbit(plan, masks, late: float = 0.0) -> list[int]:
    """What ADCS-OBS-002's rule counts for a plan on synthetic observability: each slot's target is
    imaged where it is observable from the slot's arrival (``late`` seconds later: a loop that settles
    late) to the next switch; a target is served in an orbit when it has a window of ``min_window``
    starting there (the checks' own per-orbit windows, :func:`metrics.longest_window_per_orbit`)."""
    from gnbverify.checks import metrics

    o = plan.options
    t = np.arange(masks.shape[1]) * o.sample_step
    switches = np.array([x.switch for x in plan.slots])
    active = np.searchsorted(switches, t, side="right") - 1
    k = np.array([plan.slots[i].target for i in active])
    arrived = t >= np.array([plan.slots[i].arrival for i in active]) + late
    ok = masks[k, np.arange(t.size)] & arrived
    served = sum(metrics.longest_window_per_orbit(t, ok & (k == j), plan.period, o.orbits_from) >= o.min_window
                 for j in range(len(masks)))
    return [int(x) for x in served]


def test_a_run_that_straddles_the_orbit_start_is_served_by_delaying_the_switch():
    """Target B (T1) is observable from 50 s, before orbit 1 starts at 60 s, to 75 s; A (T0) from 70 s.
    Imaging B first in orbit 1 needs the switch to B delayed until 60 s (zero-time slews here), so
    that its imaging starts in orbit 1 and not in orbit 0 (where B was already served from its first
    run); A's window of orbit 0 runs on meanwhile. After A's window B's run is too short. So only a
    planner that delays the switch serves both in orbit 1, and the checks' own count on the imaging
    the plan gives agrees with the plan."""
    masks = _synthetic_masks(150, A=[(10, 40), (70, 110)], B=[(0, 8), (50, 75)])
    options = sch.PlannerOptions(min_window=5.0, margin=0.0, acquisition=2.0, settle=0.0, sample_step=1.0)
    plan = _Synthetic(masks, options, period=60.0).run()
    assert [sorted(o.served) for o in plan.orbits[:2]] == [["T0", "T1"], ["T0", "T1"]]
    (b,) = [x for x in plan.slots if x.name == "T1" and x.orbit == 1]
    assert b.switch >= 60.0  # the slew (zero here) ends at or after T_1: imaging cannot begin in orbit 0
    assert _counted_per_orbit(plan, masks) == [2, 2]


def test_a_window_planned_at_the_orbit_end_keeps_a_margin_for_a_late_settling():
    """A (T0) is observable from 57 s, 3 s before orbit 1 starts; B (T1) at the start. A window of A
    beginning at 57 s would be counted for orbit 0 only if the loop settles on time: 4 s late (less
    than the 5 s margin) it begins in orbit 1. The planner counts A for orbit 1 (its switch waits
    for T_1), and the checks' count agrees with the plan with the loop on time and late alike."""
    masks = _synthetic_masks(150, A=[(57, 100)], B=[(0, 30)])
    options = sch.PlannerOptions(min_window=5.0, margin=5.0, acquisition=2.0, settle=0.0, sample_step=1.0)
    plan = _Synthetic(masks, options, period=60.0).run()
    assert [o.served for o in plan.orbits[:2]] == [("T1",), ("T0",)]
    for x in (x for x in plan.slots if not np.isnan(x.imaging_start)):
        begin = np.flatnonzero(masks[x.target] & (np.arange(150) >= x.arrival))[0]  # sample_step 1 s
        assert begin < (x.orbit + 1) * plan.period - options.margin
    assert _counted_per_orbit(plan, masks) == _counted_per_orbit(plan, masks, late=4.0) == [1, 1]


def test_a_slew_through_a_blinded_tracker_gets_the_blinded_lead():
    """A (T0) is observable 0-40 s, B (T1) 0-100 s (zero-time slews, an allowance of 2 s). Where the
    tracker sees along the slew, B's window begins the allowance after the switch; where it is
    blinded along every slew from 10 s on, it begins ``blinded_track_delay`` (12 s) after the
    switch to B (the loop on TRIAD's coarse gains: README, 191 repoints), and the slot says so. The
    checks' count agrees with the plan for a loop that enters TRACK up to that delay late."""
    masks = _synthetic_masks(150, A=[(0, 40)], B=[(0, 100)])
    options = sch.PlannerOptions(min_window=5.0, margin=0.0, acquisition=2.0, settle=0.0, blinded_track_delay=12.0,
                                 sample_step=1.0, orbits_from=0.0)
    clear = _Synthetic(masks, options, period=60.0)
    blinded = _Synthetic(masks, options, period=60.0)
    blinded.blind_switches = np.arange(150) >= 10
    for planner, lead, flag in ((clear, 2.0, False), (blinded, 12.0, True)):
        plan = planner.run()
        b = next(x for x in plan.slots if x.name == "T1" and x.orbit == 0)
        assert plan.orbits[0].served == ("T0", "T1")
        assert b.blinded_slew is flag
        if flag:
            assert b.switch >= 10.0 and b.arrival == b.switch + 10.0  # the delay beyond the allowance
        assert b.imaging_start - b.switch >= lead
        assert _counted_per_orbit(plan, masks, late=lead - options.acquisition)[0] == 2


def test_a_planned_scenario_runs_end_to_end_through_simulate_and_adcs_obs_002():
    """multi_target_mc's base case (the paper's geometry) with the planner: one flight-software slot
    per planned slot (a target in several), the log names each slot's target, the schedule carries
    the planned windows, the plan does not depend on the case's seed, the slot starts are read back,
    and ADCS-OBS-002's own check counts both targets in each of the three orbits (the closed loop
    images each for 15 min in a window starting in the orbit)."""
    s = planned()
    r = simulate(s, case=0, seed=11)
    sched = r.schedule
    plan = build_case(s, seed=3).plan
    assert list(sched["target"]) == [x.name for x in plan.slots]
    np.testing.assert_array_equal(sched["start_s"], [x.switch for x in plan.slots])
    np.testing.assert_array_equal(sched["imaging_end_s"], [x.imaging_end for x in plan.slots])
    assert sched["target"].value_counts().min() >= 3  # each target recurs
    for k, start in enumerate(sched["start_s"]):
        assert r.parameters_built[f"slots.{k}.start"] == start
    ts = r.timeseries
    i = np.searchsorted(sched["start_s"].to_numpy(), ts["t_s"].to_numpy(), side="right") - 1
    assert list(ts["target"]) == list(sched["target"].to_numpy()[i])
    req = {q.cfg.id: q for q in load_requirements([ROOT / "requirements"], None)}["ADCS-OBS-002"]
    assert req.params.start == plan.options.orbits_from  # the planner counts the check's orbits
    assert req.check.evaluate(r, req.params) == 2.0


def test_planning_reads_nothing_of_the_simulation():
    """planning sits between control and simulation: it imports neither the simulation nor the
    execution layer (module level, as the import-cycle test reads the graph)."""
    from tests.test_imports import _graph

    graph = _graph(("gnbverify",))
    for module in (m for m in graph if m.startswith("gnbverify.planning")):
        assert not {m for m in graph[module] if m.startswith(("gnbverify.simulation", "gnbverify.execution"))}, module
    assert "gnbverify.planning.scheduler" in graph["gnbverify.simulation.build"]


def test_dispersed_planner_options_reach_the_plan(tmp_path):
    """A sweep over the planner's own options (margin, settling): each case's plan runs with the
    drawn values, read back from the built case as every dispersion is (the runner refuses a case
    whose draw did not reach the model)."""
    from ruamel.yaml import YAML

    from gnbverify.execution.plan import expand
    from gnbverify.execution.runner import parameter_mismatches
    from gnbverify.execution.scenarios import load_scenarios

    data, _ = load_yaml(MULTI)
    data["duration"] = "120 min"
    data["sweep"] = {"seed": 5, "monte_carlo": {"cases": {"quick": 2, "full": 2}, "dispersions": [
        {"path": "planner.margin", "distribution": "uniform", "low": "30 s", "high": "90 s"},
        {"path": "planner.settle", "distribution": "uniform", "low": "30 s", "high": "120 s"}]}}
    (tmp_path / "mt").mkdir()
    with open(tmp_path / "mt" / "mt.yaml", "w") as stream:
        YAML(typ="safe", pure=True).dump(data, stream)
    drawn = []
    for spec, sc in expand(load_scenarios([tmp_path / "mt"])["multi_target_mc"], "quick"):
        built = built_parameters(build_case(sc, seed=spec.seed))
        assert parameter_mismatches(spec.drawn, built) == []
        assert built["planner.margin"] == pytest.approx(spec.drawn["planner.margin"])
        drawn.append(spec.drawn["planner.settle"])
    assert drawn[0] != drawn[1]


def test_a_negative_blinded_track_delay_is_refused_naming_the_field():
    """The scenario schema refuses a negative delay with the field's name (the planner's options
    refuse it too)."""
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match="blinded_track_delay must not be negative"):
        planned(planner={"orbits_from": "30 min", "blinded_track_delay": "-1 s"})
    with pytest.raises(ValueError, match="blinded_track_delay"):
        sch.PlannerOptions(blinded_track_delay=-1.0)
