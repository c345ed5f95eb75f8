"""Fitting the weights of a cost mix to a subject's reach (inverse optimal control).

Find w on the simplex (w ≥ 0, Σw = 1) over ``terms`` minimising D(x*(w)) — the
:mod:`~reachlab.inverse.discrepancy` between the constrained simulation with those weights
(:mod:`~reachlab.inverse.implicit`) and the reference, summed over references when several are
fitted jointly (leave-one-target-out).  Each term is normalised by its value Jₖ⁰ at the min
Error solution of that body, target, start posture and duration (computed once per window pass).

Outer searches (:mod:`~reachlab.inverse.outer_search`)
------------------------------------------------------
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
quartered on a rejected one).  Inner solves are warm-started.

Multi-start (``starts``)
------------------------
D(w) has local minima (an inner solve landing on another local solution; mixes near a vertex
whose solution is not unique).  With ``start_grid_step`` the simplex grid of that step is
ranked first (:func:`~reachlab.inverse.outer_search.grid_ranking`), and the Gauss-Newton search
runs from its best ``starts − 1`` points and equal weights (``starts`` in all; ``w0`` replaces
them); the lowest D is kept.  Each search may use ``max_inner_solves``.

Duration (``duration``, :mod:`~reachlab.inverse.timing`)
--------------------------------------------------------
``"window"``: a reference cut at the speed events is compared with its simulation's own
5 %-of-peak-speed window, the simulation lasting the measured movement time over that window's
span; the window starts at the minimum-jerk one, and after each pass it is re-measured on the
fitted simulation and the search re-run from the fitted weights until it agrees (to
:data:`~reachlab.inverse.timing.WINDOW_TOL`, at most :data:`MAX_PASSES` passes).
``"measured"``: the simulation lasts the measured window and is compared whole (before issue 23).

Converged
---------
``converged`` holds when every part of :attr:`WeightFit.failures` is empty: the search ended on
its tolerance, every inner solve at the fit converged, the projected hypergradient (the KKT
residual of min D over the simplex, :func:`~reachlab.inverse.outer_search.simplex_kkt`) is at
most ``kkt_tol``, D is not worse than the best single term of the start grid, and the window
agreed.  The reasons otherwise are in ``failures``.

Units
-----
Weights dimensionless; D as :mod:`reachlab.inverse.discrepancy`; the KKT residual D per unit weight.
"""
from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import partial

import numpy as np

from reachlab.errors import ParameterError
from reachlab.inverse.discrepancy import DiscrepancyWeights
from reachlab.inverse.implicit import HESSIANS
from reachlab.inverse.outer_search import (Objective, gauss_newton_search, grid_ranking, project_simplex,
                                           simplex_grid, simplex_search)
from reachlab.inverse.reference import Reference
from reachlab.inverse.timing import check_duration, first_window, own_window
from reachlab.settings import SimulationSettings
from reachlab.settings.fit import INNER_SOLVERS, KKT_TOL, METHODS
from reachlab.simulation.costspec import cost_of_terms

__all__ = ["WeightFit", "check_terms", "fit_weights", "project_simplex", "simplex_grid"]

#: window passes of a fit at most (:mod:`reachlab.inverse.timing`): measured 1–2 on ground truth
MAX_PASSES = 3
#: D within this (relative) of the best single term counts as not worse
SINGLE_RTOL = 1e-6


