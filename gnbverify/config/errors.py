"""Configuration errors that name the file, the line, the requirement/scenario id and the field.

YAML is read as YAML 1.2 (ruamel.yaml): ``off``, ``yes`` and ``no`` are strings, only
``true``/``false`` are booleans. The file is composed once into ruamel's node tree, which keeps
the line of every key and item; :func:`load_yaml` builds the plain data (dicts, lists, scalars:
cheap to deep-copy for sweeps) and a :class:`LineIndex` from it in the same pass, and refuses
duplicate keys (YAML 1.2 forbids them; a loader that silently keeps the last one turns
``threshold: 1 deg`` then ``threshold: 2 deg`` into 2 deg).

A :class:`ConfigError` holds one error or several (:meth:`ConfigError.combine`): the loaders
collect every error of every file and raise them together, in file and line order.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from pathlib import Path

from pydantic import BaseModel, ValidationError
from ruamel.yaml import YAML
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

MAX_YAML_NODES = 200_000
"""Most nodes a configuration document may expand to (aliases count each time they are used):
far above any real file (the shipped ones have a few hundred), low enough to stop alias bombs."""


class ConfigError(Exception):
    """A bad requirement or scenario file: one line per error, ``file:line: id: field 'x': what was expected``.

    ``errors`` lists the individual errors (``[self]`` for a single one); ``file``, ``line``,
    ``item_id``, ``field`` and ``message`` are those of the first.
    """

    def __init__(self, message: str, *, file: str | Path | None = None, line: int | None = None,
                 item_id: str | None = None, field: str | None = None) -> None:
        self.file, self.line, self.item_id, self.field, self.message = file, line, item_id, field, message
        self.errors: list[ConfigError] = [self]
        super().__init__(self.__str__())

    def _one(self) -> str:
        where = ""
        if self.file is not None:
            where = f"{self.file}:{self.line}: " if self.line is not None else f"{self.file}: "
        who = f"{self.item_id}: " if self.item_id else ""
        fld = f"field '{self.field}': " if self.field else ""
        # one line whatever the file holds: control characters (a key "\n") shown escaped
        return "".join(c if c.isprintable() else repr(c)[1:-1] for c in f"{where}{who}{fld}{self.message}")

    def __str__(self) -> str:
        return "\n".join(e._one() for e in self.errors) if len(self.errors) > 1 else self._one()

    @classmethod
    def combine(cls, errors: Iterable[ConfigError]) -> ConfigError:
        """One exception for several errors (flattened, duplicates dropped, sorted by file then line)."""
        flat: list[ConfigError] = []
        seen: set[str] = set()
        for err in errors:
            for e in err.errors:
                if e._one() not in seen:
                    seen.add(e._one())
                    flat.append(e)
        if not flat:
            raise ValueError("ConfigError.combine needs at least one error")
        files = list(dict.fromkeys(str(e.file) for e in flat))
        flat.sort(key=lambda e: (files.index(str(e.file)), e.line if e.line is not None else 0))
        if len(flat) == 1:
            return flat[0]
        first = flat[0]
        out = cls(first.message, file=first.file, line=first.line, item_id=first.item_id, field=first.field)
        out.errors = flat
        out.args = (str(out),)
        return out


class ErrorCollector:
    """Gathers :class:`ConfigError` s so a loader can report every error of its files at once."""

    def __init__(self) -> None:
        self.errors: list[ConfigError] = []

    def add(self, error: ConfigError) -> None:
        self.errors.append(error)

    def __bool__(self) -> bool:
        return bool(self.errors)

    def raise_if_any(self) -> None:
        if self.errors:
            raise ConfigError.combine(self.errors)


class LineIndex:
    """1-based line of every mapping key and sequence item of a YAML document, by location.

    A location is the tuple of keys and indices from the document root (``("requirements", 3,
    "threshold")``). ``bool_text`` keeps the source text of every boolean scalar, so a boolean
    given where text is expected can be reported with the quoting that fixes it.
    """

    def __init__(self, root_line: int | None = None) -> None:
        self.lines: dict[tuple, int] = {} if root_line is None else {(): root_line}
        self.bool_text: dict[tuple, str] = {}

    def line(self, loc: Sequence[object]) -> int | None:
        """Line of ``loc``, or of its nearest listed parent (a missing key reports its mapping)."""
        loc = tuple(loc)
        for n in range(len(loc), -1, -1):
            try:
                line = self.lines.get(loc[:n])
            except TypeError:  # an unhashable location part: use the parent
                continue
            if line is not None:
                return line
        return None


class _Builder:
    """Plain data and a :class:`LineIndex` from a composed node tree (YAML 1.2 core schema)."""

    def __init__(self, yaml: YAML, file: Path) -> None:
        self.constructor = yaml.constructor
        self.file = file
        self.index = LineIndex()
        self.duplicates: list[ConfigError] = []
        self.count = 0
        self.active: set[int] = set()

    def _error(self, message: str, node: Node) -> ConfigError:
        return ConfigError(message, file=self.file, line=node.start_mark.line + 1)

    def _scalar(self, node: ScalarNode) -> object:
        try:
            return self.constructor.construct_object(node, deep=True)
        except (YAMLError, ValueError, TypeError, OverflowError) as exc:
            problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
            raise self._error(f"cannot read the value {node.value!r} ({node.tag}): {problem}", node) from None

    def build(self, node: Node, loc: tuple) -> object:
        self.count += 1
        if self.count > MAX_YAML_NODES:
            raise self._error(f"the document expands to more than {MAX_YAML_NODES} values (aliases?)", node)
        if isinstance(node, ScalarNode):
            value = self._scalar(node)
            if isinstance(value, bool):
                self.index.bool_text[loc] = node.value
            return value
        if id(node) in self.active:
            raise self._error("an alias refers to the node that contains it (recursive data)", node)
        self.active.add(id(node))
        try:
            if isinstance(node, SequenceNode):
                out_list = []
                for k, item in enumerate(node.value):
                    self.index.lines[loc + (k,)] = item.start_mark.line + 1
                    out_list.append(self.build(item, loc + (k,)))
                return out_list
            if isinstance(node, MappingNode):
                out: dict = {}
                first_line: dict = {}
                for knode, vnode in node.value:
                    if knode.tag == "tag:yaml.org,2002:merge":
                        raise self._error("merge keys ('<<') are not supported; write the entries out", knode)
                    if not isinstance(knode, ScalarNode):
                        raise self._error("a mapping key must be a plain value, not a list or mapping", knode)
                    key = self._scalar(knode)
                    try:
                        hash(key)
                    except TypeError:
                        raise self._error(f"the mapping key {knode.value!r} cannot be used as a key", knode) from None
                    line = knode.start_mark.line + 1
                    if key in first_line:
                        self.duplicates.append(ConfigError(
                            f"duplicate key '{key}' (first at line {first_line[key]}); YAML allows each key "
                            "once, remove one of them", file=self.file, line=line, field=_dotted(loc + (key,))))
                        continue
                    first_line[key] = line
                    self.index.lines[loc + (key,)] = line
                    out[key] = self.build(vnode, loc + (key,))
                return out
            raise self._error(f"unsupported YAML node {node.tag}", node)
        finally:
            self.active.discard(id(node))


def _dotted(loc: Sequence[object]) -> str:
    return ".".join(str(p) for p in loc)


def load_yaml(path: Path) -> tuple[object, LineIndex]:
    """Parse a YAML 1.2 file once; return the plain data and its :class:`LineIndex`.

    Raises :class:`ConfigError` on a syntax error (at its line), on every duplicate key (naming
    both lines), on an unreadable file or value.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        line = exc.object[: exc.start].count(b"\n") + 1
        raise ConfigError(f"not UTF-8 text ({exc.reason} at byte {exc.start})", file=path, line=line) from None
    except OSError as exc:
        raise ConfigError(f"cannot read the file ({exc.strerror})", file=path) from None
    yaml = YAML(typ="safe", pure=True)
    try:
        node = yaml.compose(text)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        raise ConfigError(f"YAML syntax error: {exc.problem or exc.context or 'unreadable'}", file=path,
                          line=line) from None
    except YAMLError as exc:  # e.g. a control character (ReaderError: a character position, no mark)
        position = getattr(exc, "position", None)
        line = text[:position].count("\n") + 1 if isinstance(position, int) else None
        raise ConfigError(f"YAML syntax error: {str(exc).splitlines()[0]}", file=path, line=line) from None
    if node is None:
        return None, LineIndex(1)
    builder = _Builder(yaml, path)
    builder.index.lines[()] = node.start_mark.line + 1
    try:
        data = builder.build(node, ())
    except RecursionError:
        raise ConfigError("the document is nested too deeply", file=path) from None
    if builder.duplicates:
        raise ConfigError.combine(builder.duplicates)
    return data, builder.index


