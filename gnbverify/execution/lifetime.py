"""Verification across the life: a ``lifetime`` requirement's epochs, their cases and its verdict.

A requirement of the aggregate kind ``lifetime`` (:mod:`gnbverify.checks.lifetime`, shipped:
ADCS-LIFE-001) is expanded in :func:`expand` when the plan is made:

1. **The life.** Each of its scenarios' orbits is propagated over ``[0, threshold]`` with the
   mean-element propagator (:func:`gnbverify.orbit.lifetime.scenario_lifetime`: J2, drag at
   ``activity``, Sun, Moon) from the scenario's nominal initial state and epoch.
2. **The epochs.** Mission times ``0, step, 2 step, ... <= threshold`` (``step_quick`` /
   ``step_full`` by profile), plus, with ``extremes``, the days of the largest and smallest beta
   angle, the smallest |beta| and the longest eclipse (:func:`~gnbverify.orbit.lifetime.extreme_epochs`);
   a day sampled twice is one epoch with both reasons.
3. **The cases.** At each epoch every scenario becomes a variant (id ``<scenario>@life:<date>``,
   label ``life:<date>``): its ``epoch`` is the life's date, its elements are the scenario's
   with the change of the mean elements since mission time 0 added (semi-major axis through the
   period, eccentricity, inclination, node, perigee), so epoch 0 is the scenario itself and the
   node drift, the decay and the Sun-Moon tilt of the inclination carry over; the node replaces
   ``orbit.ltan`` (the life's node is not the local time's). The epoch dispersion (the season
   over a year) is replaced by the life's date (a zero half-width, which keeps every other draw of
   the case: common random numbers between epochs). The phase is kept as the argument of
   latitude (the true anomaly, and a uniform phase dispersion's bounds, turned back by the
   perigee's turn, ~3 deg/day), so case k starts at the same place from the node at every epoch;
   the other dispersions stay.
   Each epoch runs ``cases_quick`` / ``cases_full`` cases of each scenario (at most its own count).
4. **The re-verified requirements.** Each requirement named in ``requirements`` gets a variant
   (id ``<requirement>@life:<date>``) over that epoch's variant scenarios, judged by its own
   criterion like the nominal one.
5. **The budgets.** Per epoch the momentum budget (:mod:`gnbverify.dynamics.momentum_budget`)
   on the first scenario's nominal case at that epoch: the attitude the flight software commands
   for its first target, one orbit from its nominal initial state; over the life the altitude
   budget at ``altitude_activity``.

After the run, :func:`finish` judges the ``lifetime`` requirement from the variants' verdicts
(:func:`gnbverify.checks.lifetime.lifetime`) and keeps the variants out of the main table: the
report shows them per epoch (:class:`LifeResult`, ``results.json`` ``lifetime``).
"""

from __future__ import annotations

import copy
import datetime as dt
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from ..checks.lifetime import MONTH, LifeEvidence, LifetimeParams
from ..checks.requirement import Requirement
from ..config.errors import ConfigError, ErrorCollector, suggest
from ..config.scenario import Scenario
from ..config.sweep import epoch_seconds
from ..config.units import si_text, to_si
from ..constants import JULIAN_YEAR, MU_EARTH, SECONDS_PER_DAY
from ..verdicts import ERROR, FAIL, GOAL_NOT_MET, INCOMPLETE, INCONCLUSIVE, NOT_RUN, PASS, Verdict
from .scenarios import ScenarioSource, value_at
from .plan import mc_cases

if TYPE_CHECKING:  # the budget's module compiles kernels: imported where it runs
    from ..dynamics.momentum_budget import MomentumBudget

LABEL = "life"
"""Variant label prefix of a life epoch (``life:2026-02-11``)."""

ORBIT_FIELDS = ("period", "eccentricity", "inclination", "raan", "arg_perigee", "true_anomaly")
"""The orbit elements an epoch writes into its scenarios (the true anomaly turned back by the
perigee's turn, so the argument of latitude, the phase from the node, stays)."""

