"""The ``sensitivity`` profile: the requirements re-verified over each assumption's plausible range.

``gnbverify run requirements/ --profile sensitivity`` reads the assumption register among the
requirement files (:mod:`gnbverify.checks.assumptions`) and runs, in one run folder and on one
backend, the nominal run and one *variant* per assumption and end of its range (``low``,
``high``) or alternative: that one value changed, every other value nominal. Each variant is
made of the existing machinery:

* an assumption on a scenario field gives each scenario it applies to a variant scenario
  (:func:`~gnbverify.execution.scenarios.override_source`, id ``<scenario>@<label>``, label
  ``<assumption>:<end>``) whose cases have the nominal cases' seeds and draws (common random
  numbers: same index, same seeds), so a difference comes from the assumption alone; the value
  is also checked against the built model like a drawn one;
* each requirement the assumption can affect gets a variant requirement (id
  ``<requirement>@<label>``) over the variant scenarios (and the nominal ones the assumption
  does not apply to, whose cases are shared);
* an assumption on a requirement's threshold or check parameter needs no new simulation: the
  variant requirement is evaluated on the nominal cases.

Case counts: every scenario's ``quick`` count (:data:`BASE_PROFILE`). A formal verdict at 4-8
cases under a 99.73 % / 90 % criterion cannot be PASS (it needs 852 passing cases), so the
profile compares the *outcome of the sample* instead: ``pass`` when every case meets the
threshold (the worst case meets it), ``fail`` when at least one does not. A verdict
*flips* when an end's outcome differs from the nominal one; for a threshold assumption the
exact value where it flips is the nominal sample's worst metric. The result sits beside the
nominal report (:func:`finish`): :class:`SensitivityResult`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..checks.assumptions import Assumption, End, load_register, register_files, requirement_variant_params, same_value
from ..checks.requirement import Requirement
from ..config.errors import ConfigError, ErrorCollector, suggest
from ..verdicts import INCOMPLETE, NOT_RUN, CaseMetric, Verdict
from .harness import (Plan, RunConfig, RunData, _parse_case, exit_code, load_configuration, prepare,
                      traceability_table, validate_cases)
from .plan import case_count, grid_points, make_case, mc_cases
from .runner import CheckCall
from .scenarios import ScenarioSource, override_source, value_at
from .store import config_hash

BASE_PROFILE = "quick"
"""The case-count profile every variant runs at."""

NOMINAL = "nominal"
"""Variant label of the nominal cases."""

FLIP_RULE = (
    "A requirement's outcome on a sample is 'pass' when every case meets the threshold (the worst case meets "
    "it) and 'fail' when at least one case does not. Its verdict flips under an assumption when the "
    "outcome at an end of the assumption's range (or at an alternative) differs from the nominal outcome. Every "
    "variant runs each scenario's quick case count with the nominal cases' seeds and draws (common random numbers), "
    "so a change comes from the assumption alone. At 4-8 cases a 99.73 %/90 % criterion cannot give PASS, so the "
    "formal verdicts read INCONCLUSIVE or FAIL; the outcome compares what the sample shows instead (under such a "
    "criterion one failing case already makes the formal verdict FAIL at these counts). 'pass' at these counts is "
    "not a verified PASS, and a 'fail' that holds at every end shows a failure that no single assumption, moved "
    "across its plausible range, explains away. 'closest' names the variant nearest to a flip: the passing end "
    "with the smallest margin, or the failing end with the fewest failing cases.")


def variant_label(a: Assumption, e: End) -> str:
    return f"{a.id}:{e.name}"


def variant_id(base: str, label: str) -> str:
    """Id of a variant scenario or requirement."""
    return f"{base}@{label}"


@dataclass(frozen=True)
class Variant:
    """One value of one assumption, and what it re-verifies."""

    label: str
    assumption: Assumption
    end: End
    requirement_ids: tuple[str, ...]
    """The nominal requirements it re-verifies (in nominal order)."""
    scenarios: tuple[str, ...]
    """The nominal scenarios it changes (none for an assumption on a requirement)."""


@dataclass(frozen=True)
class Design:
    """What a sensitivity plan holds beside an ordinary one."""

    assumptions: tuple[Assumption, ...]
    variants: tuple[Variant, ...]
    nominal_ids: tuple[str, ...]
    """The requirements of the nominal run, in order."""
    nominal_scenarios: tuple[str, ...]
    files: tuple[Path, ...]
    """The assumption registers."""
    unused: tuple[tuple[str, str], ...] = ()
    """(assumption id, why it has no variant in this run): it bears on none of the selected requirements."""


def _covers(a: str, b: str) -> bool:
    return a == b or a.startswith(b + ".") or b.startswith(a + ".")


def _nominal_independent(d) -> bool:
    """Whether a dispersion's draws ignore the scenario's value (so an assumption on it would change nothing)."""
    if d.distribution in ("uniform_on_sphere", "uniform_rotation"):
        return True
    if d.distribution == "uniform":
        return d.half_width is None
    return d.mean is not None


def _check_scenario(a: Assumption, source: ScenarioSource) -> None:
    """The register's value is the scenario's, and no sweep varies the field independently of it."""
    path = a.cfg.path
    sweep = source.scenario.sweep
    if sweep is not None:
        for g in sweep.grid:
            if _covers(g, path):
                raise a.error(f"scenario {source.id} ({source.file}) grids '{g}', which sets {path} in every case: "
                              "an assumption on it would change nothing; restrict it with 'scenarios:'", "path")
        for d in (sweep.monte_carlo.dispersions if sweep.monte_carlo is not None else ()):
            if _covers(d.path, path) and _nominal_independent(d):
                raise a.error(f"scenario {source.id} ({source.file}) disperses '{d.path}' independently of its value: "
                              "an assumption on it would change nothing; restrict it with 'scenarios:'", "path")
    try:
        probe = override_source(source, {path: a.nominal.text}, scenario_id=source.id, variant="", overrides={})
    except ConfigError as exc:
        raise a.error(f"the value {a.value_text()} is invalid in scenario {source.id}: "
                      f"{'; '.join(e.message for e in exc.errors)}", "value") from None
    mine, theirs = value_at(probe.scenario, path), value_at(source.scenario, path)
    if not same_value(mine, theirs):
        raise a.error(f"the register's value {a.value_text()} is not scenario {source.id}'s {path} ({theirs!r} in SI, "
                      f"{source.file}): correct one of them, or restrict the assumption with 'scenarios:'", "value")


def _end_field(a: Assumption) -> str:
    return "range" if a.numeric else "alternatives"


def _scenario_variants(a: Assumption, selected: Sequence[Requirement], used: Sequence[str],
                       sources: dict[str, ScenarioSource]):
    """Variants, variant sources and variant requirements of an assumption on a scenario field."""
    for sid in a.cfg.scenarios:
        if sid not in sources:
            raise a.error(f"unknown scenario '{sid}'{suggest(sid, sources)}", "scenarios")
    applies = [s for s in (a.cfg.scenarios or used) if s in used]
    affected = [r for r in selected if (not a.cfg.requirements or r.id in a.cfg.requirements)
                and set(r.cfg.scenarios) & set(applies)]
    if not affected:
        return [], {}, [], "bears on none of the selected requirements"
    applies = [s for s in applies if any(s in r.cfg.scenarios for r in affected)]
    for sid in applies:
        _check_scenario(a, sources[sid])
    variants, new_sources, new_reqs = [], {}, []
    for end in a.ends:
        label = variant_label(a, end)
        for sid in applies:
            vsid = variant_id(sid, label)
            try:
                new_sources[vsid] = override_source(sources[sid], {a.cfg.path: end.text}, scenario_id=vsid,
                                                    variant=label, overrides={a.cfg.path: end.si})
            except ConfigError as exc:
                raise a.error(f"{end.name} {a.value_text(end)} makes scenario {sid} invalid: "
                              f"{'; '.join(e.message for e in exc.errors)}", _end_field(a)) from None
        for r in affected:
            scen = tuple(variant_id(s, label) if s in applies else s for s in r.cfg.scenarios)
            new_reqs.append(replace(r, cfg=r.cfg.model_copy(update={"id": variant_id(r.id, label), "scenarios": scen})))
        variants.append(Variant(label, a, end, tuple(r.id for r in affected), tuple(applies)))
    return variants, new_sources, new_reqs, None


def _requirement_variants(a: Assumption, selected: Sequence[Requirement]):
    """Variants and variant requirements of an assumption on a requirement's threshold or parameter."""
    req = next((r for r in selected if r.id == a.cfg.requirement), None)
    if req is None:
        return [], [], f"{a.cfg.requirement} is not selected"
    variants, new_reqs = [], []
    for end in a.ends:
        label = variant_label(a, end)
        vid = variant_id(req.id, label)
        if a.cfg.path == "threshold":
            v = replace(req, cfg=req.cfg.model_copy(update={"id": vid, "threshold": end.text}), threshold=float(end.si))
        else:
            name = a.cfg.path.split(".", 1)[1]
            params = requirement_variant_params(req, a.cfg.path, end.text)
            v = replace(req, cfg=req.cfg.model_copy(update={"id": vid, "params": {**req.cfg.params, name: end.text}}),
                        params=params)
        new_reqs.append(v)
        variants.append(Variant(label, a, end, (req.id,), ()))
    return variants, new_reqs, None


