"""Orientation cells of a lab's export → rotation matrices (Euler angles, quaternions, matrices).

Used by the described-trial reader (:mod:`reachlab.io.described`).  Every representation
describes the sensor in the transmitter frame (active rotation, sensor → transmitter
coordinates).

* Euler angles, any of the 12 sequences (Tait-Bryan ``XYZ XZY YXZ YZX ZXY ZYX``, proper
  ``XYX XZX YXY YZY ZXZ ZYZ``), intrinsic or extrinsic.  The three angle columns are given in
  the order of the sequence.  Intrinsic ``"ZYX"`` (about the moving axes: z, then the new y,
  then the new x) is ``Rz(a)·Ry(b)·Rx(c)`` — the Flock-of-Birds azimuth, elevation, roll;
  extrinsic ``"ZYX"`` (about the fixed axes in that order) is ``Rx(c)·Ry(b)·Rz(a)``.
* Unit quaternions, scalar first (``wxyz``) or last (``xyzw``); normalised on reading.
* Rotation matrices, nine cells row-major.

Units
-----
rad in; dimensionless rotation matrices out.
"""
from __future__ import annotations

import numpy as np

from reachlab.errors import InputShapeError, ParameterError
from reachlab.rotations import quaternion_to_matrix, rot_x, rot_y, rot_z

TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
PROPER_EULER = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
#: the 12 Euler sequences
EULER_SEQUENCES = TAIT_BRYAN + PROPER_EULER
#: the kinds of orientation cells and how many numbers each holds
ORIENTATION_KINDS = {"euler": 3, "quaternion": 4, "matrix": 9}
QUATERNION_ORDERS = ("wxyz", "xyzw")
#: a matrix whose rows deviate from orthonormal by more than this (max |R·Rᵀ − I|) is not a rotation
MATRIX_TOLERANCE = 1e-3
_AXIS = {"X": rot_x, "Y": rot_y, "Z": rot_z}


def check_sequence(sequence: str) -> str:
    """``sequence`` upper-cased if it is one of :data:`EULER_SEQUENCES`, else :class:`ParameterError`."""
    seq = str(sequence).upper()
    if seq not in EULER_SEQUENCES:
        raise ParameterError(f"euler_sequence: expected one of {', '.join(EULER_SEQUENCES)}, got {sequence!r}")
    return seq


def euler_matrices(angles, sequence: str, *, intrinsic: bool = True) -> np.ndarray:
    """Rotation matrices ``(T, 3, 3)`` of Euler angles ``(T, 3)`` given in the order of ``sequence``.

    Units
    -----
    rad.
    """
    a = np.asarray(angles, dtype=float)
    if a.ndim != 2 or a.shape[1] != 3:
        raise InputShapeError(f"angles: expected shape (T, 3), got {a.shape}")
    seq = check_sequence(sequence)
    r = [_AXIS[ax](a[:, k]) for k, ax in enumerate(seq)]
    return r[0] @ r[1] @ r[2] if intrinsic else r[2] @ r[1] @ r[0]


def quaternion_matrices(quat, order: str = "wxyz") -> np.ndarray:
    """Rotation matrices ``(T, 3, 3)`` of quaternions ``(T, 4)`` (normalised first).

    Raises
    ------
    ParameterError
        Unknown ``order``.
    InputShapeError
        Wrong shape, or a quaternion of zero length.
    """
    if order not in QUATERNION_ORDERS:
        raise ParameterError(f"quaternion_order: expected one of {QUATERNION_ORDERS}, got {order!r}")
    q = np.asarray(quat, dtype=float)
    if q.ndim != 2 or q.shape[1] != 4:
        raise InputShapeError(f"quaternions: expected shape (T, 4), got {q.shape}")
    if order == "xyzw":
        q = q[:, [3, 0, 1, 2]]
    n = np.linalg.norm(q, axis=1)
    if (n == 0).any():
        raise InputShapeError(f"quaternions: expected non-zero length, got 0 at sample {int(np.argmin(n))}")
    return quaternion_to_matrix(q)


def matrix_deviation(cells) -> np.ndarray:
    """Per sample, how far nine row-major cells ``(T, 9)`` are from a rotation: ``max |R·Rᵀ − I|``,
    and ``inf`` where ``det R <= 0``."""
    m = np.asarray(cells, dtype=float).reshape(-1, 3, 3)
    dev = np.abs(m @ np.swapaxes(m, -1, -2) - np.eye(3)).max(axis=(1, 2))
    return np.where(np.linalg.det(m) > 0, dev, np.inf)


def matrices_from_cells(cells) -> np.ndarray:
    """Nine row-major cells ``(T, 9)`` → the nearest rotations ``(T, 3, 3)`` (SVD projection).

    Check :func:`matrix_deviation` first; this only removes rounding of the written cells.
    """
    m = np.asarray(cells, dtype=float).reshape(-1, 3, 3)
    u, _, vt = np.linalg.svd(m)
    return u @ vt
