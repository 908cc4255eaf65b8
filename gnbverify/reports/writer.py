"""The report in the run folder ``<out>/<run-id>/`` and the ``<out>/latest`` link.

Files: ``traceability.csv`` and ``traceability.html`` (one row/section per requirement),
``cases.csv`` (every case's metrics and parameters), ``results.json`` (all of it, machine
readable) and ``junit.xml`` (one testcase per requirement with a ``verifies`` property); the
sensitivity profile adds ``sensitivity.csv`` and its section (:mod:`.sensitivity`). Each is
written under a temporary name and all are renamed into place only when every one is complete,
so an error (a full disk) never leaves a half-written report, nor replaces a previous one.
"""

from __future__ import annotations

import json
import math
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import jinja2
import numpy as np
import pandas as pd

from ..cpus import default_workers
from ..simulation.command import command_line
from ..verdicts import ERROR, FAIL, GOAL_NOT_MET, INCOMPLETE, INCONCLUSIVE, MISSING_EVIDENCE, NOT_RUN, PASS
from .drivers import requirement_drivers
from .files import OutputError, temp_name
from .groups import group_label, group_rows, grids_of
from .parameters import Parameter, case_parameters, group_parameter
from .plots import case_strip, driver_scatter, worst_series
from .render import Png, Renderer
from .template import TRACEABILITY_HTML
from .text import doc_html, number_text as _num

LEVELS = ("median", "p90", "p99_73")
"""The traceability table's metric levels beside the worst (:func:`gnbverify.execution.harness.metric_levels`)."""

def _css(verdict: str) -> str:
    return verdict.replace(" ", "-")


def _sort_value(x: float | None) -> str:
    """A cell's sort key for the case table's script (numbers as JavaScript reads them)."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return ""
    if isinstance(x, float) and math.isinf(x):
        return "Infinity" if x > 0 else "-Infinity"
    return repr(float(x))


def _cases_frame(data, parameters: list[Parameter]) -> pd.DataFrame:
    """``cases.csv``: every case in plan order, each requirement's metric (threshold's unit) and
    result, grid values as written, one column per drawn component and derived quantity."""
    reqs = [r for r in data.plan.requirements if r.per_case]
    rows = []
    for o in data.outcomes:
        s = o.spec
        row = {"case": s.case_id, "scenario": s.scenario_id, "index": s.index, "grid_point": s.grid_point,
               "mc_index": s.mc_index, "seed": str(s.seed), "scenario_seed": s.scenario_seed,
               "status": "error" if o.error else "ok", "error": o.error or "", "tries": o.tries,
               "wall_time_s": round(o.wall_time_s, 3), "simulated_s": o.sim_duration_s}
        for r in reqs:
            if s.scenario_id not in r.cfg.scenarios:
                continue
            col = f"{r.id} [{r.unit}]" if r.unit else r.id
            m = o.metrics.get(r.id)
            row[col] = None if m is None else r.to_unit(m)
            if o.error or r.id in o.errors:
                row[f"{r.id} result"] = "error"
                row[f"{r.id} error"] = o.error or o.errors[r.id]
            else:
                row[f"{r.id} result"] = "pass" if r.check.passes(m, r.threshold) else "fail"
        for path, v in s.grid_values.items():
            row[f"grid:{path}"] = v if not isinstance(v, (list, tuple)) else ";".join(map(str, v))
        if data.timeseries:
            row["timeseries"] = data.timeseries.get(s.case_id, "")
        rows.append(row)
    frame = pd.DataFrame(rows)
    extra = pd.DataFrame({p.column: p.values for p in parameters if p.categories is None}, index=frame.index)
    return pd.concat([frame, extra], axis=1)


def _case_table(data, by_req: dict) -> dict:
    """The HTML case table: one row per case with each requirement's metric, its series and the
    commands that reproduce it (the page's script sorts and filters it)."""
    reqs = [r for r in data.plan.requirements if r.per_case]
    cells = {r.id: {c.case_id: c for c in by_req.get(r.id, [])} for r in reqs}
    grids = grids_of(data.outcomes)
    rows = []
    for o in data.outcomes:
        cid = o.spec.case_id
        row_cells, status = [], "error" if o.error else "pass"
        for r in reqs:
            c = cells[r.id].get(cid)
            if c is None:
                row_cells.append({"text": "", "v": "", "css": "", "title": ""})
                continue
            value = None if c.status == "error" else r.to_unit(c.metric)
            row_cells.append({"text": "error" if c.status == "error" else _num(value), "v": _sort_value(value),
                              "css": c.status, "title": c.message})
            if c.status == "fail" and status == "pass":
                status = "fail"
            if c.status == "error":
                status = "error"
        source = data.plan.sources[o.spec.scenario_id]
        rows.append({"case": cid, "anchor": case_anchor(cid), "group": group_label(o.spec.group, grids[o.spec.group]),
                     "seed": str(o.spec.seed), "status": status, "cells": row_cells, "error": o.error or "",
                     "series": data.timeseries.get(cid, ""),
                     "run": data.config.reproduce_command(cid),
                     "simulate": command_line(source.file, o.spec.scenario_id, o.spec.index, data.config.profile,
                                              data.config.seed)})
    return {"columns": [f"{r.id} [{r.unit}]" if r.unit else r.id for r in reqs], "rows": rows}


def case_anchor(case_id: str) -> str:
    """The HTML id of a case's row in the case table."""
    return "case-" + case_id.replace("/", "-")


def _jsonable(x):
    t = type(x)  # the common exact types first (results.json has ~10^6 values); subclasses below
    if t is str or t is int or t is bool or x is None:
        return x
    if t is float:
        return x if math.isfinite(x) else ("inf" if x > 0 else "-inf" if x < 0 else None)
    if t is dict:
        return {str(k): _jsonable(v) for k, v in x.items()}
    if t is list:
        return [_jsonable(v) for v in x]
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (np.floating, float)):
        x = float(x)
        return x if math.isfinite(x) else ("inf" if x > 0 else "-inf" if x < 0 else None)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, (str, int, bool)) or x is None:
        return x
    return str(x)


