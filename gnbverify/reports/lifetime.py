"""Verification across the life in the report: the HTML section ``lifetime`` (per epoch a table and
a plot against mission time), ``lifetime.csv`` and the ``lifetime`` part of ``results.json``, from
the run's ``lifetime`` results (requirement id -> :class:`gnbverify.execution.lifetime.LifeResult`,
not imported here: execution imports reports)."""

from __future__ import annotations


import jinja2
import numpy as np
import pandas as pd
from markupsafe import Markup

from ..checks.lifetime import MONTH
from .plots import FigureJob, draw, png
from .text import number_text as _num

VERDICT_COLOURS = {"PASS": "tab:green", "INCONCLUSIVE": "tab:olive", "FAIL": "tab:red", "ERROR": "tab:purple"}

SECTION_HTML = """
<h2 id="lifetime">Verification across the life</h2>
{% for r in results %}
<h3 id="lifetime-{{ r.id }}">{{ r.id }}: {{ r.verdict }}</h3>
<p>{{ r.message }}. Epochs every {{ r.step }} plus the days of extreme beta angle and longest eclipse, each from the
long-term orbit (mean elements, {{ r.activity }} solar activity; {{ r.propagation }} s for the propagations and budgets);
{{ r.cases }} case(s) per scenario and epoch. An epoch passes when none of {{ r.children|join(', ') }} FAILS or errs there
and the momentum budget holds. Margin: the worst re-verified requirement's margin divided by its threshold (its worst
case; negative: it fails).</p>
<p>Altitude: mean perigee at {{ r.altitude.activity }} activity down to {{ r.altitude.perigee_min_km }} km on day
{{ r.altitude.t_min_days }} against the minimum {{ r.altitude.minimum_km }} km (margin {{ r.altitude.margin_km }} km):
{{ 'holds' if r.altitude.holds else 'fails' }}.</p>
<img alt="{{ r.id }} margin and verdict per epoch against mission time" src="data:image/png;base64,{{ r.plot }}">
<table class="lifetime">
<thead><tr><th>date</th><th>month</th><th>why</th><th>verdict</th><th>margin</th><th>binding</th>
{% for c in r.children %}<th>{{ c }}</th>{% endfor %}
<th>beta [deg]</th><th>eclipse [min]</th><th>LTAN [h]</th><th>perigee [km]</th>
<th>momentum per orbit [mNms]</th><th>removable [mNms]</th><th>peak wheel [mNms]</th></tr></thead>
<tbody>
{% for e in r.epochs %}<tr><td>{{ e.date }}</td><td class="num">{{ e.month }}</td><td>{{ e.reasons }}</td>
<td class="{{ e.verdict }}">{{ e.verdict }}</td><td class="num">{{ e.margin }}</td><td>{{ e.binding }}</td>
{% for c in e.children %}<td class="{{ c.verdict }}" title="worst {{ c.worst }}, {{ c.failed }} of {{ c.cases }} failing">{{ c.verdict }}<br><small>{{ c.worst }}</small></td>{% endfor %}
<td class="num">{{ e.beta }}</td><td class="num">{{ e.eclipse }}</td><td class="num">{{ e.ltan }}</td>
<td class="num">{{ e.perigee }}</td><td class="num">{{ e.accumulated }}</td><td class="num">{{ e.removable }}</td>
<td class="num {{ '' if e.momentum_holds else 'FAIL' }}">{{ e.peak }}</td></tr>
{% endfor %}</tbody>
</table>
{% endfor %}
"""


def plot(result) -> FigureJob:
    """PNG: each epoch's margin against mission time, coloured by its verdict, and its beta angle
    and longest eclipse below (drawn by :func:`~.plots.draw`)."""
    return FigureJob(_draw_plot, {
        "months": np.array([r.epoch.t_s / MONTH for r in result.rows]),
        "margins": np.array([np.nan if r.margin is None else r.margin for r in result.rows], float),
        "verdicts": [r.verdict for r in result.rows], "passed": [r.passed for r in result.rows],
        "beta": np.array([r.epoch.beta_deg for r in result.rows]),
        "ecl": np.array([r.epoch.eclipse_min for r in result.rows]), "rid": result.verdict.requirement_id})


def _draw_plot(months: np.ndarray, margins: np.ndarray, verdicts: list[str], passed: list[bool], beta: np.ndarray,
               ecl: np.ndarray, rid: str) -> str:
    from matplotlib.figure import Figure

    finite = margins[np.isfinite(margins)]
    edge = 2.0 * max(1.0, float(np.max(np.abs(finite))) if finite.size else 1.0)
    shown = np.clip(margins, -edge, edge)  # an infinite margin (a zero threshold) at the edge
    fig = Figure(figsize=(7.0, 4.2))
    ax, geo = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    ax.axhline(0.0, color="k", lw=0.8)
    ax.plot(months, shown, color="0.6", lw=0.8, zorder=1)
    for verdict, ok, x, y in zip(verdicts, passed, months, shown):
        ax.scatter([x], [y], color=VERDICT_COLOURS.get(verdict, "k"), marker="o" if ok else "x", s=36, zorder=3)
    for verdict, colour in VERDICT_COLOURS.items():
        ax.scatter([], [], color=colour, label=verdict)
    ax.legend(fontsize=7, ncol=4, loc="best")
    ax.set_yscale("symlog", linthresh=0.1)  # margins from a few per cent to thousands of thresholds
    ax.set_ylabel("worst margin / threshold\n(symmetric log)", fontsize=8)
    ax.set_title(f"{rid}: verdict and margin per epoch", fontsize=9)
    geo.plot(months, beta, "o-", color="tab:orange", ms=3, label="beta [deg]")
    geo.set_ylabel("beta [deg]", fontsize=8, color="tab:orange")
    twin = geo.twinx()
    twin.plot(months, ecl, "s-", color="tab:blue", ms=3)
    twin.set_ylabel("longest eclipse [min]", fontsize=8, color="tab:blue")
    geo.set_xlabel("mission time [months]")
    return png(fig)