_RANK = {PASS: 0, GOAL_NOT_MET: 0, INCONCLUSIVE: 1, NOT_RUN: 1, FAIL: 2, ERROR: 3, INCOMPLETE: 3}
"""How bad a re-verified requirement's verdict at an epoch is for the life: a ``should`` requirement
that fails (GOAL_NOT_MET) is reported in the epoch's row but, like at mission time 0, neither fails
nor downgrades the ``shall`` (and its margin is not the epoch's)."""


@dataclass(frozen=True)
class Epoch:
    """One sampled date of the life."""

    label: str
    t_s: float
    """Mission time since the scenarios' epoch [s]."""
    utc: str
    """The date (ISO, UTC)."""
    reasons: tuple[str, ...]
    """Why it is sampled: ``month 3`` (the step), ``beta_max``, ``beta_min``, ``beta_abs_min``, ``eclipse_max``."""
    beta_deg: float
    eclipse_min: float
    ltan_h: float
    perigee_km: float
    apogee_km: float


@dataclass(frozen=True)
class AltitudeBudget:
    """The mean perigee over the life at one activity level against the minimum."""

    activity: str
    minimum_km: float
    perigee_min_km: float
    t_min_days: float
    below_days: float | None
    """First day the mean perigee is below the minimum (None: never in the span)."""
    reentry_days: float | None

    @property
    def holds(self) -> bool:
        return self.below_days is None

    @property
    def margin_km(self) -> float:
        return self.perigee_min_km - self.minimum_km


@dataclass(frozen=True)
class LifeDesign:
    """What a plan holds for one ``lifetime`` requirement."""

    requirement_id: str
    children: tuple[str, ...]
    epochs: tuple[Epoch, ...]
    scenarios: dict[str, tuple[str, ...]]
    """Epoch label -> its variant scenario ids."""
    variants: dict[tuple[str, str], str]
    """(re-verified requirement, epoch label) -> variant requirement id."""
    momentum: dict[str, MomentumBudget]
    """Epoch label -> the momentum budget."""
    altitude: AltitudeBudget
    activity: str
    span_s: float
    propagation_s: float
    """Wall time of the long-term propagations and the budgets [s]."""

    @property
    def variant_scenarios(self) -> tuple[str, ...]:
        return tuple(s for e in self.epochs for s in self.scenarios[e.label])


def variant_id(base: str, label: str) -> str:
    return f"{base}@{label}"


def _error(req: Requirement, message: str, field: str) -> ConfigError:
    return ConfigError(message, file=req.file, line=req.line, item_id=req.id, field=field)


def _children(req: Requirement, by_id: Mapping[str, Requirement]) -> list[Requirement]:
    p: LifetimeParams = req.params
    errors = ErrorCollector()
    out = []
    for rid in p.requirements:
        child = by_id.get(rid)
        if child is None:
            errors.add(_error(req, f"unknown requirement '{rid}'{suggest(rid, by_id)}", "params.requirements"))
        elif not child.active or child.check.aggregate:
            errors.add(_error(req, f"'{rid}' is not re-verifiable at an epoch: it must be an active requirement "
                                   "checked on simulated cases (not reserved, by evidence or itself a lifetime)",
                              "params.requirements"))
        else:
            missing = [s for s in child.cfg.scenarios if s not in req.cfg.scenarios]
            if missing:
                errors.add(_error(req, f"'{rid}' runs on {', '.join(missing)}, not among this requirement's "
                                       f"scenarios ({', '.join(req.cfg.scenarios)}): add them to 'scenarios'",
                                  "scenarios"))
            out.append(child)
    errors.raise_if_any()
    return out


def _check_scenarios(req: Requirement, sources: Mapping[str, ScenarioSource]) -> None:
    first = sources[req.cfg.scenarios[0]].scenario
    for sid in req.cfg.scenarios:
        sc = sources[sid].scenario
        if sc.orbit.tle is not None:
            raise _error(req, f"scenario '{sid}' gives its orbit as a TLE: the life's epochs rewrite the orbital "
                              "elements, give it as elements (period, eccentricity, ...)", "scenarios")
        if sc.epoch != first.epoch:
            raise _error(req, f"scenario '{sid}' starts on {sc.epoch.isoformat()}, '{first.id}' on "
                              f"{first.epoch.isoformat()}: the life's mission time needs one start date", "scenarios")


