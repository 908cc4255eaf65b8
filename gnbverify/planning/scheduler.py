"""A target schedule over a run: greedy across orbits, exhaustive within each orbit.

Model (times from the scenario's epoch, SI):

* **Orbits** are counted from ``orbits_from`` with the period ``period``, as the checks count them
  (``targets_per_orbit`` / ``continuous_window`` with ``start``): orbit ``o`` is ``[T_o, T_o + P)``,
  ``T_o = orbits_from + o P``; a window counts for the orbit its imaging starts in, however long it
  runs. Only orbits that end within the run are planned (the checks count no other); after the
  last one the last slot runs on to the end.
* A **slot** is a target, a switch time (the flight software turns to it: REPOINT, or ACQUIRE at
  ``t = 0``, where the first slot switches) and a planned imaging window; it lasts until the next
  switch. The **desired attitude** of an imaging slot is the scenario's roll law for its target,
  planned on the ground's orbit at the start of the orbit the window counts for and looking one
  orbit ahead (:func:`~gnbverify.control.pointing.roll_law_quaternion`); its observability
  (:mod:`.observability`) is evaluated at that attitude from the start of the previous orbit to the
  end of the next (a window ends at the latest there).
* **Lead.** After a switch the spacecraft slews (the rotation angle from the previous slot's desired
  attitude over ``max_slew_rate``, the slew law's rate limit; 180 deg for the first slot, whose
  starting attitude the ground does not know), settles (``settle``), and is then *on target*. It
  must arrive where the star tracker is available at the new attitude and stays so through the
  window, and the window starts at least the requirement's acquisition allowance ``acquisition``
  after the arrival (and where the camera can image the target): slew, settling and allowance
  added, in that order. Conservative: ADCS-PNT-001's 10 min allowance was sized to hold a
  worst-case slew itself; the planner also spends it with the star tracker seeing, because the
  flight software enters TRACK only on a star-tracker attitude and, without gyros, loses the
  attitude in a long blind phase (measured: a slot that arrived blind for 20 min fell into safe hold
  and lost its window). ``settle`` (default 60 s): the closed loop enters TRACK 39-41 s after the end
  of the ideal ``angle / rate`` slew when the star tracker sees at its end (rate build-up and
  braking, settling under 0.5 deg, the 10 s TRACK hold; three repoints of
  ``paper_repoint_tania_australis`` and the former fixed ``multi_target_mc``), 118-252 s when it is
  blinded there (TRIAD's coarse gains), which the allowance covers.
* **Blinded slews.** Where the star tracker is blinded somewhere along a slew, the loop flies it on
  TRIAD's coarse gains and arrives late (:meth:`_Planner.slew_blinded`: the tracker's status by the
  observability's kernel at zero rate on the shortest rotation from the previous slot's desired
  attitude to the new one, at the samples a slew at the rate limit switched there passes, start
  and end attitudes included; not for the first slot, whose start the ground does not know;
  :attr:`Slot.blinded_slew`). Its window begins at least ``blinded_track_delay`` after the
  rate-limit arrival where that exceeds ``acquisition``: the arrival is later by the excess, and
  the allowance follows. A switch is admissible only with its own lead: one whose slew is blinded
  is made at least the blinded lead before the arrival (switch and hold times are checked
  likewise). The value to use would be measured, not derived: over 191 repoints of
  ``multi_target_mc``'s first 60 draws blinded at some time before TRACK, TRACK came a median 259 s
  and at the 90th percentile 1,106 s after the rate-limit arrival (README); the coarse loop's own
  second-order settling (``coarse_natural_frequency`` 0.02 rad/s, damping 0.9: ``4 / (zeta
  omega_n)`` = 222 s to 2 %) covers the median at best, not the tail, which also holds the blind
  phases at the new attitude and re-acquisition. But with 1,106 s the closed loop served both
  targets in every orbit in 34 of those 60 draws instead of 40 (README): switching a blinded lead
  earlier moves the slew into other blind phases (the paper's base case then fell into safe hold
  during its last, earlier slew). So the default is the allowance (600 s, the lead as before): the
  check flags the slots at risk, and a longer lead needs a model of the loop's blind phases.
* **Attribution.** A window counts for orbit ``o`` only if the camera cannot have begun imaging the
  target before ``T_o``: its observable run starts at or after ``T_o``, or the switch waits until the
  slew at the rate limit ends at ``T_o`` (the previous window runs on meanwhile). The first slot
  (it switches at ``t = 0``) and a slot after one on the same target (its imaging would run on from
  the previous window) cannot wait: their run must start, or their slew end, at or after ``T_o``.
  And the imaging (from the arrival, where the target is observable) begins at least ``margin``
  before ``T_{o+1}``, also for a window the balancing below moves later, because the loop may
  settle late: one that began 13 s after its orbit's end in the closed loop was lost to the next.
  A target in two consecutive slots needs a sample between its windows at which it is not
  observable (else the checks see one window, counted once).
* **Switch** to the next slot: as late as still arrives on time, so the previous target is imaged
  to the end of its observable run if that comes first (never before the attribution allows).
  **Holds** (``sun_earth_avoiding`` only, the one law whose roll depends on the interval): a wait on
  a target outside a window (after a window, until the next switch; before the first window, if it
  counts for the first orbit) is held with the roll the law gives for the star tracker alone over
  the wait, when that keeps it available for longer than the roll takes. Without holds the switch
  is the one that leaves the tracker blind the least over the wait (at the old attitude before it,
  at the new one after the slew).

**Algorithm.** Orbit by orbit, from where the previous orbit's last window ended: every order of
the candidates (all permutations for up to :data:`MAX_EXHAUSTIVE` candidates; beyond that the greedy
choice of the candidate whose window ends first) is placed slot after slot, each window of
``min_window + margin`` at the earliest sample the lead and the attribution allow, a candidate that
does not fit being skipped. The order serving the most candidates wins, then the one finishing
first (the most room for the next orbit), then the first in list order. For a given order the
earliest placement is optimal (a later window only delays the next), so within an orbit, from the
previous orbit's end, the number of distinct targets served is the largest the rules above allow.
Then the second objective, imaging time: where a window is cut by the next switch while its target
stays observable, the next window moves later as far as that lengthens the shorter of the two (room
on both sides for a late settling); the switches are set, and every window runs on to the end of
its observable run or to the next switch, whichever comes first; windows never move earlier.
Deterministic: no random numbers; the same scenario gives the same plan.

**Limits.** Across orbits the plan is greedy: it maximises each orbit in turn and never gives up a
target in one orbit to serve more in the next (a requirement on the worst orbit could prefer that),
and the attitude an orbit ends in (hence the next slew) is not optimised. The roll law looks over
the whole orbit from its start, not over the chosen window. Window edges are on the sample grid
(``sample_step``). The lead is a plan, not a guarantee: the slew's path is taken as the shortest
rotation at the rate limit (the loop's own path is not modelled), and by default a blinded slew
leads as a seeing one (above), so a fifth of such repoints arrive after the allowance; the closed
loop may also lose the target in a blind phase or fall into safe hold. The checks measure what it
does.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from itertools import permutations
from typing import NamedTuple

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation, Slerp

from ..attitude import quat_angle_between
from ..control.pointing import RollLaw, roll_law_quaternion
from ..environment.ephemeris import sun_position_eci
from ..sensors.star_tracker import StarTracker, TrackerStatus
from .observability import Geometry, target_observability, tracker_status_along

MAX_EXHAUSTIVE = 5
"""Most candidates for which every order is tried in each orbit (5! = 120 orders)."""

_EPS = 1e-6
"""Time tolerance [s] for comparisons on the sample grid."""


@dataclass(frozen=True)
class PlannerOptions:
    """The planner's options (SI); defaults documented in the module docstring and the README."""

    min_window: float = 900.0
    """A target counts as served in an orbit when imaged for this long in a window starting there [s]."""
    margin: float = 60.0
    """Planned windows are at least ``min_window + margin`` long: the checks read a window on the log
    (one log step conservative, and the switch's own tick belongs to the next slot) and the
    planner's edges are known to one sample; 1 min covers a 5-10 s log, a 10 s sample and the ground
    orbit's error with room to spare [s]."""
    acquisition: float = 600.0
    """The requirement's acquisition allowance after a switch [s] (ADCS-PNT-001: 10 min)."""
    settle: float = 60.0
    """Settling after the slew [s] (module docstring)."""
    blinded_track_delay: float = 600.0
    """After a slew along which the star tracker is blinded (at the start attitude, on the slerp path
    or at its end, at the rate limit's times), the planned window begins at least this long after
    the rate-limit arrival (``slew_time``), where ``acquisition`` is shorter [s]. Default: the
    allowance, i.e. no longer lead; the measured 90th percentile (1,106 s) served fewer targets in
    the closed loop (module docstring)."""
    sample_step: float = 10.0
    """Time step of the observability samples [s]: window edges are known to one step."""
    orbits_from: float = 0.0
    """Orbits are counted from this time [s] (the checks' ``start``); no window starts before it."""

    def __post_init__(self) -> None:
        if not (np.isfinite(self.min_window) and self.min_window > 0.0):
            raise ValueError(f"min_window must be a positive time, got {self.min_window!r} s")
        if not (np.isfinite(self.sample_step) and 0.0 < self.sample_step <= self.min_window):
            raise ValueError(f"sample_step must be positive and at most min_window, got {self.sample_step!r} s")
        for name in ("margin", "acquisition", "settle", "blinded_track_delay", "orbits_from"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v >= 0.0):
                raise ValueError(f"{name} must be a time >= 0, got {v!r} s")


