"""Sweeps: path resolution at load time, the dispersion distributions, deterministic case seeds,
and values written into the case's scenario."""

import re
import textwrap

import numpy as np
import pytest

from gnbverify.config.errors import ConfigError
from gnbverify.config.scenario import load_scenario_file
from gnbverify.config.sweep import Dispersion, numeric_paths, resolve_path
from gnbverify.execution.plan import case_count, case_spec, draw, draw_streams, expand, make_case
from gnbverify.execution.scenarios import apply_values, load_scenarios, value_at

BASE = """\
id: s1
epoch: 2024-03-20T00:00:00
duration: 60 s
targets:
  - name: Alpha Circini
"""


def write(tmp_path, sweep: str, name="s.yaml"):
    d = tmp_path / "scen"
    d.mkdir(exist_ok=True)
    (d / name).write_text(BASE + textwrap.dedent(sweep))
    return d


def test_paths_resolve_with_kinds_shapes_and_suggestions():
    assert resolve_path("initial.rate").kind == "angular_rate" and resolve_path("initial.rate").shape == (3,)
    assert resolve_path("targets.0.start").kind == "time"
    assert resolve_path("initial.rate.1").shape == ()
    assert not resolve_path("models.eclipse").real
    with pytest.raises(ValueError, match=r"initial has no field 'rat' \(did you mean 'rate'\?\)"):
        resolve_path("initial.rat")
    paths = {s.path for s in numeric_paths()}
    assert {"spacecraft.mass", "initial.quaternion", "sensors.star_tracker.star_sigma", "orbit.raan"} <= paths


@pytest.mark.parametrize(("sweep", "field", "message"), [
    ("sweep:\n  monte_carlo:\n    cases: {quick: 2, full: 3}\n    dispersions:\n"
     "      - {path: initial.rat, distribution: normal, sigma: 1 deg/s}\n",
     "sweep.monte_carlo.dispersions.0.path", "did you mean 'rate'"),
    ("sweep:\n  monte_carlo:\n    cases: {quick: 2, full: 3}\n    dispersions:\n"
     "      - {path: spacecraft.mass, distribution: normal, sigma: 1 deg}\n",
     "sweep.monte_carlo.dispersions.0.sigma", "is not a mass"),
    ("sweep:\n  monte_carlo:\n    cases: {quick: -1, full: 3}\n",
     "sweep.monte_carlo.cases", "at least 1"),
    ("sweep:\n  monte_carlo:\n    cases: {quick: 2}\n",
     "sweep.monte_carlo.cases", "missing: full"),
    ("sweep:\n  monte_carlo:\n    cases: {quick: 2, full: 3}\n    dispersions:\n"
     "      - {path: spacecraft.mass, distribution: uniform_on_sphere, magnitude: 1 kg}\n",
     "sweep.monte_carlo.dispersions.0", "3-vector"),
    ("sweep:\n  grid:\n    models.eclipsee: [conical]\n", "sweep.grid", "did you mean 'eclipse'"),
])
def test_bad_sweeps_are_load_time_errors_naming_the_field(tmp_path, sweep, field, message):
    d = write(tmp_path, sweep)
    with pytest.raises(ConfigError, match=message) as exc:
        load_scenario_file(d / "s.yaml")
    assert exc.value.field == field and exc.value.item_id == "s1" and exc.value.line is not None


def test_normal_uniform_and_clip_statistics():
    rng = np.random.default_rng(1)
    n = 20000
    d = Dispersion.model_validate({"path": "spacecraft.mass", "distribution": "normal", "sigma": "0.5 kg"})
    x = np.array([draw(d, 7.0, rng) for _ in range(n)])
    # sample mean within 5 standard errors; sample sigma within 3 %
    assert abs(x.mean() - 7.0) < 5 * 0.5 / np.sqrt(n) and x.std() == pytest.approx(0.5, rel=0.03)
    d = Dispersion.model_validate({"path": "spacecraft.mass", "distribution": "normal", "sigma": "0.5 kg",
                                   "clip": ["6.5 kg", None]})
    x = np.array([draw(d, 7.0, rng) for _ in range(n)])
    assert x.min() == 6.5 and np.mean(x == 6.5) == pytest.approx(0.1587, abs=0.01)  # P(z < -1)
    d = Dispersion.model_validate({"path": "orbit.raan", "distribution": "uniform", "low": "0 deg", "high": "360 deg"})
    x = np.array([draw(d, 0.0, rng) for _ in range(n)])
    assert 0 <= x.min() and x.max() < 2 * np.pi and x.mean() == pytest.approx(np.pi, rel=0.02)
    d = Dispersion.model_validate({"path": "spacecraft.com_offset", "distribution": "uniform", "half_width": "1 mm"})
    x = np.array([draw(d, (0.002, -0.001, 0.003), rng) for _ in range(2000)])
    assert np.all(np.abs(x - [0.002, -0.001, 0.003]) <= 0.001)