@dataclass(frozen=True, eq=False)
class WeightFit:
    """The fitted mix.

    Attributes
    ----------
    terms : the terms fitted.
    weights : ``{term: w}`` on the simplex.
    discrepancy : D at the fitted weights (summed over the references).
    components : per reference ``target`` the RMSEs ``{"angles_rad", "hand_m", "com_m"}``.
    n_inner_solves : inner (constrained) simulations run, the start grid's included.
    converged : ``failures`` is empty (module docstring).
    method, message : how it was found.
    seconds : wall time of the fit.
    simulations : the :class:`~reachlab.simulation.outcome.SimulationResult` at the fitted weights,
        one per reference.
    kkt_residual : the projected hypergradient at the fit (NaN for the ``simplex`` method).
    failures : why the fit is not converged (empty when it is).
    starts : per local search ``(w0, w, D)`` (tuples of weights in ``terms`` order).
    single_terms : ``{term: D}`` at each vertex of the start grid (NaN: not unique or not tried).
    windows : per reference the compared part of its simulation (:class:`~reachlab.inverse.timing.Window`).
    n_passes : window passes run.

    Units
    -----
    D dimensionless; RMSEs in rad and m; kkt_residual D per unit weight; seconds s.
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
    kkt_residual: float = float("nan")
    failures: tuple = ()
    starts: tuple = field(default=(), repr=False)
    single_terms: dict = field(default_factory=dict, repr=False)
    windows: tuple = field(default=(), repr=False)
    n_passes: int = 1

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


def _flat_note(n_flat: int) -> str:
    return (f" ({n_flat} not used: not unique, the mix leaving part of the posture free; see "
            f"InnerProblem.flat_directions)") if n_flat else ""


def _references(reference) -> tuple:
    refs = (reference,) if isinstance(reference, Reference) else tuple(reference) if isinstance(
        reference, Sequence) else ()
    if not refs or not all(isinstance(r, Reference) for r in refs):
        raise ParameterError(f"reference: expected a Reference or a sequence of them, got {reference!r}")
    return refs


def _start_points(ranking, k: int, starts: int, w0) -> list[np.ndarray]:
    """The searches' starts: ``w0`` alone, else the best ``starts − 1`` ranked points and equal weights (distinct;
    one start: the best ranked point, as the single search did before multi-start)."""
    if w0 is not None:
        return [project_simplex(w0)]
    out: list[np.ndarray] = []
    for w in [p[1] for p in ranking[:max(starts - 1, 1)]] + [np.full(k, 1.0 / k)] + [p[1] for p in ranking]:
        if len(out) < starts and not any(np.allclose(w, v, atol=1e-9) for v in out):
            out.append(w)
    return out


def _single_terms(ranking, terms) -> dict:
    out = dict.fromkeys(terms, float("nan"))
    for d, w in ranking:
        if np.isclose(w.max(), 1.0):
            out[terms[int(np.argmax(w))]] = float(d)
    return out


@dataclass
class _Pass:
    """One window pass: its objective and the local searches' ends ``(ok, message, w0, w, D, kkt)``."""

    obj: Objective
    runs: list

    def best(self):
        finite = [r for r in self.runs if np.isfinite(r[4])]
        return min(finite, key=lambda r: r[4]) if finite else (self.runs[-1] if self.runs else None)


def _hypergradient_pass(obj: Objective, points, *, max_solves: int, hessian: str) -> _Pass:
    runs = []
    for w0 in points:
        ok, msg, w, d, kkt = gauss_newton_search(obj, len(obj.terms), max_solves=obj.n_solves + max_solves, w0=w0,
                                                 hessian=hessian)
        runs.append((ok, msg, np.asarray(w0, dtype=float), w, d, kkt))
    return _Pass(obj, runs)


def _failures(run, sims, kkt: float, kkt_tol: float, total: float, single: dict, windows_agree: bool) -> tuple:
    out = []
    if run is not None and not run[0]:
        out.append(f"search: {run[1]}")
    if not all(s.converged for s in sims):
        out.append("an inner solve at the fitted weights did not converge")
    if np.isfinite(kkt) and kkt > kkt_tol:
        out.append(f"projected hypergradient {kkt:.2g} > tolerance {kkt_tol:g}")
    best = min(single, key=lambda t: single[t] if np.isfinite(single[t]) else np.inf, default=None)
    if best is not None and np.isfinite(single[best]) and total > single[best] * (1 + SINGLE_RTOL):
        out.append(f"D {total:.3g} worse than {best} alone ({single[best]:.3g})")
    if not windows_agree:
        out.append(f"the simulated speed window did not settle within {MAX_PASSES} passes")
    return tuple(out)


def _check_choices(*, method: str, hessian: str, inner_solver: str) -> None:
    for name, value, allowed in (("method", method, METHODS), ("hessian", hessian, HESSIANS),
                                 ("inner_solver", inner_solver, INNER_SOLVERS)):
        if value not in allowed:
            raise ParameterError(f"{name}: expected one of {allowed}, got {value!r}")


@dataclass
class _Passes:
    """The window passes of a fit: the last pass's objective, its best local search ``run`` and all ``runs``, the
    simulations at its best point, the windows they were compared over (``used``), and the counts."""

    obj: Objective | None = None
    run: tuple | None = None
    runs: list = field(default_factory=list)
    sims: tuple = ()
    used: tuple = ()
    passes: int = 0
    n_solves: int = 0
    n_flat: int = 0
    agree: bool = False


def _window_passes(make, body, refs, windows, points, warm, duration: str, search: dict) -> _Passes:
    """Search, re-measure the simulations' own windows, and search again (warm-started from the last pass's
    solution) until the windows agree or :data:`MAX_PASSES` passes (module docstring)."""
    out = _Passes()
    while out.passes < MAX_PASSES and not out.agree:
        obj = out.obj = make(windows=windows)
        if warm is not None:  # x is θ_f and excursions in rad: the last pass's (or x0) is a start for this one
            obj.warm = list(warm)
        if search["method"] == "simplex":
            ok, msg = simplex_search(obj, len(obj.terms), grid_step=search["grid_step"],
                                     max_solves=search["max_solves"])
            out.run = (ok, msg, None, obj.best[1], obj.best[0], float("nan"))
            out.runs.append(out.run)
        else:
            p = _hypergradient_pass(obj, points, max_solves=search["max_solves"], hessian=search["hessian"])
            out.run = p.best()
            out.runs += p.runs
        out.passes, out.n_solves, out.n_flat = out.passes + 1, out.n_solves + obj.n_solves, out.n_flat + obj.n_flat
        if obj.best[2] is None:
            break
        out.sims = tuple(ip.result(sol) for ip, sol in zip(obj.inner, obj.best[2][0]))
        own = tuple(own_window(sim, r, duration, body) for sim, r in zip(out.sims, refs))
        out.agree = not any(o.differs(w) for o, w in zip(own, windows))
        out.used, windows, points, warm = windows, own, [obj.best[1]], [sol.x for sol in obj.best[2][0]]
    return out


