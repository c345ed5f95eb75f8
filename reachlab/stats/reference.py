"""Experimental reference data: the paper's published summaries or an ingest output.

A *reference table* has one row per ``target`` × ``metric`` with columns
``target, metric, mean, sd, sem, n, unit, source, values``.  ``values`` holds the
subjects' raw values (a 1-D float ndarray) when they are known — then the raw
route of :func:`reachlab.stats.ttest.one_sample_ttest` is used — and ``None``
for published summaries (summary route).

Units
-----
``mean``, ``sd``, ``sem`` and ``values`` are in the metric's unit, given by the
metric-name suffix (``_mm`` → mm, ``_J`` → J, ``_s`` → s, ...; see ``unit``).
"""
from __future__ import annotations

import math
from importlib import resources
from pathlib import Path

import numpy as np
import pandas as pd

from reachlab.errors import FileFormatError, ParameterError
from reachlab.io.processed import SUBJECT_MEANS_FILE

REFERENCE_COLUMNS = ("target", "metric", "mean", "sd", "sem", "n", "unit", "source", "values")
_UNIT_SUFFIXES = (("_m_s", "m/s"), ("_J2", "J^2"), ("_m2", "m^2"), ("_mm", "mm"), ("_J", "J"), ("_s", "s"))


def ordered(values, preferred) -> list[str]:
    """Distinct ``values`` as str: those in ``preferred`` first (in its order), then the rest as seen."""
    seen = list(dict.fromkeys(str(v) for v in values))
    return [v for v in preferred if v in seen] + [v for v in seen if v not in preferred]


def unit_of(metric: str) -> str:
    """Unit of a reachlab metric from its name suffix (``''`` if unknown)."""
    for suffix, unit in _UNIT_SUFFIXES:
        if metric.endswith(suffix):
            return unit
    return ""


def _data_file(name: str) -> Path:
    return Path(str(resources.files("reachlab") / "data" / name))


def _read_package_csv(name: str, required: tuple[str, ...]) -> pd.DataFrame:
    path = _data_file(name)
    df = pd.read_csv(path, keep_default_na=False, na_values=[""], dtype={"marker": str, "note": str})
    missing = [c for c in required if c not in df.columns]
    if missing:
        raise FileFormatError(f"expected columns {list(required)}, missing {missing}", path=path)
    return df


def _paper_reference() -> pd.DataFrame:
    df = _read_package_csv("paper_reference.csv", ("target", "metric", "mean", "sem", "n", "unit", "source"))
    df["n"] = df["n"].astype(int)
    df["sd"] = df["sem"] * np.sqrt(df["n"].to_numpy(dtype=float))
    df["values"] = pd.Series([None] * len(df), dtype=object)
    return df[list(REFERENCE_COLUMNS)].reset_index(drop=True)


def load_paper_simulations() -> pd.DataFrame:
    """The paper's simulated values (Tables 2–4) per target × strategy.

    Returns
    -------
    pandas.DataFrame
        Columns ``table, target, cost, metric, value, unit, marker, note,
        source``; ``cost`` (the strategy, named as in every table) in ``error, power, com, power+com``; ``marker``
        is the printed ``'*'``/``'ns'`` or ``''`` where none was printed.

    Notes
    -----
    Units: ``total_power_sq_J2`` J², ``final_com_sq_m2`` m², ``cpu_s`` s (the
    paper's CPU hours × 3600), ``com_ap_mm``/``com_ml_mm`` mm,
    ``total_energy_J`` J (column ``unit``).
    """
    cols = ("table", "target", "cost", "metric", "value", "unit", "marker", "note", "source")
    df = _read_package_csv("paper_simulations.csv", cols)
    df["marker"] = df["marker"].fillna("").astype(str)
    df["note"] = df["note"].fillna("").astype(str)
    return df[list(cols)].reset_index(drop=True)


def _summary_rows(target: str, group: pd.DataFrame, metrics: list[str], source: str) -> list[dict]:
    rows = []
    for m in metrics:
        x = pd.to_numeric(group[m], errors="coerce").to_numpy(dtype=float)
        x = x[np.isfinite(x)]
        n = int(x.size)
        sd = float(np.std(x, ddof=1)) if n >= 2 else math.nan
        rows.append(dict(target=target, metric=m, mean=float(x.mean()) if n else math.nan, sd=sd,
                         sem=sd / math.sqrt(n) if n >= 2 else math.nan, n=n, unit=unit_of(m),
                         source=source, values=x))
    return rows


