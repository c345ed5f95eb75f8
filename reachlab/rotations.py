"""Batched rotation matrices and Euler-angle (de)compositions.

All functions take angles in rad as arrays of any shape ``S`` and return ``S + (3, 3)``.
Rotations are active and right-handed about the named axis.
"""
from __future__ import annotations

import numpy as np


def _elementary(angle, axis: int) -> np.ndarray:
    a = np.asarray(angle, dtype=float)
    c, s = np.cos(a), np.sin(a)
    out = np.zeros(a.shape + (3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    out[..., axis, axis] = 1.0
    out[..., i, i] = c
    out[..., j, j] = c
    out[..., i, j] = -s
    out[..., j, i] = s
    return out


def rot_x(a):
    """Rotation about x by ``a`` rad."""
    return _elementary(a, 0)


def rot_y(a):
    """Rotation about y by ``a`` rad."""
    return _elementary(a, 1)


def rot_z(a):
    """Rotation about z by ``a`` rad."""
    return _elementary(a, 2)


def joint_rotation(flex, abd, rot):
    """Anatomical joint rotation ``Ry(flex) · Rx(abd) · Rz(rot)`` (child in parent)."""
    return rot_y(flex) @ rot_x(abd) @ rot_z(rot)


def decompose_joint_rotation(R) -> np.ndarray:
    """Inverse of :func:`joint_rotation`: ``(..., 3)`` angles (flex, abd, rot) in rad.

    abd is returned in [-π/2, π/2]; flex and rot in (-π, π].
    """
    R = np.asarray(R, dtype=float)
    abd = np.arcsin(np.clip(-R[..., 1, 2], -1.0, 1.0))
    flex = np.arctan2(R[..., 0, 2], R[..., 2, 2])
    rot = np.arctan2(R[..., 1, 0], R[..., 1, 1])
    return np.stack([flex, abd, rot], axis=-1)


def euler_zyx(azimuth, elevation, roll):
    """Flock-of-Birds orientation: ``Rz(azimuth) · Ry(elevation) · Rx(roll)`` (sensor in transmitter)."""
    return rot_z(azimuth) @ rot_y(elevation) @ rot_x(roll)


def decompose_euler_zyx(R) -> np.ndarray:
    """Inverse of :func:`euler_zyx`: ``(..., 3)`` (azimuth, elevation, roll) in rad."""
    R = np.asarray(R, dtype=float)
    el = np.arcsin(np.clip(-R[..., 2, 0], -1.0, 1.0))
    az = np.arctan2(R[..., 1, 0], R[..., 0, 0])
    roll = np.arctan2(R[..., 2, 1], R[..., 2, 2])
    return np.stack([az, el, roll], axis=-1)


def quaternion_to_matrix(q_wxyz) -> np.ndarray:
    """Rotation matrices ``S + (3, 3)`` of quaternions ``S + (4,)`` given scalar first (w, x, y, z).

    The quaternions are normalised first; ``(cos(a/2), sin(a/2), 0, 0)`` gives :func:`rot_x` of ``a``.
    """
    q = np.asarray(q_wxyz, dtype=float)
    w, x, y, z = np.moveaxis(q / np.linalg.norm(q, axis=-1, keepdims=True), -1, 0)
    return np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                     np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                     np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)
