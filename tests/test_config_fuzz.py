"""Fuzzing the configuration loader with mutations of the shipped files: never a traceback.

Each example takes one shipped requirement or scenario file and applies one mutation: delete a
key, change a value's type, duplicate a key (same or different value), put a wrong or unknown
unit on a quantity, put an out-of-range magnitude (zero, negative, huge, tiny, NaN, infinite) on
a number, mangle the indentation (or insert a tab), rename a key, truncate the file, or insert
random text, or set any numeric field of the scenario schema (present in the file or not) to
such a magnitude. The mutated file is then loaded as ``gnbverify validate`` loads it, in-process and
without simulating anything: requirements against the shipped scenarios (the assumption register
against the shipped requirements); scenarios with their first quick-profile cases and the last
full-profile case built (drawn, written in, validated).

The outcome must be a valid configuration or a :class:`ConfigError` (what the CLI turns into
exit code 2) whose every error names its file and line; any other exception fails the test with
its traceback. 1,000 examples; about 30-60 s on the 2-core CI machine.
"""

from __future__ import annotations

import copy
import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st
from ruamel.yaml import YAML

from gnbverify.config.errors import ConfigError, load_yaml
from gnbverify.checks.assumptions import load_register
from gnbverify.checks.requirement import is_register, load_requirements
from gnbverify.config.sweep import numeric_paths
from gnbverify.config.units import SI_UNITS
from gnbverify.execution.plan import case_count, make_case
from gnbverify.execution.scenarios import load_scenarios

ROOT = Path(__file__).resolve().parents[1]
REQUIREMENT_FILES = sorted((ROOT / "requirements").glob("*.yaml"))
SCENARIO_FILES = sorted((ROOT / "scenarios").rglob("*.yaml"))
FILES = [("requirements", f) for f in REQUIREMENT_FILES] + [("scenarios", f) for f in SCENARIO_FILES]
QUANTITY = re.compile(r"^\s*([-+]?[0-9.]+(?:e[-+]?\d+)?)\s+(\S.*)$")
KEY_LINE = re.compile(r"^(\s*)(- )?([A-Za-z_][\w.]*)\s*:")

SHIPPED_SCENARIOS = {k: s.scenario for k, s in load_scenarios([ROOT / "scenarios"]).items()}
SHIPPED_REQUIREMENTS = load_requirements([ROOT / "requirements"], SHIPPED_SCENARIOS)
PARSED = {f: load_yaml(f) for _, f in FILES}
NUMERIC_FIELDS = numeric_paths()


def _dump(data: object) -> str:
    import io

    buf = io.StringIO()
    YAML(typ="safe", pure=True).dump(data, buf)
    return buf.getvalue()


def _locations(path: Path) -> list[tuple]:
    """Every key and item location of a shipped file, in a stable order."""
    return sorted((loc for loc in PARSED[path][1].lines if loc), key=repr)


def _parent_and_key(data: object, loc: tuple) -> tuple[object, object]:
    node = data
    for part in loc[:-1]:
        node = node[part]
    return node, loc[-1]


any_value = st.one_of(
    st.none(), st.booleans(), st.integers(-10**12, 10**12),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
    st.lists(st.integers(-3, 3), max_size=4), st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
)
magnitudes = st.sampled_from(["0", "-1", "-1e300", "1e300", "1e-300", "1e9", "nan", "inf", "-inf", "1e-12"])
units = st.one_of(st.sampled_from(["furlong", "deg/s", "kg", "s", "m", "A m^2", "mNms", "rad", "", "1/0", "deg deg",
                                   "K", "arcsec/s**2"]), st.text(max_size=6))