def _junit(data) -> ET.ElementTree:
    table = data.table
    skipped = [INCONCLUSIVE, GOAL_NOT_MET, NOT_RUN, INCOMPLETE, MISSING_EVIDENCE]
    suite = ET.Element("testsuite", name="gnbverify requirements", tests=str(len(table)),
                       failures=str(int((table["verdict"] == FAIL).sum())),
                       errors=str(int((table["verdict"] == ERROR).sum())),
                       skipped=str(int(table["verdict"].isin(skipped).sum())),
                       time=str(data.provenance["wall_time_s"]))
    for _, r in table.iterrows():
        tc = ET.SubElement(suite, "testcase", classname=f"requirements.{r['level']}", name=r["id"])
        props = ET.SubElement(tc, "properties")
        for name, value in (("verifies", r["id"]), ("verdict", r["verdict"]), ("level", r["level"]),
                            ("threshold", r["threshold"]), ("worst", _num(r["worst"])), ("margin", _num(r["margin"])),
                            ("worst_case", r["worst_case"]), ("parent", r["parent"])):
            ET.SubElement(props, "property", name=name, value=str(value))
        msg = f"{r['verdict']}: {r['message']}"
        if r["verdict"] == FAIL:
            ET.SubElement(tc, "failure", message=msg, type="requirement not met").text = r["reproduce_worst"]
        elif r["verdict"] == ERROR:
            ET.SubElement(tc, "error", message=msg, type="case error")
        elif r["verdict"] in skipped:
            ET.SubElement(tc, "skipped", message=msg)
        ET.SubElement(tc, "system-out").text = msg
    return ET.ElementTree(suite)


def _snapshot(data) -> dict[str, str]:
    files = {r.file for r in data.plan.requirements}
    used = {o.spec.scenario_id for o in data.outcomes}
    files |= {data.plan.sources[s].file for s in used}
    return {str(f): Path(f).read_text(encoding="utf-8") for f in sorted(files, key=str)}


def _overall(data) -> tuple[str, str]:
    verdicts = [v for v in data.verdicts.values()]
    if not data.complete:
        word = INCOMPLETE
    elif data.exit_code:
        word = ERROR if any(v.verdict == ERROR for v in verdicts) else FAIL
    elif any(v.verdict in (INCONCLUSIVE, MISSING_EVIDENCE) and v.binding for v in verdicts):
        word = INCONCLUSIVE
    else:
        word = PASS
    return word, _css(word)


