"""reachlab.inverse.predict: a reference simulated with fixed weights, the duration matched to its window."""
import dataclasses

import pytest

from reachlab.inverse.predict import predicted_discrepancy, simulate_reference
from reachlab.inverse.timing import WHOLE, min_jerk_window, speed_window
from tests.inverse.conftest import TRUE_WEIGHTS


def test_a_whole_reference_is_predicted_by_its_own_weights(body, true_reference):
    """The reference made from the power 0.7 / com 0.3 simulation: D ≈ 0 at those weights, larger at others."""
    d, sim = predicted_discrepancy(body, true_reference, TRUE_WEIGHTS)
    assert d < 1e-3 and sim.converged
    assert sim.controller.duration_s == pytest.approx(true_reference.duration_s)
    worse, _ = predicted_discrepancy(body, true_reference, {"power": 0.2, "com": 0.8})
    assert worse > 10 * max(d, 1e-4)


def test_an_events_reference_is_simulated_for_its_window(body, true_reference):
    """Cut at the events, the simulation lasts the measured time over the span of the window measured on a first
    solve (minimum-jerk guess), and is compared over its own window."""
    ref = dataclasses.replace(true_reference, cut="events")
    sim, window = simulate_reference(body, ref, TRUE_WEIGHTS, settings=None)
    first = min_jerk_window(ref.duration_s)
    assert window != WHOLE and window == speed_window(sim)
    assert sim.controller.duration_s != pytest.approx(first.duration_s(ref.duration_s), rel=1e-3)
    measured, _ = simulate_reference(body, ref, TRUE_WEIGHTS, settings=None, duration="measured")
    assert measured.controller.duration_s == pytest.approx(ref.duration_s)


def test_a_solution_is_reused_from_the_cache_for_the_same_inputs_only(body, true_reference, monkeypatch):
    """term_power and paper_power are one simulation; another warm start, weight or solver is another."""
    import numpy as np

    from reachlab.inverse import predict

    solved = []

    class Inner:
        def __init__(self, body, target, terms, **kw):
            self.terms = terms

        def wvec(self, weights):
            return np.array([weights.get(t, 0.0) for t in self.terms])

        def solve(self, weights, **kw):
            solved.append((self.terms, tuple(weights.values()), kw["x0"] is None, kw["solver"]))
            return "sol"

        def result(self, sol):
            return ("sim", len(solved))
    monkeypatch.setattr(predict, "InnerProblem", Inner)
    cache, args = {}, (body, true_reference)
    first = predict._simulate(*args, {"power": 1.0}, None, 0.6, None, cache, None, "newton")
    assert predict._simulate(*args, {"power": 1.0}, None, 0.6, None, cache, None, "newton") is first
    predict._simulate(*args, {"power": 1.0}, None, 0.6, None, cache, np.ones(72), "newton")   # another warm start
    predict._simulate(*args, {"power": 1.0}, None, 0.6, None, cache, None, "slsqp")           # another solver
    predict._simulate(*args, {"power": 0.5, "com": 0.5}, None, 0.6, None, cache, None, "newton")
    assert solved == [(("power",), (1.0,), True, "newton"), (("power",), (1.0,), False, "newton"),
                      (("power",), (1.0,), True, "slsqp"), (("com", "power"), (0.5, 0.5), True, "newton")]
