"""Requirement configuration: the YAML schema of the mission requirements and its loader.

A requirement file holds ``requirements:``, a list of entries::

    - id: ADCS-PNT-001
      text: The ADCS shall provide a pointing accuracy less than 1 deg on each target.
      level: shall                     # shall: binding; should: a goal, reported, never fails the run
      source: seed paper, "Mission Requirements", item 3
      method: analysis                 # test / analysis / inspection / demonstration
      check: pointing_error            # a registered check kind (gnbverify.checks)
      params: {statistic: max}         # that kind's parameters
      threshold: 1 deg                 # a quantity whose unit fits the check's metric
      scenarios: [pointing_mc]
      criterion: {probability: 0.9973, confidence: 0.90}   # optional Monte Carlo success criterion
      parent: ADCS-OBS-001             # optional: the requirement(s) this one is derived from

``probability`` is the fraction of cases the metric must be contained in (ECSS's "probability
of containment"); ``confidence`` is the statistical confidence with which a finite sample must
show it. A ``status: reserved`` entry keeps its id for another analysis and is not run.

A requirement verified outside the simulation (``method: inspection``, ``demonstration`` or
``test``) carries ``evidence:`` instead of a check: a ``file`` (relative to the requirement
file's folder) or a ``url``, who (``by``) and when (``date``). It is reported VERIFIED BY
EVIDENCE, or MISSING EVIDENCE when the evidence is not given or the file does not exist.

``parent:`` names one requirement id or a list of them; an unknown id or a cycle is a
configuration error. The loaded requirements are ordered by their depth in that tree (the
mission requirements, which have no parent, first; then the requirements derived from them),
in file order within a depth.
"""

from __future__ import annotations

import datetime as dt
import hashlib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from ..config.errors import ConfigError, ErrorCollector, line_of, load_yaml, suggest, unique_entries, validate
from ..config.units import UREG, UnitError, to_si
from .registry import CHECKS, CheckKind, CheckParams


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)


class CriterionCfg(_Model):
    """Monte Carlo success criterion: P(metric meets the threshold) >= probability, shown with confidence."""

    probability: float = Field(gt=0.0, lt=1.0)
    confidence: float = Field(gt=0.0, lt=1.0)


EVIDENCE_METHODS = ("inspection", "demonstration", "test")
"""Verification methods whose requirements may carry ``evidence:`` instead of a check."""

REQUIREMENT_ID = r"^[A-Z][A-Z0-9]*(-[A-Z0-9]+)+$"


class EvidenceCfg(_Model):
    """Evidence of a requirement verified outside the simulation: a document, who, when."""

    file: str | None = Field(None, min_length=1)
    """A file, relative to the requirement file's folder (or absolute)."""
    url: str | None = Field(None, pattern=r"^https?://\S+$")
    by: str = Field(min_length=1)
    """Who produced or accepted the evidence."""
    date: dt.date
    summary: str = ""

    @model_validator(mode="after")
    def _one_document(self):
        if (self.file is None) == (self.url is None):
            raise ValueError("evidence names exactly one document: a 'file' or a 'url'")
        return self