def prepare_sensitivity(cfg: RunConfig) -> Plan:
    """The sensitivity plan: the quick plan of ``cfg`` (``--only``, ``--seed``, ``--shard`` as
    given) plus a variant per assumption and end; with ``--case`` only that case (of the nominal
    or of a variant scenario). Raises :class:`ConfigError` on a bad register."""
    base = prepare(replace(cfg, profile=BASE_PROFILE, case=None), lifetime=False)
    every, _ = load_configuration(cfg.paths, cfg.scenario_dirs)
    register = load_register(cfg.paths, every)
    files = register_files(cfg.paths)
    if not register:
        raise ConfigError(f"profile 'sensitivity' needs an assumption register (a YAML file holding 'assumptions:') "
                          f"among {', '.join(cfg.paths)}", field="profile")
    selected = [r for r in base.requirements if r.active]
    used = list(base.order)
    sources = dict(base.sources)
    for sid in used:
        sources[sid] = replace(sources[sid], variant=NOMINAL)
    requirements = list(base.requirements)
    order = list(used)
    variants, unused = [], []
    errors = ErrorCollector()
    for a in register:
        try:
            if a.on_requirement:
                vs, reqs, why = _requirement_variants(a, selected)
                srcs = {}
            else:
                vs, srcs, reqs, why = _scenario_variants(a, selected, used, sources)
        except ConfigError as exc:
            errors.add(exc)
            continue
        if why is not None:
            left = base.left_out.get(a.cfg.requirement) if a.on_requirement else None
            unused.append((a.id, why if left is None else f"{a.cfg.requirement}: {left}"))
        variants += vs
        requirements += reqs
        sources.update(srcs)
        order += list(srcs)
    errors.raise_if_any()
    new = [s for s in order if s not in used]
    first = [(s, g * mc_cases(sources[s].scenario, BASE_PROFILE)) for s in new
             for g in range(len(grid_points(sources[s].scenario)))]
    validate_cases(sources, first, BASE_PROFILE, cfg.seed)
    indices = {s: range(case_count(sources[s].scenario, BASE_PROFILE)) for s in order}
    if cfg.case is not None:
        sid, index = _parse_case(cfg.case)
        if sid not in order:
            raise ConfigError(f"--case: scenario '{sid}' is not in the sensitivity run (a scenario or a variant "
                              "'<scenario>@<assumption>:<end>')", field="case")
        make_case(sources[sid], index, BASE_PROFILE, cfg.seed)
        order, indices = [sid], {sid: range(index, index + 1)}
        requirements = [r for r in requirements if r.active and sid in r.cfg.scenarios]
    nominal_ids = tuple(r.id for r in base.requirements)
    calls = {s: [CheckCall(r.id, r.check.name, r.params, series=r.id in nominal_ids)
                 for r in requirements if r.active and s in r.cfg.scenarios] for s in order}
    scenario_files = {sources[s].file for s in order}
    design = Design(tuple(register), tuple(variants), nominal_ids, tuple(used), tuple(files), tuple(unused))
    chash = config_hash({r.file for r in every} | set(files) | scenario_files, cfg.settings())
    return Plan(requirements, sources, order, indices, calls, BASE_PROFILE, cfg.seed, config_hash=chash,
                shard=cfg.shard, left_out=dict(base.left_out), sensitivity=design)


