"""The inner problem of a fit and its derivative with respect to the weights (implicit differentiation).

For weights w on the simplex the inner problem is the constrained simulation of
:func:`reachlab.simulation.weighted.simulate_weighted`:

    x*(w) = argmin f(x; w) = Σₖ wₖ fₖ(x),  fₖ = Jₖ(x)/Jₖ⁰,
            s.t. h(x) = ‖e_f(x)‖² − tol² ≤ 0 and the joint ranges lower ≤ G x ≤ upper,

solved by SLSQP (:func:`reachlab.simulation.constrained.solve_constrained`, warm-started; with
``solver="newton"`` its linear tail is finished by exact-Hessian SQP steps,
:mod:`reachlab.inverse.newton_kkt`), then *polished* by chord-Newton steps on its active-set KKT
equations ∇f(x; w) + A(x)ᵀλ = 0, g_𝒜(x) = 0 (:mod:`reachlab.inverse.polish`; 𝒜: the error bound
when ‖e_f‖ = tol and the range rows at their bound with a positive multiplier).

The hypergradient of an outer objective D(x*(w)) follows from differentiating those equations:
[H Aᵀ; A 0][dx/dwₖ; dλ/dwₖ] = [−∇fₖ; 0] (∂(∇ₓf)/∂wₖ = ∇fₖ = ∇Jₖ/Jₖ⁰), so with the adjoint
[H Aᵀ; A 0][p; ·] = [∇ₓD; 0],  dD/dwₖ = −pᵀ∇fₖ.  H is the exact Hessian of the Lagrangian
∇²f + ν∇²h (the range rows are linear), by forward differences of the analytic gradients
(step 1e-6 per parameter, relative error ~1e-7; symmetrised).  f is homogeneous of degree 1
in w, so x* depends only on the direction of w and Σₖ wₖ dD/dwₖ = 0 (a check).

Exactness (measured, power/com at the middle target, w = (0.6, 0.4))
-------------------------------------------------------------------
With only the error bound active (``range_margin_rad=3``) the polish is accepted (KKT residual
~1e-13) and the hypergradient matches central differences to 2e-6 for h = 1e-5 … 1e-3: the
implicit differentiation is exact.  With the real ranges (23 active rows: the error bound, and
range rows of the seven ±0.01° "locked" DoFs touching their bounds at interior samples and at t_f)
the hypergradient is −1.847 along power − com and finite differences of D(x*(w)) give −1.897
(2.7 %), for central steps h = 1e-6 … 1e-4 and for a one-sided step h = 1e-5 that keeps exactly
the same active rows, with inner solves tightened to KKT residuals ~3e-9.  What was measured:

* the implicit dx*/dw satisfies the linearised KKT equations on that active set to 1.5e-13; the
  finite-difference dx (h = 1e-5) leaves a reduced-stationarity residual of 0.8 % of
  ‖Zᵀ∇f·v‖ — the inner solves' KKT residual (~3e-9 × ‖∇f‖) divided by h;
* the reduced Hessian is flat (smallest eigenvalues 1.6e-3 … 3.4e-3 against 1.4e3), and the
  difference between the two dx lies in those directions (a few % to 20 % per component);
* the exact Hessian by central instead of forward differences moves the hypergradient by 0.1 %;
  the active rows on orthonormal rows (:func:`orthonormal_rows`, no change in exact arithmetic)
  by < 1e-5; so neither the Hessian nor the conditioning of nearly parallel rows is the cause;
* at h = 1e-4 the active set changes (22 rows on one side), so larger steps cross kinks of the
  piecewise-smooth x*(w) of the sampled ranges;
* the point is degenerate: several active range rows are only weakly active (SLSQP's
  multipliers 3e-6 … 1.6e-5 for four of them against 2.1e-2 for the strongest range row), so
  strict complementarity fails at this w.  Not at this w alone: for power/com with w_power =
  0.2, 0.4, 0.6, 0.8 at each target the smallest range-row multiplier is 5e-6 … 5.7e-4 of the
  largest (the locked DoFs' tangencies on the 1 ms grid, where rows at neighbouring samples
  are nearly parallel);
* damped Newton with the exact Hessian on SLSQP's active set reaches a KKT residual of 1e-13
  but turns one multiplier to −5.2; a primal-dual active-set iteration (drop the most negative
  multiplier, add each joint's most violated row) then cycles among 29–31 rows with multipliers
  −2.6e-6 … −1.8e-10 and violations ≤ 2.7e-8 rad, 2.3e-5 rad from the SLSQP point (f lower by
  3e-10).  x*(w) has kinks at this w itself: D is directionally, not Fréchet, differentiable
  there, and no step h isolates one smooth piece.

So on the real problem D(x*(w)) cannot be differenced to 1e-4 at such a point, and the 1e-4
acceptance is checked where a finite difference is meaningful (fixed active set, polished
solves).  The KKT polish (Newton on the equality system) is rejected there, for the reason above.

Units
-----
x rad (the controller's parameters); fₖ dimensionless; e_f m; multipliers in f's unit per
constraint unit.
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import qr
from scipy.optimize import nnls

from reachlab.body.targets import target_position
from reachlab.errors import ParameterError
from reachlab.inverse.newton_kkt import INNER_SOLVERS, slsqp_then_newton
from reachlab.inverse.polish import orthonormal_rows, polish_solution
from reachlab.settings import SimulationSettings
from reachlab.simulation.constrained import ConstrainedOptions, solve_constrained
from reachlab.simulation.threads import one_blas_thread
from reachlab.simulation.constraints import RangeProjector
from reachlab.simulation.controller import PolynomialController
from reachlab.simulation.evaluate import Evaluation
from reachlab.simulation.kkt import LinearRows
from reachlab.simulation.outcome import SolverOutcome, final_trajectory
from reachlab.simulation.costspec import cost_of_terms
from reachlab.simulation.problem import Problem, constrained_callables, hand_error, range_rows, term_rows
from reachlab.simulation.quadrature import gauss_legendre, uniform
from reachlab.simulation.weighted import ZERO_WEIGHT, check_weights, term_normalisers

#: range rows within this of their bound (rad) are candidates for the active set
ACTIVE_TOL_RAD = 1e-7
#: forward-difference step of the Hessian, per unit of max(1, |xᵢ|)
HESSIAN_STEP = 1e-6
#: Hessians of the Lagrangian :meth:`InnerProblem.hessian` offers
HESSIANS = ("exact", "gauss_newton")
#: a reduced-Hessian eigenvalue below this × the largest is a flat direction (x*(w) not unique)
FLAT_RTOL = 1e-10


@dataclass(frozen=True, eq=False)
class InnerSolution:
    """x*(w) with its active set and multipliers.

    Attributes
    ----------
    weights : the weights solved for.
    x : (n,) parameters (polished when ``polished``).
    grads : (K, n) ∇fₖ at x, one row per term (order of the problem's terms).
    values : (K,) fₖ at x.
    active : (m, n) gradients of the active constraints (error bound first if active).
    bounds : (m,) the range rows' bound b in ``active @ x ≤ b`` (0 for the error bound's row).
    row_ids : (m,) which constraint each active row is: 0 the error bound, r + 1 the upper side of
        range row r, −(r + 1) its lower side.
    multipliers : (m,) λ ≥ 0 of those constraints.
    error_active : the error bound is in the active set.
    kkt_residual : ‖∇f + Aᵀλ‖ / max(‖∇f‖, 1) at x.
    converged, iterations, n_evals, message : of the SLSQP solve.
    polished : the KKT polish was accepted.
    hessian : (n, n) Hessian of the Lagrangian used by the polish (None without it).

    Units
    -----
    See the module docstring.
    """

    weights: dict
    x: np.ndarray = field(repr=False)
    grads: np.ndarray = field(repr=False)
    values: np.ndarray = field(repr=False)
    active: np.ndarray = field(repr=False)
    bounds: np.ndarray = field(repr=False)
    multipliers: np.ndarray = field(repr=False)
    error_active: bool
    kkt_residual: float
    converged: bool
    iterations: int
    n_evals: int
    message: str = field(repr=False)
    polished: bool = False
    hessian: np.ndarray | None = field(default=None, repr=False)
    row_ids: np.ndarray | None = field(default=None, repr=False)


class InnerProblem:
    """The inner problem for one body, target, start posture and duration (see the module docstring).

    Parameters
    ----------
    body : :class:`~reachlab.body.Body`.
    target : a target name or a (3,) position (m).
    terms : the cost-term names (≥ 1; each resolvable by :func:`~reachlab.simulation.costspec.cost_of_terms`).
    settings : :class:`~reachlab.settings.SimulationSettings` (the formulation is
        forced to ``constrained``).
    q0 : (36,) start posture (rad); duration_s : movement time (s).
    normalisers : Jₖ⁰ per term (default: :func:`~reachlab.simulation.weighted.term_normalisers`).
    range_margin_rad : widen every joint range by this on both sides (default 0: the body's ranges).
        A large margin leaves the error bound as the only active constraint, the fixed-active-set
        case in which x*(w) is smooth (the exactness check of :meth:`hypergradient`).

    Units
    -----
    rad, s, m.
    """

    def __init__(self, body, target, terms, /, *, settings: SimulationSettings | None = None, q0=None,
                 duration_s: float, normalisers=None, range_margin_rad: float = 0.0):
        settings = settings or SimulationSettings()
        self.body, self.target, self.settings = body, target, settings
        self.terms = tuple(str(t) for t in terms)
        self.q0 = np.zeros(body.n_dof) if q0 is None else np.asarray(q0, dtype=float)
        self.normalisers = dict(normalisers) if normalisers is not None else term_normalisers(
            body, target, self.terms, settings=settings, initial_posture=self.q0, duration_s=duration_s)
        self.name = target if isinstance(target, str) else "custom"
        self.position = (target_position(body, target, plane=settings.target_plane) if isinstance(target, str)
                         else np.asarray(target, dtype=float))
        self.ctrl = PolynomialController(float(duration_s), self.q0, settings.order)
        self.objs = {t.name: t for t in self._objects()}
        self.grid = gauss_legendre(self.ctrl.duration_s, settings.n_nodes)
        self.base = self._problem({t: 1.0 for t in self.terms})
        if not (np.isfinite(range_margin_rad) and range_margin_rad >= 0):
            raise ParameterError(f"range_margin_rad: expected a finite angle ≥ 0 (rad), got {range_margin_rad!r}")
        self.projector = RangeProjector(self.ctrl, body.lower - range_margin_rad, body.upper + range_margin_rad,
                                        uniform(self.ctrl.duration_s, settings.dt_s).t)
        self.rows = LinearRows.create(range_rows(self.projector), self.ctrl.n_params)
        self.options = ConstrainedOptions(error_tol_m=settings.error_tol_m, max_iter=settings.max_iter,
                                          kkt_tol=settings.kkt_tol)

    def _objects(self):
        out = []
        for t in self.terms:
            objs = cost_of_terms([t]).objects()
            if len(objs) != 1:
                raise ParameterError(f"terms: expected single cost terms, got {t!r} ({len(objs)} terms)")
            out.extend(objs)
        return out

    def _problem(self, weights: dict, grid=None):
        kept = [t for t in self.terms if weights.get(t, 0.0) > ZERO_WEIGHT]
        lam = [weights[t] / float(self.normalisers[t]) for t in kept]
        return Problem.create(self.body, self.ctrl, self.position, [self.objs[t] for t in kept], lam,
                              grid or self.grid)

    # --- values and gradients ----------------------------------------------------------------
    def term_gradients(self, x) -> tuple[np.ndarray, np.ndarray]:
        """(fₖ (K,), ∇fₖ (K, n)) at x, fₖ = Jₖ/Jₖ⁰ on the optimiser's Gauss nodes."""
        p = self.base
        ev, ev_f = Evaluation(p, x, p.grid), Evaluation(p, x, p.final_grid)
        rows, jacs, _ = term_rows(p, ev, ev_f, jacobian=True)
        values = np.array([float(r @ r) for r in rows])
        grads = np.array([2.0 * (S.T @ r) for r, S in zip(rows, jacs)])
        return values, grads

    def _lagrangian_gradient(self, w, x, nu):
        _, grads = self.term_gradients(x)
        e, E = hand_error(self.base, x, jacobian=True)
        return w @ grads + nu * 2.0 * (E.T @ e)

    def hessian(self, w: np.ndarray, x, nu: float, *, kind: str = "exact") -> np.ndarray:
        """Hessian of the Lagrangian f + ν h (n, n).

        ``kind="exact"``: forward differences of the analytic gradient (n gradient evaluations,
        ~0.14 s at n = 72); ``"gauss_newton"``: Σₖ wₖ 2SₖᵀSₖ + 2ν EᵀE from one Jacobian
        evaluation (~25 ms; drops the terms' second derivatives, so its hypergradient is a few %
        off — enough for the outer Gauss-Newton steps, not for the exactness check).
        """
        if kind not in HESSIANS:
            raise ParameterError(f"hessian: expected one of {HESSIANS}, got {kind!r}")
        if kind == "gauss_newton":
            p = self.base
            _, jacs, _ = term_rows(p, Evaluation(p, x, p.grid), Evaluation(p, x, p.final_grid), jacobian=True)
            _, E = hand_error(p, x, jacobian=True)
            return sum(wk * 2.0 * (S.T @ S) for wk, S in zip(w, jacs)) + 2.0 * nu * (E.T @ E)
        g0 = self._lagrangian_gradient(w, x, nu)
        H = np.empty((x.size, x.size))
        for i in range(x.size):
            step = HESSIAN_STEP * max(1.0, abs(x[i]))
            xp = x.copy()
            xp[i] += step
            H[:, i] = (self._lagrangian_gradient(w, xp, nu) - g0) / step
        return 0.5 * (H + H.T)

    # --- the solve ----------------------------------------------------------------------------
    def wvec(self, weights) -> np.ndarray:
        w = check_weights(weights)
        unknown = sorted(set(w) - set(self.terms))
        if unknown:
            raise ParameterError(f"weights: terms {unknown} are not among the fitted terms {list(self.terms)}")
        return np.array([w.get(t, 0.0) for t in self.terms])

    def solve(self, weights, *, x0=None, polish: bool = True, max_iter: int | None = None,
              fallback: bool = True, solver: str = "slsqp") -> InnerSolution:
        """x*(w) from ``x0`` (default the paper's start), then the KKT polish.

        ``solver``: ``"slsqp"`` (:func:`~reachlab.simulation.constrained.solve_constrained`) or
        ``"newton"`` — SLSQP until its KKT residual is ≤ 3e-4, then exact-Hessian SQP steps,
        SLSQP going on where they cannot finish (:func:`~reachlab.inverse.newton_kkt.slsqp_then_newton`);
        both end at the same KKT test.  ``max_iter``: SLSQP's iteration limit for this solve
        (default the settings'); ``fallback``: a warm start that does not converge is retried
        from the paper's start (the better kept).
        """
        if solver not in INNER_SOLVERS:
            raise ParameterError(f"solver: expected one of {INNER_SOLVERS}, got {solver!r}")
        w = self.wvec(weights)
        start = self.ctrl.initial_params() if x0 is None else self.projector.project(np.asarray(x0, dtype=float))
        limit = self.options.max_iter if max_iter is None else max_iter
        with one_blas_thread():
            if solver == "newton":
                sol = slsqp_then_newton(self, w, start, limit=limit, fallback=fallback and x0 is not None)
            else:
                res = self._slsqp(w, start, max_iter=limit, fallback=fallback and x0 is not None)
                sol = self._kkt_point(w, res.x, res)
            if polish:
                sol = polish_solution(self, w, sol)
        return sol

    def _slsqp(self, w, start, *, max_iter: int, fallback: bool):
        problem = self._problem(dict(zip(self.terms, w)))
        objective, error, _ = constrained_callables(problem, self.projector)
        options = dataclasses.replace(self.options, max_iter=max_iter)
        res = solve_constrained(objective, error, self.rows, start, options=options)
        if fallback and not res.converged:  # a warm start that went astray
            cold = solve_constrained(objective, error, self.rows, self.ctrl.initial_params(), options=options)
            res = cold if cold.converged or cold.kkt_residual < res.kkt_residual else res
        return res

    def _active(self, w, x, grads):
        """Active constraints with a positive multiplier, independent.

        Returns (A (m, n), bounds b, multipliers λ, error bound in the set, row ids).
        """
        e, E = hand_error(self.base, x, jacobian=True)
        tol = self.options.error_tol_m
        cols, b, err = [], [], bool(np.linalg.norm(e) >= tol * (1.0 - 1e-6))
        if err:
            cols.append(2.0 * (E.T @ e))
            b.append(0.0)
        ids = [0] * len(cols)
        s_lo, s_hi = self.rows.slacks(x)
        hi, lo = np.flatnonzero(s_hi <= ACTIVE_TOL_RAD), np.flatnonzero(s_lo <= ACTIVE_TOL_RAD)
        cols.extend(self.rows.G[hi])
        cols.extend(-self.rows.G[lo])
        b.extend(self.rows.upper[hi])
        b.extend(-self.rows.lower[lo])
        ids = np.array(ids + list(hi + 1) + list(-(lo + 1)), dtype=int)
        g = w @ grads
        A, b = np.array(cols).reshape(-1, x.size), np.array(b, dtype=float)
        if not A.shape[0]:
            return A, b, np.zeros(0), False, ids
        norms = np.linalg.norm(A, axis=1)
        mu = nnls((A / norms[:, None]).T, -g, maxiter=50 * A.shape[0])[0] / norms
        keep = mu > 1e-12 * max(float(mu.max()), 1e-300)
        if err and not keep[0]:
            err = False
        first = np.zeros(keep.size, dtype=bool)
        first[0] = err
        ranges = np.flatnonzero(keep & ~first)
        if ranges.size:
            # a joint held at its bound makes its rows at many samples active and linearly dependent
            # (2 parameters per DoF): keep an independent subset spanning the same rows (pivoted QR)
            _, R, piv = qr(A[ranges].T, mode="economic", pivoting=True)
            d = np.abs(np.diag(R))
            ranges = np.sort(ranges[piv[:int(np.count_nonzero(d > 1e-10 * d[0]))]])
        idx = np.concatenate([[0] if err else [], ranges]).astype(int)
        A, b = A[idx], b[idx]
        lam = np.linalg.lstsq(A.T, -g, rcond=None)[0]
        return A, b, lam, err, ids[idx]

    def _kkt_point(self, w, x, res, polished: bool = False) -> InnerSolution:
        values, grads = self.term_gradients(x)
        A, b, lam, err, ids = self._active(w, x, grads)
        g = w @ grads
        resid = float(np.linalg.norm(g + A.T @ lam)) / max(float(np.linalg.norm(g)), 1.0)
        return InnerSolution(dict(zip(self.terms, w.tolist())), x, grads, values, A, b, lam, err, resid,
                             bool(res.converged), int(res.iterations), int(res.n_evals), str(res.message),
                             polished, row_ids=ids)

    # --- derivatives ----------------------------------------------------------------------------
    def _solution_hessian(self, sol: InnerSolution, hessian: str) -> np.ndarray:
        """The Hessian of the Lagrangian at ``sol`` (the polish's exact one when kept)."""
        if hessian == "exact" and sol.hessian is not None:
            return sol.hessian
        w = np.array([sol.weights[t] for t in self.terms])
        nu = float(sol.multipliers[0]) if sol.error_active else 0.0
        return self.hessian(w, sol.x, nu, kind=hessian)

    def _kkt_matrix(self, sol: InnerSolution, hessian: str) -> np.ndarray:
        H = self._solution_hessian(sol, hessian)
        m = sol.active.shape[0]
        Q = orthonormal_rows(sol.active)[0]  # the same null space as the active rows, well conditioned
        return np.block([[H, Q.T], [Q, np.zeros((m, m))]])

    def hypergradient(self, sol: InnerSolution, grad_x: np.ndarray, *, hessian: str = "exact") -> np.ndarray:
        """dD/dw (K,) of an outer objective with gradient ``grad_x`` = ∂D/∂x at ``sol.x`` (module docstring).

        ``hessian``: ``"exact"`` (default) or ``"gauss_newton"`` (see :meth:`hessian`).
        """
        m, n = sol.active.shape[0], sol.x.size
        p = _kkt_solve(self._kkt_matrix(sol, hessian), np.concatenate([grad_x, np.zeros(m)]))[:n]
        return -(sol.grads @ p)

    def flat_directions(self, sol: InnerSolution, *, hessian: str = "gauss_newton") -> int:
        """Directions of the active rows' null space along which the Lagrangian is flat (0: x*(w) locally unique).

        The eigenvalues of the reduced Hessian ZᵀHZ below :data:`FLAT_RTOL` × its largest.  Cost
        mixes that leave part of the posture free have them: COM alone (any posture with the
        start's COM and the hand on target gives f = 0; measured 69 of 71), jerk alone or with
        COM (the hand path fixes few DoFs; 31–32).  Their x*(w) — and so D — depends on the
        start, not on the weights; unique solutions measured ≥ 2e-8 on the same problems.
        """
        H = self._solution_hessian(sol, hessian)
        m = sol.active.shape[0]
        Z = qr(sol.active.T)[0][:, m:] if m else np.eye(sol.x.size)
        ev = np.linalg.eigvalsh(Z.T @ H @ Z)
        return int(np.count_nonzero(ev <= FLAT_RTOL * max(float(ev[-1]), 1e-300))) if ev.size else 0

    def sensitivity(self, sol: InnerSolution, *, hessian: str = "exact") -> np.ndarray:
        """dx*/dw (n, K) on the active set of ``sol``: [H Aᵀ; A 0][dx/dwₖ; ·] = [−∇fₖ; 0].

        Units
        -----
        rad per unit weight.
        """
        m, n = sol.active.shape[0], sol.x.size
        rhs = np.vstack([-sol.grads.T, np.zeros((m, sol.grads.shape[0]))])
        return _kkt_solve(self._kkt_matrix(sol, hessian), rhs)[:n]

    def result(self, sol: InnerSolution, *, t_cpu: float | None = None):
        """The :class:`~reachlab.simulation.outcome.SimulationResult` of ``sol`` (1 ms trajectory and metrics)."""
        t_cpu = time.process_time() if t_cpu is None else t_cpu
        weights = {t: v for t, v in sol.weights.items() if v > ZERO_WEIGHT}
        lam = {t: v / float(self.normalisers[t]) for t, v in weights.items()}
        problem = self._problem(sol.weights)
        settings = _constrained(self.settings, lam)
        stop = "kkt_tolerance" if sol.converged else "stalled"
        outcome = SolverOutcome(sol.x, sol.iterations, sol.n_evals, stop, sol.message,
                                kkt_residual=sol.kkt_residual, error_bound_active=sol.error_active)
        return final_trajectory(problem, self.projector, outcome, target=self.name, cost="+".join(weights),
                                settings=settings, lambda0=lam, start=0, t_cpu=t_cpu)


def _kkt_solve(M: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """M⁻¹ rhs; the minimum-norm least-squares solution when M is singular.

    M is singular when the reduced Hessian is: x*(w) is then not locally unique (e.g. COM alone,
    which any posture with the start's COM minimises, f = 0), so dx*/dw is not defined and the
    minimum-norm solution — no motion along the flat directions — is the derivative used.
    """
    try:
        out = np.linalg.solve(M, rhs)
    except np.linalg.LinAlgError:
        out = None
    if out is None or not np.all(np.isfinite(out)) or np.linalg.cond(M) > 1e14:
        out = np.linalg.lstsq(M, rhs, rcond=1e-12)[0]
    return out


def _constrained(settings: SimulationSettings, lam: dict) -> SimulationSettings:
    return dataclasses.replace(settings, formulation="constrained", lambda0=lam)
