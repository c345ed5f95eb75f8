"""Joints, degrees of freedom and the paper's Table 1 (ranges, stiffness, damping).

The 36 DoF are ordered joint by joint (:data:`JOINTS`), each joint as flexion/extension,
ab/adduction, internal/external rotation (the ISB order), named ``<joint>_<flex|abd|rot>``.

Units
-----
Angles in rad, stiffness in N·m/rad, damping in N·m·s/rad.  The packaged CSV keeps the
paper's degrees; conversion happens once, in :func:`joint_table`.
"""
from __future__ import annotations

from functools import lru_cache
from importlib import resources

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError
from reachlab.units import DEG_PER_RAD, RAD_PER_DEG
from reachlab.vocabulary import DOF_NAMES

#: Joints of the single leg, traversed ankle → hip inside the kinematic tree (distal to
#: proximal); their tree rotation is the inverse of the anatomical one.
LEG_JOINTS: tuple[str, ...] = ("ankle", "knee", "hip")


def dof_index(name: str) -> int:
    """Index of DoF ``name`` in :data:`DOF_NAMES`."""
    try:
        return DOF_NAMES.index(name)
    except ValueError:
        raise ParameterError(f"DoF name: expected one of {DOF_NAMES}, got {name!r}") from None


@lru_cache(maxsize=1)
def _raw_table() -> pd.DataFrame:
    with resources.files("reachlab.data").joinpath("table1.csv").open("r", encoding="utf-8") as fh:
        df = pd.read_csv(fh)
    if tuple(df["dof"]) != DOF_NAMES:
        raise RuntimeError("reachlab/data/table1.csv rows are not in DOF_NAMES order")
    return df


def joint_table() -> pd.DataFrame:
    """Table 1 in SI: one row per DoF.

    Returns
    -------
    DataFrame with columns ``dof, joint, plane, lower_rad, upper_rad, stiffness_Nm_per_rad,
    damping_Nms_per_rad, lower_deg, upper_deg`` (the degree columns for display only).
    """
    raw = _raw_table()
    return pd.DataFrame({
        "dof": raw["dof"], "joint": raw["joint"], "plane": raw["plane"],
        "lower_rad": raw["lower_deg"] * RAD_PER_DEG, "upper_rad": raw["upper_deg"] * RAD_PER_DEG,
        # K [N·m/deg] × (deg/rad) = N·m/rad
        "stiffness_Nm_per_rad": raw["stiffness_Nm_per_deg"] * DEG_PER_RAD,
        "damping_Nms_per_rad": raw["damping_Nms_per_deg"] * DEG_PER_RAD,
        "lower_deg": raw["lower_deg"], "upper_deg": raw["upper_deg"],
        "source_note": raw["source_note"].fillna(""),
    })


def limits_rad() -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) joint limits, rad, shape (36,) each."""
    t = joint_table()
    return t["lower_rad"].to_numpy(), t["upper_rad"].to_numpy()


def inside_limits(q_rad, /, *, margin_rad: float = 0.0) -> np.ndarray:
    """Posture ``q_rad`` (36,) moved to the nearest one within the Table 1 ranges, ``margin_rad`` inside them.

    A measured start posture can lie a hair outside Table 1 (sensor noise on the locked DoFs, e.g.
    elbow ab/adduction ±0.01°); a simulation cannot start there.  DoFs whose range is narrower than
    twice the margin are only clipped to the range.

    Units
    -----
    rad.
    """
    lower, upper = limits_rad()
    q = np.asarray(q_rad, dtype=float)
    lo, hi = lower + margin_rad, upper - margin_rad
    return np.where(hi > lo, np.clip(q, lo, hi), np.clip(q, lower, upper))


def viscoelastic() -> tuple[np.ndarray, np.ndarray]:
    """(K, B): stiffness N·m/rad and damping N·m·s/rad, shape (36,) each."""
    t = joint_table()
    return t["stiffness_Nm_per_rad"].to_numpy(), t["damping_Nms_per_rad"].to_numpy()
