"""The sensitivity profile in the report: the HTML section ``assumptions``, ``sensitivity.csv`` and
the ``sensitivity`` part of ``results.json`` (from :class:`gnbverify.execution.sensitivity.SensitivityResult`)."""

from __future__ import annotations

import itertools

import jinja2
import pandas as pd
from markupsafe import Markup

from .text import number_text as _num

SECTION_HTML = """
<h2 id="assumptions">Assumptions and sensitivity</h2>
<p>Profile <b>sensitivity</b>: the nominal run and {{ n_variants }} variants of {{ n_assumptions }} assumptions from the
register ({% for f in registers %}<code>{{ f }}</code>{% if not loop.last %}, {% endif %}{% endfor %}), one value changed
at a time, every other value nominal. Each runs the scenarios' <b>{{ base }}</b> case counts
({% for s, n in counts.items() %}{{ s }}: {{ n }}{% if not loop.last %}, {% endif %}{% endfor %}) with the nominal cases'
seeds; {{ finished }} of {{ planned }} cases finished. Each end of an assumption's range (or alternative) is run; nothing
in between (no bisection). For an assumption on a threshold the value at which the outcome changes is exact: the
nominal sample's worst metric.</p>
<p class="rule">{{ rule }}</p>
{% if unused %}<p>Assumptions with no variant in this run: {% for aid, why in unused %}{{ aid }} ({{ why }}){% if not loop.last %},
{% endif %}{% endfor %}.</p>{% endif %}

<h3 id="assumptions-summary">Which outcomes hold whatever the assumptions</h3>
<table id="sensitivity-summary">
<thead><tr><th>requirement</th><th>level</th><th>nominal outcome</th><th>failed / cases</th><th>worst (nominal)</th>
<th>over the plausible ranges</th></tr></thead>
<tbody>
{% for s in summaries %}<tr class="{{ 'flips' if s.flips else 'holds' }}">
<td><a href="#assumptions-{{ s.id }}">{{ s.id }}</a></td><td>{{ s.level }}</td>
<td class="outcome {{ s.nominal.outcome }}">{{ s.nominal.outcome }}</td><td class="num">{{ s.nominal.failed }} / {{ s.nominal.cases }}</td>
<td class="num">{{ s.nominal.worst_text }}</td><td>{{ s.statement }}</td></tr>
{% endfor %}</tbody>
</table>

{% for s in summaries %}
<details{% if s.flips %} open{% endif %}><summary id="assumptions-{{ s.id }}"><b>{{ s.id }}</b>: {{ s.statement }}</summary>
<table class="sensitivity">
<thead><tr><th>assumption</th><th>nominal</th><th>tried</th><th>outcome</th><th>failed / cases</th><th>worst</th><th>median</th>
<th>verdict at this count</th><th>flips</th><th>source</th></tr></thead>
<tbody>
<tr><td colspan="2">nominal</td><td></td><td class="outcome {{ s.nominal.outcome }}">{{ s.nominal.outcome }}</td>
<td class="num">{{ s.nominal.failed }} / {{ s.nominal.cases }}</td><td class="num">{{ s.nominal.worst_text }}</td>
<td class="num">{{ s.nominal.median_text }}</td><td>{{ s.nominal.verdict }}</td><td></td><td></td></tr>
{% for g in s.groups %}{% for r in g.rows %}<tr class="{{ 'flip' if r.flips else '' }}">
{% if loop.first %}<td rowspan="{{ g.rows|length }}"><b>{{ g.id }}</b><br><small>{{ g.name }}</small></td>
<td rowspan="{{ g.rows|length }}">{{ g.nominal }}</td>{% endif %}
<td>{{ r.end }}: {{ r.value }}</td><td class="outcome {{ r.outcome }}">{{ r.outcome }}</td>
<td class="num">{{ r.failed }} / {{ r.cases }}</td><td class="num">{{ r.worst_text }}</td><td class="num">{{ r.median_text }}</td>
<td>{{ r.verdict }}</td><td>{% if r.flips %}<b>flips</b>{% if r.flip_text %}<br><small>at {{ r.flip_text }}</small>{% endif %}{% endif %}</td>
{% if loop.first %}<td rowspan="{{ g.rows|length }}"><small><i>{{ g.basis }}</i>: {{ g.source }}</small></td>{% endif %}
</tr>
{% endfor %}{% endfor %}</tbody>
</table>
</details>
{% endfor %}

<h3 id="assumptions-register">The register</h3>
<table id="assumption-register">
<thead><tr><th>id</th><th>name</th><th>what</th><th>value</th><th>plausible range / alternatives</th><th>basis</th>
<th>source</th><th>why the range</th><th>affects</th></tr></thead>
<tbody>
{% for a in register %}<tr><td>{{ a.id }}</td><td>{{ a.name }}</td><td><code>{{ a.what }}</code></td><td>{{ a.value }}</td>
<td>{{ a.range }}</td><td>{{ a.basis }}</td><td class="text">{{ a.source }}</td><td class="text">{{ a.rationale }}</td>
<td>{{ a.affects }}</td></tr>
{% endfor %}</tbody>
</table>
"""

STYLE = """<style>
td.outcome.pass { background: #c8ecc8; } td.outcome.fail { background: #f5b7b1; }
td.outcome.error, td.outcome.incomplete { background: #d7b7f5; }
tr.flip td { border-top: 2px solid #c60; border-bottom: 2px solid #c60; }
p.rule { border-left: 4px solid #999; padding-left: 0.6em; }
</style>"""


