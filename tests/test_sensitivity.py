"""The assumption register and the sensitivity profile (issue 9).

Register: each mistake is a configuration error naming the file, the line, the entry and the
field. Profile: a run on the tiny scenario (tests/data/harness_scenarios, 3 cases of 20 min) with
a two-entry register (tests/data/harness_sensitivity): a threshold whose range crosses the
measured pointing error must flip the loose requirement, at exactly the worst case's metric;
the camera's Sun exclusion, which decides only whether a target can be imaged, must leave every
pointing metric bit-identical (the variants reuse the nominal cases' seeds) and flip nothing.
"""

import json
import re
import textwrap
from html.parser import HTMLParser
from pathlib import Path

import pandas as pd
import pytest

from gnbverify.cli import main
from gnbverify.config.errors import ConfigError
from gnbverify.execution.harness import LIFETIME_LEFT_OUT, RunConfig, prepare

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
TINY_REQ = DATA / "harness_requirements"
TINY_SCEN = DATA / "harness_scenarios"
TINY_REGISTER = DATA / "harness_sensitivity"

ENTRY = """\
assumptions:
  - id: A-TEST-CAM
    name: camera Sun exclusion
    path: camera_sun_exclusion
    value: 30 deg
    range: [20 deg, 45 deg]
    basis: design_choice
    source: test
    rationale: test
"""


def _register(tmp_path, text: str) -> Path:
    path = tmp_path / "assumptions.yaml"
    path.write_text(textwrap.dedent(text))
    return path


def _errors(tmp_path, text: str) -> list[ConfigError]:
    """The errors of a register on the tiny requirements (load and plan, as `run --profile sensitivity`)."""
    path = _register(tmp_path, text)
    with pytest.raises(ConfigError) as exc:
        prepare(RunConfig((str(TINY_REQ), str(path)), (str(TINY_SCEN),), profile="sensitivity"))
    return exc.value.errors


BAD = [
    # (what, replace in ENTRY, line, field, message)
    ("unknown path with a suggestion", ("path: camera_sun_exclusion", "path: sensors.star_tracker.fovv"), 4, "path",
     r"has no field 'fovv' \(did you mean 'fov'\?\)"),
    ("a range whose units do not fit the field", ("range: [20 deg, 45 deg]", "range: [20 km, 45 deg]"), 6, "range",
     r"range low: '20 km' is not an angle"),
    ("a value outside its own range", ("value: 30 deg", "value: 50 deg"), 5, "value",
     r"the value 50 deg lies outside its own range \[20 deg, 45 deg\]"),
    ("a value the scenarios do not use", ("value: 30 deg", "value: 25 deg"), 5, "value",
     r"not scenario tiny_track's camera_sun_exclusion"),
    ("a range on a choice", ("path: camera_sun_exclusion", "path: flight_software.desired_attitude"), 6, "range",
     r"takes no real number .*give alternatives"),
    ("a field the sweep draws whatever its value", ("path: camera_sun_exclusion\n    value: 30 deg\n    range: [20 deg, 45 deg]",
                                                   "path: initial.quaternion\n    value: [0, 0, 0, 1]\n"
                                                   "    range: [[0, 0, 0, 1], [0, 0, 1, 1]]"), 4, "path",
     r"disperses 'initial.quaternion' independently of its value"),
    ("an unknown requirement it affects", ("rationale: test\n", "rationale: test\n    requirements: [TEST-PNT-LOSE]\n"),
     10, "requirements", r"unknown requirement 'TEST-PNT-LOSE' \(did you mean 'TEST-PNT-LOOSE'\?\)"),
    ("a requirement threshold it misstates", ("path: camera_sun_exclusion\n    value: 30 deg\n    range: [20 deg, 45 deg]",
                                             "requirement: TEST-PNT-LOOSE\n    path: threshold\n    value: 170 deg\n"
                                             "    range: [1 deg, 180 deg]"), 6, "value",
     r"the register's value 170 deg is not TEST-PNT-LOOSE's threshold \(180 deg\)"),
    ("a threshold in the wrong unit", ("path: camera_sun_exclusion\n    value: 30 deg\n    range: [20 deg, 45 deg]",
                                      "requirement: TEST-PNT-LOOSE\n    path: threshold\n    value: 180 deg\n"
                                      "    range: [1 h, 180 deg]"), 7, "range", r"range low: '1 h' is not an angle"),
    ("unknown check parameter", ("path: camera_sun_exclusion\n    value: 30 deg\n    range: [20 deg, 45 deg]",
                                 "requirement: TEST-PNT-LOOSE\n    path: params.windw\n    value: 15 min\n"
                                 "    range: [1 min, 60 min]"), 5, "path", r"has no parameter 'windw' \(did you mean 'window'"),
    ("unknown register field", ("basis: design_choice", "basis: design_choice\n    sorce: x"), 8, "sorce",
     r"unknown field \(did you mean 'source'\?\)"),
]


