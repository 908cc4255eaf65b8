"""The report's figures, as embedded PNGs: the metric across cases by group, the worst case's time
series with the samples that count shaded, and the metric against each dispersed parameter.

Each figure is made in two steps, so that the figures can be drawn in worker processes while the
parent writes the other report files (:mod:`.render`): ``case_strip``, ``worst_series`` and
``driver_scatter`` gather what a figure shows into a :class:`FigureJob` (plain values and
arrays, numpy only, cheap to send to a worker), and :func:`draw` turns a job into the PNG with
matplotlib, imported only there.
"""

from __future__ import annotations

import base64
import io
import math
import re
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ..config.units import UnitError, to_si
from .drivers import classes

if TYPE_CHECKING:  # matplotlib is imported where a figure is drawn
    from matplotlib.figure import Figure

GROUP_COLOURS = ("tab:blue", "tab:orange", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan", "tab:gray")


class FigureJob(NamedTuple):
    """A figure to draw: the module-level function that draws it and its keyword arguments."""

    draw: Callable[..., str]
    args: dict


def draw(job: FigureJob) -> str:
    """The job's figure as base64 PNG."""
    return job.draw(**job.args)


def png(fig: Figure, tight: bool = True) -> str:
    """The figure as base64 PNG (for a data URI); ``tight`` crops it to its content (a second
    rendering pass: the grid of driver scatter plots is laid out by hand instead)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight" if tight else None)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def _shown(vals: np.ndarray, thr: float) -> tuple[np.ndarray, float, float, int]:
    """Values to draw (infinite ones at the edge), the axis range, and how many are infinite."""
    finite = vals[np.isfinite(vals)]
    span = np.concatenate([finite, [thr]])
    lo, hi = float(span.min()), float(span.max())
    pad = 0.05 * (hi - lo) if hi > lo else max(abs(hi), 1.0) * 0.05
    shown = np.where(np.isposinf(vals), hi + pad, np.where(np.isneginf(vals), lo - pad, vals))
    return shown, lo - 2 * pad, hi + 2 * pad, int(np.sum(np.isinf(vals)))


def case_strip(req, cases: Sequence, labels: Mapping[str, str]) -> FigureJob | None:
    """PNG of the metric of every case against the threshold: one row per scenario/grid group,
    coloured by group; failing cases as crosses (None without a case free of error)."""
    cs = [c for c in cases if c.status != "error"]
    if not cs:
        return None
    groups = list(dict.fromkeys(c.group for c in cs))
    return FigureJob(_draw_case_strip, {
        "vals": np.array([req.to_unit(c.metric) for c in cs], float), "fails": np.array([c.status == "fail" for c in cs]),
        "row": np.array([groups.index(c.group) for c in cs]), "names": [labels.get(g, g) for g in groups],
        "thr": req.to_unit(req.threshold), "threshold": f"threshold {req.check.compare} {req.cfg.threshold}",
        "rid": req.id, "unit": req.unit})


def _draw_case_strip(vals: np.ndarray, fails: np.ndarray, row: np.ndarray, names: list[str], thr: float,
                     threshold: str, rid: str, unit: str) -> str:
    from matplotlib.figure import Figure

    shown, lo, hi, n_inf = _shown(vals, thr)
    fig = Figure(figsize=(6.4, 1.2 + 0.45 * len(names)))
    ax = fig.add_subplot()
    jitter = np.random.default_rng(0).uniform(-0.28, 0.28, vals.size)
    alpha = 0.85 if vals.size <= 200 else 0.45
    for g in range(len(names)):
        colour = GROUP_COLOURS[g % len(GROUP_COLOURS)]
        sel = row == g
        ax.scatter(shown[sel & ~fails], g + jitter[sel & ~fails], color=colour, s=14, alpha=alpha, zorder=3)
        ax.scatter(shown[sel & fails], g + jitter[sel & fails], color=colour, marker="x", s=22, alpha=alpha, zorder=3)
    ax.set_yticks(range(len(names)), names, fontsize=7)
    ax.set_ylim(-0.6, len(names) - 0.4)
    ax.invert_yaxis()
    ax.set_xlim(lo, hi)
    ax.axvline(thr, color="k", ls="--", lw=0.9, label=threshold)
    ax.scatter([], [], color="0.4", s=14, label="pass")
    ax.scatter([], [], color="0.4", marker="x", s=22, label="fail")
    ax.set_xlabel(f"{rid} metric [{unit or '-'}]" + (f"  ({n_inf} infinite, drawn at the edge)" if n_inf else ""))
    ax.set_title(f"{rid}: metric of {vals.size} cases by scenario/grid group", fontsize=10)
    ax.legend(fontsize=7, loc="best")
    return png(fig)


def _unit_scale(label: str, kind: str) -> float | None:
    """SI size of the unit in brackets at the end of a series label, when it is of ``kind``."""
    m = re.search(r"\[([^\]]+)\]\s*$", label)
    if m is None:
        return None
    try:
        return to_si(f"1 {m.group(1)}", kind)
    except UnitError:
        return None


def worst_series(req, series, case_id: str | None) -> FigureJob | None:
    """PNG of the worst case's time series: the modes the check evaluates and its further
    windows shaded (:class:`~gnbverify.checks.SeriesView`), the threshold drawn when the series
    has its unit (None without a series)."""
    if series is None:
        return None
    t, y, label, shading = series
    return FigureJob(_draw_worst_series, {"t": t, "y": y, "label": label, "shading": shading, "kind": req.check.kind,
                                          "threshold_si": req.threshold, "threshold": req.cfg.threshold,
                                          "rid": req.id, "case_id": case_id})


def _draw_worst_series(t, y, label: str, shading: Mapping, kind: str, threshold_si: float, threshold: str, rid: str,
                       case_id: str | None) -> str:
    from matplotlib.figure import Figure

    from ..simulation.output import shade

    fig = Figure(figsize=(6.4, 2.8))
    ax = fig.add_subplot()
    t = np.asarray(t, float)
    scale = 3600.0 if t.size and t[-1] > 3 * 3600 else 60.0
    ax.plot(t / scale, y, "k", lw=0.8)
    shade(ax, shading.get("modes", {}), shading.get("windows", {}), scale=scale)
    unit = _unit_scale(label, kind)
    if unit is not None:
        ax.axhline(threshold_si / unit, color="r", ls="--", lw=0.9, label=f"threshold {threshold}")
    finite = np.asarray(y, float)[np.isfinite(y)]
    if finite.size and finite.min() > 0 and finite.max() / finite.min() > 1e3 and kind == "angle":
        ax.set_yscale("log")
    ax.set_xlabel("time [h]" if scale == 3600.0 else "time [min]")
    ax.set_ylabel(label, fontsize=8)
    ax.set_title(f"{rid}: worst case {case_id} (shaded: the samples the check evaluates)", fontsize=9)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="best", ncol=2)
    return png(fig)


def driver_scatter(req, analysis: Mapping, parameters: Sequence, cases: Sequence,
                   rows: Mapping[str, int]) -> FigureJob:
    """PNG grid: the metric against each scored parameter (best separating first), failing (or
    marginal) cases in red, the threshold dashed, each parameter's best rule shaded."""
    by_label = {p.label: p for p in parameters}
    scored = [r for r in analysis["parameters"] if r["parameter"] in by_label]
    valid = [c for c in cases if c.status != "error" and c.case_id in rows]
    idx = np.array([rows[c.case_id] for c in valid], int)
    panels = []
    for r in scored:
        p = by_label[r["parameter"]]
        rho = "" if r["spearman"] is None else f"rho {r['spearman']:+.2f}, "
        panels.append({"x": p.values[idx], "categories": p.categories, "period": p.period, "rule": r["rule"],
                       "driver": r["driver"],
                       "title": f"{'* ' if r['driver'] else ''}{r['parameter']}\n{rho}J {r['youden_j']:.2f}, "
                                f"p {r['p_value']:.2g}"})
    return FigureJob(_draw_driver_scatter, {
        "vals": np.array([req.to_unit(c.metric) for c in valid], float), "positive": classes(req, valid)[0],
        "thr": req.to_unit(req.threshold), "panels": panels,
        "title": f"{req.id}: metric [{req.unit or '-'}] against each parameter ({analysis['classes']} cases as red "
                 f"crosses; shaded: best one-split rule; * a driver)"})


def _draw_driver_scatter(vals: np.ndarray, positive: np.ndarray, thr: float, panels: list[dict], title: str) -> str:
    from matplotlib.figure import Figure

    shown, lo, hi, _ = _shown(vals, thr)
    ncol = 4
    nrow = math.ceil(len(panels) / ncol)
    fig = Figure(figsize=(2.6 * ncol, 2.1 * nrow))
    axes = fig.subplots(nrow, ncol, sharey=True, squeeze=False).ravel()  # one metric axis: labels on the left only
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    axes[0].set_ylim(lo, hi)  # once: the shared axes take it (per panel it was passed to every sibling again)
    for panel, ax in zip(panels, axes):
        x, categories, rule = panel["x"], panel["categories"], panel["rule"]
        ax.plot(x[~positive], shown[~positive], ".", ms=3, color="tab:green", alpha=0.6)
        ax.plot(x[positive], shown[positive], "x", ms=4, color="tab:red", alpha=0.8)
        ax.axhline(thr, color="k", ls="--", lw=0.7)
        span = "0.85" if panel["driver"] else "0.93"
        xmin, xmax = np.nanmin(x), np.nanmax(x)
        if categories is not None:
            for c in (j for j, name in enumerate(categories) if name in rule["values"]):
                ax.axvspan(c - 0.4, c + 0.4, color=span, zorder=0)
            ax.set_xticks(range(len(categories)), [c.split(" (")[0] for c in categories], fontsize=5, rotation=20)
        elif rule["type"] == "below":
            ax.axvspan(xmin, rule["split"], color=span, zorder=0)
        elif rule["type"] == "above":
            ax.axvspan(rule["split"], xmax, color=span, zorder=0)
        elif rule["low"] <= rule["high"]:
            ax.axvspan(rule["low"], rule["high"], color=span, zorder=0)
        else:
            ax.axvspan(rule["low"], panel["period"], color=span, zorder=0)
            ax.axvspan(0.0, rule["high"], color=span, zorder=0)
        ax.set_title(panel["title"], fontsize=7)
        ax.tick_params(labelsize=6)
    fig.suptitle(title, fontsize=9)
    height = 2.1 * nrow  # margins in inches: the title above, the group names below
    fig.subplots_adjust(left=0.05, right=0.99, bottom=0.55 / height, top=1 - 0.85 / height, hspace=0.9, wspace=0.3)
    return png(fig, tight=False)
