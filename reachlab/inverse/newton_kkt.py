"""A warm-started Newton-KKT inner solve: SQP steps with the exact Hessian of the Lagrangian.

The fit's inner problems (:class:`reachlab.inverse.implicit.InnerProblem`) are solved again and
again from the previous weights' solution.  SLSQP (a BFGS Hessian) finds the active set within a
few dozen iterations and then converges linearly: 60–500 iterations, and on a third of the
fit's problems the 500-iteration limit and a cold retry (benchmarks/bench_inner_solve.py).  From
SLSQP's point once its KKT residual is ~1e-4, Newton's method on the KKT conditions — sequential
quadratic programming with the exact Hessian H = ∇²f + ν∇²h (:meth:`InnerProblem.hessian`,
h = ‖e_f‖² − tol²) — finishes in one or two iterations.  Each step solves the QP

    min_d ½ dᵀH̃d + ∇fᵀd   s.t.  h + ∇hᵀd ≤ 0,   G(x + d) within the ranges on the candidate rows,
                                |dᵢ| ≤ radius,

with H̃ the Hessian with its eigenvalues raised to ≥ ``EIG_FLOOR`` × the largest (a convex
model; at a strict minimum the reduced Hessian is positive definite, so there the step is the
Newton step).  The QP is solved in whitened variables d = T z (TᵀH̃T = I) by SciPy's SLSQP,
whose first quasi-Newton matrix, the identity, is then the exact Hessian: its active set is found
by SLSQP's least-squares solver, with no active-set bookkeeping here — joint-range tangencies on
the 1 ms grid make that combinatorial (a joint touches its bound at one or two neighbouring
samples with weak multipliers; an active-set Newton iteration on those rows cycles, see
:mod:`reachlab.inverse.implicit`).

* Candidate rows: per joint and side, the samples within ``NEIGHBOURS`` of each local minimum of
  the slack within ``BAND_RAD`` of the bound; rows the step still violates join (with their
  neighbours) and the QP is solved again (exact: the rows are linear).  The solution's rows are
  then put exactly on their bounds (and, near convergence, the error bound on tol) by a
  least-change correction, so that an iterate has them to round-off, as SLSQP's test requires.
* A step is kept if it lowers the merit f + 2ν·max(h, 0) or the KKT residual; otherwise the trust
  radius is quartered.  An iteration that neither halves the residual nor is feasible ends the
  attempt (fail fast), as do a failed QP and the iteration limit.

Acceptance: a point is returned only if it passes SLSQP's own tests — ‖e_f‖ ≤ tol·(1 + 1e-9),
every row within ``feas_tol``, and the independent :func:`reachlab.simulation.kkt.kkt_residual`
(NNLS multipliers) ≤ ``kkt_tol``.  Otherwise the result is ``None`` and
:meth:`InnerProblem.solve` lets SLSQP go on.

Units
-----
x rad; rows rad; h m²; multipliers in f's unit per constraint unit.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from reachlab.settings.fit import INNER_SOLVERS  # noqa: F401  (the choices of FitSettings.inner_solver)
from reachlab.simulation.kkt import kkt_residual
from reachlab.simulation.problem import hand_error

#: eigenvalues of the model Hessian are raised to at least this × the largest
EIG_FLOOR = 1e-9
#: rows whose slack is within this of the bound at a local minimum are QP candidates (rad)
BAND_RAD = 2e-2
#: samples either side of each local minimum of the slack that enter the QP
NEIGHBOURS = 4
#: SLSQP iterations of a ``solver="newton"`` solve (:func:`slsqp_then_newton`) before the Newton-KKT steps may take over
NEWTON_AFTER = 60
#: ... then SLSQP runs of this many iterations until the KKT residual is ≤ NEWTON_KKT
NEWTON_CHUNK = 30
#: the KKT residual of SLSQP's point from which a Newton-KKT finish is tried
NEWTON_KKT = 3e-4
#: the first trust radius of the steps, ‖d‖∞ (rad); a step the true problem does not accept quarters it
TRUST_RAD = 1e-2
#: an SQP iteration that leaves the KKT residual above this × the previous one recomputes the Hessian (≤ 2 in all)
RECOMPUTE_RATIO = 0.1


@dataclass(frozen=True)
class NewtonResult:
    """A Newton-KKT solve that passed the acceptance tests (the fields an :class:`InnerSolution` records)."""

    x: np.ndarray
    iterations: int
    n_evals: int
    kkt_residual: float
    message: str
    converged: bool = True


class _State:
    """The problem's values at one point: f, ∇f, e, E, h, the independent KKT residual and multipliers."""

    def __init__(self, ip, w, x):
        o = ip.options
        self.x = x
        values, grads = ip.term_gradients(x)
        self.f, self.g = float(w @ values), w @ grads
        self.e, self.E = hand_error(ip.base, x, jacobian=True)
        self.h = float(self.e @ self.e) - o.error_tol_m ** 2
        self.kkt, self.mult = kkt_residual(self.g, self.e, self.E, ip.rows, x, error_tol=o.error_tol_m,
                                           active_tol=o.active_tol, floor=o.kkt_floor)
        self.feasible = (float(np.linalg.norm(self.e)) <= o.error_tol_m * (1 + 1e-9)
                         and ip.rows.violation(x) <= o.feas_tol)

    def nu(self) -> float:
        """The multiplier of h = ‖e‖² − tol² (kkt_residual's multiplies ∇‖e‖ = ∇h / 2‖e‖)."""
        return self.mult["error"] / (2.0 * max(float(np.linalg.norm(self.e)), 1e-300))


