"""Sensor orientations in the world frame and the sensor → segment assignment.

A Flock-of-Birds sensor reports (azimuth, elevation, roll), the intrinsic ZYX Euler angles of
the sensor in the transmitter frame: ``R_ts = Rz(az)·Ry(el)·Rx(roll)``
(:func:`reachlab.rotations.euler_zyx`).  In the world (x anterior, y left, z up) the sensor is
``R_ws = transmitter_to_world · R_ts``.  The segment carrying the sensor is ``R_seg = R_ws · M``
with the sensor's fixed mounting rotation ``M`` (:mod:`reachlab.kinematics.calibration`).

Units
-----
rad in; rotation matrices out.
"""
from __future__ import annotations

import numpy as np

from reachlab.rotations import euler_zyx

#: sensor name → kinematic segment it is strapped to (legs keep their side: the one-leg model
#: combines ``r_``/``l_`` angles later).
SENSOR_SEGMENT: dict[str, str] = {
    "t1": "thorax", "l1": "abdomen", "sacrum": "pelvis", "head": "head",
    "r_shank": "r_shank", "l_shank": "l_shank", "r_thigh": "r_thigh", "l_thigh": "l_thigh",
    "r_upper_arm": "r_upper_arm", "l_upper_arm": "l_upper_arm",
    "r_forearm": "r_forearm", "l_forearm": "l_forearm", "r_hand": "r_hand", "l_hand": "l_hand",
}


def sensor_world_rotations(trial) -> dict[str, np.ndarray]:
    """World orientation ``R_ws`` ``(T, 3, 3)`` of every sensor of a :class:`~reachlab.io.SensorTrial`.

    Units
    -----
    Angles rad (as read); dimensionless rotation matrices out.
    """
    t2w = np.asarray(trial.transmitter_to_world, dtype=float)
    out = {}
    for s, ang in trial.orientation_rad.items():
        out[s] = t2w @ euler_zyx(ang[:, 0], ang[:, 1], ang[:, 2])
    return out


def segment_rotations(world: dict[str, np.ndarray], mounting: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Segment orientations ``R_seg = R_ws · M`` keyed by segment name (:data:`SENSOR_SEGMENT`).

    Sensors without a mounting rotation are skipped.
    """
    return {SENSOR_SEGMENT[s]: R @ mounting[s] for s, R in world.items() if s in mounting}
