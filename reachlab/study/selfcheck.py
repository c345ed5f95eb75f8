"""Physics self-checks of a study run, printed in the report.

- ``energy_balance``: for each simulated trajectory, |∫ Σ(τ − τ_passive)·q̇ dt − (ΔKE + ΔPE)|
  relative to the larger of |ΔKE + ΔPE| and the peak kinetic energy (worst run); threshold 0.5 %.
- ``jacobian``: relative difference between the analytic (Pinocchio-chained) Jacobian and
  central finite differences, for every built-in cost term at seeded random parameters;
  threshold 1e-5.
- ``joint_range``: the largest Table 1 range violation over every sample of every simulated
  trajectory (rad); threshold 1e-9.

Units
-----
Dimensionless ratios, except ``joint_range`` (rad).
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import simpson

from reachlab.body import pinocchio_backend as backend
from reachlab.body.targets import target_position
from reachlab.dynamics.inverse import inverse_dynamics
from reachlab.simulation.controller import PolynomialController
from reachlab.simulation.costs import REGISTRY
from reachlab.simulation.problem import Problem, residual
from reachlab.simulation.quadrature import gauss_legendre
from reachlab.trajectory.schema import columns


def energy_balance_residual(body, trajectory) -> float:
    """Relative energy-balance residual of one trajectory table (see module docstring)."""
    q, qd, qdd = (columns(trajectory, k) for k in ("q", "qd", "qdd"))
    t = trajectory["time_s"].to_numpy()
    dyn = inverse_dynamics(body, q, qd, qdd)
    work = simpson((dyn.tau_active * qd).sum(axis=1), x=t)
    ke, pe = backend.energies(body.model, backend.create_data(body.model), body.to_tree(q), body.to_tree(qd))
    delta = (ke[-1] - ke[0]) + (pe[-1] - pe[0])
    return float(abs(work - delta) / max(abs(delta), ke.max(), 1e-12))


def jacobian_error(body, *, seed: int = 0) -> float:
    """Worst relative analytic-vs-finite-difference Jacobian error over the built-in terms."""
    ctrl = PolynomialController(0.575, np.zeros(body.n_dof))
    x = np.random.default_rng(seed).normal(scale=0.2, size=ctrl.n_params)
    worst = 0.0
    for name, cls in REGISTRY.items():
        pb = Problem.create(body, ctrl, target_position(body, "middle"), [cls()], [1e-2], gauss_legendre(0.575, 16))
        _, J = residual(pb, x)
        h = 1e-4 if name == "jerk" else 1e-6
        cols = []
        for i in range(x.size):
            step = np.zeros_like(x)
            step[i] = h * max(1.0, abs(x[i]))
            cols.append((residual(pb, x + step, jacobian=False)[0] - residual(pb, x - step, jacobian=False)[0])
                        / (2 * step[i]))
        Jn = np.stack(cols, axis=1)
        worst = max(worst, float(np.abs(J - Jn).max() / np.abs(Jn).max()))
    return worst


def range_violation(body, trajectories) -> float:
    """Largest joint-range violation (rad) over all samples of the given trajectory tables."""
    worst = 0.0
    for tr in trajectories:
        q = columns(tr, "q")
        if not np.all(np.isfinite(q)):
            continue  # min jerk has no joint angles
        worst = max(worst, float(np.max(q - body.upper)), float(np.max(body.lower - q)))
    return max(worst, 0.0)


def self_checks(body, trajectories) -> dict[str, tuple[float, float, bool]]:
    """``name -> (value, threshold, passed)`` for the report."""
    sims = [tr for tr in trajectories if np.all(np.isfinite(columns(tr, "q")))]
    energy = max((energy_balance_residual(body, tr) for tr in sims), default=0.0)
    jac = jacobian_error(body)
    rng = range_violation(body, sims)
    return {"energy_balance": (energy, 5e-3, energy <= 5e-3), "jacobian": (jac, 1e-5, jac <= 1e-5),
            "joint_range": (rng, 1e-9, rng <= 1e-9)}
