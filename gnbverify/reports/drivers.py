"""What drives the failures: which dispersed parameters separate a requirement's failing cases
from its passing ones.

For a requirement with failing (or, when none fail, marginal) cases, every parameter of
:mod:`.parameters` (each drawn component, LTAN, beta angle, vector magnitudes) is scored:

* **Spearman's rank correlation** of the metric with the parameter (``scipy.stats.spearmanr``,
  over the cases without error; infinite metrics rank last), with its p-value: a monotone trend
  of the metric, whether or not cases fail. Not given for circular parameters (an angle over a
  whole turn has no order).
* **Separation**: the best one-split rule on the parameter, a decision stump ``x <= s`` or
  ``x > s``, or, for a circular parameter, the best arc (the two cuts a circle needs), or, for
  the categorical scenario/grid group, the best set of groups, scored by
  Youden's J = (fraction of failing cases the rule takes in) - (fraction of passing cases it
  takes in). J is chosen over plain accuracy because failures are usually few (a stump that
  calls every case "pass" has high accuracy and says nothing) and over ROC-AUC because it comes
  with the interval a reader can act on ("fails mostly when the LTAN is between 4.2 h and
  8.9 h") and works on a circle. Any rule fits a small sample by chance, so each J comes with a
  permutation p-value (the same 999 relabellings of the cases for every parameter, seeded, so
  the report is reproducible) and a parameter counts as a driver only when that p-value,
  Bonferroni-corrected for the number of parameters, is below 0.05.

The summary sentence names the (at most three) drivers by J, or says that none separates the
cases better than chance.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence

import numpy as np

from .parameters import Parameter

PERMUTATIONS = 999
"""Label permutations behind each separation p-value (the smallest p-value is 1/1000)."""
SIGNIFICANCE = 0.05
"""Family-wise level (Bonferroni over the parameters) for a parameter to count as a driver."""
MARGINAL = 0.1
"""A passing case is marginal when its margin is below this fraction of the threshold's magnitude."""
TOP = 3
"""Drivers named in the summary."""


