"""The verification run: requirements and scenarios in, verdicts and a traceability report out.

:func:`prepare` loads and validates the configuration (and the first case of every grid point)
before anything runs, so a configuration error leaves nothing behind. :func:`execute` then makes
the run folder (the check that ``--out`` is writable), compiles the kernels once, generates the
cases lazily, runs them on a backend (:mod:`.backends`) and appends each finished case to the run
folder (:mod:`.store`) as it finishes. The verdicts and the report are always built from the run
folder's records, so a run, a resumed run and merged shards give the same report.
"""

from __future__ import annotations

import json
import os
import platform
import shlex
import shutil
import subprocess
import sys
import time
import uuid
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd
from tqdm import tqdm

from .. import __version__
from .. import exit_codes
from ..checks.requirement import Requirement, load_requirements
from ..config.errors import ConfigError, ErrorCollector, line_of, suggest
from ..config.sweep import PROFILES, RUN_PROFILES, SENSITIVITY
from ..cpus import default_workers
from ..reports import write_report
from ..reports.files import OutputError
from ..verdicts import (ERROR, FAIL, INCOMPLETE, INCONCLUSIVE, MISSING_EVIDENCE, CaseMetric, Verdict, by_evidence,
                        decide, not_run)
from ..verdicts.stats import containment_level
from .backends import Job, make_backend
from .plan import case_count, case_scenario, case_spec, grid_points, make_case, mc_cases
from .runner import CaseOutcome, CheckCall, warm_up
from .scenarios import ScenarioSource, load_scenarios
from .store import RunFolder, config_hash, outcome_record, record_outcome, worse, dumps


@dataclass(frozen=True)
class RunConfig:
    """What ``gnbverify run`` was asked to do."""

    paths: tuple[str, ...] = ("requirements",)
    scenario_dirs: tuple[str, ...] = ("scenarios",)
    out: str = "reports"
    profile: str = "quick"
    only: tuple[str, ...] = ()
    case: str | None = None
    seed: int | None = None
    workers: int = 1
    strict: bool = False
    quiet: bool = False
    command: tuple[str, ...] = ()
    shard: tuple[int, int] | None = None
    """(K, N): run only the cases whose plan position p has p % N == K - 1."""
    resume: str | None = None
    """A run folder to finish instead of starting a new run."""
    cluster: str | None = None
    scheduler: str | None = None
    case_timeout: float | None = None
    max_tries: int = 2
    keep_timeseries: str | None = None
    """``failing``, ``worst`` or ``all``: the cases kept whole in ``timeseries/`` (:data:`.store.KEEP_MODES`)."""

    def reproduce_command(self, case_id: str) -> str:
        """The command that re-runs one case of this run with identical numbers."""
        args = ["gnbverify", "run", *self.paths]
        for d in self.scenario_dirs:
            args += ["--scenarios", d]
        args += ["--profile", self.profile, "--case", case_id]
        if self.seed is not None:
            args += ["--seed", str(self.seed)]
        return shlex.join(args)

    def settings(self) -> dict:
        """What, besides the files, decides the cases and their numbers (the configuration hash's part)."""
        return {"profile": self.profile, "seed": self.seed, "only": sorted(self.only), "case": self.case}

    def recorded(self) -> dict:
        """The options a run folder keeps, enough to reload the run's configuration (merge, resume)."""
        return {"paths": list(self.paths), "scenario_dirs": list(self.scenario_dirs), **self.settings(),
                "only": list(self.only), "strict": self.strict, "shard": list(self.shard) if self.shard else None,
                "keep_timeseries": self.keep_timeseries}


