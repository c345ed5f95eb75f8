"""The trajectory table: one row per sample — the same columns for trials and simulations.

Columns (SI; see ``docs/CONTRACTS.md``)
---------------------------------------
``time_s``; per DoF ``q_<dof>`` (rad), ``qd_<dof>`` (rad/s), ``qdd_<dof>`` (rad/s²),
``tau_<dof>`` (N·m), ``power_<dof>`` (W); ``total_abs_power_W``; ``com_x_m, com_y_m, com_z_m``;
``hand_x_m`` …, ``hand_vx_m_s`` …, ``hand_ax_m_s2`` …, ``hand_jx_m_s3`` …; ``hand_speed_m_s``;
``hand_dist_m`` (distance to the target); landmarks ``lm_<name>_x_m`` … (for stick figures).
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from reachlab.vocabulary import DOF_NAMES

XYZ = ("x", "y", "z")


def trajectory_table(time_s, q, qd, qdd, dyn, target, /, *, hand_velocity, hand_acceleration,
                     hand_jerk) -> pd.DataFrame:
    """Assemble the per-sample table from an :class:`~reachlab.dynamics.inverse.InverseDynamicsResult`.

    Units
    -----
    SI throughout (s, rad, N·m, W, m, m/s, m/s², m/s³).
    """
    cols: dict[str, np.ndarray] = {"time_s": np.asarray(time_s, dtype=float)}
    for prefix, arr in (("q", q), ("qd", qd), ("qdd", qdd), ("tau", dyn.tau), ("power", dyn.power)):
        for i, name in enumerate(DOF_NAMES):
            cols[f"{prefix}_{name}"] = arr[:, i]
    cols["total_abs_power_W"] = dyn.total_abs_power
    for k, a in enumerate(XYZ):
        cols[f"com_{a}_m"] = dyn.com[:, k]
    for k, a in enumerate(XYZ):
        cols[f"hand_{a}_m"] = dyn.hand[:, k]
        cols[f"hand_v{a}_m_s"] = hand_velocity[:, k]
        cols[f"hand_a{a}_m_s2"] = hand_acceleration[:, k]
        cols[f"hand_j{a}_m_s3"] = hand_jerk[:, k]
    cols["hand_speed_m_s"] = np.linalg.norm(hand_velocity, axis=1)
    cols["hand_dist_m"] = np.linalg.norm(dyn.hand - np.asarray(target, dtype=float), axis=1)
    for j, name in enumerate(dyn.landmark_names):
        for k, a in enumerate(XYZ):
            cols[f"lm_{name}_{a}_m"] = dyn.landmarks[:, j, k]
    # one float block (not ~250 single columns to consolidate): the same table, ~10× faster to build
    return pd.DataFrame(np.column_stack(list(cols.values())).astype(float, copy=False), columns=list(cols))


def columns(df: pd.DataFrame, prefix: str) -> np.ndarray:
    """The ``(T, 36)`` array of a per-DoF quantity (``"q"``, ``"tau"``, ``"power"`` …)."""
    return df[[f"{prefix}_{n}" for n in DOF_NAMES]].to_numpy()


def vector(df: pd.DataFrame, name: str, unit: str = "m") -> np.ndarray:
    """The ``(T, 3)`` array of a vector quantity, e.g. ``vector(df, "com")``, ``vector(df, "hand_v", "m_s")``."""
    return df[xyz_columns(name, unit)].to_numpy()


def landmark(df: pd.DataFrame, name: str) -> np.ndarray:
    """The ``(T, 3)`` trajectory of landmark ``name``."""
    return df[xyz_columns(f"lm_{name}")].to_numpy()


def finite_columns(df: pd.DataFrame, cols) -> np.ndarray | None:
    """Columns ``cols`` of ``df`` as a float ``(T, k)`` array, or None if one is missing or not all finite.

    Each column is converted on its own (no DataFrame sub-selection), which is much cheaper
    than ``df[cols]`` on wide trajectory tables.
    """
    columns = df.columns
    if not all(c in columns for c in cols):
        return None
    arrays = []
    for c in cols:
        a = df[c].to_numpy(dtype=float)
        if not np.isfinite(a).all():
            return None
        arrays.append(a)
    return np.column_stack(arrays) if arrays else np.empty((len(df), 0))


def has_columns(df: pd.DataFrame, cols) -> bool:
    """Whether every column of ``cols`` is present and entirely finite."""
    columns = df.columns
    return all(c in columns for c in cols) and all(np.isfinite(df[c].to_numpy(dtype=float)).all() for c in cols)


def xyz_columns(name: str, unit: str = "m") -> list[str]:
    """``hand`` → ``hand_x_m``…; ``hand_v`` with ``m_s`` → ``hand_vx_m_s``…; landmarks ``lm_<n>``."""
    sep = "" if name.endswith(("_v", "_a", "_j")) else "_"
    return [f"{name}{sep}{a}_{unit}" for a in XYZ]


def landmark_names(df: pd.DataFrame) -> list[str]:
    """Landmark names present as ``lm_<name>_{x,y,z}_m`` columns of a table."""
    names = [c[3:-4] for c in df.columns if c.startswith("lm_") and c.endswith("_x_m")]
    return [n for n in names if all(f"lm_{n}_{a}_m" in df.columns for a in XYZ)]
