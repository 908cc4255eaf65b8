"""Bad input: each mistake is a one-line error naming file, line, id and field; exit code 2; and no
report (not even a partial one) is left behind. Nothing is simulated: errors are found at load."""

import re
import textwrap
from pathlib import Path

import pytest

from gnbverify.cli import main

SCENARIO = """\
id: s1
epoch: 2024-03-20T00:00:00
duration: 20 min
flight_software: {initial_mode: acquire}
targets:
  - name: Alpha Circini
sweep:
  seed: 1
  monte_carlo:
    cases: {quick: 2, full: 3}
    dispersions:
      - {path: initial.rate, distribution: uniform_on_sphere, magnitude: 0.1 deg/s}
"""

REQUIREMENT = """\
requirements:
  - id: T-PNT-001
    text: Pointing shall be better than 1 deg.
    level: shall
    source: test
    method: analysis
    check: pointing_error
    params: {statistic: max}
    threshold: 1 deg
    scenarios: [s1]
"""


def setup(tmp_path, requirement=REQUIREMENT, scenario=SCENARIO):
    (tmp_path / "req").mkdir()
    (tmp_path / "scen").mkdir()
    (tmp_path / "req" / "r.yaml").write_text(textwrap.dedent(requirement))
    (tmp_path / "scen" / "s.yaml").write_text(textwrap.dedent(scenario))
    return ["run", str(tmp_path / "req"), "--scenarios", str(tmp_path / "scen"), "--out", str(tmp_path / "out"),
            "--quiet", "--workers", "1"]


CASES = [
    # (what, requirement edit, scenario edit, expected file, line, id, field, message)
    ("YAML syntax error", ("    level: shall\n", "    level: [shall\n"), None, "r.yaml", 5, None, None,
     "YAML syntax error"),
    ("unknown field with a suggestion", ("    threshold: 1 deg\n", "    threshhold: 1 deg\n"), None, "r.yaml", 9,
     "T-PNT-001", "threshhold", r"unknown field \(did you mean 'threshold'\?\)"),
    ("a unit that does not fit the metric", ("    check: pointing_error\n    params: {statistic: max}\n    threshold: 1 deg\n",
                                            "    check: continuous_window\n    params: {pointing_bound: 1 deg}\n"
                                            "    threshold: 10 arcsec\n"), None,
     "r.yaml", 9, "T-PNT-001", "threshold", "'10 arcsec' is not a time"),
    ("unknown check kind", ("check: pointing_error", "check: pointing_eror"), None, "r.yaml", 7, "T-PNT-001", "check",
     r"unknown check kind 'pointing_eror' \(did you mean 'pointing_error'\?\)"),
    ("undefined scenario", ("scenarios: [s1]", "scenarios: [s2]"), None, "r.yaml", 10, "T-PNT-001", "scenarios",
     r"scenario 's2' is not defined"),
    ("unknown check parameter", ("{statistic: max}", "{statistic: max, windw: 1 min}"), None, "r.yaml", 8,
     "T-PNT-001", "params.windw", "unknown field"),
    ("unknown target name in a check", ("    check: pointing_error\n    params: {statistic: max}\n    threshold: 1 deg\n",
                                        "    check: continuous_window\n    params: {pointing_bound: 1 deg, target: Vega}\n"
                                        "    threshold: 15 min\n"), None, "r.yaml", 8, "T-PNT-001", "params.target",
     "unknown target name 'Vega'"),
    ("negative case count", None, ("{quick: 2, full: 3}", "{quick: -2, full: 3}"), "s.yaml", 10, "s1",
     "sweep.monte_carlo.cases", "at least 1"),
    ("unknown target name in a scenario", None, ("name: Alpha Circini", "name: Alpha Circinus"), "s.yaml", 6, "s1",
     "targets.0", "unknown target name 'Alpha Circinus'"),
    ("unknown dispersion path", None, ("path: initial.rate", "path: initial.rates"), "s.yaml", 12, "s1",
     "sweep.monte_carlo.dispersions.0.path", r"did you mean 'rate'"),
    ("a start on a planned candidate", None,
     ("targets:\n  - name: Alpha Circini\n", "schedule: planned\ntargets:\n  - name: Alpha Circini\n    start: 5 min\n"),
     "s.yaml", 8, "s1", "targets.0.start", "the planner chooses when each slot starts: drop start"),
    ("planner options with a fixed schedule", None, ("targets:\n", "planner: {min_window: 10 min}\ntargets:\n"),
     "s.yaml", 5, "s1", "planner", "planner options apply only with schedule: planned"),
    ("a later fixed target without its start", None,
     ("  - name: Alpha Circini\n", "  - name: Alpha Circini\n  - name: Tania Australis\n"), "s.yaml", 7, "s1",
     "targets.1", "every target after the first needs its start"),
    ("fixed targets out of order", None,
     ("  - name: Alpha Circini\n", "  - {name: Alpha Circini, start: 5 min}\n  - {name: Tania Australis, start: 5 min}\n"),
     "s.yaml", 7, "s1", "targets.1.start", r"300 s is not after targets.0.start \(300 s\)"),
    ("a planner sample step longer than the window", None,
     ("targets:\n", "schedule: planned\nplanner: {min_window: 15 min, sample_step: 20 min}\ntargets:\n"), "s.yaml", 6,
     "s1", "planner.sample_step", r"at most min_window \(900 s\), got 1200 s"),
    ("a planned schedule without a slew-rate limit", None,
     ("{initial_mode: acquire}\ntargets:\n", "{initial_mode: acquire, max_slew_rate: 0 deg/s}\nschedule: planned\ntargets:\n"),
     "s.yaml", 4, "s1", "flight_software.max_slew_rate", "needs a slew-rate limit > 0"),
    ("a candidate listed twice", None,
     ("targets:\n  - name: Alpha Circini\n", "schedule: planned\ntargets:\n  - name: Alpha Circini\n  - name: Alpha Circini\n"),
     "s.yaml", 8, "s1", "targets.1.name", "'Alpha Circini' is listed twice"),
]


