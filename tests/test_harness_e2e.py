"""End to end: `gnbverify run` on tiny scenarios (tests/data/harness_*), through the closed loop.

The scenarios are minutes long so the whole file runs in seconds; the shipped sweeps are run by
`gnbverify run requirements/` itself and timed in benchmarks/bench_run.py.
"""

import base64
import csv
import json
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from ruamel.yaml import YAML

import gnbverify
from gnbverify.cli import main
from gnbverify.config.sweep import numeric_paths
from gnbverify.config.units import si_text
from gnbverify.execution.plan import expand
from gnbverify.execution.runner import parameter_mismatches, run_case
from gnbverify.execution.scenarios import load_scenarios, value_at

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
TINY_REQ = DATA / "harness_requirements"
TINY_SCEN = DATA / "harness_scenarios"
OUTPUTS = ("traceability.csv", "traceability.html", "cases.csv", "results.json", "junit.xml")


def run_cli(tmp_path, *args, req=TINY_REQ, scen=TINY_SCEN):
    return main(["run", str(req), "--scenarios", str(scen), "--out", str(tmp_path / "out"), "--quiet",
                 "--workers", "1", *args])


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("tiny")
    code = run_cli(tmp)
    return code, tmp / "out" / "latest"


def test_impossible_fails_loose_passes_exit_1(tiny_run):
    code, latest = tiny_run
    assert code == 1
    table = pd.read_csv(latest / "traceability.csv").set_index("id")
    assert table.loc["TEST-PNT-LOOSE", "verdict"] == "PASS"
    assert table.loc["TEST-PNT-IMPOSSIBLE", "verdict"] == "FAIL"
    assert table.loc["TEST-PNT-IMPOSSIBLE", "cases_failed"] == table.loc["TEST-PNT-IMPOSSIBLE", "cases_run"] == 3
    # the same worst case, and margins on the right sides of the thresholds
    assert table.loc["TEST-PNT-LOOSE", "margin"] > 0 > table.loc["TEST-PNT-IMPOSSIBLE", "margin"]
    assert table.loc["TEST-PNT-LOOSE", "worst"] == table.loc["TEST-PNT-IMPOSSIBLE", "worst"]


