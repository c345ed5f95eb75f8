"""What the viewer draws, per clip: the body's points and the curves, from one trajectory table.

A *clip* is one motion on its own clock: a trial, the mean of a target's trials, or one simulation.
Its points are the 12 segments' end landmarks of :data:`reachlab.body.geometry.SEGMENT_ENDPOINTS` and
the whole-body COM, world frame, per frame; they are the body model's own forward kinematics
(:func:`reachlab.body.forward_kinematics.landmarks_and_coms`): the ``lm_*`` / ``com_*`` columns the
trajectory table carries (written by ingest and the simulator from that function) or, where a table
has only joint angles, that function applied here to the clip's body.  The browser only draws.

Units
-----
Points in m; curves at the edge of the viewer, converted here in one place: angles in deg, COM
excursions in mm, moments N·m, power W, hand speed m/s; time s.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from reachlab.body.forward_kinematics import landmarks_and_coms
from reachlab.body.geometry import SEGMENT_ENDPOINTS
from reachlab.errors import ParameterError
from reachlab.units import m_to_mm, rad_to_deg

#: the points drawn, in this order (the segment end landmarks, then the whole-body COM)
POINTS = tuple(dict.fromkeys(n for pair in SEGMENT_ENDPOINTS.values() for n in pair)) + ("com",)
#: segment → indices into :data:`POINTS` of its two ends
SEGMENT_INDEX = {seg: (POINTS.index(a), POINTS.index(b)) for seg, (a, b) in SEGMENT_ENDPOINTS.items()}
#: curves: key → (table column, conversion, group, label); groups share one plot
CURVES = {
    "hip_flex": ("q_hip_flex", rad_to_deg, "angle_deg", "hip flexion"),
    "knee_flex": ("q_knee_flex", rad_to_deg, "angle_deg", "knee flexion"),
    "ankle_flex": ("q_ankle_flex", rad_to_deg, "angle_deg", "ankle flexion"),
    "lumbar_flex": ("q_lumbar_flex", rad_to_deg, "angle_deg", "lumbar flexion"),
    "r_shoulder_flex": ("q_r_shoulder_flex", rad_to_deg, "angle_deg", "R shoulder flexion"),
    "r_elbow_flex": ("q_r_elbow_flex", rad_to_deg, "angle_deg", "R elbow flexion"),
    "tau_ankle_flex": ("tau_ankle_flex", None, "moment_Nm", "ankle flexion moment"),
    "tau_hip_flex": ("tau_hip_flex", None, "moment_Nm", "hip flexion moment"),
    "tau_lumbar_flex": ("tau_lumbar_flex", None, "moment_Nm", "lumbar flexion moment"),
    "tau_r_shoulder_flex": ("tau_r_shoulder_flex", None, "moment_Nm", "R shoulder flexion moment"),
    "power": ("total_abs_power_W", None, "power_W", "total |power|"),
    "hand_speed": ("hand_speed_m_s", None, "speed_m_s", "hand speed"),
    "com_ap": ("com_x_m", m_to_mm, "com_mm", "COM anterior"),
    "com_ml": ("com_y_m", m_to_mm, "com_mm", "COM lateral (left +)"),
}
GROUP_LABELS = {"angle_deg": "joint angles (deg)", "moment_Nm": "joint moments (N·m)", "power_W": "power (W)",
                "speed_m_s": "hand speed (m/s)", "com_mm": "COM (mm)"}


@dataclass(frozen=True, eq=False)
class Clip:
    """One motion: ``points`` ``(T, P, 3)`` m (:data:`POINTS`), ``curves`` key → ``(T,)`` (:data:`CURVES` units),
    ``t0_s`` its start on the viewer's clock, ``dt_s`` its sample interval and ``info`` (kind, subject,
    target, trial, cost, label, colour, events, warnings, …) shown and used by the pickers; ``markers``, for a
    marker trial, ``{labels, measured, model}`` with ``(T, M, 3)`` m arrays (:mod:`reachlab.viewer.markers`)."""

    points: np.ndarray
    curves: dict
    dt_s: float
    info: dict = field(default_factory=dict)
    t0_s: float = 0.0
    markers: dict = field(default_factory=dict)

    @property
    def n_frames(self) -> int:
        return int(self.points.shape[0])


def _column(table: pd.DataFrame, name: str, where: str) -> np.ndarray:
    if name not in table:
        raise ParameterError(f"{where}: expected a column {name!r} (a reachlab trajectory table), it has none")
    return table[name].to_numpy(dtype=float)


def _landmarks(table: pd.DataFrame) -> np.ndarray | None:
    """The ``lm_*``/``com_*`` columns as points ``(T, P, 3)``, or None when absent or not all finite."""
    cols = [f"lm_{n}_{a}_m" for n in POINTS[:-1] for a in "xyz"] + [f"com_{a}_m" for a in "xyz"]
    if not all(c in table for c in cols):
        return None
    pts = table[cols].to_numpy(dtype=float).reshape(len(table), len(POINTS), 3)
    return pts if np.isfinite(pts).all() else None  # a table may leave them empty (min jerk's closed form)


def table_points(table: pd.DataFrame, /, *, body=None, where: str = "trajectory") -> np.ndarray:
    """The drawn points ``(T, P, 3)`` m of a trajectory table: its ``lm_*``/``com_*`` columns, or the body's
    forward kinematics of its ``q_*`` columns when the landmarks are absent or not all finite (``body`` needed then)."""
    pts = _landmarks(table)
    if pts is not None:
        return pts
    if body is None:
        raise ParameterError(f"{where}: expected finite landmark columns (lm_<name>_x_m …) or a body to compute "
                             "them from the joint angles, got neither")
    q = np.stack([_column(table, f"q_{d}", where) for d in body.dof_names], axis=1)
    lm, seg_com = landmarks_and_coms(body, q, POINTS[:-1])
    masses = np.array([s.mass_kg for s in body.segments])
    com = np.tensordot(seg_com, masses, axes=([1], [0])) / masses.sum()
    return np.concatenate([lm, com[:, None, :]], axis=1)


#: the columns a clip reads from a trajectory table when its landmarks are there (reading fewer is faster)
VIEW_COLUMNS = tuple(dict.fromkeys(("time_s",) + tuple(f"lm_{n}_{a}_m" for n in POINTS[:-1] for a in "xyz")
                                   + tuple(f"{k}_{a}_m" for k in ("com", "hand") for a in "xyz")
                                   + tuple(c for c, *_ in CURVES.values())))


def table_curves(table: pd.DataFrame, /) -> dict:
    """The :data:`CURVES` of a trajectory table, converted to their display units (absent or not finite: skipped)."""
    out = {}
    for key, (col, convert, _, _) in CURVES.items():
        if col in table and np.isfinite(table[col].to_numpy(dtype=float)).all():
            v = table[col].to_numpy(dtype=float)
            out[key] = convert(v) if convert is not None else v
    return out


def table_clip(table: pd.DataFrame, info: dict, /, *, body=None, t0_s: float = 0.0, where: str = "trajectory") -> Clip:
    """A :class:`Clip` of one trajectory table (uniform ``time_s`` of ≥ 2 samples); a table with a hand path but no
    finite joint angles gives a hand-only clip (``info['hand_only']``)."""
    t = _column(table, "time_s", where)
    if t.size < 2:
        raise ParameterError(f"{where}: expected at least 2 samples, got {t.size}")
    dt = float(np.median(np.diff(t)))
    if not dt > 0:
        raise ParameterError(f"{where}: time_s must increase, got a median step of {dt!r} s")
    hand = [f"hand_{a}_m" for a in "xyz"]
    q = [c for c in table if c.startswith("q_")]
    angles = bool(q) and np.isfinite(table[q].to_numpy(dtype=float)).all()
    if _landmarks(table) is None and not angles and all(c in table for c in hand) \
            and np.isfinite(table[hand].to_numpy(dtype=float)).all():
        # a hand path without a body (min jerk's closed form): every point at the hand, drawn as the hand only
        pts = np.repeat(table[hand].to_numpy(dtype=float)[:, None, :], len(POINTS), axis=1)
        return Clip(pts, table_curves(table), dt, dict(info, hand_only=True), t0_s)
    return Clip(table_points(table, body=body, where=where), table_curves(table), dt, dict(info), t0_s)


def resample(clip: Clip, n: int, duration_s: float, /, *, start: int = 0, stop: int | None = None) -> Clip:
    """Frames ``start … stop`` (inclusive) of ``clip`` resampled linearly to ``n`` frames spanning ``duration_s``."""
    stop = clip.n_frames - 1 if stop is None else int(stop)
    src = np.linspace(start, stop, n)
    lo = np.clip(np.floor(src).astype(int), 0, clip.n_frames - 1)
    hi = np.minimum(lo + 1, clip.n_frames - 1)
    w = (src - lo)
    pts = clip.points[lo] * (1 - w)[:, None, None] + clip.points[hi] * w[:, None, None]
    curves = {k: v[lo] * (1 - w) + v[hi] * w for k, v in clip.curves.items()}
    return Clip(pts, curves, duration_s / (n - 1), dict(clip.info), 0.0)


def mean_clip(clips, info: dict, /, *, n: int = 101) -> Clip:
    """The mean reach of ``clips`` (each cut onset → contact, ``info['onset_idx']``/``['contact_idx']``), on a
    normalised time of ``n`` frames spanning the mean movement time."""
    cut = [c for c in clips if c.info.get("onset_idx", -1) >= 0 and c.info.get("contact_idx", -1) > c.info["onset_idx"]]
    if not cut:
        raise ParameterError(f"mean of {info.get('subject')!r} {info.get('target')!r}: no trial with onset and contact")
    duration = float(np.mean([(c.info["contact_idx"] - c.info["onset_idx"]) * c.dt_s for c in cut]))
    parts = [resample(c, n, duration, start=c.info["onset_idx"], stop=c.info["contact_idx"]) for c in cut]
    keys = set.intersection(*(set(p.curves) for p in parts))
    curves = {k: np.mean([p.curves[k] for p in parts], axis=0) for k in CURVES if k in keys}  # no mean GRF
    targets = [c.info["target_m"] for c in cut if c.info.get("target_m") is not None]
    out = dict(info, n_trials=len(cut), onset_idx=0, contact_idx=n - 1,
               target_m=(np.mean(targets, axis=0).tolist() if targets else None))
    return Clip(np.mean([p.points for p in parts], axis=0), curves, duration / (n - 1), out, 0.0)