class RequirementCfg(_Model):
    """One requirement entry as written in YAML (see the module docstring)."""

    id: str = Field(pattern=REQUIREMENT_ID)
    text: str = Field(min_length=1)
    level: Literal["shall", "should"]
    source: str = Field(min_length=1)
    method: Literal["test", "analysis", "inspection", "demonstration"]
    status: Literal["active", "reserved"] = "active"
    rationale: str = ""
    parent: str | tuple[str, ...] | None = None
    check: str | None = None
    params: dict[str, object] = {}
    threshold: str | float | None = None
    scenarios: tuple[str, ...] = ()
    criterion: CriterionCfg | None = None
    evidence: EvidenceCfg | None = None

    @property
    def parents(self) -> tuple[str, ...]:
        """The ids of the requirements this one is derived from."""
        return () if self.parent is None else (self.parent,) if isinstance(self.parent, str) else self.parent

    @model_validator(mode="after")
    def _complete(self):
        if self.id in self.parents:
            raise ValueError("a requirement cannot be its own parent")
        checked = [k for k in ("check", "threshold", "criterion") if getattr(self, k) is not None]
        checked += [k for k in ("scenarios", "params") if getattr(self, k)]
        if self.status == "reserved":
            if checked or self.evidence is not None:
                raise ValueError("a reserved requirement is not run: give no check, params, threshold, scenarios, "
                                 "criterion or evidence")
            return self
        if self.evidence is not None or (self.check is None and self.method in EVIDENCE_METHODS):
            if self.method not in EVIDENCE_METHODS:
                raise ValueError(f"evidence verifies a requirement of method {', '.join(EVIDENCE_METHODS)}; "
                                 f"method '{self.method}' needs a check")
            if checked:
                raise ValueError(f"a requirement verified by evidence has no {', '.join(checked)} (give evidence "
                                 "or a check, not both)")
            return self
        for k in ("check", "threshold"):
            if getattr(self, k) is None:
                raise ValueError(f"an active requirement needs '{k}'" + (
                    " (or, for a method inspection, demonstration or test, 'evidence')" if k == "check" else ""))
        if not self.scenarios:
            raise ValueError("an active requirement needs 'scenarios'")
        return self


@dataclass(frozen=True)
class Requirement:
    """A validated requirement: its YAML entry, its check kind and parameters, its threshold in SI."""

    cfg: RequirementCfg
    file: Path
    line: int | None
    check: CheckKind | None
    params: CheckParams | None
    threshold: float | None
    """SI value of the threshold."""
    unit: str
    """The unit the threshold was written in; metrics are reported in it."""
    unit_scale: float
    """SI value of one ``unit``."""

    @property
    def id(self) -> str:
        return self.cfg.id

    @property
    def active(self) -> bool:
        """Verified by this run's simulated cases (not reserved, not by evidence)."""
        return self.cfg.status == "active" and self.cfg.check is not None

    @property
    def per_case(self) -> bool:
        """Active and judged case by case (not an aggregate kind such as ``lifetime``)."""
        return self.active and not self.check.aggregate

    @property
    def by_evidence(self) -> bool:
        """Verified by a document rather than by simulation (``evidence:``, or missing it)."""
        return self.cfg.status == "active" and self.cfg.check is None

    @property
    def parents(self) -> tuple[str, ...]:
        return self.cfg.parents

    def evidence_status(self) -> tuple[bool, str]:
        """(found, description) of the evidence of a requirement verified by evidence: found
        when a URL is given or the file exists (its SHA-256 is part of the description)."""
        ev = self.cfg.evidence
        if ev is None:
            return False, f"no evidence given (method {self.cfg.method}: give 'evidence: {{file or url, by, date}}')"
        who = f"by {ev.by} on {ev.date.isoformat()}" + (f": {ev.summary}" if ev.summary else "")
        if ev.url is not None:
            return True, f"{ev.url} {who}"
        path = Path(ev.file)
        path = path if path.is_absolute() else self.file.parent / path
        if not path.is_file():
            return False, f"evidence file {path} not found (given {who})"
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        return True, f"{path} (SHA-256 {digest[:16]}...) {who}"

    def to_unit(self, value_si: float) -> float:
        """An SI metric in the threshold's unit."""
        return value_si / self.unit_scale


def _threshold(text: str | float, kind: str) -> tuple[float, str, float]:
    """(SI value, display unit, SI value of one display unit) of a threshold."""
    si = to_si(text, kind)
    if isinstance(text, (int, float)):
        return si, "", 1.0
    q = UREG.Quantity(str(text))
    unit = f"{q.units:~P}".replace(" ", "")
    if q.dimensionless and not unit:
        return si, "", 1.0
    return si, unit, to_si(f"1 {q.units}", kind)


