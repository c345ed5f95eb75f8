"""Forward kinematics of the body, vectorised over time.

Reads the same segment specs the Pinocchio model was built from and composes the joint
rotations with batched matrix products (one product per segment for all samples at once).  It
is checked against ``pinocchio.framesForwardKinematics`` and ``pinocchio.centerOfMass`` in the
tests; it exists because reading placements back from Pinocchio's Data costs more per sample
than the whole RNEA.

Units
-----
rad in, m out.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np


def _rotation_columns(body, q) -> np.ndarray:
    """Tree rotation of every joint, ``(3, 3, 12, T)`` — matrix entries first, time last.

    Anatomical joints: ``Ry(f)·Rx(a)·Rz(r)`` written out in closed form; leg joints (tree
    rotation inverted) get the transpose.  Time last keeps every entry a contiguous vector, so the
    products below are a few element-wise passes over all samples.
    """
    q = np.asarray(q, dtype=float)
    nj = len(body.segments)
    ang = q.reshape(-1, nj, 3).transpose(2, 1, 0)  # (axis, joint, T)
    c, s = np.cos(ang), np.sin(ang)
    cf, ca, cr = c
    sf, sa, sr = s
    sfsa, cfsa = sf * sa, cf * sa
    m = np.empty((3, 3, nj, q.shape[0]))
    m[0, 0] = cf * cr + sfsa * sr
    m[0, 1] = sfsa * cr - cf * sr
    m[0, 2] = sf * ca
    m[1, 0] = ca * sr
    m[1, 1] = ca * cr
    m[1, 2] = -sa
    m[2, 0] = cfsa * sr - sf * cr
    m[2, 1] = sf * sr + cfsa * cr
    m[2, 2] = cf * ca
    inv = _inverted(body)
    m[:, :, inv] = m.transpose(1, 0, 2, 3)[:, :, inv]
    return m


@lru_cache(maxsize=64)
def _inverted(body) -> np.ndarray:
    return np.array([spec.inverted for spec in body.segments])


def joint_rotations(body, q) -> np.ndarray:
    """Tree rotation of every joint, ``(12, T, 3, 3)``, in one vectorised pass over all joints.

    Anatomical joints: ``Ry(f)·Rx(a)·Rz(r)`` written out in closed form; leg joints (tree
    rotation inverted) get the transpose.
    """
    return _rotation_columns(body, q).transpose(2, 3, 0, 1)


@dataclass(frozen=True, eq=False)
class Poses:
    """World rotation ``R[j]`` ``(T, 3, 3)`` and origin ``p[j]`` ``(T, 3)`` of each segment j."""

    R: list
    p: list


def segment_poses(body, q) -> Poses:
    """World pose of every segment frame for anatomical angles ``q`` ``(T, 36)``."""
    local, child_cols, _, _ = _point_layout(body, ())
    R, origins, _ = _compose(body, _rotation_columns(body, q), local, child_cols)
    n = np.shape(q)[0]
    p = [np.broadcast_to(o.T, (n, 3)) if spec.parent is None else o.T for o, spec in zip(origins, body.segments)]
    return Poses([r.transpose(2, 0, 1) for r in R], p)


@lru_cache(maxsize=64)
def _point_layout(body, names):
    """Per segment, the local points it carries — its children's joint centres, the landmarks
    of ``names`` on it, its COM — and where each lands in the concatenated point array."""
    seg_index = {s.name: j for j, s in enumerate(body.segments)}
    local, child_cols, col = [], {}, 0
    lm_cols, com_cols = [0] * len(names), []
    for j, spec in enumerate(body.segments):
        pts = []
        for c, child in enumerate(body.segments):
            if child.parent == spec.name:
                child_cols[c] = (j, len(pts))
                pts.append(child.offset_m)
        for k, n in enumerate(names):
            if seg_index[body.landmarks[n][0]] == j:
                lm_cols[k] = col + len(pts)
                pts.append(body.landmarks[n][1])
        com_cols.append(col + len(pts))
        pts.append(spec.com_m)
        local.append(np.ascontiguousarray(np.stack(pts, axis=1).T))  # (m_j, 3)
        col += len(pts)
    return local, child_cols, np.array(lm_cols, dtype=int), np.array(com_cols, dtype=int)


def _compose(body, Rj, local, child_cols):
    """Walk the tree once: segment rotations ``(3, 3, T)``, origins ``(3, T)`` and every segment's
    mapped points ``(3, m_j, T)``, from joint rotations ``Rj`` ``(3, 3, 12, T)``.

    One product per segment maps all the points it carries (its children's joint centres, its
    landmarks and its COM); the children's origins come out of that product.
    """
    R, origins, world = [], [], []
    for j, spec in enumerate(body.segments):
        if spec.parent is None:
            R.append(Rj[:, :, j])
            origins.append(np.asarray(spec.offset_m, dtype=float)[:, None])
        else:
            pj, col = child_cols[j]
            R.append(np.einsum("ilt,lkt->ikt", R[pj], Rj[:, :, j]))
            origins.append(world[pj][:, col])
        w = np.matmul(local[j], R[j])  # (3, m_j, T): point k of row i is Σ_l local[k, l] R[i, l]
        w += origins[j][:, None]
        world.append(w)
    return R, origins, world


def landmarks_and_coms(body, q, names=None, *, poses=None) -> tuple[np.ndarray, np.ndarray]:
    """Landmark positions ``(T, L, 3)`` and segment COMs ``(T, 12, 3)`` in one pass (see :func:`_compose`)."""
    names = body.landmark_names if names is None else tuple(names)
    local, child_cols, lm_cols, com_cols = _point_layout(body, names)
    if poses is None:
        world = _compose(body, _rotation_columns(body, q), local, child_cols)[2]
        pts = np.concatenate(world, axis=1)  # (3, M, T)
        return np.ascontiguousarray(pts[:, lm_cols].transpose(2, 1, 0)), np.ascontiguousarray(pts[:, com_cols].transpose(2, 1, 0))
    world = [R @ pts.T + np.asarray(p)[..., None] for R, p, pts in zip(poses.R, poses.p, local)]
    pts = np.swapaxes(np.concatenate(world, axis=2), 1, 2)  # (T, M, 3)
    return pts[:, lm_cols], pts[:, com_cols]


def landmark_positions(body, q, names=None, *, poses=None) -> np.ndarray:
    """World positions ``(T, L, 3)`` of landmarks ``names`` (default: all, in body order)."""
    return landmarks_and_coms(body, q, names, poses=poses)[0]


def segment_coms(body, q, *, poses=None) -> np.ndarray:
    """World COM of every segment ``(T, 12, 3)``."""
    return landmarks_and_coms(body, q, (), poses=poses)[1]


def whole_body_com(body, segment_com) -> np.ndarray:
    """Whole-body centre of mass ``(T, 3)``: the mass-weighted mean of segment COMs ``(T, 12, 3)``."""
    masses = np.array([s.mass_kg for s in body.segments])
    return np.tensordot(segment_com, masses, axes=([1], [0])) / masses.sum()