def _with_unit(x: float | None, unit: str) -> str:
    text = _num(x)
    return f"{text} {unit}".strip() if text else ""


def _row(r) -> dict:
    return {"end": r.end, "value": r.value, "outcome": r.outcome, "failed": r.failed, "cases": r.cases,
            "worst_text": _with_unit(r.worst, r.unit), "median_text": _with_unit(r.median, r.unit), "verdict": r.verdict,
            "flips": r.flips, "flip_text": _with_unit(r.flip_at, r.unit) if r.flip_at is not None else ""}


def _what(a) -> str:
    if a.on_requirement:
        return f"{a.cfg.requirement} {a.cfg.path}"
    return a.cfg.path + (f" in {', '.join(a.cfg.scenarios)}" if a.cfg.scenarios else "")


def _range(a) -> str:
    if a.numeric:
        return " to ".join(_written(x) for x in a.cfg.range)
    return ", ".join(f"{e.name}" + ("" if e.name == str(e.text) else f" = {_written(e.text)}") for e in a.ends)


def _written(x) -> str:
    if isinstance(x, list):
        return "[" + ", ".join(_written(v) for v in x) + "]"
    return str(x).lower() if isinstance(x, bool) else str(x)


def section(result) -> Markup:
    """The HTML section (id ``assumptions``), self-contained (its own small style block)."""
    design = result.design
    summaries = []
    for s in result.summaries:
        groups = []
        for aid, rows in itertools.groupby(s.rows, key=lambda r: r.assumption_id):
            a = result.assumption(aid)
            nominal = a.value_text() + (f" ({a.cfg.value_name})" if a.cfg.value_name else "")
            groups.append({"id": aid, "name": a.cfg.name, "nominal": nominal, "basis": a.cfg.basis.replace("_", " "),
                           "source": a.cfg.source, "rows": [_row(r) for r in rows]})
        summaries.append({"id": s.requirement_id, "level": s.level, "nominal": _row(s.nominal), "statement": s.statement(),
                          "flips": bool(s.flips), "groups": groups})
    register = [{"id": a.id, "name": a.cfg.name, "what": _what(a),
                 "value": a.value_text() + (f" ({a.cfg.value_name})" if a.cfg.value_name else ""), "range": _range(a),
                 "basis": a.cfg.basis.replace("_", " "), "source": a.cfg.source, "rationale": a.cfg.rationale,
                 "affects": ", ".join(_affects(result, a))} for a in design.assumptions]
    env = jinja2.Environment(autoescape=True, undefined=jinja2.StrictUndefined)
    from ..execution.sensitivity import FLIP_RULE

    html = env.from_string(SECTION_HTML).render(
        n_variants=len(design.variants), n_assumptions=len(design.assumptions), registers=[str(f) for f in design.files],
        base="quick", counts=result.case_counts, finished=result.cases_finished, planned=result.cases_planned,
        rule=FLIP_RULE, unused=design.unused, summaries=summaries, register=register)
    return Markup(STYLE + html)


def _affects(result, a) -> list[str]:
    ids = {rid for v in result.design.variants if v.assumption.id == a.id for rid in v.requirement_ids}
    return [s.requirement_id for s in result.summaries if s.requirement_id in ids]


def frame(result) -> pd.DataFrame:
    """``sensitivity.csv``: one row per requirement and variant (and its nominal row)."""
    out = []
    for s in result.summaries:
        for r in (s.nominal, *s.rows):
            a = result.assumption(r.assumption_id) if r.assumption_id else None
            out.append({
                "requirement": r.requirement_id, "level": s.level, "variant": r.label, "assumption": r.assumption_id or "",
                "name": a.cfg.name if a else "", "what": _what(a) if a else "", "end": r.end, "value": r.value,
                "nominal_value": a.value_text() if a else "", "outcome": r.outcome, "nominal_outcome": s.nominal.outcome,
                "flips": r.flips, "flip_at": r.flip_at, "verdict": r.verdict, "cases": r.cases, "failed": r.failed,
                "errors": r.errors, "pass_fraction": r.pass_fraction, "worst": r.worst, "median": r.median,
                "margin": r.margin,
                "unit": r.unit, "basis": a.cfg.basis if a else "", "source": a.cfg.source if a else "",
            })
    return pd.DataFrame(out)


def results(result) -> dict:
    """The ``sensitivity`` part of ``results.json``."""
    from ..execution.sensitivity import BASE_PROFILE, FLIP_RULE

    design = result.design
    return {
        "rule": FLIP_RULE, "base_profile": BASE_PROFILE, "case_counts": result.case_counts,
        "cases_planned": result.cases_planned, "cases_finished": result.cases_finished,
        "registers": [str(f) for f in design.files], "unused": [list(u) for u in design.unused],
        "assumptions": [{"id": a.id, "name": a.cfg.name, "path": a.cfg.path, "requirement": a.cfg.requirement,
                         "value": a.cfg.value, "value_name": a.cfg.value_name, "range": a.cfg.range,
                         "alternatives": a.cfg.alternatives, "basis": a.cfg.basis, "source": a.cfg.source,
                         "rationale": a.cfg.rationale, "affects": _affects(result, a),
                         "scenarios": list(a.cfg.scenarios)} for a in design.assumptions],
        "summary": [{"requirement": s.requirement_id, "level": s.level, "nominal_outcome": s.nominal.outcome,
                     "statement": s.statement(), "flips": [r.label for r in s.flips],
                     "undetermined": [r.label for r in s.undetermined]} for s in result.summaries],
        "rows": frame(result).to_dict("records"),
    }


__all__ = ["frame", "results", "section"]
