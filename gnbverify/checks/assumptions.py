"""The assumption register: every value the verification uses that the seed paper does not give.

A register is a YAML file (shipped: ``requirements/assumptions.yaml``) holding ``assumptions:``,
a list of entries. It sits beside the requirement files; :func:`~gnbverify.checks.requirement.load_requirements`
skips it and :func:`load_register` reads it. An entry names one value, says what it is, what
range of it is plausible and where the value comes from::

    - id: A-ST-FOV                          # A-<GROUP>-<NAME>
      name: star-tracker field of view (full cone)
      path: sensors.star_tracker.fov        # a scenario field: applied to every scenario it bears on
      value: 30 deg                         # the value the scenarios use (checked against them)
      range: [20 deg, 40 deg]               # plausible low and high ends, in units that fit the field
      basis: hardware                       # literature | hardware | paper_reading | design_choice
      source: no published MST figure; miniature trackers of ... (where the value comes from)
      rationale: why the range is plausible
      requirements: [ADCS-OBS-001]          # optional: the requirements it can affect (default: all)
      scenarios: [detumble_mc]              # optional: the scenarios it applies to (default: all used)

    - id: A-REQ-DET-TIME
      requirement: ADCS-DET-001             # a requirement's own parameter instead of a scenario field:
      path: threshold                       # its threshold, or params.<name> (e.g. params.momentum_max)
      value: 9 h
      range: [6 h, 12 h]
      ...

A categorical value (a mounting axis, a roll law) lists ``alternatives`` instead of a range:
either a list of values (each its own name) or a mapping ``name: value``; ``value_name`` names
the nominal (``+z``). Errors name the file, the line, the entry and the field
(:mod:`gnbverify.config.errors`): an unknown path or requirement, a range whose units do not fit
the field, a value outside its own range, a range on a field that takes no numbers. Whether the
value is the one the scenarios use is checked where the register meets them
(:mod:`gnbverify.execution.sensitivity`).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from ..config.errors import ConfigError, ErrorCollector, LineIndex, line_of, load_yaml, suggest, unique_entries, validate
from ..config.sweep import FieldSpec, resolve_path
from ..config.units import UnitError, to_si
from .requirement import Requirement, is_register, requirement_files

BASES = ("literature", "hardware", "paper_reading", "design_choice")
"""Where an assumed value comes from: published literature, typical hardware (data sheets), our
reading of the seed paper's text, or a design choice of ours."""

END_NAME = r"^[A-Za-z0-9_+.\-]+$"
"""Names of a range's ends and alternatives: they label the variant runs (``A-ST-FOV:low``)."""

RESERVED_NAMES = ("nominal",)


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)


def _alternatives(v):
    """A list of values becomes ``{str(value): value}``; a mapping is kept."""
    if isinstance(v, list):
        out = {}
        for x in v:
            if isinstance(x, (dict, list)):
                raise ValueError("a list of alternatives holds plain values; name vector alternatives with a "
                                 "mapping (name: value)")
            out[str(x).lower() if isinstance(x, bool) else str(x)] = x
        return out
    return v


class AssumptionCfg(_Model):
    """One register entry as written in YAML (see the module docstring)."""

    id: str = Field(pattern=r"^A(-[A-Z0-9]+)+$")
    name: str = Field(min_length=1)
    path: str = Field(min_length=1)
    requirement: str | None = None
    value: object
    value_name: str | None = Field(None, pattern=END_NAME)
    range: tuple[object, object] | None = None
    alternatives: dict[str, object] | None = None
    basis: Literal[BASES]
    source: str = Field(min_length=1)
    rationale: str = Field(min_length=1)
    requirements: tuple[str, ...] = ()
    scenarios: tuple[str, ...] = ()

    @field_validator("alternatives", mode="before")
    @classmethod
    def _named(cls, v):
        return _alternatives(v)

    @field_validator("alternatives")
    @classmethod
    def _names(cls, v):
        if v is None:
            return v
        if not v:
            raise ValueError("list at least one alternative")
        for name in v:
            if not re.match(END_NAME, name) or name in RESERVED_NAMES:
                raise ValueError(f"alternative name {name!r} must match {END_NAME} and not be "
                                 f"{' or '.join(RESERVED_NAMES)} (it labels the variant run)")
        return v

    @model_validator(mode="after")
    def _one_kind(self):
        if (self.range is None) == (self.alternatives is None):
            raise ValueError("give either a range [low, high] or a list of alternatives")
        if self.requirement is not None and self.scenarios:
            raise ValueError("an assumption on a requirement's parameter applies to that requirement's scenarios; "
                             "give no 'scenarios'")
        return self