def _orbit_key(sc: Scenario) -> str:
    return repr((sc.orbit, sc.epoch, sc.spacecraft, sc.models.eclipse, sc.models.density_scale))


def _runs(req: Requirement, sources: Mapping[str, ScenarioSource], years: float, activity: str) -> dict:
    """Scenario id -> its long-term run (scenarios with the same orbit, spacecraft and models share one)."""
    from ..orbit.lifetime import scenario_lifetime

    cache: dict[str, object] = {}
    out = {}
    for sid in req.cfg.scenarios:
        sc = sources[sid].scenario
        key = _orbit_key(sc)
        if key not in cache:
            cache[key] = scenario_lifetime(sc, years=years, activity=activity)
        out[sid] = cache[key]
    return out


def _epochs(run, span: float, step: float, extremes: bool) -> list[Epoch]:
    from ..orbit.lifetime import extreme_epochs

    tab = run.table
    days = tab["t_days"].to_numpy()
    times: dict[int, list[str]] = {}
    n = int(np.floor(span / step + 1e-9))
    for k in range(n + 1):
        day = int(round(k * step / SECONDS_PER_DAY))
        if day <= days[-1]:  # a life that re-enters ends its table early (the altitude budget fails it)
            times.setdefault(day, []).append(f"month {k * step / MONTH:.3g}")
    if extremes:
        for row in extreme_epochs(run).itertuples():
            times.setdefault(int(round(row.t_days)), []).append(row.kind)
    out = []
    for day in sorted(times):
        k = int(np.clip(np.searchsorted(days, day - 1e-9), 0, days.size - 1))
        utc = run.epoch.astype("datetime64[s]") + np.timedelta64(int(day * SECONDS_PER_DAY), "s")
        date = str(utc)
        out.append(Epoch(f"{LABEL}:{date[:10]}", float(day * SECONDS_PER_DAY), date, tuple(times[day]),
                         float(tab["beta_deg"].iloc[k]), float(tab["eclipse_min"].iloc[k]), float(tab["ltan_h"].iloc[k]),
                         float(tab["perigee_alt_km"].iloc[k]), float(tab["apogee_alt_km"].iloc[k])))
    return out


def epoch_elements(sc: Scenario, run, t: float) -> dict[str, float]:
    """The orbit elements (SI, :data:`ORBIT_FIELDS`) of scenario ``sc`` at mission time ``t``: its own
    plus the change of the life's mean elements since time 0 (module docstring)."""
    from ..orbit.geometry import raan_from_ltan

    m0, m = run.mean_elements_at(0.0), run.mean_elements_at(float(t))
    o = sc.orbit
    a0 = (MU_EARTH * (o.period / (2.0 * np.pi)) ** 2) ** (1.0 / 3.0)
    a = a0 + float(m.a - m0.a)
    raan0 = o.raan if o.ltan is None else float(raan_from_ltan(o.ltan / 3600.0, sc.epoch))
    return {
        "period": float(2.0 * np.pi * np.sqrt(a**3 / MU_EARTH)),
        "eccentricity": float(np.clip(o.eccentricity + float(m.e - m0.e), 0.0, 0.99)),
        "inclination": float(o.inclination + float(m.i - m0.i)),
        "raan": float(np.mod(raan0 + float(m.raan - m0.raan), 2.0 * np.pi)),
        "arg_perigee": float(np.mod(o.arg_perigee + float(m.argp - m0.argp), 2.0 * np.pi)),
    }


_KINDS = {"period": "time", "eccentricity": "dimensionless", "inclination": "angle", "raan": "angle",
          "arg_perigee": "angle"}


