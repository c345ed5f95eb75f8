"""A stated tie-break for a constrained optimum that is not unique (lexicographic optimisation).

When the reduced Hessian at the constrained optimum x₁ has flat directions
(:func:`reachlab.simulation.uniqueness.assess`), the stated cost f = Σλ₀J does not determine the
posture: every point of a manifold of minimisers is as good (min COM: any posture with the
start's COM and the hand on target; min Error: any reach within the error bound), and which one
the optimiser returns depends on its start.  The tie-break picks one by a second, stated
criterion g among the minimisers of the first:

    min g(x)  s.t.  f(x) ≤ f(x₁) + slack,  ‖e_f(x)‖ ≤ error_tol_m,  the joint ranges,
    slack = kkt_tol · max(|f(x₁)|, 1)   (the cost change the first solve's own stationarity test,
                                          relative to max(‖∇f‖, 1), cannot resolve over 1 rad)

(min Error: its minimisers are the reaches within the bound, so only the error bound and the
ranges.)  The criteria (``[simulate] tie_break``):

- ``least_power``: g = total power² (J_power / J_power(x₁)), the least effortful of the minimisers;
- ``nearest_start``: g = ‖x − x₀‖² / n with x₀ the paper's start (θ_f = θ₀, higher
  coefficients zero), whatever start the first solve began from: the minimiser that moves least.

Solved by SLSQP from x₁ (feasible), with analytic gradients, the range rows as envelopes
(:class:`~reachlab.simulation.kkt.Envelope`) and an independent KKT residual (non-negative least
squares over the active constraints).  The cost bound is nearly degenerate (its gradient ∇f
vanishes as f → f(x₁) on a flat minimum such as min COM's f ≈ 1e-17), so SLSQP ends with KKT
residuals 1e-7 … 4e-5 (measured): the tie-break counts as converged when feasible and its residual
≤ max(kkt_tol, :data:`KKT_TOL`).  The unmodified problem is ``tie_break = "none"``.

Units
-----
x rad; f and g dimensionless (g normalised at x₁); e_f m.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import Bounds, minimize, nnls

from reachlab.errors import ParameterError
from reachlab.simulation.kkt import Envelope, split_bounds
from reachlab.simulation.costspec import cost_of_terms
from reachlab.simulation.problem import Problem, constrained_callables, hand_error, range_rows

TIE_BREAKS = ("none", "least_power", "nearest_start")
#: distance to a bound within which a constraint counts as active in the KKT check
ACTIVE_TOL = 1e-8
#: KKT residual (relative to max(‖∇g‖, 1)) accepted for the tie-break's solution
KKT_TOL = 1e-4


@dataclass(frozen=True)
class TieBreak:
    """Outcome of :func:`tie_break`: the point, SLSQP's effort and the independent KKT residual."""

    x: np.ndarray
    iterations: int
    n_evals: int
    kkt_residual: float
    converged: bool
    message: str


def _criterion(kind, problem, projector, x1):
    """g(x) -> (g, ∇g), normalised to 1 at x₁."""
    if kind == "nearest_start":
        x0 = problem.controller.initial_params()
        n = x0.size
        scale = max(float((x1 - x0) @ (x1 - x0)) / n, 1e-12)
        return lambda x: (float((x - x0) @ (x - x0)) / n / scale, 2.0 * (x - x0) / n / scale)
    if kind != "least_power":
        raise ParameterError(f"tie_break: expected one of {TIE_BREAKS}, got {kind!r}")
    power = cost_of_terms(["power"]).objects()
    probe = Problem.create(problem.body, problem.controller, problem.target, power, [1.0], problem.grid)
    obj = constrained_callables(probe, projector)[0]
    j1 = max(obj(x1)[0], 1e-300)
    return lambda x: tuple(v / j1 for v in obj(x))


class _Error:
    """‖e_f‖² and its gradient, memoised at the last x (SLSQP asks for values and gradients apart)."""

    def __init__(self, problem):
        self.problem, self.key, self.last = problem, None, None

    def __call__(self, x):
        key = np.asarray(x, dtype=float).tobytes()
        if key != self.key:
            e, E = hand_error(self.problem, x, jacobian=True)
            self.key, self.last = key, (float(e @ e), 2.0 * (E.T @ e))
        return self.last


