"""Magnetic-sensor readings generated from a known motion of the body model.

Each sensor is strapped to its segment with a fixed random mounting rotation ``M`` (segment =
sensor · M, so sensor = segment · Mᵀ) at a point mid-segment plus a random offset.  Its
reading is the ZYX Euler angles of its orientation in the transmitter frame and its position
in the transmitter frame, plus Gaussian noise (0.5° per angle, 1.8 mm per coordinate — the
Flock of Birds resolution quoted by the paper).  The one-leg model's leg drives both legs'
sensors; each side may deviate slightly (``sides``), the left leg shifted to +y and the right
to −y.

Units
-----
rad, m internally; :func:`sensor_fields` returns SI fields of a :class:`~reachlab.io.SensorTrial`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachlab.body.forward_kinematics import segment_poses
from reachlab.io.sensor_format import TRANSMITTER_CONVENTIONS
from reachlab.kinematics.sensors import SENSOR_SEGMENT
from reachlab.rotations import decompose_euler_zyx
from reachlab.units import deg_to_rad, mm_to_m

ORIENTATION_NOISE_RAD = float(deg_to_rad(0.5))
POSITION_NOISE_M = float(mm_to_m(1.8))
TRANSMITTER = "x_anterior_y_right_z_down"
#: transmitter origin in the world, m (beside and behind the subject, at hip height)
TRANSMITTER_ORIGIN_M = np.array([-0.6, 0.5, 0.9])
LEG_HALF_WIDTH_M = 0.09
#: where on its segment (fraction of the length along the segment's long axis) a sensor sits and
#: which way it faces (posterior trunk sensors, lateral limb sensors).
_SENSOR_SITE = {
    "t1": (0.92, (-0.06, 0.0)), "l1": (0.5, (-0.10, 0.0)), "sacrum": (0.5, (-0.11, 0.0)),
    "head": (0.5, (0.0, 0.0)),
}


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """A uniformly distributed rotation matrix (normalised Gaussian quaternion)."""
    w, x, y, z = (q := rng.normal(size=4)) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


@dataclass(frozen=True, eq=False)
class Mounting:
    """Per sensor: mounting rotation ``M`` (3, 3) and local position on the segment (3,), m."""

    rotation: dict
    site_m: dict


def _segment_of(sensor: str) -> str:
    seg = SENSOR_SEGMENT[sensor]
    return seg[2:] if seg.endswith(("_shank", "_thigh")) else seg


def draw_mounting(body, sensors, rng: np.random.Generator) -> Mounting:
    """Random mounting rotations and sites (mid-segment, 2 cm jitter, skin side) for ``sensors``."""
    specs = {s.name: s for s in body.segments}
    rot, site = {}, {}
    for sensor in sensors:
        spec = specs[_segment_of(sensor)]
        frac, (dx, dy) = _SENSOR_SITE.get(sensor, (0.5, (0.0, -0.05 if sensor.startswith("r_") else 0.05)))
        down = -1.0 if spec.name.endswith(("upper_arm", "forearm", "hand")) else 1.0
        local = np.array([dx, dy, down * frac * spec.length_m]) + rng.normal(0.0, 0.02, 3)
        rot[sensor] = random_rotation(rng)
        site[sensor] = local
    return Mounting(rot, site)


def sensor_fields(body, time_s, q, sides: dict, mounting: Mounting, rng: np.random.Generator, /, *,
                  noise: bool = True) -> dict:
    """``orientation_rad``/``position_m``/``transmitter_to_world`` of a trial (SI, transmitter frame).

    Parameters
    ----------
    q : (T, 36) true one-leg motion (trunk, arms, head from here).
    sides : ``{"r": (T, 36), "l": (T, 36)}`` postures whose shank and thigh drive each leg's sensors.
    noise : add the orientation and position noise.
    """
    t2w = TRANSMITTER_CONVENTIONS[TRANSMITTER]
    index = {s.name: j for j, s in enumerate(body.segments)}
    poses = {"": segment_poses(body, q), **{s: segment_poses(body, sides[s]) for s in ("r", "l")}}
    n = np.asarray(q).shape[0]
    orientation, position = {}, {}
    for sensor in mounting.rotation:
        seg = _segment_of(sensor)
        side = sensor[0] if seg in ("shank", "thigh") else ""
        R_seg, p_seg = poses[side].R[index[seg]], poses[side].p[index[seg]]
        R_ts = t2w.T @ (R_seg @ mounting.rotation[sensor].T)
        p_w = p_seg + R_seg @ mounting.site_m[sensor]
        if side:
            p_w = p_w + np.array([0.0, LEG_HALF_WIDTH_M if side == "l" else -LEG_HALF_WIDTH_M, 0.0])
        ang = decompose_euler_zyx(R_ts)
        pos = (p_w - TRANSMITTER_ORIGIN_M) @ t2w  # t2wᵀ · (p − o) for each row
        if noise:
            ang = ang + rng.normal(0.0, ORIENTATION_NOISE_RAD, (n, 3))
            pos = pos + rng.normal(0.0, POSITION_NOISE_M, (n, 3))
        ang[:, [0, 2]] = (ang[:, [0, 2]] + np.pi) % (2 * np.pi) - np.pi
        orientation[sensor], position[sensor] = ang, pos
    return {"time_s": np.asarray(time_s, dtype=float), "orientation_rad": orientation, "position_m": position,
            "transmitter_to_world": t2w.copy(), "euler_sequence": "ZYX"}