@pytest.mark.parametrize(("what", "redit", "sedit", "file", "line", "item", "field", "message"), CASES,
                         ids=[c[0] for c in CASES])
def test_bad_input_is_one_line_exit_2_no_report(tmp_path, capsys, what, redit, sedit, file, line, item, field, message):
    req = REQUIREMENT if redit is None else REQUIREMENT.replace(*redit)
    scen = SCENARIO if sedit is None else SCENARIO.replace(*sedit)
    assert req != REQUIREMENT or scen != SCENARIO
    argv = setup(tmp_path, req, scen)
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert re.search(rf"{file}:{line}: ", err), err
    if item:
        assert f" {item}: " in err, err
    if field:
        assert f"field '{field}'" in err, err
    assert re.search(message, err), err
    out = tmp_path / "out"
    assert not out.exists() or not any(out.iterdir())


def test_usage_errors_exit_2(tmp_path, capsys):
    argv = setup(tmp_path)
    assert main(argv + ["--case", "s1"]) == 2
    assert "SCENARIO/INDEX" in capsys.readouterr().err
    assert main(argv + ["--case", "s1/2"]) == 2
    assert "out of range" in capsys.readouterr().err
    assert main(argv + ["--only", "T-PNT-01"]) == 2
    assert "did you mean 'T-PNT-001'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(argv + ["--profile", "huge"])
    assert exc.value.code == 2
    assert not (tmp_path / "out").exists()


def test_validate_and_list_run_nothing(tmp_path, capsys):
    argv = setup(tmp_path)
    base = [argv[1], "--scenarios", argv[3]]
    assert main(["validate", *base]) == 0
    assert "OK: 1 requirements, 1 scenarios, 2 quick / 3 full cases" in capsys.readouterr().out
    assert main(["list", *base]) == 0
    assert "T-PNT-001" in capsys.readouterr().out
    (tmp_path / "scen" / "s.yaml").write_text(SCENARIO.replace("20 min", "20 arcsec"))
    assert main(["validate", *base]) == 2
    assert "field 'duration'" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


# ---------------------------------------------------------------- strict configuration (issue 12)


def _errors(capsys) -> list[str]:
    """The CLI's error lines (one per configuration error)."""
    lines = capsys.readouterr().err.strip().splitlines()
    assert all(line.startswith("gnbverify: error: ") for line in lines), lines
    return [line.removeprefix("gnbverify: error: ") for line in lines]


def test_duplicate_key_is_an_error_naming_both_lines(tmp_path, capsys):
    """pyyaml kept the last of two keys silently (threshold 2 deg here); YAML forbids duplicates."""
    req = REQUIREMENT.replace("    threshold: 1 deg\n", "    threshold: 1 deg\n    threshold: 2 deg\n")
    assert main(setup(tmp_path, req)) == 2
    (err,) = _errors(capsys)
    assert re.search(r"r\.yaml:10: field 'requirements\.0\.threshold': duplicate key 'threshold' \(first at line 9\)",
                     err), err


def test_yaml_1_2_off_is_text_and_a_boolean_says_how_to_quote_it(tmp_path, capsys):
    from gnbverify.config.scenario import load_scenario_file

    argv = setup(tmp_path, scenario=SCENARIO.replace("{initial_mode: acquire}",
                                                     "{initial_mode: acquire, desaturation: off}"))
    (sc,) = load_scenario_file(tmp_path / "scen" / "s.yaml")
    assert sc.flight_software.desaturation == "off"  # YAML 1.1 (pyyaml) read False
    (tmp_path / "scen" / "s.yaml").write_text(SCENARIO.replace("{initial_mode: acquire}",
                                                               "{initial_mode: acquire, desaturation: false}"))
    assert main(argv) == 2
    (err,) = _errors(capsys)
    assert "s.yaml:4: s1: field 'flight_software.desaturation'" in err
    assert "YAML reads false as a boolean; write 'false' in quotes" in err