@dataclass
class Plan:
    """The validated configuration and the cases to run (generated lazily, in a fixed order)."""

    requirements: list[Requirement]
    sources: dict[str, ScenarioSource]
    order: list[str]
    """Scenario ids in run order; a case's plan position is its scenario's offset plus its index."""
    indices: dict[str, range]
    """Case indices of each scenario in this run (every case, or the one of ``--case``)."""
    calls: dict[str, list[CheckCall]]
    profile: str
    seed: int | None
    config_hash: str = ""
    shard: tuple[int, int] | None = None
    left_out: dict[str, str] = field(default_factory=dict)
    """Requirements ``--case`` leaves out (the case's scenario is not theirs), with the reason."""
    sensitivity: object | None = None
    """The sensitivity profile's design (:class:`.sensitivity.Design`): the variants in this plan."""
    lifetime: tuple = ()
    """The epochs of each ``lifetime`` requirement (:class:`.lifetime.LifeDesign`)."""

    def keys(self) -> Iterator[tuple[int, str, int]]:
        """(plan position, scenario id, case index) of every case of this run (this shard's only)."""
        pos = 0
        for sid in self.order:
            for idx in self.indices[sid]:
                if self.shard is None or pos % self.shard[1] == self.shard[0] - 1:
                    yield pos, sid, idx
                pos += 1

    @property
    def total(self) -> int:
        """Cases in this run (this shard's)."""
        return sum(1 for _ in self.keys())

    def planned(self, req: Requirement) -> int:
        """Cases of this run that bear on ``req`` (for a ``lifetime`` requirement: its epochs' cases)."""
        if not req.active:
            return 0
        design = next((d for d in self.lifetime if d.requirement_id == req.id), None)
        sids = req.cfg.scenarios if design is None else design.variant_scenarios
        return sum(1 for _, sid, _ in self.keys() if sid in sids)

    def job(self, pos: int, sid: str, idx: int) -> Job | CaseOutcome:
        """The job of a case, or its ERROR outcome when the case's values make its scenario invalid."""
        source = self.sources[sid]
        spec = case_spec(source, idx, self.profile, self.seed)
        try:
            scenario = case_scenario(source, spec)
        except ConfigError as exc:  # only a draw can do this: the first case of each grid point was checked
            return CaseOutcome(spec, error=f"the case's drawn values make an invalid scenario: {exc}")
        return Job(pos, spec, scenario, self.calls[sid])

    def expand_all(self) -> int:
        """Generate and validate every case (``gnbverify validate``); returns the count."""
        return validate_cases(self.sources, ((sid, idx) for _, sid, idx in self.keys()), self.profile, self.seed)


@dataclass
class RunData:
    """Everything a run produced (what the report shows)."""

    run_id: str
    config: RunConfig
    plan: Plan
    outcomes: list[CaseOutcome]
    verdicts: dict[str, Verdict]
    case_metrics: dict[str, list[CaseMetric]]
    worst_series: dict[str, tuple[np.ndarray, np.ndarray, str, dict]]
    provenance: dict
    folder: Path
    complete: bool = True
    table: pd.DataFrame = field(default_factory=pd.DataFrame)
    exit_code: int = 0
    timeseries: dict[str, str] = field(default_factory=dict)
    """Case id -> kept time series file, relative to the run folder (``--keep-timeseries``)."""
    sensitivity: object | None = None
    """The sensitivity profile's result (:class:`.sensitivity.SensitivityResult`), else None."""
    lifetime: dict = field(default_factory=dict)
    """Each ``lifetime`` requirement's epochs and verdict (:class:`.lifetime.LifeResult`) by id."""


def load_configuration(paths: Sequence[str], scenario_dirs: Sequence[str]) -> tuple[list[Requirement], dict[str, ScenarioSource]]:
    """Load the scenarios, then the requirements validated against them.

    Every error of every file is raised at once (one :class:`ConfigError`); when scenario files
    have errors the requirements are still checked, except for their references to scenarios
    (which would only repeat the scenario errors).
    """
    errors = ErrorCollector()
    sources: dict[str, ScenarioSource] = {}
    try:
        sources = load_scenarios(scenario_dirs)
    except ConfigError as exc:
        errors.add(exc)
    try:
        requirements = load_requirements(paths, None if errors else {k: s.scenario for k, s in sources.items()})
    except ConfigError as exc:
        errors.add(exc)
    errors.raise_if_any()
    return requirements, sources


MAX_CASE_ERRORS = 10
"""Failing cases reported per scenario before the expansion of its sweep stops."""


def validate_cases(sources: dict[str, ScenarioSource], cases: Iterable[tuple[str, int]], profile: str,
                   seed: int | None) -> int:
    """Generate and validate the cases ``(scenario id, index)``; raises every case error at once (at
    most :data:`MAX_CASE_ERRORS` failing cases per scenario). Returns how many were checked."""
    errors = ErrorCollector()
    failed: dict[str, int] = {}
    n = 0
    for s, i in cases:
        if failed.get(s, 0) > MAX_CASE_ERRORS:
            continue
        n += 1
        try:
            make_case(sources[s], i, profile, seed)
        except ConfigError as exc:
            failed[s] = failed.get(s, 0) + 1
            if failed[s] <= MAX_CASE_ERRORS:
                errors.add(exc)
            else:
                src = sources[s]
                errors.add(ConfigError(f"stopped after {MAX_CASE_ERRORS} failing cases (profile '{profile}')",
                                       file=src.file, line=line_of(src.node, src.loc + ("sweep",)), item_id=s,
                                       field="sweep"))
    errors.raise_if_any()
    return n


def _select(requirements: list[Requirement], only: Sequence[str]) -> list[Requirement]:
    ids = [r.id for r in requirements]
    for rid in only:
        if rid not in ids:
            raise ConfigError(f"--only: no requirement '{rid}'{suggest(rid, ids)}", field="only")
    return [r for r in requirements if not only or r.id in only]


