"""The outer searches of a weight fit over the simplex: D(w), its Gauss-Newton model, the KKT residual.

:class:`Objective` is D(w) summed over references (warm-started inner solves, a cache, a count
of inner solves, the best point seen); ``simplex_search`` (grid + Nelder–Mead, derivative-free)
and ``gauss_newton_search`` (trust-region Gauss-Newton through dx*/dw) are the searches
:func:`reachlab.inverse.weight_fit.fit_weights` runs; :func:`simplex_kkt` is the optimality
condition of min D over the simplex that a fit reports.

Optimality on the simplex
-------------------------
w minimises D over {w ≥ 0, Σw = 1} only if (KKT) some μ has gₖ = μ where wₖ > 0 and gₖ ≥ μ where
wₖ = 0, g = dD/dw the hypergradient.  :func:`simplex_kkt` returns the largest violation
max(|gₖ − μ| on the support, (μ − gₖ)⁺ off it), μ the mean of g on the support: D per unit weight,
0 exactly at a KKT point (weights below :data:`SUPPORT_TOL` count as at their bound).  g is the
Gauss-Newton model's gradient at δ = 0 (dx*/dw with the Gauss-Newton Hessian of the inner
Lagrangian, a few % off the exact one: :mod:`reachlab.inverse.implicit`).  Where x*(w) has a kink
(the inner active set changes at w, :mod:`reachlab.inverse.implicit`) D is only directionally
differentiable and this one-sided gradient can be large at a minimum: such a fit is reported not
converged although its weights may be right (measured on ground truth: the residual 0.0005–0.02 at
most converged units, 20–46 at two of 17 units whose L1 was 0.02).

Units
-----
Weights dimensionless; D as :mod:`reachlab.inverse.discrepancy`; the KKT residual D per unit weight.
"""
from __future__ import annotations

from itertools import product

import numpy as np
from scipy.optimize import minimize

from reachlab.errors import ParameterError
from reachlab.inverse.discrepancy import DiscrepancyModel
from reachlab.inverse.implicit import InnerProblem
from reachlab.inverse.timing import WHOLE

#: smoothing of ‖r‖ in the Gauss-Newton model (rad or m): keeps it differentiable at an exact fit
NORM_EPS = 1e-12
#: a weight above this is on the support in :func:`simplex_kkt`.  Not 0: the Gauss-Newton search stops at
#: |δw| < 1e-4, so a weight it drives to the bound can end a few 1e-4 short of it (measured: w_jerk 1e-4 … 2e-4 on
#: ground truth with w_jerk = 0), and the equality gₖ = μ of an interior weight would then be demanded of it
SUPPORT_TOL = 1e-3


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


class Objective:
    """D(w) summed over references, with warm starts and a count of inner solves.

    ``windows``: per reference the part of its simulation compared (:class:`~reachlab.inverse.timing.Window`;
    default the whole), the simulation lasting ``window.duration_s(reference duration)``.
    ``solve_kw``: further keywords of :meth:`InnerProblem.solve` (e.g. ``max_iter``, ``fallback``).
    """

    def __init__(self, body, refs, terms, settings, weights, solve_kw=None, windows=None):
        self.terms, self.n_solves, self.n_flat, self.best = terms, 0, 0, (np.inf, None, None)
        self.solve_kw = dict(solve_kw or {})
        self.windows = tuple(windows) if windows is not None else (WHOLE,) * len(refs)
        self.inner = [InnerProblem(body, r.target_spec(), terms, settings=settings, q0=r.q0_rad,
                                   duration_s=win.duration_s(r.duration_s)) for r, win in zip(refs, self.windows)]
        self.models = [DiscrepancyModel(body, ip.ctrl, r, weights=weights, window=win)
                       for ip, r, win in zip(self.inner, refs, self.windows)]
        self.warm = [None] * len(refs)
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

    def ranked(self) -> list[tuple[float, np.ndarray]]:
        """The points evaluated so far, ``(D, w)`` best first, those with a solution not unique left out."""
        pts = {k[0]: v[0] for k, v in self.cache.items()}
        return sorted(((d, np.array(w)) for w, d in pts.items() if np.isfinite(d)), key=lambda p: p[0])