@dataclass(frozen=True)
class End:
    """One value a sensitivity run tries: a range end (``low``, ``high``) or an alternative."""

    name: str
    text: object
    """As written in the register (the YAML value applied to scenarios or requirements)."""
    si: object
    """SI float or tuple for numeric fields; the written value otherwise."""


@dataclass(frozen=True)
class Assumption:
    """A validated register entry: the field it addresses and the values to try."""

    cfg: AssumptionCfg
    file: Path
    line: int | None
    node: LineIndex | None
    loc: tuple
    spec: FieldSpec
    """Unit kind and shape of the addressed field."""
    nominal: End
    ends: tuple[End, ...]
    """The values a sensitivity run tries, in order (an end equal to the nominal is left out)."""

    @property
    def id(self) -> str:
        return self.cfg.id

    @property
    def on_requirement(self) -> bool:
        return self.cfg.requirement is not None

    @property
    def numeric(self) -> bool:
        return self.cfg.range is not None

    def error(self, message: str, field: str | None = None) -> ConfigError:
        """A :class:`ConfigError` at this entry's line (or at ``field``'s line)."""
        where = self.loc + tuple(field.split(".")) if field else self.loc
        return ConfigError(message, file=self.file, line=line_of(self.node, where), item_id=self.id, field=field)

    def value_text(self, end: End | None = None) -> str:
        """An end's value (default: the nominal) as written, for reports."""
        e = self.nominal if end is None else end
        if isinstance(e.text, list):
            return "[" + ", ".join(map(str, e.text)) + "]"
        return str(e.text).lower() if isinstance(e.text, bool) else str(e.text)


def _si(value: object, spec: FieldSpec) -> float | tuple:
    """SI value of a written scalar or vector of the field's kind and shape (raises UnitError/ValueError)."""
    if spec.shape == ():
        if isinstance(value, list):
            raise ValueError(f"expected one quantity for '{spec.path}', got a list")
        return to_si(value, spec.kind)
    if len(spec.shape) != 1:
        raise ValueError(f"'{spec.path}' is a matrix: give alternatives (whole values), not a range")
    if not isinstance(value, list) or (spec.shape[0] != -1 and len(value) != spec.shape[0]):
        n = "a list" if spec.shape[0] == -1 else f"{spec.shape[0]} components"
        raise ValueError(f"expected {n} for the vector '{spec.path}', got {value!r}")
    return tuple(to_si(x, spec.kind) for x in value)


def _between(value, low, high) -> bool:
    """Every component of ``value`` between the corresponding components of ``low`` and ``high``."""
    v, lo, hi = (np.atleast_1d(np.asarray(x, float)) for x in (value, low, high))
    if not (v.shape == lo.shape == hi.shape):
        return False
    return bool(np.all(v >= np.minimum(lo, hi) - 1e-12 * np.abs(v)) and np.all(v <= np.maximum(lo, hi) + 1e-12 * np.abs(v)))


def same_value(a: object, b: object) -> bool:
    """Equal to round-off for numbers and vectors (rtol 1e-9), equal otherwise."""
    try:
        x, y = np.asarray(a, float), np.asarray(b, float)
    except (TypeError, ValueError):
        return a == b
    return x.shape == y.shape and bool(np.allclose(x, y, rtol=1e-9, atol=1e-15))


def _requirement_spec(cfg: AssumptionCfg, req: Requirement) -> FieldSpec:
    """The spec of a requirement's ``threshold`` or ``params.<name>`` (raises ValueError)."""
    if cfg.path == "threshold":
        return FieldSpec("threshold", req.check.kind, (), True)
    head, _, name = cfg.path.partition(".")
    if head != "params" or not name or "." in name:
        raise ValueError(f"an assumption on a requirement addresses its 'threshold' or 'params.<name>', not '{cfg.path}'")
    fields = req.check.params.model_fields
    if name not in fields:
        raise ValueError(f"check '{req.check.name}' of {req.id} has no parameter '{name}'{suggest(name, fields)}; "
                         f"its parameters: {', '.join(fields)}")
    spec = resolve_path(name, root=req.check.params)
    return FieldSpec(cfg.path, spec.kind, spec.shape, spec.real)


