"""The jinja2 template of ``traceability.html`` (self-contained: inline CSS and script, PNGs as data URIs)."""

TRACEABILITY_HTML = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>gnbverify traceability report {{ run_id }}</title>
<style>
body { font-family: system-ui, sans-serif; margin: 1.5em 2em; color: #222; max-width: 1400px; }
table { border-collapse: collapse; margin: 1em 0; }
th, td { border: 1px solid #bbb; padding: 4px 6px; vertical-align: top; text-align: left; font-size: 0.85em; }
th { background: #eee; }
table.fit { width: 100%; table-layout: fixed; }
table.fit td, table.fit th { overflow-wrap: anywhere; }
table.info th { width: 13em; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.verdict { font-weight: bold; }
.PASS, .VERIFIED-BY-EVIDENCE, td.pass { background: #c8ecc8; } .FAIL, td.fail { background: #f5b7b1; }
.INCONCLUSIVE, .MISSING-EVIDENCE { background: #fde9a9; } .ERROR, td.error { background: #d7b7f5; }
.GOAL-NOT-MET { background: #f9d3a8; } .NOT-RUN { background: #ddd; } .INCOMPLETE { background: #ffd27f; }
p.banner { border: 3px solid #c60; background: #fff0d9; padding: 0.6em; font-weight: bold; }
.flag { color: #a00; font-weight: bold; }
code, pre { font-family: ui-monospace, monospace; font-size: 0.85em; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; }
section.req { border-top: 2px solid #999; margin-top: 2em; }
img { max-width: 100%; border: 1px solid #ddd; margin: 0.3em; }
img.small { max-width: 640px; }
ul.tree { list-style: none; padding-left: 1.2em; } ul.tree li { margin: 0.2em 0; }
div.scroll { overflow-x: auto; max-height: 80vh; overflow-y: auto; }
#case-table th { cursor: pointer; position: sticky; top: 0; }
#case-table th[aria-sort=ascending]::after { content: " \\25B2"; }
#case-table th[aria-sort=descending]::after { content: " \\25BC"; }
nav a { margin-right: 1em; }
</style>
</head>
<body>
<h1>ADCS requirement verification: traceability report</h1>
{% if totals.overall == "INCOMPLETE" %}<p class="banner">INCOMPLETE: the run was interrupted after {{ totals.cases }} of
{{ totals.planned }} cases. The verdicts below are over the finished cases only and verify nothing. Finish the run with
<code>{{ totals.resume }}</code>.</p>{% endif %}
<p>Run <code>{{ run_id }}</code>, profile <b>{{ provenance.profile }}</b>{% if provenance.single_case %}, single case
<code>{{ provenance.single_case }}</code> (a reproduction, not a verification){% endif %}.
{{ totals.cases }} cases run, {{ totals.errors }} crashed. Overall: <span class="verdict {{ totals.css }}">{{ totals.overall }}</span>
(exit code {{ exit_code }}).</p>
{% if left_out %}<p class="flag">Not run{% if provenance.single_case %} by <code>--case</code>{% else %} in this profile{% endif %}: {% for rid, why in left_out.items() %}{{ rid }} ({{ why }}){% if not loop.last %}; {% endif %}{% endfor %}.</p>{% endif %}
<p>Probability is the fraction of cases a metric must be contained in; confidence is the statistical confidence
with which the finite sample shows it (Clopper-Pearson lower bound on the success probability). Cases are grouped by
scenario and grid point; the verdict is the worst group's. Verdicts: PASS, FAIL, INCONCLUSIVE (too few cases), ERROR
(a case crashed), GOAL NOT MET (a <i>should</i> that fails), NOT RUN (reserved), INCOMPLETE (not every case ran),
VERIFIED BY EVIDENCE / MISSING EVIDENCE (inspection, demonstration or test outside the simulation). Beside ERROR and
INCOMPLETE, the verdict over the cases that ran without error. p90 and p99.73: the metric level that 90 % and 99.73 %
of the cases are on the compliant side of.</p>
<nav><a href="#verdicts">Verdicts</a><a href="#tree">Requirement tree</a><a href="#cases">Cases</a><a href="#provenance">Provenance</a></nav>

<h2 id="verdicts">Verdicts</h2>
<table id="verdict-table" class="fit">
<colgroup><col style="width:9%"><col style="width:9%"><col style="width:25%"><col style="width:12%"><col style="width:10%">
<col style="width:10%"><col style="width:7%"><col style="width:8%"><col style="width:10%"></colgroup>
<thead><tr><th>id</th><th>verdict</th><th>requirement</th><th>check, threshold</th><th>worst (margin)</th>
<th>median / p90 / p99.73</th><th>failed / cases (errors)</th><th>P / C <small>(CP lower bound)</small></th>
<th>worst case (seed)</th></tr></thead>
<tbody>
{% for r in rows %}<tr>
<td><a href="#{{ r.id }}">{{ r.id }}</a><br><small>{{ r.level }}{% if r.parent %}, derived from {{ r.parent }}{% endif %}</small></td>
<td class="verdict {{ r.css }}">{{ r.verdict }}{% if r.verdict_valid_cases %}<br><small>{{ r.verdict_valid_cases }} over the
cases without error</small>{% endif %}{% if r.failing_below %}<br><small class="flag">derived failing: {{ r.failing_below|join(", ") }}</small>{% endif %}</td>
<td>{{ r.text }}</td>
<td>{% if r.check %}<code>{{ r.check }}</code><br>{{ r.compare }} {{ r.threshold }}{% elif r.by_evidence %}{{ r.method }} (evidence){% endif %}</td>
<td class="num">{{ r.worst_text }}{% if r.margin_text %}<br><small>({{ r.margin_text }})</small>{% endif %}{% if r.also %}<br><small>{{ r.also }}</small>{% endif %}</td>
<td class="num">{% if r.levels %}{{ r.levels.median }} / {{ r.levels.p90 }} / {{ r.levels.p99_73 }}{% endif %}</td>
<td class="num">{% if r.check %}{{ r.cases_failed }} / {{ r.cases_run }}{% if r.cases_error %} ({{ r.cases_error }}){% endif %}{% endif %}</td>
<td>{{ r.pc_text }}{% if r.cp_text %}<br><small>({{ r.cp_text }})</small>{% endif %}</td>
<td>{% if r.worst_case %}<a href="#case-{{ r.worst_case|replace('/', '-') }}"><code>{{ r.worst_case }}</code></a>{% endif %}{% if r.worst_seed %}<br><small>seed {{ r.worst_seed }}</small>{% endif %}</td>
</tr>
{% endfor %}</tbody>
</table>

<h2 id="tree">Requirement tree</h2>
<p>Each derived requirement under the requirement(s) it serves (<code>parent:</code>); a requirement is flagged when one
derived from it fails.</p>
{% macro branch(nodes) %}<ul class="tree">{% for n in nodes %}<li><a href="#{{ n.id }}">{{ n.id }}</a>
<span class="verdict {{ n.css }}">{{ n.verdict }}</span> {{ n.text }}{% if n.failing_below %}
<span class="flag">derived requirement(s) failing: {{ n.failing_below|join(", ") }}</span>{% endif %}
{% if n.children %}{{ branch(n.children) }}{% endif %}</li>{% endfor %}</ul>{% endmacro %}
{{ branch(tree) }}

{% for r in rows %}
<section class="req" id="{{ r.id }}">
<h2>{{ r.id }} <span class="verdict {{ r.css }}">{{ r.verdict }}</span>{% if r.verdict_valid_cases %}
<small>({{ r.verdict_valid_cases }} over the cases without error)</small>{% endif %}</h2>
<p><b>{{ r.level }}</b>: {{ r.text }}</p>
{% if r.failing_below %}<p class="flag">Derived from this requirement and failing: {% for c in r.failing_below %}<a href="#{{ c }}">{{ c }}</a>{% if not loop.last %}, {% endif %}{% endfor %}.</p>{% endif %}
<table class="info fit">
<tr><th>source</th><td>{{ r.source }}</td></tr>
<tr><th>method</th><td>{{ r.method }}</td></tr>
{% if r.parent %}<tr><th>derived from</th><td>{% for p in r.parent.split() %}<a href="#{{ p }}">{{ p }}</a> {% endfor %}</td></tr>{% endif %}
{% if r.rationale %}<tr><th>rationale</th><td>{{ r.rationale }}</td></tr>{% endif %}
{% if r.check %}<tr><th>check</th><td><code>{{ r.check }}</code>: {{ r.check_doc }}{% if r.params %}<br>parameters: <code>{{ r.params }}</code>{% endif %}</td></tr>
<tr><th>pass condition</th><td>metric {{ r.compare }} {{ r.threshold }}</td></tr>
<tr><th>scenarios</th><td>{{ r.scenarios }}</td></tr>{% endif %}
<tr><th>{% if r.by_evidence %}evidence{% else %}result{% endif %}</th><td>{{ r.message }}</td></tr>
{% if r.worst_text %}<tr><th>worst case</th><td>{{ r.worst_text }} (margin {{ r.margin_text }}) in <a href="#case-{{ r.worst_case|replace('/', '-') }}"><code>{{ r.worst_case }}</code></a>, seed {{ r.worst_seed }}</td></tr>{% endif %}
{% if r.also %}<tr><th>beside the metric (not judged)</th><td>worst {{ r.also }}</td></tr>{% endif %}
{% if r.levels %}<tr><th>metric over the cases</th><td>worst {{ r.worst_text }}; median {{ r.levels.median }}{{ r.unit_text }},
p90 {{ r.levels.p90 }}{{ r.unit_text }}, p99.73 {{ r.levels.p99_73 }}{{ r.unit_text }}</td></tr>{% endif %}
{% if r.probability_text %}<tr><th>success criterion</th><td>{{ r.probability_text }}</td></tr>{% endif %}
{% if r.reproduce_worst %}<tr><th>reproduce the worst case</th><td><code>{{ r.reproduce_worst }}</code></td></tr>{% endif %}
</table>
{% if r.groups|length > 1 %}<table class="groups"><thead><tr><th>group (scenario / grid point)</th><th>verdict</th><th>cases</th>
<th>failed</th><th>errors</th><th>worst{{ r.unit_text }}</th><th>median{{ r.unit_text }}</th></tr></thead><tbody>
{% for g in r.groups %}<tr><td>{{ g.label }}</td><td class="verdict {{ g.css }}">{{ g.verdict }}</td><td class="num">{{ g.cases }}</td>
<td class="num">{{ g.failed }}</td><td class="num">{{ g.errors }}</td><td class="num">{{ g.worst }}</td><td class="num">{{ g.median }}</td></tr>
{% endfor %}</tbody></table>{% endif %}
{% if r.failing %}<details class="failing"><summary>{{ r.cases_failed }} failing case(s), worst first{% if r.cases_failed > r.failing|length %} (the {{ r.failing|length }} worst here, every one in the <a href="#cases">case table</a>){% endif %}: series and the commands that reproduce each</summary>
<table class="fit"><colgroup><col style="width:14%"><col style="width:8%"><col style="width:8%"><col style="width:70%"></colgroup>
<thead><tr><th>case</th><th>metric{{ r.unit_text }}</th><th>time series</th><th>reproduce</th></tr></thead><tbody>
{% for c in r.failing %}<tr><td><a href="#{{ c.anchor }}">{{ c.case }}</a></td><td class="num">{{ c.metric }}</td>
<td>{% if c.series %}<a class="series" href="{{ c.series }}">{{ c.series.split('/')[-1] }}</a>{% else %}<small>not kept</small>{% endif %}</td>
<td><code>{{ c.run }}</code><br><code>{{ c.simulate }}</code></td></tr>
{% endfor %}</tbody></table></details>{% endif %}
{% if r.errors %}<details open><summary>{{ r.errors|length }} case error(s)</summary>
<pre>{% for c in r.errors %}{{ c }}
{% endfor %}</pre></details>{% endif %}
{% if r.hist %}<img class="small" alt="{{ r.id }} metric across cases" src="data:image/png;base64,{{ r.hist }}">{% endif %}
{% if r.series %}<img class="small" alt="{{ r.id }} worst case time series" src="data:image/png;base64,{{ r.series }}">{% endif %}
{% if r.drivers %}<h3>What drives the {{ r.drivers.classes }} cases</h3>
<p class="drivers">{{ r.drivers.summary }}</p>
<details><summary>every parameter ({{ r.drivers.parameters|length }}), best separating first</summary>
<table class="drivers"><thead><tr><th>parameter</th><th>Spearman rho (p)</th><th>Youden J</th><th>permutation p (x {{ r.drivers.parameters|length }})</th>
<th>best one-split rule</th><th>{{ r.drivers.classes }} inside</th><th>others inside</th></tr></thead><tbody>
{% for d in r.drivers.parameters %}<tr{% if d.driver %} class="flag"{% endif %}><td>{{ d.parameter }}</td>
<td class="num">{% if d.spearman is not none %}{{ "%+.2f"|format(d.spearman) }} ({{ "%.2g"|format(d.spearman_p) }}){% else %}<small>{{ "circular" if d.circular else "-" }}</small>{% endif %}</td>
<td class="num">{{ "%.2f"|format(d.youden_j) }}</td><td class="num">{{ "%.2g"|format(d.p_value) }} ({{ "%.2g"|format(d.p_adjusted) }})</td>
<td>{{ d.rule_text }}</td><td class="num">{{ d.positive_inside }} / {{ d.positive }}</td><td class="num">{{ d.negative_inside }} / {{ d.negative }}</td></tr>
{% endfor %}</tbody></table>
<p><small>Youden J of the best one-split rule (a threshold, or an arc for an angle over a whole turn): the fraction of the
{{ r.drivers.classes }} cases it takes in minus the fraction of the others. The permutation p-value is the share of
{{ r.drivers.permutations }} random relabellings of the cases that separate as well; in brackets, times the number of
parameters (Bonferroni); a parameter is a driver when that is below 0.05.</small></p></details>
{% if r.drivers_png %}<img alt="{{ r.id }} metric against each parameter" src="data:image/png;base64,{{ r.drivers_png }}">{% endif %}
{% endif %}
</section>
{% endfor %}

<h2 id="cases">Cases</h2>
<p>Every case of the run. Click a column to sort; type to filter (case, group, seed or any value).</p>
<p><input id="case-filter" type="search" placeholder="filter the cases" size="30">
<select id="case-status"><option value="">every case</option><option value="fail">failing a requirement</option>
<option value="error">with an error</option><option value="pass">passing every requirement</option></select>
<span id="case-count"></span></p>
<div class="scroll"><table id="case-table" class="sortable">
<thead><tr><th>case</th><th>group</th><th>seed</th><th>status</th>{% for c in case_table.columns %}<th>{{ c }}</th>{% endfor %}
<th>time series</th><th>reproduce</th></tr></thead>
<tbody>
{% for c in case_table.rows %}<tr id="{{ c.anchor }}" data-status="{{ c.status }}"><td><code>{{ c.case }}</code></td><td>{{ c.group }}</td>
<td data-v="{{ c.seed }}"><small>{{ c.seed }}</small></td><td class="{{ c.status }}">{{ c.status }}</td>
{% for v in c.cells %}<td class="num {{ v.css }}" data-v="{{ v.v }}"{% if v.title %} title="{{ v.title }}"{% endif %}>{{ v.text }}</td>{% endfor %}
<td>{% if c.series %}<a class="series" href="{{ c.series }}">series</a>{% endif %}</td>
<td><details><summary>commands</summary><code>{{ c.run }}</code><br><code>{{ c.simulate }}</code></details></td></tr>
{% endfor %}</tbody>
</table></div>

{{ lifetime_section }}
{{ assumptions_section }}
<h2 id="provenance">Provenance</h2>
<table>
{% for k, v in provenance.items() %}<tr><th>{{ k }}</th><td><code>{{ v }}</code></td></tr>
{% endfor %}</table>
<h3>Configuration snapshot</h3>
{% for name, text in snapshot.items() %}<details><summary><code>{{ name }}</code></summary><pre>{{ text }}</pre></details>
{% endfor %}
<script>
(function () {
  var table = document.getElementById("case-table"), body = table.tBodies[0];
  var filter = document.getElementById("case-filter"), status = document.getElementById("case-status");
  function key(cell) {
    var v = cell.hasAttribute("data-v") ? cell.getAttribute("data-v") : cell.textContent.trim();
    var n = Number(v);
    return v !== "" && !isNaN(n) ? n : v;
  }
  function compare(a, b) {
    if (typeof a === "number" && typeof b === "number") return a - b;
    if (typeof a === "number") return -1;
    if (typeof b === "number") return 1;
    return a.localeCompare(b, undefined, {numeric: true});
  }
  Array.prototype.forEach.call(table.tHead.rows[0].cells, function (th, col) {
    th.addEventListener("click", function () {
      var asc = th.getAttribute("aria-sort") !== "ascending";
      Array.prototype.forEach.call(table.tHead.rows[0].cells, function (h) { h.removeAttribute("aria-sort"); });
      th.setAttribute("aria-sort", asc ? "ascending" : "descending");
      var rows = Array.prototype.slice.call(body.rows);
      rows.sort(function (r, s) { return compare(key(r.cells[col]), key(s.cells[col])) * (asc ? 1 : -1); });
      rows.forEach(function (r) { body.appendChild(r); });
    });
  });
  function apply() {
    var text = filter.value.toLowerCase(), want = status.value, shown = 0;
    Array.prototype.forEach.call(body.rows, function (r) {
      var ok = (!want || r.getAttribute("data-status") === want) && r.textContent.toLowerCase().indexOf(text) >= 0;
      r.style.display = ok ? "" : "none";
      shown += ok ? 1 : 0;
    });
    document.getElementById("case-count").textContent = shown + " of " + body.rows.length + " cases";
  }
  filter.addEventListener("input", apply);
  status.addEventListener("change", apply);
  apply();
})();
</script>
</body>
</html>
"""