def _stage_two_inputs(item: Mapping, cfg: RequirementCfg | None, failed: set[str]) -> dict | None:
    """check, params, threshold and scenarios for the checks against the registry and the scenarios:
    from the validated entry, or, when the entry has errors, from those raw fields that have the
    right type and no error of their own (so their mistakes are reported in the same pass)."""
    if cfg is not None:
        if cfg.status == "reserved" or cfg.check is None:
            return None
        return {"check": cfg.check, "params": cfg.params, "threshold": cfg.threshold, "scenarios": cfg.scenarios}
    if item.get("status") == "reserved" or "evidence" in item:
        return None
    types = {"check": str, "params": dict, "threshold": (str, int, float), "scenarios": list}
    out = {}
    for key, tp in types.items():
        value = item.get(key)
        ok = key not in failed and isinstance(value, tp) and not isinstance(value, bool)
        out[key] = value if ok else None
    if out["scenarios"] is not None and not all(isinstance(x, str) for x in out["scenarios"]):
        out["scenarios"] = None
    out["params"] = out["params"] if out["params"] is not None else ({} if "params" not in item else None)
    return out


def _requirement(item: Mapping, file: Path, node, loc: tuple, scenarios: Mapping[str, object] | None) -> Requirement:
    """One validated requirement; raises a :class:`ConfigError` with every error found in it.

    ``scenarios`` None skips the checks against the scenarios (they failed to load).
    """
    rid = item.get("id") if isinstance(item.get("id"), str) else None
    errors = ErrorCollector()
    cfg = None
    try:
        cfg = validate(RequirementCfg, item, file=file, node=node, item_id=rid, base_loc=loc)
    except ConfigError as exc:
        errors.add(exc)
    failed = {str(e.field).split(".")[0] for err in errors.errors for e in err.errors if e.field}
    line = line_of(node, loc)
    who = cfg.id if cfg is not None else rid

    def err(msg: str, field: str, at: tuple | None = None) -> ConfigError:
        where = loc + (tuple(field.split(".")) if at is None else at)
        return ConfigError(msg, file=file, line=line_of(node, where), item_id=who, field=field)

    inputs = _stage_two_inputs(item, cfg, failed)
    if inputs is None:
        errors.raise_if_any()
        return Requirement(cfg, file, line, None, None, None, "", 1.0)
    kind = CHECKS.get(inputs["check"]) if inputs["check"] is not None else None
    if inputs["check"] is not None and kind is None:
        errors.add(err(f"unknown check kind '{inputs['check']}'{suggest(inputs['check'], CHECKS)}; "
                       f"known: {', '.join(CHECKS)}", "check"))
    params = threshold = unit = scale = None
    if kind is not None and inputs["params"] is not None:
        try:
            params = validate(kind.params, inputs["params"], file=file, node=node, item_id=who,
                              base_loc=loc + ("params",))
        except ConfigError as exc:
            for e in exc.errors:
                errors.add(ConfigError(e.message, file=file, line=e.line, item_id=who,
                                       field="params" + (f".{e.field}" if e.field else "")))
    if kind is not None and inputs["threshold"] is not None:
        try:
            threshold, unit, scale = _threshold(inputs["threshold"], kind.kind)
        except UnitError as exc:
            errors.add(err(f"{exc} for check '{kind.name}'", "threshold"))
    if scenarios is not None and inputs["scenarios"] is not None:
        for k, sid in enumerate(inputs["scenarios"]):
            if sid not in scenarios:
                errors.add(err(f"scenario '{sid}' is not defined{suggest(sid, scenarios)}", "scenarios",
                               ("scenarios", k)))
        target = getattr(params, "target", None)
        if target is not None:
            for sid in inputs["scenarios"]:
                if sid not in scenarios:
                    continue
                names = [t.name for t in scenarios[sid].targets]
                if target not in names:
                    errors.add(err(f"unknown target name '{target}' in scenario '{sid}'{suggest(target, names)}; "
                                   f"its targets: {', '.join(names) or 'none'}", "params.target"))
    errors.raise_if_any()
    return Requirement(cfg, file, line, kind, params, threshold, unit, scale)