@dataclass(frozen=True)
class Pointing:
    """How the spacecraft points at a target (SI)."""

    roll_law: RollLaw
    """``flight_software.desired_attitude``."""
    boresight_body: np.ndarray
    """Camera boresight, body axes."""
    camera_sun_exclusion: float
    earth_limb_margin: float
    max_slew_rate: float
    """The slew law's rate limit [rad/s] (must be > 0: the slew time comes from it)."""
    eclipse: str = "cylindrical"
    """The truth's shadow model, for the Sun tests."""

    def __post_init__(self) -> None:
        if not self.max_slew_rate > 0.0:
            raise ValueError("planning needs a slew-rate limit > 0 (the slew time comes from it)")


@dataclass(frozen=True)
class Slot:
    """One planned slot: the target, when the flight software switches to it, when it is planned to
    be on target, and the planned imaging window (NaN when the plan has no window at all and the
    slot only keeps the spacecraft pointed)."""

    target: int
    """Index into the candidate list."""
    name: str
    switch: float
    """Switch time [s]: the slot starts here (the flight software's ``target_start``)."""
    arrival: float
    """Switch + slew at the rate limit + settling [s]: on target; after a blinded slew (below) later
    by what ``blinded_track_delay`` exceeds ``acquisition`` by."""
    imaging_start: float
    """Planned start of the imaging window [s]: at least the acquisition allowance after the
    arrival, where the camera can image the target (it may image it from the arrival on)."""
    imaging_end: float
    orbit: int
    """The orbit (from ``orbits_from``) the window counts for; -1 without a window."""
    slew_angle: float
    """Rotation from the previous slot's desired attitude [rad] (pi for the first slot)."""
    q_desired: np.ndarray = field(repr=False)
    """The slot's desired attitude (scalar last, ECI to body)."""
    hold: bool = False
    """A hold: the camera stays on the target, with a roll for the star tracker over a wait."""
    blinded_slew: bool = False
    """The star tracker is blinded somewhere along the slew into this slot (its lead is longer where
    ``blinded_track_delay`` exceeds ``acquisition``)."""