def test_every_error_of_every_file_is_reported_at_once(tmp_path, capsys):
    """Two mistakes in one requirement, one in a second, two in the scenario: five lines, in file
    and line order, each with its file and line; exit 2, no report."""
    second = REQUIREMENT.split("\n", 1)[1].replace("T-PNT-001", "T-PNT-002").replace("level: shall", "level: must")
    req = REQUIREMENT.replace("method: analysis", "method: guess").replace("threshold: 1 deg", "threshold: 1 parsec")
    scen = SCENARIO.replace("duration: 20 min", "duration: -20 min").replace("name: Alpha Circini", "name: Vega")
    argv = setup(tmp_path, req + second, scen)
    assert main(argv) == 2
    errs = _errors(capsys)
    assert len(errs) == 5, errs
    expected = [("s.yaml:3: s1: field 'duration'", "duration must be positive"),
                ("s.yaml:6: s1: field 'targets.0'", "unknown target name 'Vega'"),
                ("r.yaml:6: T-PNT-001: field 'method'", "Input should be"),
                ("r.yaml:9: T-PNT-001: field 'threshold'", "'1 parsec' is not an angle"),
                ("r.yaml:13: T-PNT-002: field 'level'", "Input should be 'shall' or 'should'")]
    for err, (where, what) in zip(errs, expected):
        assert where in err and what in err, (err, where, what)
    assert not (tmp_path / "out").exists()


def test_duplicate_scenario_id_names_both_files_and_lines(tmp_path, capsys):
    argv = setup(tmp_path)
    (tmp_path / "scen" / "t.yaml").write_text("# a copy\n" + SCENARIO)
    assert main(argv) == 2
    (err,) = _errors(capsys)
    assert re.search(r"t\.yaml:2: s1: field 'id': duplicate scenario id \(first defined in .*s\.yaml:1\)", err), err


def test_duplicate_requirement_id_and_a_non_mapping_entry_are_named_at_their_lines(tmp_path, capsys):
    argv = setup(tmp_path, requirement=REQUIREMENT + "  - just text\n" + REQUIREMENT.split("\n", 1)[1])
    assert main(argv) == 2
    errs = _errors(capsys)
    assert any(re.search(r"r\.yaml:11: a requirement must be a mapping", e) for e in errs), errs
    assert any(re.search(r"r\.yaml:12: T-PNT-001: field 'id': duplicate requirement id \(first defined in .*r\.yaml:2\)",
                         e) for e in errs), errs
    assert not (tmp_path / "out").exists()


def test_config_error_keeps_its_single_error_form():
    from gnbverify.config.errors import ConfigError

    e = ConfigError("must be positive", file="a.yaml", line=3, item_id="s1", field="duration")
    assert str(e) == "a.yaml:3: s1: field 'duration': must be positive" and e.errors == [e]
    both = ConfigError.combine([ConfigError("x", file="b.yaml", line=9), e, ConfigError("y", file="b.yaml", line=2)])
    assert str(both).splitlines() == ["b.yaml:2: y", "b.yaml:9: x", str(e)]


def _brite_tle_with_mean_motion(rev_per_day: float) -> tuple[str, str]:
    """The shipped BRITE TLE (tests/data/orbit_brite_tles.txt) with its mean motion replaced."""
    from gnbverify.orbit.tle import tle_checksum

    rows = [ln for ln in (Path(__file__).parent / "data" / "orbit_brite_tles.txt").read_text().splitlines()
            if ln[:2] in ("1 ", "2 ")]
    l1, l2 = rows[0], rows[1]
    l2 = l2[:52] + f"{rev_per_day:11.8f}" + l2[63:68]
    return l1, l2 + str(tle_checksum(l2))