def _criterion_text(rec: dict) -> str:
    """The success criterion in words, keeping probability and confidence apart."""
    p, c = rec["probability"], rec["confidence"]
    if p is None or pd.isna(p):
        return ""
    text = (f"the metric must meet the threshold with probability {p:.4g} (fraction of cases), shown with "
            f"statistical confidence {c:.4g} from the finite sample")
    if rec["cp_lower_bound"] is not None and not pd.isna(rec["cp_lower_bound"]):
        text += f"; Clopper-Pearson lower bound at that confidence: {rec['cp_lower_bound']:.6g}"
    if rec["more_cases_needed"] is not None and not pd.isna(rec["more_cases_needed"]):
        text += f"; {int(rec['more_cases_needed'])} more passing cases would be needed"
    return text


FAILING = (FAIL, ERROR, GOAL_NOT_MET)
"""Verdicts of a child that flag its parent in the requirement tree."""


def requirement_tree(data) -> list[dict]:
    """The requirements as a tree (roots first, children under their parents; a child of several
    parents under each), each node flagged when a requirement derived from it (at any depth)
    has a failing verdict."""
    ids = [r.id for r in data.plan.requirements]
    by_id = {r.id: r for r in data.plan.requirements}
    children: dict[str, list[str]] = {i: [] for i in ids}
    for r in data.plan.requirements:
        for pid in r.parents:
            if pid in children:
                children[pid].append(r.id)

    def failing_below(rid: str, seen: frozenset = frozenset()) -> list[str]:
        out = []
        for c in children[rid]:
            if c in seen:
                continue
            if data.verdicts[c].verdict in FAILING:
                out.append(c)
            out += failing_below(c, seen | {rid})
        return list(dict.fromkeys(out))

    def node(rid: str) -> dict:
        v = data.verdicts[rid].verdict
        return {"id": rid, "verdict": v, "css": _css(v), "text": by_id[rid].cfg.text,
                "failing_below": failing_below(rid), "children": [node(c) for c in children[rid]]}

    roots = [i for i in ids if not any(p in children for p in by_id[i].parents)]
    return [node(i) for i in roots]


def _analysis(data, figures: Renderer) -> tuple[list[Parameter], dict[str, int], dict[str, list], dict[str, dict],
                                               dict[str, Png]]:
    """The cases' parameters, each case's row in them, and per requirement its groups, driver
    analysis and driver scatter plot (handed to ``figures`` as each analysis is done)."""
    grids = grids_of(data.outcomes)
    parameters = case_parameters(data.outcomes, data.plan.sources)
    parameters.append(group_parameter(data.outcomes, {g: group_label(g, v) for g, v in grids.items()}))
    rows = {o.spec.case_id: k for k, o in enumerate(data.outcomes)}
    groups, drivers, scatter = {}, {}, {}
    for req in data.plan.requirements:
        cases = data.case_metrics.get(req.id, [])
        if not req.active or not cases:
            continue
        groups[req.id] = group_rows(req, cases, grids)
        analysis = requirement_drivers(req, cases, rows, parameters)
        if analysis is not None:
            drivers[req.id] = analysis
            scatter[req.id] = figures.submit(driver_scatter(req, analysis, parameters, cases, rows))
    return parameters, rows, groups, drivers, scatter


def _figures(data, figures: Renderer) -> dict[str, dict[str, Png]]:
    """Each requirement's strip of case metrics and worst-case series, and each lifetime
    requirement's epochs, handed to ``figures`` (key ``lifetime``: requirement id -> PNG)."""
    out: dict[str, dict[str, Png]] = {"lifetime": {}}
    by_id = {r.id: r for r in data.plan.requirements}
    labels = {g: group_label(g, v) for g, v in grids_of(data.outcomes).items()}
    for rec in data.table.to_dict("records"):
        req = by_id[rec["id"]]
        cases = data.case_metrics.get(req.id, [])
        out[req.id] = {
            "hist": figures.submit(case_strip(req, cases, labels) if req.active and cases else None),
            "series": figures.submit(worst_series(req, data.worst_series.get(req.id), rec["worst_case"])
                                     if req.active else None)}
    if getattr(data, "lifetime", None):
        from .lifetime import plot

        out["lifetime"] = {rid: figures.submit(plot(res)) for rid, res in data.lifetime.items()}
    return out


FAILING_LISTED = 50
"""Failing cases listed in a requirement's section (worst first; the case table lists every case)."""