def epoch_source(source: ScenarioSource, run, epoch: Epoch, cases: Mapping[str, int]) -> ScenarioSource:
    """Scenario ``source`` at a life epoch (module docstring, step 3); ``cases`` the Monte Carlo count per profile."""
    from ..config.errors import validate

    sc = source.scenario
    raw = copy.deepcopy(source.raw)
    sid = variant_id(sc.id, epoch.label)
    raw["id"] = sid
    date = sc.epoch + dt.timedelta(seconds=epoch.t_s)
    raw["epoch"] = date.isoformat()
    orbit = {k: v for k, v in (raw.get("orbit") or {}).items() if k != "ltan"}
    elements = epoch_elements(sc, run, epoch.t_s)
    for name, value in elements.items():
        orbit[name] = si_text(value, _KINDS[name]) if _KINDS[name] != "dimensionless" else value
    # the phase is kept as the argument of latitude (from the node): the perigee turns ~3 deg/day
    turn = elements["arg_perigee"] - sc.orbit.arg_perigee
    orbit["true_anomaly"] = si_text(float(np.mod(sc.orbit.true_anomaly - turn, 2.0 * np.pi)), "angle")
    raw["orbit"] = orbit
    mc = (raw.get("sweep") or {}).get("monte_carlo")
    if mc is not None:
        mc["dispersions"] = [_at_epoch(d, turn) for d in mc["dispersions"]]
        mc["cases"] = {prof: min(int(n), mc_cases(sc, prof)) for prof, n in cases.items()}
    scenario = validate(Scenario, raw, file=source.file, node=source.node, item_id=sid, base_loc=source.loc)
    overrides = {"epoch": epoch_seconds(scenario.epoch),
                 **{f"orbit.{k}": value_at(scenario, f"orbit.{k}") for k in ORBIT_FIELDS}}
    return ScenarioSource(scenario, raw, source.file, source.loc, source.node, epoch.label, overrides)


def _at_epoch(d: Mapping, turn: float) -> Mapping:
    """A dispersion at a life epoch: the season's spread becomes the epoch's date (zero width); a
    uniform phase keeps each case's argument of latitude (its bounds turn back by the perigee's turn)."""
    if d.get("path") == "epoch":
        return {"path": "epoch", "distribution": "uniform", "half_width": "0 s"}
    if d.get("path") == "orbit.true_anomaly" and d.get("distribution") == "uniform" and "low" in d:
        return {**d, "low": si_text(to_si(d["low"], "angle") - turn, "angle"),
                "high": si_text(to_si(d["high"], "angle") - turn, "angle")}
    return d


def momentum_at(source: ScenarioSource) -> MomentumBudget:
    """The momentum budget of a scenario's nominal case (module docstring, step 5)."""
    from ..dynamics.momentum_budget import orbit_momentum_budget
    from ..dynamics.truth import TruthModel
    from ..simulation.build import build_case, build_spacecraft

    sc = source.scenario
    model = build_case(sc, 0)
    truth = TruthModel(sc.epoch, model.orbit_period + 60.0, build_spacecraft(sc), model.truth_model.options)
    r0, v0 = model.state0[0:3], model.state0[3:6]
    f = sc.flight_software
    return orbit_momentum_budget(truth, r0, v0, model.fsw.q_desired[0], model.orbit_period, law=f.desaturation,
                                 gain=f.desaturation_gain, on_fraction=float(model.fsw.dipole_on_fraction))


def altitude_at(sc: Scenario, years: float, activity: str, minimum: float) -> AltitudeBudget:
    from ..orbit.lifetime import scenario_lifetime

    run = scenario_lifetime(sc, years=years, activity=activity, eclipse=None)  # the perigee only
    tab = run.table
    perigee = tab["perigee_alt_km"].to_numpy()
    k = int(perigee.argmin())
    below = np.flatnonzero(perigee < minimum / 1e3)
    below_days = float(tab["t_days"].iloc[below[0]]) if below.size else (
        run.reentry_days if run.reentry_days is not None else None)
    return AltitudeBudget(activity, minimum / 1e3, float(perigee[k]), float(tab["t_days"].iloc[k]), below_days,
                          run.reentry_days)


def check(req: Requirement, by_id: Mapping[str, Requirement], sources: Mapping[str, ScenarioSource]) -> None:
    """The checks of a ``lifetime`` requirement that need no propagation (``gnbverify validate``):
    its re-verified requirements and its scenarios (raises :class:`ConfigError`)."""
    _children(req, by_id)
    _check_scenarios(req, sources)


