"""Fitting the weights of a cost mix to a subject's reach (inverse optimal control).

Find w on the simplex (w ≥ 0, Σw = 1) over ``terms`` minimising D(x*(w)) — the
:mod:`~reachlab.inverse.discrepancy` between the constrained simulation with those weights
(:mod:`~reachlab.inverse.implicit`) and the reference, summed over references when several are
fitted jointly (leave-one-target-out).  Each term is normalised by its value Jₖ⁰ at the min
Error solution of that body, target, start posture and duration (computed once per fit).

Outer searches
--------------
``"simplex"`` (derivative-free baseline): the simplex grid of step ``grid_step`` (vertices and
edges included, so weights exactly 0 are tried), then Nelder–Mead from the best grid point in
the coordinates v ∈ ℝᴷ⁻¹, w = Π(v, 1 − Σv) with Π the Euclidean projection onto the simplex
(edges and vertices stay reachable), within ``max_inner_solves``.

``"hypergradient"``: trust-region Gauss-Newton on the simplex.  D is a sum of block norms
a‖r(x*(w))‖/√count (:meth:`DiscrepancyModel.residuals`); r is linearised in w through
dx*/dw from the inner problem's KKT conditions (:meth:`InnerProblem.sensitivity`, implicit
differentiation, Gauss-Newton Hessian of the Lagrangian by default), the model
Σ a‖r + J δ‖/√count is minimised over the simplex within an ∞-norm radius (SLSQP in K variables,
no inner solves), and the step is kept if the true D falls (radius doubled on a good step,
quartered on a rejected one).  Inner solves are warm-started.  Measured (one body, 3 targets,
3 terms, noise-free): 7–10 inner solves and 4–6 s per target, L1 error < 1e-3; the simplex
baseline needs 27–29 solves and 16–22 s for L1 0.007–0.07.

Units
-----
Weights dimensionless; D as :mod:`reachlab.inverse.discrepancy`.
"""
from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from itertools import product

import numpy as np
from scipy.optimize import minimize

from reachlab.errors import ParameterError
from reachlab.inverse.discrepancy import DiscrepancyModel, DiscrepancyWeights
from reachlab.inverse.implicit import HESSIANS, InnerProblem
from reachlab.inverse.reference import Reference
from reachlab.settings import SimulationSettings
from reachlab.settings.fit import INNER_SOLVERS, METHODS
from reachlab.simulation.costspec import cost_of_terms

#: smoothing of ‖r‖ in the Gauss-Newton model (rad or m): keeps it differentiable at an exact fit
NORM_EPS = 1e-12


@dataclass(frozen=True, eq=False)
class WeightFit:
    """The fitted mix.

    Attributes
    ----------
    terms : the terms fitted.
    weights : ``{term: w}`` on the simplex.
    discrepancy : D at the fitted weights (summed over the references).
    components : per reference ``target`` the RMSEs ``{"angles_rad", "hand_m", "com_m"}``.
    n_inner_solves : inner (constrained) simulations run.
    converged : the outer search met its tolerance and the final inner solves converged.
    method, message : how it was found.
    seconds : wall time of the fit.
    simulations : the :class:`~reachlab.simulation.outcome.SimulationResult` at the fitted weights,
        one per reference.

    Units
    -----
    D dimensionless; RMSEs in rad and m; seconds s.
    """

    terms: tuple
    weights: dict
    discrepancy: float
    components: dict
    n_inner_solves: int
    converged: bool
    method: str
    message: str
    seconds: float = 0.0
    simulations: tuple = field(default=(), repr=False)

    @property
    def simulation(self):
        """The simulation at the fitted weights (the first reference's)."""
        return self.simulations[0]


def check_terms(terms) -> tuple[str, ...]:
    """``terms`` as a tuple of ≥ 2 distinct resolvable term names; a one-line ParameterError otherwise."""
    if isinstance(terms, str):
        terms = [t.strip() for t in terms.split(",") if t.strip()]
    terms = tuple(str(t) for t in terms)
    for t in terms:
        cost_of_terms([t])  # unknown → ParameterError naming it
        if t == "error":
            raise ParameterError("terms: 'error' is the constraint, not a cost term to weight")
    if len(set(terms)) != len(terms):
        raise ParameterError(f"terms: expected distinct terms, got {list(terms)}")
    if len(terms) < 2:
        raise ParameterError(f"terms: nothing to fit with a single term {list(terms)}: give at least two")
    return terms