def _failing_cases(data, req, cases) -> list[dict]:
    """A requirement's worst failing cases (at most :data:`FAILING_LISTED`): metric, kept series,
    the commands that reproduce each."""
    failing = [c for c in cases if c.status == "fail"]
    failing.sort(key=lambda c: (math.isnan(c.metric), req.check.margin(c.metric, req.threshold)))
    out = []
    for c in failing[:FAILING_LISTED]:
        source = data.plan.sources[c.scenario_id]
        out.append({"case": c.case_id, "anchor": case_anchor(c.case_id), "metric": _num(req.to_unit(c.metric)),
                    "series": data.timeseries.get(c.case_id, ""), "run": data.config.reproduce_command(c.case_id),
                    "simulate": command_line(source.file, c.scenario_id, c.index, data.config.profile,
                                             data.config.seed)})
    return out


def _html(data, cases_by_req, analysis, figures: dict[str, dict[str, Png]]) -> str:
    _parameters, _case_rows, groups, drivers, scatter = analysis
    rows = []
    by_id = {r.id: r for r in data.plan.requirements}
    tree_flags = {n["id"]: n["failing_below"] for n in _walk(requirement_tree(data))}
    for rec in data.table.to_dict("records"):
        req = by_id[rec["id"]]
        cases = cases_by_req.get(req.id, [])
        errors = [f"{c.case_id}: {c.message}" for c in cases if c.status == "error"]
        pc = "" if rec["probability"] is None or pd.isna(rec["probability"]) else \
            f"{rec['probability']:.4g} / {rec['confidence']:.4g}"
        unit = f" {rec['unit']}" if rec["unit"] else ""
        levels = {k: _num(rec[k]) for k in LEVELS}
        rows.append({**rec, "css": _css(rec["verdict"]), "rationale": req.cfg.rationale,
                     "check_doc": doc_html(req.check.description) if req.check else "",
                     "worst_text": "" if rec["worst"] is None or pd.isna(rec["worst"]) else f"{_num(rec['worst'])}{unit}",
                     "margin_text": "" if rec["margin"] is None or pd.isna(rec["margin"]) else f"{_num(rec['margin'])}{unit}",
                     "levels": levels if any(levels.values()) else None, "unit_text": unit,
                     "pc_text": pc, "probability_text": _criterion_text(rec), "cp_text": _num(rec["cp_lower_bound"]) if rec["cp_lower_bound"] is not None else "",
                     "failing": _failing_cases(data, req, cases), "errors": errors,
                     "failing_below": tree_flags.get(req.id, []), "by_evidence": req.by_evidence,
                     "groups": [{**g, "worst": _num(g["worst"]), "median": _num(g["median"]), "css": _css(g["verdict"])}
                                for g in groups.get(req.id, [])],
                     "drivers": drivers.get(req.id),
                     "drivers_png": scatter[req.id].get() if req.id in scatter else None,
                     "hist": figures[req.id]["hist"].get(), "series": figures[req.id]["series"].get()})
    overall, css = _overall(data)
    totals = {"cases": len(data.outcomes), "errors": sum(o.error is not None for o in data.outcomes),
              "planned": data.provenance["cases_planned"], "overall": overall, "css": css,
              "resume": f"gnbverify run ... --resume {data.folder}"}
    env = jinja2.Environment(autoescape=True, undefined=jinja2.StrictUndefined)
    return env.from_string(TRACEABILITY_HTML).render(
        run_id=data.run_id, rows=rows, provenance=data.provenance, totals=totals, exit_code=data.exit_code,
        snapshot=_snapshot(data), tree=requirement_tree(data), case_table=_case_table(data, cases_by_req),
        left_out=data.plan.left_out, assumptions_section=_assumptions_section(data),
        lifetime_section=_lifetime_section(data, {rid: f.get() for rid, f in figures["lifetime"].items()}))


def _walk(nodes: list[dict]):
    for n in nodes:
        yield n
        yield from _walk(n["children"])


def _results(data, analysis) -> dict:
    """``results.json``: everything in the report, machine-readable."""
    parameters, _rows, groups, drivers, _scatter = analysis
    return {
        "status": data.provenance["status"], "provenance": data.provenance, "exit_code": data.exit_code,
        "requirements": data.table.to_dict("records"),
        "cases": {rid: [{"case": c.case_id, "seed": str(c.seed), "group": c.group, "metric_si": c.metric,
                         "status": c.status, "message": c.message} for c in cs]
                  for rid, cs in data.case_metrics.items()},
        "groups": groups,
        "drivers": drivers,
        "tree": requirement_tree(data),
        "timeseries": data.timeseries,
        "parameters": [{"case": o.spec.case_id, "drawn": o.spec.drawn, "grid": o.spec.grid_values,
                        "built": o.built} for o in data.outcomes],
        "parameter_units": {p.label: {"name": p.name, "unit": p.unit, "source": p.source, "period": p.period}
                            for p in parameters},
    }