def _cut_sums(x: np.ndarray, labels: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sorted values, and the running sums ``S_k = F_k / F - P_k / P`` (failing and passing cases
    among the k lowest values) at the cuts between distinct values, for ``labels`` (one row per
    labelling; True = failing). Returns (sorted x, cut positions k, S at those cuts)."""
    order = np.argsort(x, kind="stable")
    xs = x[order]
    lab = labels[:, order]
    n_fail = lab.sum(axis=1, keepdims=True)
    fails = np.cumsum(lab, axis=1)  # integer counts: S is exact where a rule takes in every case of a class
    s = fails / n_fail - (np.arange(1, lab.shape[1] + 1) - fails) / (lab.shape[1] - n_fail)
    cuts = np.flatnonzero(xs[1:] != xs[:-1]) + 1  # k: the k lowest values below the cut
    return xs, cuts, s[:, cuts - 1]


def _best(s: np.ndarray, circular: bool) -> np.ndarray:
    """Youden's J of the best rule per labelling: a stump (max |S|) or an arc (max S - min S; a
    cut at the circle's wrap-around point has S = 0)."""
    if s.shape[1] == 0:
        return np.zeros(s.shape[0])
    if circular:
        return np.maximum(s.max(axis=1), 0.0) - np.minimum(s.min(axis=1), 0.0)
    return np.abs(s).max(axis=1)


def _rule(xs: np.ndarray, cuts: np.ndarray, s: np.ndarray, circular: bool, period: float | None) -> dict:
    """The best rule of the observed labelling, as an interval of the parameter."""
    mid = [(xs[k - 1] + xs[k]) / 2.0 for k in cuts]
    if not circular:
        j = int(np.argmax(np.abs(s)))
        return {"type": "below" if s[j] > 0 else "above", "split": float(mid[j])}
    # arcs: S with the wrap-around cut (S = 0) included; the failing-rich arc runs from the cut
    # at the minimum of S to the cut at its maximum, going up in x (through the wrap if needed)
    sw = np.concatenate([[0.0], s])
    at = [None] + mid
    lo, hi = int(np.argmin(sw)), int(np.argmax(sw))
    wrap_low = (xs[-1] + xs[0] + period) / 2.0 % period  # the cut across the circle's seam
    start = wrap_low if at[lo] is None else at[lo]
    end = wrap_low if at[hi] is None else at[hi]
    return {"type": "arc", "low": float(start % period), "high": float(end % period)}


def _inside(x: np.ndarray, rule: dict, period: float | None) -> np.ndarray:
    if rule["type"] == "below":
        return x <= rule["split"]
    if rule["type"] == "above":
        return x > rule["split"]
    lo, hi, xm = rule["low"], rule["high"], np.mod(x, period)
    return (xm > lo) & (xm <= hi) if lo <= hi else (xm > lo) | (xm <= hi)


def _categorical(codes: np.ndarray, labels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Youden's J of the best set of categories per labelling (the categories whose share of the
    failing cases exceeds their share of the passing ones), and that set for the first labelling."""
    cats = np.unique(codes)
    n_fail = labels.sum(axis=1, keepdims=True)
    n_pass = labels.shape[1] - n_fail
    excess = np.stack([(labels[:, codes == c].sum(axis=1, keepdims=True) / n_fail
                        - (~labels[:, codes == c]).sum(axis=1, keepdims=True) / n_pass)[:, 0] for c in cats], axis=1)
    return np.clip(excess, 0.0, None).sum(axis=1), cats[excess[0] > 0]


def _spearman(x: np.ndarray, metric: np.ndarray) -> tuple[float | None, float | None]:
    from scipy.stats import spearmanr

    if np.unique(x).size < 2 or np.unique(metric).size < 2:
        return None, None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = spearmanr(x, metric)
    rho, p = float(r.statistic), float(r.pvalue)
    return (None, None) if math.isnan(rho) else (rho, p)


def describe_rule(p: Parameter, rule: dict) -> str:
    """The rule in words: ``ltan [h] between 4.2 and 8.9``."""
    if rule["type"] == "in":
        return f"{p.label} is {' or '.join(rule['values'])}"
    if rule["type"] == "below":
        return f"{p.label} <= {rule['split']:.4g}"
    if rule["type"] == "above":
        return f"{p.label} > {rule['split']:.4g}"
    through = f" (through {p.period:g} = 0)" if rule["low"] > rule["high"] else ""
    return f"{p.label} between {rule['low']:.4g} and {rule['high']:.4g}{through}"


def analyse(requirement_id: str, metrics: np.ndarray, labels: np.ndarray, what: str,
            parameters: Sequence[Parameter], rows: Sequence[int]) -> dict | None:
    """Score every parameter on a requirement's cases without error, given their ``metrics``
    (any consistent unit) and ``labels`` (True = failing, or marginal: ``what`` says which);
    ``rows[i]`` is case i's row in the parameters' values. None without both classes or without
    a varying parameter."""
    labels = np.asarray(labels, bool)
    rows = np.asarray(rows, int)
    n_pos = int(labels.sum())
    if n_pos == 0 or n_pos == labels.size:
        return None
    rng = np.random.default_rng(0)
    perms = np.array([rng.permutation(labels) for _ in range(PERMUTATIONS)])
    scored = []
    for p in parameters:
        x_all = p.values[rows]
        ok = np.isfinite(x_all)
        x, lab = x_all[ok], labels[ok]
        if np.unique(x).size < 2 or lab.all() or not lab.any():
            continue
        circular = p.period is not None
        if p.categories is not None:
            relabelled = perms[:, ok]
            relabelled = relabelled[relabelled.any(axis=1) & ~relabelled.all(axis=1)]  # both classes present
            j, chosen = _categorical(x, lab[None, :])
            j_obs = float(j[0])
            j_perm = _categorical(x, relabelled)[0]
            rule = {"type": "in", "values": [p.categories[int(c)] for c in chosen]}
            inside = np.isin(x, chosen)
            n_perm = len(relabelled)
        else:
            xs, cuts, s = _cut_sums(x, lab[None, :])
            j_obs = float(_best(s, circular)[0])
            from .separation import permuted_j_nb  # numba: not imported by `gnbverify list`

            order = np.argsort(x, kind="stable")
            j_perm, both = permuted_j_nb(perms, np.flatnonzero(ok)[order], xs[1:] != xs[:-1], circular)
            j_perm, n_perm = j_perm[both], int(both.sum())
            rule = _rule(xs, cuts, s[0], circular, p.period)
            inside = _inside(x, rule, p.period)
        p_value = (1 + int(np.sum(j_perm >= j_obs - 1e-12))) / (1 + n_perm)
        categorical = circular or p.categories is not None
        rho, rho_p = (None, None) if categorical else _spearman(x, metrics[ok])
        scored.append({"parameter": p.label, "name": p.name, "unit": p.unit, "source": p.source,
                       "circular": circular, "categorical": p.categories is not None, "spearman": rho, "spearman_p": rho_p, "youden_j": j_obs,
                       "p_value": p_value, "rule": rule, "rule_text": describe_rule(p, rule),
                       "positive_inside": int((inside & lab).sum()), "positive": int(lab.sum()),
                       "negative_inside": int((inside & ~lab).sum()), "negative": int((~lab).sum()),
                       "cases": int(ok.sum())})
    if not scored:
        return None
    m = len(scored)
    for r in scored:
        r["p_adjusted"] = min(1.0, r["p_value"] * m)
        r["driver"] = r["p_adjusted"] < SIGNIFICANCE
    scored.sort(key=lambda r: (-r["youden_j"], r["p_value"], r["parameter"]))
    drivers = [r for r in scored if r["driver"]][:TOP]
    verb = "fails" if what == "failing" else "is marginal"
    if drivers:
        parts = [f"{r['rule_text']} ({r['positive_inside']} of {r['positive']} {what} cases, "
                 f"{r['negative_inside']} of {r['negative']} others)" for r in drivers]
        summary = f"{requirement_id} {verb} mostly when " + "; or when ".join(parts) + "."
    else:
        best = scored[0]
        summary = (f"No parameter separates the {what} cases of {requirement_id} from the others better than "
                   f"chance (best: {best['rule_text']}, J = {best['youden_j']:.2f}, permutation p = "
                   f"{best['p_value']:.2g} before correcting for {m} parameters); more cases would tell.")
    return {"classes": what, "positive": n_pos, "cases": int(labels.size), "parameters": scored,
            "drivers": [r["parameter"] for r in drivers], "summary": summary, "permutations": PERMUTATIONS}


def classes(req, valid: Sequence) -> tuple[np.ndarray, str]:
    """(labels, what they mark) of a requirement's cases without error: the failing ones, or,
    when none fails, the marginal ones (margin below :data:`MARGINAL` of the threshold)."""
    failing = np.array([c.status == "fail" for c in valid], bool)
    if failing.any():
        return failing, "failing"
    scale = abs(req.threshold) if req.threshold else 0.0
    return np.array([req.check.margin(c.metric, req.threshold) < MARGINAL * scale for c in valid], bool), "marginal"


def requirement_drivers(req, cases: Sequence, case_rows: dict[str, int], parameters: Sequence[Parameter]) -> dict | None:
    """The driver analysis of one requirement (:func:`analyse`) on its cases
    (:class:`~gnbverify.verdicts.CaseMetric`), when some fail or are marginal; ``case_rows`` maps
    case ids to rows of the parameters' values."""
    valid = [c for c in cases if c.status != "error" and c.case_id in case_rows]
    if len(valid) < 2:
        return None
    metrics = np.array([req.to_unit(c.metric) for c in valid], float)
    labels, what = classes(req, valid)
    return analyse(req.id, metrics, labels, what, parameters, [case_rows[c.case_id] for c in valid])
