"""Ground truth of a synthetic trial: the true joint motion and the true events (Parquet).

One file per trial, ``truth/<trial stem>.parquet``, one row per sample:

* ``time_s``; ``q_<dof>``, ``qd_<dof>``, ``qdd_<dof>`` for the 36 DoF (rad, rad/s, rad/s²; analytic
  derivatives of the min-jerk motion);
* ``hand_speed_m_s``: the true fingertip speed (directional derivative of the forward kinematics);
* ``event``: ``"onset"`` and ``"contact"`` on the true event samples (the ingest rule applied to the
  true hand speed), ``""`` elsewhere.

The Parquet schema metadata key ``reachlab_truth`` holds JSON: subject, target, trial,
``synthetic: true``, the design times (s) and the true event indices.

Units
-----
SI.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from reachlab.body.forward_kinematics import landmark_positions
from reachlab.errors import FileFormatError
from reachlab.io import atomic
from reachlab.signals.events import detect_events
from reachlab.vocabulary import DOF_NAMES

META_KEY = b"reachlab_truth"


def true_hand_speed(body, q, qd, /, *, h: float = 1e-6) -> np.ndarray:
    """Exact (to ~1e-9 m/s) hand speed: central difference of the FK along q̇, ``(T,)`` m/s."""
    names = [body.end_effector]
    plus = landmark_positions(body, q + h * qd, names)[:, 0]
    minus = landmark_positions(body, q - h * qd, names)[:, 0]
    return np.linalg.norm((plus - minus) / (2 * h), axis=1)


@dataclass(frozen=True, eq=False)
class Truth:
    """A trial's ground truth (see module docstring); ``meta`` is the JSON metadata."""

    time_s: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    hand_speed: np.ndarray
    onset: int
    contact: int
    meta: dict


def truth_table(time_s, q, qd, qdd, hand_speed, onset: int, contact: int) -> pd.DataFrame:
    """The per-sample truth table (columns as in the module docstring)."""
    cols = {"time_s": np.asarray(time_s, dtype=float)}
    for prefix, arr in (("q", q), ("qd", qd), ("qdd", qdd)):
        cols.update({f"{prefix}_{n}": arr[:, i] for i, n in enumerate(DOF_NAMES)})
    cols["hand_speed_m_s"] = np.asarray(hand_speed, dtype=float)
    event = np.full(len(cols["time_s"]), "", dtype=object)
    event[onset], event[contact] = "onset", "contact"
    cols["event"] = event
    return pd.DataFrame(cols)


def write_truth(df: pd.DataFrame, meta: dict, path, /) -> Path:
    """Write a truth table with its JSON metadata atomically (Parquet)."""
    table = pa.table({name: df[name].to_numpy() for name in df.columns})  # ~15x faster than from_pandas
    table = table.replace_schema_metadata({META_KEY: json.dumps(meta, sort_keys=True).encode()})
    with atomic.atomic_path(path, suffix=".parquet.tmp") as tmp:
        pq.write_table(table, tmp)
    return Path(path)


def read_truth(path, /) -> Truth:
    """Read a truth file written by :func:`write_truth`.

    Units
    -----
    SI.
    """
    path = Path(path)
    try:
        table = pq.read_table(path)
    except Exception as exc:  # pyarrow raises several types
        raise FileFormatError(f"cannot read as a synthetic ground-truth Parquet file ({exc})", path=path) from exc
    meta = json.loads((table.schema.metadata or {}).get(META_KEY, b"{}"))
    missing = [c for c in ("time_s", "hand_speed_m_s", "event", *(f"{p}_{n}" for p in ("q", "qd", "qdd")
                                                                  for n in DOF_NAMES)) if c not in table.column_names]
    if missing:
        raise FileFormatError(f"expected the ground-truth columns, missing {missing[:3]} ({len(missing)} in all)",
                              path=path)
    col = lambda name: table.column(name).to_numpy(zero_copy_only=False)  # noqa: E731
    get = lambda p: np.column_stack([col(f"{p}_{n}") for n in DOF_NAMES]).astype(float)  # noqa: E731
    ev = col("event")
    return Truth(col("time_s").astype(float), get("q"), get("qd"), get("qdd"), col("hand_speed_m_s").astype(float),
                 int(np.flatnonzero(ev == "onset")[0]), int(np.flatnonzero(ev == "contact")[0]), meta)


def true_events(speed, /, *, threshold: float = 0.05, peak_fraction: float = 0.5):
    """The ingest event rule (:func:`reachlab.signals.events.detect_events`) on the true hand speed."""
    return detect_events(speed, threshold=threshold, peak_fraction=peak_fraction, source="ground truth")
