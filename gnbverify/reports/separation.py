"""The permutation test of the failure drivers (:mod:`.drivers`), compiled: the best one-split
rule's Youden J for each of the 999 relabellings of the cases in one pass over them. A module of
its own so that importing the reports (``gnbverify list``, ``validate``) does not import numba."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def permuted_j_nb(labels: np.ndarray, columns: np.ndarray, cut: np.ndarray, circular: bool) -> tuple[np.ndarray, np.ndarray]:
    """Youden's J of the best rule (:func:`~.drivers._best` of :func:`~.drivers._cut_sums`) for every row of
    ``labels`` (one relabelling of the cases per row, True = failing), on the cases
    ``columns`` (in the order of their sorted values); ``cut[k]`` says whether a cut follows the
    k + 1 lowest values. Returns (J, whether the row has both classes): the same sums as
    :func:`~.drivers._cut_sums`, in the same floating-point operations, without the (rows, cases) arrays."""
    m, n = labels.shape[0], columns.size
    j = np.zeros(m)
    both = np.zeros(m, np.bool_)
    for r in range(m):
        n_fail = 0
        for k in range(n):
            n_fail += labels[r, columns[k]]
        if n_fail == 0 or n_fail == n:
            continue
        both[r] = True
        n_pass = n - n_fail
        fails, hi, lo, any_cut = 0, -np.inf, np.inf, False
        for k in range(n - 1):
            fails += labels[r, columns[k]]
            if cut[k]:
                s = fails / n_fail - (k + 1 - fails) / n_pass
                hi, lo, any_cut = max(hi, s), min(lo, s), True
        if any_cut:
            j[r] = max(hi, 0.0) - min(lo, 0.0) if circular else max(hi, -lo)
    return j, both
