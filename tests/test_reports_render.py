"""The report's figures drawn in worker processes (gnbverify/reports/render.py) are the ones the
parent draws: the same report byte for byte from one run folder with one process or two, a worker
that dies costs only time, and one CPU draws everything in the parent without starting a process."""

import concurrent.futures as cf
import os
import re
import time
from pathlib import Path

import numpy as np
import pytest

from gnbverify.cli import main
from gnbverify.execution.harness import RunConfig, build, prepare
from gnbverify.execution.store import RunFolder
from gnbverify.reports import render, writer
from gnbverify.reports.plots import FigureJob, _draw_driver_scatter, draw

DATA = Path(__file__).resolve().parent / "data"
REQ, SCEN = DATA / "harness_requirements", DATA / "harness_scenarios"
PARENT = os.getpid()


@pytest.fixture(scope="module")
def run_data(tmp_path_factory):
    """A finished tiny run, read back from its folder as ``gnbverify run --resume`` does."""
    out = tmp_path_factory.mktemp("render") / "out"
    main(["run", str(REQ), "--scenarios", str(SCEN), "--out", str(out), "--quiet", "--workers", "1"])
    folder = (out / "latest").resolve()
    cfg = RunConfig((str(REQ),), (str(SCEN),), str(out), resume=str(folder), workers=2)
    store = RunFolder(folder)
    return build(cfg, prepare(cfg), store, store.manifest())


def _scatter_job() -> FigureJob:
    """A driver scatter grid of 5 panels (a threshold rule, an arc through the seam, a group set)."""
    rng = np.random.default_rng(3)
    vals = rng.uniform(0, 2, 60)
    positive = vals > 1.2
    panels = [{"x": rng.uniform(0, 360, 60), "categories": None, "period": 360.0, "driver": k == 0,
               "rule": {"type": "arc", "low": 300.0, "high": 40.0}, "title": f"p{k} [deg]\nJ 0.50"} for k in range(4)]
    panels.append({"x": rng.integers(0, 2, 60).astype(float), "categories": ("a/g0", "b/g0"), "period": None,
                   "driver": False, "rule": {"type": "in", "values": ["b/g0"]}, "title": "group"})
    return FigureJob(_draw_driver_scatter, {"vals": vals, "positive": positive, "thr": 1.2, "panels": panels,
                                            "title": "REQ: metric against each parameter"})


def _pid_after(seconds: float) -> str:
    time.sleep(seconds)
    return str(os.getpid())


def _dies_in_a_worker(**args) -> str:
    if os.getpid() != PARENT:
        os._exit(3)  # the worker dies as an out-of-memory kill would end it
    return _draw_driver_scatter(**args)


def test_two_workers_write_the_same_report_as_one_process(run_data):
    """The report from the same folder with its figures drawn in the parent and in two workers:
    every file identical, the HTML's PNGs included (the same code draws them from the same data)."""
    folder = Path(run_data.folder)
    names = ("traceability.html", "results.json", "cases.csv", "traceability.csv", "junit.xml")
    writer.write_report(run_data, workers=1)
    serial = {n: (folder / n).read_bytes() for n in names}
    writer.write_report(run_data, workers=2)
    for n in names:
        assert (folder / n).read_bytes() == serial[n], n
    pngs = re.findall(rb'src="data:image/png;base64,([^"]+)"', serial["traceability.html"])
    assert len(pngs) >= 3  # the case strips and worst-case series of the tiny run's requirements


def test_a_worker_draws_the_parent_s_png_and_a_dead_worker_costs_only_time():
    job = _scatter_job()
    with render.Renderer(2) as figures:
        assert figures.workers == 2
        in_worker = figures.submit(job)
        assert in_worker.get() == draw(job)
    with render.Renderer(2) as figures:
        dead = figures.submit(FigureJob(_dies_in_a_worker, job.args))
        assert dead.get() == draw(job)  # drawn again in the parent