# ------------------------------------------------------------------------------------ the result

@dataclass(frozen=True)
class Row:
    """One requirement on the nominal sample or under one variant."""

    requirement_id: str
    label: str
    """``nominal`` or the variant's label."""
    assumption_id: str | None
    end: str
    value: str
    """The value tried, as written in the register."""
    verdict: str
    """The formal verdict at this case count."""
    outcome: str
    """``pass``, ``fail``, ``error`` (no failure, but a case gave no metric), ``incomplete`` or ``not run``."""
    cases: int
    failed: int
    errors: int
    worst: float | None
    median: float | None
    """Worst and median metric over the cases without error, in the requirement's unit."""
    margin: float | None
    """The worst case's margin to the threshold tried (requirement's unit; negative: it fails)."""
    unit: str
    flips: bool = False
    flip_at: float | None = None
    """For a threshold assumption: the threshold (requirement's unit) at which the outcome changes,
    the nominal sample's worst metric, when it lies inside the range."""

    @property
    def pass_fraction(self) -> float | None:
        valid = self.cases - self.errors
        return None if valid <= 0 else (valid - self.failed) / valid


def _named(r: Row) -> str:
    """A variant row as ``A-ST-DARK:low (5 deg)``: the value unless the end is named by it, and the
    exact value at which a threshold's outcome changes."""
    notes = [] if r.value == r.end else [r.value]
    if r.flip_at is not None:
        notes.append(f"the outcome changes at {r.flip_at:.4g} {r.unit}".rstrip())
    return r.label + (f" ({'; '.join(notes)})" if notes else "")