def line_of(node: LineIndex | None, loc: Sequence[object]) -> int | None:
    """1-based line of the YAML key or item at ``loc`` (keys and indices), or of its nearest parent."""
    return node.line(loc) if node is not None else None


def unique_entries(items: Sequence[object], key: str, kind: str, build, *, file: Path, node: LineIndex | None,
                   seen: dict, errors: ErrorCollector) -> list[tuple[object, tuple]]:
    """The entries of the list under ``key`` of one file, each built by ``build(item, loc)`` (an
    object with an ``id``), with their locations: a non-mapping, a ``ConfigError`` of ``build``
    or an id already in ``seen`` (id -> (file, line), shared between the files) goes to ``errors``."""
    out = []
    for k, item in enumerate(items):
        loc = (key, k)
        if not isinstance(item, dict):
            errors.add(ConfigError(f"{'an' if kind[0] in 'aeiou' else 'a'} {kind} must be a mapping", file=file,
                                   line=line_of(node, loc)))
            continue
        try:
            obj = build(item, loc)
        except ConfigError as exc:
            errors.add(exc)
            continue
        if obj.id in seen:
            first_file, first_line = seen[obj.id]
            errors.add(ConfigError(f"duplicate {kind} id (first defined in {first_file}:{first_line})",
                                   file=file, line=line_of(node, loc + ("id",)), item_id=obj.id, field="id"))
            continue
        seen[obj.id] = (file, line_of(node, loc + ("id",)))
        out.append((obj, loc))
    return out


