"""Robustness of simulation results over optimiser starts.

Each (target, cost, formulation) is simulated from N starts: start 0 is the
paper's initial guess, starts 1…N−1 are perturbed.  A *starts* table has one
row per start with columns ``target, cost, formulation, start`` (int), the
metric columns of a ``metrics.csv`` and optionally ``weighted_cost``,
``converged``, ``stop_reason``, ``final_error_mm``.

Definitions
-----------
- :func:`start_spread`, per group × metric: ``max_abs_dev`` = max over starts
  of |value − value of start 0|; ``rel_dev`` = ``max_abs_dev`` / |value of
  start 0| (0 when both are 0, inf when only the start-0 value is 0, NaN when
  the start-0 value is NaN); ``within`` = ``rel_dev ≤ rel_tol``, or for
  ``*_mm`` metrics also ``max_abs_dev ≤ abs_tol_mm``.  Non-finite values are
  left out of ``min``/``max``/``max_abs_dev``, counted in ``n_missing``, and
  make ``within`` False.
- :func:`weighted_cost_spread`, per group: ``rel_spread`` = (max − min) / |min|
  of ``weighted_cost`` over starts, ``within`` = ``rel_spread ≤ rel_tol``;
  ``best_start`` is the start with the smallest weighted cost.
- ``n_not_converged`` counts starts whose ``converged`` is not true (NA when
  the table has no ``converged`` column).  Non-converged starts are still
  included in the spreads.

Units
-----
``value_start0``, ``min``, ``max``, ``max_abs_dev`` are in the metric's unit
(J², m², mm, J; ``weighted_cost`` as the optimiser reports it);
``abs_tol_mm`` in mm; ``rel_dev``, ``rel_spread``, ``rel_tol`` dimensionless.
"""
from __future__ import annotations

import math
import numbers

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError
from reachlab.stats.claims import truthy
from reachlab.stats.reference import ordered, unit_of
from reachlab.vocabulary import PAPER_STRATEGIES, TABLE_METRICS, TARGETS

GROUP_KEYS = ("target", "cost", "formulation")
SPREAD_COLUMNS = (*GROUP_KEYS, "metric", "n_starts", "value_start0", "min", "max", "max_abs_dev", "rel_dev",
                  "within", "n_not_converged", "n_missing")
WEIGHTED_COLUMNS = (*GROUP_KEYS, "n_starts", "value_start0", "min", "max", "best_start", "rel_spread", "within",
                    "n_not_converged", "n_missing")