def requirement_value(req: Requirement, path: str) -> object:
    """The SI value of a requirement's ``threshold`` or ``params.<name>``."""
    if path == "threshold":
        return req.threshold
    return getattr(req.params, path.split(".", 1)[1])


def requirement_value_of(params, path: str) -> object:
    """The value of ``params.<name>`` in a check's validated parameters."""
    return getattr(params, path.split(".", 1)[1])


def requirement_variant_params(req: Requirement, path: str, text: object):
    """The requirement's check parameters with ``params.<name>`` set to ``text`` (validated; raises ConfigError)."""
    name = path.split(".", 1)[1]
    raw = {**req.cfg.params, name: text}
    return validate(req.check.params, raw, file=req.file, node=None, item_id=req.id)


def _entry(item: Mapping, file: Path, node: LineIndex | None, loc: tuple,
           requirements: Mapping[str, Requirement]) -> Assumption:
    """One validated entry; raises a :class:`ConfigError` with every error found in it."""
    aid = item.get("id") if isinstance(item.get("id"), str) else None
    cfg = validate(AssumptionCfg, item, file=file, node=node, item_id=aid, base_loc=loc)
    errors = ErrorCollector()

    def err(msg: str, field: str, at: tuple | None = None) -> ConfigError:
        where = loc + (tuple(field.split(".")) if at is None else at)
        return ConfigError(msg, file=file, line=line_of(node, where), item_id=cfg.id, field=field)

    spec = None
    req = None
    if cfg.requirement is not None:
        req = requirements.get(cfg.requirement)
        if req is None:
            errors.add(err(f"unknown requirement '{cfg.requirement}'{suggest(cfg.requirement, requirements)}",
                           "requirement"))
        elif not req.active:
            errors.add(err(f"requirement '{cfg.requirement}' is not verified by simulation (reserved, or by "
                           "evidence): nothing to vary", "requirement"))
            req = None
        else:
            try:
                spec = _requirement_spec(cfg, req)
            except ValueError as exc:
                errors.add(err(str(exc), "path"))
        if cfg.requirements and cfg.requirements != (cfg.requirement,):
            errors.add(err(f"an assumption on {cfg.requirement}'s {cfg.path} can affect only {cfg.requirement}: "
                           "leave 'requirements' out", "requirements"))
    else:
        parts = cfg.path.split(".")
        if parts[0] in ("id", "sweep", "description"):
            errors.add(err(f"'{cfg.path}' is not a model value; an assumption addresses a scenario field", "path"))
        elif any(p.isdigit() for p in parts):
            errors.add(err(f"'{cfg.path}' addresses a component or list entry; an assumption addresses a whole field "
                           "(give a vector value)", "path"))
        else:
            try:
                spec = resolve_path(cfg.path)
            except ValueError as exc:
                errors.add(err(str(exc), "path"))
        for k, rid in enumerate(cfg.requirements):
            if rid not in requirements:
                errors.add(err(f"unknown requirement '{rid}'{suggest(rid, requirements)}", "requirements",
                               ("requirements", k)))
            elif not requirements[rid].active:
                errors.add(err(f"requirement '{rid}' is not verified by simulation (reserved, or by evidence)",
                               "requirements", ("requirements", k)))
    if spec is None:  # every way to get here added an error
        errors.raise_if_any()

    nominal_si: object = cfg.value
    ends: list[End] = []
    if cfg.range is not None:
        if not spec.real:
            errors.add(err(f"'{spec.path}' takes no real number (it is a choice or a count): give alternatives, not "
                           "a range", "range"))
        else:
            converted = {}
            for key, at, value in (("value", ("value",), cfg.value), ("range", ("range", 0), cfg.range[0]),
                                   ("range", ("range", 1), cfg.range[1])):
                try:
                    converted[at] = _si(value, spec)
                except (UnitError, ValueError) as exc:
                    what = "value" if key == "value" else ("range low" if at[-1] == 0 else "range high")
                    errors.add(err(f"{what}: {exc}", key, at))
            if len(converted) == 3:
                nominal_si, low, high = converted[("value",)], converted[("range", 0)], converted[("range", 1)]
                if spec.shape == () and low > high:
                    errors.add(err(f"range low {cfg.range[0]} is above range high {cfg.range[1]}", "range"))
                elif not _between(nominal_si, low, high):
                    errors.add(err(f"the value {cfg.value} lies outside its own range [{cfg.range[0]}, "
                                   f"{cfg.range[1]}]", "value"))
                else:
                    for name, text, si in (("low", cfg.range[0], low), ("high", cfg.range[1], high)):
                        if not same_value(si, nominal_si):
                            ends.append(End(name, text, si))
                    if not ends:
                        errors.add(err("the range is the value itself: nothing to vary", "range"))
    else:
        if spec.real:
            converted = {}
            for name, value in (("value", cfg.value), *cfg.alternatives.items()):
                try:
                    converted[name] = _si(value, spec)
                except (UnitError, ValueError) as exc:
                    where = ("value",) if name == "value" else ("alternatives", name)
                    errors.add(err(f"{'value' if name == 'value' else f'alternative {name!r}'}: {exc}",
                                   "value" if name == "value" else f"alternatives.{name}", where))
            if "value" in converted:
                nominal_si = converted["value"]
            for name, value in cfg.alternatives.items():
                if name in converted:
                    ends.append(End(name, value, converted[name]))
        else:
            ends = [End(name, value, value) for name, value in cfg.alternatives.items()]
        for e in ends:
            if same_value(e.si, nominal_si):
                errors.add(err(f"alternative {e.name!r} is the value itself", f"alternatives.{e.name}",
                               ("alternatives", e.name)))
    if req is not None and not errors:
        current = requirement_value(req, cfg.path)
        if cfg.path == "threshold":
            mine, written = nominal_si, req.cfg.threshold
        else:
            try:
                mine = requirement_value_of(requirement_variant_params(req, cfg.path, cfg.value), cfg.path)
            except ConfigError as exc:
                mine = None
                errors.add(err(f"{'; '.join(x.message for x in exc.errors)}", "value"))
            written = req.cfg.params.get(cfg.path.split(".", 1)[1], "its default")
        if not errors and (current is None or not same_value(current, mine)):
            errors.add(err(f"the register's value {cfg.value} is not {req.id}'s {cfg.path} ({written}): correct "
                           "one of them", "value"))
    if req is not None and cfg.path.startswith("params.") and not errors:
        for e in ends:
            try:
                requirement_variant_params(req, cfg.path, e.text)
            except ConfigError as exc:
                errors.add(err(f"{e.name} {e.text!r} is not a valid {cfg.path} of {req.id}: "
                               f"{'; '.join(x.message for x in exc.errors)}", "range" if cfg.range else "alternatives"))
    errors.raise_if_any()
    name = cfg.value_name or "nominal"
    return Assumption(cfg, file, line_of(node, loc), node, loc, spec, End(name, cfg.value, nominal_si), tuple(ends))


