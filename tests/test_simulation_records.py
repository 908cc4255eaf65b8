"""The compiled loop's interface: named records declared once, codes tied to names, a flight
software that sees only the sensor record, the truth side's tachometers, and the structure rules
(no function of the simulation with more than 12 parameters, no import cycle, ``list`` and
``validate`` without numba)."""

import ast
import inspect
import subprocess
import sys
import typing
from pathlib import Path

import numpy as np
import pytest

from gnbverify import load_scenario
from gnbverify.config.errors import load_yaml
from gnbverify.config.scenario import Scenario
from gnbverify.config.sweep import resolve_path
from gnbverify.dynamics.truth import I_H, I_Q, I_W
from gnbverify.estimation.sources import SOURCES, Source
from gnbverify.execution.scenarios import value_at
from gnbverify.sensors.star_tracker import TrackerStatus
from gnbverify.simulation import closed_loop as cl
from gnbverify.simulation import flight_software as fsw
from gnbverify.simulation.build import build_case, built_parameters
from gnbverify.simulation.modes import MODES, REASON_TEXT, Mode, Reason
from gnbverify.simulation.result import column_si_scale
from gnbverify.simulation.run import simulate
from gnbverify.simulation.sensing import (SENSOR_OUTPUTS, TRUTH_AT_TICK, SensorNoise, sense_nb, sense_scratch_nb,
                                         truth_at_tick_nb)

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "gnbverify"


@pytest.fixture(scope="module")
def short_case():
    sc = load_scenario(ROOT / "scenarios" / "paper_track_alpha_circini.yaml")
    return sc.model_copy(update={"duration": 600.0})


def test_codes_and_names_are_one_declaration():
    assert MODES == tuple(m.name for m in Mode) and [m.value for m in Mode] == list(range(len(Mode)))
    assert SOURCES == tuple(s.name for s in Source)
    assert set(REASON_TEXT) == set(Reason) and all(REASON_TEXT.values())
    assert len({*TrackerStatus}) == len(TrackerStatus)


def test_time_series_columns_and_units_come_from_the_log_declaration(short_case):
    r = simulate(short_case)
    ts = r.timeseries
    expected = [c for f in cl.LOG_FIELDS for c in cl.column_names(f, 3)]
    assert list(ts.columns) == expected
    assert set(ts["mode"].astype(str)) <= set(MODES) and list(ts["mode"].cat.categories) == list(MODES)
    assert set(ts["ad_source"]) <= set(SOURCES)
    assert set(ts["st_status"]) <= {s.name for s in TrackerStatus}
    # the SI round trip of a unit suffix: the logged true rate in deg/s back to rad/s
    w = ts[["omega_true_x_deg_s", "omega_true_y_deg_s", "omega_true_z_deg_s"]].to_numpy()
    np.testing.assert_allclose(np.linalg.norm(w, axis=1) * column_si_scale("omega_true_x_deg_s"),
                               ts["rate_true_deg_s"] * np.pi / 180, rtol=1e-12)
    assert {e for e in r.events["reason"]} <= set(REASON_TEXT.values())


def _real_leaf_paths(model: type, prefix: str = "") -> list[str]:
    """Every real-valued field path of the scenario schema (what a sweep can disperse)."""
    out = []
    for name, field in model.model_fields.items():
        path = f"{prefix}{name}"
        tp = typing.get_args(field.annotation) or (field.annotation,)
        sub = [t for t in tp if isinstance(t, type) and hasattr(t, "model_fields")]
        if sub:
            out += _real_leaf_paths(sub[0], path + ".")
        elif name not in ("sweep", "targets", "epoch"):
            try:
                if resolve_path(path).real:
                    out.append(path)
            except ValueError:
                pass
    return out


def _planned(duration: str) -> Scenario:
    """The paper's tracking scenario with a planned schedule of both targets and non-default planner options."""
    data, _ = load_yaml(ROOT / "scenarios" / "paper_track_alpha_circini.yaml")
    data.update(duration=duration, schedule="planned", targets=[{"name": "Alpha Circini"}, {"name": "Tania Australis"}],
                planner={"min_window": "12 min", "margin": "30 s", "acquisition": "8 min", "settle": "45 s",
                         "sample_step": "20 s", "orbits_from": "5 min"})
    return Scenario.model_validate(data)


