"""Flat directions of the reduced Hessian: planted flat problems are detected, convex ones are not."""
import numpy as np
import pytest

from reachlab.simulation.simulate import simulate
from reachlab.simulation.uniqueness import FLAT_RTOL, Uniqueness
from reachlab.vocabulary import DOF_NAMES

FREE = DOF_NAMES.index("cervical_flex")  # the head: moves neither the hand nor anything the hand needs

class Angles:
    """u = θ of the kept DoFs (a quadratic cost on the parameters, strictly convex in the kept DoFs)."""

    kind = "integral"

    def __init__(self, keep, name):
        self.keep, self.name = np.asarray(keep), name

    def u(self, ev):
        return ev.q[:, self.keep]

    def partials(self, ev):
        one = np.zeros((ev.q.shape[0], self.keep.size, ev.q.shape[1]))
        one[:, np.arange(self.keep.size), self.keep] = 1.0
        return {"q": one}

@pytest.fixture(scope="module")
def runs(body):
    def run(keep, name):
        return simulate(body, "high", [Angles(keep, name)], formulation="constrained", lambda0=1.0)
    every = np.arange(len(DOF_NAMES))
    return {"convex": run(every, "angles"), "flat": run(every[every != FREE], "angles_but_head")}

def test_a_cost_that_ignores_one_dof_has_exactly_its_parameters_flat(runs):
    r = runs["flat"]
    assert r.converged
    per_dof = r.x.size // len(DOF_NAMES)
    assert r.n_flat == per_dof and not r.unique
    assert r.row()["unique"] is False and r.row()["n_flat"] == per_dof

def test_a_strictly_convex_cost_is_unique(runs):
    r = runs["convex"]
    assert r.converged and r.unique and r.n_flat == 0

@pytest.mark.parametrize("formulation", ["paper", "constrained"])
def test_the_paper_strategies_min_com_and_min_error_are_flagged_power_is_not(body, formulation):
    got = {c: simulate(body, "low", c, formulation=formulation) for c in ("error", "power", "com", "power+com")}
    assert not got["error"].unique and got["error"].n_flat > 50   # any reaching posture: 3 of ~65 fixed
    assert not got["com"].unique and got["com"].n_flat > 50       # final COM: 3 more fixed
    assert got["power"].unique and got["power+com"].unique

def test_min_jerk_is_unique(body):
    from reachlab.simulation.costspec import MIN_JERK_MOTION
    assert simulate(body, "high", MIN_JERK_MOTION).unique

def test_uniqueness_verdict_follows_the_count():
    assert Uniqueness(0, 10, 1e-3).unique and not Uniqueness(1, 10, 0.0).unique
    assert Uniqueness(0, 1, 1.0).rtol == FLAT_RTOL
