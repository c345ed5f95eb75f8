"""Is a simulation's answer a property of the question?  Flat directions of the reduced Hessian.

A reported optimum x* is *locally unique* when the cost curves upward in every direction the
constraints leave free.  With the question written as

    min f(x)  s.t.  ‖e_f(x)‖ ≤ ‖e_f(x*)‖ and the joint ranges,
    f = Σₖ λ₀ₖ Jₖ  (min Error, no term: f = ‖e_f‖², no error constraint),

the free directions are the null space Z of the active constraints at x* (the error bound when
its multiplier is positive, the range rows at their bound with a positive multiplier, an
independent subset), and the curvature there is the reduced Gauss-Newton Hessian of the
Lagrangian ZᵀHZ, H = 2SᵀS + 2ν EᵀE (S the weighted term rows' Jacobian, E = ∂e_f/∂x,
ν the multiplier of ‖e_f‖²).  Multipliers come from :func:`~reachlab.simulation.kkt.kkt_residual`
(non-negative least squares), so the same test applies to the paper formulation's results (where
Levenberg-Marquardt stopped on the 2 mm ball, not at a KKT point) and to the constrained ones.

Tolerance (stated, scale-free)
------------------------------
An eigenvalue κᵢ of ZᵀHZ is a *flat direction* when κᵢ ≤ :data:`FLAT_RTOL` × κ_f, κ_f the
largest eigenvalue of the cost's own curvature Zᵀ(2SᵀS)Z (of 2EᵀE for min Error): moving 1 rad
along it changes the cost less than moving √FLAT_RTOL = 1 µrad along the cost's stiffest free
direction.  The test is invariant under rescaling the cost (λ₀, units).  Measured on the 36-DoF
body (three targets, starts 0 and perturbed by 1e-4 and 1e-2 rad): the directions min Error and
min COM ignore have |κ|/κ_f ≤ 1.3e-13 (round-off: ~1e-16 × the Lagrangian's own scale, which
the paper formulation's large fitted ν inflates); the smallest κ/κ_f of min Power and min
Power+COM is 1.5e-6 … 1.2e-5 (constrained) and 2.9e-12 … 4.5e-9 (paper formulation, whose point
is where Levenberg-Marquardt met the 2 mm ball, not a stationary point).  The margin to the
paper formulation's min Power at the low target is a factor ~3: ``benchmarks/bench_uniqueness.py``
prints the ratios.  (The fit's inner problem keeps its own test,
:meth:`reachlab.inverse.implicit.InnerProblem.flat_directions`.)

Units
-----
x in rad (the controller's parameters); κ in f's unit per rad²; the ratios dimensionless.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import qr

from reachlab.simulation.kkt import kkt_residual
from reachlab.simulation.problem import range_rows, stacked_pieces

#: an eigenvalue of the reduced Hessian at or below this × the largest is a flat direction
FLAT_RTOL = 1e-12
#: range rows within this of their bound (rad) may be active
ACTIVE_TOL_RAD = 1e-8


@dataclass(frozen=True)
class Uniqueness:
    """The reduced Hessian's verdict at one reported optimum.

    Attributes
    ----------
    n_flat : eigenvalues of ZᵀHZ at or below ``rtol`` × the largest (0: locally unique).
    n_free : dimension of Z (parameters minus independent active constraints).
    min_ratio : smallest eigenvalue / largest (1 when there is no free direction).
    rtol : the tolerance used.

    Units
    -----
    Counts and dimensionless ratios.
    """

    n_flat: int
    n_free: int
    min_ratio: float
    rtol: float = FLAT_RTOL

    @property
    def unique(self) -> bool:
        """No flat direction: the answer is locally determined by the question."""
        return self.n_flat == 0


def _null_space(active: np.ndarray, n: int) -> np.ndarray:
    """Orthonormal basis of the null space of an independent subset of the ``active`` rows."""
    if not active.shape[0]:
        return np.eye(n)
    _, R, piv = qr(active.T, mode="economic", pivoting=True)
    d = np.abs(np.diag(R))
    kept = active[piv[:int(np.count_nonzero(d > 1e-10 * d[0]))]]
    return qr(kept.T)[0][:, kept.shape[0]:]


def _active_rows(grad, e, E, rows, x, with_error: bool):
    """The active constraints' gradients (error bound first) with a positive multiplier, and ν."""
    norm_e = float(np.linalg.norm(e))
    tol = norm_e if with_error and norm_e > 0 else np.inf
    _, mult = kkt_residual(grad, e, E, rows, x, error_tol=tol, active_tol=ACTIVE_TOL_RAD)
    lin = mult["linear"]
    big = max(float(np.abs(lin).max(initial=0.0)), float(mult["error"]), 1e-300)
    keep = np.flatnonzero(np.abs(lin) > 1e-12 * big)
    out = [np.sign(lin[keep])[:, None] * rows.G[keep]]
    nu = 0.0
    if with_error and mult["error"] > 0:
        out.insert(0, (E.T @ e)[None, :])
        nu = float(mult["error"]) / (2.0 * norm_e)
    return np.vstack(out), nu


def assess(problem, projector, x, /, *, rtol: float = FLAT_RTOL) -> Uniqueness:
    """The flat directions of the reduced Hessian at ``x`` (see the module docstring).

    Parameters
    ----------
    problem : :class:`~reachlab.simulation.problem.Problem` of the run (its terms and λ₀).
    projector : the run's :class:`~reachlab.simulation.constraints.RangeProjector`.
    x : (n,) the reported parameters (rad).
    rtol : :data:`FLAT_RTOL` unless stated otherwise.

    Units
    -----
    x rad; the result's ratios dimensionless.
    """
    x = np.asarray(x, dtype=float)
    e, E, s, S = stacked_pieces(problem, x)   # the solver's last evaluation, usually
    rows = range_rows(projector)
    if problem.terms:
        grad, with_error = 2.0 * (S.T @ s), True
    else:  # min Error: the question is min ‖e_f‖² (no error constraint)
        grad, with_error = 2.0 * (E.T @ e), False
    active, nu = _active_rows(grad, e, E, rows, x, with_error)
    H = 2.0 * (S.T @ S) + 2.0 * nu * (E.T @ E) if problem.terms else 2.0 * (E.T @ E)
    Z = _null_space(active, x.size)
    if Z.shape[1] == 0:
        return Uniqueness(0, 0, 1.0, rtol)
    ev = np.linalg.eigvalsh(Z.T @ H @ Z)
    own = 2.0 * (S.T @ S) if problem.terms else H   # the cost's own curvature sets the scale
    top = max(float(np.linalg.eigvalsh(Z.T @ own @ Z)[-1]), 1e-300)
    return Uniqueness(int(np.count_nonzero(ev <= rtol * top)), int(Z.shape[1]), float(max(ev[0], 0.0) / top), rtol)