def expand(req: Requirement, by_id: Mapping[str, Requirement], sources: Mapping[str, ScenarioSource],
           profile: str) -> tuple[LifeDesign, dict[str, ScenarioSource], list[Requirement]]:
    """The epochs, the variant scenarios and the variant requirements of a ``lifetime`` requirement
    (module docstring); raises :class:`ConfigError` naming the requirement's file, id and field."""
    import time

    p: LifetimeParams = req.params
    children = _children(req, by_id)
    _check_scenarios(req, sources)
    span = float(req.threshold)
    years = span / JULIAN_YEAR
    started = time.perf_counter()
    runs = _runs(req, sources, years, p.activity)
    first = req.cfg.scenarios[0]
    epochs = _epochs(runs[first], span, p.step(profile), p.extremes)
    cases = {"quick": p.cases_quick, "full": p.cases_full}
    new_sources: dict[str, ScenarioSource] = {}
    by_epoch: dict[str, tuple[str, ...]] = {}
    for e in epochs:
        ids = []
        for sid in req.cfg.scenarios:
            try:
                s = epoch_source(sources[sid], runs[sid], e, cases)
            except ConfigError as exc:
                raise _error(req, f"scenario '{sid}' at {e.utc}: {'; '.join(x.message for x in exc.errors)}",
                             "scenarios") from None
            new_sources[s.id] = s
            ids.append(s.id)
        by_epoch[e.label] = tuple(ids)
    variants, new_reqs = {}, []
    for child in children:
        for e in epochs:
            vid = variant_id(child.id, e.label)
            scen = tuple(variant_id(s, e.label) for s in child.cfg.scenarios)
            new_reqs.append(replace(child, cfg=child.cfg.model_copy(update={"id": vid, "scenarios": scen})))
            variants[(child.id, e.label)] = vid
    momentum = {e.label: momentum_at(new_sources[variant_id(first, e.label)]) for e in epochs}
    altitude = altitude_at(sources[first].scenario, years, p.altitude_activity, p.altitude_min)
    design = LifeDesign(req.id, tuple(c.id for c in children), tuple(epochs), by_epoch, variants, momentum, altitude,
                        p.activity, span, time.perf_counter() - started)
    return design, new_sources, new_reqs


# ------------------------------------------------------------------------------------ the result

@dataclass(frozen=True)
class EpochRow:
    """One epoch's outcome."""

    epoch: Epoch
    verdict: str
    """Worst verdict of the re-verified requirements there, FAIL also when the momentum budget fails."""
    passed: bool
    margin: float | None
    """Worst normalised margin of the re-verified requirements' worst cases (margin / |threshold|)."""
    binding: str | None
    """The requirement with that margin."""
    children: dict[str, dict]
    """Requirement id -> {verdict, worst, margin, unit, failed, cases}."""
    momentum: MomentumBudget


@dataclass
class LifeResult:
    design: LifeDesign
    rows: list[EpochRow]
    verdict: Verdict
    life_s: float


def _normalised(req: Requirement, v: Verdict) -> float | None:
    if v.margin is None or req.threshold in (None, 0.0) or not np.isfinite(v.margin):
        return None if v.margin is None or np.isnan(v.margin) else float(np.sign(v.margin) * np.inf)
    return float(v.margin / abs(req.threshold))


