"""The tables of ``reachlab fit``, built from ``fit.parquet`` (:func:`reachlab.study.fit_subjects.fit_columns`).

``fit_weights``  per subject × target: the fitted weights (with their bootstrap CIs), D, held-out D;
``fit_summary``  per target: mean ± SD across subjects of each weight (and of D);
``fit_heldout``  paired t-tests across subjects of the fitted mix's held-out D against each
                 comparator (each single term, each paper strategy) and against the *best single
                 cost* (the comparator with the lowest mean held-out D at that target), per
                 scheme (``target``: leave-one-target-out, ``trial``: leave-one-trial-out) and
                 target (``all``: each subject's mean over targets); one family for the correction.
                 ``mean_diff`` = fitted − comparator: negative means the mix predicts better.

Units
-----
Weights and D dimensionless; t, p dimensionless.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from reachlab.stats import adjust_pvalues, paired_ttest
from reachlab.study.fit_units import comparators, slug
from reachlab.vocabulary import TARGETS

#: held-out schemes: name → column prefix in ``fit.parquet``
SCHEMES = {"target": "heldout", "trial": "lotrial"}
BEST = "best_single"


def _w(term: str) -> str:
    return f"w_{slug(term)}"


def weights_table(fit: pd.DataFrame, terms, /) -> pd.DataFrame:
    """``fit_weights``: subject, target, the weights and CIs, D, held-out D, converged, error."""
    cols = ["subject", "target", "n_trials", *(c for t in terms for c in (_w(t), f"{_w(t)}_lo", f"{_w(t)}_hi")),
            "discrepancy", "heldout_fitted", "lotrial_fitted", "kkt_residual", "best_single", "d_ratio", "converged",
            "quality", "error"]
    out = fit[[c for c in cols if c in fit.columns]].copy()
    out.attrs["caption"] = ("Fitted cost weights per subject and target (w on the simplex; _lo/_hi bootstrap "
                            "percentile CI, NaN when not run); D the discrepancy at the fit, heldout_fitted "
                            "leave-one-target-out, lotrial_fitted leave-one-trial-out; kkt_residual the projected "
                            "hypergradient at the fit, best_single D of the best single term, d_ratio D over the "
                            "median of the subject's other targets; converged false with the reasons in quality.")
    return out


def summary_table(fit: pd.DataFrame, terms, /) -> pd.DataFrame:
    """``fit_summary``: per target, n subjects fitted and mean ± SD of each weight and of D."""
    ok = fit[fit["error"] == ""]
    rows = []
    for target in [t for t in (*TARGETS, *sorted(set(ok["target"]) - set(TARGETS))) if t in set(ok["target"])]:
        g = ok[ok["target"] == target]
        row = {"target": target, "n": len(g)}
        for c in [*(_w(t) for t in terms), "discrepancy"]:
            v = g[c].to_numpy(dtype=float)
            mean, sd = float(np.mean(v)), float(np.std(v, ddof=1)) if len(v) > 1 else np.nan
            row.update({f"{c}_mean": mean, f"{c}_sd": sd, f"{c}_display": f"{mean:.3f} ± {sd:.3f}"})
        rows.append(row)
    cols = ["target", "n"] + [f"{c}_{k}" for c in [*(_w(t) for t in terms), "discrepancy"]
                              for k in ("mean", "sd", "display")]
    out = pd.DataFrame(rows, columns=cols)
    out.attrs["caption"] = "Fitted weights across subjects per target: mean ± SD."
    out.attrs["text_columns"] = {"target": "target", "n": "n", **{f"{c}_display": c for c in
                                                                 [*(_w(t) for t in terms), "discrepancy"]}}
    return out


def _pairs(fit: pd.DataFrame, prefix: str, target: str, comps) -> pd.DataFrame:
    """Per subject: the fitted and comparator held-out D at ``target`` (``all``: mean over targets)."""
    ok = fit[fit["error"] == ""]
    cols = [f"{prefix}_fitted", *(f"{prefix}_{c}" for c in comps)]
    if target != "all":
        return ok[ok["target"] == target].set_index("subject")[cols]
    complete = ok.dropna(subset=cols)
    return complete.groupby("subject", sort=False)[cols].mean()


def _distinct(pairs: pd.DataFrame, prefix: str, comps) -> list[str]:
    """The comparators whose held-out D differ from every earlier one's (``paper_power`` is ``term_power``
    when power is a fitted term: the same simulation, tested once)."""
    out, seen = [], []
    for c in comps:
        v = pairs[f"{prefix}_{c}"].to_numpy(dtype=float)
        if not any(np.array_equal(v, s, equal_nan=True) for s in seen):
            out.append(c)
            seen.append(v)
    return out


def heldout_table(fit: pd.DataFrame, terms, /, *, alpha: float = 0.05, correction: str = "holm") -> pd.DataFrame:
    """``fit_heldout``: the paired tests of the module docstring, ``p_adj`` over the whole table."""
    comps = list(comparators(terms))
    targets = [t for t in TARGETS if t in set(fit["target"])] + ["all"]
    rows = []
    for scheme, prefix in SCHEMES.items():
        for target in targets:
            pairs = _pairs(fit, prefix, target, comps)
            distinct = _distinct(pairs, prefix, comps)
            means = {c: float(pairs[f"{prefix}_{c}"].mean()) for c in distinct if pairs[f"{prefix}_{c}"].notna().any()}
            if not means:
                continue
            best = min(means, key=means.get)
            for name, c in [(BEST, best), *((c, c) for c in distinct)]:
                x, y = pairs[f"{prefix}_fitted"], pairs[f"{prefix}_{c}"]
                n = int((x.notna() & y.notna()).sum())
                if n < 2:
                    continue
                res = paired_ttest(x, y, alpha=alpha)
                rows.append({"scheme": scheme, "target": target, "comparator": name, "best": c if name == BEST else "",
                             "n": res.n, "mean_fitted": float(x[y.notna()].mean()), "mean_comparator": float(y.mean()),
                             "mean_diff": res.mean_diff, "ci_low": res.ci_low, "ci_high": res.ci_high, "t": res.t,
                             "df": res.df, "p": res.p})
    cols = ["scheme", "target", "comparator", "best", "n", "mean_fitted", "mean_comparator", "mean_diff", "ci_low",
            "ci_high", "t", "df", "p", "p_adj", "marker"]
    out = pd.DataFrame(rows, columns=cols)
    if len(out):
        out["p_adj"] = adjust_pvalues(out["p"].to_numpy(dtype=float), method=correction)
        better = out["mean_diff"] < 0
        out["marker"] = np.where(out["p_adj"] < alpha, np.where(better, "fitted better*", "comparator better*"), "ns")
    out.attrs["caption"] = (f"Held-out discrepancy of the fitted mix vs each comparator and the best single cost: "
                            f"paired t-tests across subjects (mean_diff = fitted − comparator), {correction} "
                            f"correction over the table, α = {alpha:g}.")
    return out


def fit_tables(fit: pd.DataFrame, terms, /, *, alpha: float = 0.05, correction: str = "holm") -> dict[str, pd.DataFrame]:
    """``{"fit_weights", "fit_summary", "fit_heldout"}`` of one ``fit.parquet`` table."""
    return {"fit_weights": weights_table(fit, terms), "fit_summary": summary_table(fit, terms),
            "fit_heldout": heldout_table(fit, terms, alpha=alpha, correction=correction)}