@dataclass(frozen=True)
class OrbitPlan:
    """What the plan achieves in one orbit, and why it misses the candidates it misses."""

    orbit: int
    start: float
    """``T_o`` [s]."""
    complete: bool
    """The orbit ends within the run (the checks count only complete orbits)."""
    served: tuple[str, ...]
    """Targets with a planned window of at least ``min_window + margin`` counted for this orbit."""
    missed: tuple[tuple[str, str], ...]
    """(target, reason) for the other candidates."""


@dataclass(frozen=True)
class Plan:
    """A target schedule (:func:`plan_schedule`)."""

    slots: tuple[Slot, ...]
    orbits: tuple[OrbitPlan, ...]
    period: float
    options: PlannerOptions

    def table(self) -> pd.DataFrame:
        """The slots: target, switch and planned imaging window [s], orbit, slew angle [deg]."""
        return pd.DataFrame({
            "target": [s.name for s in self.slots],
            "start_s": [s.switch for s in self.slots],
            "arrival_s": [s.arrival for s in self.slots],
            "imaging_start_s": [s.imaging_start for s in self.slots],
            "imaging_end_s": [s.imaging_end for s in self.slots],
            "orbit": [s.orbit for s in self.slots],
            "slew_deg": [np.degrees(s.slew_angle) for s in self.slots],
            "hold": [s.hold for s in self.slots],
        })

    def served_per_orbit(self, complete_only: bool = True) -> np.ndarray:
        """Number of targets served in each (complete) orbit."""
        return np.array([len(o.served) for o in self.orbits if o.complete or not complete_only], int)


class _Orbital(NamedTuple):
    """A target's desired attitude for one orbit and its observability at it (:meth:`_Planner.orbital`)."""

    q: np.ndarray
    obs: np.ndarray
    """Observable at each sample (camera and tracker)."""
    blind: np.ndarray
    """``(n + 1,)`` prefix counts of the samples with the tracker not available at ``q``."""
    runs: np.ndarray
    """``(r, 2)`` first and last sample of each run of observable samples."""
    clear_from: np.ndarray
    """``(r,)`` first sample of the tracker's run of availability that holds each observable run."""


