"""The one module that talks to Pinocchio (its camelCase API stays in here).

Everything here works in *Pinocchio coordinates* (the tree's own joint order and signs); the
mapping to anatomical angles lives in :class:`reachlab.body.model.Body`.  Arrays are
``(time, dof)``; loops over time are tight loops over Pinocchio calls with the per-call
lookups hoisted.

Units
-----
rad, rad/s, rad/s², N·m, m, kg.
"""
from __future__ import annotations

import threading
from collections import OrderedDict

import numpy as np
import pinocchio as pin

_REVOLUTE = {"X": pin.JointModelRX, "Y": pin.JointModelRY, "Z": pin.JointModelRZ}
#: sub-joint axis order inside one 3-DoF joint: anatomical Ry·Rx·Rz, or its inverse for leg joints
AXES_ANATOMICAL = ("Y", "X", "Z")
AXES_INVERTED = ("Z", "X", "Y")


def build_model(segments, landmarks, *, gravity_m_s2: float = 9.81):
    """Build a ``pinocchio.Model`` from segment specs.

    Each 3-DoF joint is a chain of three revolute joints (massless in between) so that the
    generalised coordinates are exactly the Euler angles.  Returns ``(model, segment_joint,
    frame_ids)``: the Pinocchio joint id carrying each segment, and the frame id of each
    segment and landmark.
    """
    model = pin.Model()
    model.name = "reachlab-12seg-36dof"
    model.gravity = pin.Motion(np.array([0.0, 0.0, -gravity_m_s2, 0.0, 0.0, 0.0]))
    seg_joint, frame_ids = {}, {}
    for spec in segments:
        jid = 0 if spec.parent is None else seg_joint[spec.parent]
        axes = AXES_INVERTED if spec.inverted else AXES_ANATOMICAL
        for k, ax in enumerate(axes):
            placement = pin.SE3(np.eye(3), spec.offset_m) if k == 0 else pin.SE3.Identity()
            jid = model.addJoint(jid, _REVOLUTE[ax](), placement, f"{spec.joint}_{ax.lower()}")
        inertia = pin.Inertia(spec.mass_kg, spec.com_m, np.diag(spec.inertia_kgm2))
        model.appendBodyToJoint(jid, inertia, pin.SE3.Identity())
        frame_ids[spec.name] = model.addFrame(pin.Frame(spec.name, jid, pin.SE3.Identity(), pin.FrameType.BODY))
        seg_joint[spec.name] = jid
    for name, (seg, pos) in landmarks.items():
        frame = pin.Frame(name, seg_joint[seg], pin.SE3(np.eye(3), pos), pin.FrameType.OP_FRAME)
        frame_ids[name] = model.addFrame(frame)
    return model, seg_joint, frame_ids


def create_data(model):
    """Scratch space for ``model`` (Pinocchio's Data)."""
    return model.createData()


def joint_axis_order(model) -> list[str]:
    """Axis letter of each generalised coordinate, in Pinocchio order."""
    return [model.joints[j].shortname()[-1] for j in range(1, model.njoints)]


def rnea_com(model, data, q, v, a):
    """RNEA torques and whole-body COM for every sample.

    The COM reuses the placements that RNEA's forward pass has just computed.
    Returns ``tau (T, nv)`` and ``com (T, 3)``.
    """
    n = q.shape[0]
    tau = np.empty((n, model.nv))
    com = np.empty((n, 3))
    rnea, center, level = pin.rnea, pin.centerOfMass, pin.KinematicLevel.POSITION
    for t in range(n):
        tau[t] = rnea(model, data, q[t], v[t], a[t])
        com[t] = center(model, data, level, False)
    return tau, com


def rnea(model, data, q, v, a):
    """RNEA torques only, ``(T, nv)`` (the bare reference loop)."""
    n = q.shape[0]
    tau = np.empty((n, model.nv))
    f = pin.rnea
    for t in range(n):
        tau[t] = f(model, data, q[t], v[t], a[t])
    return tau


_POOLS = threading.local()  # per thread: OrderedDict id(model) -> (model, ModelPool), a small LRU
_POOL_CACHE_SIZE = 8


def _pool(model):
    """A one-Data ``pinocchio.ModelPool`` for ``model``, cached per thread; rebuilt if ``model`` has changed."""
    cache = getattr(_POOLS, "cache", None)
    if cache is None:
        cache = _POOLS.cache = OrderedDict()
    entry = cache.get(id(model))
    if entry is not None and entry[0] is model and entry[1].getModel(0) == model:
        cache.move_to_end(id(model))
        return entry[1]
    pool = pin.ModelPool(model, 1)
    cache[id(model)] = (model, pool)
    if len(cache) > _POOL_CACHE_SIZE:
        cache.popitem(last=False)
    return pool