def _assumptions_section(data) -> str:
    """The sensitivity profile's section (HTML id ``assumptions``), empty in other runs."""
    if getattr(data, "sensitivity", None) is None:
        return ""
    from .sensitivity import section

    return section(data.sensitivity)


def _lifetime_section(data, plots: dict[str, str]) -> str:
    """Each ``lifetime`` requirement's epochs (HTML id ``lifetime``), empty without one; ``plots``
    their figures."""
    from .lifetime import section

    return section(getattr(data, "lifetime", {}), data.plan, plots)


def report_workers(data) -> int:
    """Processes that draw the report's figures: the run's ``workers``, at most the CPUs this
    process may run on (:func:`~gnbverify.cpus.default_workers`)."""
    return max(1, min(int(getattr(data.config, "workers", 1) or 1), default_workers()))


def write_report(data, workers: int | None = None) -> Path:
    """Write the report files into the run folder (all or nothing) and point ``<out>/latest`` at
    it; returns the folder. The figures are drawn by ``workers`` processes (default
    :func:`report_workers`; :mod:`.render`) while this one writes the other files. Raises
    :class:`~gnbverify.reports.files.OutputError` when the files cannot be written (the run's
    finished cases are kept either way)."""
    with Renderer(report_workers(data) if workers is None else workers) as renderer:
        figures = _figures(data, renderer)
        analysis = _analysis(data, renderer)
        _write_files(data, analysis, figures)
    return _point_latest(Path(data.folder))


def _write_files(data, analysis, figures: dict[str, dict[str, Png]]) -> None:
    final = Path(data.folder)
    cases = _cases_frame(data, analysis[0])
    results = _results(data, analysis)
    writers = {
        "traceability.csv": lambda p: data.table.to_csv(p, index=False),
        "cases.csv": lambda p: cases.to_csv(p, index=False),
        "results.json": lambda p: p.write_text(json.dumps(_jsonable(results), indent=1), encoding="utf-8"),
        "junit.xml": lambda p: _junit(data).write(p, encoding="utf-8", xml_declaration=True),
        "traceability.html": lambda p: p.write_text(_html(data, data.case_metrics, analysis, figures), encoding="utf-8"),
    }
    if getattr(data, "lifetime", None):  # lifetime requirements: their epochs
        from . import lifetime

        results["lifetime"] = lifetime.results(data.lifetime)
        writers["lifetime.csv"] = lambda p: lifetime.frame(data.lifetime).to_csv(p, index=False)
    if getattr(data, "sensitivity", None) is not None:  # the sensitivity profile: its table and findings
        from . import sensitivity

        results["sensitivity"] = sensitivity.results(data.sensitivity)
        writers["sensitivity.csv"] = lambda p: sensitivity.frame(data.sensitivity).to_csv(p, index=False)
    writers["traceability.html"] = writers.pop("traceability.html")  # last: its figures are drawn meanwhile
    written: list[tuple[Path, Path]] = []
    try:
        for name, write in writers.items():
            tmp = temp_name(final / name)
            written.append((tmp, final / name))
            write(tmp)
        for tmp, path in written:
            os.replace(tmp, path)
    except OSError as exc:
        raise OutputError(f"could not write the report in {final}: {exc.strerror or exc}; nothing of it was "
                          f"kept (the finished cases are, in {final / 'cases.jsonl'}: free space and write the "
                          f"report with `gnbverify run ... --resume {final}`)") from exc
    finally:
        for tmp, _ in written:
            tmp.unlink(missing_ok=True)


def _point_latest(final: Path) -> Path:
    link = final.parent / f".latest-{final.name}"
    try:
        link.unlink(missing_ok=True)
        os.symlink(final.name, link)
        os.replace(link, final.parent / "latest")
    except OSError as exc:
        raise OutputError(f"could not point {final.parent / 'latest'} at {final.name}: {exc.strerror or exc}") from exc
    return final