def register_files(paths: Iterable[str | Path]) -> list[Path]:
    """The assumption registers among the YAML files named or found in the folders named."""
    out = []
    for file in requirement_files(paths):
        try:
            data, _node = load_yaml(file)
        except ConfigError:
            continue  # reported by the requirement loader
        if is_register(data):
            out.append(file)
    return out


def load_register(paths: Iterable[str | Path], requirements: Sequence[Requirement]) -> list[Assumption]:
    """Every assumption of the registers among ``paths``, validated against ``requirements``; ids
    unique across files. Every error of every file is raised as one :class:`ConfigError`."""
    by_id = {r.id: r for r in requirements}
    out: list[Assumption] = []
    seen: dict[str, tuple[Path, int | None]] = {}
    errors = ErrorCollector()
    for file in register_files(paths):
        data, node = load_yaml(file)
        items = data["assumptions"]
        if not isinstance(items, list) or not items:
            errors.add(ConfigError("'assumptions:' must hold a non-empty list", file=file, line=line_of(node, ("assumptions",))))
            continue
        out += [a for a, _ in unique_entries(items, "assumptions", "assumption",
                                             lambda item, loc: _entry(item, file, node, loc, by_id),
                                             file=file, node=node, seen=seen, errors=errors)]
    errors.raise_if_any()
    return out


__all__ = ["Assumption", "AssumptionCfg", "BASES", "End", "is_register", "load_register", "register_files",
           "requirement_value", "requirement_variant_params", "same_value"]
