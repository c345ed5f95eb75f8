"""``simulate``: one predictive simulation of a reach (paper, Methods).

Two formulations, both stated methods with a defined answer:

- ``paper`` — Eq. 2, C = e_fᵀe_f·[1 + Σλ₀ₖJₖ], minimised by Levenberg-Marquardt with the
  paper's σI damping (Eq. 7; ``damping="marquardt"`` uses diag(JᵀJ)), stopped as the paper
  states: final error ≤ 2 mm, parameter step ≤ 1e-6 or relative cost change ≤ 1e-6.  The result
  is where that descent path first meets the 2 mm ball, so it depends on the path — reachlab
  measures how much (``starts``).
- ``constrained`` — min Σλ₀ₖJₖ subject to ‖e_f‖ ≤ 2 mm and the Table 1 ranges at every 1 ms
  sample, solved by SLSQP with analytic gradients to a KKT point (residual reported).  With no
  physiological term (min Error) there is nothing to minimise under the bound, so min Error is
  min ‖e_f‖² by Levenberg-Marquardt in both formulations.

Start 0 is the paper's start (θ_f = θ₀, higher coefficients zero); start ``k`` ≥ 1 adds
N(0, start_noise_rad²) to every parameter (seeded by ``(seed, k)``) and projects onto the ranges.

The optimiser works on Gauss-Legendre nodes (analytic Jacobian) or on the 1 ms grid (finite
differences, the paper's method); every reported trajectory and metric is computed on the fixed
1 ms grid by the *same* :func:`reachlab.inverse_dynamics` and
:func:`reachlab.signals.metrics.movement_metrics` as the experimental trials (onset = 0, contact = t_f).

Units
-----
SI inside; ``final_error_mm``, ``com_*_mm`` in mm as their names say.
"""
from __future__ import annotations

import dataclasses
import time

import numpy as np

from reachlab.body.targets import check_target, movement_duration_s, target_position
from reachlab.errors import ParameterError, check_finite_array
from reachlab.settings import SimulationSettings
from reachlab.simulation.constrained import ConstrainedOptions, solve_constrained
from reachlab.simulation.constraints import RangeProjector
from reachlab.simulation.controller import PolynomialController
from reachlab.simulation.costs import paper_lambda0
from reachlab.simulation.optimiser import LMOptions, levenberg_marquardt
from reachlab.simulation.outcome import SimulationResult, SolverOutcome, final_trajectory, min_jerk_result
from reachlab.simulation.costspec import ReferenceMotion, check_terms, lambda0_rules, parse_strategy
from reachlab.simulation.problem import (
    Problem,
    analytic_model,
    constrained_callables,
    fd_model,
    hand_error,
    unweighted_terms,
)
from reachlab.simulation.quadrature import gauss_legendre, uniform
from reachlab.simulation.threads import one_blas_thread
from reachlab.simulation.tiebreak import tie_break
from reachlab.simulation.uniqueness import assess


def _lambda0(rules, target, rule_values):
    """λ₀ per term from its rule (:attr:`CostSpec.lambda0`): 'paper', 'rule'/'auto' or a number."""
    out = {}
    for name, value in rules:
        if isinstance(value, float):
            out[name] = value
        elif value == "paper" and paper_lambda0(name, target) is not None:
            out[name] = paper_lambda0(name, target)
        else:  # 'rule', 'auto', or 'paper' for a term the paper gives no value for
            out[name] = 1.0 / max(rule_values()[name], 1e-300)
        if not (np.isfinite(out[name]) and out[name] >= 0):
            raise ParameterError(f"lambda0[{name!r}]: expected a finite number ≥ 0, got {out[name]!r}")
    return out


def start_parameters(controller, projector, settings: SimulationSettings, start: int) -> np.ndarray:
    """Start ``start``'s parameters: the paper's start (0) or a seeded perturbation of it, projected."""
    x0 = controller.initial_params()
    if start == 0:
        return x0
    rng = np.random.default_rng([settings.seed, start])
    return projector.project(x0 + rng.normal(0.0, settings.start_noise_rad, x0.size))


