"""Kinematics and dynamics of a candidate trajectory on a grid, with Jacobians w.r.t. the parameters.

An :class:`Evaluation` computes lazily only what the active cost terms ask for.  Every quantity
``v`` has a Jacobian ``d(v)`` of shape ``(N, dim, n_params)`` chained analytically:

- joint angles and their derivatives are linear in the parameters (the controller's basis);
- torques through Pinocchio's RNEA derivatives (∂τ/∂q, ∂τ/∂q̇, ∂τ/∂q̈) plus the passive K, B;
- COM and hand through their kinematic Jacobians;
- time derivatives on the grid (torque change, hand jerk) through the grid's derivative matrix.

All torques include gravity and the passive terms — the same model as
:func:`reachlab.inverse_dynamics` (tested equal).

Units
-----
SI (rad, s, N·m, m).
"""
from __future__ import annotations

from functools import cached_property

import numpy as np

from reachlab.body import forward_kinematics as forward
from reachlab.body import pinocchio_backend as backend
from reachlab.errors import ParameterError

Q_VARS = {"q": 0, "qd": 1, "qdd": 2, "qddd": 3}
VARIABLES = (*Q_VARS, "tau", "tau_dot", "com", "hand", "hand_jerk")
#: values an evaluation without Jacobians may be given instead of computing them
KNOWN = frozenset({"q", "qd", "qdd", "tau", "com", "hand"})


_GATHERS: dict = {}


def _gather(body, nb: int):
    """Indices taking a node's tree-coordinate products ``(nb, 36, 36)`` (flattened) to anatomical
    ``(36, nb, 36)`` — ``out[I, b, J] = s_a s_c prod[b, a, c]`` with ``perm[a] = I``, ``perm[c] = J`` —,
    those signs ``(36, 1, 36)`` and ``arange(36)`` (the diagonal); memoised per body layout and nb."""
    key = (body.pin_perm.tobytes(), body.pin_sign.tobytes(), nb)
    if key not in _GATHERS:
        nd = body.pin_perm.size
        inv = np.argsort(body.pin_perm)
        s = body.pin_sign[inv]
        idx = np.arange(nb)[None, :, None] * nd * nd + inv[:, None, None] * nd + inv[None, None, :]
        _GATHERS[key] = (idx, (s[:, None] * s[None, :])[:, None, :], np.arange(nd))
    return _GATHERS[key]