@pytest.mark.parametrize(("what", "edit", "line", "field", "message"), BAD, ids=[b[0] for b in BAD])
def test_register_errors_name_file_line_entry_and_field(tmp_path, what, edit, line, field, message):
    text = ENTRY.replace(*edit)
    assert text != ENTRY
    errors = _errors(tmp_path, text)
    assert len(errors) == 1, [str(e) for e in errors]
    e = errors[0]
    assert Path(e.file).name == "assumptions.yaml" and e.line == line, str(e)
    assert e.item_id == "A-TEST-CAM" and e.field == field, str(e)
    assert re.search(message, e.message), str(e)


def test_register_errors_exit_2_and_every_error_is_reported(tmp_path, capsys):
    second = ENTRY.split("\n", 1)[1].replace("A-TEST-CAM", "A-TEST-CAM2").replace("value: 30 deg", "value: 50 deg")
    path = _register(tmp_path, ENTRY.replace("range: [20 deg, 45 deg]", "range: [20 km, 45 deg]") + second)
    code = main(["run", str(TINY_REQ), str(path), "--scenarios", str(TINY_SCEN), "--profile", "sensitivity",
                 "--out", str(tmp_path / "out"), "--quiet"])
    assert code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 2, lines
    assert "assumptions.yaml:6: A-TEST-CAM: field 'range'" in lines[0], lines
    assert "assumptions.yaml:13: A-TEST-CAM2: field 'value'" in lines[1], lines
    assert not (tmp_path / "out").exists()


def test_the_quick_profile_skips_the_register_and_validate_checks_it(tmp_path, capsys):
    path = _register(tmp_path, ENTRY)
    base = [str(TINY_REQ), str(path), "--scenarios", str(TINY_SCEN)]
    assert main(["validate", *base]) == 0
    out = capsys.readouterr().out
    assert "OK: 2 requirements" in out and "OK: 1 assumptions, 2 variants, 9 sensitivity cases" in out, out
    path.write_text(ENTRY.replace("value: 30 deg", "value: 50 deg"))
    assert main(["validate", *base]) == 2
    assert "field 'value'" in capsys.readouterr().err


def test_the_shipped_register_matches_the_shipped_configuration():
    """Every entry of requirements/assumptions.yaml loads and has variants (its value is the one the
    scenarios or requirements use: the plan checks it), with a source and a plausible range."""
    plan = prepare(RunConfig(("requirements",), ("scenarios",), profile="sensitivity"))
    design = plan.sensitivity
    # the life's own assumptions (its altitude floor) are not varied: the profile leaves the lifetime requirement out
    assert design.unused and all(LIFETIME_LEFT_OUT in why for _, why in design.unused)
    life = {aid for aid, _ in design.unused}
    assert life == {"A-LIFE-ALT"}
    assert {v.assumption.id for v in design.variants} == {a.id for a in design.assumptions} - life
    ids = {a.id for a in design.assumptions}
    for expected in ("A-ST-FOV", "A-ST-SUN", "A-ST-EARTH", "A-ST-MOON", "A-ST-STARTUP", "A-ST-RATE", "A-ST-NOISE",
                     "A-ST-MISALIGN", "A-ST-VMAG", "A-ST-MOUNT", "A-SS-BIAS", "A-MAG-NOISE", "A-MAG-BIAS", "A-MAG-DUTY",
                     "A-SC-DIPOLE", "A-SC-COM", "A-SC-SPEC", "A-SC-DIFF", "A-ENV-DENSITY", "A-CAM-SUN", "A-CAM-LIMB",
                     "A-FSW-ROLL", "A-FSW-POS", "A-REQ-DET-HMAX", "A-REQ-DET-TIME", "A-REQ-RMS-WIN", "A-REQ-OBS-START",
                     "A-REQ-OBS2-WIN"):
        assert expected in ids
    # the start-up time applies only where the tracker starts at power-on
    startup = [v for v in design.variants if v.assumption.id == "A-ST-STARTUP"]
    assert [v.scenarios for v in startup] == [("detumble_mc",)]
    # requirement parameters need no simulation of their own
    assert all(not v.scenarios for v in design.variants if v.assumption.on_requirement)