def _solve_lm(problem, projector, x0, settings) -> SolverOutcome:
    """The paper formulation (or min ‖e_f‖² when there is no term) by Levenberg-Marquardt."""
    opts = LMOptions(xtol=settings.xtol, ftol=settings.ftol, max_iter=settings.max_iter, damping=settings.damping,
                     mu0=settings.mu0)
    tol = settings.error_tol_m
    done = lambda x: np.linalg.norm(hand_error(problem, x)[0]) <= tol  # noqa: E731
    if settings.jacobian == "fd":
        model = fd_model(problem, grid=uniform(problem.controller.duration_s, settings.dt_s))
    else:
        model = analytic_model(problem)
    res = levenberg_marquardt(model, x0, project=projector.project, bounds=projector.bounds, done=done,
                              options=opts)
    return SolverOutcome(res.x, res.iterations, res.n_evals, res.stop_reason, res.reason)


def _solve_constrained(problem, projector, x0, settings) -> SolverOutcome:
    """min Σλ₀J s.t. ‖e_f‖ ≤ tol and ranges at every sample (SLSQP, KKT residual reported)."""
    objective, error, linear = constrained_callables(problem, projector)
    opts = ConstrainedOptions(error_tol_m=settings.error_tol_m, max_iter=settings.max_iter,
                              kkt_tol=settings.kkt_tol)
    res = solve_constrained(objective, error, linear, x0, options=opts)
    return SolverOutcome(res.x, res.iterations, res.n_evals, res.stop_reason, res.message,
                         kkt_residual=res.kkt_residual, error_bound_active=res.error_bound_active)


def _tie_break(problem, projector, outcome, settings) -> SolverOutcome:
    """The constrained formulation's answer made unique by ``settings.tie_break`` when it is not.

    Only a converged constrained optimum with flat directions is tie-broken
    (:mod:`reachlab.simulation.tiebreak`); the paper formulation's answer is defined by its
    descent path, and a unique optimum needs no tie-break.
    """
    if (settings.tie_break == "none" or settings.formulation != "constrained"
            or outcome.stop_reason in ("iteration_limit", "stalled", "infeasible")
            or assess(problem, projector, outcome.x).unique):
        return outcome
    tb = tie_break(problem, projector, outcome.x, kind=settings.tie_break, error_tol_m=settings.error_tol_m,
                   kkt_tol=settings.kkt_tol, max_iter=settings.max_iter)
    stop = "kkt_tolerance" if tb.converged else "stalled"
    return SolverOutcome(tb.x, outcome.iterations + tb.iterations, outcome.n_evals + tb.n_evals, stop,
                         f"{outcome.reason}; then {tb.message}", kkt_residual=tb.kkt_residual,
                         error_bound_active=outcome.error_bound_active, tie_break=settings.tie_break)


def untied(settings: SimulationSettings) -> SimulationSettings:
    """``settings`` without a tie-break: the paper's rule λ₀ = 1/J and the fit's normalisers Jₖ⁰ are
    taken at min Error *as the paper solved it* (Levenberg-Marquardt from start 0), the same in
    both formulations and whatever the tie-break."""
    return dataclasses.replace(settings, tie_break="none")


def _settings(settings, overrides) -> SimulationSettings:
    settings = SimulationSettings() if settings is None else settings
    if not isinstance(settings, SimulationSettings):
        raise ParameterError(f"settings: expected a reachlab.settings.SimulationSettings, got "
                             f"{type(settings).__name__}")
    known = {f.name for f in dataclasses.fields(SimulationSettings)}
    unknown = sorted(set(overrides) - known)
    if unknown:
        raise ParameterError(f"simulate: unknown settings {unknown}; expected among {sorted(known)}")
    return dataclasses.replace(settings, **overrides) if overrides else settings


def _target(body, target, settings, duration_s):
    if isinstance(target, str):
        name = check_target(target)
        pos = target_position(body, target, plane=settings.target_plane)
        return name, pos, movement_duration_s(target) if duration_s is None else float(duration_s)
    pos = check_finite_array("target", target, shape=(3,))
    if duration_s is None:
        raise ParameterError("duration_s: required when target is a position")
    return "custom", pos, float(duration_s)


