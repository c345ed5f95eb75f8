"""Compare simulation metrics with experimental reference data (paper Tables 3 and 4).

For every target × cost × metric the simulated value is tested against the
experimental subjects with a two-sided one-sample t-test
(:func:`reachlab.stats.ttest.one_sample_ttest`): on the subjects' raw values
when the reference has them (``route='raw'``), otherwise on the published
mean ± SEM/SD (``route='summary'``).

Multiple-comparison correction (``correction='holm'|'fdr'``) is applied within
each *family*: the comparisons of one paper table for one simulation
formulation — Table 3 = ``com_ap_mm`` + ``com_ml_mm`` (all targets and costs
together), Table 4 = ``total_energy_J``; any other metric is its own family.
``marker`` is derived from ``p_adj`` (equal to ``p`` with ``'none'``).

Units
-----
``simulated``, ``ref_mean``, ``ref_sd``, ``ref_sem``, ``mean_diff``,
``ci_low``, ``ci_high`` (and ``tost_margin``) are in the metric's unit
(mm for COM displacement, J for total energy); ``t``, ``p``, ``d`` are
dimensionless.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError
from reachlab.stats.arbitrary import arbitrary_quantities
from reachlab.stats.corrections import METHODS, adjust_pvalues
from reachlab.stats.reference import load_reference, ordered
from reachlab.stats.ttest import one_sample_ttest, tost_equivalence
from reachlab.vocabulary import PAPER_METRICS, PAPER_STRATEGIES, TARGETS

FAMILIES = {"com_ap_mm": "table3", "com_ml_mm": "table3", "total_energy_J": "table4"}
COMPARISON_COLUMNS = ("target", "cost", "metric", "simulated", "ref_mean", "ref_sd", "ref_sem", "n", "t", "df",
                      "p", "p_adj", "mean_diff", "ci_low", "ci_high", "d", "marker", "dispersion_given", "route")
EXTRA_COLUMNS = ("formulation", "converged", "start_dependent", "family", "correction", "alpha")
TOST_COLUMNS = ("tost_margin", "tost_p", "tost_p_lower", "tost_p_upper", "equivalent")
RANKING_DEFINITION = (
    "n_tests: comparisons with a p value for this cost; n_ns: those not significantly different from "
    "experiment (marker 'ns', i.e. p_adj >= alpha); frac_ns = n_ns / n_tests; mean_abs_t: mean |t| over "
    "them (smaller = closer to experiment); mean_nrmse: mean over curves of RMSE / range of the "
    "experimental mean curve (if curves are given); rank: by n_ns descending, then mean_abs_t ascending.")


def family_of(metric: str) -> str:
    """Correction family of a metric: ``'table3'``, ``'table4'`` or the metric itself."""
    return FAMILIES.get(metric, metric)


def _check_sim(sim, metrics) -> list[str]:
    if not isinstance(sim, pd.DataFrame):
        raise ParameterError(f"sim: expected a pandas DataFrame (simulation metrics.csv), got {type(sim).__name__}")
    missing = [c for c in ("target", "cost", *metrics) if c not in sim.columns]
    if missing:
        raise ParameterError(f"sim: expected columns target, cost, {', '.join(metrics)}; missing {missing}")
    keys = ["target", "cost"] + (["formulation"] if "formulation" in sim.columns else [])
    dup = sim.duplicated(keys)
    if dup.any():
        first = sim.loc[dup, keys].iloc[0].to_dict()
        raise ParameterError(f"sim: expected one row per {' × '.join(keys)}, got a duplicate {first}")
    return keys


def _check_margins(margins, metrics) -> dict:
    if margins is None:
        return {}
    unknown = [m for m in margins if m not in metrics]
    if unknown:
        raise ParameterError(f"equivalence_margins: expected keys among metrics {list(metrics)}, got {unknown}")
    return dict(margins)


def _nan_row(ref: dict, route: str) -> dict:
    nan = math.nan
    return dict(t=nan, df=np.nan, p=nan, mean_diff=nan, ci_low=nan, ci_high=nan, d=nan, marker="n/a",
                dispersion_given="sample" if route == "raw" else "sem", route=route, n=ref["n"])


def _test_one(value: float, ref: dict, alpha: float, margin) -> dict:
    """t-test (and TOST) of one simulated value against one reference row."""
    values = ref.get("values")
    route = "raw" if values is not None and not (isinstance(values, float) and math.isnan(values)) else "summary"
    if not math.isfinite(value):
        out = _nan_row(ref, route)
    else:
        if route == "raw":
            kw = dict(sample=np.asarray(values, dtype=float))
        elif ref.get("sem") is not None and math.isfinite(ref["sem"]):
            kw = dict(mean=ref["mean"], sem=ref["sem"], n=ref["n"])
        else:
            kw = dict(mean=ref["mean"], sd=ref["sd"], n=ref["n"])
        res = one_sample_ttest(value, alpha=alpha, **kw).as_dict()
        out = {k: res[k] for k in ("t", "df", "p", "mean_diff", "ci_low", "ci_high", "d", "marker",
                                   "dispersion_given", "n")}
        out["route"] = route
        if margin is not None:
            tost = tost_equivalence(value, margin=margin, alpha=alpha, **kw)
            out.update(tost_p=tost.p, tost_p_lower=tost.p_lower, tost_p_upper=tost.p_upper,
                       equivalent=tost.equivalent)
    if margin is not None:
        out["tost_margin"] = float(margin)
    return out


def _lookup(ref: pd.DataFrame) -> dict:
    return {(str(r["target"]), str(r["metric"])): r for r in ref.to_dict("records")}


def _row(sim_row: dict, metric: str, ref: dict, alpha: float, margins: dict) -> dict:
    target, cost = str(sim_row["target"]), str(sim_row["cost"])
    try:
        value = float(sim_row[metric])
        res = _test_one(value, ref, alpha, margins.get(metric))
    except ParameterError as exc:
        raise ParameterError(f"target={target!r}, cost={cost!r}, metric={metric!r}: {exc}") from exc
    form = sim_row.get("formulation", "")
    form = "" if form is None or (not isinstance(form, str) and pd.isna(form)) else str(form)
    return dict(target=target, cost=cost, metric=metric, simulated=value, ref_mean=ref["mean"],
                ref_sd=ref["sd"], ref_sem=ref["sem"], formulation=form,
                converged=sim_row.get("converged", np.nan), family=family_of(metric),
                start_dependent=metric in arbitrary_quantities(sim_row), **res)


def _sorted(df: pd.DataFrame, metrics: list[str]) -> pd.DataFrame:
    """Rows in target (high, middle, low), cost (paper order), metric order."""
    orders = {"target": ordered(df["target"], TARGETS), "cost": ordered(df["cost"], PAPER_STRATEGIES), "metric": metrics}
    ranks = {k: {v: i for i, v in enumerate(vals)} for k, vals in orders.items()}
    df = df.sort_values(["formulation", "target", "cost", "metric"], kind="stable",
                        key=lambda s: s.map(ranks[s.name]) if s.name in ranks else s)
    return df.reset_index(drop=True)


def _apply_correction(df: pd.DataFrame, correction: str, alpha: float) -> pd.DataFrame:
    df["p_adj"] = np.nan
    for _, idx in df.groupby(["formulation", "family"], sort=False).groups.items():
        df.loc[idx, "p_adj"] = adjust_pvalues(df.loc[idx, "p"].to_numpy(dtype=float), method=correction)
    padj = df["p_adj"].to_numpy(dtype=float)
    df["marker"] = np.where(np.isnan(padj), "n/a", np.where(padj < alpha, "*", "ns"))
    df["correction"], df["alpha"] = correction, alpha
    return df


def compare_to_reference(sim: pd.DataFrame, reference, *, metrics=PAPER_METRICS, correction: str = "none",
                         alpha: float = 0.05, equivalence_margins: dict | None = None) -> pd.DataFrame:
    """Test every simulated target × cost × metric against the experimental reference.

    Parameters
    ----------
    sim : pandas.DataFrame
        Simulation ``metrics.csv`` rows (``target, cost, [formulation,
        converged,] <metrics>``), one per target × cost (× formulation).
    reference : str, path or pandas.DataFrame
        Anything :func:`reachlab.stats.reference.load_reference` accepts
        (``'paper'``, an ingest directory, a reference table).
    metrics : sequence of str
        Metric columns to compare.
    correction : {'none', 'holm', 'fdr'}
        Multiple-comparison correction within each family (see module doc).
    alpha : float
        Significance level for ``marker`` (and the TOST).
    equivalence_margins : dict, optional
        ``metric -> margin`` (> 0, metric's unit); adds TOST columns
        (uncorrected) for those metrics.

    Returns
    -------
    pandas.DataFrame
        One row per target × cost × metric with columns ``COMPARISON_COLUMNS``
        + ``formulation, converged, family, correction, alpha`` (+ TOST
        columns).  A NaN simulated value gives NaN statistics and marker ``'n/a'``.

    Raises
    ------
    ParameterError
        Bad ``sim``/options, or the reference lacks a simulated target/metric.

    Notes
    -----
    Units: those of each metric (mm, J); see the module docstring.
    """
    metrics = [metrics] if isinstance(metrics, str) else list(metrics)
    if not metrics:
        raise ParameterError("metrics: expected at least one metric name, got none")
    if correction not in METHODS:
        raise ParameterError(f"correction: expected one of {sorted(METHODS)}, got {correction!r}")
    _check_sim(sim, metrics)
    margins = _check_margins(equivalence_margins, metrics)
    ref = load_reference(reference, targets=sorted(set(sim["target"].astype(str))), metrics=metrics)
    lookup = _lookup(ref)
    rows = []
    for sim_row in sim.to_dict("records"):
        for m in metrics:
            key = (str(sim_row["target"]), m)
            if key not in lookup:
                raise ParameterError(f"reference: expected a row for target={key[0]!r}, metric={m!r}, got none")
            rows.append(_row(sim_row, m, lookup[key], alpha, margins))
    df = _apply_correction(_sorted(pd.DataFrame(rows), metrics), correction, alpha)
    extra = [c for c in TOST_COLUMNS if c in df.columns]
    return df[list(COMPARISON_COLUMNS) + list(EXTRA_COLUMNS) + extra].reset_index(drop=True)


def _mean_nrmse(curves: pd.DataFrame | None) -> dict:
    if curves is None:
        return {}
    missing = [c for c in ("cost", "nrmse") if c not in curves.columns]
    if missing:
        raise ParameterError(f"curves: expected columns 'cost', 'nrmse' (compare_curves rows + cost), "
                             f"missing {missing}")
    nrmse = pd.to_numeric(curves["nrmse"], errors="coerce")
    return nrmse.groupby(curves["cost"].astype(str)).mean().to_dict()


def rank_strategies(comparisons: pd.DataFrame, *, curves: pd.DataFrame | None = None) -> pd.DataFrame:
    """Rank cost functions by their agreement with experiment.

    Parameters
    ----------
    comparisons : pandas.DataFrame
        Output of :func:`compare_to_reference`.
    curves : pandas.DataFrame, optional
        Curve agreement rows with columns ``cost`` and ``nrmse`` (e.g.
        :func:`reachlab.stats.agreement.compare_curves` output with a ``cost`` column).

    Returns
    -------
    pandas.DataFrame
        Per cost: ``cost, n_tests, n_ns, frac_ns, mean_abs_t, [mean_nrmse,] rank``,
        sorted by rank.  Definitions (``RANKING_DEFINITION``) are in
        ``df.attrs['definition']``: n_ns = comparisons with marker ``'ns'``
        (p_adj >= alpha); mean_abs_t = mean |t|; mean_nrmse = mean
        RMSE / range(experimental curve); rank by n_ns desc., mean_abs_t asc.

    Notes
    -----
    Units: all columns are counts or dimensionless.
    """
    missing = [c for c in ("cost", "t", "p", "marker") if c not in comparisons.columns]
    if missing:
        raise ParameterError(f"comparisons: expected compare_to_reference output, missing columns {missing}")
    rows = []
    for cost, g in comparisons.groupby(comparisons["cost"].astype(str), sort=False):
        tested = g[np.isfinite(g["p"].to_numpy(dtype=float))]
        n_tests, n_ns = len(tested), int((tested["marker"] == "ns").sum())
        rows.append(dict(cost=cost, n_tests=n_tests, n_ns=n_ns, frac_ns=n_ns / n_tests if n_tests else np.nan,
                         mean_abs_t=float(np.abs(tested["t"].to_numpy(dtype=float)).mean()) if n_tests else np.nan))
    out = pd.DataFrame(rows, columns=["cost", "n_tests", "n_ns", "frac_ns", "mean_abs_t"])
    nrmse = _mean_nrmse(curves)
    if curves is not None:
        out["mean_nrmse"] = out["cost"].map(nrmse).astype(float)
    out = out.sort_values(["n_ns", "mean_abs_t"], ascending=[False, True], kind="stable").reset_index(drop=True)
    out["rank"] = np.arange(1, len(out) + 1)
    out.attrs["definition"] = RANKING_DEFINITION
    return out