def _hangs_in_a_worker(**args) -> str:
    if os.getpid() != PARENT:
        time.sleep(3600)  # a worker deadlocked after the fork
    return str(os.getpid())


def test_a_hung_worker_costs_one_timeout_and_the_parent_draws_the_rest(monkeypatch):
    """A figure a worker keeps past FIGURE_TIMEOUT is drawn by the parent, and so is every figure
    after it, without waiting again; closing the renderer stops the hung workers instead of
    waiting for them."""
    monkeypatch.setattr(render, "FIGURE_TIMEOUT", 1.0)
    t0 = time.perf_counter()
    with render.Renderer(2) as figures:
        hung = [figures.submit(FigureJob(_hangs_in_a_worker, {})) for _ in range(4)]
        time.sleep(0.5)  # let the workers take them
        assert hung[0].get() == str(PARENT)
        t1 = time.perf_counter()
        assert [h.get() for h in hung[1:]] == [str(PARENT)] * 3
        assert figures.submit(FigureJob(_pid_after, {"seconds": 0.0})).get() == str(PARENT)
        assert time.perf_counter() - t1 < 0.5  # no second timeout
    assert time.perf_counter() - t0 < 30.0


def test_a_hung_figure_nobody_asks_for_does_not_block_the_end(monkeypatch):
    monkeypatch.setattr(render, "FIGURE_TIMEOUT", 1.0)
    t0 = time.perf_counter()
    with render.Renderer(2) as figures:
        figures.submit(FigureJob(_hangs_in_a_worker, {}))
        time.sleep(0.5)
    assert time.perf_counter() - t0 < 30.0


def _orphan_workers(pid_file: str) -> None:
    """In a child process: start a renderer, write its workers' pids, then die without cleaning up."""
    figures = render.Renderer(2)
    figures.submit(FigureJob(_pid_after, {"seconds": 3600.0}))
    figures.submit(FigureJob(_pid_after, {"seconds": 3600.0}))
    time.sleep(0.5)
    Path(pid_file).write_text(" ".join(str(p) for p in figures._pool._processes))
    os._exit(0)  # as a SIGKILL or an unhandled SIGTERM ends the parent: no __exit__


@pytest.mark.skipif(not os.sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
def test_the_figure_workers_end_with_their_parent(tmp_path):
    pid_file = tmp_path / "pids"
    child = os.fork()
    if child == 0:
        try:
            _orphan_workers(str(pid_file))
        finally:
            os._exit(1)
    os.waitpid(child, 0)
    pids = [int(p) for p in pid_file.read_text().split()]
    assert len(pids) == 2
    deadline = time.time() + 10.0
    alive = pids
    while alive and time.time() < deadline:
        alive = [p for p in pids if Path(f"/proc/{p}").exists() and
                 Path(f"/proc/{p}/stat").read_text().split()[2] != "Z"]
        time.sleep(0.1)
    assert not alive


def test_a_png_no_worker_has_started_is_drawn_by_the_parent_not_waited_for():
    """Both workers busy and the pool's queue full: the parent takes the last job back and runs it."""
    with render.Renderer(2) as figures:
        busy = [figures.submit(FigureJob(_pid_after, {"seconds": 2.0})) for _ in range(5)]
        last = figures.submit(FigureJob(_pid_after, {"seconds": 0.0}))
        assert last.get() == str(PARENT)
        assert all(b.get() != str(PARENT) for b in busy[:2])  # the first two ran in the workers


def test_one_cpu_draws_in_the_parent_without_a_process(run_data, monkeypatch):
    def no_pool(*a, **k):
        raise AssertionError("a process pool was started")

    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0})
    monkeypatch.setattr(cf, "ProcessPoolExecutor", no_pool)
    assert writer.report_workers(run_data) == 1
    with render.Renderer(1) as figures:
        assert figures.workers == 1
        assert figures.submit(_scatter_job()).get() == draw(_scatter_job())
    writer.write_report(run_data)  # run_data asks for 2 workers; the one CPU draws them here
    assert (Path(run_data.folder) / "traceability.html").stat().st_size > 0
