"""Anatomical joint angles from segment orientations.

Each joint's rotation is ``R_parentᵀ · R_child`` (child relative to parent), decomposed with
:func:`reachlab.rotations.decompose_joint_rotation` into (flex, abd, rot) with
``R = Ry(flex)·Rx(abd)·Rz(rot)`` — the body model's anatomical convention.  The foot is the
ground (foot flat), so the ankle rotation (foot relative to shank) is ``R_shankᵀ``.

The model has one leg: ankle, knee and hip angles are the mean of the left and right sides (or
one side, ``leg="right"|"left"``).  Joints without a sensor (cervical without ``head``, wrists
without hands) are held at 0 and listed in :attr:`JointAngles.zero_joints`.  Angles are
unwrapped along time (``numpy.unwrap``), so a rotation passing ±180° stays continuous.

Units
-----
rad.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachlab.body.joints import LEG_JOINTS
from reachlab.errors import ParameterError
from reachlab.kinematics.calibration import Calibration
from reachlab.kinematics.sensors import segment_rotations, sensor_world_rotations
from reachlab.rotations import decompose_joint_rotation
from reachlab.vocabulary import DOF_NAMES, JOINTS

#: joint → (parent segment, child segment); ``{side}`` is r/l for the leg; ``foot`` = world.
JOINT_SEGMENTS: dict[str, tuple[str, str]] = {
    "ankle": ("{side}_shank", "foot"), "knee": ("{side}_thigh", "{side}_shank"),
    "hip": ("pelvis", "{side}_thigh"), "lumbar": ("pelvis", "abdomen"),
    "thoracic": ("abdomen", "thorax"), "cervical": ("thorax", "head"),
    "r_shoulder": ("thorax", "r_upper_arm"), "r_elbow": ("r_upper_arm", "r_forearm"),
    "r_wrist": ("r_forearm", "r_hand"), "l_shoulder": ("thorax", "l_upper_arm"),
    "l_elbow": ("l_upper_arm", "l_forearm"), "l_wrist": ("l_forearm", "l_hand"),
}
LEGS = ("mean", "right", "left")


@dataclass(frozen=True, eq=False)
class JointAngles:
    """Joint angles of one trial.

    Attributes
    ----------
    time_s : (T,) s.
    q : (T, 36) anatomical angles in :data:`reachlab.body.joints.DOF_NAMES` order, rad.
    zero_joints : joints held at 0 for want of a sensor.
    leg : how the one leg was formed (``mean``, ``right``, ``left``).
    sides : ``{"r": (T, 9), "l": (T, 9)}`` ankle, knee, hip angles of each side, rad.
    """

    time_s: np.ndarray
    q: np.ndarray
    zero_joints: tuple[str, ...]
    leg: str
    sides: dict


def _angles(R_parent, R_child) -> np.ndarray:
    """Unwrapped (flex, abd, rot) ``(T, 3)`` of ``R_parentᵀ R_child`` (``None`` = identity)."""
    if R_parent is None:
        R = R_child
    elif R_child is None:
        R = np.swapaxes(R_parent, -1, -2)
    else:
        R = np.swapaxes(R_parent, -1, -2) @ R_child
    return np.unwrap(decompose_joint_rotation(R), axis=0)


def joint_angles_from_segments(segments: dict[str, np.ndarray], /, *, leg: str = "mean",
                               time_s=None) -> JointAngles:
    """Joint angles from segment world orientations ``{segment: (T, 3, 3)}``.

    Segment names: ``pelvis, abdomen, thorax, head`` (optional), ``r_/l_upper_arm``,
    ``r_/l_forearm``, ``r_/l_hand`` (optional), ``r_/l_thigh``, ``r_/l_shank``.

    Units
    -----
    rad.
    """
    if leg not in LEGS:
        raise ParameterError(f"leg: expected one of {LEGS}, got {leg!r}")
    n = next(iter(segments.values())).shape[0]
    seg = dict(segments, foot=None)
    q = np.zeros((n, len(DOF_NAMES)))
    zero, sides = [], {"r": np.zeros((n, 9)), "l": np.zeros((n, 9))}
    for j, joint in enumerate(JOINTS):
        parent, child = JOINT_SEGMENTS[joint]
        if joint in LEG_JOINTS:
            k = LEG_JOINTS.index(joint)
            for side in ("r", "l"):
                p, c = parent.format(side=side), child.format(side=side)
                _require(seg, (p, c), joint)
                sides[side][:, 3 * k:3 * k + 3] = _angles(seg[p], seg[c])
            continue
        if parent not in seg or child not in seg:
            _require(seg, () if joint in ("cervical", "r_wrist", "l_wrist") else (parent, child), joint)
            zero.append(joint)
            continue
        q[:, 3 * j:3 * j + 3] = _angles(seg[parent], seg[child])
    legq = {"mean": 0.5 * (sides["r"] + sides["l"]), "right": sides["r"], "left": sides["l"]}[leg]
    q[:, :9] = legq
    t = np.arange(n, dtype=float) if time_s is None else np.asarray(time_s, dtype=float)
    return JointAngles(t, q, tuple(zero), leg, sides)


def _require(seg: dict, names, joint: str) -> None:
    missing = [s for s in names if s not in seg]
    if missing:
        given = sorted(k for k in seg if k != "foot")
        raise ParameterError(f"segments: joint {joint!r} needs segment(s) {missing}, got {given}")


def joint_angles(trial, calibration: Calibration, /, *, leg: str = "mean") -> JointAngles:
    """Joint angles of a :class:`~reachlab.io.SensorTrial` given the mounting ``calibration``.

    Raises
    ------
    ParameterError
        A sensor of the trial has no mounting rotation in ``calibration`` (e.g. a static file
        recorded without it), naming the trial file and the sensor.

    Units
    -----
    rad.
    """
    missing = [s for s in trial.sensors if s not in calibration.mounting]
    if missing:
        raise ParameterError(f"{trial.path}: sensor(s) {missing} have no mounting rotation in the "
                             f"calibration from {calibration.source}")
    segs = segment_rotations(sensor_world_rotations(trial), calibration.mounting)
    return joint_angles_from_segments(segs, leg=leg, time_s=trial.time_s)