class Evaluation:
    """Quantities at the grid times for parameters ``x`` (see module docstring)."""

    def __init__(self, problem, x, grid, *, jacobian: bool = True, known=None):
        self.problem, self.x, self.grid = problem, np.asarray(x, dtype=float), grid
        self.body, self.ctrl = problem.body, problem.controller
        self.t = grid.t
        self.with_jacobian = jacobian
        if known:  # values already computed at x on this grid (e.g. by inverse_dynamics): not recomputed
            if jacobian or not set(known) <= KNOWN:
                raise ParameterError(f"known: only {sorted(KNOWN)} and only without Jacobians, got {sorted(known)}")
            self.__dict__.update(known)

    # --- joint kinematics (linear in x) -------------------------------------------------
    @cached_property
    def _phi(self):
        return [self.problem.basis(self.grid, d) for d in range(4)]

    def _traj(self, d):
        return self.ctrl.from_basis(self.x, self._phi[d], d)

    q = cached_property(lambda self: self._traj(0))
    qd = cached_property(lambda self: self._traj(1))
    qdd = cached_property(lambda self: self._traj(2))
    qddd = cached_property(lambda self: self._traj(3))

    def _dq_like(self, deriv):
        """∂(dᵈq/dtᵈ)/∂x as (N, 36, n): δ_ij φ_b(t) for parameter (b, j)."""
        phi = self._phi[deriv]  # (N, nb)
        n, nb, nd = phi.shape[0], phi.shape[1], self.ctrl.n_dof
        out = np.zeros((n, nd, nb, nd))
        idx = np.arange(nd)
        out[:, idx, :, idx] = phi[None, :, :].repeat(nd, axis=0)
        return out.reshape(n, nd, nb * nd)

    # --- dynamics -----------------------------------------------------------------------
    @cached_property
    def _rnea(self):
        """Rigid-body τ (anatomical) and the tree-coordinate derivatives ``(N, 3, 36, 36)``."""
        b = self.body
        tau_t, D = backend.rnea_derivatives_stacked(
            b.model, self.problem.data, b.to_tree(self.q), b.to_tree(self.qd), b.to_tree(self.qdd))
        return b.from_tree(tau_t), D

    @cached_property
    def tau(self):
        b = self.body
        if self.with_jacobian:
            rigid = self._rnea[0]
        else:  # plain RNEA, the loop over nodes in C++ (the same numbers): value-only and reporting evaluations
            rigid = b.from_tree(backend.rnea_batch(b.model, b.to_tree(self.q), b.to_tree(self.qd), b.to_tree(self.qdd)))
        return rigid + self.q * b.stiffness + self.qd * b.damping

    @cached_property
    def d_tau(self):
        """∂τ/∂x ``(N, 36, n)``: Σₖ Pᵀ Dₖ P φₖ (k = q, q̇, q̈; P the signed tree permutation) plus K, B.

        The basis products run in tree coordinates on whole (36 × 36) planes, summed in a fixed order
        (k = q, q̇, then q̈); one gather then takes them to anatomical order and the parameters' layout,
        and the signs (±1, exact) follow — the same numbers, bit for bit, as permuting each matrix first.
        """
        b = self.body
        D = self._rnea[1]
        n, nd = D.shape[0], D.shape[-1]
        phi = self._phi
        idx, sign, tree_diag = _gather(b, phi[0].shape[1])
        out = term = None
        for k, passive in ((0, b.stiffness), (1, b.damping), (2, None)):
            m = D[:, k]
            if passive is not None:  # + K (or B) on the diagonal: anatomical J is tree a = inv[J]
                m = m.copy()
                m[:, tree_diag, tree_diag] += passive[b.pin_perm]
            prod = np.multiply(m[:, None], phi[k][:, :, None, None], out=term)   # (N, nb, 36, 36)
            if out is None:
                out, term = prod, np.empty_like(prod)
            else:
                out += prod
        res = np.take(out.reshape(n, -1), idx, axis=1)   # (N, 36, nb, 36) anatomical
        res *= sign
        return res.reshape(n, nd, -1)

    tau_dot = cached_property(lambda self: self.grid.D @ self.tau)
    d_tau_dot = cached_property(lambda self: np.tensordot(self.grid.D, self.d_tau, axes=(1, 0)))

    # --- COM and hand -------------------------------------------------------------------
    @cached_property
    def _com(self):
        b = self.body
        com, jac = backend.com_and_jacobian(b.model, self.problem.data, b.to_tree(self.q))
        return com, self._chain_q(b.from_tree(jac))

    @cached_property
    def _hand(self):
        b = self.body
        pos, jac = backend.frame_position_and_jacobian(
            b.model, self.problem.data, b.to_tree(self.q), b.frame_ids[b.end_effector])
        return pos, self._chain_q(b.from_tree(jac))

    def _chain_q(self, jac):
        """(N, m, 36) Jacobian w.r.t. q at each node → (N, m, n) w.r.t. x."""
        phi = self._phi[0]
        return (jac[:, :, None, :] * phi[:, None, :, None]).reshape(jac.shape[0], jac.shape[1], -1)

    @cached_property
    def _positions(self):
        """COM and hand from the vectorised forward kinematics (no Jacobians needed)."""
        b = self.body
        lm, seg_com = forward.landmarks_and_coms(b, self.q, (b.end_effector,))
        return forward.whole_body_com(b, seg_com), lm[:, 0]

    com = cached_property(lambda self: self._com[0] if self.with_jacobian else self._positions[0])
    d_com = cached_property(lambda self: self._com[1])
    hand = cached_property(lambda self: self._hand[0] if self.with_jacobian else self._positions[1])
    d_hand = cached_property(lambda self: self._hand[1])

    @cached_property
    def _D3(self):
        return self.grid.derivative(3)

    hand_jerk = cached_property(lambda self: self._D3 @ self.hand)
    d_hand_jerk = cached_property(lambda self: np.tensordot(self._D3, self.d_hand, axes=(1, 0)))

    # --- generic access -----------------------------------------------------------------
    def value(self, var: str) -> np.ndarray:
        return getattr(self, var)

    def jacobian(self, var: str) -> np.ndarray:
        """``(N, dim, n_params)`` Jacobian of variable ``var``."""
        if var in Q_VARS:
            return self._dq_like(Q_VARS[var])
        return getattr(self, f"d_{var}")