def project_simplex(v) -> np.ndarray:
    """Euclidean projection of ``v`` onto the probability simplex (Duchi et al. 2008)."""
    v = np.asarray(v, dtype=float)
    u = np.sort(v)[::-1]
    css = np.cumsum(u) - 1.0
    k = np.flatnonzero(u - css / np.arange(1, v.size + 1) > 0)[-1]
    return np.maximum(v - css[k] / (k + 1.0), 0.0)


def simplex_grid(k: int, step: float) -> np.ndarray:
    """All points of the simplex in ℝᵏ with coordinates multiples of ``step`` (1/step an integer)."""
    n = int(round(1.0 / step))
    if n < 1 or abs(n * step - 1.0) > 1e-9:
        raise ParameterError(f"grid_step: expected 1/n for an integer n ≥ 1, got {step!r}")
    pts = [c for c in product(range(n + 1), repeat=k - 1) if sum(c) <= n]
    return np.array([[*c, n - sum(c)] for c in pts], dtype=float) / n


class _Objective:
    """D(w) summed over references, with warm starts and a count of inner solves.

    ``solve_kw``: further keywords of :meth:`InnerProblem.solve` (e.g. ``max_iter``, ``fallback``).
    """

    def __init__(self, body, refs, terms, settings, weights, solve_kw=None, x0=None):
        self.terms, self.n_solves, self.n_flat, self.best = terms, 0, 0, (np.inf, None, None)
        self.solve_kw = dict(solve_kw or {})
        self.inner = [InnerProblem(body, r.target_spec(), terms, settings=settings, q0=r.q0_rad,
                                   duration_s=r.duration_s) for r in refs]
        self.models = [DiscrepancyModel(body, ip.ctrl, r, weights=weights) for ip, r in zip(self.inner, refs)]
        self.warm = list(x0) if x0 is not None else [None] * len(refs)
        self.cache: dict = {}

    def __call__(self, w, *, gradient: bool = False):
        w = project_simplex(w)
        key = (tuple(np.round(w, 12)), gradient)
        if key in self.cache:
            return self.cache[key]
        total, grad, sols, parts = 0.0, np.zeros(w.size), [], []
        for i, (ip, model) in enumerate(zip(self.inner, self.models)):
            sol = ip.solve(dict(zip(self.terms, w)), x0=self.warm[i], polish=False, **self.solve_kw)
            self.n_solves += 1
            self.warm[i] = sol.x
            d, g = model(sol.x, gradient=gradient)
            flat = ip.flat_directions(sol) > 0  # x*(w) not unique: D is the start's, not the weights'
            self.n_flat += flat
            total += np.inf if flat else d.value
            if gradient:
                grad += ip.hypergradient(sol, g)
            sols.append(sol)
            parts.append(d)
        if total < self.best[0]:
            self.best = (total, w, (sols, parts))
        self.cache[key] = (total, grad if gradient else None, sols, parts)
        return self.cache[key]


def grid_start(body, refs, terms, /, *, settings: SimulationSettings, weights: DiscrepancyWeights, step: float,
               max_iter: int, inner_solver: str = "slsqp") -> tuple[np.ndarray | None, int]:
    """The best point of the simplex grid of ``step`` (D summed over ``refs``): ``(w0, inner solves used)``.

    A start for the hypergradient search: D(w) has local minima (an inner solve that lands on
    another local solution), and a coarse derivative-free pass keeps the local search out of
    the poorer ones.  The grid's solves only rank its points, so each stops after ``max_iter``
    SLSQP iterations and is not retried from the paper's start: vertices such as jerk alone
    leave the posture undetermined (the hand path fixes 3 of 36 DoFs), and their solves wander
    along the range bounds to the iteration limit (measured: 2–34 s each at 500 iterations;
    the ranking unchanged at 100 on the ground-truth subjects).  Points whose solution is not
    unique (:meth:`~reachlab.inverse.implicit.InnerProblem.flat_directions`) are not candidates;
    if every point is such, ``w0`` is None (the search then starts from equal weights).
    """
    obj = _Objective(body, refs, terms, settings, weights,
                     solve_kw={"max_iter": max_iter, "fallback": False, "solver": inner_solver})
    for w in simplex_grid(len(terms), step):
        obj(w)
    return obj.best[1], obj.n_solves