@pytest.fixture(scope="module")
def tiny_sensitivity(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("sensitivity")
    code = main(["run", str(TINY_REQ), str(TINY_REGISTER), "--scenarios", str(TINY_SCEN), "--profile", "sensitivity",
                 "--out", str(tmp / "out"), "--quiet", "--workers", "1"])
    return code, tmp / "out" / "latest"


def test_threshold_across_the_metric_flips_and_an_observer_value_does_not(tiny_sensitivity):
    code, latest = tiny_sensitivity
    assert code == 1  # the nominal run: TEST-PNT-IMPOSSIBLE fails
    rows = pd.read_csv(latest / "sensitivity.csv")
    loose = rows[rows.requirement == "TEST-PNT-LOOSE"].set_index("variant")
    nominal_worst = loose.loc["nominal", "worst"]
    # the tiny cases start from random attitudes: the largest pointing error is tens of degrees
    assert 1.0 < nominal_worst < 180.0
    assert loose.loc["nominal", "outcome"] == "pass"
    low = loose.loc["A-TEST-LOOSE-BOUND:low"]
    assert low.outcome == "fail" and bool(low.flips) and low.failed == 3  # every case's error exceeds 1 deg
    assert low.flip_at == pytest.approx(nominal_worst, rel=1e-12)  # the exact flip: the worst case's metric
    for end in ("low", "high"):
        for rid in ("TEST-PNT-LOOSE", "TEST-PNT-IMPOSSIBLE"):
            row = rows[(rows.requirement == rid) & (rows.variant == f"A-TEST-CAM-SUN:{end}")].iloc[0]
            assert not row.flips and row.outcome == rows[(rows.requirement == rid) & (rows.variant == "nominal")].iloc[0].outcome
    results = json.loads((latest / "results.json").read_text())
    summary = {s["requirement"]: s for s in results["sensitivity"]["summary"]}
    assert summary["TEST-PNT-LOOSE"]["flips"] == ["A-TEST-LOOSE-BOUND:low"]
    assert summary["TEST-PNT-IMPOSSIBLE"]["flips"] == []
    assert "fails at nominal and at every end" in summary["TEST-PNT-IMPOSSIBLE"]["statement"]
    assert "closest: A-TEST-CAM-SUN:low (20 deg), 3 of 3 cases failing" in summary["TEST-PNT-IMPOSSIBLE"]["statement"]
    # the main table is the nominal run's, not the variants'
    assert list(pd.read_csv(latest / "traceability.csv")["id"]) == ["TEST-PNT-LOOSE", "TEST-PNT-IMPOSSIBLE"]


def test_variants_reuse_the_nominal_seeds_and_carry_their_label(tiny_sensitivity):
    _code, latest = tiny_sensitivity
    records = [json.loads(line) for line in (latest / "cases.jsonl").read_text().splitlines()]
    nominal = {r["index"]: r for r in records if r["variant"] == "nominal"}
    cam = [r for r in records if r["variant"].startswith("A-TEST-CAM-SUN:")]
    assert len(nominal) == 3 and len(cam) == 6
    for r in cam:
        n = nominal[r["index"]]
        assert r["scenario"] == f"tiny_track@{r['variant']}" and r["status"] == "ok"
        assert r["seed"] == n["seed"] and r["drawn"] == n["drawn"]
        assert r["overrides"]["camera_sun_exclusion"] == r["built"]["camera_sun_exclusion"] != \
            n["built"]["camera_sun_exclusion"]
        # the camera's Sun exclusion does not act on the dynamics: the same numbers, to the bit
        label = r["variant"]
        assert r["metrics"][f"TEST-PNT-LOOSE@{label}"] == n["metrics"]["TEST-PNT-LOOSE"]
    # the threshold variant is judged on the nominal cases themselves
    assert all("TEST-PNT-LOOSE@A-TEST-LOOSE-BOUND:low" in n["metrics"] for n in nominal.values())


class _Ids(HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids = []

    def handle_starttag(self, tag, attrs):
        self.ids += [v for k, v in attrs if k == "id"]


def test_the_report_has_the_assumptions_section(tiny_sensitivity):
    _code, latest = tiny_sensitivity
    html = (latest / "traceability.html").read_text()
    parser = _Ids()
    parser.feed(html)
    assert "assumptions" in parser.ids and "assumption-register" in parser.ids
    section = html[html.index('id="assumptions"'):html.index('id="provenance"')]
    assert re.search(r"passes at nominal; fails at A-TEST-LOOSE-BOUND:low \(1 deg; the outcome changes at 1\d\d\.?\d* deg\)",
                     section), section
    assert "fails at nominal and at every end of the 1 assumption(s)" in section
    assert "test register" in section  # the register's source column


def test_a_variant_case_is_reproduced_alone(tiny_sensitivity, tmp_path, capsys):
    _code, latest = tiny_sensitivity
    records = [json.loads(line) for line in (latest / "cases.jsonl").read_text().splitlines()]
    rec = next(r for r in records if r["case"] == "tiny_track@A-TEST-CAM-SUN:high/2")
    assert main(["run", str(TINY_REQ), str(TINY_REGISTER), "--scenarios", str(TINY_SCEN), "--profile", "sensitivity",
                 "--case", rec["case"], "--out", str(tmp_path / "out"), "--workers", "1"]) == 1
    again = json.loads((tmp_path / "out" / "latest" / "cases.jsonl").read_text())
    assert again["metrics"] == rec["metrics"] and again["seed"] == rec["seed"]