IMPOSSIBLE = [
    # (what, scenario edit, field, expected message)
    ("inertia not positive definite", "spacecraft: {inertia_kg_m2: [[0.05, 0, 0], [0, -0.01, 0], [0, 0, 0.05]]}\n",
     "spacecraft.inertia_kg_m2", "positive definite"),
    ("inertia violating the triangle inequality", "spacecraft: {inertia_kg_m2: [[0.01, 0, 0], [0, 0.01, 0], "
     "[0, 0, 0.05]]}\n", "spacecraft.inertia_kg_m2", "triangle inequality"),
    ("eccentricity 1", "orbit: {eccentricity: 1.0}\n", "orbit.eccentricity", r"\[0, 1\)"),
    ("perigee below the surface (period)", "orbit: {period: 85 min}\n", "orbit", "below the surface"),
    ("perigee below the surface (eccentricity)", "orbit: {eccentricity: 0.2}\n", "orbit", "below the surface"),
    ("perigee below the surface (TLE)", "orbit: {tle: ['%s', '%s']}\n" % _brite_tle_with_mean_motion(17.2),
     "orbit", "from the TLE and eccentricity\\) is below the surface"),
    ("apogee beyond the Hill sphere", "orbit: {period: 300 day}\n", "orbit", "Hill sphere"),
    ("zero truth step", "steps: {truth: 0 s}\n", "steps", "steps.truth must be positive"),
    ("negative log step", "steps: {log: -10 s}\n", "steps", "steps.log must be positive"),
    ("non-finite duration", None, "duration", "not a finite quantity"),
    ("reflectivities above 1", "spacecraft: {specular_reflectivity: 0.7, diffuse_reflectivity: 0.5}\n",
     "spacecraft", "sum to at most 1"),
    ("too many cases", None, "sweep.monte_carlo.cases", "above the maximum of 100,000"),
    ("an epoch spread beyond any date", None, "sweep.monte_carlo.dispersions.0", "half_width is at most 100 years"),
]


@pytest.mark.parametrize(("what", "edit", "field", "message"), IMPOSSIBLE, ids=[c[0] for c in IMPOSSIBLE])
def test_physically_impossible_inputs_are_refused(tmp_path, capsys, what, edit, field, message):
    if what == "non-finite duration":
        scen = SCENARIO.replace("duration: 20 min", "duration: inf min")
    elif what == "too many cases":
        scen = SCENARIO.replace("{quick: 2, full: 3}", "{quick: 2, full: 100001}")
    elif what == "an epoch spread beyond any date":  # found by the fuzz test: it overflowed the date
        scen = SCENARIO.replace("      - {path: initial.rate,", "      - {path: epoch, distribution: uniform, half_width: 1e300 day}\n"
                                "      - {path: initial.rate,")
    else:
        scen = SCENARIO.replace("targets:\n", edit + "targets:\n")
    assert main(setup(tmp_path, scenario=scen)) == 2
    (err,) = _errors(capsys)
    assert f" s1: field '{field}': " in err and re.search(message, err), err


def test_the_shipped_tle_and_inertia_are_accepted(tmp_path, capsys):
    """The refusals above are not over-eager: the paper's TLE mean motion and the GNB inertia pass."""
    scen = SCENARIO.replace("targets:\n", "orbit: {tle: ['%s', '%s']}\ntargets:\n" % _brite_tle_with_mean_motion(
        14.66693828))
    argv = setup(tmp_path, scenario=scen)
    assert main(["validate", argv[1], "--scenarios", argv[3]]) == 0, capsys.readouterr().err


def test_case_count_over_the_maximum_counts_grid_points(tmp_path, capsys):
    scen = SCENARIO.replace("  monte_carlo:\n", "  grid:\n    models.eclipse: [cylindrical, conical]\n  monte_carlo:\n")
    scen = scen.replace("{quick: 2, full: 3}", "{quick: 2, full: 50001}")
    assert main(setup(tmp_path, scenario=scen)) == 2
    (err,) = _errors(capsys)
    assert "100,002 cases in profile 'full' (2 grid points)" in err, err


def test_bad_grid_value_is_reported_at_its_own_line(tmp_path, capsys):
    """A grid value is validated when its cases are built; the error points at the value's line
    in the grid and names it (issue 14), once however many cases use it."""
    scen = SCENARIO.replace("  monte_carlo:\n", "  grid:\n    models.eclipse:\n      - conical\n      - cylinder\n"
                                                "  monte_carlo:\n")
    assert main(setup(tmp_path, scenario=scen)) == 2
    (err,) = _errors(capsys)
    assert re.search(r"s\.yaml:12: s1: field 'models\.eclipse': grid value 1 of models\.eclipse \('cylinder'\): "
                     r"Input should be 'cylindrical' or 'conical'", err), err


def test_raw_scenario_data_is_plain_python(tmp_path):
    """Sweeps deep-copy the raw mapping per case: it must be plain dicts, lists and scalars."""
    from gnbverify.execution.scenarios import load_scenarios

    setup(tmp_path)
    raw = load_scenarios([tmp_path / "scen"])["s1"].raw

    def plain(x):
        if isinstance(x, dict):
            return type(x) is dict and all(plain(v) for v in x.values())
        if isinstance(x, list):
            return type(x) is list and all(plain(v) for v in x)
        return type(x) in (str, int, float, bool, type(None)) or type(x).__module__ == "datetime"

    assert plain(raw)
