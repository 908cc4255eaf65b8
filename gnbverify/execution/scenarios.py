"""Scenario files for a run: each scenario validated, with the YAML it came from kept for sweeps.

A case of a sweep is the scenario's YAML with the case's values written in (drawn values as SI
quantity strings, grid values as listed) and validated again by the same schema, so a dispersed
scenario passes every check a hand-written one does.
"""

from __future__ import annotations

import copy
import datetime as dt
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from pydantic import BaseModel

from ..config.errors import ConfigError, ErrorCollector, LineIndex, line_of, validate
from ..config.scenario import Scenario, read_scenario_file
from ..config.sweep import EPOCH_KIND, epoch_from_seconds, epoch_seconds, resolve_path
from ..config.units import si_text


@dataclass(frozen=True)
class ScenarioSource:
    """A validated scenario and the YAML mapping it was read from."""

    scenario: Scenario
    raw: dict
    file: Path
    loc: tuple
    node: LineIndex | None
    """Line of every key and item of the file (:func:`gnbverify.config.errors.load_yaml`)."""
    variant: str = ""
    """Label of the sensitivity variant this source is (``A-ST-FOV:low``; ``nominal``); empty in other runs."""
    overrides: dict[str, object] = field(default_factory=dict)
    """The values the variant wrote into the scenario (path -> SI value, or the YAML value of a choice)."""

    @property
    def id(self) -> str:
        return self.scenario.id


def scenario_files(dirs: Iterable[str | Path]) -> list[Path]:
    """Every ``*.yaml``/``*.yml`` file under the folders (or the files) named, sorted."""
    out: list[Path] = []
    for d in map(Path, dirs):
        if d.is_dir():
            out.extend(sorted(q for q in d.rglob("*") if q.suffix in (".yaml", ".yml")))
        elif d.is_file():
            out.append(d)
        else:
            raise ConfigError("no such scenario folder", file=d)
    return out


def load_scenarios(dirs: Iterable[str | Path]) -> dict[str, ScenarioSource]:
    """Load every scenario under ``dirs``; ids must be unique across files.

    Every error of every file is collected and raised as one :class:`ConfigError`.
    """
    out: dict[str, ScenarioSource] = {}
    errors = ErrorCollector()
    try:
        files = scenario_files(dirs)
    except ConfigError as exc:
        errors.add(exc)
        files = []
    for file in files:
        try:
            entries, node = read_scenario_file(file)
        except ConfigError as exc:
            errors.add(exc)
            continue
        for sc, raw, loc in entries:
            if sc.id in out:
                first = out[sc.id]
                errors.add(ConfigError(f"duplicate scenario id (first defined in {first.file}:"
                                       f"{line_of(first.node, first.loc + ('id',))})", file=file,
                                       line=line_of(node, loc + ("id",)), item_id=sc.id, field="id"))
                continue
            out[sc.id] = ScenarioSource(sc, raw, file, loc, node)
    errors.raise_if_any()
    return out


def _leaf(scenario: Scenario, parts: list[str]) -> tuple[int, object]:
    """Number of path parts that name the field itself (the rest index its components), and its
    value (None for a key a mapping field does not list)."""
    obj: object = scenario
    for n, part in enumerate(parts):
        if isinstance(obj, BaseModel):
            obj = getattr(obj, part)
        elif isinstance(obj, tuple) and obj and isinstance(obj[0], BaseModel):
            obj = obj[int(part)]
        elif isinstance(obj, dict):
            obj = obj.get(part)
        else:
            return n, obj
    return len(parts), obj


def _mapping_prefixes(scenario: Scenario, parts: list[str]) -> list[tuple[list[str], dict]]:
    """The mapping fields a path passes through: (their path parts, their validated value)."""
    out: list[tuple[list[str], dict]] = []
    for n in range(1, len(parts)):
        named, obj = _leaf(scenario, parts[:n])
        if named == n and isinstance(obj, dict):
            out.append((parts[:n], obj))
    return out