@dataclass(frozen=True)
class Summary:
    """What the variants say about one requirement."""

    requirement_id: str
    level: str
    nominal: Row
    rows: tuple[Row, ...]
    """Its rows under every variant that bears on it, in register order."""

    @property
    def flips(self) -> tuple[Row, ...]:
        return tuple(r for r in self.rows if r.flips)

    @property
    def undetermined(self) -> tuple[Row, ...]:
        return tuple(r for r in self.rows if r.outcome not in ("pass", "fail"))

    @property
    def assumptions(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(r.assumption_id for r in self.rows))

    def closest(self) -> Row | None:
        """The variant that comes closest to flipping: for a passing requirement the passing end with
        the smallest margin; for a failing one the failing end with the fewest failures (then the
        largest margin)."""
        same = [r for r in self.rows if r.outcome == self.nominal.outcome and r.margin is not None]
        if not same or self.nominal.outcome not in ("pass", "fail"):
            return None
        if self.nominal.outcome == "pass":
            return min(same, key=lambda r: r.margin)
        return min(same, key=lambda r: (r.failed / max(1, r.cases - r.errors), -r.margin))

    def statement(self) -> str:
        """One sentence: does the nominal outcome hold over every plausible value?"""
        n = len(self.assumptions)
        if self.nominal.outcome not in ("pass", "fail"):
            return f"nominal outcome {self.nominal.outcome}: no comparison"
        word = "fails" if self.nominal.outcome == "fail" else "passes"
        other = "passes" if self.nominal.outcome == "fail" else "fails"
        if not self.rows:
            return f"{word} at nominal; no assumption bears on it"
        if not self.flips:
            tail = f"; {len(self.undetermined)} variant(s) undetermined" if self.undetermined else ""
            c = self.closest()
            if c is not None:
                u = f" {c.unit}" if c.unit else ""
                detail = (f"worst {c.worst:.4g}{u}, margin {c.margin:.4g}{u}" if c.outcome == "pass" else
                          f"{c.failed} of {c.cases - c.errors} cases failing, worst {c.worst:.4g}{u}")
                tail += f"; closest: {_named(c)}, {detail}"
            return f"{word} at nominal and at every end of the {n} assumption(s) that bear on it{tail}"
        where = ", ".join(_named(r) for r in self.flips)
        return f"{word} at nominal; {other} at {where}"


@dataclass
class SensitivityResult:
    """The sensitivity profile's findings (the report's ``assumptions`` section, ``sensitivity.csv``)."""

    design: Design
    summaries: list[Summary]
    case_counts: dict[str, int]
    """Cases per nominal scenario (the quick counts)."""
    cases_planned: int
    cases_finished: int
    units: dict[str, str]

    @property
    def rows(self) -> list[Row]:
        return [row for s in self.summaries for row in (s.nominal, *s.rows)]

    def assumption(self, aid: str) -> Assumption:
        return next(a for a in self.design.assumptions if a.id == aid)

    def text(self) -> str:
        """The terminal summary, one line per requirement."""
        return "\n".join(f"sensitivity: {s.requirement_id:<14} {s.statement()}" for s in self.summaries)


def _outcome(v: Verdict, cases: Sequence[CaseMetric]) -> str:
    if v.verdict == NOT_RUN and not cases:
        return "not run"
    if any(c.status == "fail" for c in cases):
        return "fail"
    if v.verdict == INCOMPLETE:
        return "incomplete"
    if any(c.status == "error" for c in cases):
        return "error"
    return "pass" if cases else "not run"