@pytest.mark.parametrize("schedule", ["fixed", "planned"])
def test_every_dispersible_parameter_is_read_back_by_name(short_case, schedule):
    """built_parameters() reads every real scenario field back from the built records, and for the
    scenario as given the values equal the scenario's (SI). A fixed schedule does not run the
    planner, so its options are not read back (a dispersion of them is then an ERROR)."""
    scenario = short_case if schedule == "fixed" else _planned("10 min")
    case = build_case(scenario, seed=3)
    built = built_parameters(case)
    for path in _real_leaf_paths(Scenario):
        if path in ("flight_software.inertia_kg_m2",  # optional: None means the spacecraft's
                    "orbit.ltan",  # optional: None means the node is orbit.raan (tests/test_dispersions.py)
                    "flight_software.rate_filter_damping"):  # F2 only; with F1 a dispersion of it must be an ERROR
            continue
        if path.startswith("planner.") and schedule == "fixed":
            assert path not in built
            continue
        assert path in built, f"{path} is not read back"
        got, want = np.asarray(built[path], float), np.asarray(value_at(scenario, path), float)
        if resolve_path(path).kind == "angle":  # orbit angles come back from the state in [0, 2 pi)
            got = want + (got - want + np.pi) % (2.0 * np.pi) - np.pi
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9, err_msg=path)


def test_flight_software_sees_only_the_sensor_record(short_case):
    """The tick's parameters are the sensor record, its own state and parameters, its onboard
    models, its commands and its scratch; none of their fields is a truth quantity."""
    assert list(inspect.signature(fsw.flight_software_tick_nb.py_func).parameters) == ["so", "fs", "fp", "onboard",
                                                                                       "cmd", "work"]
    simulate(short_case)
    for sig in fsw.flight_software_tick_nb.signatures:
        so, fs, fp, onboard, cmd, work = sig
        assert so.dtype == SENSOR_OUTPUTS and fs.dtype == fsw.FSW_STATE and cmd.dtype == fsw.COMMANDS
        assert work.dtype == fsw.FSW_WORK
        assert fp.instance_class is fsw.FswParams and onboard.instance_class is fsw.Onboard
    truth = {"q", "q_body_eci", "omega_body", "r_eci", "v_eci", "b_eci", "sun_dir_eci", "moon_dir_eci", "illumination",
             "h_wheels", "a_body_eci", "state"}
    names = (list(SENSOR_OUTPUTS.names) + list(fsw.FswParams._fields) + list(fsw.Onboard._fields)
             + list(fsw.FSW_WORK.names))
    assert not [n for n in names if n in truth or "true" in n or "truth" in n]


@pytest.mark.parametrize("scenario, duration, estimator", [
    ("paper_track_alpha_circini.yaml", 900.0, None),  # acquire and track: QUEST, rates from star-tracker attitudes
    ("paper_detumble.yaml", 300.0, None),  # B-dot at tens of deg/s, TRIAD
    ("paper_track_alpha_circini.yaml", 600.0, "mekf"),  # the MEKF's path through the scratch
])
def test_the_flight_software_scratch_carries_nothing_from_one_tick_to_the_next(monkeypatch, scenario, duration,
                                                                               estimator):
    """Every field of the flight software's scratch (FSW_WORK) is written in a tick before it is
    read: a run whose scratch starts filled with NaN gives the log of a run whose scratch starts
    at zero, bit for bit (a field read before written would carry NaN into the estimate, the
    commands and the log)."""
    import gnbverify.simulation.run as run

    sc = load_scenario(ROOT / "scenarios" / scenario).model_copy(update={"duration": duration})
    if estimator is not None:
        sc = sc.model_copy(update={"flight_software": sc.flight_software.model_copy(update={"estimator": estimator})})
    case = build_case(sc, seed=3)
    zero_rows, zero_events, _, zero_peaks = run.run_case(case)

    def nan_work():
        work = fsw.new_work()
        for name in work.dtype.names:
            work[name] = np.nan
        return work

    monkeypatch.setattr(run, "new_work", nan_work)
    rows, events, _, peaks = run.run_case(case)
    assert np.isfinite(zero_rows["q_est"]).all()
    for name in rows.dtype.names:
        np.testing.assert_array_equal(rows[name], zero_rows[name], err_msg=name)
    np.testing.assert_array_equal(events, zero_events)
    for name in peaks.dtype.names:
        np.testing.assert_array_equal(peaks[name], zero_peaks[name], err_msg=name)


