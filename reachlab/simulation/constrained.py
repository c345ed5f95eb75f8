"""A constrained optimum: min f(x) s.t. ‖e(x)‖ ≤ tol and lower ≤ G x ≤ upper.

The solver knows nothing of bodies or dynamics (as bioptim's optimisers know nothing of the
model): it receives ``objective(x) -> (f, ∇f)``, ``error(x) -> (e, E = ∂e/∂x)`` and linear
inequalities ``lower ≤ G x ≤ upper`` — for a reach, the joint ranges at every 1 ms sample,
~25 000 rows of which only a handful are ever near their bound.

Method
------
SciPy's SLSQP (sequential quadratic programming with a BFGS Hessian) on

- the error bound scaled as c(x) = 1 − ‖e‖²/tol² ≥ 0;
- the linear rows as *envelopes*: when the rows sample ``n_series`` functions on an ordered
  grid (:class:`LinearRows`), one constraint per function and side, min_k (slack at sample
  k) ≥ 0, with the gradient of the minimising row (Danskin).  This is exactly "every row
  holds" — no row is screened away, so nothing has to be checked or exchanged afterwards —
  with 2·n_series constraints instead of 2·m.  Rows with one non-zero are plain bounds;
- a Gauss-Newton restart: if the objective offers ``gauss_newton(x)`` (a PSD Hessian
  approximation), SLSQP starts with the identity until ‖e‖ ≤ ``precondition_at``·tol, then
  restarts in variables z with x = x₁ + L⁻ᵀz, LLᵀ = H_f + μ·2EᵀE/tol² + δI, so its BFGS matrix
  starts from the Gauss-Newton Hessian of the Lagrangian instead of the identity (1.3–2.5× fewer
  iterations on the reaching problems);
- a value-only objective ``objective.value(x) -> f`` (if offered) at SLSQP's line-search trial
  points, the gradient only at accepted points.

Every iterate is tested with :func:`kkt_residual` (independent of SLSQP's own claims) and the
run ends once it is feasible and the residual ≤ ``kkt_tol``.  A run that ends short of that is
restarted (Gauss-Newton preconditioned, SLSQP accuracy ftol²) up to ``max_restarts`` times.
The start need not be feasible.  SLSQP does not report an unreachable error bound (it relaxes
the inconsistent linearisation and goes on), so a run whose constraint violation stops falling
is ended, and a phase-1 problem (min ‖e‖² subject to the rows) decides between a feasible
restart point and ``"infeasible"``.

Units
-----
Those of the callables: f in its own unit, e in m (``error_tol_m``), the rows in theirs (rad
for joint ranges: ``feas_tol`` and ``active_tol`` are then in rad).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import Bounds, minimize

from reachlab.errors import ParameterError
from reachlab.simulation.kkt import Envelope, LinearRows, kkt_residual, split_bounds

METHODS = ("slsqp",)
STOP_REASONS = ("kkt_tolerance", "iteration_limit", "stalled", "infeasible")


@dataclass(frozen=True)
class ConstrainedOptions:
    """Settings of :func:`solve_constrained`.

    Parameters
    ----------
    error_tol_m : bound on ‖e‖ (paper: 2 mm).
    max_iter : SLSQP iterations in total (over restarts and phase 1).
    kkt_tol : bound on the KKT residual of :func:`kkt_residual` for ``"kkt_tolerance"``.
    ftol : SLSQP's precision target on f.
    method : ``"slsqp"`` (the only inner solver).
    feas_tol : largest linear-row violation counted as feasible.
    active_tol : distance to a bound within which a row counts as active (KKT check).
    kkt_floor : the KKT residual is relative to max(‖∇f‖, kkt_floor) (an interior optimum has
        ∇f → 0, so a purely relative residual would never become small there).
    precondition_at : restart with the Gauss-Newton preconditioner once ‖e‖ ≤ this × tol.
    max_restarts : further SLSQP restarts when a run ends short of the KKT tolerance.

    Units
    -----
    error_tol_m in m; feas_tol, active_tol in the rows' unit (rad); kkt_floor in f's unit per
    x's unit; ftol in f's unit; the others dimensionless.
    """

    error_tol_m: float = 0.002
    max_iter: int = 500
    kkt_tol: float = 1e-6
    ftol: float = 1e-12
    method: str = "slsqp"
    feas_tol: float = 1e-10
    active_tol: float = 1e-8
    kkt_floor: float = 1.0
    precondition_at: float = 2.0
    max_restarts: int = 3

    def __post_init__(self):
        for name in ("error_tol_m", "kkt_tol", "ftol", "feas_tol", "active_tol", "kkt_floor", "precondition_at"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value) or value <= 0:
                raise ParameterError(f"{name}: expected a finite number > 0, got {value!r}")
        for name, least in (("max_iter", 1), ("max_restarts", 0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
                raise ParameterError(f"{name}: expected an integer ≥ {least}, got {value!r}")
        if self.method not in METHODS:
            raise ParameterError(f"method: expected one of {METHODS}, got {self.method!r}")


@dataclass(frozen=True, eq=False)
class ConstrainedResult:
    """Outcome of :func:`solve_constrained`.

    Attributes
    ----------
    x : final point (n,).
    weighted_cost : f(x).
    final_error_m : ‖e(x)‖.
    iterations : SLSQP iterations, all runs.
    n_evals : points at which the objective was evaluated (value or value and gradient).
    stop_reason : one of :data:`STOP_REASONS`: ``"kkt_tolerance"`` (feasible and KKT residual
        ≤ kkt_tol), ``"iteration_limit"``, ``"stalled"`` (stopped elsewhere: line-search
        failure, residual too large), ``"infeasible"`` (phase 1 cannot meet the constraints).
    kkt_residual : :func:`kkt_residual` at x.
    error_bound_active : the error bound is active (‖e‖ ≥ tol·(1 − 1e-6)) with μ_e > 0.
    multipliers : ``{"error": μ_e, "linear": (m,) signed}`` (see :func:`kkt_residual`).
    max_violation : largest linear-row violation at x (0 when feasible).
    message : human-readable summary.

    Units
    -----
    As the callables' (module docstring).
    """

    x: np.ndarray
    weighted_cost: float
    final_error_m: float
    iterations: int
    n_evals: int
    stop_reason: str
    kkt_residual: float
    error_bound_active: bool
    multipliers: dict = field(repr=False)
    max_violation: float = 0.0
    message: str = ""

    @property
    def converged(self) -> bool:
        """A KKT point was reached."""
        return self.stop_reason == "kkt_tolerance"


# --------------------------------------------------------------------------------------------
class _Model:
    """The callables, memoised (SLSQP asks for values and gradients separately), with
    c(x) = 1 − ‖e‖²/tol² and the envelope rows; counts objective evaluations."""

    def __init__(self, objective, error, envelope, tol):
        self.objective, self.error, self.env, self.tol = objective, error, envelope, tol
        self.value_fn = getattr(objective, "value", None)
        self.gauss_newton = getattr(objective, "gauss_newton", None)
        self._full, self._value, self._err = (None, None), (None, None), (None, None)
        self.n_evals = 0

    def _key(self, x):
        return np.asarray(x, dtype=float).tobytes()

    def full(self, x):
        key = self._key(x)
        if self._full[0] != key:
            f, g = self.objective(np.array(x, dtype=float))[:2]
            self._full = (key, (float(f), np.asarray(g, dtype=float)))
            self.n_evals += self._value[0] != key
        return self._full[1]

    def f(self, x):
        key = self._key(x)
        if self._full[0] == key or self.value_fn is None:
            return self.full(x)[0]
        if self._value[0] != key:
            self._value = (key, float(self.value_fn(np.array(x, dtype=float))))
            self.n_evals += 1
        return self._value[1]

    def df(self, x):
        return self.full(x)[1]

    def err(self, x):
        key = self._key(x)
        if self._err[0] != key:
            e, E = self.error(np.array(x, dtype=float))
            self._err = (key, (np.asarray(e, dtype=float), np.asarray(E, dtype=float)))
        return self._err[1]

    def norm_e(self, x) -> float:
        return float(np.linalg.norm(self.err(x)[0]))

    def c(self, x):
        e = self.err(x)[0]
        return np.array([1.0 - (e @ e) / self.tol**2])

    def dc(self, x):
        e, E = self.err(x)
        return (-2.0 / self.tol**2) * (E.T @ e)[None, :]

    def phase1(self, x):
        e, E = self.err(x)
        return float(e @ e) / self.tol**2, (2.0 / self.tol**2) * (E.T @ e)

    def hessian(self, x, mu: float):
        """Gauss-Newton Hessian of the Lagrangian f − μ c, regularised to be positive definite."""
        e, E = self.err(x)
        H = np.asarray(self.gauss_newton(np.array(x, dtype=float)), dtype=float)
        H = 0.5 * (H + H.T) + max(mu, 0.0) * (2.0 / self.tol**2) * (E.T @ E)
        delta = 1e-3 * np.trace(H) / H.shape[0]
        return H + (delta if delta > 0 else 1.0) * np.eye(H.shape[0])


# --------------------------------------------------------------------------------------------
class _Runner:
    """SLSQP runs on the model, in x or in preconditioned variables z (x = x_ref + T z)."""

    def __init__(self, model: _Model, lb, ub, opts: ConstrainedOptions):
        self.model, self.lb, self.ub, self.opts = model, lb, ub, opts
        self.iterations = 0
        fl, fu = np.isfinite(lb), np.isfinite(ub)
        n = lb.size
        self.B = np.vstack([np.eye(n)[fl], -np.eye(n)[fu]])  # bounds as rows B x ≥ b (for T ≠ I)
        self.b = np.concatenate([lb[fl], -ub[fu]])

    def _constraints(self, X, T, phase1: bool):
        m = self.model
        cons = [] if phase1 else [{"type": "ineq", "fun": lambda z: m.c(X(z)), "jac": lambda z: m.dc(X(z)) @ T}]
        if m.env.size:
            cons.append({"type": "ineq", "fun": lambda z: m.env.c(X(z)), "jac": lambda z: m.env.dc(X(z)) @ T})
        return cons

    def run(self, x_ref, T=None, *, stop=None, phase1: bool = False, polish: bool = False):
        """One SLSQP run from ``x_ref``; ``stop(x)`` ends it early.  Returns (x, SciPy result).

        SLSQP's accuracy ``acc`` is ftol·min(1, |f(x_ref)|) (relative once |f| < 1), or ftol²
        with ``polish`` (a restart that ends by ``stop``, the iteration limit or a line search
        failure).
        """
        m, n = self.model, x_ref.size
        T_ = np.eye(n) if T is None else T
        X = (lambda z: z) if T is None else (lambda z: x_ref + T @ z)
        cons = self._constraints(X, T_, phase1)
        bounds = None
        if T is None and (np.isfinite(self.lb).any() or np.isfinite(self.ub).any()):
            bounds = Bounds(self.lb, self.ub)
        elif T is not None and self.b.size:
            BT, bz = self.B @ T, self.b - self.B @ x_ref
            cons.append({"type": "ineq", "fun": lambda z: BT @ z - bz, "jac": lambda z: BT})
        fun = (lambda z: m.phase1(X(z))[0]) if phase1 else (lambda z: m.f(X(z)))
        jac = (lambda z: T_.T @ m.phase1(X(z))[1]) if phase1 else (lambda z: T_.T @ m.df(X(z)))

        def callback(z):
            if stop is not None and stop(X(z)):
                raise StopIteration

        f0 = abs(fun(np.zeros(n)) if T is not None else fun(x_ref))
        acc = self.opts.ftol**2 if polish else max(self.opts.ftol * min(1.0, f0), self.opts.ftol**2)
        res = minimize(fun, x_ref.copy() if T is None else np.zeros(n), jac=jac, method="SLSQP", bounds=bounds,
                       constraints=cons, callback=callback,
                       options={"maxiter": max(self.opts.max_iter - self.iterations, 1), "ftol": acc})
        self.iterations += int(res.nit)
        return np.clip(X(res.x), self.lb, self.ub), res


@dataclass
class _State:
    """Where the optimisation ended (private bookkeeping)."""

    x: np.ndarray
    reason: str = "stalled"
    detail: str = ""
    kkt: tuple = (np.inf, {})


def _feasible(model, rows, x, opts) -> bool:
    return model.norm_e(x) <= opts.error_tol_m * (1 + 1e-9) and rows.violation(x) <= opts.feas_tol


def _kkt(model, rows, x, opts):
    e, E = model.err(x)
    return kkt_residual(model.df(x), e, E, rows, x, error_tol=opts.error_tol_m, active_tol=opts.active_tol,
                        floor=opts.kkt_floor)


def _phase1(runner, rows, x, opts):
    """min ‖e‖²/tol² subject to the rows, until ‖e‖ ≤ tol/2: (feasible?, point, message)."""
    m = runner.model
    done = lambda z: m.norm_e(z) <= 0.5 * opts.error_tol_m and rows.violation(z) <= opts.feas_tol  # noqa: E731
    x1, res = runner.run(x, stop=done, phase1=True)
    ok = m.norm_e(x1) <= opts.error_tol_m and rows.violation(x1) <= opts.feas_tol
    return ok, x1, f"phase 1 (min ‖e‖²) reached ‖e‖ = {m.norm_e(x1):.6g}, row violation " \
                   f"{rows.violation(x1):.2g}: {res.message}"


class _Stuck:
    """True once the constraint violation has not fallen by 1 % in ``window`` iterations.

    SLSQP relaxes an inconsistent linearisation and keeps iterating at an infeasible point
    instead of reporting infeasibility; this ends such a run so that phase 1 can decide.
    """

    def __init__(self, model, rows, opts, window: int = 25):
        self.model, self.rows, self.opts, self.window = model, rows, opts, window
        self.best, self.since, self.fired = np.inf, 0, False

    def violation(self, x) -> float:
        return max(self.model.norm_e(x) / self.opts.error_tol_m - 1.0, 0.0) + self.rows.violation(x)

    def __call__(self, x) -> bool:
        v = self.violation(x)
        if v < 0.99 * self.best or v <= 1e-6:
            self.best, self.since = min(v, self.best), 0
        else:
            self.since += 1
        self.fired = self.fired or self.since >= self.window
        return self.fired


def _preconditioner(model, x, mu):
    """T = L⁻ᵀ with LLᵀ the Gauss-Newton Hessian of the Lagrangian at x (None: identity)."""
    if model.gauss_newton is None:
        return None
    try:
        return np.linalg.inv(np.linalg.cholesky(model.hessian(x, mu))).T
    except np.linalg.LinAlgError:  # an indefinite user approximation: plain BFGS restart
        return None


def _optimise(runner: _Runner, rows: LinearRows, x, opts) -> _State:
    """Identity start, Gauss-Newton restart near the error bound, polishing restarts, phase 1."""
    m, st = runner.model, _State(x)
    done = lambda z: _feasible(m, rows, z, opts) and _kkt(m, rows, z, opts)[0] <= opts.kkt_tol  # noqa: E731
    near = lambda z: m.gauss_newton is not None and m.norm_e(z) <= opts.precondition_at * opts.error_tol_m  # noqa: E731
    stuck = _Stuck(m, rows, opts)
    st.x, res = runner.run(x, stop=lambda z: done(z) or near(z) or stuck(z))
    polish = res.status != 99 or stuck.fired  # 99: stopped near the bound — the next run is no restart
    runs_left = opts.max_restarts + (not polish)
    while True:
        st.detail = str(res.message)
        if done(st.x):
            st.reason, st.kkt = "kkt_tolerance", _kkt(m, rows, st.x, opts)
            return st
        if runner.iterations >= opts.max_iter:
            st.reason = "iteration_limit"
            return st
        if polish and (m.norm_e(st.x) > opts.error_tol_m * (1 + 1e-6) or rows.violation(st.x) > 1e-6):
            ok, st.x, st.detail = _phase1(runner, rows, st.x, opts)
            if not ok:
                st.reason = "iteration_limit" if runner.iterations >= opts.max_iter else "infeasible"
                return st
            polish = False             # a fresh start from the phase-1 point
        if runs_left == 0:
            st.reason = "stalled"
            return st
        runs_left -= 1
        mu = float(res.multipliers[0]) if len(res.multipliers) else 0.0
        stuck = _Stuck(m, rows, opts)
        st.x, res = runner.run(st.x, _preconditioner(m, st.x, mu), stop=lambda z: done(z) or stuck(z), polish=polish)
        polish = True


def _result(model, rows, st: _State, runner, opts) -> ConstrainedResult:
    x = st.x
    if not np.isfinite(st.kkt[0]) or st.reason != "kkt_tolerance":
        st.kkt = _kkt(model, rows, x, opts)
    res, mult = st.kkt
    err, viol = model.norm_e(x), rows.violation(x)
    active = bool(mult["error"] > 0 and err >= opts.error_tol_m * (1 - 1e-6))
    msg = (f"{st.reason}: f = {model.f(x):.8g}, ‖e‖ = {err:.6g} (bound {opts.error_tol_m:g}), row violation "
           f"{viol:.2g}, KKT residual {res:.2g} after {runner.iterations} SLSQP iterations ({st.detail})")
    return ConstrainedResult(x=x, weighted_cost=model.f(x), final_error_m=err, iterations=runner.iterations,
                             n_evals=model.n_evals, stop_reason=st.reason, kkt_residual=res,
                             error_bound_active=active, multipliers=mult, max_violation=viol, message=msg)


def solve_constrained(objective, error, linear, x0, /, *, options: ConstrainedOptions = ConstrainedOptions()
                      ) -> ConstrainedResult:
    """Minimise f(x) subject to ‖e(x)‖ ≤ ``options.error_tol_m`` and ``lower ≤ G x ≤ upper``.

    Parameters
    ----------
    objective : ``objective(x) -> (f, ∇f)``.  Optional attributes: ``objective.value(x) -> f``
        (cheaper, used at line-search trial points) and ``objective.gauss_newton(x) -> H``
        ((n, n) positive semi-definite Hessian approximation, used to precondition).
    error : ``error(x) -> (e, E)``, e (p,) and E = ∂e/∂x (p, n).
    linear : ``(G, lower, upper)``, a :class:`LinearRows` (with ``n_series`` for sampled
        constraints), or None.
    x0 : (n,) start; need not be feasible (it is clipped to the single-variable bounds).
    options : :class:`ConstrainedOptions`.

    Returns
    -------
    :class:`ConstrainedResult`; ``stop_reason == "kkt_tolerance"`` only if the final point is
    feasible (‖e‖ ≤ tol·(1 + 1e-9), every row within ``feas_tol``) and its
    :func:`kkt_residual` ≤ ``kkt_tol``.  An objective with ∇f ≡ 0 returns the first feasible
    point found (x0 itself if feasible).

    Units
    -----
    Those of the callables; ``error_tol_m`` in e's unit (m).
    """
    x = np.array(x0, dtype=float).ravel()
    if not np.all(np.isfinite(x)):
        raise ParameterError(f"x0: expected a finite vector, got non-finite values at indices "
                             f"{np.flatnonzero(~np.isfinite(x))[:5].tolist()}")
    if not isinstance(options, ConstrainedOptions):
        raise ParameterError(f"options: expected ConstrainedOptions, got {type(options).__name__}")
    rows = LinearRows.create(linear, x.size)
    lb, ub, general = split_bounds(rows)
    model = _Model(objective, error, Envelope(rows, general), options.error_tol_m)
    runner = _Runner(model, lb, ub, options)
    state = _optimise(runner, rows, np.clip(x, lb, ub), options)
    return _result(model, rows, state, runner, options)
