"""Reaching targets and movement durations (paper, "Experimental Protocols").

The paper defines each target precisely: reachable "by flexing their trunk 15, 30, or 60
degrees, with their shoulder flexed to 90-degrees and elbow extended without any motion from the
other joints".  ``plane="protocol"`` (the default) puts the target where the right fingertip is
in that posture (y ≈ −0.22 m, in front of the right shoulder); ``plane="midsagittal"`` projects
that point to y = 0 (the paper also says the targets were "located in the mid-sagittal plane",
which the protocol posture does not reach without other joints moving).  Durations are the
paper's 0.56, 0.575 and 0.68 s.

Units
-----
m, s.
"""
from __future__ import annotations

import numpy as np

from reachlab.body.forward_kinematics import landmark_positions
from reachlab.errors import ParameterError
from reachlab.units import deg_to_rad
from reachlab.vocabulary import TARGET_PLANES, TARGETS

TRUNK_FLEXION_DEG = {"high": 15.0, "middle": 30.0, "low": 60.0}
SHOULDER_FLEXION_DEG = 90.0
DURATION_S = {"high": 0.56, "middle": 0.575, "low": 0.68}


def check_target(target: str) -> str:
    """Validate a target name."""
    if target not in TARGETS:
        raise ParameterError(f"target: expected one of {TARGETS}, got {target!r}")
    return target


def target_posture(body, target: str) -> np.ndarray:
    """The protocol posture ``(36,)`` (rad) whose hand position defines ``target``.

    Hip flexion is negative and shoulder flexion negative in reachlab's convention, so the
    trunk flexed 15° at the hip is ``hip_flex = -15°``.
    """
    check_target(target)
    q = np.zeros(body.n_dof)
    q[body.dof_names.index("hip_flex")] = -deg_to_rad(TRUNK_FLEXION_DEG[target])
    side = body.end_effector[:2]
    q[body.dof_names.index(f"{side}shoulder_flex")] = -deg_to_rad(SHOULDER_FLEXION_DEG)
    return q


def target_position(body, target: str, /, *, plane: str = "protocol") -> np.ndarray:
    """World position ``(3,)`` (m) of ``target`` for ``body``.

    ``plane``: ``"protocol"`` (the hand in the protocol posture, the default) or
    ``"midsagittal"`` (that point projected to y = 0).

    Examples
    --------
    >>> import reachlab as rl
    >>> body = rl.build_body(rl.Subject(mass_kg=68.59, height_m=1.6912, sex="mixed"))
    >>> rl.target_position(body, "high").round(3)   # forward, right, up of the ankles' midpoint
    array([ 0.813, -0.219,  1.193])
    >>> rl.target_position(body, "high", plane="midsagittal")[1]
    0.0
    """
    if plane not in TARGET_PLANES:
        raise ParameterError(f"plane: expected one of {', '.join(TARGET_PLANES)}, got {plane!r}")
    pos = landmark_positions(body, target_posture(body, target)[None], [body.end_effector])[0, 0]
    if plane == "midsagittal":
        pos = pos.copy()
        pos[1] = 0.0
    return pos


def movement_duration_s(target: str) -> float:
    """The paper's movement duration for ``target``, s.

    Examples
    --------
    >>> movement_duration_s("high"), movement_duration_s("low")
    (0.56, 0.68)"""
    return DURATION_S[check_target(target)]