def fit_weights(body, reference, terms, /, *, settings: SimulationSettings | None = None,
                weights: DiscrepancyWeights = DiscrepancyWeights(), method: str = "hypergradient",
                max_inner_solves: int = 24, grid_step: float = 0.25, w0=None, hessian: str = "gauss_newton",
                starts: int = 1, start_grid_step: float = 0.0, start_max_iter: int = 100,
                kkt_tol: float = KKT_TOL, duration: str = "window", inner_solver: str = "newton",
                x0=None) -> WeightFit:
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
    max_inner_solves : bound on the inner simulations of each local search (over all references).
    grid_step : the simplex grid of the ``"simplex"`` method.
    w0 : the one start of the hypergradient search (default: ``starts`` starts, module docstring).
    hessian : Hessian of the inner Lagrangian in dx*/dw for the ``"hypergradient"`` search:
        ``"gauss_newton"`` (default, one Jacobian evaluation) or ``"exact"`` (finite differences,
        ~0.14 s per step); see :meth:`InnerProblem.hessian`.
    starts, start_grid_step, start_max_iter : the multi-start (module docstring; step 0: no grid,
        the starts are equal weights only).
    kkt_tol : the largest projected hypergradient of a converged fit (D per unit weight).
    duration : ``"window"`` or ``"measured"`` (module docstring).
    inner_solver : ``"newton"`` (default) or ``"slsqp"``: the warm-started inner solves'
        (:meth:`InnerProblem.solve` ``solver``; the start grid's capped solves stay SLSQP's).
    x0 : warm starts of the inner solves of the first window pass, one (n,) parameter vector (or
        None) per reference (default: the paper's start).

    Raises
    ------
    ParameterError
        An unknown term, fewer than two terms, an unknown method or duration, or no reference.

    Units
    -----
    As :class:`WeightFit`.
    """
    t_start = time.perf_counter()
    terms = check_terms(terms)
    _check_choices(method=method, hessian=hessian, inner_solver=inner_solver)
    refs, duration, settings = _references(reference), check_duration(duration), settings or SimulationSettings()
    if x0 is not None and len(x0) != len(refs):
        raise ParameterError(f"x0: expected one warm start per reference ({len(refs)}), got {len(x0)}")
    windows = tuple(first_window(r, duration) for r in refs)
    ranking, n_grid, single = [], 0, dict.fromkeys(terms, float("nan"))
    if method == "hypergradient" and start_grid_step and w0 is None:
        ranking, n_grid = grid_ranking(body, refs, terms, settings=settings, weights=weights, step=start_grid_step,
                                       max_iter=start_max_iter, windows=windows)
        single = _single_terms(ranking, terms)
    points = _start_points(ranking, len(terms), max(int(starts), 1), w0)
    make = partial(Objective, body, refs, terms, settings, weights, solve_kw={"solver": inner_solver})
    search = dict(method=method, grid_step=grid_step, max_solves=max_inner_solves, hessian=hessian)
    ps = _window_passes(make, body, refs, windows, points, None if x0 is None else list(x0), duration, search)
    obj, run, runs, sims, used = ps.obj, ps.run, ps.runs, ps.sims, ps.used
    passes, n_solves, n_flat, agree = ps.passes, ps.n_solves, ps.n_flat, ps.agree
    total, w, best = obj.best
    if best is None:
        raise ParameterError(f"fit: none of the {n_solves} inner solutions tried was unique (the cost mixes "
                             f"left part of the posture free), so no weights are determined by the data")
    sols, parts = best
    kkt = float(run[5]) if run is not None else float("nan")
    failures = _failures(run, sims, kkt, kkt_tol, total, single, agree)
    n_all = n_solves + n_grid
    start = f"{len(runs)} local searches from {n_grid} grid solves; " if n_grid else ""
    return WeightFit(terms=terms, weights=dict(zip(terms, w.tolist())), discrepancy=float(total),
                     components={r.target: p.components() for r, p in zip(refs, parts)},
                     n_inner_solves=n_all, converged=not failures, method=method,
                     message=f"{method}: {start}{run[1]}; {n_all} inner solves, {passes} window pass(es)"
                             f"{_flat_note(n_flat)}",
                     seconds=time.perf_counter() - t_start, simulations=sims, kkt_residual=kkt, failures=failures,
                     starts=tuple((tuple(r[2].tolist()) if r[2] is not None else (), tuple(np.asarray(r[3]).tolist()),
                                   float(r[4])) for r in runs),
                     single_terms=single, windows=used, n_passes=passes)