def simulate(body, target="high", cost="power+com", *, settings: SimulationSettings | None = None,
             initial_posture=None, start: int = 0, duration_s: float | None = None, x0=None,
             **overrides) -> SimulationResult:
    """Simulate a reach of ``body`` to ``target`` minimising ``cost``.

    Parameters
    ----------
    body : :class:`reachlab.body.Body`.
    target : ``"high"``, ``"middle"`` or ``"low"`` — or a (3,) position in m (then give
        ``duration_s``).
    cost : strategy (``error``, ``power``, ``com``, ``power+com``), a ``+``-joined list of terms
        (built-in, entry point, ``file.py:Name``, ``module:Name``), a
        :class:`~reachlab.simulation.costspec.CostSpec`, term objects, or the
        :class:`~reachlab.simulation.costspec.ReferenceMotion` ``MIN_JERK_MOTION`` (closed form).
    settings : :class:`reachlab.settings.SimulationSettings` (default: the defaults); any of its
        fields may also be given as a keyword (``formulation="constrained"``, ``lambda0="rule"``,
        ``damping="marquardt"`` …), overriding it.
    initial_posture : (36,) rad (default: neutral, zeros).
    start : 0 = the paper's start; k ≥ 1 a seeded perturbation of it (see module docstring).
    x0 : (n_params,) parameters to start the optimiser from instead (a warm start, e.g. the
        solution at nearby weights), projected onto the ranges; ``start`` is then only recorded.

    Examples
    --------
    >>> import reachlab as rl
    >>> body = rl.build_body(rl.Subject(mass_kg=68.59, height_m=1.6912, sex="mixed"))
    >>> res = rl.simulate(body, target="high", cost="power+com")
    >>> res.converged, res.cost, res.metrics["final_error_mm"] < 2.0
    (True, 'power+com', True)

    Units
    -----
    SI; see :class:`~reachlab.simulation.outcome.SimulationResult`.
    """
    t_cpu = time.process_time()
    settings = _settings(settings, overrides)
    if isinstance(start, bool) or not isinstance(start, (int, np.integer)) or start < 0:
        raise ParameterError(f"start: expected an integer ≥ 0, got {start!r}")
    name, pos, duration = _target(body, target, settings, duration_s)
    q0 = np.zeros(body.n_dof) if initial_posture is None else check_finite_array(
        "initial_posture", initial_posture, shape=(body.n_dof,))
    if isinstance(cost, ReferenceMotion):
        return min_jerk_result(body, target=name, position=pos, q0=q0, duration_s=duration, settings=settings,
                               cpu_s=time.process_time() - t_cpu)
    if isinstance(cost, (list, tuple)):
        cost_name, terms = check_terms(cost)
        rules = lambda0_rules([t.name for t in terms], settings.lambda0)
    else:
        spec = parse_strategy(cost, lambda0=settings.lambda0)
        cost_name, terms, rules = spec.name, spec.objects(), spec.lambda0
    ctrl = PolynomialController(duration, q0, settings.order)

    def rule_values():  # J of every term at the min Error solution (start 0, as solved: no tie-break), 1 ms grid
        base = simulate(body, target if name != "custom" else pos, "error", settings=untied(settings),
                        initial_posture=q0, duration_s=duration)
        return unweighted_terms(body, ctrl, pos, terms, base.x, dt_s=settings.dt_s)

    lam = _lambda0(rules, name, rule_values)
    problem = Problem.create(body, ctrl, pos, terms, [lam[t.name] for t in terms],
                             gauss_legendre(duration, settings.n_nodes))
    projector = RangeProjector(ctrl, body.lower, body.upper, uniform(duration, settings.dt_s).t)
    x0 = start_parameters(ctrl, projector, settings, int(start)) if x0 is None else projector.project(
        check_finite_array("x0", x0, shape=(ctrl.n_params,)))
    solve = _solve_constrained if settings.formulation == "constrained" and terms else _solve_lm
    # small matrices: the solve, the tie-break and the 1 ms evaluation (its uniqueness test) run on
    # one BLAS thread (:mod:`~reachlab.simulation.threads`)
    with one_blas_thread():
        outcome = solve(problem, projector, x0, settings)
        outcome = _tie_break(problem, projector, outcome, settings)
        return final_trajectory(problem, projector, outcome, target=name, cost=cost_name, settings=settings,
                                lambda0=lam, start=int(start), t_cpu=t_cpu)
