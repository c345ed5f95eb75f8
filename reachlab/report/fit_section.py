"""The report's section "Which cost explains the data" (``reachlab fit``) and its line on page 1.

The section holds the two fit figures (Figures 7 and 8: fitted weights per subject and target,
held-out error by strategy) and the ``fit_summary`` and ``fit_heldout`` tables; the first page
states the mean fitted weights per target and at how many targets the fitted mix predicts the
held-out movements better than the best single cost (paired test across subjects, corrected).

Units
-----
Weights dimensionless; the discrepancy as ``reachlab fit`` computes it.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from reachlab.figures.fitted_weights import SCHEMES, comparator_label, term_label, weight_terms
from reachlab.figures.registry import REGISTRY
from reachlab.report.captions import Numbering
from reachlab.report.cells import display_table
from reachlab.report.inputs import FIT_FIGURE_SECTIONS, FIT_SECTION, FIT_TABLE_SECTIONS, ReportInputs
from reachlab.report.typeset import heading, section_figure, table_markup, text_block
from reachlab.report.vector import VectorFigure
from reachlab.vocabulary import TARGETS

#: text width and the height a figure may take on an A4 page, cm (as Figures 2–6)
FIT_FIGURE_MAX_CM = (17.6, 20.5)
#: how a correction of the held-out tests is named in captions and on page 1
FIT_CORRECTION_TEXT = {"holm": "Holm–Bonferroni", "fdr": "Benjamini–Hochberg FDR", "none": "none (uncorrected)"}
FIT_CORRECTION_SHORT = {"holm": "Holm-corrected", "fdr": "FDR-corrected", "none": "uncorrected"}
#: the comparator of the fit_heldout rows against each target's best single cost
BEST_SINGLE = "best_single"
#: held-out scheme of the fit_heldout table → as printed
SCHEME_TEXT = {"target": "leave-one-target-out", "trial": "leave-one-trial-out"}
#: columns of fit_heldout shown in the report (those present)
HELDOUT_COLUMNS = {"scheme": "Scheme", "target": "Target", "comparator": "Comparator", "n": "n",
                   "mean_fitted": "Mean D, fitted", "mean_comparator": "Mean D, comparator",
                   "mean_diff": "Mean difference", "t": "t", "p_adj": "p (adjusted)", "marker": "Result"}


def mean_weights(fit: pd.DataFrame, /) -> dict[str, dict[str, float]]:
    """``target -> term -> mean weight over the subjects`` (rows with non-finite weights left out)."""
    terms = weight_terms(fit)
    cols = [f"w_{t}" for t in terms]
    w = fit[cols].astype(float)
    ok = fit[np.isfinite(w.to_numpy()).all(axis=1)]
    means = ok.groupby(ok["target"].astype(str))[cols].mean()
    order = [t for t in TARGETS if t in means.index] + [t for t in means.index if t not in TARGETS]
    return {t: {term: float(means.loc[t, f"w_{term}"]) for term in terms} for t in order}


def best_single_tests(tests: pd.DataFrame | None, targets, /) -> pd.DataFrame:
    """The rows of ``fit_heldout`` testing the fitted mix against the best single cost at each of
    ``targets`` (leave-one-target-out scheme; ``comparator == "best_single"``)."""
    if tests is None or not {"target", "comparator"} <= set(tests.columns):
        return pd.DataFrame()
    sel = tests[(tests["comparator"].astype(str) == BEST_SINGLE) & tests["target"].astype(str).isin(list(targets))]
    if "scheme" in sel.columns:
        sel = sel[sel["scheme"].astype(str) == SCHEMES["heldout"]]
    return sel


def beats_best_single(fit: pd.DataFrame, tests: pd.DataFrame | None, /, *, alpha: float) -> tuple[int, int, int]:
    """(k, m, n): the fitted mix beats the best single cost at k of the m tested of the n fitted targets.

    Beats: that paired test (``comparator == "best_single"``) has adjusted p < ``alpha`` and
    ``mean_diff`` (fitted − comparator) < 0.
    """
    targets = list(mean_weights(fit))
    sel = best_single_tests(tests, targets)
    if not len(sel):
        return 0, 0, len(targets)
    p_col = "p_adj" if "p_adj" in sel.columns else "p"
    better = (sel[p_col].astype(float) < alpha) & (sel["mean_diff"].astype(float) < 0)
    return int(sel.loc[better, "target"].nunique()), int(sel["target"].nunique()), len(targets)


def fit_summary_line(inputs: ReportInputs, /) -> str:
    """Page 1: "Fitted cost mix: …; fitted mix predicts better than the best single cost at k of n targets (…)"."""
    fit = inputs.fit
    if fit is None:
        return "A fit was reported without its fit.parquet table: no weights to summarise."
    mix = "; ".join(f"{t}: " + ", ".join(f"{term_label(term)} {w:.2f}" for term, w in ws.items())
                    for t, ws in mean_weights(fit).items())
    stats = inputs.fit_statistics
    tests = inputs.tables.get("fit_heldout")
    short = FIT_CORRECTION_SHORT.get(stats["correction"], stats["correction"])
    if tests is None:
        return f"Fitted cost mix (mean weights over subjects): {mix}; no held-out tests were provided."
    k, m, n = beats_best_single(fit, tests, alpha=stats["alpha"])
    if not m:
        return f"Fitted cost mix (mean weights over subjects): {mix}; the best single cost was not tested."
    of = f"{m} targets" + (f" tested (of {n})" if m != n else "")
    return (f"Fitted cost mix (mean weights over subjects): {mix}; fitted mix predicts better than the best single "
            f"cost at {k} of {of} (leave-one-target-out, paired tests across subjects, α = {stats['alpha']:g}, "
            f"{short}).")


def _display_frame(key: str, df: pd.DataFrame) -> tuple[pd.DataFrame, dict]:
    """The table as shown and its column → header mapping."""
    df = df.copy()
    if key == "fit_summary" and any(c.endswith("_display") for c in df.columns):
        cols = {c: h for c, h in (("target", "Target"), ("n", "n")) if c in df.columns}
        for c in [c for c in df.columns if c.endswith("_display")]:
            base = c[: -len("_display")]
            cols[c] = f"{term_label(base[2:])} weight" if base.startswith("w_") else "D"
        return df, {**cols}
    if key == "fit_heldout":
        if "comparator" in df.columns:
            best = df["best"].fillna("").astype(str) if "best" in df.columns else pd.Series("", index=df.index)
            df["comparator"] = [f"best single ({comparator_label(b)})" if c == BEST_SINGLE and b else
                                comparator_label(c) for c, b in zip(df["comparator"].astype(str), best)]
        if "scheme" in df.columns:
            df["scheme"] = df["scheme"].astype(str).map(lambda v: SCHEME_TEXT.get(v, v))
        return df, {c: h for c, h in HELDOUT_COLUMNS.items() if c in df.columns}
    return df, {c: c for c in df.columns}


def _table(key: str, inputs: ReportInputs, numbers: Numbering) -> str:
    df = inputs.tables.get(key)
    out = heading(FIT_TABLE_SECTIONS[key], level=2, key=key)
    if df is None:
        return out + text_block("Not provided.")
    shown, columns = _display_frame(key, df)
    stats = inputs.fit_statistics
    correction = FIT_CORRECTION_TEXT.get(stats["correction"], stats["correction"])
    text = f"α = {stats['alpha']:g}, multiple-comparison correction: {correction}"
    if key == "fit_heldout":
        base = ("Held-out discrepancy D of the fitted mix vs each comparator and the best single cost (the comparator "
                "with the lowest mean held-out D at that target; 'all': each subject's mean over targets): paired "
                "two-sided t-tests across subjects, mean difference fitted − comparator (negative: the fitted mix "
                "predicts better).")
        tail = f"Tests: {text}, over the whole table."
    else:
        base = "Fitted weights across subjects per target: mean ± SD; D the discrepancy at the fit."
        tail = f"No significance tests in this table (the held-out tests: {text})."
    table = display_table(shown, columns=columns)
    constant = ["All rows: " + "; ".join(f"{h.lower()} {v}" for h, v in table.constant) + "."] if table.constant else []
    cap = " ".join([base, *constant, tail])
    size = 8.0 if len(table.header) <= 8 else 7.0
    return out + table_markup(table, caption=cap, number=numbers.table(key), key=key, size=size)


def failures_text(fit: pd.DataFrame, /) -> str:
    """The fits that are not converged, one clause each with why (``quality``), or that none is."""
    if "converged" not in fit.columns:
        return "Convergence was not recorded in this fit.parquet."
    ok = fit[fit["error"].astype(str) == ""] if "error" in fit.columns else fit
    bad = ok[~ok["converged"].fillna(False).astype(bool)]
    if not len(bad):
        return f"All {len(ok)} fits converged (projected hypergradient within tolerance, no better single term)."
    why = "; ".join(f"{r.subject} {r.target}: {getattr(r, 'quality', '') or 'not converged'}"
                    for r in bad.itertuples(index=False))
    return (f"Not converged ({len(bad)} of {len(ok)} fits; their weights are not a minimum of D and are not to be "
            f"read as the subject's): {why}.")


def fit_section(inputs: ReportInputs, figures: dict[str, VectorFigure], numbers: Numbering, /) -> str:
    """The section "Which cost explains the data" ('' when no fit is reported)."""
    if not inputs.has_fit:
        return ""
    out = [f"#pagebreak(weak: true)\n{heading(FIT_SECTION, key='fit')}"]
    fit = inputs.fit
    if fit is not None:
        n_sub = fit["subject"].nunique() if "subject" in fit.columns else 0
        terms = ", ".join(term_label(t) for t in weight_terms(fit))
        out.append(text_block(f"Inverse optimal control (reachlab fit): weights of {terms} fitted per subject "
                              f"({n_sub} subjects) and target. {fit_summary_line(inputs)}", size=8.5))
        out.append(text_block(failures_text(fit), size=8.5))
    for name, section in FIT_FIGURE_SECTIONS.items():
        title, caption = REGISTRY[name].title, REGISTRY[name].caption
        out.append(heading(f"{section}: {title}", level=2, key=section))
        out.append(section_figure(figures.get(name), section=section, title=title, caption=caption, key=name,
                                  max_cm=FIT_FIGURE_MAX_CM,
                                  missing="No fit.parquet table was provided; this figure was not drawn."))
    out += [_table(key, inputs, numbers) for key in FIT_TABLE_SECTIONS]
    return "".join(out)


__all__ = ["fit_section", "fit_summary_line", "failures_text", "mean_weights", "best_single_tests",
           "beats_best_single"]