@st.composite
def mutated_text(draw) -> tuple[str, str, str]:
    """``(kind, file name, mutated YAML text)`` for one shipped file and one mutation."""
    kind, path = draw(st.sampled_from(FILES))
    text = path.read_text(encoding="utf-8")
    data = copy.deepcopy(PARSED[path][0])
    locs = _locations(path)
    lines = text.splitlines(keepends=True)
    how = draw(st.sampled_from(["delete key", "change type", "duplicate key", "bad unit", "out of range",
                                "indentation", "rename key", "truncate", "insert text"]
                               + ["set field"] * (4 if kind == "scenarios" else 0)))
    if how == "set field" and isinstance(data, dict):
        spec = draw(st.sampled_from(NUMERIC_FIELDS))
        magnitude = draw(magnitudes)
        value = float(magnitude) if spec.kind == "dimensionless" else f"{magnitude} {SI_UNITS[spec.kind]}"
        if spec.shape:
            value = [value] * (spec.shape[0] if spec.shape[0] > 0 else 3)
            if len(spec.shape) == 2:
                value = [value] * 3
        node = data
        *head, last = spec.path.split(".")
        for part in head:
            if not isinstance(node.get(part), dict):
                node[part] = {}
            node = node[part]
        node[last] = value
        return kind, path.name, _dump(data)
    if how == "delete key":
        parent, key = _parent_and_key(data, draw(st.sampled_from(locs)))
        del parent[key]
        return kind, path.name, _dump(data)
    if how == "change type":
        parent, key = _parent_and_key(data, draw(st.sampled_from(locs)))
        parent[key] = draw(any_value)
        return kind, path.name, _dump(data)
    if how in ("bad unit", "out of range"):
        candidates = [loc for loc in locs if isinstance(_parent_and_key(data, loc)[0][loc[-1]], (str, int, float))
                      and not isinstance(_parent_and_key(data, loc)[0][loc[-1]], bool)]
        parent, key = _parent_and_key(data, draw(st.sampled_from(candidates)))
        value = parent[key]
        match = QUANTITY.match(value) if isinstance(value, str) else None
        if how == "bad unit":
            parent[key] = f"{match.group(1) if match else value} {draw(units)}"
        elif match:
            parent[key] = f"{draw(magnitudes)} {match.group(2)}"
        else:
            parent[key] = float(draw(magnitudes))
        return kind, path.name, _dump(data)
    if how == "duplicate key":
        keyed = [k for k, line in enumerate(lines) if KEY_LINE.match(line)]
        k = draw(st.sampled_from(keyed))
        indent, dash, _ = KEY_LINE.match(lines[k]).groups()
        copy_line = lines[k].replace("- ", "  ", 1) if dash else lines[k]
        if draw(st.booleans()):
            copy_line = copy_line.split(":", 1)[0] + ": " + str(draw(any_value)) + "\n"
        lines.insert(k + 1, copy_line if copy_line.endswith("\n") else copy_line + "\n")
        return kind, path.name, "".join(lines)
    if how == "indentation":
        k = draw(st.integers(0, len(lines) - 1))
        change = draw(st.sampled_from(["+1", "+2", "+4", "-1", "-2", "tab"]))
        line = lines[k]
        if change == "tab":
            lines[k] = "\t" + line
        elif change.startswith("+"):
            lines[k] = " " * int(change[1:]) + line
        else:
            lines[k] = line[min(int(change[1:]), len(line) - len(line.lstrip(" "))):]
        return kind, path.name, "".join(lines)
    if how == "rename key":
        parent, key = _parent_and_key(data, draw(st.sampled_from([loc for loc in locs if isinstance(loc[-1], str)])))
        new = draw(st.one_of(st.text(min_size=1, max_size=10), st.just(str(key)[:-1] or "x")))
        if new not in parent:
            parent[new] = parent.pop(key)
        return kind, path.name, _dump(data)
    if how == "truncate":
        return kind, path.name, text[: draw(st.integers(0, len(text)))]
    at = draw(st.integers(0, len(text)))
    return kind, path.name, text[:at] + draw(st.text(max_size=10)) + text[at:]


def _load(kind: str, path: Path) -> None:
    """Load ``path`` as ``gnbverify validate`` would (requirements, or scenarios and their cases)."""
    if kind == "requirements":
        load_requirements([path], SHIPPED_SCENARIOS)
        if is_register(load_yaml(path)[0]):  # the assumption register, against the shipped requirements
            load_register([path], SHIPPED_REQUIREMENTS)
        return
    for source in load_scenarios([path]).values():
        for i in range(min(2, case_count(source.scenario, "quick"))):
            make_case(source, i, "quick")
        make_case(source, case_count(source.scenario, "full") - 1, "full")


@pytest.fixture(scope="module")
def workdir(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(mutated_text())
def test_mutated_shipped_files_give_a_config_error_or_a_valid_configuration(workdir, mutation):
    kind, name, text = mutation
    path = workdir / name
    path.write_text(text, encoding="utf-8")
    try:
        _load(kind, path)
    except ConfigError as exc:
        assert exc.errors
        for e in exc.errors:
            assert e.file is not None and e.line is not None, str(e)
            assert e.message and "\n" not in str(e), str(e)
