"""Build sensor trials from a known motion of the body model (independent of reachlab.synth)."""
from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from reachlab.body.forward_kinematics import segment_poses
from reachlab.io import OPTIONAL_SENSORS, REQUIRED_SENSORS, SensorTrial
from reachlab.rotations import decompose_euler_zyx

RATE = 120.0
T2W = np.diag([1.0, -1.0, -1.0])
SEGMENT = {"t1": "thorax", "l1": "abdomen", "sacrum": "pelvis", "head": "head"}


def segment_of(sensor):
    if sensor in SEGMENT:
        return SEGMENT[sensor]
    return sensor[2:] if sensor.endswith(("shank", "thigh")) else sensor


def activation(t, t0=1.0, dur=1.2):
    tau = np.clip((t - t0) / dur, 0, 1)
    return tau**3 * (10 - 15 * tau + 6 * tau**2)


def known_motion(body, n=480, seed=0, amplitude_deg=25.0):
    """q (T, 36): zero for the first second, then a smooth excursion to a random posture."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / RATE
    final = np.deg2rad(rng.uniform(-amplitude_deg, amplitude_deg, body.n_dof))
    return t, np.outer(activation(t), final)


def make_trial(body, t, q, *, sides=None, sensors=REQUIRED_SENSORS, mounting=None, noise_deg=0.0, seed=1):
    """A SensorTrial whose sensors ride on the segments of ``q`` with random mountings."""
    rng = np.random.default_rng(seed)
    sides = sides or {"r": q, "l": q}
    poses = {k: segment_poses(body, v) for k, v in (("", q), ("r", sides["r"]), ("l", sides["l"]))}
    index = {s.name: j for j, s in enumerate(body.segments)}
    mounting = dict(mounting or {})
    ori, pos = {}, {}
    for s in sensors:
        M = mounting.setdefault(s, Rotation.random(random_state=rng).as_matrix())
        seg = segment_of(s)
        side = s[0] if seg in ("shank", "thigh") else ""
        R_ts = T2W.T @ poses[side].R[index[seg]] @ M.T
        ang = decompose_euler_zyx(R_ts)
        if noise_deg:
            ang = ang + rng.normal(0, np.deg2rad(noise_deg), ang.shape)
        ang[:, [0, 2]] = (ang[:, [0, 2]] + np.pi) % (2 * np.pi) - np.pi
        ori[s] = ang
        pos[s] = poses[side].p[index[seg]] @ T2W
    trial = SensorTrial(None, "S01", "middle", 1, RATE, t, ori, pos, transmitter_to_world=T2W)
    return trial, mounting


ALL_SENSORS = REQUIRED_SENSORS + OPTIONAL_SENSORS