def rnea_batch(model, q, v, a):
    """RNEA torques ``(T, nv)``, the same numbers as :func:`rnea`, with the loop over samples in C++.

    ``pinocchio.rneaInParallel`` on one thread: Pinocchio's own batch loop over the columns of
    ``q.T`` (no per-sample Python call, no per-sample array).  Falls back to :func:`rnea` where the
    Pinocchio build has no batch RNEA.
    """
    if not hasattr(pin, "rneaInParallel"):
        return rnea(model, model.createData(), q, v, a)
    q, v, a = (np.ascontiguousarray(x, dtype=float) for x in (q, v, a))
    tau = np.empty((q.shape[0], model.nv))
    pin.rneaInParallel(1, _pool(model), q.T, v.T, a.T, tau.T)
    return tau


def _external(model, data, q_t, loads, t, fext):
    """Fill ``fext`` (joint-local spatial forces) with the loads ``[(joint id, force (T, 3), point (T, 3))]`` at
    sample ``t``; ``data.oMi`` must hold the placements of ``q_t``."""
    for jid, force, point in loads:
        M = data.oMi[jid]
        R, o = M.rotation, M.translation
        fext[jid] = pin.Force(R.T @ force[t], R.T @ np.cross(point[t] - o, force[t]))


def rnea_external(model, data, q, v, a, loads):
    """RNEA torques ``(T, nv)`` and the root joint's transmitted wrench ``(T, 6)`` (local frame) with external
    point forces ``loads = [(joint id, force (T, 3), point (T, 3))]`` in the world frame."""
    n = q.shape[0]
    tau, wrench = np.empty((n, model.nv)), np.empty((n, 6))
    fext = pin.StdVec_Force()
    for _ in range(model.njoints):
        fext.append(pin.Force.Zero())
    for t in range(n):
        pin.forwardKinematics(model, data, q[t])
        _external(model, data, q[t], loads, t, fext)
        tau[t] = pin.rnea(model, data, q[t], v[t], a[t], fext)
        wrench[t] = data.f[1].vector
    return tau, wrench


def segment_joint(model, frame_id: int) -> int:
    """The joint carrying frame ``frame_id`` (a segment's body frame)."""
    return int(model.frames[frame_id].parentJoint)


def frame_acceleration(model, data, q, v, a, frame_id: int) -> np.ndarray:
    """Classical linear acceleration ``(T, 3)`` of a frame's origin, world frame (m/s²)."""
    n = q.shape[0]
    out = np.empty((n, 3))
    ref = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for t in range(n):
        pin.forwardKinematics(model, data, q[t], v[t], a[t])
        pin.updateFramePlacement(model, data, frame_id)
        out[t] = pin.getFrameClassicalAcceleration(model, data, frame_id, ref).linear
    return out


def gravity_torque(model, data, q):
    """Static gravity generalised forces g(q), ``(T, nv)``."""
    out = np.empty((q.shape[0], model.nv))
    for t in range(q.shape[0]):
        out[t] = pin.computeGeneralizedGravity(model, data, q[t])
    return out


def rnea_derivatives(model, data, q, v, a):
    """∂τ/∂q, ∂τ/∂v, ∂τ/∂a (each ``(T, nv, nv)``) and τ ``(T, nv)``.

    Views into :func:`rnea_derivatives_stacked`'s one array.
    """
    tau, D = rnea_derivatives_stacked(model, data, q, v, a)
    return tau, D[:, 0], D[:, 1], D[:, 2]


def rnea_derivatives_stacked(model, data, q, v, a):
    """τ ``(T, nv)`` and ``D (T, 3, nv, nv)`` = [∂τ/∂q, ∂τ/∂v, ∂τ/∂a = M] at every sample, in one array.

    ``data.M`` from ``computeRNEADerivatives`` may hold only its upper triangle (Pinocchio 3; 4.1
    fills both); the lower triangle is copied from the upper one here, for all nodes at once.
    """
    n, nv = q.shape[0], model.nv
    D = np.empty((n, 3, nv, nv))
    tau = np.empty((n, nv))
    derivatives = pin.computeRNEADerivatives
    for t in range(n):
        derivatives(model, data, q[t], v[t], a[t])
        Dt = D[t]
        Dt[0] = data.dtau_dq
        Dt[1] = data.dtau_dv
        Dt[2] = data.M
        tau[t] = data.tau
    lower = _tril(nv)
    D[:, 2, lower[0], lower[1]] = D[:, 2, lower[1], lower[0]]  # all nodes at once
    return tau, D


_TRIL: dict = {}


def _tril(n: int):
    """Strict lower-triangle indices of an n×n matrix (memoised)."""
    if n not in _TRIL:
        _TRIL[n] = np.tril_indices(n, -1)
    return _TRIL[n]


