"""Turning an optimiser run into a :class:`SimulationResult` on the 1 ms grid.

Trajectories come from the controller (analytic θ, θ̇, θ̈), then the shared
:func:`reachlab.inverse_dynamics`; hand velocity, acceleration and jerk are local-polynomial
derivatives of the hand position on the 1 ms grid (:func:`reachlab.differentiate`); metrics
come from :func:`reachlab.signals.metrics.movement_metrics` with onset = 0 and contact = t_f.

Units
-----
SI; mm only in the ``*_mm`` metrics.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from reachlab.body.forward_kinematics import landmark_positions
from reachlab.dynamics.inverse import InverseDynamicsResult, inverse_dynamics
from reachlab.signals.metrics import movement_metrics
from reachlab.signals.smoothing import differentiate
from reachlab.simulation.constrained import STOP_REASONS as CONSTRAINED_STOPS
from reachlab.simulation.controller import S_COEFFS
from reachlab.simulation.optimiser import STOP_REASONS as LM_STOPS
from reachlab.simulation.problem import evaluate_terms
from reachlab.simulation.quadrature import uniform
from reachlab.simulation.uniqueness import assess
from reachlab.trajectory.schema import trajectory_table
from reachlab.units import MM_PER_M
from reachlab.vocabulary import METRIC_NAMES, MIN_JERK

METRICS_COLUMNS = ("target", "cost", "formulation", "converged", "stop_reason", "iterations", "final_error_mm",
                   "total_power_sq_J2", "final_com_sq_m2", "com_ap_mm", "com_ml_mm", "total_energy_J",
                   "weighted_cost", "kkt_residual", "error_bound_active", "p6_norm", "n_flat", "unique", "tie_break", "cpu_s")
#: optimiser stops that never count as converged
NOT_CONVERGED_STOPS = ("iteration_limit", "stalled", "infeasible")
#: every stop reason either solver reports
STOP_REASONS = tuple(dict.fromkeys(LM_STOPS + CONSTRAINED_STOPS))


@dataclass(frozen=True, eq=False)
class SolverOutcome:
    """Where an optimiser stopped and why (``stop_reason`` from :data:`STOP_REASONS`)."""

    x: np.ndarray
    iterations: int
    n_evals: int
    stop_reason: str
    reason: str
    kkt_residual: float | None = None        # constrained formulation only
    error_bound_active: bool | None = None   # constrained formulation only
    tie_break: str = "none"                  # the tie-break that chose x among the minimisers


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """One simulation: status, parameters, 1 ms trajectories and metrics.

    ``metrics`` holds every :data:`METRICS_COLUMNS` quantity that is not an attribute, with
    ``weighted_cost`` = Σλ₀ₖJₖ on the 1 ms grid, ``kkt_residual`` and ``error_bound_active``
    (constrained formulation; None otherwise), ``n_flat`` (flat directions of the reduced Hessian
    at x, :func:`reachlab.simulation.uniqueness.assess`) and ``unique`` (``n_flat == 0``: the
    answer is locally a property of the question; else the posture — and every quantity not fixed
    by the cost, such as power² and energy under min COM — depends on the start), and
    ``tie_break``: ``"none"``, or the stated criterion that chose x among the minimisers
    (:mod:`reachlab.simulation.tiebreak`; ``unique`` still describes the stated cost).
    """

    target: str
    cost: str
    formulation: str
    jacobian: str
    converged: bool
    stop_reason: str
    message: str
    iterations: int
    n_evals: int
    cpu_s: float
    x: np.ndarray
    controller: object
    lambda0: dict
    cost_terms: dict
    metrics: dict
    trajectory: pd.DataFrame = field(repr=False)
    settings: object = None
    start: int = 0

    @property
    def unique(self) -> bool:
        """No flat direction of the reduced Hessian at x (see the class docstring)."""
        return bool(self.metrics.get("unique", True))

    @property
    def n_flat(self) -> int:
        """Flat directions of the reduced Hessian at x (0: locally unique)."""
        return int(self.metrics.get("n_flat", 0))

    def row(self) -> dict:
        """The ``metrics.csv`` row of this run (columns :data:`METRICS_COLUMNS`)."""
        return {c: getattr(self, c) if hasattr(self, c) else self.metrics[c] for c in METRICS_COLUMNS}

    def __repr__(self) -> str:
        """Status, solver effort and the paper's metrics in a few lines (arrays only by their size).

        Units
        -----
        As the metric names say: mm, J, J², m², s.
        """
        m = self.metrics
        num = lambda k: f"{float(m[k]):.4g}" if isinstance(m.get(k), (int, float, np.number)) else "n/a"  # noqa: E731
        start = f", start {self.start}" if self.start else ""
        status = "converged" if self.converged else "NOT converged"
        lam = ", ".join(f"{k}={v:.3g}" for k, v in self.lambda0.items()) or "none"
        message = " ".join(str(self.message).split())
        effort = (f"after {self.iterations} iterations, {self.n_evals} evaluations" if self.n_evals
                  else "without optimisation")
        return "\n".join([
            f"SimulationResult: {self.target} target, cost {self.cost!r} ({self.formulation} formulation{start}): "
            f"{status} {effort}, {self.cpu_s:.2f} s CPU",
            f"  final error {num('final_error_mm')} mm; COM AP {num('com_ap_mm')} mm, ML {num('com_ml_mm')} mm; "
            f"energy {num('total_energy_J')} J; power² {num('total_power_sq_J2')} J²; "
            f"movement time {num('movement_time_s')} s",
            f"  λ₀: {lam}; {np.size(self.x)} parameters (.x); trajectory {self.trajectory.shape[0]} samples × "
            f"{self.trajectory.shape[1]} columns (.trajectory)",
            f"  {message[:157] + '...' if len(message) > 160 else message}",
        ])

    def _repr_html_(self) -> str:
        """The summary (as :meth:`__repr__`) and the :meth:`row` of metrics as a one-row table (Jupyter)."""
        lines = [s.strip().replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
                 for s in repr(self).splitlines()]
        return (f"<p><b>{lines[0]}</b><br>{'<br>'.join(lines[1:])}</p>"
                + pd.DataFrame([self.row()]).to_html(index=False, na_rep=""))


#: relative slack on the error bound: the reported error (vectorised forward kinematics on the 1 ms grid)
#: and the optimiser's (Pinocchio's frame placement) agree to round-off, not to the last bit
ERROR_BOUND_SLACK = 1e-6


def _status(outcome, err_m, violation, tol_m):
    tol_m = tol_m * (1.0 + ERROR_BOUND_SLACK)
    ok = err_m <= tol_m and violation <= 1e-9 and outcome.stop_reason not in NOT_CONVERGED_STOPS
    head = f"final error {err_m * MM_PER_M:.3f} mm"
    if ok:
        return True, f"converged: {head} ≤ {tol_m * MM_PER_M:g} mm (stop: {outcome.stop_reason}; {outcome.reason})"
    why = [f"{head} > {tol_m * MM_PER_M:g} mm"] if err_m > tol_m else []
    if violation > 1e-9:
        why.append(f"joint range violated by {np.rad2deg(violation):.3g} deg")
    if outcome.stop_reason in NOT_CONVERGED_STOPS:
        why.append(f"optimiser stopped on {outcome.stop_reason}")
    return False, "not converged: " + "; ".join(why) + f" ({outcome.reason})"


def _solution_metrics(problem, projector, outcome, grid, lam, known) -> tuple[dict, dict]:
    """Cost-term values on the 1 ms grid (from the trajectory's ``known`` values) and the solver-derived metrics."""
    terms = evaluate_terms(problem, outcome.x, grid, known=known) if problem.terms else {}
    flat = assess(problem, projector, outcome.x)
    extra = {"n_flat": flat.n_flat, "unique": flat.unique, "flat_min_ratio": flat.min_ratio,
             "p6_norm": float(np.linalg.norm(problem.controller.paper_coefficients(outcome.x)[0])),
             "range_violation_rad": projector.violation(outcome.x),
             "weighted_cost": float(sum(lam[k] * v for k, v in terms.items())),
             "kkt_residual": outcome.kkt_residual, "error_bound_active": outcome.error_bound_active,
             "tie_break": outcome.tie_break}
    return terms, extra


def final_trajectory(problem, projector, outcome, *, target, cost, settings, lambda0, start=0,
                     t_cpu) -> SimulationResult:
    """Evaluate the solution ``outcome`` on the 1 ms grid and assemble the result."""
    ctrl, body = problem.controller, problem.body
    grid = uniform(ctrl.duration_s, settings.dt_s)
    q, qd, qdd = (ctrl.trajectory(outcome.x, grid.t, d) for d in range(3))
    dyn = inverse_dynamics(body, q, qd, qdd)
    dt = grid.t[1] - grid.t[0]
    vel, acc, jerk = (differentiate(dyn.hand, dt=dt, order=k) for k in (1, 2, 3))
    traj = trajectory_table(grid.t, q, qd, qdd, dyn, problem.target, hand_velocity=vel,
                            hand_acceleration=acc, hand_jerk=jerk)
    metrics = movement_metrics(grid.t, dyn.power, dyn.com, dyn.hand, problem.target,
                               hand_speed=np.linalg.norm(vel, axis=1))
    known = {"q": q, "qd": qd, "qdd": qdd, "tau": dyn.tau, "com": dyn.com, "hand": dyn.hand}
    terms, extra = _solution_metrics(problem, projector, outcome, grid, lambda0, known)
    metrics.update(extra)
    converged, message = _status(outcome, metrics["final_error_mm"] / MM_PER_M, extra["range_violation_rad"],
                                 settings.error_tol_m)
    if projector.widened.size:
        names = ", ".join(body.dof_names[i] for i in projector.widened)
        message += f"; initial posture outside Table 1 range for {names} (range widened to include it)"
    return SimulationResult(target=target, cost=cost, formulation=settings.formulation, jacobian=settings.jacobian,
                            converged=converged, stop_reason=outcome.stop_reason, message=message,
                            iterations=outcome.iterations, n_evals=outcome.n_evals,
                            cpu_s=time.process_time() - t_cpu, x=outcome.x, controller=ctrl, lambda0=lambda0,
                            cost_terms=terms, metrics=metrics, trajectory=traj, settings=settings, start=start)


def min_jerk_result(body, /, *, target: str, position, q0, duration_s: float, settings, cpu_s: float) -> SimulationResult:
    """Flash & Hogan's minimum-jerk hand path (Eq. 8), computed directly (no optimisation).

    Only hand quantities exist for this strategy; joint, torque and COM columns are NaN.
    """
    pos, duration = np.asarray(position, dtype=float), float(duration_s)
    grid = uniform(duration, settings.dt_s)
    x0 = landmark_positions(body, q0[None], [body.end_effector])[0, 0]
    P = np.polynomial.polynomial
    tau = grid.t / duration
    s = [P.polyval(tau, P.polyder(S_COEFFS, k)) / duration**k for k in range(4)]
    hand, vel, acc, jerk = (np.outer(sk, pos - x0) for sk in s)
    hand = hand + x0
    dyn = InverseDynamicsResult.hand_only(hand, n_dof=body.n_dof, landmark_names=body.landmark_names)
    nan36 = dyn.tau
    traj = trajectory_table(grid.t, nan36, nan36, nan36, dyn, pos, hand_velocity=vel, hand_acceleration=acc,
                            hand_jerk=jerk)
    metrics = dict.fromkeys(METRIC_NAMES, np.nan)
    metrics.update(movement_time_s=duration, final_error_mm=float(np.linalg.norm(hand[-1] - pos) * MM_PER_M),
                   peak_hand_speed_m_s=float(np.linalg.norm(vel, axis=1).max()), p6_norm=np.nan,
                   range_violation_rad=np.nan, weighted_cost=np.nan, kkt_residual=None, error_bound_active=None,
                   n_flat=0, unique=True, tie_break="none")  # the hand path is unique; the joints are not simulated
    return SimulationResult(target=target, cost=MIN_JERK, formulation="closed-form", jacobian="none", converged=True,
                            stop_reason="", message="closed form (Flash & Hogan, Eq. 8)", iterations=0, n_evals=0,
                            cpu_s=cpu_s, x=np.array([]), controller=None, lambda0={}, cost_terms={}, metrics=metrics,
                            trajectory=traj, settings=settings, start=0)
