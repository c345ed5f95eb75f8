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
    return pd.DataFrame(cols)


def columns(df: pd.DataFrame, prefix: str) -> np.ndarray:
    """The ``(T, 36)`` array of a per-DoF quantity (``"q"``, ``"tau"``, ``"power"`` …)."""
    return df[[f"{prefix}_{n}" for n in DOF_NAMES]].to_numpy()


def vector(df: pd.DataFrame, name: str, unit: str = "m") -> np.ndarray:
    """The ``(T, 3)`` array of a vector quantity, e.g. ``vector(df, "com")``, ``vector(df, "hand_v", "m_s")``."""
    return df[[f"{name}_{a}_{unit}" if not name.endswith(("_v", "_a", "_j")) else f"{name}{a}_{unit}"
               for a in XYZ]].to_numpy()


def landmark(df: pd.DataFrame, name: str) -> np.ndarray:
    """The ``(T, 3)`` trajectory of landmark ``name``."""
    return df[[f"lm_{name}_{a}_m" for a in XYZ]].to_numpy()