def _nan_filled(x):
    """A copy of a work array or record array, every float NaN (bools True, integers -1)."""
    if isinstance(x, tuple):
        return type(x)(*(_nan_filled(y) for y in x))
    y = x.copy()
    for name in y.dtype.names or [None]:
        view = y if name is None else y[name]
        view[...] = np.nan if view.dtype.kind == "f" else (True if view.dtype.kind == "b" else -1)
    return y


def _assert_records_equal(a, b):
    for name in a.dtype.names:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)  # NaN equal to NaN, field by field


def test_the_sensing_and_log_scratches_carry_nothing_between_calls(short_case):
    """``sense_nb`` and ``log_row_nb`` read only what they have written in their work arrays
    (:class:`~gnbverify.simulation.sensing.SenseScratch`, :class:`~gnbverify.simulation.closed_loop.LogScratch`,
    the loop makes them once per run): NaN-filled work arrays give the records of zero-filled ones,
    bit for bit, at attitudes where the star tracker tracks and where it is blinded or starting,
    with and without a scheduled target, torquers on and duty-cycled."""
    from gnbverify.dynamics.truth import truth_scratch_nb

    case = build_case(short_case, seed=5)
    rng = np.random.default_rng(1)
    noise = case.noise
    fs_state = fsw.initial_state(case.initial_mode, case.initial_target)
    cmd = np.zeros(1, dtype=fsw.COMMANDS)
    work = fsw.new_work()
    statuses = set()
    for k in range(16):
        t = 30.0 * k
        state = case.state0.copy()
        if k % 4:
            q = rng.normal(size=4)
            state[I_Q : I_Q + 4] = q / np.linalg.norm(q)
        cmd[0]["dipole"] = rng.normal(0.0, 0.05, 3)
        cmd[0]["dipole_on_fraction"] = 1.0 if k % 3 else 0.6
        at_tick = np.zeros(1, dtype=TRUTH_AT_TICK)
        truth_at_tick_nb(t, state, case.truth, at_tick[0])
        records = []
        for fill in (np.zeros_like, _nan_filled):
            zero = sense_scratch_nb(case.sensors, noise)
            scratch = type(zero)(*(np.zeros_like(a) for a in zero)) if fill is np.zeros_like else _nan_filled(zero)
            out = np.zeros(1, dtype=SENSOR_OUTPUTS)
            sense_nb(t, k, state, at_tick[0], case.truth, case.sensors, noise, cmd[0], out[0], scratch)
            records.append(out)
        _assert_records_equal(records[0], records[1])
        so = records[0]
        statuses.add(int(so[0]["st_status"]))
        fsw.flight_software_tick_nb(so[0], fs_state[0], case.fsw, case.onboard, cmd[0], work[0])
        rows = []
        for fill in (np.zeros_like, _nan_filled):
            ts = truth_scratch_nb(state.shape[0])
            log_scratch = cl.log_scratch_nb(ts)
            log_scratch = (type(log_scratch)(type(ts)(*(np.zeros_like(a) for a in ts)),
                                             *(np.zeros_like(a) for a in log_scratch[1:]))
                           if fill is np.zeros_like else _nan_filled(log_scratch))
            row = np.zeros(1, dtype=cl.LOG_ROW)
            cl.log_row_nb(row[0], state, at_tick[0], case.truth, case.sensors, so[0], fs_state[0], cmd[0],
                          case.mission, np.zeros(1, dtype=cl.HOLD), log_scratch)
            rows.append(row)
        _assert_records_equal(rows[0], rows[1])
    assert TrackerStatus.OK in statuses and len(statuses) > 1