def _constraints(problem, projector, f1, slack, tol, general_env):
    """SLSQP's inequality constraints c(x) ≥ 0 (error bound, cost bound, range envelopes), named."""
    err = _Error(problem)
    cons = [("error", lambda x: 1.0 - err(x)[0] / tol**2, lambda x: -err(x)[1] / tol**2)]
    if problem.terms:
        f_obj = constrained_callables(problem, projector)[0]
        scale = max(abs(f1), 1.0)  # f1 + slack − f in f's own scale (÷ slack would make ∇c ~1e6: SLSQP stalls)
        cons.append(("cost", lambda x: (f1 + slack - f_obj(x)[0]) / scale, lambda x: -f_obj(x)[1] / scale))
    if general_env.size:
        cons.append(("rows", general_env.c, general_env.dc))
    return cons


def _kkt(grad_g, cons, rows, x, lb, ub) -> float:
    """‖∇g − Σ μᵢ ∇cᵢ‖ / max(‖∇g‖, 1) over the active constraints (μ ≥ 0 by NNLS)."""
    cols = [np.atleast_2d(jac(x)) for name, c, jac in cons if name != "rows" and float(np.min(c(x))) <= ACTIVE_TOL]
    s_lo, s_hi = rows.slacks(x)
    cols += [rows.G[s_lo <= ACTIVE_TOL], -rows.G[s_hi <= ACTIVE_TOL]]
    eye = np.eye(x.size)
    cols += [eye[x - lb <= ACTIVE_TOL], -eye[ub - x <= ACTIVE_TOL]]
    A = np.vstack([c for c in cols if c.size]) if any(c.size for c in cols) else np.zeros((0, x.size))
    scale = max(float(np.linalg.norm(grad_g)), 1.0)
    if not A.shape[0]:
        return float(np.linalg.norm(grad_g)) / scale
    norms = np.linalg.norm(A, axis=1)
    norms[norms == 0] = 1.0
    return float(nnls((A / norms[:, None]).T, grad_g, maxiter=50 * A.shape[0])[1]) / scale


def tie_break(problem, projector, x1, /, *, kind: str, error_tol_m: float, kkt_tol: float,
              max_iter: int) -> TieBreak:
    """Among the minimisers of ``problem``'s cost (within the slack), the one with least g (module docstring).

    Units
    -----
    x rad; ``error_tol_m`` m; tolerances dimensionless.
    """
    x1 = np.asarray(x1, dtype=float)
    g = _criterion(kind, problem, projector, x1)
    f1 = float(constrained_callables(problem, projector)[0](x1)[0]) if problem.terms else 0.0
    slack = kkt_tol * max(abs(f1), 1.0)
    rows = range_rows(projector)
    lb, ub, general = split_bounds(rows)
    cons = _constraints(problem, projector, f1, slack, error_tol_m, Envelope(rows, general))
    n_evals = [0]

    def fun(x):
        n_evals[0] += 1
        return g(x)

    res = minimize(fun, x1, jac=True, method="SLSQP", bounds=Bounds(lb, ub),
                   constraints=[{"type": "ineq", "fun": c, "jac": j} for _, c, j in cons],
                   options={"maxiter": max_iter, "ftol": 1e-12})
    x = np.clip(res.x, lb, ub)
    feasible = all(float(np.min(c(x))) >= -1e-6 for name, c, _j in cons if name != "rows") and rows.violation(x) <= 1e-9
    resid = _kkt(g(x)[1], cons, rows, x, lb, ub)
    ok = bool(feasible and resid <= max(kkt_tol, KKT_TOL))
    msg = (f"tie-break {kind}: g {g(x)[0]:.6g} of its value at the first optimum, KKT residual {resid:.2g}, "
           f"{'feasible' if feasible else 'INFEASIBLE'}, {res.nit} SLSQP iterations ({res.message})")
    return TieBreak(x, int(res.nit), n_evals[0], resid, ok, msg)