@dataclass
class _Candidate:
    target: int
    orbit: int
    slew: float
    """Rotation angle from the previous slot's attitude [rad]."""
    lead: float
    """Switch to on target [s] (:meth:`_Planner.lead`)."""
    blinded: bool
    """The star tracker is blinded along the slew from the switch :meth:`_Planner.place` chose."""
    arrival: int
    """Sample from which the spacecraft is on target with the star tracker available (switch at the
    earliest)."""
    start: int
    """First sample of the planned window (``min_window + margin``)."""
    end: int
    run_start: int
    """First sample of the observable run holding the window."""
    run_end: int
    """Last sample of that run."""


class _Planner:
    """The state of one planning run (:func:`plan_schedule`)."""

    def __init__(self, names, targets_eci, geometry, tracker, pointing, options, period, duration):
        self.names = list(names)
        self.u = np.asarray(targets_eci, float).reshape(-1, 3)
        self.g = geometry
        self.tracker = tracker
        self.p = pointing
        self.o = options
        self.period = float(period)
        self.duration = float(duration)
        self.t = geometry.t
        self.h = geometry.step if geometry.t.size > 1 else options.sample_step
        self.need = int(np.ceil((options.min_window + options.margin) / self.h - 1e-9))
        """Sample intervals in a window of ``min_window + margin``."""
        self._cache: dict[tuple[int, int], _Orbital] = {}
        self._blinded: dict[tuple[bytes, bytes, int], bool] = {}

    def orbit_start(self, o: int) -> float:
        return self.o.orbits_from + o * self.period

    def index_ceil(self, t: float) -> int:
        """The first sample at or after ``t`` (``n`` if none)."""
        return int(np.clip(np.ceil(t / self.h - 1e-9), 0, self.t.size))

    def index_floor(self, t: float) -> int:
        """The last sample at or before ``t`` (-1 if none)."""
        return int(np.clip(np.floor(t / self.h + 1e-9), -1, self.t.size - 1))

    def slew_time(self, slew: float) -> float:
        """Slew at the rate limit plus settling [s]."""
        return slew / self.p.max_slew_rate + self.o.settle

    def slew_blinded(self, q_from: np.ndarray, q_to: np.ndarray, j0: int) -> bool:
        """Whether the star tracker is blinded somewhere along the slew from ``q_from`` to ``q_to``
        switched at sample ``j0``: its status (the observability's kernel) on the shortest rotation
        (slerp) at the samples a slew at the rate limit passes, from the start attitude at the
        switch to the end attitude when the slew ends (inclusive)."""
        key = (q_from.tobytes(), q_to.tobytes(), int(j0))
        if key not in self._blinded:
            angle = float(quat_angle_between(q_from, q_to))
            duration = angle / self.p.max_slew_rate
            j1 = self.index_ceil(self.t[j0] + duration)
            idx = np.arange(j0, min(j1, self.t.size - 1) + 1)
            frac = np.clip((self.t[idx] - self.t[j0]) / duration, 0.0, 1.0) if duration > 0.0 else np.ones(idx.size)
            if j1 >= self.t.size:  # the slew ends after the last sample: its end attitude there
                frac[-1] = 1.0
            path = Slerp([0.0, 1.0], Rotation.from_quat(np.array([q_from, q_to])))(frac).as_quat()
            status = tracker_status_along(path, self.g, self.tracker, idx, eclipse=self.p.eclipse)
            self._blinded[key] = bool(np.any(status != TrackerStatus.OK))
        return self._blinded[key]

    def lead(self, slew: float, blinded: bool) -> float:
        """Switch to on target [s]: :meth:`slew_time`; for a blinded slew plus what
        ``blinded_track_delay`` exceeds ``acquisition`` by (the allowance follows the arrival)."""
        return self.slew_time(slew) + (max(0.0, self.o.blinded_track_delay - self.o.acquisition) if blinded else 0.0)

    def attitude(self, k: int, t0: float) -> np.ndarray:
        """Target ``k``'s desired attitude by the roll law, planned at ``t0`` for one orbit."""
        r, v = self.g.state_at(t0)
        return roll_law_quaternion(self.p.roll_law, self.u[k], sun_position_eci(self.g.epoch, t0), r, v, self.period,
                                   self.p.boresight_body, self.tracker.boresight_body, self.tracker.params.exclusions,
                                   camera_sun_exclusion=self.p.camera_sun_exclusion,
                                   earth_limb_margin=self.p.earth_limb_margin)

    def orbital(self, k: int, o: int) -> _Orbital:
        """Target ``k``'s desired attitude for orbit ``o`` and its observability there, from the start
        of the previous orbit to the end of the next (outside: not observable, tracker blind)."""
        key = (k, o)
        if key not in self._cache:
            t0 = self.orbit_start(o)
            q = self.attitude(k, t0)
            lo, hi = self.index_ceil(t0 - self.period), self.index_floor(t0 + 2.0 * self.period) + 1
            obs = np.zeros(self.t.size, bool)
            ok = np.zeros(self.t.size, bool)
            if hi > lo:
                ob = target_observability(self.u[k][None], q[None], self.g, self.tracker,
                                          camera_sun_exclusion=self.p.camera_sun_exclusion,
                                          earth_limb_margin=self.p.earth_limb_margin, eclipse=self.p.eclipse,
                                          samples=slice(lo, hi))
                obs[lo:hi] = ob.observable[0]
                ok[lo:hi] = ob.tracker[0] == TrackerStatus.OK
            d = np.diff(np.concatenate([[0], obs.astype(np.int8), [0]]))
            runs = np.column_stack([np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1])
            blind_at = np.flatnonzero(~ok)  # observable implies clear: each run lies in a clear run
            before = np.searchsorted(blind_at, runs[:, 0]) - 1
            clear_from = np.where(before >= 0, blind_at[np.maximum(before, 0)] + 1, 0)
            self._cache[key] = _Orbital(q, obs, np.concatenate([[0], np.cumsum(~ok)]), runs, clear_from)
        return self._cache[key]

    def earliest_switch(self, o: int, slew: float, run_start: int) -> int:
        """The earliest switch sample to a slot whose window counts for orbit ``o`` and lies in the
        observable run starting at sample ``run_start``: where that run starts before ``T_o``, the slew
        at the rate limit must end at or after ``T_o`` (attribution, module docstring); 0 otherwise
        (``n`` if no sample is late enough)."""
        t0 = self.orbit_start(o)
        if self.t[run_start] >= t0 - _EPS:
            return 0
        return self.index_ceil(t0 - slew / self.p.max_slew_rate)

    def place(self, k: int, o: int, t_free: float, prev: _Candidate | None) -> _Candidate | None:
        """The earliest window of target ``k`` counted for orbit ``o``, the switch at ``t_free`` or
        later, after ``prev`` (module docstring), or None. Where the observable run starts before
        ``T_o`` the switch waits until the slew ends at ``T_o`` (:meth:`earliest_switch`), except for
        the first slot (its switch is at ``t = 0``) and after a slot on the same target (the imaging
        would run on from the previous window: one window, for the previous orbit)."""
        a = self.orbital(k, o)
        slew = np.pi if prev is None else float(quat_angle_between(self.orbital(prev.target, prev.orbit).q, a.q))
        t0, t1 = self.orbit_start(o), self.orbit_start(o + 1)
        latest_begin = t1 - self.o.margin - _EPS  # a late settling must not move the window into the next orbit
        for (r0, r1), c0 in zip(a.runs, a.clear_from):
            if self.t[r0] >= latest_begin:
                return None
            t_switch = t_free
            if prev is None or prev.target == k:
                if prev is not None and r0 <= prev.end:
                    continue  # no break in the imaging of this target since the previous window
                if max(self.t[r0], t_free + slew / self.p.max_slew_rate) < t0 - _EPS:
                    continue  # the camera could image it before the orbit starts: one window, for the last orbit
            else:
                j = self.earliest_switch(o, slew, int(r0))
                if j >= self.t.size:
                    return None
                t_switch = max(t_free, float(self.t[j]))
            blinded = prev is not None and self.slew_blinded(self.orbital(prev.target, prev.orbit).q, a.q,
                                                             self.index_ceil(t_switch))
            lead = self.lead(slew, blinded)
            arrival = self.index_ceil(max(t_switch + lead, self.t[c0]))
            if arrival >= self.t.size:
                return None
            start = max(int(r0), self.index_ceil(self.t[arrival] + self.o.acquisition))
            if start + self.need <= r1 and max(self.t[r0], self.t[arrival]) < latest_begin:
                return _Candidate(k, o, slew, lead, blinded, arrival, start, start + self.need, int(r0), int(r1))
        return None

    def sequence(self, order: Sequence[int] | None, o: int, t_free: float,
                 prev: _Candidate | None) -> list[_Candidate]:
        """Place the candidates in ``order`` (None: greedily, the earliest-ending next) in orbit ``o``."""
        seq: list[_Candidate] = []
        left = list(range(len(self.names))) if order is None else list(order)
        while left:
            if order is None:
                placed = [c for c in (self.place(k, o, t_free, prev) for k in left) if c is not None]
                best = min(placed, key=lambda c: c.end, default=None)
            else:
                best = None
                while left and best is None:
                    best = self.place(left.pop(0), o, t_free, prev)
            if best is None:
                break
            if best.target in left:
                left.remove(best.target)
            seq.append(best)
            t_free, prev = float(self.t[best.end]), best
        return seq

    def missed_reason(self, k: int, o: int) -> str:
        """Why target ``k`` has no window in orbit ``o``."""
        a = self.orbital(k, o)
        t0, t1 = self.orbit_start(o), self.orbit_start(o + 1)
        longest = 0.0
        for (r0, r1), c0 in zip(a.runs, a.clear_from):
            if self.t[r0] < t1 - self.o.margin - _EPS and self.t[r1] >= t0 - _EPS:
                on_target = self.t[c0] if self.t[r0] >= t0 - _EPS else max(self.t[c0], t0)  # attribution
                start = max(int(r0), self.index_ceil(on_target + self.o.acquisition))
                if start + self.need <= r1:
                    return "observable, but no room for its slew, settling and acquisition after the other slots"
                longest = max(longest, (r1 - start) * self.h)
        return (f"no window of min_window + margin ({self.need * self.h / 60:g} min) in an observable run of this "
                f"orbit (from its start on) after the acquisition allowance with the star tracker available "
                f"(longest {longest / 60:.1f} min)")

    def run(self) -> Plan:
        chosen: list[_Candidate] = []
        summaries: list[OrbitPlan] = []
        t_free, prev = 0.0, None
        m = len(self.names)
        last_start = self.t[-1] - self.o.acquisition - self.need * self.h
        o = 0
        while self.orbit_start(o) < self.duration - _EPS:
            complete = self.orbit_start(o + 1) <= self.duration + _EPS
            if not complete or self.orbit_start(o) > last_start + _EPS:
                summaries.append(OrbitPlan(o, self.orbit_start(o), complete, (), tuple(
                    (n, "not planned: the orbit does not end within the run" if not complete else
                     "no window fits in the run from this orbit on") for n in self.names)))
                o += 1
                continue
            best: list[_Candidate] = []
            best_key = None
            for order in (permutations(range(m)) if m <= MAX_EXHAUSTIVE else [None]):
                seq = self.sequence(order, o, t_free, prev)
                key = (len(seq), -(seq[-1].end if seq else -1))
                if best_key is None or key > best_key:
                    best, best_key = seq, key
            chosen += best
            if best:
                t_free, prev = float(self.t[best[-1].end]), best[-1]
            served = {c.target for c in best}
            summaries.append(OrbitPlan(o, self.orbit_start(o), complete, tuple(self.names[c.target] for c in best),
                                       tuple((self.names[k], self.missed_reason(k, o)) for k in range(m)
                                             if k not in served)))
            o += 1
        return Plan(self.slots(self.balance(chosen)), tuple(summaries), self.period, self.o)

    def balance(self, chosen: list[_Candidate]) -> list[_Candidate]:
        """Share the time between consecutive windows: where a window is cut by the next switch while
        its target stays observable, move the next window (its arrival, start and end) later, as far
        as the largest of the two shortest window lengths, within the next window's run and the time
        the slot after it needs, its imaging beginning at least ``margin`` before its orbit ends
        (ties to no move). The count per orbit is unchanged; what it buys is room for a late settling
        on both sides."""
        out = list(chosen)
        for i in range(len(out) - 1):
            a, b = out[i], out[i + 1]
            if a.target == b.target:
                continue
            hi = b.run_end - b.end
            b_limit = b.run_end
            if i + 2 < len(out):
                c = out[i + 2]
                b_limit = min(b_limit, self.index_floor(self.t[c.arrival] - c.lead))
                hi = min(hi, b_limit - b.end)
                if c.target == b.target:  # keep the break in observability before c's window
                    dark = np.flatnonzero(~self.orbital(c.target, c.orbit).obs[b.end + 1 : c.start])
                    hi = min(hi, int(dark[-1]) if dark.size else 0)
            if hi <= 0:
                continue
            d = np.arange(hi + 1)
            begins = np.maximum(self.t[b.run_start], self.t[b.arrival + d])
            d = d[begins < self.orbit_start(b.orbit + 1) - self.o.margin - _EPS]  # holds at d = 0 (place())
            switch = np.floor((self.t[b.arrival + d] - b.lead) / self.h + 1e-9).astype(int)
            shortest = np.minimum(np.minimum(a.run_end, switch) - a.start, b_limit - (b.start + d))
            best = int(d[np.argmax(shortest)])
            out[i + 1] = replace(b, arrival=b.arrival + best, start=b.start + best, end=b.end + best)
        return out

    @property
    def holds(self) -> bool:
        """Waits are held with their own roll (only the ``sun_earth_avoiding`` law has a free roll that
        depends on the interval; the others would give the imaging attitude again)."""
        return self.p.roll_law == "sun_earth_avoiding"

    def switch_index(self, a: _Candidate, b: _Candidate) -> int:
        """When to switch from ``a``'s slot to ``b``'s, between the end of ``a``'s planned window (or
        :meth:`earliest_switch`, if later) and the latest switch that still arrives on ``b`` in time.
        With holds (:meth:`hold`): the latest, so that the spacecraft arrives where ``b``'s
        observability begins and the wait is held.
        Otherwise the sample that leaves the tracker blind the least (at ``a``'s attitude before the
        switch, at ``b``'s after the slew; the slew costs the same whenever it is made), ties to the
        later (longer imaging of ``a``)."""
        if a.target == b.target:
            return a.end  # the break in imaging found by place() lies after this
        lo = max(a.end, self.earliest_switch(b.orbit, b.slew, b.run_start))
        hi = max(lo, self.index_floor(self.t[b.arrival] - b.lead))
        j = np.arange(lo, hi + 1)
        lead = np.full(j.size, b.lead)
        if not b.blinded:  # a switch whose slew is blinded arrives in time only if made a blinded lead early
            qa, qb = self.orbital(a.target, a.orbit).q, self.orbital(b.target, b.orbit).q
            hi_blind = self.index_floor(self.t[b.arrival] - self.lead(b.slew, True))
            if self.holds:  # the latest such switch (the slew from a hold is checked in slots())
                return int(next((x for x in j[::-1] if x <= hi_blind or not self.slew_blinded(qa, qb, int(x))), lo))
            blinded = np.array([bool(self.slew_blinded(qa, qb, int(x))) for x in j])
            keep = ~blinded | (j <= hi_blind)
            keep[0] |= not keep.any()  # none: lo, which place() saw clear before any balancing
            j, lead = j[keep], np.where(blinded[keep], self.lead(b.slew, True), b.lead)
        elif self.holds:
            return hi
        blind_a = self.orbital(a.target, a.orbit).blind
        blind_b = self.orbital(b.target, b.orbit).blind
        arrive = np.minimum(np.ceil((self.t[j] + lead) / self.h - 1e-9).astype(int), b.start)
        cost = (blind_a[j] - blind_a[a.end]) + (blind_b[b.start] - blind_b[arrive])
        return int(j[np.flatnonzero(cost == cost.min())[-1]])

    def hold(self, k: int, q_imaging: np.ndarray, blind: np.ndarray, lo: int, hi: int) -> tuple[np.ndarray, float] | None:
        """A hold of target ``k`` over samples ``[lo, hi)``: the camera stays on the target with the roll
        the law gives for the star tracker alone over the wait (every sample counts, not only those
        where the camera can image). Returns its attitude and the roll from ``q_imaging`` [rad], or
        None when it would not keep the tracker clear for longer than the roll itself takes (``blind``:
        prefix counts of the blind samples at ``q_imaging``)."""
        if not self.holds or hi - lo < 2:
            return None
        t0, span = float(self.t[lo]), float(self.t[hi] - self.t[lo])
        r, v = self.g.state_at(t0)
        q = roll_law_quaternion("sun_earth_avoiding", self.u[k], sun_position_eci(self.g.epoch, t0), r, v, span,
                                self.p.boresight_body, self.tracker.boresight_body, self.tracker.params.exclusions,
                                camera_sun_exclusion=None, earth_limb_margin=self.p.earth_limb_margin,
                                n_samples=max(36, hi - lo))
        roll = float(quat_angle_between(q, q_imaging))
        settled = min(hi, self.index_ceil(t0 + self.slew_time(roll)))
        ob = target_observability(self.u[k][None], q[None], self.g, self.tracker,
                                  camera_sun_exclusion=self.p.camera_sun_exclusion,
                                  earth_limb_margin=self.p.earth_limb_margin, eclipse=self.p.eclipse,
                                  samples=slice(settled, hi))
        gained = (blind[hi] - blind[lo]) - int(np.sum(ob.tracker[0] != TrackerStatus.OK))
        return (q, roll) if gained * self.h > self.slew_time(roll) else None

    def slots(self, chosen: list[_Candidate]) -> tuple[Slot, ...]:
        """The slots of the chosen windows: switch times, windows extended to the end of their
        observable run or to the next switch, and holds over the waits."""
        if not chosen:  # nothing observable: keep the spacecraft on the first candidate
            q = self.attitude(0, 0.0)
            return (Slot(0, self.names[0], 0.0, float("nan"), float("nan"), float("nan"), -1, float(np.pi), q),)
        out: list[Slot] = []
        nan = float("nan")
        first = chosen[0]
        a = self.orbital(first.target, first.orbit)
        q_prev, t_switch = None, 0.0
        if first.orbit == 0:  # before the first window (counted for orbit 0 whatever it images meanwhile)
            lo = min(first.arrival, self.index_ceil(self.slew_time(np.pi)))
            h = self.hold(first.target, a.q, a.blind, lo, first.arrival)
            if h is not None:
                sw = self.index_floor(self.t[first.arrival] - self.slew_time(h[1]))
                if sw >= lo and self.slew_blinded(h[0], a.q, sw):  # the roll back crosses a blinded tracker
                    sw = self.index_floor(self.t[first.arrival] - self.lead(h[1], True))
                if sw >= lo:
                    out.append(Slot(first.target, self.names[first.target], 0.0, self.slew_time(np.pi), nan, nan,
                                    -1, float(np.pi), h[0], hold=True))
                    q_prev, t_switch = h[0], float(self.t[sw])
        for i, c in enumerate(chosen):
            a = self.orbital(c.target, c.orbit)
            slew = float(np.pi if q_prev is None else quat_angle_between(q_prev, a.q))
            nxt = chosen[i + 1] if i + 1 < len(chosen) else None
            if nxt is None:
                end, sw, held = c.run_end, None, None
            else:
                sw = self.switch_index(c, nxt)
                end = max(c.end, min(c.run_end, sw))
                held = self.hold(c.target, a.q, a.blind, end, sw) if nxt.target != c.target else None
                if held is not None:  # the slew to the next slot now starts from the hold's attitude
                    q_next = self.orbital(nxt.target, nxt.orbit).q
                    slew_next = float(quat_angle_between(held[0], q_next))
                    late = self.index_floor(self.t[nxt.arrival] - self.lead(slew_next, nxt.blinded))
                    if not nxt.blinded and self.slew_blinded(held[0], q_next, max(late, 0)):
                        late = self.index_floor(self.t[nxt.arrival] - self.lead(slew_next, True))
                    earliest = max(self.index_ceil(self.t[end] + self.slew_time(held[1])),
                                   self.earliest_switch(nxt.orbit, slew_next, nxt.run_start))  # attribution
                    if late >= earliest:
                        sw = late
                    else:
                        held = None
            blinded = q_prev is not None and self.slew_blinded(q_prev, a.q, self.index_ceil(t_switch))
            out.append(Slot(c.target, self.names[c.target], t_switch, t_switch + self.lead(slew, blinded),
                            float(self.t[c.start]), float(self.t[end]), c.orbit, slew, a.q, blinded_slew=blinded))
            q_prev = a.q
            if held is not None:
                t_hold = float(self.t[end])
                out.append(Slot(c.target, self.names[c.target], t_hold, t_hold + self.slew_time(held[1]), nan, nan,
                                -1, held[1], held[0], hold=True))
                q_prev = held[0]
            if sw is not None:
                t_switch = float(self.t[sw])
        return tuple(out)


def plan_schedule(names: Sequence[str], targets_eci: np.ndarray, geometry: Geometry, tracker: StarTracker,
                  pointing: Pointing, options: PlannerOptions, *, period: float, duration: float) -> Plan:
    """Plan the slots of a run of ``duration`` [s] over the candidates ``names`` (unit directions
    ``targets_eci`` ``(m, 3)``, J2000) on ``geometry`` (sampled at ``options.sample_step``), orbits of
    ``period`` [s] counted from ``options.orbits_from`` (module docstring)."""
    if len(names) == 0 or len(names) != np.asarray(targets_eci).reshape(-1, 3).shape[0]:
        raise ValueError("need one direction per candidate, and at least one candidate")
    if abs(geometry.step - options.sample_step) > 1e-9 * options.sample_step and geometry.t.size > 1:
        raise ValueError(f"the geometry is sampled every {geometry.step:g} s, the options say {options.sample_step:g} s")
    return _Planner(names, targets_eci, geometry, tracker, pointing, options, period, duration).run()