def test_uniform_on_sphere_and_uniform_rotation():
    rng = np.random.default_rng(2)
    n = 20000
    d = Dispersion.model_validate({"path": "initial.rate", "distribution": "uniform_on_sphere",
                                   "magnitude": ["30 deg/s", "60 deg/s"]})
    w = np.array([draw(d, (0.0, 0.0, 0.0), rng) for _ in range(n)])
    mag = np.linalg.norm(w, axis=1)
    assert np.radians(30) <= mag.min() and mag.max() <= np.radians(60)
    u = w / mag[:, None]
    # uniform directions: zero mean, each component's second moment 1/3 (standard error ~0.003)
    assert np.all(np.abs(u.mean(0)) < 0.02) and np.allclose((u**2).mean(0), 1 / 3, atol=0.01)
    d = Dispersion.model_validate({"path": "initial.quaternion", "distribution": "uniform_rotation"})
    q = np.array([draw(d, (0, 0, 0, 1), rng) for _ in range(n)])
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0)
    # Haar measure on SO(3): every quaternion component has second moment 1/4
    assert np.allclose((q**2).mean(0), 0.25, atol=0.01)


SWEEP = """\
initial:
  rate: [0.1 deg/s, 0 deg/s, 0 deg/s]
sweep:
  seed: 5
  grid:
    models.eclipse: [cylindrical, conical]
    spacecraft.drag_coefficient: [2.2, 2.6]
  monte_carlo:
    cases: {quick: 3, full: 10}
    dispersions:
      - {path: initial.rate, distribution: uniform_on_sphere, magnitude: 1 deg/s}
      - {path: spacecraft.mass, distribution: normal, sigma: 0.1 kg}
      - {path: targets.0.start, distribution: uniform, low: 0 s, high: 30 s}
      - {path: initial.wheel_momentum.2, distribution: normal, sigma: 1 mNms}
"""


def test_cases_are_deterministic_per_index_and_independent_of_the_profile(tmp_path):
    src = load_scenarios([write(tmp_path, SWEEP)])["s1"]
    assert case_count(src.scenario, "quick") == 12 and case_count(src.scenario, "full") == 40
    quick = expand(src, "quick")
    again = make_case(src, 4, "quick")
    assert again[0] == quick[4][0]  # re-running one case alone gives the same draws and seed
    # index = grid point * N + draw: quick case (g=1, k=1) is full case 1 * 10 + 1 with the same draw
    full = make_case(src, 11, "full")[0]
    assert (quick[4][0].grid_point, quick[4][0].mc_index) == (1, 1) == (full.grid_point, full.mc_index)
    assert full.drawn == quick[4][0].drawn and full.seed == quick[4][0].seed
    # different draws differ, and every grid point sees the same draws (common random numbers)
    assert quick[0][0].drawn != quick[1][0].drawn
    assert quick[0][0].drawn == quick[3][0].drawn
    assert make_case(src, 0, "quick", seed=6)[0].drawn != quick[0][0].drawn
    with pytest.raises(ConfigError, match="out of range"):
        make_case(src, 12, "quick")