def candidate_rows(ip, x, /, *, extra=None, band_rad: float = BAND_RAD, neighbours: int = NEIGHBOURS):
    """Signed ids (r + 1 upper, −(r + 1) lower side of range row r) of the QP's candidate rows at ``x``.

    Per joint and side, the samples within ``neighbours`` of each local minimum of the slack that
    is within ``band_rad`` of the bound (module docstring), and of each row in ``extra`` (signed
    ids, e.g. rows a step violated).
    """
    rows = ip.rows
    p = rows.n_series or 1
    n_samples = rows.G.shape[0] // p
    s_lo, s_hi = rows.slacks(x)
    out = []
    for sign, slack, bound in ((1, s_hi, rows.upper), (-1, s_lo, rows.lower)):
        s = slack.reshape(n_samples, p)
        pad = np.pad(s, ((1, 1), (0, 0)), constant_values=np.inf)
        seed = (s <= pad[:-2]) & (s <= pad[2:]) & (s <= band_rad)
        for i in (extra or ()):
            if (i > 0) == (sign > 0):
                seed.flat[abs(i) - 1] = True
        near = np.zeros((n_samples + 2 * neighbours, p), dtype=bool)
        for k in range(2 * neighbours + 1):
            near[k:k + n_samples] |= seed
        idx = np.flatnonzero(near[neighbours:n_samples + neighbours].ravel() & np.isfinite(bound))
        out.extend(sign * (idx + 1))
    return np.array(out, dtype=int)


def _signed_rows(ip, ids):
    """(A, b) with A x ≤ b the rows of signed ids ``ids``."""
    r = np.abs(ids) - 1
    up = ids > 0
    return np.where(up[:, None], ip.rows.G[r], -ip.rows.G[r]), np.where(up, ip.rows.upper[r], -ip.rows.lower[r])


def _violated(ip, x, tol: float = 1e-12):
    """Signed ids of the most violated row per joint and side at ``x`` (beyond ``tol``)."""
    p = ip.rows.n_series or 1
    out = []
    for sign, slack in zip((-1, 1), ip.rows.slacks(x)):
        s = slack.reshape(-1, p)
        k = np.argmin(s, axis=0)
        for j in np.flatnonzero(s[k, np.arange(p)] < -tol):
            out.append(sign * (int(k[j]) * p + int(j) + 1))
    return out