def _epoch_rows(result) -> list[dict]:
    out = []
    for r in result.rows:
        e, b = r.epoch, r.momentum
        out.append({
            "date": e.utc[:10], "month": f"{e.t_s / MONTH:.1f}", "reasons": ", ".join(e.reasons), "verdict": r.verdict,
            "margin": _num(r.margin), "binding": r.binding or "",
            "children": [{"verdict": c["verdict"], "worst": f"{_num(c['worst'])} {c['unit']}".strip(),
                          "failed": c["failed"], "cases": c["cases"]} for c in r.children.values()],
            "beta": _num(e.beta_deg, 3), "eclipse": _num(e.eclipse_min, 3), "ltan": _num(e.ltan_h, 3),
            "perigee": _num(e.perigee_km, 4), "accumulated": _num(b.accumulated_Nms * 1e3, 3),
            "removable": _num(b.removable_Nms * 1e3, 3), "peak": _num(b.peak_wheel_Nms * 1e3, 3),
            "momentum_holds": b.holds})
    return out


def section(results: dict, plan, plots: dict[str, str] | None = None) -> Markup:
    """The HTML section (empty without a lifetime requirement); ``plots``: each requirement's
    :func:`plot` drawn already (else drawn here)."""
    if not results:
        return Markup("")
    by_id = {r.id: r for r in plan.requirements}
    items = []
    for rid, res in results.items():
        req, d = by_id[rid], res.design
        a = d.altitude
        items.append({
            "id": rid, "verdict": res.verdict.verdict, "message": res.verdict.message,
            "step": f"{_num(req.params.step(plan.profile) / MONTH, 3)} month(s)", "activity": d.activity,
            "propagation": _num(d.propagation_s, 3), "cases": req.params.cases(plan.profile), "children": list(d.children),
            "altitude": {"activity": a.activity, "perigee_min_km": _num(a.perigee_min_km, 4), "t_min_days": _num(a.t_min_days, 4),
                         "minimum_km": _num(a.minimum_km), "margin_km": _num(a.margin_km, 3), "holds": a.holds},
            "plot": plots[rid] if plots and rid in plots else draw(plot(res)), "epochs": _epoch_rows(res)})
    env = jinja2.Environment(autoescape=True, undefined=jinja2.StrictUndefined)
    return Markup(env.from_string(SECTION_HTML).render(results=items))


def results(results: dict) -> dict:
    """The ``lifetime`` part of ``results.json``: per requirement its verdict, verified life and epochs."""
    out = {}
    for rid, res in results.items():
        d = res.design
        a = d.altitude
        out[rid] = {
            "verdict": res.verdict.verdict, "verified_life_days": res.life_s / 86400.0, "span_days": d.span_s / 86400.0,
            "activity": d.activity, "propagation_s": d.propagation_s,
            "altitude": {"activity": a.activity, "minimum_km": a.minimum_km, "perigee_min_km": a.perigee_min_km,
                         "t_min_days": a.t_min_days, "below_days": a.below_days, "reentry_days": a.reentry_days,
                         "margin_km": a.margin_km, "holds": a.holds},
            "epochs": [{
                "date": r.epoch.utc, "label": r.epoch.label, "t_days": r.epoch.t_s / 86400.0, "reasons": list(r.epoch.reasons),
                "verdict": r.verdict, "passed": r.passed, "margin": r.margin, "binding": r.binding,
                "beta_deg": r.epoch.beta_deg, "eclipse_min": r.epoch.eclipse_min, "ltan_h": r.epoch.ltan_h,
                "perigee_km": r.epoch.perigee_km, "apogee_km": r.epoch.apogee_km, "requirements": r.children,
                "momentum": {"accumulated_Nms": r.momentum.accumulated_Nms, "removable_Nms": r.momentum.removable_Nms,
                             "removal_ratio": r.momentum.removal_ratio, "peak_wheel_Nms": r.momentum.peak_wheel_Nms,
                             "h_max_Nms": r.momentum.h_max_Nms, "by_torque_Nms": r.momentum.by_torque_Nms,
                             "holds": r.momentum.holds}}
                for r in res.rows]}
    return out


def frame(results: dict) -> pd.DataFrame:
    """``lifetime.csv``: one row per requirement, epoch and re-verified requirement."""
    rows = []
    for rid, res in results.items():
        for r in res.rows:
            for cid, c in r.children.items():
                rows.append({"requirement": rid, "date": r.epoch.utc, "t_days": r.epoch.t_s / 86400.0,
                             "reasons": " ".join(r.epoch.reasons), "epoch_verdict": r.verdict, "epoch_margin": r.margin,
                             "child": cid, "child_verdict": c["verdict"], "child_worst": c["worst"],
                             "child_margin": c["margin"], "unit": c["unit"], "failed": c["failed"], "cases": c["cases"],
                             "beta_deg": r.epoch.beta_deg, "eclipse_min": r.epoch.eclipse_min,
                             "momentum_ratio": r.momentum.removal_ratio, "peak_wheel_Nms": r.momentum.peak_wheel_Nms})
    return pd.DataFrame(rows)
