"""The tidy ingest tables and the readers later stages use.

* ``trials``: one row per source file (see ``docs/CONTRACTS.md``) — ``subject, target, trial,
  source, ok, <metrics>, onset_s, contact_s``, then ``onset_idx, contact_idx, peak_idx,
  trial_id, n_samples, zero_joints, leg, synthetic, warnings, error`` and ``q0_<dof>`` (the
  smoothed posture at onset, rad).  Failed trials have ``ok = False``, NaN metrics and the
  reason in ``error``.
* ``subject_means``: ``subject, target, n_trials, <metrics>`` — means over a subject's ok trials.
* ``target_summary``: ``target, metric, mean, sd, sem, n`` — across subjects (of subject means).

Units
-----
Metrics in the units their names carry; times s; ``q0_*`` rad.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from reachlab.errors import FileFormatError, ParameterError
from reachlab.io import atomic
from reachlab.io.processed import (  # the folder's names and readers live in io (stats reads them too)
    MANIFEST_FILE,
    SUBJECT_MEANS_FILE,
    TARGET_SUMMARY_FILE,
    TRAJECTORY_DIR,
    TRIALS_FILE,
    load_subject_means,
    load_target_summary,
    load_trajectory,
    load_trials,
    trajectory_path,
)
from reachlab.kinematics.lab import LabFrame
from reachlab.trajectory.metadata import TRIAL, arrow_table, read_metadata
from reachlab.vocabulary import DOF_NAMES, FORCE_PLATE_METRICS, METRIC_NAMES, TARGETS

#: the ``movement`` column: a reach (events and metrics), quiet standing (none: the hand never moved), or a
#: movement that is no reach (other: gait, running, a task without onset and contact); only reaches enter the
#: statistics
REACH, STATIC, OTHER = "reach", "none", "other"
EXTRA_COLUMNS = ("movement", "onset_idx", "contact_idx", "peak_idx", "trial_id", "n_samples", "zero_joints", "leg",
                 "synthetic", "warnings", "error", "window_samples", "notes")
#: marker trials (NaN/empty for other kinds): the body's markers against the measured ones (RMS, and the worst
#: marker), how far the feet moved and the legs' angles were apart; the body mass the plates weighed
KINEMATICS_COLUMNS = ("marker_rmse_mm", "marker_worst", "feet_motion_mm", "legs_apart_deg", "plate_mass_kg")
#: the larger peak of the two ankle moments the plate check compares, N·m (NaN without plates)
PLATE_PEAK_COLUMN = "ankle_moment_peak_Nm"
#: force-plate checks (NaN for trials without plates; ``ingest.force_plates``, :mod:`reachlab.ingest.plates`)
TRIAL_COLUMNS = (("subject", "target", "trial", "source", "ok") + METRIC_NAMES + ("onset_s", "contact_s")
                 + FORCE_PLATE_METRICS + (PLATE_PEAK_COLUMN,) + KINEMATICS_COLUMNS + EXTRA_COLUMNS
                 + tuple(f"q0_{n}" for n in DOF_NAMES))
_INT_COLUMNS = ("trial", "onset_idx", "contact_idx", "peak_idx", "n_samples", "window_samples")
_TEXT_COLUMNS = ("subject", "target", "source", "movement", "trial_id", "zero_joints", "leg", "warnings", "error",
                 "notes", "marker_worst")


def failed_row(source: str, error: str, *, subject: str = "", target: str = "", trial=None) -> dict:
    """A ``trials`` row for a trial that could not be processed."""
    return {"subject": subject, "target": target, "trial": trial, "source": source, "ok": False,
            "trial_id": "", "error": error, "synthetic": False}


def trials_table(rows: list[dict], /) -> pd.DataFrame:
    """Rows → the ``trials`` table (column order and dtypes fixed; sorted by subject, target, trial)."""
    df = pd.DataFrame(rows, columns=list(TRIAL_COLUMNS))
    for c in _INT_COLUMNS:
        df[c] = pd.array(df[c], dtype="Int64")
    for c in _TEXT_COLUMNS:
        col = df[c].astype(object)
        df[c] = col.where(col.notna(), "").astype(str)
    for c in ("ok", "synthetic"):   # missing (NaN/None) → False, whatever dtype the rows gave the column
        col = df[c].astype(object)
        df[c] = col.where(col.notna(), False).astype(bool)
    float_cols = [c for c in df.columns if c not in _INT_COLUMNS + _TEXT_COLUMNS + ("ok", "synthetic")]
    df[float_cols] = df[float_cols].astype(float)
    order = {t: k for k, t in enumerate(TARGETS)}
    key = df["target"].map(order).fillna(len(order))
    df = df.assign(_t=key).sort_values(["subject", "_t", "trial", "source"], na_position="last", kind="stable")
    return df.drop(columns="_t").reset_index(drop=True)


def reaches(trials: pd.DataFrame, /) -> pd.Series:
    """Mask of the ok trials that are reaches (quiet standing and other movements have no events or reach
    metrics)."""
    movement = trials["movement"] if "movement" in trials else pd.Series(REACH, index=trials.index)
    return trials["ok"].astype(bool) & ~movement.astype(str).isin((STATIC, OTHER))


def subject_means(trials: pd.DataFrame, /) -> pd.DataFrame:
    """Per subject × target: ``n_trials`` (ok reach trials) and the mean of every metric."""
    ok = trials[reaches(trials)]
    cols = ["subject", "target", "n_trials", *METRIC_NAMES]
    if ok.empty:
        return pd.DataFrame({c: pd.Series(dtype=float if c in METRIC_NAMES else object) for c in cols})
    g = ok.groupby(["subject", "target"], sort=False)
    out = g[list(METRIC_NAMES)].mean().reset_index()
    out.insert(2, "n_trials", g.size().to_numpy().astype(int))
    order = {t: k for k, t in enumerate(TARGETS)}
    out = out.assign(_t=out["target"].map(order)).sort_values(["subject", "_t"], kind="stable")
    return out.drop(columns="_t").reset_index(drop=True)[cols]


def target_summary(means: pd.DataFrame, /) -> pd.DataFrame:
    """Per target × metric, across subjects: ``mean, sd`` (ddof 1), ``sem = sd/√n`` and ``n``."""
    rows = []
    for target in [t for t in TARGETS if t in set(means["target"])]:
        sub = means[means["target"] == target]
        for m in METRIC_NAMES:
            x = sub[m].to_numpy(dtype=float)
            x = x[np.isfinite(x)]
            n = int(x.size)
            sd = float(np.std(x, ddof=1)) if n >= 2 else math.nan
            rows.append({"target": target, "metric": m, "mean": float(x.mean()) if n else math.nan, "sd": sd,
                         "sem": sd / math.sqrt(n) if n >= 2 else math.nan, "n": n})
    df = pd.DataFrame(rows, columns=["target", "metric", "mean", "sd", "sem", "n"])
    df["n"] = df["n"].astype(int)
    return df


def write_trajectory(df: pd.DataFrame, path, /, *, subject: str | None = None, synthetic: bool | None = None,
                     rate_hz: float | None = None, lab_frame: dict | None = None) -> Path:
    """Write a trajectory table (all-float columns) to Parquet atomically, fast.

    The frame goes to Arrow as one float block (no pandas metadata; the default index is not
    stored) and is written without dictionary encoding or statistics — five times faster than
    ``DataFrame.to_parquet`` for these 250-column tables; :func:`load_trajectory` reads it back
    identically.  The schema carries the trajectory metadata (units per column, ``subject``,
    ``synthetic``, ``rate_hz`` — default from ``time_s`` —, the reachlab version and, for a trial
    placed in a lab, ``lab_frame``; see :mod:`reachlab.trajectory.metadata`).
    """
    table = arrow_table(df, kind=TRIAL, subject=subject, synthetic=synthetic, rate_hz=rate_hz, lab_frame=lab_frame)
    with atomic.atomic_path(path, suffix=".parquet.tmp") as tmp:
        pq.write_table(table, tmp, use_dictionary=False, write_statistics=False)
    return Path(path)


def trial_lab_frame(processed_dir, trial_id: str, /) -> LabFrame | None:
    """The lab frame the ingest placed trial ``trial_id`` of ``processed_dir`` with (recorded in its trajectory
    file's metadata: marker trials, ``ingest.ankle_lab_m``), None when the trial was not placed in a lab.

    Raises
    ------
    FileFormatError
        The trajectory file is unreadable or its recorded lab frame is not a rotation and an origin.
    """
    frame = read_metadata(trajectory_path(processed_dir, trial_id)).lab_frame
    return None if frame is None else LabFrame.from_dict(frame)


def mean_initial_posture(processed_dir, /, *, target: str | None = None, subject=None) -> np.ndarray:
    """Mean posture at movement onset ``(36,)`` (rad) over the ok reach trials (of ``target`` and of
    ``subject`` if given).

    The simulation starts from it.  Raises :class:`ParameterError` if no ok trial matches.

    Units
    -----
    rad.
    """
    df = load_trials(processed_dir)
    sel = reaches(df).to_numpy(dtype=bool).copy()
    if target is not None:
        if target not in TARGETS:
            raise ParameterError(f"target: expected one of {TARGETS} or None, got {target!r}")
        sel &= (df["target"] == target).to_numpy(dtype=bool)
    if subject is not None:
        sel &= (df["subject"].astype(str) == str(subject)).to_numpy(dtype=bool)
    if not sel.any():
        where = ("" if target is None else f" at target {target!r}") + \
                ("" if subject is None else f" of subject {subject!r}")
        raise ParameterError(f"{Path(processed_dir) / TRIALS_FILE}: expected at least one ok trial{where}, got none")
    return df.loc[sel, [f"q0_{n}" for n in DOF_NAMES]].to_numpy(dtype=float).mean(axis=0)


def check_processed(processed_dir, /) -> int:
    """Check an ingest output before anything uses it: the tables read, every ok trial's trajectory is there.

    Returns the number of ok trials.  Meant to run before expensive work (``compare`` simulates
    only after this passed).

    Raises
    ------
    FileFormatError
        A table is missing or unreadable, or trajectories of ok trials are missing or unreadable
        (naming the first, and how many).
    """
    root = Path(processed_dir)
    for name in (TRIALS_FILE, SUBJECT_MEANS_FILE):
        if not (root / name).is_file():
            raise FileFormatError(f"expected an ingest output directory with {name}; it is missing "
                                  "(run 'reachlab ingest' first)", path=root / name)
    trials = load_trials(root)
    bad = []
    for trial_id in trials.loc[trials["ok"].astype(bool), "trial_id"]:
        path = trajectory_path(root, str(trial_id))
        try:
            pq.read_metadata(path)
        except (OSError, pa.ArrowException) as exc:
            bad.append((path, "missing" if not path.exists() else f"unreadable ({type(exc).__name__})"))
    if bad:
        path, why = bad[0]
        raise FileFormatError(f"trajectory of ok trial {path.stem} is {why} ({len(bad)} of {int(trials['ok'].sum())} "
                              "trajectories affected); expected every trial listed as ok in "
                              f"{TRIALS_FILE} to have one: re-run 'reachlab ingest --force'", path=path)
    return int(trials["ok"].astype(bool).sum())