def _model_hessian(ip, w, x, nu: float):
    """T with TᵀH̃T = I for H̃ the exact Hessian of the Lagrangian with its eigenvalues floored."""
    H = ip.hessian(w, x, max(nu, 0.0))
    s, V = np.linalg.eigh(H)
    s = np.maximum(s, EIG_FLOOR * max(float(s[-1]), 1e-300))
    return V / np.sqrt(s)


def _solve_qp(M, r, c):
    """argmin ½‖z‖² + cᵀz s.t. M z ≤ r (rows of unit norm) by SLSQP: (z, multipliers ≥ 0), or None when it fails."""
    res = minimize(lambda z: 0.5 * z @ z + c @ z, np.zeros(c.size), jac=lambda z: z + c, method="SLSQP",
                   constraints=[{"type": "ineq", "fun": lambda z: r - M @ z, "jac": lambda z: -M}],
                   options={"maxiter": 50, "ftol": 1e-16})
    z = res.x
    ok = np.all(np.isfinite(z)) and np.max(M @ z - r, initial=0.0) <= 1e-8
    return (z, np.asarray(getattr(res, "multipliers", np.zeros(r.size)), dtype=float)) if ok else None


def _onto_bounds(ip, x, *, rounds: int = 4):
    """``x`` moved by the least change putting the rows it violates, and the error bound when it is
    exceeded, on their bounds (linearised; repeated up to ``rounds`` times).

    The QP's solution keeps its constraints to SLSQP's accuracy in whitened units (~1e-10 rad
    here) and the error bound to first order; this puts them on their bounds to round-off, as a
    converged iterate has them.
    """
    tol = ip.options.error_tol_m
    for _ in range(rounds):
        s_lo, s_hi = ip.rows.slacks(x)
        ids = np.concatenate([np.flatnonzero(s_hi < 0) + 1, -(np.flatnonzero(s_lo < 0) + 1)])
        A, b = _signed_rows(ip, ids)
        rhs = b - A @ x
        e, E = hand_error(ip.base, x, jacobian=True)
        h = float(e @ e) - tol ** 2
        if 1e-12 * tol ** 2 < h <= 1e-6 * tol ** 2:  # near convergence only: a larger excess is the next step's
            A, rhs = np.vstack([2.0 * (E.T @ e)[None, :], A]), np.concatenate([[-h], rhs])
        if not rhs.size:
            break
        x = x + np.linalg.lstsq(A, rhs, rcond=1e-12)[0]
    return x


def _qp_step(ip, st: _State, T, radius: float, *, rounds: int = 5):
    """(the SQP step d within |dᵢ| ≤ ``radius``, the QP's multiplier ν of h), or None when the QP solve fails.

    The QP has the candidate rows only; rows the step violates enter (with their neighbours) and
    it is solved again, so the step keeps every row.
    """
    n = st.x.size
    a_h = 2.0 * (st.E.T @ st.e)
    c = T.T @ st.g
    extra: list = []
    box = np.vstack([np.eye(n), -np.eye(n)])
    for _ in range(rounds):
        A, b = _signed_rows(ip, candidate_rows(ip, st.x, extra=extra))
        M = np.vstack([a_h[None, :], A, box]) @ T  # constraints M z ≤ r
        r = np.concatenate([[-st.h], b - A @ st.x, np.full(2 * n, radius)])
        scale = np.maximum(np.linalg.norm(M, axis=1), 1e-300)
        out = _solve_qp(M / scale[:, None], r / scale, c)
        if out is None:
            return None
        z, mult = out
        d = _onto_bounds(ip, st.x + T @ z) - st.x
        bad = _violated(ip, st.x + d)
        if not bad:
            return d, float(mult[0] / scale[0]) if mult.size else 0.0
        extra += bad
    return None


