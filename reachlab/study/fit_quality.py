"""The unit-level quality check of ``reachlab fit``: a fit that knows when it failed.

Each subject × target row of ``fit.parquet`` is checked against what else the fit computed
(:func:`check_quality`, after :func:`reachlab.study.fit_subjects.assemble` has built the rows):

* the search's own conditions (:attr:`reachlab.inverse.weight_fit.WeightFit.failures`: search
  tolerance, inner convergence, the projected hypergradient ``kkt_residual`` ≤ ``hypergradient_tol``);
* ``best_single``: D of the best single term at that target — the ``comparators`` unit's full
  solves when cross-validation ran, else the start grid's vertices — a fit worse than a single
  term is not at the minimum over the simplex (the vertex is in it);
* ``heldout_fitted`` (leave-one-target-out, when run): the weights fitted on the subject's other
  targets, simulated here; clearly lower than the unit's own D means its search missed a better mix;
* ``d_ratio``: D over the median D of the other subjects' units at the same target (of the
  subject's other targets when fewer than two other subjects); above ``quality_ratio`` the unit
  is an outlier.  The same target, because D depends on it: on the issue's noise-free
  3-subject cohort the low target's D are 2–4× the high target's for every subject, which
  flagged a correct fit when compared within the subject; the issue's failure (S01 high, D 0.096)
  is 5.8× the other subjects' at high.

``quality`` lists the reasons ("" when none) and ``converged`` is false whenever it is not empty.

Units
-----
D dimensionless; kkt_residual D per unit weight.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from reachlab.inverse.weight_fit import SINGLE_RTOL  # D above the best single term by more than this: worse

#: D lower than this fraction of the unit's own D, from the other targets' weights, marks a missed minimum
HELDOUT_MARGIN = 0.95
#: the columns this check adds to ``fit.parquet`` (before ``method``)
QUALITY_COLUMNS = ("kkt_residual", "best_single", "d_ratio", "quality")


def best_single(row: dict, comparator_cols, grid: dict | None) -> float:
    """D of the best single term: the comparators' (``heldout_term_*``) when present, else the grid's vertices."""
    vals = [row.get(c) for c in comparator_cols]
    vals = [float(v) for v in vals if v is not None and np.isfinite(v)]
    if not vals and grid:
        vals = [float(v) for v in grid.values() if v is not None and np.isfinite(v)]
    return min(vals) if vals else np.nan


def _reasons(row, ratio: float, quality_ratio: float) -> list[str]:
    d, out = float(row["discrepancy"]), [r for r in str(row["quality"]).split("; ") if r]
    if np.isfinite(row["best_single"]) and d > row["best_single"] * (1 + SINGLE_RTOL):
        out.append(f"D {d:.3g} worse than the best single term ({row['best_single']:.3g})")
    held = row["heldout_fitted"]
    if np.isfinite(held) and held < HELDOUT_MARGIN * d:
        out.append(f"the subject's other targets' weights give a lower D here ({held:.3g} < {d:.3g})")
    if np.isfinite(ratio) and ratio > quality_ratio:
        out.append(f"D {ratio:.1f}× the median of the comparable units")
    return list(dict.fromkeys(out))


def check_quality(df: pd.DataFrame, /, *, quality_ratio: float) -> pd.DataFrame:
    """``df`` with ``d_ratio``, ``quality`` and ``converged`` set by the checks of the module docstring."""
    out = df.copy()
    ok = (out["error"] == "") & out["discrepancy"].notna()
    for i in out.index[ok]:
        same = out["subject"] == out.at[i, "subject"]
        others = out.loc[ok & ~same & (out["target"] == out.at[i, "target"]), "discrepancy"]
        if len(others) < 2:
            others = out.loc[ok & same & (out.index != i), "discrepancy"]
        ratio = float(out.at[i, "discrepancy"] / others.median()) if len(others) and others.median() > 0 else np.nan
        out.at[i, "d_ratio"] = ratio
        reasons = _reasons(out.loc[i], ratio, quality_ratio)
        out.at[i, "quality"] = "; ".join(reasons)
        if reasons:
            out.at[i, "converged"] = False
    return out


def failures(df: pd.DataFrame, /) -> pd.DataFrame:
    """The fitted rows that are not converged: subject, target, the weights, D and why (``quality``)."""
    sel = df[(df["error"] == "") & ~df["converged"].fillna(False).astype(bool)]
    cols = ["subject", "target", *(c for c in df.columns if c.startswith("w_") and not c.endswith(("_lo", "_hi"))),
            "discrepancy", "kkt_residual", "quality"]
    return sel[cols].reset_index(drop=True)
