"""The processed folder an ``ingest`` writes: its file names and the readers later stages use.

``trials.parquet``, ``subject_means.parquet``, ``target_summary.parquet`` (the tidy tables of
:mod:`reachlab.ingest.layout`, which writes them), ``trajectories/<trial_id>.parquet`` (one
per-sample table per trial) and ``manifest.json``.  The names and readers are here, in ``io``,
so that the statistics read an ingest output without importing the pipeline (and Pinocchio).

Units
-----
As stored (SI; metrics in the units their names carry).
"""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from reachlab.errors import FileFormatError, ParameterError

#: the processed folder: these tables, one trajectory file per trial, and the ingest manifest
TRIALS_FILE = "trials.parquet"
SUBJECT_MEANS_FILE = "subject_means.parquet"
TARGET_SUMMARY_FILE = "target_summary.parquet"
MANIFEST_FILE = "manifest.json"
TRAJECTORY_DIR = "trajectories"


def _read(path: Path) -> pd.DataFrame:
    if not path.is_file():
        raise ParameterError(f"processed directory: expected {path} (run 'reachlab ingest' first), "
                             f"but it does not exist")
    try:
        return pd.read_parquet(path)
    except Exception as exc:  # pyarrow raises several types
        raise FileFormatError(f"cannot read as Parquet ({exc})", path=path) from exc


def load_trials(processed_dir, /) -> pd.DataFrame:
    """The ``trials`` table of an ingest output directory (all rows, ``ok`` or not)."""
    return _read(Path(processed_dir) / TRIALS_FILE)


def load_subject_means(processed_dir, /) -> pd.DataFrame:
    """The ``subject_means`` table of an ingest output directory."""
    return _read(Path(processed_dir) / SUBJECT_MEANS_FILE)


def load_target_summary(processed_dir, /) -> pd.DataFrame:
    """The ``target_summary`` table of an ingest output directory."""
    return _read(Path(processed_dir) / TARGET_SUMMARY_FILE)


def trajectory_path(processed_dir, trial_id: str, /) -> Path:
    """Where the time series of ``trial_id`` is stored."""
    return Path(processed_dir) / TRAJECTORY_DIR / f"{trial_id}.parquet"


def load_trajectory(processed_dir, trial_id: str, /) -> pd.DataFrame:
    """The per-sample trajectory table (``reachlab.trajectory.schema`` columns) of one ingested trial.

    Raises
    ------
    ParameterError
        Unknown ``trial_id`` (the message lists the ids available).
    """
    path = trajectory_path(processed_dir, trial_id)
    if not path.is_file():
        known = sorted(p.stem for p in (Path(processed_dir) / TRAJECTORY_DIR).glob("*.parquet"))
        raise ParameterError(f"trial_id: expected one of {known[:20]}{' …' if len(known) > 20 else ''} "
                             f"in {Path(processed_dir) / TRAJECTORY_DIR}, got {trial_id!r}")
    return _read(path)
