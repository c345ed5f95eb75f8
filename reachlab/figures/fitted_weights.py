"""Figures of ``reachlab fit``: the fitted cost weights per subject and target, and the held-out
error of the fitted mix against every comparator.

Both take the ``fit.parquet`` table (one row per subject × target: ``subject, target``,
``w_<term>`` per fitted term, ``w_<term>_lo`` / ``w_<term>_hi`` bootstrap bounds (NaN when not
run), ``discrepancy``, ``heldout_fitted`` and ``heldout_<comparator>``).  Rows whose weights are
not finite (a failed fit) are left out.  Terms keep one colour in every figure (the strategy
styles of :mod:`reachlab.figures.strategy_style`: ``power`` as min Power, ``com`` as min COM, plug-ins
from the palette); their labels are :data:`reachlab.vocabulary.TERM_LABELS`.

* :func:`fit_weights_figure`: for three terms a ternary plot per target (corners = the terms,
  gridlines every 0.2, one dot per subject, the mean over subjects as a diamond, bootstrap
  intervals as a cross of segments, the true weights of a synthetic cohort as open circles);
  for two or more than three terms stacked bars per subject (each bar sums to 1).
* :func:`heldout_figure`: per target, boxes and points of the held-out discrepancy of the fitted
  mix and of each comparator, a thin line joining each subject's values, the fitted mix in black.

Units
-----
Weights dimensionless (on the simplex); the discrepancy in the unit ``reachlab fit`` states
(dimensionless weighted sum); figure sizes in inches.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.colors import to_rgba
from matplotlib.lines import Line2D

from reachlab.errors import InputShapeError, ParameterError
from reachlab.figures.layout import figure_rc, mark_synthetic, new_figure, note, target_title
from reachlab.figures.output import FORMATS, save_figure
from reachlab.figures.registry import FigureEntry, register
from reachlab.figures.strategy_style import DEFAULT_STYLES, StyleRegistry
from reachlab.vocabulary import PAPER_STRATEGIES, STRATEGY_LABELS, TARGETS, TERM_LABELS

#: the fitted mix in the held-out figure: its comparator key, label and colour
FITTED, FITTED_LABEL, FITTED_COLOR = "fitted", "Fitted mix", "#000000"
#: colour of the per-subject dots, and of the subject lines in the held-out figure
SUBJECT_COLOR, LINE_COLOR = "#4D4D4D", "0.65"
#: corners of the simplex triangle: first term bottom left, second bottom right, third on top
CORNERS = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(3.0) / 2.0]])
GRID_STEPS = (0.2, 0.4, 0.6, 0.8)
_SUFFIXES = ("_lo", "_hi")
#: held-out schemes: column prefix in fit.parquet → the ``scheme`` of the fit_heldout table
SCHEMES = {"heldout": "target", "lotrial": "trial"}
#: comparator name prefixes (``reachlab.study.fit_units``: ``term_``/``paper_``; ``inverse.validate``: ``single:``/``paper:``)
_PREFIXES = {"term_": "single", "single:": "single", "single_": "single", "paper_": "paper", "paper:": "paper"}
#: file-safe strategy names (``power_com``) → the strategy (``power+com``)
_PAPER_SLUGS = {re.sub(r"[^A-Za-z0-9]+", "_", s_).strip("_"): s_ for s_ in PAPER_STRATEGIES}


def weight_terms(fit: pd.DataFrame, /) -> list[str]:
    """The fitted terms of a fit table, in column order (``w_<term>`` without ``_lo``/``_hi``)."""
    return [c[2:] for c in fit.columns if c.startswith("w_") and not c.endswith(_SUFFIXES)]


def comparators(fit: pd.DataFrame, /, *, prefix: str = "heldout") -> list[str]:
    """Comparator names of the ``<prefix>_<name>`` columns, the fitted mix excluded, in column order."""
    head = f"{prefix}_"
    return [c[len(head):] for c in fit.columns if c.startswith(head) and c != f"{head}{FITTED}"]


def term_label(term: str) -> str:
    """Label of a cost term ("Power", "Final COM"; a plug-in by its name)."""
    return TERM_LABELS.get(term, str(term))


def comparator_kind(name: str, /) -> tuple[str, str]:
    """``(kind, base)`` of a comparator: ``("single", term)``, ``("paper", strategy)`` or ``("fitted", …)``.

    Names are ``term_<term>`` / ``paper_<strategy>`` (``fit.parquet``, ``paper_power_com`` for
    ``power+com``), ``single:`` / ``paper:`` (:mod:`reachlab.inverse.validate`), or bare: a paper
    strategy name, else a term.
    """
    name = str(name)
    if name == FITTED:
        return FITTED, name
    for head, kind in _PREFIXES.items():
        if name.startswith(head):
            base = name[len(head):]
            return kind, (_PAPER_SLUGS.get(base, base) if kind == "paper" else base)
    return ("paper", name) if name in STRATEGY_LABELS and name not in TERM_LABELS else ("single", name)


def comparator_label(name: str) -> str:
    """Label of a held-out comparator: "Fitted mix", a paper strategy ("min Power+COM") or a term ("Power only")."""
    kind, base = comparator_kind(name)
    if kind == FITTED:
        return FITTED_LABEL
    if kind == "paper":
        return STRATEGY_LABELS.get(base, base)
    return f"{term_label(base)} only"


def ternary_xy(weights, /) -> np.ndarray:
    """2-D position of weights on the simplex triangle (:data:`CORNERS`), ``(n, 3) -> (n, 2)``.

    Rows are normalised to sum 1 first (barycentric coordinates).
    """
    w = np.atleast_2d(np.asarray(weights, dtype=float))
    if w.shape[-1] != 3:
        raise InputShapeError(f"ternary_xy: expected weights of shape (n, 3), got {w.shape}")
    total = w.sum(axis=1, keepdims=True)
    if np.any(~np.isfinite(total)) or np.any(total <= 0):
        raise ParameterError("ternary_xy: expected finite non-negative weights with a positive sum per row")
    return (w / total) @ CORNERS


def _check_fit(fit, terms=None, *, need=("subject", "target")) -> list[str]:
    if not isinstance(fit, pd.DataFrame):
        raise ParameterError(f"fit: expected the fit.parquet DataFrame, got {type(fit).__name__}")
    terms = list(terms) if terms is not None else weight_terms(fit)
    missing = [c for c in [*need, *(f"w_{t}" for t in terms)] if c not in fit.columns]
    if missing:
        raise InputShapeError(f"fit table: expected columns subject, target and w_<term>, missing {missing}")
    if len(terms) < 2:
        raise InputShapeError(f"fit table: expected weights of at least 2 terms (w_<term> columns), got {terms}")
    return terms


def _targets(df: pd.DataFrame) -> list[str]:
    present = list(dict.fromkeys(df["target"].astype(str)))
    return [t for t in TARGETS if t in present] + [t for t in present if t not in TARGETS]


def _is_synthetic(fit, truth, synthetic) -> bool:
    if synthetic is None:
        return bool(fit.attrs.get("synthetic", False)) or truth is not None
    if not isinstance(synthetic, bool):
        raise ParameterError(f"synthetic: expected True, False or None, got {synthetic!r}")
    return synthetic


def _fitted_rows(fit: pd.DataFrame, terms) -> pd.DataFrame:
    w = fit[[f"w_{t}" for t in terms]].astype(float).to_numpy()
    return fit[np.all(np.isfinite(w), axis=1) & (w.sum(axis=1) > 0)]


def _truth_rows(truth, terms, target) -> pd.DataFrame | None:
    if truth is None:
        return None
    missing = [c for c in ["subject", "target", *(f"w_{t}" for t in terms)] if c not in truth.columns]
    if missing:
        raise InputShapeError(f"truth table (truth/weights.csv): expected columns subject, target, w_<term>, "
                              f"missing {missing}")
    return truth[truth["target"].astype(str) == target]


# -- ternary --------------------------------------------------------------------------------------------------
def _triangle(ax, terms, colors) -> None:
    ax.plot(*np.vstack([CORNERS, CORNERS[:1]]).T, color="0.2", linewidth=0.9, zorder=1)
    for k in range(3):
        j, m = (k + 1) % 3, (k + 2) % 3
        for v in GRID_STEPS:
            a = v * CORNERS[k] + (1 - v) * CORNERS[j]
            b = v * CORNERS[k] + (1 - v) * CORNERS[m]
            ax.plot([a[0], b[0]], [a[1], b[1]], color="0.85", linewidth=0.5, zorder=0, gid="ternary-grid")
            ax.text(*(a + (a - CORNERS[m]) * 0.04), f"{v:.1f}", fontsize=5.5, color="0.45", ha="center",
                    va="center")
    offsets = [(-0.04, -0.06, "left"), (1.04, -0.06, "right"), (0.5, CORNERS[2, 1] + 0.05, "center")]
    for (x, y, ha), term in zip(offsets, terms):
        ax.text(x, y, term_label(term), ha=ha, va="center", fontsize=7.5, weight="bold", color=colors[term],
                gid="ternary-corner")
    ax.set_xlim(-0.12, 1.12)
    ax.set_ylim(-0.12, CORNERS[2, 1] + 0.1)
    ax.set_aspect("equal")
    ax.set_axis_off()


def _ci_segments(row, terms) -> list[np.ndarray]:
    """Per term with finite bounds: the segment w_k = lo … hi, the other weights in their fitted ratio."""
    w = np.array([float(row[f"w_{t}"]) for t in terms])
    w = w / w.sum()
    out = []
    for k, t in enumerate(terms):
        lo, hi = (float(row.get(f"w_{t}{s}", np.nan)) for s in _SUFFIXES)
        if not (np.isfinite(lo) and np.isfinite(hi)):
            continue
        rest = np.delete(w, k)
        rest = rest / rest.sum() if rest.sum() > 0 else np.full(2, 0.5)
        ends = [np.insert(rest * (1 - v), k, v) for v in (np.clip(lo, 0, 1), np.clip(hi, 0, 1))]
        out.append(ternary_xy(np.array(ends)))
    return out


def _ternary_panel(ax, rows, truth, terms, colors) -> None:
    _triangle(ax, terms, colors)
    w = rows[[f"w_{t}" for t in terms]].astype(float).to_numpy()
    xy = ternary_xy(w)
    for _, row in rows.iterrows():
        for seg in _ci_segments(row, terms):
            ax.plot(*seg.T, color=SUBJECT_COLOR, linewidth=0.6, alpha=0.7, zorder=2, gid="fit-ci")
    if truth is not None and len(truth):
        txy = ternary_xy(truth[[f"w_{t}" for t in terms]].astype(float).to_numpy())
        ax.scatter(*txy.T, s=34, facecolors="none", edgecolors=FITTED_COLOR, linewidths=0.9, zorder=3,
                   gid="fit-truth")
        where = dict(zip(truth["subject"].astype(str), txy))
        for subject, p in zip(rows["subject"].astype(str), xy):
            if subject in where:
                ax.plot(*np.array([where[subject], p]).T, color="0.5", linewidth=0.5, linestyle=":", zorder=2)
    ax.scatter(*xy.T, s=14, color=SUBJECT_COLOR, zorder=4, gid="fit-subjects")
    mean = ternary_xy(w.mean(axis=0))
    ax.scatter(*mean.T, s=60, marker="D", color=FITTED_COLOR, edgecolors="white", linewidths=0.8, zorder=5,
               gid="fit-mean")


# -- bars -----------------------------------------------------------------------------------------------------
def _bar_panel(ax, rows, truth, terms, colors) -> None:
    subjects = rows["subject"].astype(str).tolist()
    x = np.arange(len(subjects))
    w = rows[[f"w_{t}" for t in terms]].astype(float).to_numpy()
    w = w / w.sum(axis=1, keepdims=True)
    bottom = np.zeros(len(x))
    for k, t in enumerate(terms):
        ax.bar(x, w[:, k], bottom=bottom, width=0.75, color=colors[t], label=term_label(t), gid=f"fit-bar-{t}")
        lo, hi = (rows.get(f"w_{t}{s}", pd.Series(np.nan, index=rows.index)).astype(float).to_numpy()
                  for s in _SUFFIXES)
        ok = np.isfinite(lo) & np.isfinite(hi)
        if k < len(terms) - 1 and ok.any():  # the boundary above this term, the terms below held
            ax.vlines(x[ok], (bottom + lo)[ok], (bottom + hi)[ok], color=FITTED_COLOR, linewidth=0.8, zorder=3,
                      gid="fit-ci")
        bottom = bottom + w[:, k]
    if truth is not None and len(truth):
        tw = truth.set_index(truth["subject"].astype(str))[[f"w_{t}" for t in terms]].astype(float)
        tw = tw.reindex(subjects).to_numpy()
        edges = np.cumsum(tw / tw.sum(axis=1, keepdims=True), axis=1)[:, :-1]
        for k in range(edges.shape[1]):
            ax.scatter(x, edges[:, k], s=18, marker="o", facecolors="none", edgecolors=FITTED_COLOR,
                       linewidths=0.8, zorder=4, gid="fit-truth")
    ax.set_xticks(x, subjects, rotation=90 if len(x) > 8 else 0, fontsize=6)
    ax.set_ylim(0, 1)
    ax.set_ylabel("weight")


def fit_weights_figure(fit: pd.DataFrame, /, *, truth: pd.DataFrame | None = None, terms=None,
                       synthetic: bool | None = None, fig=None, styles: StyleRegistry | None = None):
    """Fitted weights per subject and target: a ternary plot per target for 3 terms, bars otherwise.

    Parameters
    ----------
    fit : DataFrame
        The ``fit.parquet`` table (module docstring).
    truth : DataFrame, optional
        True weights of a synthetic cohort (``truth/weights.csv``: ``subject, target, w_<term>``),
        drawn as open circles.
    terms : sequence of str, optional
        Terms to show, in corner/stack order (default: every ``w_<term>`` column).
    synthetic : bool, optional
        Label the figure as synthetic data; default ``fit.attrs['synthetic']`` or a ``truth`` given.
    fig : Figure or SubFigure, optional
    styles : StyleRegistry, optional

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Units: weights dimensionless, each row normalised to sum 1.
    """
    terms = _check_fit(fit, terms)
    colors = {t: s.color for t, s in (styles or DEFAULT_STYLES).resolve(terms).items()}
    rows = _fitted_rows(fit, terms)
    targets = _targets(fit)
    ternary = len(terms) == 3
    with figure_rc():
        fig = new_figure(fig, (7.0, 2.7) if ternary else (7.0, 1.2 + 1.7 * max(1, len(targets))))
        axes = fig.subplots(1, len(targets), squeeze=False)[0] if ternary else \
            fig.subplots(len(targets), 1, squeeze=False, sharey=True)[:, 0]
        for ax, target in zip(axes, targets):
            sel = rows[rows["target"].astype(str) == target]
            ax.set_title(f"{target_title(target)} (n = {sel['subject'].nunique()})")
            if not len(sel):
                note(ax, "No converged fit at this target.")
                ax.set_axis_off()
                continue
            panel = _ternary_panel if ternary else _bar_panel
            panel(ax, sel, _truth_rows(truth, terms, target), terms, colors)
        _weights_legend(fig, axes, ternary, truth is not None, _has_ci(rows, terms))
        mark_synthetic(fig, _is_synthetic(fit, truth, synthetic))
    return fig


def _has_ci(rows, terms) -> bool:
    cols = [f"w_{t}{s}" for t in terms for s in _SUFFIXES if f"w_{t}{s}" in rows.columns]
    return bool(cols) and bool(np.isfinite(rows[cols].astype(float).to_numpy()).any())


def _weights_legend(fig, axes, ternary, has_truth, has_ci) -> None:
    handles = []
    if ternary:
        handles += [Line2D([], [], marker="o", linestyle="", color=SUBJECT_COLOR, markersize=4,
                           label="fitted weights (one subject)"),
                    Line2D([], [], marker="D", linestyle="", color=FITTED_COLOR, markersize=5,
                           label="mean over subjects")]
    else:
        handles += [h for h in axes[0].get_legend_handles_labels()[0]]
    if has_ci:
        handles.append(Line2D([], [], color=SUBJECT_COLOR if ternary else FITTED_COLOR, linewidth=0.8,
                              label="bootstrap CI"))
    if has_truth:
        handles.append(Line2D([], [], marker="o", linestyle="", markerfacecolor="none", markeredgecolor=FITTED_COLOR,
                              markersize=5, label="true weights"))
    fig.legend(handles=handles, loc="outside lower center", ncols=min(4, len(handles)), frameon=False)


# -- held-out -------------------------------------------------------------------------------------------------
def _significant(tests, target, alpha, prefix) -> set[str]:
    """Comparators the fitted mix beats at ``target`` (paired test, adjusted p < α, fitted lower)."""
    if tests is None or not len(tests):
        return set()
    p_col = "p_adj" if "p_adj" in tests.columns else "p"
    need = [c for c in ("target", "comparator", p_col) if c not in tests.columns]
    if need:
        raise InputShapeError(f"fit_heldout table: expected columns target, comparator, p_adj, missing {need}")
    sel = tests[(tests["target"].astype(str) == target) & (tests[p_col].astype(float) < alpha)]
    if "scheme" in sel.columns:
        sel = sel[sel["scheme"].astype(str) == SCHEMES.get(prefix, prefix)]
    if "mean_diff" in sel.columns:  # fitted − comparator: negative = the fitted mix predicts better
        sel = sel[sel["mean_diff"].astype(float) < 0]
    return set(sel["comparator"].astype(str))


def _heldout_panel(ax, sel, names, colors, better, prefix) -> None:
    values = sel[[f"{prefix}_{n}" for n in names]].astype(float).to_numpy()
    pos = np.arange(len(names), dtype=float)
    n = len(sel)
    jitter = np.linspace(-0.16, 0.16, n) if n > 1 else np.zeros(1)
    for k, row in enumerate(values):
        ok = np.isfinite(row)
        ax.plot(pos[ok] + jitter[k], row[ok], color=LINE_COLOR, linewidth=0.5, alpha=0.7, zorder=1,
                gid="fit-subject-line")
    data = [v[np.isfinite(v)] for v in values.T]
    keep = [k for k, d in enumerate(data) if d.size]
    boxes = ax.boxplot([data[k] for k in keep], positions=pos[keep], widths=0.55, patch_artist=True,
                       showfliers=False, manage_ticks=False, medianprops=dict(color="black", linewidth=1.0))
    for k, box in zip(keep, boxes["boxes"]):
        fitted = names[k] == FITTED
        box.set(facecolor=to_rgba(colors[names[k]], 0.33 if fitted else 0.25), edgecolor=colors[names[k]],
                linewidth=1.8 if fitted else 0.8, gid=f"fit-box-{names[k]}",
                hatch="////" if comparator_kind(names[k])[0] == "paper" else None)
    for k, name in enumerate(names):
        ax.scatter(pos[k] + jitter, values[:, k], s=9, color=colors[name], zorder=3, gid=f"fit-points-{name}")
        if name in better and data[k].size:
            ax.text(pos[k], float(np.max(data[k])), "*", ha="center", va="bottom", fontsize=10, gid="fit-better")
    ax.set_xticks(pos, [comparator_label(n) for n in names], rotation=45, ha="right", fontsize=6.5)
    ax.get_xticklabels()[0].set_fontweight("bold")


def heldout_figure(fit: pd.DataFrame, /, *, tests: pd.DataFrame | None = None, alpha: float = 0.05,
                   prefix: str = "heldout", synthetic: bool | None = None, fig=None,
                   styles: StyleRegistry | None = None):
    """Held-out discrepancy of the fitted mix and of each comparator, per target.

    Parameters
    ----------
    fit : DataFrame
        The ``fit.parquet`` table with ``heldout_fitted`` and ``heldout_<comparator>`` columns.
    tests : DataFrame, optional
        The ``fit_heldout`` table (``target, comparator, p_adj`` [, ``mean_diff`` = fitted −
        comparator]): a ``*`` over each comparator the fitted mix beats (p_adj < ``alpha``).
    alpha : float
        Significance level of the stars.
    prefix : {'heldout', 'lotrial'}
        The held-out scheme: leave-one-target-out (``heldout_*`` columns, tests of ``scheme``
        ``target``) or leave-one-trial-out (``lotrial_*``, ``scheme`` ``trial``).
    synthetic : bool, optional
        Label the figure as synthetic data (default ``fit.attrs['synthetic']``).
    fig : Figure or SubFigure, optional
    styles : StyleRegistry, optional

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Units: the discrepancy as ``reachlab fit`` computes it (dimensionless).
    """
    if prefix not in SCHEMES:
        raise ParameterError(f"prefix: expected one of {list(SCHEMES)}, got {prefix!r}")
    _check_fit(fit, need=("subject", "target", f"{prefix}_{FITTED}"))
    if not 0 < float(alpha) < 1:
        raise ParameterError(f"alpha: expected a significance level in (0, 1), got {alpha!r}")
    names = [FITTED, *comparators(fit, prefix=prefix)]
    bases = {n: comparator_kind(n)[1] for n in names[1:]}
    resolved = (styles or DEFAULT_STYLES).resolve(bases.values())
    colors = {FITTED: FITTED_COLOR, **{n: resolved[b].color for n, b in bases.items()}}
    targets = _targets(fit)
    with figure_rc():
        fig = new_figure(fig, (7.0, 3.0))
        axes = fig.subplots(1, len(targets), squeeze=False, sharey=True)[0]
        for ax, target in zip(axes, targets):
            sel = fit[fit["target"].astype(str) == target].sort_values("subject")
            ax.set_title(target_title(target))
            _heldout_panel(ax, sel, names, colors, _significant(tests, target, float(alpha), prefix), prefix)
        axes[0].set_ylabel("held-out discrepancy")
        mark_synthetic(fig, _is_synthetic(fit, None, synthetic))
    return fig


register(FigureEntry("fit_weights", fit_weights_figure, "Fitted cost weights",
                     "Weights of the cost terms (on the simplex, each term normalised by its value at the min Error "
                     "solution) fitted to each subject's mean trial at each target. Three terms: ternary plot, "
                     "dots = subjects, diamond = mean over subjects, crosses = bootstrap CI over trials, open "
                     "circles = the true weights of a synthetic cohort; otherwise stacked bars per subject.",
                     "Figure 7", group="fit"))
register(FigureEntry("fit_heldout", heldout_figure, "Held-out error by strategy",
                     "Discrepancy between each subject's held-out movement (leave-one-target-out) and the prediction "
                     "of the fitted mix (black), of every single term and of the paper's strategies (hatched); boxes "
                     "over subjects, thin lines join one subject's values. * the fitted mix predicts better (paired "
                     "test across subjects, Holm-corrected p < α).", "Figure 8", group="fit"))


def make_fit_figures(fit: pd.DataFrame, out_dir, /, *, truth: pd.DataFrame | None = None,
                     tests: pd.DataFrame | None = None, alpha: float = 0.05, synthetic: bool | None = None,
                     styles: StyleRegistry | None = None, formats=FORMATS, dpi: int = 200) -> dict[str, dict[str, Path]]:
    """Draw and write both fit figures (``fit_weights``, ``fit_heldout``) as PDF + PNG in ``out_dir``.

    Returns
    -------
    dict
        ``"fit_weights" / "fit_heldout" -> {"pdf": Path, "png": Path}``.

    Notes
    -----
    Units: dimensionless weights and discrepancies; ``dpi`` dots per inch.
    """
    synthetic = _is_synthetic(fit, truth, synthetic)
    figs = {"fit_weights": fit_weights_figure(fit, truth=truth, synthetic=synthetic, styles=styles),
            "fit_heldout": heldout_figure(fit, tests=tests, alpha=alpha, synthetic=synthetic, styles=styles)}
    return {name: save_figure(f, out_dir, name, formats=formats, dpi=dpi) for name, f in figs.items()}