def _parse_case(text: str) -> tuple[str, int]:
    sid, sep, idx = text.rpartition("/")
    if not sep or not sid or not idx.isdigit():
        raise ConfigError(f"--case takes SCENARIO/INDEX (e.g. pointing_mc/3), got '{text}'", field="case")
    return sid, int(idx)


def parse_shard(text: str) -> tuple[int, int]:
    """``K/N`` (1 <= K <= N) of ``--shard``."""
    k, sep, n = text.partition("/")
    if not sep or not k.isdigit() or not n.isdigit() or not 1 <= int(k) <= int(n):
        raise ConfigError(f"--shard takes K/N with 1 <= K <= N (e.g. 2/4), got '{text}'", field="shard")
    return int(k), int(n)


LIFETIME_LEFT_OUT = "the sensitivity profile does not re-run the life's epochs (run it with --profile quick or full)"
"""Why the sensitivity profile leaves a ``lifetime`` requirement out."""


def prepare(cfg: RunConfig, *, lifetime: bool = True, left_out_reason: str = LIFETIME_LEFT_OUT) -> Plan:
    """Load and validate everything, and the first case of every grid point (raises :class:`ConfigError`).

    The other cases are generated as they are submitted; a draw that makes its scenario invalid
    becomes that case's ERROR (``gnbverify validate`` generates and checks every case). A
    ``lifetime`` requirement adds its epochs' variant scenarios and requirements
    (:func:`.lifetime.expand`, which propagates the orbit); ``lifetime=False`` only checks its
    configuration (:func:`.lifetime.check`) and leaves it out, for ``left_out_reason``.
    """
    if cfg.profile == SENSITIVITY:
        from .sensitivity import prepare_sensitivity

        return prepare_sensitivity(cfg)
    if cfg.profile not in PROFILES:
        raise ConfigError(f"unknown profile '{cfg.profile}'{suggest(cfg.profile, RUN_PROFILES)}", field="profile")
    requirements, sources = load_configuration(cfg.paths, cfg.scenario_dirs)
    selected = _select(requirements, cfg.only)
    lives = [r for r in selected if r.active and r.check.aggregate]
    left_out: dict[str, str] = {}
    if not lifetime:
        from .lifetime import check

        errors = ErrorCollector()
        for r in lives:
            try:
                check(r, {q.id: q for q in requirements}, sources)
            except ConfigError as exc:
                errors.add(exc)
        errors.raise_if_any()
        left_out = dict.fromkeys((r.id for r in lives), left_out_reason)
        selected, lives = [r for r in selected if r not in lives], []
    active = [r for r in selected if r.active and not r.check.aggregate]
    order = list(dict.fromkeys(s for r in active for s in r.cfg.scenarios))
    designs, variants = [], []
    if lives:
        from .lifetime import expand

        by_id = {r.id: r for r in requirements}
        errors = ErrorCollector()
        for r in lives:
            try:
                design, new_sources, new_reqs = expand(r, by_id, sources, cfg.profile)
            except ConfigError as exc:
                errors.add(exc)
                continue
            designs.append(design)
            sources = {**sources, **new_sources}
            order += [s for s in new_sources if s not in order]
            variants += new_reqs
        errors.raise_if_any()
    series = {r.id for r in active}
    selected = selected + variants
    if cfg.case is not None:
        sid, index = _parse_case(cfg.case)
        if sid not in order:
            raise ConfigError(f"--case: scenario '{sid}' is not used by the selected requirements"
                              f"{suggest(sid, order)}", field="case")
        make_case(sources[sid], index, cfg.profile, cfg.seed)
        order, indices = [sid], {sid: range(index, index + 1)}
        others = {r.id for r in variants if sid not in r.cfg.scenarios}  # the other epochs' variants: not named
        left_out = {r.id: "it is judged over all its epochs; one case gives no verdict" if r.check.aggregate else
                    f"it does not use scenario '{sid}'" for r in selected
                    if r.active and r.id not in others and (r.check.aggregate or sid not in r.cfg.scenarios)}
        selected = [r for r in selected if r.active and not r.check.aggregate and sid in r.cfg.scenarios]
        designs = []
    else:
        indices = {s: range(case_count(sources[s].scenario, cfg.profile)) for s in order}
        first = [(s, g * mc_cases(sources[s].scenario, cfg.profile)) for s in order
                 for g in range(len(grid_points(sources[s].scenario)))]
        validate_cases(sources, first, cfg.profile, cfg.seed)
    calls = {s: [CheckCall(r.id, r.check.name, r.params, series=r.id in series or cfg.case is not None)
                 for r in selected if r.active and not r.check.aggregate and s in r.cfg.scenarios] for s in order}
    files = {r.file for r in requirements} | {sources[s].file for s in order}
    return Plan(selected, sources, order, indices, calls, cfg.profile, cfg.seed,
                config_hash(files, cfg.settings()), cfg.shard, left_out, lifetime=tuple(designs))