def _row(rid: str, req: Requirement, v: Verdict, cases: Sequence[CaseMetric], label: str, a: Assumption | None,
         end: End | None) -> Row:
    """Requirement ``rid``'s row from the verdict and cases of ``req`` (itself, or its variant)."""
    si = np.array([c.metric for c in cases if c.status != "error"], float)
    worst = median = margin = None
    if si.size:
        w = float(si[req.check.worst(si)])
        worst, median = req.to_unit(w), req.to_unit(float(np.median(si)))
        margin = req.to_unit(req.check.margin(w, req.threshold))
    value = a.value_text(end) if a is not None else ""
    return Row(rid, label, a.id if a is not None else None, end.name if end else NOMINAL, value,
               v.verdict, _outcome(v, cases), len(cases), sum(c.status == "fail" for c in cases),
               sum(c.status == "error" for c in cases), worst, median, margin, req.unit)


def _flip_at(req: Requirement, nominal: Row, a: Assumption) -> float | None:
    """For a threshold assumption: the nominal worst metric, where the outcome changes, if inside the range."""
    if a.cfg.path != "threshold" or nominal.worst is None or not np.isfinite(nominal.worst) or not a.numeric:
        return None
    lo, hi = sorted(float(e.si) for e in (a.nominal, *a.ends))
    x_si = nominal.worst * req.unit_scale
    return nominal.worst if lo <= x_si <= hi else None


def summarise(data: RunData) -> SensitivityResult:
    """Rows and per-requirement summaries from a sensitivity run's verdicts."""
    design: Design = data.plan.sensitivity
    by_id = {r.id: r for r in data.plan.requirements}
    summaries = []
    for rid in design.nominal_ids:
        req = by_id[rid]
        if not req.active:
            continue
        nominal = _row(rid, req, data.verdicts[rid], data.case_metrics[rid], NOMINAL, None, None)
        rows = []
        for var in design.variants:
            if rid not in var.requirement_ids:
                continue
            vid = variant_id(rid, var.label)
            row = _row(rid, by_id[vid], data.verdicts[vid], data.case_metrics[vid], var.label, var.assumption, var.end)
            flips = row.outcome in ("pass", "fail") and nominal.outcome in ("pass", "fail") and row.outcome != nominal.outcome
            rows.append(replace(row, flips=flips, flip_at=_flip_at(req, nominal, var.assumption) if flips else None))
        summaries.append(Summary(rid, req.cfg.level, nominal, tuple(rows)))
    counts = {s: len(data.plan.indices[s]) for s in design.nominal_scenarios}
    finished = data.provenance.get("cases_finished", len(data.outcomes))
    return SensitivityResult(design, summaries, counts, data.provenance.get("cases_planned", finished), finished,
                             {r.id: r.unit for r in data.plan.requirements})


def finish(data: RunData) -> RunData:
    """The sensitivity run as the nominal run's report with the variants' findings beside it
    (``data.sensitivity``). A ``--case`` reproduction keeps its requirements as they are."""
    if data.config.case is not None:
        return data
    design: Design = data.plan.sensitivity
    result = summarise(data)
    nominal_ids = set(design.nominal_ids)
    nominal_sids = set(design.nominal_scenarios)
    plan = replace(data.plan, requirements=[r for r in data.plan.requirements if r.id in nominal_ids])
    outcomes = [o for o in data.outcomes if o.spec.scenario_id in nominal_sids]
    verdicts = {k: v for k, v in data.verdicts.items() if k in nominal_ids}
    planned = sum(1 for _, sid, _ in plan.keys() if sid in nominal_sids)
    provenance = {**data.provenance, "cases_planned": planned, "cases_finished": len(outcomes),
                  "sensitivity": {"base_profile": BASE_PROFILE, "assumptions": len(design.assumptions),
                                  "variants": len(design.variants), "cases_planned": result.cases_planned,
                                  "cases_finished": result.cases_finished,
                                  "registers": [str(f) for f in design.files]}}
    out = replace(data, plan=plan, outcomes=outcomes, verdicts=verdicts,
                  case_metrics={k: v for k, v in data.case_metrics.items() if k in nominal_ids},
                  worst_series={k: v for k, v in data.worst_series.items() if k in nominal_ids},
                  provenance=provenance, sensitivity=result)
    out.table = traceability_table(out)
    out.exit_code = exit_code(list(verdicts.values()), data.config.strict, data.complete)
    return out


__all__ = ["BASE_PROFILE", "Design", "FLIP_RULE", "NOMINAL", "Row", "SensitivityResult", "Summary", "Variant",
           "finish", "prepare_sensitivity", "summarise"]
