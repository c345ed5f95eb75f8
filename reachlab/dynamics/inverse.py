"""Inverse dynamics of the body: net joint moments, power, COM and hand position.

τ = RNEA(q, q̇, q̈) (gravity along −z) + K·q + B·q̇  — the paper's Eq. 5 with the
viscoelastic term V = Kθ + Bθ̇; the feet are the fixed root, and external point loads (e.g. on the
hands, :class:`reachlab.dynamics.external.PointLoad`) enter RNEA as external forces.

Hand velocity, acceleration and jerk are *not* returned here: they are obtained by
differentiating the sampled hand position — with the Savitzky-Golay derivative filter for
experimental trials and with :func:`reachlab.signals.smoothing.differentiate` (a short
local-polynomial derivative on the fine 1 ms grid) for simulated trajectories.

Units
-----
q rad, q̇ rad/s, q̈ rad/s²; τ N·m; power W; positions m.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachlab.body import pinocchio_backend as backend
from reachlab.body.forward_kinematics import landmarks_and_coms, whole_body_com
from reachlab.dynamics.external import resolved_loads
from reachlab.errors import check_finite_array


@dataclass(frozen=True, eq=False)
class InverseDynamicsResult:
    """Per-sample inverse-dynamics outputs (anatomical DoF order).

    Attributes
    ----------
    tau : (T, 36) net joint moments, N·m (rigid-body + passive).
    tau_passive : (T, 36) viscoelastic part K·q + B·q̇, N·m.
    power : (T, 36) joint power τ ⊙ q̇, W.
    total_abs_power : (T,) Σ|τᵢ q̇ᵢ|, W.
    com : (T, 3) whole-body centre of mass, m.
    hand : (T, 3) end-effector position, m.
    landmarks : (T, L, 3) landmark positions, m (names in ``landmark_names``).
    """

    tau: np.ndarray
    tau_passive: np.ndarray
    power: np.ndarray
    total_abs_power: np.ndarray
    com: np.ndarray
    hand: np.ndarray
    landmarks: np.ndarray
    landmark_names: tuple[str, ...]

    @property
    def tau_active(self) -> np.ndarray:
        """Rigid-body part of the moments (τ − τ_passive), N·m."""
        return self.tau - self.tau_passive

    @classmethod
    def hand_only(cls, hand, /, *, n_dof: int, landmark_names) -> "InverseDynamicsResult":
        """A result that knows only the hand path ``(T, 3)``: joint, torque, power, COM and landmarks NaN.

        For trajectories that are not the output of a body's dynamics — the minimum-jerk hand path —
        so they still fill the one trajectory table (:func:`reachlab.trajectory.schema.trajectory_table`).
        """
        hand = np.asarray(hand, dtype=float)
        n, names = hand.shape[0], tuple(landmark_names)
        nan_dof = np.full((n, n_dof), np.nan)
        return cls(nan_dof, nan_dof, nan_dof, np.full(n, np.nan), np.full((n, 3), np.nan), hand,
                   np.full((n, len(names), 3), np.nan), names)

    def landmark(self, name: str) -> np.ndarray:
        """Trajectory ``(T, 3)`` of one landmark."""
        return self.landmarks[:, self.landmark_names.index(name)]


def _check_inputs(body, q, qd, qdd):
    q = check_finite_array("q", q, shape=(None, body.n_dof))
    qd = check_finite_array("qd", qd, shape=q.shape)
    qdd = check_finite_array("qdd", qdd, shape=q.shape)
    return q, qd, qdd


def backend_loads(body, q, loads) -> list:
    """Loads as the backend takes them: ``[(joint id, force (T, 3), point (T, 3))]``, world frame."""
    return [(backend.segment_joint(body.model, body.frame_ids[body.segments[j].name]), f, p)
            for j, f, p in resolved_loads(body, q, loads)]


def inverse_dynamics(body, q, qd, qdd, /, *, data=None, loads=()) -> InverseDynamicsResult:
    """Net joint moments, joint power, whole-body COM and landmarks for every sample.

    Parameters
    ----------
    body : :class:`reachlab.body.Body`.
    q, qd, qdd : (T, 36) anatomical joint angles, velocities and accelerations.
    data : optional Pinocchio Data to reuse as scratch space when there are ``loads`` (without loads the
        samples go through Pinocchio's batch RNEA, which keeps its own).
    loads : external :class:`~reachlab.dynamics.external.PointLoad` s (world frame), e.g. on the hands.

    Examples
    --------
    Standing still in the neutral posture: no joint power; the COM above the ankles' midpoint.

    >>> import numpy as np, reachlab as rl
    >>> body = rl.build_body(rl.Subject(mass_kg=68.59, height_m=1.6912, sex="mixed"))
    >>> q = np.zeros((3, 36))
    >>> dyn = rl.inverse_dynamics(body, q, q, q)
    >>> dyn.tau.shape, float(np.abs(dyn.power).max()), dyn.com[0].round(2) + 0.0  # + 0.0: no signed zeros
    ((3, 36), 0.0, array([0.  , 0.  , 0.98]))

    Units
    -----
    rad, rad/s, rad/s² in; N·m, W, m out.
    """
    q, qd, qdd = _check_inputs(body, q, qd, qdd)
    Q, V, A = body.to_tree(q), body.to_tree(qd), body.to_tree(qdd)
    ext = backend_loads(body, q, loads)
    if ext:
        data = backend.create_data(body.model) if data is None else data
        tau_tree = backend.rnea_external(body.model, data, Q, V, A, ext)[0]
    else:
        tau_tree = backend.rnea_batch(body.model, Q, V, A)
    tau_passive = q * body.stiffness + qd * body.damping
    tau = body.from_tree(tau_tree) + tau_passive
    power = tau * qd
    lm, seg_com = landmarks_and_coms(body, q)
    com = whole_body_com(body, seg_com)
    names = body.landmark_names
    hand = lm[:, names.index(body.end_effector)]
    return InverseDynamicsResult(tau, tau_passive, power, np.abs(power).sum(axis=1), com, hand, lm, names)
