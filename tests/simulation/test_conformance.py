"""reachlab.simulation.check_cost: every built-in and example cost passes; each kind of broken cost is caught."""
from __future__ import annotations

import numpy as np
import pytest

from reachlab.simulation import CostCheckError, check_cost
from reachlab.simulation.costspec import CostSpec
from reachlab.simulation.costs import REGISTRY, ComFinal, HandJerk, JointPower, JointTorque
from tests.simulation.test_plugins import SPECS


@pytest.mark.parametrize("name", sorted(REGISTRY))
def test_every_built_in_cost_conforms(name):
    got = check_cost(REGISTRY[name]())
    assert got.name == name and got.has_partials and got.gradient_error < 1e-5
    assert got.n_outputs == {"com": 2, "com_integral": 2, "jerk": 3}.get(name, 36)


@pytest.mark.parametrize("spec", SPECS)
def test_the_example_plug_ins_conform(spec):
    (term,) = CostSpec.parse(f"error+{spec}").objects()
    assert check_cost(term).gradient_error < 1e-5


class _SignSlip(JointPower):
    def partials(self, ev):
        return {"tau": ev.qd, "qd": -ev.tau}


class _Halved(JointTorque):
    def partials(self, ev):
        return {"tau": np.full((ev.t.size, 36), 0.5)}


class _WrongVariable(HandJerk):
    def partials(self, ev):
        return {"hand": np.ones((ev.t.size, 3))}  # ∂/∂hand given where u is the hand's jerk


class _Unpicklable(JointTorque):
    def __init__(self):
        self.scale = lambda v: v


class _Nondeterministic(JointTorque):
    _calls = [0]

    def u(self, ev):
        self._calls[0] += 1
        return ev.tau * (1.0 + 1e-9 * self._calls[0])

    def partials(self, ev):
        return {"tau": np.ones((ev.t.size, 36))}


class _NaN(ComFinal):
    def u(self, ev):
        out = super().u(ev).copy()
        out[0, 0] = np.nan
        return out


class _BadShape(ComFinal):
    def partials(self, ev):
        return {"com": np.ones((ev.t.size, 3, 3))}


class _NoKind:
    name, kind = "nokind", "sometimes"

    def u(self, ev):
        return ev.tau


@pytest.mark.parametrize("broken, match", [
    (_SignSlip(), r"'power' \(_SignSlip\) fails 1 check: partials: the chained gradient differs"),
    (_Halved(), "chained gradient differs from finite differences"),
    (_WrongVariable(), "chained gradient differs"),
    (_Unpicklable(), r"pickle: the term cannot be pickled .*PicklingError|pickle: the term cannot be pickled"),
    (_Nondeterministic(), "determinism: u differs between two evaluations"),
    (_NaN(), r"u: .*non-finite value"),
    (_BadShape(), r"partials\['com'\]: expected shape \(1, 2, 3\), got \(1, 3, 3\)"),
    (_NoKind(), r"kind: expected one of \('integral', 'final'\), got 'sometimes'"),
], ids=["sign", "factor", "variable", "pickle", "determinism", "nan", "shape", "kind"])
def test_a_broken_cost_is_caught(broken, match):
    with pytest.raises(CostCheckError, match=match):
        check_cost(broken)


def test_the_check_is_deterministic_and_seeded():
    assert check_cost(JointPower(), seed=3) == check_cost(JointPower(), seed=3)
    assert check_cost(JointPower(), seed=3).gradient_error != check_cost(JointPower(), seed=4).gradient_error