def _case_status(outcome: CaseOutcome, req: Requirement) -> tuple[float, str, str]:
    if outcome.error is not None:
        return float("nan"), "error", outcome.error
    if req.id in outcome.errors:
        return float("nan"), "error", outcome.errors[req.id]
    metric = outcome.metrics[req.id]
    return metric, ("pass" if req.check.passes(metric, req.threshold) else "fail"), ""


def judge(req: Requirement, outcomes: Sequence[CaseOutcome],
          planned: int | None = None) -> tuple[Verdict, list[CaseMetric]]:
    """The verdict on one requirement from the outcomes of its scenarios' cases.

    With ``planned`` (the cases that bear on it) larger than the outcomes given, the run is
    incomplete: the verdict is INCOMPLETE, with the verdict over the finished cases beside it.
    """
    if req.by_evidence:
        return by_evidence(req.id, req.cfg.level, *req.evidence_status()), []
    if not req.active:
        return not_run(req.id, req.cfg.level, "reserved: verified outside this run (see its rationale)"), []
    cases = []
    for o in outcomes:
        if o.spec.scenario_id in req.cfg.scenarios:
            metric, status, msg = _case_status(o, req)
            cases.append(CaseMetric(o.spec.scenario_id, o.spec.index, o.spec.seed, o.spec.group, metric, status, msg))
    if not cases and planned:
        return replace(not_run(req.id, req.cfg.level, f"no case finished (0 of {planned} planned)"),
                       verdict=INCOMPLETE), []
    if not cases:  # a shard that holds none of its cases
        return not_run(req.id, req.cfg.level, "no case of this shard bears on it"), []
    valid = [k for k, c in enumerate(cases) if c.status != "error"]
    worst = None
    margin = None
    if valid:
        worst = valid[req.check.worst(np.array([cases[k].metric for k in valid]))]
        margin = req.check.margin(cases[worst].metric, req.threshold)
    crit = req.cfg.criterion
    v = decide(req.id, req.cfg.level, cases, worst_index=worst, margin=margin,
               probability=None if crit is None else crit.probability,
               confidence=None if crit is None else crit.confidence)
    if planned is not None and len(cases) < planned:
        so_far = v.valid_verdict if v.verdict == ERROR else v.verdict
        v = replace(v, verdict=INCOMPLETE, valid_verdict=so_far,
                    message=f"INCOMPLETE: {len(cases)} of {planned} cases finished; {v.message}")
    return v, cases