def grid_ranking(body, refs, terms, /, *, settings, weights, step: float, max_iter: int,
                 windows=None) -> tuple[list[tuple[float, np.ndarray]], int]:
    """The points of the simplex grid of ``step`` ranked by D (summed over ``refs``): ``([(D, w), …], inner solves)``.

    A start for the hypergradient search: D(w) has local minima (an inner solve that lands on
    another local solution), and a coarse derivative-free pass keeps the local search out of
    the poorer ones.  The grid's solves only rank its points, so each stops after ``max_iter``
    SLSQP iterations and is not retried from the paper's start: vertices such as jerk alone
    leave the posture undetermined (the hand path fixes 3 of 36 DoFs), and their solves wander
    along the range bounds to the iteration limit (measured: 2–34 s each at 500 iterations;
    the ranking unchanged at 100 on the ground-truth subjects).  Points whose solution is not
    unique (:meth:`~reachlab.inverse.implicit.InnerProblem.flat_directions`) are not ranked.
    """
    obj = Objective(body, refs, terms, settings, weights, solve_kw={"max_iter": max_iter, "fallback": False},
                    windows=windows)
    for w in simplex_grid(len(terms), step):
        obj(w)
    return obj.ranked(), obj.n_solves


def simplex_search(obj: Objective, k: int, *, grid_step: float, max_solves: int):
    """The derivative-free baseline: the grid of ``grid_step``, then Nelder–Mead from its best point: ``(ok, message)``."""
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


def linearise(obj: Objective, sols, hessian: str):
    """Blocks ``(weight, JᵀJ, Jᵀr, rᵀr, count)`` of D with r linearised in w (J = ∂r/∂x · dx*/dw)."""
    blocks = []
    for ip, model, sol in zip(obj.inner, obj.models, sols):
        dxdw = ip.sensitivity(sol, hessian=hessian)
        for a, r, J, count in model.residuals(sol.x):
            Jw = J @ dxdw
            blocks.append((a, Jw.T @ Jw, Jw.T @ r, float(r @ r), count))
    return blocks


def model_step(blocks, w, radius: float):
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


def gauss_newton_search(obj: Objective, k: int, *, max_solves: int, w0=None, hessian: str = "gauss_newton",
                        xtol: float = 1e-4):
    """Trust-region Gauss-Newton on the simplex: r(x*(w)) linearised through dx*/dw (implicit differentiation).

    Returns ``(ok, message, w, D(w), kkt)``: where the search ended and :func:`simplex_kkt` there
    (NaN when it ended on a point whose solution is not unique).
    """
    per = len(obj.inner)
    w = np.full(k, 1.0 / k) if w0 is None else project_simplex(w0)
    d_w, _, sols, _ = obj(w)
    while not np.isfinite(d_w) and obj.n_solves + per <= max_solves:  # a start with flat directions:
        w = 0.5 * w + 0.5 / k                                          # halfway to equal weights
        d_w, _, sols, _ = obj(w)
    radius, steps, blocks = 0.5, 0, None
    while np.isfinite(d_w) and obj.n_solves + per <= max_solves:
        blocks = linearise(obj, sols, hessian)
        d, predicted = model_step(blocks, w, radius)
        if np.abs(d).max() < xtol or predicted <= 1e-12 * max(d_w, 1e-12):
            return (True, f"converged after {steps} Gauss-Newton steps (|δw| {np.abs(d).max():.1e})", w, d_w,
                    simplex_kkt(w, model_gradient(blocks, w.size)))
        w_new = project_simplex(w + d)
        d_new, _, sols_new, _ = obj(w_new)
        blocks = None
        if d_new < d_w:
            gain = (d_w - d_new) / predicted
            w, d_w, sols, steps = w_new, d_new, sols_new, steps + 1
            radius = min(1.0, 2.0 * np.abs(d).max()) if gain > 0.5 else radius
        else:
            radius = np.abs(d).max() / 4.0
    if not np.isfinite(d_w):
        return False, f"no unique inner solution reached within {max_solves} inner solves", w, d_w, np.nan
    kkt = simplex_kkt(w, model_gradient(blocks if blocks is not None else linearise(obj, sols, hessian), w.size))
    return False, f"inner-solve budget {max_solves} reached after {steps} Gauss-Newton steps", w, d_w, kkt


def model_gradient(blocks, k: int) -> np.ndarray:
    """dD/dw (K,) of the Gauss-Newton model at δ = 0: Σ a Jᵀr / (count ‖r‖/√count)."""
    g = np.zeros(k)
    for a, _, Jr, rr, count in blocks:
        g += a * Jr / (count * np.sqrt(rr / count + NORM_EPS ** 2))
    return g


def simplex_kkt(w, g, *, support_tol: float = SUPPORT_TOL) -> float:
    """The largest violation of the KKT conditions of min D over the simplex at ``w`` with gradient ``g``
    (module docstring): 0 at a KKT point, in D per unit weight."""
    w, g = np.asarray(w, dtype=float), np.asarray(g, dtype=float)
    on = w > support_tol
    mu = float(g[on].mean()) if on.any() else float(g.min())
    return float(max(np.abs(g[on] - mu).max(initial=0.0), np.maximum(mu - g[~on], 0.0).max(initial=0.0)))