def com_and_jacobian(model, data, q):
    """Whole-body COM ``(T, 3)`` and its Jacobian ``(T, 3, nv)``."""
    n = q.shape[0]
    com = np.empty((n, 3))
    jac = np.empty((n, 3, model.nv))
    for t in range(n):
        jac[t] = pin.jacobianCenterOfMass(model, data, q[t], False)
        com[t] = data.com[0]
    return com, jac


def frame_position_and_jacobian(model, data, q, frame_id):
    """World position ``(T, 3)`` and translational Jacobian ``(T, 3, nv)`` of one frame."""
    n = q.shape[0]
    pos = np.empty((n, 3))
    jac = np.empty((n, 3, model.nv))
    ref = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for t in range(n):
        pin.computeJointJacobians(model, data, q[t])
        pin.updateFramePlacement(model, data, frame_id)
        pos[t] = data.oMf[frame_id].translation
        jac[t] = pin.getFrameJacobian(model, data, frame_id, ref)[:3]
    return pos, jac


def frame_positions(model, data, q, frame_ids):
    """World positions ``(T, len(frame_ids), 3)`` of frames (reference implementation)."""
    out = np.empty((q.shape[0], len(frame_ids), 3))
    for t in range(q.shape[0]):
        pin.framesForwardKinematics(model, data, q[t])
        for k, f in enumerate(frame_ids):
            out[t, k] = data.oMf[f].translation
    return out


def energies(model, data, q, v):
    """Kinetic and potential energy (J) per sample, ``(T,)`` each."""
    ke = np.empty(q.shape[0])
    pe = np.empty(q.shape[0])
    for t in range(q.shape[0]):
        ke[t] = pin.computeKineticEnergy(model, data, q[t], v[t])
        pe[t] = pin.computePotentialEnergy(model, data, q[t])
    return ke, pe


def total_mass(model) -> float:
    """Sum of all body masses, kg."""
    return float(pin.computeTotalMass(model))


def root_wrench(model, data, q, v, a, *, n_axes: int = 3, loads=None):
    """Wrench the universe exerts on the tree through the root joint, and the root coordinates' axes.

    After RNEA, ``data.f[1]`` is the spatial force transmitted by joint 1 (local frame, about its
    origin; gravity included as Pinocchio's fictitious base acceleration; external point forces ``loads`` as
    :func:`rnea_external`).  Returns, in the world frame, force ``(T, 3)``, moment about joint 1's origin ``(T, 3)`` and the unit axes of the first
    ``n_axes`` coordinates ``(T, n_axes, 3)`` (revolute joints about x, y or z, all placed at that
    origin).  Only RNEA runs per sample; the joints' orientations are composed for all samples at once.
    """
    n = q.shape[0]
    if loads:
        wrench = rnea_external(model, data, q, v, a, loads)[1]
    else:
        wrench = np.empty((n, 6))
        for t in range(n):
            pin.rnea(model, data, q[t], v[t], a[t])
            wrench[t] = data.f[1].vector
    rot, axes, first = np.broadcast_to(np.eye(3), (n, 3, 3)), np.empty((n, n_axes, 3)), None
    for j in range(1, n_axes + 1):
        joint = model.joints[j]
        col = ("X", "Y", "Z").index(joint.shortname()[-1])
        rot = rot @ model.jointPlacements[j].rotation @ _axis_rotations(col, q[:, joint.idx_q])
        first = rot if first is None else first
        axes[:, j - 1] = rot[:, :, col]
    return np.einsum("tij,tj->ti", first, wrench[:, :3]), np.einsum("tij,tj->ti", first, wrench[:, 3:]), axes


def _axis_rotations(axis: int, angle_rad) -> np.ndarray:
    """Rotation matrices ``(T, 3, 3)`` about coordinate axis ``axis`` (0 x, 1 y, 2 z) by ``angle_rad``."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    i, j = ((1, 2), (2, 0), (0, 1))[axis]
    rot = np.zeros((np.size(angle_rad), 3, 3))
    rot[:, axis, axis] = 1.0
    rot[:, i, i], rot[:, j, j], rot[:, i, j], rot[:, j, i] = c, c, -s, s
    return rot


def centroidal_momentum(model, data, q, v, a=None):
    """Whole-body COM ``(T, 3)``, centroidal momentum ``(T, 6)`` and, given ``a``, its rate ``(T, 6)``.

    Momentum rows are ``(linear, angular about the COM)`` in the world frame (kg·m/s, kg·m²/s; rate
    N, N·m); the rate is None without ``a``.
    """
    n = q.shape[0]
    com, h = np.empty((n, 3)), np.empty((n, 6))
    dh = None if a is None else np.empty((n, 6))
    for t in range(n):
        if a is None:
            hg = pin.computeCentroidalMomentum(model, data, q[t], v[t])
        else:
            dh[t] = pin.computeCentroidalMomentumTimeVariation(model, data, q[t], v[t], a[t]).vector
            hg = data.hg
        com[t], h[t] = data.com[0], hg.vector
    return com, h, dh