def _simplex_search(obj: _Objective, k: int, *, grid_step: float, max_solves: int):
    for w in simplex_grid(k, grid_step):
        obj(w)
    w0 = obj.best[1] if obj.best[1] is not None else np.full(k, 1.0 / k)  # every grid point not unique
    per = len(obj.inner)
    budget = max(max_solves // per - len(obj.cache), 1)
    res = minimize(lambda v: obj(np.append(v, 1.0 - v.sum()))[0], w0[:-1], method="Nelder-Mead",
                   options={"maxfev": budget, "xatol": 1e-3, "fatol": 1e-6,
                            "initial_simplex": _initial_simplex(w0[:-1], grid_step / 2)})
    return res.nfev < budget or res.success, str(res.message)


def _initial_simplex(v0, size):
    pts = [v0] + [v0 + size * np.eye(v0.size)[i] * (-1 if v0[i] + size > 1 else 1) for i in range(v0.size)]
    return np.array(pts)


def _linearise(obj: _Objective, sols, hessian: str):
    """Blocks ``(weight, JᵀJ, Jᵀr, rᵀr, count)`` of D with r linearised in w (J = ∂r/∂x · dx*/dw)."""
    blocks = []
    for ip, model, sol in zip(obj.inner, obj.models, sols):
        dxdw = ip.sensitivity(sol, hessian=hessian)
        for a, r, J, count in model.residuals(sol.x):
            Jw = J @ dxdw
            blocks.append((a, Jw.T @ Jw, Jw.T @ r, float(r @ r), count))
    return blocks


def _model_step(blocks, w, radius: float):
    """argmin over the simplex ∩ {|δ|∞ ≤ radius} of Σ a‖r + Jδ‖/√count: (δ, predicted decrease)."""
    def phi(d):
        val, grad = 0.0, np.zeros(d.size)
        for a, JJ, Jr, rr, count in blocks:
            rms = np.sqrt(max(rr + 2.0 * d @ Jr + d @ JJ @ d, 0.0) / count + NORM_EPS ** 2)
            val += a * rms
            grad += a * (Jr + JJ @ d) / (count * rms)
        return val, grad

    bounds = [(max(0.0, wi - radius) - wi, min(1.0, wi + radius) - wi) for wi in w]
    res = minimize(phi, np.zeros(w.size), jac=True, method="SLSQP", bounds=bounds,
                   constraints=[{"type": "eq", "fun": lambda d: d.sum(), "jac": lambda d: np.ones_like(d)}],
                   options={"maxiter": 200, "ftol": 1e-14})
    d = res.x - res.x.sum() / w.size
    return d, phi(np.zeros(w.size))[0] - phi(d)[0]


def _gauss_newton_search(obj: _Objective, k: int, *, max_solves: int, w0=None, hessian: str = "gauss_newton",
                         xtol: float = 1e-4):
    """Trust-region Gauss-Newton on the simplex: r(x*(w)) linearised through dx*/dw (implicit differentiation)."""
    per = len(obj.inner)
    w = np.full(k, 1.0 / k) if w0 is None else project_simplex(w0)
    d_w, _, sols, _ = obj(w)
    while not np.isfinite(d_w) and obj.n_solves + per <= max_solves:  # a start with flat directions:
        w = 0.5 * w + 0.5 / k                                          # halfway to equal weights
        d_w, _, sols, _ = obj(w)
    radius, steps = 0.5, 0
    while obj.n_solves + per <= max_solves:
        d, predicted = _model_step(_linearise(obj, sols, hessian), w, radius)
        if np.abs(d).max() < xtol or predicted <= 1e-12 * max(d_w, 1e-12):
            return True, f"converged after {steps} Gauss-Newton steps (|δw| {np.abs(d).max():.1e})"
        w_new = project_simplex(w + d)
        d_new, _, sols_new, _ = obj(w_new)
        if d_new < d_w:
            gain = (d_w - d_new) / predicted
            w, d_w, sols, steps = w_new, d_new, sols_new, steps + 1
            radius = min(1.0, 2.0 * np.abs(d).max()) if gain > 0.5 else radius
        else:
            radius = np.abs(d).max() / 4.0
    return False, f"inner-solve budget {max_solves} reached after {steps} Gauss-Newton steps"


def _flat_note(n_flat: int) -> str:
    return (f" ({n_flat} not used: not unique, the mix leaving part of the posture free; see "
            f"InnerProblem.flat_directions)") if n_flat else ""


def fit_weights(body, reference, terms, /, *, settings: SimulationSettings | None = None,
                weights: DiscrepancyWeights = DiscrepancyWeights(), method: str = "hypergradient",
                max_inner_solves: int = 60, grid_step: float = 0.25, w0=None,
                hessian: str = "gauss_newton", inner_solver: str = "newton", x0=None) -> WeightFit:
    """Fit the weights of ``terms`` so that the constrained simulation matches ``reference``.

    Parameters
    ----------
    body : the subject's :class:`~reachlab.body.Body`.
    reference : a :class:`~reachlab.inverse.reference.Reference`, or a sequence of them (fitted
        jointly: D summed).
    terms : ≥ 2 cost-term names (``"power,com,jerk"`` or a list).
    settings : simulation settings (formulation forced to constrained).
    weights : the discrepancy's :class:`DiscrepancyWeights`.
    method : ``"hypergradient"`` or ``"simplex"`` (module docstring).
    max_inner_solves : bound on inner simulations (over all references).
    grid_step : the simplex grid of the ``"simplex"`` method.
    w0 : start of the hypergradient search (default: equal weights).
    hessian : Hessian of the inner Lagrangian in dx*/dw for the ``"hypergradient"`` search:
        ``"gauss_newton"`` (default, one Jacobian evaluation) or ``"exact"`` (finite differences,
        ~1.7 s per step); see :meth:`InnerProblem.hessian`.
    inner_solver : ``"newton"`` (default) or ``"slsqp"``: the warm-started inner solves'
        (:meth:`InnerProblem.solve` ``solver``).
    x0 : warm starts of the inner solves, one (n,) parameter vector (or None) per reference
        (default: the paper's start).

    Raises
    ------
    ParameterError
        An unknown term, fewer than two terms, an unknown method, or no reference.

    Units
    -----
    As :class:`WeightFit`.
    """
    t_start = time.perf_counter()
    terms = check_terms(terms)
    if method not in METHODS:
        raise ParameterError(f"method: expected one of {METHODS}, got {method!r}")
    if hessian not in HESSIANS:
        raise ParameterError(f"hessian: expected one of {HESSIANS}, got {hessian!r}")
    if inner_solver not in INNER_SOLVERS:
        raise ParameterError(f"inner_solver: expected one of {INNER_SOLVERS}, got {inner_solver!r}")
    refs = (reference,) if isinstance(reference, Reference) else tuple(reference) if isinstance(
        reference, Sequence) else ()
    if not refs or not all(isinstance(r, Reference) for r in refs):
        raise ParameterError(f"reference: expected a Reference or a sequence of them, got {reference!r}")
    settings = settings or SimulationSettings()
    if x0 is not None and len(x0) != len(refs):
        raise ParameterError(f"x0: expected one warm start per reference ({len(refs)}), got {len(x0)}")
    obj = _Objective(body, refs, terms, settings, weights, solve_kw={"solver": inner_solver}, x0=x0)
    if method == "simplex":
        ok, msg = _simplex_search(obj, len(terms), grid_step=grid_step, max_solves=max_inner_solves)
    else:
        ok, msg = _gauss_newton_search(obj, len(terms), max_solves=max_inner_solves, w0=w0, hessian=hessian)
    total, w, best = obj.best
    if best is None:
        raise ParameterError(f"fit: none of the {obj.n_solves} inner solutions tried was unique (the cost mixes "
                             f"left part of the posture free), so no weights are determined by the data")
    sols, parts = best
    sims = tuple(ip.result(s) for ip, s in zip(obj.inner, sols))
    converged = ok and all(s.converged for s in sims)
    return WeightFit(terms=terms, weights=dict(zip(terms, w.tolist())), discrepancy=float(total),
                     components={r.target: p.components() for r, p in zip(refs, parts)},
                     n_inner_solves=obj.n_solves, converged=converged, method=method,
                     message=f"{method}: {msg}; {obj.n_solves} inner solves{_flat_note(obj.n_flat)}",
                     seconds=time.perf_counter() - t_start,
                     simulations=sims)