def newton_solve(ip, w, x0, /, *, max_iter: int = 4, max_hessians: int = 2,
                 radius_rad: float = TRUST_RAD) -> NewtonResult | None:
    """The inner solution for weights ``w`` (K,) from the warm start ``x0`` (module docstring); None: use SLSQP."""
    st = _State(ip, w, np.asarray(x0, dtype=float))
    T, n_hess, evals, prev, nu = None, 0, 1, np.inf, st.nu()
    for it in range(max_iter + 1):
        if st.feasible and st.kkt <= ip.options.kkt_tol:
            return NewtonResult(st.x, it, evals, float(st.kkt), f"Newton-KKT (SQP, exact Hessian): {it} "
                                f"iterations, {n_hess} Hessians, KKT residual {st.kkt:.1e}")
        if it == max_iter or radius_rad < 1e-9:
            return None
        if T is None or (st.kkt > RECOMPUTE_RATIO * prev and n_hess < max_hessians):
            T, n_hess, evals = _model_hessian(ip, w, st.x, nu), n_hess + 1, evals + st.x.size
        step = _qp_step(ip, st, T, radius_rad)
        if step is None:
            return None
        d, nu_qp = step
        trial = _State(ip, w, st.x + d)
        evals += 1
        rho = 2.0 * max(nu, nu_qp, 0.0)
        if trial.f + rho * max(trial.h, 0.0) < st.f + rho * max(st.h, 0.0) or trial.kkt < st.kkt:
            if it and trial.kkt > 0.5 * st.kkt and not trial.feasible:
                return None  # not converging (fail fast: SLSQP goes on)
            prev, st, nu = st.kkt, trial, nu_qp
        else:  # the model was wrong at this distance
            radius_rad = 0.25 * float(np.abs(d).max())
    return None


def slsqp_then_newton(ip, w, start, /, *, limit: int, fallback: bool):
    """The inner solution (an :class:`~reachlab.inverse.implicit.InnerSolution`) of ``solver="newton"``.

    SLSQP until its KKT residual is ≤ :data:`NEWTON_KKT` (checked after :data:`NEWTON_AFTER`
    iterations, then every :data:`NEWTON_CHUNK`), then :func:`newton_solve` from its point; SLSQP
    goes on where that fails, within ``limit`` iterations in all.  From ~1e-3 and above the
    Newton finish seldom succeeds (benchmarks/bench_inner_solve.py's problems).  ``fallback``: the
    cold retry from the paper's start when the budget ends unconverged, as for ``"slsqp"``.
    """
    runs, x, done = [], start, 0
    while done < limit:
        chunk = min(NEWTON_AFTER if not runs else NEWTON_CHUNK, limit - done)
        res = ip._slsqp(w, x, max_iter=chunk, fallback=False)
        runs.append(res)
        done, x = done + chunk, res.x
        if res.converged:
            break
        if res.kkt_residual <= NEWTON_KKT:
            newton = newton_solve(ip, w, res.x)
            if newton is not None:
                return ip._kkt_point(w, newton.x, _Combined(tuple(runs), newton))
    res = runs[-1]
    if fallback and not res.converged:
        cold = ip._slsqp(w, ip.ctrl.initial_params(), max_iter=limit, fallback=False)
        if cold.converged or cold.kkt_residual < res.kkt_residual:
            runs, res = [*runs, cold], cold
    return ip._kkt_point(w, res.x, _Combined(tuple(runs[:-1]), res))


@dataclass(frozen=True)
class _Combined:
    """The solver summary of SLSQP runs followed by a last solve (Newton-KKT or SLSQP)."""

    runs: tuple
    then: object

    @property
    def converged(self):
        return self.then.converged

    @property
    def iterations(self):
        return sum(r.iterations for r in self.runs) + self.then.iterations

    @property
    def n_evals(self):
        return sum(r.n_evals for r in self.runs) + self.then.n_evals

    @property
    def message(self):
        head = f"SLSQP {sum(r.iterations for r in self.runs)} iterations in {len(self.runs)} runs, then " if self.runs \
            else ""
        return head + self.then.message