def is_register(data: object) -> bool:
    """Whether a loaded YAML document is an assumption register (one key, ``assumptions:``; see
    :mod:`gnbverify.checks.assumptions`) rather than a requirement file: the loaders skip it."""
    return isinstance(data, dict) and set(data) == {"assumptions"}


def requirement_files(paths: Iterable[str | Path]) -> list[Path]:
    """The YAML files named, or found (sorted, recursively) in the folders named."""
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            out.extend(sorted(q for q in p.rglob("*") if q.suffix in (".yaml", ".yml")))
        elif p.is_file():
            out.append(p)
        else:
            raise ConfigError("no such requirement file or folder", file=p)
    if not out:
        raise ConfigError("no requirement files (*.yaml) found", file=", ".join(map(str, paths)))
    return out


def load_requirements(paths: Iterable[str | Path], scenarios: Mapping[str, object] | None) -> list[Requirement]:
    """Load and validate every requirement in ``paths`` against the check registry and ``scenarios``
    (scenario id -> :class:`~gnbverify.config.scenario.Scenario`; None skips the scenario
    references); ids must be unique and parents must exist. Every error of every file is raised
    as one :class:`ConfigError`. Returned in tree order: requirements without a parent first,
    then those derived from them (file order within a depth)."""
    out: list[Requirement] = []
    seen: dict[str, tuple[Path, int | None]] = {}
    nodes: dict[str, tuple] = {}
    errors = ErrorCollector()
    for file in requirement_files(paths):
        try:
            data, node = load_yaml(file)
        except ConfigError as exc:
            errors.add(exc)
            continue
        if is_register(data):
            continue
        if not isinstance(data, dict) or set(data) != {"requirements"} or not isinstance(data["requirements"], list):
            keys = list(data) if isinstance(data, dict) else []
            hint = "".join(suggest(str(k), ["requirements"]) for k in keys[:1])
            errors.add(ConfigError(f"expected a mapping with one key 'requirements:' holding a list{hint}", file=file,
                                   line=line_of(node, keys[:1])))
            continue
        for req, loc in unique_entries(data["requirements"], "requirements", "requirement",
                                       lambda item, loc: _requirement(item, file, node, loc, scenarios),
                                       file=file, node=node, seen=seen, errors=errors):
            out.append(req)
            nodes[req.id] = (node, loc)
    for req in out:
        for k, pid in enumerate(req.parents):
            if pid not in seen:
                node, loc = nodes[req.id]
                at = loc + (("parent",) if isinstance(req.cfg.parent, str) else ("parent", k))
                errors.add(ConfigError(f"unknown parent requirement '{pid}'{suggest(pid, seen)}", file=req.file,
                                       line=line_of(node, at), item_id=req.id, field="parent"))
    errors.raise_if_any()
    depth = _depths(out, nodes)
    return sorted(out, key=lambda r: depth[r.id])  # stable: file order within a depth


def _depths(requirements: list[Requirement], nodes: Mapping[str, tuple]) -> dict[str, int]:
    """Depth of each requirement in the parent tree (0: no parent); a cycle is a :class:`ConfigError`."""
    by_id = {r.id: r for r in requirements}
    depth: dict[str, int] = {}

    def visit(rid: str, path: tuple[str, ...]) -> int:
        if rid in path:
            cycle = " -> ".join(path[path.index(rid):] + (rid,))
            req = by_id[rid]
            node, loc = nodes[rid]
            raise ConfigError(f"the parent links form a cycle: {cycle}", file=req.file,
                              line=line_of(node, loc + ("parent",)), item_id=rid, field="parent")
        if rid not in depth:
            parents = by_id[rid].parents
            depth[rid] = 1 + max(visit(p, path + (rid,)) for p in parents) if parents else 0
        return depth[rid]

    for r in requirements:
        visit(r.id, ())
    return depth
