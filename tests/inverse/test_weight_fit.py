import numpy as np
import pytest

from reachlab.body.targets import movement_duration_s
from reachlab.errors import ParameterError
from reachlab.inverse.weight_fit import check_terms, fit_weights, project_simplex, simplex_grid
from reachlab.inverse.implicit import InnerProblem
from reachlab.inverse.reference import reference_from_simulation
from tests.inverse.conftest import TRUE_WEIGHTS


def test_weight_recovery_noise_free_simplex(body, true_reference):
    """Ground truth power 0.7 / com 0.3 (middle target): L1 error on the simplex ≤ 0.05."""
    fit = fit_weights(body, true_reference, ("power", "com"), method="simplex", max_inner_solves=14)
    l1 = sum(abs(fit.weights[t] - TRUE_WEIGHTS[t]) for t in TRUE_WEIGHTS)
    assert l1 <= 0.05, fit
    assert fit.n_inner_solves <= 14 and fit.simulation.converged
    assert fit.discrepancy < 0.01


def test_weight_recovery_three_terms_hypergradient(body):
    """Issue 14 acceptance: 3 terms, noise-free truth power 0.5 / com 0.3 / torque_change 0.2 at the high
    target, Gauss-Newton on the simplex through dx*/dw: L1 error ≤ 0.05 (measured < 1e-3, 7 inner solves)."""
    terms, truth = ("power", "com", "torque_change"), {"power": 0.5, "com": 0.3, "torque_change": 0.2}
    ip = InnerProblem(body, "high", terms, duration_s=movement_duration_s("high"))
    ref = reference_from_simulation(ip.result(ip.solve(truth, polish=False)))
    fit = fit_weights(body, ref, terms, method="hypergradient", max_inner_solves=20)
    l1 = sum(abs(fit.weights[t] - truth[t]) for t in terms)
    assert l1 <= 0.05, fit
    assert fit.converged and fit.n_inner_solves <= 20 and fit.discrepancy < 1e-3
    assert sum(fit.weights.values()) == pytest.approx(1.0) and min(fit.weights.values()) >= 0.0


def test_simplex_helpers():
    g = simplex_grid(3, 0.5)
    assert len(g) == 6 and np.allclose(g.sum(axis=1), 1.0) and (g >= 0).all()
    w = project_simplex([0.9, 0.4, -0.2])
    assert w.sum() == pytest.approx(1.0) and w[2] == 0.0 and w[0] - w[1] == pytest.approx(0.5)
    with pytest.raises(ParameterError, match="grid_step"):
        simplex_grid(3, 0.3)


@pytest.mark.parametrize("terms, match", [(["power", "nope"], "unknown term 'nope'"),
                                          (["power"], "nothing to fit"), ("com", "nothing to fit"),
                                          (["power", "power"], "distinct"), (["error", "power"], "constraint")])
def test_bad_terms_are_one_line_errors(terms, match):
    with pytest.raises(ParameterError, match=match) as exc:
        check_terms(terms)
    assert "\n" not in str(exc.value)


def test_bad_method_and_reference(body, true_reference):
    with pytest.raises(ParameterError, match="method"):
        fit_weights(body, true_reference, "power,com", method="newton")
    with pytest.raises(ParameterError, match="reference"):
        fit_weights(body, [], "power,com")
    with pytest.raises(ParameterError, match="hessian"):
        fit_weights(body, true_reference, "power,com", hessian="bfgs")


def test_a_start_whose_solution_is_not_unique_is_not_taken_as_the_fit(body, true_reference):
    """w0 = COM alone: its inner solution leaves the posture free (its D is the start's), so it is not a
    candidate; the search moves halfway to equal weights and recovers the truth (power 0.7 / com 0.3); the
    message counts the solution not used."""
    fit = fit_weights(body, true_reference, ("power", "com"), w0=[0.0, 1.0], max_inner_solves=14)
    assert "1 not used: not unique" in fit.message, fit.message
    l1 = sum(abs(fit.weights[t] - TRUE_WEIGHTS[t]) for t in TRUE_WEIGHTS)
    assert l1 <= 0.05 and fit.weights["com"] < 1.0, fit


def test_an_events_reference_is_fitted_until_the_simulated_window_agrees(body, true_reference):
    """Cut at the measured events, the fit re-measures its simulation's own speed window and searches again until
    the window it compared over is the one its final simulation has (issue 23 item 5)."""
    import dataclasses

    from reachlab.inverse.timing import own_window

    ref = dataclasses.replace(true_reference, cut="events")
    fit = fit_weights(body, ref, ("power", "com"), w0=[0.5, 0.5], max_inner_solves=12)
    assert 2 <= fit.n_passes <= 3 and "window pass(es)" in fit.message
    final = own_window(fit.simulation, ref, "window", body)
    assert not final.differs(fit.windows[0]), (final, fit.windows)
