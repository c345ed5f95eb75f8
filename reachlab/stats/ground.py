"""The force-plate summary: how well the model's ankle moment and COM agree with the plates, per target.

Input: the trials table (``trials.parquet``) with the :data:`reachlab.vocabulary.FORCE_PLATE_METRICS`
columns written by ingest (:func:`reachlab.ingest.plates.plate_metrics`; NaN for trials without plates).

Units
-----
As the metric names say: ``ankle_moment_rmse_Nm`` N·m, ``ankle_moment_r`` dimensionless,
``cop_com_rmse_mm`` mm.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError
from reachlab.stats.reference import ordered
from reachlab.vocabulary import FORCE_PLATE_LABELS, FORCE_PLATE_METRICS, TARGETS

#: the row of all targets together
ALL = "all"


def summary_columns() -> list[str]:
    """Columns of :func:`force_plate_summary`: target, n_trials, then ``<metric>_mean``/``_sd`` per metric."""
    return ["target", "n_trials", *(f"{m}_{s}" for m in FORCE_PLATE_METRICS for s in ("mean", "sd"))]


def _with_plates(trials_df: pd.DataFrame) -> pd.DataFrame:
    missing = [c for c in ("target", *FORCE_PLATE_METRICS) if c not in trials_df.columns]
    if missing:
        raise ParameterError(f"trials table: expected columns {missing} (force-plate metrics from ingest), "
                             f"got {list(trials_df.columns)}")
    df = trials_df
    if "ok" in df.columns:
        df = df[df["ok"].astype(bool)]
    values = df[list(FORCE_PLATE_METRICS)].apply(pd.to_numeric, errors="coerce")
    return df[np.isfinite(values.to_numpy(dtype=float)).any(axis=1)]


def _row(target: str, group: pd.DataFrame) -> dict:
    row = {"target": target, "n_trials": int(len(group))}
    for m in FORCE_PLATE_METRICS:
        v = pd.to_numeric(group[m], errors="coerce").dropna().to_numpy(dtype=float)
        row[f"{m}_mean"] = float(v.mean()) if v.size else float("nan")
        row[f"{m}_sd"] = float(v.std(ddof=1)) if v.size > 1 else float("nan")
    return row


def force_plate_summary(trials_df: pd.DataFrame, /) -> pd.DataFrame:
    """Per target (the paper's order, then any other) and over all: trials with plates, mean ± SD of each metric.

    A trial "has plates" when any force-plate metric is finite; failed trials (``ok`` False) are left
    out.  Empty (the columns of :func:`summary_columns`, no rows) when no trial has plates — the report
    then shows no force-plate section.  SD is the sample SD (ddof 1; NaN for a single trial).

    Raises
    ------
    ParameterError
        The table lacks ``target`` or a force-plate metric column.

    Units
    -----
    As the metric names say (N·m, r, mm); ``n_trials`` a count.
    """
    df = _with_plates(trials_df)
    if df.empty:
        return pd.DataFrame(columns=summary_columns())
    rows = [_row(t, df[df["target"].astype(str) == t]) for t in ordered(df["target"], TARGETS)]
    rows.append(_row(ALL, df))
    out = pd.DataFrame(rows, columns=summary_columns())
    out.attrs["caption"] = ("Force plates vs the model, mean ± SD over trials with plates: "
                            + "; ".join(FORCE_PLATE_LABELS[m] for m in FORCE_PLATE_METRICS))
    return out
