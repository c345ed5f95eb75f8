"""Joint ranges (Table 1) at every sample, as a projection of the controller parameters.

For each DoF the trajectory is θ(t) = (1 − s(t))θ₀ + s(t)θ_f + Σ d_j ĝ_j(t): linear in the
parameters, so "lo ≤ θ(t_k) ≤ hi at every sample t_k" is a set of linear inequalities.  The
projection keeps every iterate feasible: θ_f is clipped to [lo, hi] (then the blend
(1 − s)θ₀ + sθ_f is feasible, s rising monotonically from 0 to 1), and the higher-order
coefficients of a DoF whose samples leave the range are scaled by the largest α ∈ [0, 1] that
keeps all its samples in range (an exact interval computation, the constraints being linear
in α).  A DoF already in range (to ``FEAS_TOL``) is left untouched, so a feasible ``x`` is
returned bit for bit and the projection is idempotent.

If the initial posture lies outside a range, that range is widened to include it (reported).

Units
-----
rad.
"""
from __future__ import annotations

import numpy as np

FEAS_TOL = 1e-12
"""Range violation (rad) below which a DoF counts as in range and is not projected."""


class RangeProjector:
    """Projection onto the joint-range-feasible parameter set on sample times ``t``.

    Parameters
    ----------
    controller : :class:`~reachlab.simulation.controller.PolynomialController`.
    lower, upper : (36,) joint ranges.
    t : sample times at which the ranges are enforced.

    Units
    -----
    lower, upper in rad; t in s.
    """

    def __init__(self, controller, lower, upper, t):
        self.ctrl = controller
        q0 = controller.q0
        self.widened = np.flatnonzero((q0 < lower) | (q0 > upper))
        self.lower = np.minimum(lower, q0)
        self.upper = np.maximum(upper, q0)
        self.basis = controller.basis(t)  # (K, nb)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Box bounds on the parameter vector: θ_f in range, the other coefficients free."""
        nb, nd = self.ctrl.n_basis, self.ctrl.n_dof
        lo, hi = np.full((nb, nd), -np.inf), np.full((nb, nd), np.inf)
        lo[0], hi[0] = self.lower, self.upper
        return lo.ravel(), hi.ravel()

    def _out_of_range(self, X) -> np.ndarray:
        """(36,) mask of the DoF with a sample outside its range by more than FEAS_TOL."""
        q = self.ctrl.from_basis(X, self.basis)
        return np.any((q > self.upper + FEAS_TOL) | (q < self.lower - FEAS_TOL), axis=0)

    def project(self, x) -> np.ndarray:
        """The projected parameters (a copy; equal to ``x`` bit for bit when ``x`` is feasible)."""
        X = np.array(x, dtype=float).reshape(self.ctrl.n_basis, self.ctrl.n_dof)
        X[0] = np.clip(X[0], self.lower, self.upper)
        bad = self._out_of_range(X) if X.shape[0] > 1 else np.zeros(X.shape[1], dtype=bool)
        if bad.any():
            s = self.basis[:, :1]
            q0, lo, hi = self.ctrl.q0[bad], self.lower[bad], self.upper[bad]
            base = (1.0 - s) * q0 + s * X[0, bad]          # (K, m), feasible
            dev = self.basis[:, 1:] @ X[1:, bad]           # (K, m)
            room = np.where(dev > 0, hi - base, lo - base)  # same sign as dev (or 0)
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = np.where(np.abs(dev) > 1e-15, room / dev, np.inf)
            X[1:, bad] *= np.clip(ratio.min(axis=0), 0.0, 1.0)
        return X.ravel()

    def violation(self, x) -> float:
        """Largest range violation (rad) over the samples; 0 when feasible."""
        q = self.ctrl.from_basis(x, self.basis)
        return float(max(np.max(q - self.upper), np.max(self.lower - q), 0.0))