def _tolerance(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not (value >= 0 and math.isfinite(value)):
        raise ParameterError(f"{name}: expected a finite number ≥ 0, got {value!r}")
    return float(value)



def _checked(starts, needed) -> pd.DataFrame:
    """Validated copy of ``starts`` with str keys and int ``start``."""
    if not isinstance(starts, pd.DataFrame):
        raise ParameterError(f"starts: expected a pandas DataFrame (one row per start), got {type(starts).__name__}")
    missing = [c for c in (*GROUP_KEYS, "start", *needed) if c not in starts.columns]
    if missing:
        raise ParameterError(f"starts: expected columns {[*GROUP_KEYS, 'start', *needed]}, missing {missing}")
    df = starts.copy()
    for k in GROUP_KEYS:
        df[k] = df[k].fillna("").astype(str)
    start = pd.to_numeric(df["start"], errors="coerce")
    if start.isna().any() or not np.all(start == np.round(start)) or (start < 0).any():
        bad = df["start"][start.isna() | (start != np.round(start)) | (start < 0)].iloc[0]
        raise ParameterError(f"starts: column 'start' expected integers ≥ 0, got {bad!r}")
    df["start"] = start.astype(int)
    dup = df.duplicated([*GROUP_KEYS, "start"])
    if dup.any():
        first = df.loc[dup, [*GROUP_KEYS, "start"]].iloc[0].to_dict()
        raise ParameterError(f"starts: expected one row per target × cost × formulation × start, "
                             f"got a duplicate {first}")
    return df


def _groups(df: pd.DataFrame):
    """``(key, group)`` in paper order (targets, costs), each group sorted by start; start 0 required."""
    t_rank = {t: i for i, t in enumerate(ordered(df["target"], TARGETS))}
    c_rank = {c: i for i, c in enumerate(ordered(df["cost"], PAPER_STRATEGIES))}
    keys = sorted(df.groupby(list(GROUP_KEYS), sort=False).groups,
                  key=lambda k: (t_rank[k[0]], c_rank[k[1]], k[2]))
    grouped = df.groupby(list(GROUP_KEYS), sort=False)
    for key in keys:
        g = grouped.get_group(key).sort_values("start")
        if 0 not in set(g["start"]):
            raise ParameterError(f"starts: expected a start 0 (the paper's start) for target={key[0]!r}, "
                                 f"cost={key[1]!r}, formulation={key[2]!r}, got starts {g['start'].tolist()}")
        yield key, g


def _n_not_converged(g: pd.DataFrame):
    if "converged" not in g.columns:
        return pd.NA
    return int(sum(not truthy(v) for v in g["converged"]))


def _rel(dev: float, ref: float) -> float:
    """``dev / |ref|``, NaN/inf-safe (see module docstring)."""
    if not (math.isfinite(dev) and math.isfinite(ref)):
        return math.nan
    if ref == 0.0:
        return 0.0 if dev == 0.0 else math.inf
    return dev / abs(ref)


def _stats(g: pd.DataFrame, column: str) -> dict:
    """Start-0 value, finite min/max/max |Δ| and the count of non-finite values of one column."""
    vals = pd.to_numeric(g[column], errors="coerce").to_numpy(dtype=float)
    v0 = float(vals[g["start"].to_numpy() == 0][0])
    fin = vals[np.isfinite(vals)]
    if fin.size == 0:
        return dict(value_start0=v0, min=math.nan, max=math.nan, max_abs_dev=math.nan, n_missing=int(vals.size),
                    fin=fin, vals=vals)
    dev = float(np.max(np.abs(fin - v0))) if math.isfinite(v0) else math.nan
    return dict(value_start0=v0, min=float(fin.min()), max=float(fin.max()), max_abs_dev=dev,
                n_missing=int(vals.size - fin.size), fin=fin, vals=vals)


def _spread_row(key, g: pd.DataFrame, metric: str, rel_tol: float, abs_tol_mm: float) -> dict:
    s = _stats(g, metric)
    rel = _rel(s["max_abs_dev"], s["value_start0"])
    ok = rel <= rel_tol or (metric.endswith("_mm") and s["max_abs_dev"] <= abs_tol_mm)
    return dict(zip(GROUP_KEYS, key), metric=metric, n_starts=len(g), value_start0=s["value_start0"],
                min=s["min"], max=s["max"], max_abs_dev=s["max_abs_dev"], rel_dev=rel,
                within=bool(ok and s["n_missing"] == 0), n_not_converged=_n_not_converged(g),
                n_missing=s["n_missing"])


def start_spread(starts: pd.DataFrame, /, *, metrics=TABLE_METRICS, rel_tol: float = 0.02,
                 abs_tol_mm: float = 2.0) -> pd.DataFrame:
    """Spread of each metric over starts, relative to the paper's start 0.

    Parameters
    ----------
    starts : pandas.DataFrame
        One row per start: ``target, cost, formulation, start`` + ``metrics``
        (+ optional ``converged``).
    metrics : sequence of str
        Metric columns to assess.
    rel_tol : float
        Largest relative deviation from start 0 counted as robust.
    abs_tol_mm : float
        For ``*_mm`` metrics, an absolute deviation up to this is also robust.

    Returns
    -------
    pandas.DataFrame
        One row per target × cost × formulation × metric, columns
        ``SPREAD_COLUMNS``: ``target, cost, formulation, metric, n_starts,
        value_start0, min, max, max_abs_dev, rel_dev, within,
        n_not_converged, n_missing``.  ``attrs`` hold ``rel_tol``, ``abs_tol_mm``.

    Raises
    ------
    ParameterError
        Missing columns (named), a group without start 0, duplicate starts,
        bad tolerances.

    Units
    -----
    Values in the metric's unit, ``abs_tol_mm`` mm, relative ones dimensionless.
    """
    metrics = [metrics] if isinstance(metrics, str) else list(metrics)
    if not metrics:
        raise ParameterError("metrics: expected at least one metric column name, got none")
    rel_tol, abs_tol_mm = _tolerance("rel_tol", rel_tol), _tolerance("abs_tol_mm", abs_tol_mm)
    df = _checked(starts, metrics)
    rows = [_spread_row(key, g, m, rel_tol, abs_tol_mm) for key, g in _groups(df) for m in metrics]
    out = pd.DataFrame(rows, columns=list(SPREAD_COLUMNS))
    out["n_not_converged"] = out["n_not_converged"].astype("Int64")
    out["within"] = out["within"].astype(bool)
    out.attrs.update(rel_tol=rel_tol, abs_tol_mm=abs_tol_mm)
    return out


def weighted_cost_spread(starts: pd.DataFrame, /, *, rel_tol: float = 0.01, abs_tol: float = 1e-12) -> pd.DataFrame:
    """Spread of the optimiser's final weighted cost over starts.

    Parameters
    ----------
    starts : pandas.DataFrame
        One row per start: ``target, cost, formulation, start, weighted_cost``
        (+ optional ``converged``).
    rel_tol : float
        Largest ``(max − min) / |min|`` counted as robust.
    abs_tol : float
        ``max − min`` at or below this also counts as robust: an optimum whose cost is zero
        (min COM can cancel the COM shift exactly) has no meaningful relative spread.

    Returns
    -------
    pandas.DataFrame
        One row per target × cost × formulation, columns ``WEIGHTED_COLUMNS``:
        ``target, cost, formulation, n_starts, value_start0, min, max,
        best_start, rel_spread, within, n_not_converged, n_missing``.

    Raises
    ------
    ParameterError
        Missing columns (named), a group without start 0, duplicate starts,
        bad ``rel_tol``.

    Units
    -----
    Costs as the optimiser reports them; ``rel_spread`` dimensionless.
    """
    rel_tol = _tolerance("rel_tol", rel_tol)
    abs_tol = _tolerance("abs_tol", abs_tol)
    df = _checked(starts, ["weighted_cost"])
    rows = []
    for key, g in _groups(df):
        s = _stats(g, "weighted_cost")
        spread = _rel(s["max"] - s["min"], s["min"])
        vals = s["vals"]
        best = int(g["start"].to_numpy()[np.nanargmin(vals)]) if s["fin"].size else pd.NA
        rows.append(dict(zip(GROUP_KEYS, key), n_starts=len(g), value_start0=s["value_start0"], min=s["min"],
                         max=s["max"], best_start=best, rel_spread=spread,
                         within=bool((spread <= rel_tol or s["max"] - s["min"] <= abs_tol) and s["n_missing"] == 0),
                         n_not_converged=_n_not_converged(g), n_missing=s["n_missing"]))
    out = pd.DataFrame(rows, columns=list(WEIGHTED_COLUMNS))
    for c in ("best_start", "n_not_converged"):
        out[c] = out[c].astype("Int64")
    out["within"] = out["within"].astype(bool)
    out.attrs.update(rel_tol=rel_tol, abs_tol=abs_tol)
    return out


def _worst(df: pd.DataFrame, rel_col: str) -> pd.Series:
    """The failing row with the largest relative spread (NaN counts as worst), else the largest overall."""
    pool = df[~df["within"].astype(bool)] if (~df["within"].astype(bool)).any() else df
    rel = pd.to_numeric(pool[rel_col], errors="coerce").fillna(math.inf)
    return pool.loc[rel.idxmax()]


def _describe(row: pd.Series, rel_col: str) -> str:
    metric = row["metric"] if "metric" in row.index else "weighted_cost"
    unit = unit_of(metric)
    unit = f" {unit}" if unit else ""
    where = "/".join(str(row[k]) for k in GROUP_KEYS if str(row[k]))
    text = (f"{where} {metric}: {rel_col} {row[rel_col]:.3g} (start 0 {row['value_start0']:.4g}{unit}, "
            f"range {row['min']:.4g}–{row['max']:.4g}{unit}")
    if "max_abs_dev" in row.index:
        text += f", max |Δ| {row['max_abs_dev']:.3g}{unit}"
    extra = [f"{int(row[c])} {c.removeprefix('n_').replace('_', ' ')}" for c in ("n_not_converged", "n_missing")
             if not pd.isna(row[c]) and int(row[c]) > 0]
    return text + (f"; {', '.join(extra)}" if extra else "") + ")"


def spread_summary(spread_df: pd.DataFrame, /) -> str:
    """Short text: how many quantities are within tolerance and the worst one with its numbers.

    Parameters
    ----------
    spread_df : pandas.DataFrame
        :func:`start_spread` or :func:`weighted_cost_spread` output.

    Returns
    -------
    str
        E.g. ``"59 of 60 quantities within tolerance; worst: low/power/paper
        com_ap_mm: rel_dev 0.051 (start 0 82.1 mm, range 78–86.3 mm, max |Δ| 4.2 mm)"``.

    Units
    -----
    Those of the quantities (see the module docstring).
    """
    if not isinstance(spread_df, pd.DataFrame):
        raise ParameterError(f"spread_df: expected start_spread/weighted_cost_spread output, "
                             f"got {type(spread_df).__name__}")
    rel_col = "rel_dev" if "rel_dev" in spread_df.columns else "rel_spread"
    needed = [*GROUP_KEYS, "within", "value_start0", "min", "max", rel_col, "n_not_converged", "n_missing"]
    missing = [c for c in needed if c not in spread_df.columns]
    if missing:
        raise ParameterError(f"spread_df: expected start_spread/weighted_cost_spread output, missing {missing}")
    if spread_df.empty:
        return "0 quantities assessed"
    n_in = int(spread_df["within"].astype(bool).sum())
    text = f"{n_in} of {len(spread_df)} quantities within tolerance"
    return f"{text}; worst: {_describe(_worst(spread_df, rel_col), rel_col)}"