def test_tachometers_read_the_rotor_rate_relative_to_the_body(short_case):
    """A body spinning at omega with idle rotors (Omega = 0) has absolute rotor momenta
    I_w a . omega != 0; the tachometers read 0, and I_w Omega once the rotors spin up."""
    case = build_case(short_case, seed=0)
    state = case.state0.copy()
    i_w = case.truth.wheel_inertia
    state[I_W : I_W + 3] = [0.01, -0.02, 0.03]
    axes = case.truth.params["wheel_axes"][:, :3]  # the truth's: the design's tilted by the case's misalignment
    state[I_H : I_H + 3] = i_w * state[I_W : I_W + 3] @ axes  # Omega = 0
    out = np.zeros(1, dtype=SENSOR_OUTPUTS)[0]
    noise = SensorNoise(*(x[:1] for x in case.noise))
    cmd = np.zeros(1, dtype=fsw.COMMANDS)[0]
    at_tick = np.zeros(1, dtype=TRUTH_AT_TICK)[0]
    truth_at_tick_nb(0.0, state, case.truth, at_tick)
    scratch = sense_scratch_nb(case.sensors, noise)
    sense_nb(0.0, 0, state, at_tick, case.truth, case.sensors, noise, cmd, out, scratch)
    np.testing.assert_allclose(out["wheel_speed"][:3], 0.0, atol=1e-12)
    state[I_H : I_H + 3] += i_w * np.array([100.0, -50.0, 10.0])
    sense_nb(0.0, 0, state, at_tick, case.truth, case.sensors, noise, cmd, out, scratch)
    np.testing.assert_allclose(out["wheel_speed"][:3], [100.0, -50.0, 10.0], rtol=1e-12)


def _functions(path: Path):
    tree = ast.parse(path.read_text())
    return [n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)]


def test_no_function_of_the_simulation_takes_more_than_12_parameters():
    too_long = [f"{p.name}:{f.name}" for p in (PACKAGE / "simulation").glob("*.py") for f in _functions(p)
                if len(f.args.args) + len(f.args.kwonlyargs) > 12]
    assert not too_long


def _module_imports() -> dict[str, set[str]]:
    """Module-level imports (not inside functions) between gnbverify modules."""
    graph = {}
    for path in PACKAGE.rglob("*.py"):
        mod = ".".join(path.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")
        pkg = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
        deps = set()
        for node in ast.parse(path.read_text()).body:
            if isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    parts = pkg.split(".")
                    base = ".".join(parts[: len(parts) - node.level + 1] + ([base] if base else []))
                if base.startswith("gnbverify"):
                    # `from pkg import submodule` depends on the sub-module, `from mod import name` on mod
                    subs = {f"{base}.{a.name}" for a in node.names}
                    found = {x for x in subs if (ROOT / Path(*x.split("."))).with_suffix(".py").exists()
                             or (ROOT / Path(*x.split("."))).is_dir()}
                    deps.update(found if found == subs else found | {base})
            elif isinstance(node, ast.Import):
                deps.update(a.name for a in node.names if a.name.startswith("gnbverify"))
        graph[mod] = deps
    return {m: {d for d in deps if d in graph and d != m} for m, deps in graph.items()}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    seen, stack, out = set(), [], []

    def visit(node, path):
        if node in path:
            out.append(path[path.index(node):] + [node])
            return
        if node in seen:
            return
        seen.add(node)
        for d in sorted(graph.get(node, ())):
            visit(d, path + [node])

    for n in sorted(graph):
        visit(n, [])
    return out


def test_no_import_cycles_between_modules_or_sub_packages():
    graph = _module_imports()
    assert not _cycles(graph)

    def package(m):
        parts = m.split(".")
        return ".".join(parts[:2])

    packages = {}
    for m, deps in graph.items():
        packages.setdefault(package(m), set()).update(package(d) for d in deps if package(d) != package(m))
    assert not _cycles(packages)


@pytest.mark.parametrize("command", ["list", "validate"])
def test_list_and_validate_do_not_import_the_kernels(command):
    code = ("import sys; from gnbverify.cli import main; rc = main([%r, 'requirements/']); "
            "assert 'numba' not in sys.modules, 'numba imported'; sys.exit(rc)" % command)
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr


def test_the_truth_records_extend_the_orbit_records_as_prefixes():
    """The orbit kernels also run on the truth's records (numba treats them as subtypes), which is
    exact only when the orbit's fields come first at the same offsets."""
    from gnbverify.dynamics import truth
    from gnbverify.orbit import accelerations as acc

    for small, big in ((acc.ORBIT_PARAMS, truth.TRUTH_PARAMS), (acc.SURFACE_FORCES, truth.DIAGNOSTICS),
                       (acc.ORBIT_WORK, truth._WORK)):
        for name in small.names:
            assert big.fields[name] == small.fields[name], name