def _seed_mappings(raw: dict, source: ScenarioSource, path: str) -> None:
    """Before a key of a mapping field is written into the YAML, write the mapping's validated
    entries where the YAML does not list it: ``steps.truth_by_mode.track`` then keeps the default
    ``detumble`` entry instead of replacing the whole mapping."""
    for prefix, mapping in _mapping_prefixes(source.scenario, path.split(".")):
        node: object = raw
        for part in prefix:
            node = node.get(part) if isinstance(node, dict) else None
        if node is None:
            kind = resolve_path(".".join(prefix + [next(iter(mapping))])).kind if mapping else "dimensionless"
            _set(raw, prefix, {k: _as_yaml(v, kind) for k, v in mapping.items()}, source, path)


def _as_yaml(value: object, kind: str) -> object:
    """An SI value (scalar or nested tuple) as YAML quantity strings of ``kind``."""
    if isinstance(value, (tuple, list)):
        return [_as_yaml(v, kind) for v in value]
    if kind == EPOCH_KIND:
        return epoch_from_seconds(value).isoformat()
    return si_text(float(value), kind) if kind != "dimensionless" else float(value)


def _set(raw: dict, parts: list[str], value: object, source: ScenarioSource, path: str) -> None:
    node: object = raw
    for part in parts[:-1]:
        if isinstance(node, list):
            k = int(part)
            if k >= len(node):
                raise ConfigError(f"sweep path '{path}': index {k} is past the {len(node)} listed", file=source.file,
                                  item_id=source.id, field=path)
            node = node[k]
        else:
            node = node.setdefault(part, {})
    last = parts[-1]
    if isinstance(node, list):
        k = int(last)
        if k >= len(node):
            raise ConfigError(f"sweep path '{path}': index {k} is past the {len(node)} listed", file=source.file,
                              item_id=source.id, field=path)
        node[k] = value
    else:
        node[last] = value


def apply_values(source: ScenarioSource, numeric: Mapping[str, object], raw_values: Mapping[str, object]) -> Scenario:
    """The scenario with ``numeric`` (path -> SI value) and ``raw_values`` (path -> YAML value) written in.

    A path into a vector component (``initial.rate.2``) rewrites the whole vector with that
    component replaced. Raises :class:`ConfigError` (file, id, field) if the result is invalid.
    """
    raw = copy.deepcopy(source.raw)
    for path in [*numeric, *raw_values]:
        _seed_mappings(raw, source, path)
    for path, value in numeric.items():
        parts = path.split(".")
        n, current = _leaf(source.scenario, parts)
        kind = resolve_path(".".join(parts[:n])).kind
        if n < len(parts):
            vec = list(current)
            vec[int(parts[n])] = value
            value = tuple(vec)
        _set(raw, parts[:n], _as_yaml(value, kind), source, path)
    for path, value in raw_values.items():
        _set(raw, path.split("."), value, source, path)
    return validate(Scenario, raw, file=source.file, node=source.node, item_id=source.id, base_loc=source.loc)


def override_source(source: ScenarioSource, values: Mapping[str, object], *, scenario_id: str, variant: str,
                    overrides: Mapping[str, object]) -> ScenarioSource:
    """A variant of ``source``: its YAML with ``values`` (path -> YAML value, whole fields) written
    in and its id replaced, validated again (raises :class:`ConfigError`). The sweep, and so every
    case's seeds and draws, stay the same; a dispersion about the nominal value (``normal`` without
    a mean, ``uniform`` with a half width) is then about the new value."""
    raw = copy.deepcopy(source.raw)
    raw["id"] = scenario_id
    for path in values:
        _seed_mappings(raw, source, path)
    for path, value in values.items():
        _set(raw, path.split("."), copy.deepcopy(value), source, path)
    scenario = validate(Scenario, raw, file=source.file, node=source.node, item_id=scenario_id, base_loc=source.loc)
    return ScenarioSource(scenario, raw, source.file, source.loc, source.node, variant, dict(overrides))


def value_at(scenario: Scenario, path: str) -> object:
    """The SI value at a scenario path (vectors as tuples; the epoch as seconds since J2000 UTC,
    :func:`gnbverify.config.sweep.epoch_seconds`); None for a key a mapping field does not list."""
    parts = path.split(".")
    n, current = _leaf(scenario, parts)
    if current is None:
        return None
    for part in parts[n:]:
        current = current[int(part)]
    if isinstance(current, dt.datetime):
        return epoch_seconds(current)
    return current