def test_drawn_and_grid_values_are_written_into_the_case_scenario(tmp_path):
    src = load_scenarios([write(tmp_path, SWEEP)])["s1"]
    for spec, sc in expand(src, "quick"):
        for path, value in spec.drawn.items():
            assert value_at(sc, path) == pytest.approx(value, rel=1e-15, abs=0)
        grid = dict(zip(["models.eclipse", "spacecraft.drag_coefficient"],
                        [("cylindrical", "conical")[spec.grid_point // 2], (2.2, 2.6)[spec.grid_point % 2]]))
        assert spec.grid_values == grid
        assert sc.models.eclipse == grid["models.eclipse"]
        assert sc.spacecraft.drag_coefficient == grid["spacecraft.drag_coefficient"]
        assert sc.initial.wheel_momentum[:2] == (0.0, 0.0)  # only component 2 was dispersed


def test_invalid_drawn_values_are_config_errors(tmp_path):
    src = load_scenarios([write(tmp_path, "")])["s1"]
    with pytest.raises(ConfigError, match="eccentricity") as exc:
        apply_values(src, {"orbit.eccentricity": -0.1}, {})
    assert exc.value.item_id == "s1"


def test_draw_streams_are_seed_sequence_children():
    rng_a, seed_a = draw_streams(5, 3)
    rng_b, seed_b = draw_streams(5, 3)
    assert seed_a == seed_b and rng_a.random() == rng_b.random()
    child = np.random.SeedSequence(5).spawn(4)[3]
    assert draw_streams(5, 3)[1] == int(child.spawn(2)[1].generate_state(1, np.uint64)[0])


GRIDDED_DISPERSION = """\
sweep:
  seed: 5
  grid:
    sweep.monte_carlo.dispersions.0.magnitude: [[0 deg/s, 0.2 deg/s], [0 deg/s, 2 deg/s]]
    sweep.monte_carlo.dispersions.1.sigma: [0.1 kg, 0.3 kg]
  monte_carlo:
    cases: {quick: 4, full: 10}
    dispersions:
      - {path: initial.rate, distribution: uniform_on_sphere, magnitude: [0 deg/s, 0.2 deg/s]}
      - {path: spacecraft.mass, distribution: normal, sigma: 0.1 kg}
"""


def test_a_grid_may_vary_a_dispersion_s_own_parameters(tmp_path):
    """Grid point g scales draw k of the dispersions it changes (the same random numbers: common
    random numbers across grid points), and the drawn values reach the case's scenario."""
    src = load_scenarios([write(tmp_path, GRIDDED_DISPERSION)])["s1"]
    cases = expand(src, "quick")
    by = {(s.grid_point, s.mc_index): (s, sc) for s, sc in cases}
    nominal = src.scenario.spacecraft.mass
    for k in range(4):
        (a, _), (b, _), (c, sc) = by[(0, k)], by[(2, k)], by[(3, k)]  # g = magnitude index * 2 + sigma index
        assert np.asarray(b.drawn["initial.rate"]) == pytest.approx(10 * np.asarray(a.drawn["initial.rate"]), rel=1e-12)
        assert np.linalg.norm(b.drawn["initial.rate"]) <= np.radians(2.0)
        assert c.drawn["spacecraft.mass"] - nominal == pytest.approx(3 * (a.drawn["spacecraft.mass"] - nominal), rel=1e-9)
        assert value_at(sc, "spacecraft.mass") == c.drawn["spacecraft.mass"]
        assert a.seed == b.seed == c.seed


@pytest.mark.parametrize(("grid", "message"), [
    ("sweep.monte_carlo.dispersions.5.sigma: [0.1 kg]", "the Monte Carlo has 2 dispersion(s), so there is no dispersion 5"),
    ("sweep.monte_carlo.dispersions.1.path: [initial.rate]", "a sweep cannot vary the scenario's sweep (a grid may vary"),
    ("sweep.seed: [1, 2]", "a sweep cannot vary the scenario's sweep"),
])
def test_a_grid_over_the_sweep_itself_is_refused_except_a_dispersion_s_parameters(tmp_path, grid, message):
    text = GRIDDED_DISPERSION.replace("    sweep.monte_carlo.dispersions.1.sigma: [0.1 kg, 0.3 kg]\n", f"    {grid}\n")
    with pytest.raises(ConfigError, match=re.escape(message)):
        load_scenarios([write(tmp_path, text)])


def test_an_invalid_gridded_dispersion_parameter_is_reported_at_its_grid_value(tmp_path):
    text = GRIDDED_DISPERSION.replace("[0.1 kg, 0.3 kg]", "[0.1 kg, 0.3 m]")
    src = load_scenarios([write(tmp_path, text)])["s1"]
    with pytest.raises(ConfigError) as exc:
        make_case(src, 4, "quick")  # grid point 1: sigma 0.3 m
    assert exc.value.line == 10 and "grid value 1 of sweep.monte_carlo.dispersions.1.sigma" in exc.value.message
    assert "'0.3 m' is not a mass" in exc.value.message


def test_a_sweep_over_a_mode_s_truth_step_keeps_the_other_modes_steps(tmp_path):
    """``steps.truth_by_mode.MODE`` is a sweep path: a grid sets that mode's step, the modes the
    scenario already lists keep theirs (the default 0.1 s while detumbling), and the built model
    integrates at the swept step in that mode."""
    from gnbverify.simulation.build import build_case, built_parameters
    from gnbverify.simulation.modes import Mode

    assert resolve_path("steps.truth_by_mode.track").kind == "time"
    with pytest.raises(ValueError, match=r"has no key 'trak' \(did you mean 'track'\?\)"):
        resolve_path("steps.truth_by_mode.trak")
    d = write(tmp_path, "sweep:\n  grid:\n    steps.truth_by_mode.track: [0.25 s, 1 s]\n")
    src = load_scenarios([d])["s1"]
    for index, step in enumerate((0.25, 1.0)):
        spec, sc = make_case(src, index, "quick")
        assert sc.steps.truth_by_mode == {"detumble": 0.1, "track": step}
        case = build_case(sc, spec.seed)
        assert case.truth.dt[Mode.TRACK] == step and case.truth.dt[Mode.DETUMBLE] == 0.1
        assert case.truth.dt[Mode.ACQUIRE] == sc.steps.truth
        assert built_parameters(case)["steps.truth_by_mode.track"] == step


def test_a_draw_about_a_mapping_key_the_scenario_does_not_set_needs_its_own_centre(tmp_path):
    mc = ("sweep:\n  monte_carlo:\n    cases: {quick: 2, full: 2}\n    dispersions:\n"
          "      - {path: steps.truth_by_mode.track, distribution: uniform, %s}\n")
    src = load_scenarios([write(tmp_path, mc % "half_width: 0.1 s")])["s1"]
    with pytest.raises(ConfigError, match="no nominal value to draw about") as err:
        make_case(src, 0, "quick")
    assert err.value.field == "sweep.monte_carlo.dispersions.0" and err.value.line == 10  # the dispersion's item
    src = load_scenarios([write(tmp_path, mc % "{low: 0.2 s, high: 0.5 s}".strip("{}"), name="s.yaml")])["s1"]
    spec = case_spec(src, 0, "quick")  # the draw (the case itself: a step that divides the period or an error)
    assert 0.2 <= spec.drawn["steps.truth_by_mode.track"] <= 0.5


@pytest.mark.parametrize(("grid", "path"), [
    ("steps.truth_by_mode: [{track: 0.5 s}]", "steps.truth_by_mode.track"),
    ("initial.rate: [[0 deg/s, 0 deg/s, 0 deg/s]]", "initial.rate.2"),
    ("initial.rate.2: [0 deg/s]", "initial.rate"),
])
def test_a_grid_over_a_field_and_a_draw_inside_it_or_around_it_is_a_load_time_error(tmp_path, grid, path):
    """The grid's value is written after the draw, so a grid of a whole mapping or vector would
    silently replace a draw of its key or component (the case recorded a draw it never used)."""
    sweep = (f"sweep:\n  grid:\n    {grid}\n  monte_carlo:\n    cases: {{quick: 1, full: 1}}\n    dispersions:\n"
             f"      - {{path: {path}, distribution: normal, mean: 0.25 s, sigma: 0 s}}\n")
    if path.startswith("initial"):
        sweep = sweep.replace("0.25 s", "1 deg/s").replace("0 s}", "0 deg/s}")
    with pytest.raises(ConfigError, match="parameter both gridded and dispersed") as err:
        load_scenarios([write(tmp_path, sweep)])
    assert err.value.field == "sweep" and path in err.value.message


def test_a_mode_step_grid_runs_from_the_cli_and_the_case_reads_its_step_back(tmp_path):
    """End to end: ``gnbverify simulate --case 1`` of a grid over ``steps.truth_by_mode.track``
    builds the second grid value, and the case's record reads it back beside the kept default."""
    import json

    from gnbverify.cli import main

    d = write(tmp_path, "sweep:\n  grid:\n    steps.truth_by_mode.track: [0.25 s, 1 s]\n")
    out = tmp_path / "out"
    assert main(["simulate", str(d / "s.yaml"), "--case", "1", "--out", str(out), "--quiet"]) == 0
    built = json.loads((out / "case.json").read_text())["parameters_built"]
    assert built["steps.truth_by_mode.track"] == 1.0 and built["steps.truth_by_mode.detumble"] == 0.1
    (d / "s.yaml").write_text((d / "s.yaml").read_text().replace("truth_by_mode.track", "truth_by_mode.trak"))
    assert main(["simulate", str(d / "s.yaml"), "--out", str(out), "--quiet"]) == 2
