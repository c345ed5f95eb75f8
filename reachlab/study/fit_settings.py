"""Settings of ``reachlab fit`` (section ``[fit]`` of ``reachlab.toml``): :class:`FitSettings`.

Every field carries a one-line ``doc`` (:func:`reachlab.fields.doc_field`), which ``reachlab init``
renders as a comment.  The simulation settings of the inner problems are the ``[simulate]``
section's (the formulation is always the constrained one).

Units
-----
Discrepancy weights per rad and per m (see :class:`reachlab.inverse.discrepancy.DiscrepancyWeights`);
everything else dimensionless.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from reachlab.errors import ParameterError
from reachlab.fields import doc_field
from reachlab.inverse.discrepancy import DiscrepancyWeights

#: outer searches over the weight simplex
METHODS = ("hypergradient", "simplex")
CORRECTIONS = ("none", "holm", "fdr")
_D = DiscrepancyWeights()
_f = doc_field


def _number(name, v, *, lo, integer=False, strict=False):
    bad = isinstance(v, bool) or not isinstance(v, int if integer else (int, float))
    if bad or v != v or (v <= lo if strict else v < lo):
        kind = "an integer" if integer else "a number"
        raise ParameterError(f"fit.{name}: expected {kind} {'>' if strict else '≥'} {lo}, got {v!r}")
    return v


@dataclass(frozen=True)
class FitSettings:
    """Settings of ``reachlab fit`` (section ``[fit]``); see the module docstring."""

    terms: tuple = _f(("power", "torque_change", "jerk", "com"),
                      "cost terms whose weights are fitted (≥ 2; built-in names or plug-ins 'file.py:Name')")
    method: str = _f("hypergradient", "outer search over the weight simplex: 'hypergradient' (exact gradient "
                                      "through the inner KKT conditions) or 'simplex' (derivative-free)")
    max_inner_solves: int = _f(60, "bound on the inner (constrained) simulations of one fit, over all its references")
    grid_step: float = _f(0.25, "step of the simplex grid the 'simplex' method starts from (1/n for an integer n)")
    start_grid_step: float = _f(0.5, "the 'hypergradient' search starts from the best point of the simplex grid of "
                                     "this step (vertices and edge midpoints at 0.5; counted in max_inner_solves); "
                                     "0: from equal weights")
    start_max_iter: int = _f(100, "SLSQP iteration limit of each grid-start solve (the start only ranks grid "
                                  "points; a solve cut short is not retried from the paper's start)")
    angles_per_rad: float = _f(_D.angles_per_rad, "discrepancy weight of the joint-angle RMSE, per rad")
    hand_per_m: float = _f(_D.hand_per_m, "discrepancy weight of the hand-path RMSE, per m")
    com_per_m: float = _f(_D.com_per_m, "discrepancy weight of the COM-path RMSE, per m")
    bootstrap: int = _f(0, "bootstrap resamples of each subject's trials for weight CIs (0: none, CIs NaN)")
    ci_level: float = _f(0.95, "coverage of the bootstrap percentile intervals")
    seed: int = _f(0, "seed of the bootstrap resampling")
    cross_validation: bool = _f(True, "leave-one-target-out and leave-one-trial-out held-out discrepancies, "
                                      "with the single-term and paper-strategy comparators")
    alpha: float = _f(0.05, "significance level of the paired held-out tests across subjects")
    correction: str = _f("holm", "multiple-comparison correction of the held-out tests: 'holm', 'fdr' or 'none'")

    def __post_init__(self):
        terms = self.terms
        if isinstance(terms, str) or not isinstance(terms, (list, tuple)) or not all(
                isinstance(t, str) and t.strip() for t in terms):
            raise ParameterError(f"fit.terms: expected a list of cost-term names such as [\"power\", \"com\"], "
                                 f"got {terms!r}")
        object.__setattr__(self, "terms", tuple(t.strip() for t in terms))
        if self.method not in METHODS:
            raise ParameterError(f"fit.method: expected one of {list(METHODS)}, got {self.method!r}")
        if self.correction not in CORRECTIONS:
            raise ParameterError(f"fit.correction: expected one of {list(CORRECTIONS)}, got {self.correction!r}")
        for name in ("angles_per_rad", "hand_per_m", "com_per_m"):
            _number(name, getattr(self, name), lo=0.0)
        if not (self.angles_per_rad or self.hand_per_m or self.com_per_m):
            raise ParameterError("fit.angles_per_rad/hand_per_m/com_per_m: expected at least one discrepancy "
                                 "weight > 0, got all zero")
        _number("bootstrap", self.bootstrap, lo=0, integer=True)
        _number("max_inner_solves", self.max_inner_solves, lo=1, integer=True)
        _number("start_max_iter", self.start_max_iter, lo=1, integer=True)
        _number("grid_step", self.grid_step, lo=0.0, strict=True)
        _number("start_grid_step", self.start_grid_step, lo=0.0)
        for name in ("grid_step", "start_grid_step"):
            step = getattr(self, name)
            if name == "start_grid_step" and step == 0:
                continue
            n = round(1.0 / step) if isinstance(step, (int, float)) and step > 0 else 0
            if not 1 <= n <= 100 or abs(n * step - 1.0) > 1e-9:
                raise ParameterError(f"fit.{name}: expected 1/n for an integer n in 1…100, got {step!r}")
        _number("seed", self.seed, lo=0, integer=True)
        if not isinstance(self.cross_validation, bool):
            raise ParameterError(f"fit.cross_validation: expected true or false, got {self.cross_validation!r}")
        for name in ("alpha", "ci_level"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 < v < 1:
                raise ParameterError(f"fit.{name}: expected a number in (0, 1), got {v!r}")

    @property
    def discrepancy_weights(self) -> DiscrepancyWeights:
        """The three RMSE weights as :class:`~reachlab.inverse.discrepancy.DiscrepancyWeights`."""
        return DiscrepancyWeights(self.angles_per_rad, self.hand_per_m, self.com_per_m)

    def to_dict(self) -> dict:
        """Plain JSON-serialisable dict of every field (terms as a list)."""
        d = dataclasses.asdict(self)
        d["terms"] = list(self.terms)
        return d