def _model_at(model: type[BaseModel], loc: Sequence[object]) -> type[BaseModel] | None:
    """The pydantic model class that owns the field at ``loc`` (for "did you mean" suggestions)."""
    current: object = model
    for key in loc:
        if isinstance(key, int):
            continue
        if not (isinstance(current, type) and issubclass(current, BaseModel)):
            return None
        field = current.model_fields.get(str(key))
        if field is None:
            return None
        current = _unwrap(field.annotation)
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def _unwrap(tp: object) -> object:
    """The model class inside ``X | None``, ``list[X]`` or ``dict[str, X]`` annotations."""
    for arg in getattr(tp, "__args__", ()) or ():
        inner = _unwrap(arg)
        if isinstance(inner, type) and issubclass(inner, BaseModel):
            return inner
    return tp


def suggest(name: str, options: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` for the closest option, or an empty string."""
    close = difflib.get_close_matches(str(name), [str(o) for o in options], n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


_TEXT_ERRORS = {"string_type", "literal_error", "enum", "string_pattern_mismatch"}


def _field_loc(loc: Sequence[object], data: object, missing: bool) -> list[object]:
    """The keys and indices of a pydantic error location that exist in the input ``data``.

    pydantic adds parts naming a union member or a validator (``'str'``, ``'function-after[...]'``,
    ``'[key]'``); they are not in the data and are dropped. A missing field keeps its name.
    """
    out: list[object] = []
    current = data
    for n, part in enumerate(loc):
        if isinstance(current, dict) and _has_key(current, part):
            out.append(part)
            current = current[part]
        elif isinstance(current, (list, tuple)) and isinstance(part, int) and 0 <= part < len(current):
            out.append(part)
            current = current[part]
        elif missing and n == len(loc) - 1:
            out.append(part)
    return out


def _has_key(d: dict, key: object) -> bool:
    try:
        return key in d
    except TypeError:
        return False


def validation_errors(model: type[BaseModel], exc: ValidationError, data: object, *, file: Path,
                      node: LineIndex | None, item_id: str | None,
                      base_loc: Sequence[object] = ()) -> list[ConfigError]:
    """Every error of a pydantic :class:`ValidationError` on ``data`` as a :class:`ConfigError` at its own line.

    Errors on the same field (one per member of a union) are merged into one.
    """
    merged: dict[tuple, list[str]] = {}
    for err in exc.errors():
        loc = _field_loc(err["loc"], data, err["type"] == "missing")
        if err["type"] == "extra_forbidden" and loc:
            owner = _model_at(model, loc[:-1])
            options = owner.model_fields.keys() if owner is not None else ()
            msg = f"unknown field{suggest(str(loc[-1]), options)}"
        else:
            msg = err["msg"].removeprefix("Value error, ").removeprefix("Assertion failed, ")
            full = tuple(base_loc) + tuple(loc)
            if err["type"] in _TEXT_ERRORS and isinstance(err.get("input"), bool) and node is not None:
                text = node.bool_text.get(full, str(err["input"]).lower())
                msg += f" (YAML reads {text} as a boolean; write '{text}' in quotes to give the text)"
        msgs = merged.setdefault(tuple(loc), [])
        if msg not in msgs:
            msgs.append(msg)
    return [ConfigError(" / ".join(msgs), file=file, line=line_of(node, list(base_loc) + list(loc)),
                        item_id=item_id, field=_dotted(loc) or None) for loc, msgs in merged.items()]


def validate(model: type[BaseModel], data: object, *, file: Path, node: LineIndex | None,
             item_id: str | None, base_loc: Sequence[object] = ()):
    """Validate ``data`` against ``model``; raise every error as one :class:`ConfigError` (file, line, id, field)."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        errors = validation_errors(model, exc, data, file=file, node=node, item_id=item_id, base_loc=base_loc)
        raise ConfigError.combine(errors) from None
