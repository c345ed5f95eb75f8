"""Section ``[fit]``: the settings of ``reachlab fit`` (:class:`FitSettings`).

The simulation settings of the inner problems are the ``[simulate]`` section's (the formulation
is always the constrained one).  ``terms`` names cost terms the fit stage resolves.

Units
-----
Discrepancy weights per rad and per m (see ``reachlab.inverse.discrepancy.DiscrepancyWeights``,
whose defaults these are); everything else dimensionless.
"""
from __future__ import annotations

from reachlab.settings.compare import CORRECTIONS
from reachlab.settings.declare import Invalid, Settings, setting

#: outer searches over the weight simplex
METHODS = ("hypergradient", "simplex")
#: inner solvers of a warm-started inner problem (:mod:`reachlab.inverse.newton_kkt`)
INNER_SOLVERS = ("newton", "slsqp")
#: the largest projected hypergradient (KKT residual on the simplex, D per unit weight) of a converged fit
KKT_TOL = 0.2
#: how long a fit's simulations last (reachlab.inverse.timing.DURATIONS)
DURATIONS = ("window", "measured")


def one_over_n(step: float) -> float:
    """A grid step ``1/n`` for an integer n in 1…100 (0: no grid)."""
    n = round(1.0 / step) if step > 0 else 0
    if step != 0 and (not 1 <= n <= 100 or abs(n * step - 1.0) > 1e-9):
        raise Invalid("1/n for an integer n in 1…100")
    return step


class FitSettings(Settings, section="fit"):
    """Settings of ``reachlab fit`` (section ``[fit]``); see the module docstring."""

    terms: tuple = setting(("power", "torque_change", "jerk", "com"), "cost terms whose weights are fitted (≥ 2; "
                                                                      "built-in names or plug-ins 'file.py:Name')",
                           flag="--terms")
    method: str = setting("hypergradient", "outer search over the weight simplex: 'hypergradient' (exact gradient "
                                           "through the inner KKT conditions) or 'simplex' (derivative-free)",
                          choices=METHODS, flag="--method")
    inner_solver: str = setting("newton", "solver of the warm-started inner problems: 'newton' (exact-Hessian SQP "
                                          "steps from the previous solution, SLSQP where they cannot finish) or "
                                          "'slsqp'; both stop at the same KKT tolerance", choices=INNER_SOLVERS)
    max_inner_solves: int = setting(24, "bound on the inner (constrained) simulations of each local search of a "
                                        "fit (one per start and window pass), over all its references", ge=1)
    grid_step: float = setting(0.25, "step of the simplex grid the 'simplex' method starts from (1/n for an "
                                     "integer n)", gt=0.0, check=one_over_n)
    start_grid_step: float = setting(0.5, "the 'hypergradient' searches start from the best points of the simplex "
                                          "grid of this step (vertices and edge midpoints at 0.5); 0: from equal "
                                          "weights only", ge=0.0, check=one_over_n)
    outer_starts: int = setting(3, "local searches of the 'hypergradient' fit: from the start grid's best n − 1 points "
                                   "and equal weights; the lowest D is kept", ge=1)
    hypergradient_tol: float = setting(KKT_TOL, "a fit is converged only if its projected hypergradient (the KKT residual of "
                                      "min D over the simplex) is at most this", unit="1/weight", gt=0.0)
    duration: str = setting("window", "'window': the simulation's own 5 %-of-peak-speed window matched to the "
                                      "measured onset → contact; 'measured': the simulation lasts the measured "
                                      "window and is compared whole (biased)", choices=DURATIONS)
    quality_ratio: float = setting(3.0, "a unit whose D exceeds this × the median D of the other subjects at its target "
                                        "is flagged", gt=1.0)
    start_max_iter: int = setting(100, "SLSQP iteration limit of each grid-start solve (the start only ranks grid "
                                       "points; a solve cut short is not retried from the paper's start)", ge=1)
    angles_per_rad: float = setting(1.0, "discrepancy weight of the joint-angle RMSE", unit="1/rad", ge=0.0)
    hand_per_m: float = setting(2.0, "discrepancy weight of the hand-path RMSE", unit="1/m", ge=0.0)
    com_per_m: float = setting(10.0, "discrepancy weight of the COM-path RMSE", unit="1/m", ge=0.0)
    bootstrap: int = setting(0, "bootstrap resamples of each subject's trials for weight CIs (0: none, CIs NaN)",
                             ge=0, flag="--bootstrap")
    ci_level: float = setting(0.95, "coverage of the bootstrap percentile intervals", gt=0.0, lt=1.0)
    seed: int = setting(0, "seed of the bootstrap resampling", ge=0, flag="--seed")
    cross_validation: bool = setting(True, "leave-one-target-out and leave-one-trial-out held-out discrepancies, "
                                           "with the single-term and paper-strategy comparators",
                                     flag="--cross-validation")
    alpha: float = setting(0.05, "significance level of the paired held-out tests across subjects", gt=0.0, lt=1.0)
    correction: str = setting("holm", "multiple-comparison correction of the held-out tests: 'holm', 'fdr' or "
                                      "'none'", choices=CORRECTIONS)

    def check(self) -> None:
        """At least one discrepancy weight is positive."""
        if not (self.angles_per_rad or self.hand_per_m or self.com_per_m):
            raise self.invalid("angles_per_rad", "at least one of angles_per_rad, hand_per_m, com_per_m > 0")