def judge_life(req: Requirement, design: LifeDesign, verdicts: Mapping[str, Verdict],
               by_id: Mapping[str, Requirement], case_metrics: Mapping[str, Sequence] | None = None) -> LifeResult:
    """The ``lifetime`` requirement's verdict from the variants' verdicts (module docstring); with
    ``case_metrics`` (variant id -> its cases) it counts the epochs' cases and those failing any of them."""
    rows = []
    for e in design.epochs:
        children, worst_rank, worst_v = {}, 0, PASS
        margin, binding = None, None
        for cid in design.children:
            vid = design.variants[(cid, e.label)]
            v, child = verdicts[vid], by_id[vid]
            children[cid] = {"verdict": v.verdict, "worst": None if v.worst_value is None else child.to_unit(v.worst_value),
                             "margin": None if v.margin is None else child.to_unit(v.margin), "unit": child.unit,
                             "failed": v.cases_failed, "cases": v.cases_run, "worst_case": v.worst_case}
            rank = _RANK.get(v.verdict, 3)
            if rank > worst_rank:
                worst_rank, worst_v = rank, v.verdict
            m = _normalised(child, v) if child.cfg.level == "shall" else None
            if m is not None and (margin is None or m < margin):
                margin, binding = m, cid
        budget = design.momentum[e.label]
        if not budget.holds and worst_rank < _RANK[FAIL]:
            worst_v = FAIL
        verdict = worst_v if worst_v != NOT_RUN else INCONCLUSIVE
        passed = _RANK.get(verdict, 3) <= 1 and budget.holds
        rows.append(EpochRow(e, verdict, passed, margin, binding, children, budget))
    t = np.array([r.epoch.t_s for r in rows])
    alt = design.altitude
    evidence = LifeEvidence(t, np.array([r.passed for r in rows]), design.span_s,
                            None if alt.below_days is None else alt.below_days * SECONDS_PER_DAY)
    life = req.check.evaluate(evidence, req.params)
    ranks = [_RANK.get(r.verdict, 3) for r in rows] + ([_RANK[FAIL]] if not alt.holds else [])
    top = max(ranks)
    verdict = {0: PASS, 1: INCONCLUSIVE, 2: FAIL, 3: ERROR}[top]
    if verdict != ERROR and not req.check.passes(life, req.threshold):
        verdict = FAIL
    if any(r.verdict == INCOMPLETE for r in rows):
        verdict = INCOMPLETE
    failing = [r.epoch.utc[:10] for r in rows if not r.passed]
    worst_row = min((r for r in rows if r.margin is not None), key=lambda r: r.margin, default=None)
    worst_case = None
    if worst_row is not None:
        worst_case = worst_row.children[worst_row.binding]["worst_case"]
    cases = [c for vid in design.variants.values() for c in (case_metrics or {}).get(vid, [])]
    cases_run = len({c.case_id for c in cases})
    cases_failed = len({c.case_id for c in cases if c.status == "fail"})
    cases_error = len({c.case_id for c in cases if c.status == "error"})
    message = (f"{len(rows)} epochs over {design.span_s / JULIAN_YEAR:g} years: "
               + (f"fails at {', '.join(failing)}" if failing else "no epoch fails")
               + f"; verified life {life / JULIAN_YEAR:.3g} years; mean perigee at {alt.activity} activity down to "
               f"{alt.perigee_min_km:.1f} km (minimum {alt.minimum_km:g} km)")
    v = Verdict(req.id, req.cfg.level, verdict, cases_run, cases_failed, cases_error, len(rows), life,
                req.check.margin(life, req.threshold), worst_case, None, None, None, None, None, None, message)
    return LifeResult(design, rows, v, life)


def finish(data):
    """The run's verdicts with each ``lifetime`` requirement judged and the variant requirements
    kept out of the main table (``data.lifetime``); a ``--case`` reproduction keeps its requirements."""
    from .harness import exit_code, traceability_table

    plan = data.plan
    if data.config.case is not None or not plan.lifetime:
        return data
    by_id = {r.id: r for r in plan.requirements}
    results = {}
    verdicts = dict(data.verdicts)
    for design in plan.lifetime:
        res = judge_life(by_id[design.requirement_id], design, verdicts, by_id, data.case_metrics)
        verdicts[design.requirement_id] = res.verdict
        results[design.requirement_id] = res
    hidden = {vid for d in plan.lifetime for vid in d.variants.values()}
    data.plan = replace(plan, requirements=[r for r in plan.requirements if r.id not in hidden])
    data.verdicts = {k: v for k, v in verdicts.items() if k not in hidden}
    data.case_metrics = {k: v for k, v in data.case_metrics.items() if k not in hidden}
    data.worst_series = {k: v for k, v in data.worst_series.items() if k not in hidden}
    data.lifetime = results
    data.table = traceability_table(data)
    data.exit_code = exit_code(list(data.verdicts.values()), data.config.strict, data.complete)
    return data


__all__ = ["AltitudeBudget", "Epoch", "EpochRow", "LABEL", "LifeDesign", "LifeResult", "check", "epoch_elements",
           "epoch_source", "expand", "finish", "judge_life", "momentum_at", "variant_id"]