def _git_commit() -> str | None:
    root = Path(__file__).resolve().parents[2]
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10)
        if head.returncode != 0:
            return None
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10)
        return head.stdout.strip() + (" (with uncommitted changes)" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return None


def _fmt(x: float | None, digits: int = 4) -> float | None:
    return None if x is None or not np.isfinite(x) else float(f"{x:.{digits}g}")


def companion_text(req: Requirement, outcomes: Sequence[CaseOutcome]) -> str:
    """The worst companion value of each label over the cases (e.g. ``TRACK only: 0.61 deg``),
    worst in the direction of the check; shown beside the verdict, never judged."""
    values: dict[str, list[float]] = {}
    for o in outcomes:
        if o.spec.scenario_id in req.cfg.scenarios:
            for label, x in o.companions.get(req.id, {}).items():
                values.setdefault(label, []).append(x)
    parts = []
    for label, xs in values.items():
        x = np.array(xs, dtype=float)
        finite = x[np.isfinite(x)]
        text = "no sample in any case" if finite.size == 0 else \
            f"{_fmt(req.to_unit(float(finite[req.check.worst(finite)])))} {req.unit}".rstrip()
        if 0 < finite.size < x.size:  # a case without a sample has no value (inf), not a worst one
            text += f" ({x.size - finite.size} of {x.size} cases without a sample)"
        parts.append(f"{label}: {text}")
    return "; ".join(parts)


def traceability_table(data: RunData) -> pd.DataFrame:
    """One row per requirement: the requirement, its verdict, statistic, margin and evidence."""
    rows = []
    for req in data.plan.requirements:
        v = data.verdicts[req.id]
        c = req.cfg
        worst = None if v.worst_value is None else req.to_unit(v.worst_value)
        rows.append({
            "id": req.id, "level": c.level, "verdict": v.verdict, "verdict_valid_cases": v.valid_verdict or "",
            "text": c.text, "source": c.source, "method": c.method, "check": c.check or "",
            "params": json.dumps(c.params, default=str) if c.params else "",
            "compare": req.check.compare if req.check else "", "threshold": "" if c.threshold is None else str(c.threshold),
            "unit": req.unit, "unit_si": req.unit_scale, "worst": worst,
            "margin": None if v.margin is None else req.to_unit(v.margin),
            "also": companion_text(req, data.outcomes) if req.check else "",
            "cases_planned": data.plan.planned(req), "cases_run": v.cases_run, "cases_failed": v.cases_failed,
            "cases_error": v.cases_error,
            "worst_case": v.worst_case or "", "worst_seed": "" if v.worst_seed is None else str(v.worst_seed),
            "probability": v.probability, "confidence": v.confidence,
            "cp_lower_bound": _fmt(v.success_lower_bound, 6), "quantile_confidence": _fmt(v.quantile_confidence, 4),
            "more_cases_needed": v.more_cases_needed, "scenarios": " ".join(c.scenarios),
            "reproduce_worst": data.config.reproduce_command(v.worst_case) if v.worst_case else "",
            "message": v.message,
            "parent": " ".join(req.parents), **metric_levels(req, data.case_metrics.get(req.id, [])),
        })
    return pd.DataFrame(rows)


LEVELS = {"median": None, "p90": 0.90, "p99_73": 0.9973}
"""The metric levels the table gives beside the worst case (columns of the traceability table)."""


def metric_levels(req: Requirement, cases: Sequence[CaseMetric]) -> dict[str, float | None]:
    """Median, p90 and p99.73 of a requirement's metric over its cases without error, in the
    threshold's unit; p90 and p99.73 are containment levels on the failing side
    (:func:`~gnbverify.verdicts.stats.containment_level`: for an upper bound the value 90 % of
    the cases stay at or below, for a lower bound the value 90 % stay at or above)."""
    values = np.array([c.metric for c in cases if c.status != "error"], float)
    if not req.active or values.size == 0:
        return dict.fromkeys(LEVELS)
    upper = req.check.compare in ("<", "<=")
    out = {}
    for name, p in LEVELS.items():
        x = float(np.median(values)) if p is None else containment_level(values, p, upper)
        out[name] = None if np.isnan(x) else _fmt(req.to_unit(x), 6) if np.isfinite(x) else float(x)
    return out


def exit_code(verdicts: Sequence[Verdict], strict: bool, complete: bool = True) -> int:
    """0 when every ``shall`` passes, 1 when one fails (or, with ``strict``, is inconclusive or
    misses its evidence) or any case crashed, 130 when the run did not finish (see
    :mod:`gnbverify.exit_codes`)."""
    if not complete:
        return exit_codes.INTERRUPTED
    bad = {FAIL, ERROR} | ({INCONCLUSIVE, MISSING_EVIDENCE} if strict else set())
    if any(v.verdict == ERROR for v in verdicts):
        return exit_codes.FAILED
    return exit_codes.FAILED if any(v.binding and v.verdict in bad for v in verdicts) else exit_codes.OK


def _new_run_id() -> str:
    return time.strftime("%Y%m%dT%H%M%SZ", time.gmtime()) + "-" + uuid.uuid4().hex[:6]


def _session(cfg: RunConfig, backend: str, started: float) -> dict:
    return {"started_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(started)),
            "command": shlex.join(cfg.command) if cfg.command else "", "backend": backend, "workers": cfg.workers,
            "cwd": os.getcwd(), "python": sys.version.split()[0], "platform": platform.platform(),
            "git_commit": _git_commit(), "wall_time_s": None, "cases_run": 0}


def open_run(cfg: RunConfig, plan: Plan) -> tuple[RunFolder, dict]:
    """The run folder: a new one under ``cfg.out`` (checked writable), or ``cfg.resume``'s after
    checking it was made by the same configuration (raises :class:`ConfigError` otherwise)."""
    if cfg.resume is None:
        run_id = _new_run_id()
        manifest = {"run_id": run_id, "config_hash": plan.config_hash, "gnbverify_version": __version__,
                    "config": cfg.recorded(), "cases_planned": plan.total, "sessions": []}
        return RunFolder.create(Path(cfg.out) / run_id, manifest), manifest
    folder = RunFolder(Path(cfg.resume).resolve())  # a "latest" link names the folder it points at
    if not folder.path.is_dir():
        raise ConfigError(f"--resume: no run folder {folder.path}", field="resume")
    manifest = folder.manifest()
    theirs = manifest.get("config", {})
    if manifest.get("gnbverify_version") != __version__:
        raise ConfigError(f"--resume: {folder.path} was run by gnbverify {manifest.get('gnbverify_version')}, this "
                          f"is {__version__}: its cases would not match; start a new run", field="resume")
    if manifest.get("config_hash") != plan.config_hash:
        raise ConfigError(f"--resume: {folder.path} was run with another configuration (files or --profile/--seed/"
                          f"--only/--case differ; it was: {shlex.join(theirs.get('paths', []))} --profile "
                          f"{theirs.get('profile')}); give the same ones, or start a new run", field="resume")
    if theirs.get("shard") != (list(cfg.shard) if cfg.shard else None):
        raise ConfigError(f"--resume: {folder.path} is shard {theirs.get('shard')}, not {cfg.shard}", field="shard")
    return folder, manifest


def execute(cfg: RunConfig, plan: Plan | None = None) -> RunData:
    """Run the plan's unfinished cases, streaming each to the run folder, then judge every requirement.

    Ctrl-C stops the run: the finished cases stay in the run folder and the returned data is
    marked incomplete (``complete=False``, exit code 130). A write that fails (a full disk) stops
    the run with :class:`OutputError`; every case finished before it is kept, no file is corrupt.
    """
    plan = prepare(cfg) if plan is None else plan
    folder, manifest = open_run(cfg, plan)
    if cfg.keep_timeseries is None and manifest["config"].get("keep_timeseries"):  # a resumed run keeps as it did
        cfg = replace(cfg, keep_timeseries=manifest["config"]["keep_timeseries"])
    started = time.time()
    backend = make_backend(workers=cfg.workers, cluster=cfg.cluster, scheduler=cfg.scheduler,
                           case_timeout=cfg.case_timeout, max_tries=cfg.max_tries)
    session = _session(cfg, backend.description, started)
    manifest["sessions"].append(session)
    folder.write_manifest(manifest)
    done = folder.finished()
    n_pending = sum(1 for _, sid, idx in plan.keys() if f"{sid}/{idx}" not in done)
    pending = (k for k in plan.keys() if f"{k[1]}/{k[2]}" not in done)
    complete = True
    if n_pending:
        if cfg.scheduler is None:
            warm_up()
        complete = _stream(cfg, plan, folder, backend, pending, len(done), n_pending)
    session["wall_time_s"] = round(time.time() - started, 3)
    session["cases_run"] = len(folder.finished()) - len(done)
    folder.write_manifest(manifest)
    return build(cfg, plan, folder, manifest, complete=complete)


def _stream(cfg: RunConfig, plan: Plan, folder: RunFolder, backend, pending: Iterator[tuple[int, str, int]],
            done: int, n_pending: int) -> bool:
    """Run the pending cases, appending each as it finishes; False when interrupted (Ctrl-C)."""
    by_id = {r.id: r for r in plan.requirements}
    worst = {rid: rec["key"] for rid, rec in folder.series().items()}

    def jobs() -> Iterator[Job]:
        for key in pending:
            job = plan.job(*key)
            if isinstance(job, Job):
                job.keep = cfg.keep_timeseries is not None
                yield job
            else:  # an invalid case never reaches a worker
                finish(key[0], job)

    def finish(pos: int, outcome: CaseOutcome) -> None:
        # the series first: a run stopped between the two writes re-runs the case, which then
        # finds its own series already in place
        became_worst = False
        for rid, s in outcome.series.items():
            if rid in outcome.errors or rid not in outcome.metrics:
                continue
            req = by_id[rid]
            key = (-req.check.margin(outcome.metrics[rid], req.threshold), -pos)
            if worse(key, worst.get(rid)):
                worst[rid] = key
                became_worst = True
                folder.write_series(rid, key, outcome.spec.case_id, s)
        if outcome.result is not None:
            if _keeps(cfg.keep_timeseries, outcome, by_id, became_worst):
                folder.keep_case(outcome.spec, outcome.result, plan.profile, plan.sources[outcome.spec.scenario_id].file)
            outcome.result = None
        log.append(dumps(outcome_record(outcome, plan.config_hash, __version__)))
        bar.update()

    bar = tqdm(total=done + n_pending, initial=done, unit="case", file=sys.stderr, disable=cfg.quiet,
               delay=2.0, dynamic_ncols=True, desc="gnbverify")
    try:
        with folder.appender() as log:
            results = backend.run(jobs())
            try:
                for job, outcome in results:
                    finish(job.ordinal, outcome)
            except KeyboardInterrupt:
                return False
            except OutputError as exc:
                raise OutputError(f"{exc}; the run stopped and every case finished before is kept in "
                                  f"{folder.cases_file}: free space, then finish it with "
                                  f"`gnbverify run ... --resume {folder.path}`") from exc
            finally:
                results.close()
    finally:
        bar.close()
    return True


def _keeps(mode: str | None, outcome: CaseOutcome, by_id: dict[str, Requirement], became_worst: bool) -> bool:
    """Whether ``--keep-timeseries mode`` keeps this case's log: ``all``; ``worst``, when it is the
    worst case so far of a requirement; ``failing``, when it fails a requirement or gives no metric."""
    if mode == "all":
        return True
    if mode == "worst":
        return became_worst
    return mode == "failing" and (bool(outcome.errors) or any(
        not by_id[rid].check.passes(m, by_id[rid].threshold) for rid, m in outcome.metrics.items()))


def _kept_timeseries(cfg: RunConfig, folder: RunFolder, outcomes: Sequence[CaseOutcome],
                     verdicts: dict[str, Verdict]) -> dict[str, str]:
    """Case id -> kept time series (relative to the run folder); with ``worst``, the series of cases
    that are no longer any requirement's worst are removed first."""
    if cfg.keep_timeseries == "worst":
        folder.prune_timeseries({v.worst_case for v in verdicts.values() if v.worst_case})
    out = {}
    for o in outcomes:
        f = folder.timeseries_file(o.spec.case_id)
        if f is not None:
            out[o.spec.case_id] = f.relative_to(folder.path).as_posix()
    return out


def build(cfg: RunConfig, plan: Plan, folder: RunFolder, manifest: dict, *, complete: bool = True) -> RunData:
    """Verdicts, table and provenance from the run folder's records (a run, a resume and a merge alike)."""
    offsets, pos = {}, 0
    for sid in plan.order:
        offsets[sid] = pos - plan.indices[sid].start
        pos += len(plan.indices[sid])
    wanted = {f"{sid}/{idx}" for _, sid, idx in plan.keys()}
    outcomes = [record_outcome(r) for r in folder.records() if r["case"] in wanted]
    outcomes.sort(key=lambda o: offsets[o.spec.scenario_id] + o.spec.index)
    complete = complete and len(outcomes) == len(wanted)
    verdicts, case_metrics = {}, {}
    for req in plan.requirements:
        if req.active and req.check.aggregate:  # judged from the others' verdicts (lifetime.finish)
            verdicts[req.id], case_metrics[req.id] = not_run(req.id, req.cfg.level, "judged after its epochs"), []
            continue
        verdicts[req.id], case_metrics[req.id] = judge(req, outcomes, None if complete else plan.planned(req))
    worst_series = {}
    for rid, rec in folder.series().items():
        v = verdicts.get(rid)
        if v is not None and v.worst_case == rec["case"]:  # the plot shows the case the table names
            worst_series[rid] = (np.asarray(rec["t"], float), np.asarray(rec["y"], float), rec["label"], rec["shade"])
    sessions = manifest["sessions"]
    first = sessions[0] if sessions else {}
    provenance = {
        "gnbverify_version": manifest["gnbverify_version"], "git_commit": first.get("git_commit"),
        "python": first.get("python"), "platform": first.get("platform"), "command": first.get("command", ""),
        "cwd": first.get("cwd"), "profile": cfg.profile, "workers": first.get("workers"),
        "backend": first.get("backend"), "run_id": manifest["run_id"], "config_hash": manifest["config_hash"],
        "started_utc": first.get("started_utc"),
        "wall_time_s": round(sum(s.get("wall_time_s") or 0.0 for s in sessions), 3),
        "sessions": len(sessions), "shard": "/".join(map(str, cfg.shard)) if cfg.shard else None,
        "merged_from": manifest.get("merged_from"),
        "scenario_seeds": {o.spec.scenario_id: o.spec.scenario_seed for o in outcomes},
        "single_case": cfg.case, "status": "COMPLETE" if complete else "INCOMPLETE",
        "cases_planned": len(wanted), "cases_finished": len(outcomes),
        "left_out_by_case": dict(plan.left_out) or None, "keep_timeseries": cfg.keep_timeseries,
    }
    data = RunData(manifest["run_id"], cfg, plan, outcomes, verdicts, case_metrics, worst_series, provenance,
                   folder.path, complete, timeseries=_kept_timeseries(cfg, folder, outcomes, verdicts))
    data.table = traceability_table(data)
    data.exit_code = exit_code(list(verdicts.values()), cfg.strict, complete)
    if plan.sensitivity is not None:  # the nominal run's report, the variants summarised beside it
        from .sensitivity import finish

        data = finish(data)
    if plan.lifetime:  # each lifetime requirement judged over its epochs, the epochs' variants beside it
        from . import lifetime

        data = lifetime.finish(data)
    return data


def merge(run_dirs: Sequence[str | Path], *, out: str | Path = "reports", strict: bool = False,
          command: Sequence[str] = ()) -> RunData:
    """Combine the run folders of shards 1..N of one run into a new run folder under ``out``.

    The shards must share the configuration hash and gnbverify version, the configuration files
    must still hash the same, and every case must be present: the result is the run an
    unsharded ``gnbverify run`` gives (raises :class:`ConfigError` otherwise).
    """
    folders = [RunFolder(d) for d in run_dirs]
    manifests = [f.manifest() for f in folders]
    hashes = {m["config_hash"] for m in manifests}
    if len(hashes) != 1 or len({m["gnbverify_version"] for m in manifests}) != 1:
        raise ConfigError("merge: the run folders are not shards of one run (their configuration hashes or "
                          "gnbverify versions differ)", field="RUN_DIR")
    shards = [tuple(m["config"]["shard"]) if m["config"].get("shard") else None for m in manifests]
    if None in shards or len({n for _, n in shards}) != 1 or sorted(k for k, _ in shards) != list(
            range(1, shards[0][1] + 1)):
        raise ConfigError(f"merge: need shards 1..N of one run, each once; got "
                          f"{', '.join('unsharded' if s is None else f'{s[0]}/{s[1]}' for s in shards)}",
                          field="RUN_DIR")
    rec = manifests[0]["config"]
    cfg = RunConfig(tuple(rec["paths"]), tuple(rec["scenario_dirs"]), str(out), rec["profile"], tuple(rec["only"]),
                    rec["case"], rec["seed"], strict=strict, quiet=True, command=tuple(command),
                    keep_timeseries=rec.get("keep_timeseries"))
    plan = prepare(cfg)
    if plan.config_hash != manifests[0]["config_hash"]:
        raise ConfigError("merge: the configuration files changed since the shards ran (their hash differs): "
                          "merge from the same checkout the shards ran from", field="RUN_DIR")
    for folder, m in zip(folders, manifests):
        missing = m["cases_planned"] - len(folder.finished())
        if missing:
            raise ConfigError(f"merge: shard {m['config']['shard'][0]}/{m['config']['shard'][1]} ({folder.path}) "
                              f"has {missing} unfinished case(s): finish it with --resume first", field="RUN_DIR")
    run_id = _new_run_id()
    manifest = {"run_id": run_id, "config_hash": plan.config_hash, "gnbverify_version": __version__,
                "config": cfg.recorded(), "cases_planned": plan.total, "merged_from": [str(f.path) for f in folders],
                "sessions": [s for m in manifests for s in m["sessions"]]}
    merged = RunFolder.create(Path(out) / run_id, manifest)
    with merged.appender() as log:
        for folder in folders:
            for r in folder.records():
                log.append(dumps(r))
    best: dict[str, dict] = {}
    for folder in folders:
        for rid, s in folder.series().items():
            if worse(s["key"], best.get(rid, {}).get("key")):
                best[rid] = s
    for rid, s in best.items():
        merged.write_series(rid, s["key"], s["case"], (s["t"], s["y"], s["label"], s["shade"]))
    for folder in folders:
        for f in folder.kept_cases():
            try:
                shutil.copytree(f, merged.path / f.parent.name / f.name)
            except OSError as exc:
                raise OutputError(f"merge: could not copy {f} into {merged.path}: {exc.strerror or exc}") from exc
    return build(cfg, plan, merged, manifest)


def run(paths: Sequence[str | Path] = ("requirements",), *, scenarios: Sequence[str | Path] | str = ("scenarios",),
        out: str | Path = "reports", profile: str = "quick", only: Sequence[str] = (), case: str | None = None,
        seed: int | None = None, workers: int | None = None, strict: bool = False, quiet: bool = True,
        **options) -> pd.DataFrame:
    """Verify the requirements in ``paths`` and write ``out/<run-id>/``; returns the traceability table.

    The same as ``gnbverify run`` (see the README); ``options`` are the other :class:`RunConfig`
    fields (``shard=(K, N)``, ``resume``, ``cluster``, ``scheduler``, ``case_timeout``, ``max_tries``).
    Raises :class:`ConfigError` on bad input; on Ctrl-C writes the INCOMPLETE report, then
    raises ``KeyboardInterrupt``.
    """
    dirs = (scenarios,) if isinstance(scenarios, (str, Path)) else tuple(scenarios)
    cfg = RunConfig(tuple(map(str, paths)), tuple(map(str, dirs)), str(out), profile, tuple(only), case, seed,
                    workers if workers is not None else default_workers(), strict, quiet,
                    ("gnbverify.run", *map(str, paths)), **options)
    data = execute(cfg)
    write_report(data)
    if not data.complete:
        raise KeyboardInterrupt
    return data.table