def _from_subject_means(path: Path) -> pd.DataFrame:
    try:
        df = pd.read_parquet(path)
    except Exception as exc:  # pyarrow raises several types
        raise FileFormatError(f"cannot read as Parquet ({exc})", path=path) from exc
    for col in ("subject", "target"):
        if col not in df.columns:
            raise FileFormatError(f"expected columns 'subject', 'target', <metrics>; missing {col!r}", path=path)
    dup = df.duplicated(["subject", "target"])
    if dup.any():
        row = int(np.argmax(dup.to_numpy()))
        raise FileFormatError("expected one row per subject × target, got a duplicate", path=path, row=row)
    skip = {"subject", "target", "n_trials"}
    metrics = [c for c in df.columns if c not in skip and pd.api.types.is_numeric_dtype(df[c])]
    if not metrics:
        raise FileFormatError("expected at least one numeric metric column, got none", path=path)
    rows = []
    for target, group in df.groupby(df["target"].astype(str), sort=False):
        rows += _summary_rows(str(target), group, metrics, str(path))
    out = pd.DataFrame(rows, columns=list(REFERENCE_COLUMNS))
    out["n"] = out["n"].astype(int)
    return out


def _resolve_path(name_or_dir) -> Path:
    path = Path(name_or_dir)
    if path.is_dir():
        path = path / SUBJECT_MEANS_FILE
    if not path.is_file():
        raise ParameterError(f"reference: expected 'paper' or an ingest output directory containing "
                             f"{SUBJECT_MEANS_FILE}, got {str(name_or_dir)!r} ({path} does not exist)")
    return path


def _select(ref: pd.DataFrame, targets, metrics, what: str) -> pd.DataFrame:
    for col, wanted in (("target", targets), ("metric", metrics)):
        if wanted is None:
            continue
        wanted = [wanted] if isinstance(wanted, str) else list(wanted)
        missing = [w for w in wanted if w not in set(ref[col])]
        if missing:
            raise ParameterError(f"reference {what}: expected {col}s {wanted}, missing {missing} "
                                 f"(available: {sorted(set(ref[col]))})")
        ref = ref[ref[col].isin(wanted)]
    return ref.reset_index(drop=True)


def load_reference(name_or_dir, *, targets=None, metrics=None) -> pd.DataFrame:
    """Load experimental reference data as a reference table.

    Parameters
    ----------
    name_or_dir : str, path or pandas.DataFrame
        ``'paper'``: the paper's published mean ± SEM (n = 15, Tables 3 and 4,
        ``reachlab/data/paper_reference.csv``).  A directory (or the file
        itself): an ingest output with ``subject_means.parquet`` (columns
        ``subject, target, n_trials, <metrics>``); the raw per-subject values
        are kept in ``values``.  A DataFrame: a reference table, validated.
    targets, metrics : sequence of str, optional
        Required targets / metrics; the result is restricted to them.

    Returns
    -------
    pandas.DataFrame
        Columns ``target, metric, mean, sd, sem, n, unit, source, values``.

    Raises
    ------
    ParameterError
        Unknown name, missing directory/file, or a required target/metric missing.
    FileFormatError
        ``subject_means.parquet`` unreadable or malformed.

    Notes
    -----
    Units: those of each metric (column ``unit``).  For the paper,
    ``sd = sem * sqrt(n)``.  NaN subject values are missing subjects and are
    not counted in ``n``.
    """
    if isinstance(name_or_dir, pd.DataFrame):
        missing = [c for c in ("target", "metric", "mean", "n") if c not in name_or_dir.columns]
        if missing:
            raise ParameterError(f"reference: expected a reference table with columns "
                                 f"{list(REFERENCE_COLUMNS)}, missing {missing}")
        ref, what = name_or_dir.copy(), "table"
        for col, default in (("sd", math.nan), ("sem", math.nan), ("unit", ""), ("source", "table"), ("values", None)):
            if col not in ref.columns:
                ref[col] = pd.Series([default] * len(ref), dtype=object if default is None else None)
    elif isinstance(name_or_dir, str) and name_or_dir.strip().lower() == "paper":
        ref, what = _paper_reference(), "'paper'"
    elif isinstance(name_or_dir, (str, Path)):
        path = _resolve_path(name_or_dir)
        ref, what = _from_subject_means(path), repr(str(path))
    else:
        raise ParameterError(f"reference: expected 'paper', a directory or a DataFrame, "
                             f"got {type(name_or_dir).__name__}")
    return _select(ref, targets, metrics, what)