def test_outputs_junit_json_and_latest(tiny_run):
    _code, latest = tiny_run
    assert latest.is_symlink()
    for name in OUTPUTS:
        assert (latest / name).stat().st_size > 0, name
    suite = ET.parse(latest / "junit.xml").getroot()
    cases = suite.findall("testcase")
    assert [c.get("name") for c in cases] == ["TEST-PNT-LOOSE", "TEST-PNT-IMPOSSIBLE"]
    for c in cases:
        props = {p.get("name"): p.get("value") for p in c.find("properties")}
        assert props["verifies"] == c.get("name")
    assert cases[1].find("failure") is not None and cases[0].find("failure") is None
    results = json.loads((latest / "results.json").read_text())
    assert results["exit_code"] == 1 and len(results["requirements"]) == 2
    assert results["provenance"]["scenario_seeds"] == {"tiny_track": 7}
    with open(latest / "cases.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["case"] for r in rows] == ["tiny_track/0", "tiny_track/1", "tiny_track/2"]
    assert all(r["drawn:initial.rate.0 [deg/s]"] for r in rows)


def test_case_option_reproduces_a_case_exactly(tiny_run, tmp_path):
    _code, latest = tiny_run
    full = json.loads((latest / "results.json").read_text())["cases"]["TEST-PNT-LOOSE"]
    assert run_cli(tmp_path, "--case", "tiny_track/1", "--only", "TEST-PNT-LOOSE") == 0
    one = json.loads((tmp_path / "out" / "latest" / "results.json").read_text())
    again = one["cases"]["TEST-PNT-LOOSE"]
    assert [c["case"] for c in again] == ["tiny_track/1"]
    assert again[0]["metric_si"] == full[1]["metric_si"] and again[0]["seed"] == full[1]["seed"]
    assert one["provenance"]["single_case"] == "tiny_track/1"


def test_python_api_returns_the_traceability_table(tmp_path):
    table = gnbverify.run([str(TINY_REQ)], scenarios=str(TINY_SCEN), out=str(tmp_path), only=["TEST-PNT-LOOSE"],
                          workers=2)
    assert isinstance(table, pd.DataFrame) and list(table["id"]) == ["TEST-PNT-LOOSE"]
    assert table.loc[0, "verdict"] == "PASS"


def test_shipped_requirements_one_row_each(tmp_path):
    """requirements/ as shipped, on one-case stand-ins of its scenarios (same ids, minutes long)."""
    code = run_cli(tmp_path, req=ROOT / "requirements", scen=DATA / "harness_standin")
    latest = tmp_path / "out" / "latest"
    verdicts = {r["id"]: r for r in json.loads((latest / "results.json").read_text())["requirements"]}
    failing = [k for k, r in verdicts.items() if r["level"] == "shall" and r["verdict"] in ("FAIL", "ERROR")]
    assert code == (1 if failing else 0), (code, failing)  # the exit code says what the table says
    for name in OUTPUTS:
        assert (latest / name).stat().st_size > 0, name
    docs = [YAML(typ="safe", pure=True).load(f.read_text()) for f in sorted((ROOT / "requirements").glob("*.yaml"))]
    ids = [r["id"] for doc in docs if "assumptions" not in doc for r in doc["requirements"]]  # not the register
    table = pd.read_csv(latest / "traceability.csv")
    assert sorted(table["id"]) == sorted(ids) and len(ids) == len(set(ids))
    # the life is re-verified at its epochs (on the stand-ins' one-orbit cases): a real verdict, each epoch dated
    assert table.set_index("id").loc["ADCS-LIFE-001", "verdict"] in ("PASS", "INCONCLUSIVE", "FAIL")
    epochs = json.loads((latest / "results.json").read_text())["lifetime"]["ADCS-LIFE-001"]["epochs"]
    assert epochs[0]["date"].startswith("2024-03-20") and epochs[-1]["t_days"] == pytest.approx(730.0)
    assert all(e["verdict"] in ("PASS", "INCONCLUSIVE", "FAIL") and "margin" in e for e in epochs)
    assert len(ET.parse(latest / "junit.xml").getroot().findall("testcase")) == len(ids)


def test_a_crashing_case_is_an_error_not_dropped(tmp_path, monkeypatch):
    import gnbverify.simulation as simulation

    real = simulation.simulate

    def boom(scenario, *a, **k):
        if scenario.id == "warm-up":  # the kernels' compilation before the workers start
            return real(scenario, *a, **k)
        raise FloatingPointError("synthetic crash")

    monkeypatch.setattr(simulation, "simulate", boom)  # the forked workers inherit it
    assert run_cli(tmp_path, "--only", "TEST-PNT-LOOSE") == 1
    table = pd.read_csv(tmp_path / "out" / "latest" / "traceability.csv")
    assert table.loc[0, "verdict"] == "ERROR" and table.loc[0, "cases_error"] == 3
    assert "synthetic crash" in (tmp_path / "out" / "latest" / "cases.csv").read_text()


# ------------------------------------------------------------------ drawn values reach the model

_SKIP = {"duration", "steps.truth", "steps.flight_software", "steps.log",  # the time grid itself: grid, not draws
         "orbit.ltan"}  # None by default and exclusive with orbit.raan: tests/test_dispersions.py disperses it
_SKIP_PREFIX = ("planner.",)  # only with schedule: planned: tests/test_planning.py disperses them


def _dispersible():
    out = []
    for spec in numeric_paths():
        if spec.path in _SKIP or spec.path.startswith(_SKIP_PREFIX) or len(spec.shape) > 1:
            continue
        out.append(spec)
    return out


def _everything_dispersed(tmp_path) -> Path:
    """A 60 s scenario that disperses every dispersible numeric parameter at once."""
    from gnbverify.config.scenario import Scenario

    base = {"id": "all", "epoch": "2024-03-20T00:00:00", "duration": "60 s", "targets": [{"name": "Alpha Circini"}],
            "flight_software": {"initial_mode": "acquire", "rate_filter": "second_order"}}  # F2 uses the damping
    nominal = Scenario.model_validate(base)
    disp = []
    for spec in _dispersible():
        value = value_at(nominal, spec.path)
        if spec.path.endswith("quaternion"):
            disp.append({"path": spec.path, "distribution": "uniform_rotation"})
        elif spec.path.endswith("boresight"):
            disp.append({"path": spec.path, "distribution": "uniform_on_sphere", "magnitude": si_text(1.0, spec.kind)})
        else:
            scale = float(np.max(np.abs(value))) if np.size(value) else 0.0
            hw = 0.01 * scale if scale > 0 else {"angle": 0.01, "angular_rate": 1e-3, "angular_momentum": 1e-3}.get(
                spec.kind, 1e-3)
            if scale > 0:
                disp.append({"path": spec.path, "distribution": "uniform", "half_width": si_text(hw, spec.kind)})
            else:  # a zero nominal may be a lower bound (a height, a sigma): draw above it
                disp.append({"path": spec.path, "distribution": "uniform", "low": si_text(0.0, spec.kind),
                             "high": si_text(hw, spec.kind)})
    disp.append({"path": "targets.0.start", "distribution": "uniform", "low": "0 s", "high": "30 s"})
    base["sweep"] = {"seed": 3, "monte_carlo": {"cases": {"quick": 2, "full": 2}, "dispersions": disp}}
    d = tmp_path / "all"
    d.mkdir()
    with open(d / "all.yaml", "w") as stream:
        YAML(typ="safe", pure=True).dump(base, stream)
    return d


@pytest.fixture(scope="module")
def everything(tmp_path_factory):
    d = _everything_dispersed(tmp_path_factory.mktemp("disp"))
    src = load_scenarios([d])["all"]
    cases = expand(src, "quick")
    outcomes = []
    for spec, sc in cases:
        import gnbverify.simulation as simulation

        r = simulation.simulate(sc, case=spec.index, seed=spec.seed)
        outcomes.append((spec, r.parameters_built))
    return outcomes


@pytest.mark.parametrize("path", [s.path for s in _dispersible()] + ["targets.0.start"])
def test_every_dispersed_parameter_reaches_the_built_model(everything, path):
    for spec, built in everything:
        assert path in spec.drawn
        assert parameter_mismatches({path: spec.drawn[path]}, built) == []


def test_the_runner_turns_a_dispersion_that_never_reaches_the_model_into_an_error(monkeypatch):
    """The classic Monte Carlo bug: a value drawn but not used. The runner must catch it."""
    import gnbverify.simulation as simulation

    src = load_scenarios([TINY_SCEN])["tiny_track"]
    spec, sc = expand(src, "quick")[0]
    real = simulation.simulate

    def forgetful(scenario, case=0, seed=None):
        nominal = scenario.model_copy(update={"spacecraft": scenario.spacecraft.model_copy(
            update={"residual_dipole": (0.002, -0.001, 0.003)})})
        return real(nominal.model_copy(update={"duration": 10.0}), case, seed)

    monkeypatch.setattr(simulation, "simulate", forgetful)
    out = run_case(spec, sc, [])
    assert out.error is not None and "did not reach the model" in out.error and "residual_dipole" in out.error


# ------------------------------------------------------------------ HTML in a headless browser


def test_html_renders_in_headless_chromium(tiny_run, tmp_path):
    _code, latest = tiny_run
    html = (latest / "traceability.html").read_text()
    for uri in re.findall(r'src="data:image/png;base64,([^"]+)"', html):
        assert base64.b64decode(uri)[:8] == b"\x89PNG\r\n\x1a\n"
    assert "http://" not in html and "https://" not in html  # self-contained
    exe = shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")
    if exe is None:
        pytest.skip("no headless Chromium installed (apt-get install chromium); the HTML was checked statically")
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--allow-file-access-from-files"]
    url = (latest / "traceability.html").resolve().as_uri()
    dom = subprocess.run([exe, *flags, "--dump-dom", url], capture_output=True, text=True, timeout=120)
    assert dom.returncode == 0, dom.stderr[-2000:]
    assert 'id="verdict-table"' in dom.stdout
    for rid, verdict in (("TEST-PNT-LOOSE", "PASS"), ("TEST-PNT-IMPOSSIBLE", "FAIL")):
        assert re.search(rf'href="#{rid}">{rid}</a>.*?class="verdict {verdict}"', dom.stdout, re.S)
    shot = tmp_path / "shot.png"
    res = subprocess.run([exe, *flags, f"--screenshot={shot}", "--window-size=1200,900", url],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and shot.stat().st_size > 10_000, res.stderr[-2000:]
