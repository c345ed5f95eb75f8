"""reachlab.simulation.outcome: the readable text and HTML of a SimulationResult."""
import re

import numpy as np

import reachlab as rl
from reachlab.simulation.costspec import MIN_JERK_MOTION


def test_repr_shows_status_effort_and_metrics_not_arrays(body):
    res = rl.simulate(body, "high", "power+com")
    text = repr(res)
    lines = text.splitlines()
    assert len(lines) == 4 and len(text) < 800 and max(map(len, lines)) < 200
    assert lines[0].startswith("SimulationResult: high target, cost 'power+com' (paper formulation): converged after "
                               f"{res.iterations} iterations, {res.n_evals} evaluations")
    for key, unit in (("final_error_mm", "mm"), ("com_ap_mm", "mm"), ("total_energy_J", "J"),
                      ("total_power_sq_J2", "J²")):
        assert f"{res.metrics[key]:.4g} {unit}" in lines[1], key
    assert f"power={res.lambda0['power']:.3g}" in lines[2] and f"{res.x.size} parameters" in lines[2]
    assert f"{len(res.trajectory)} samples × {res.trajectory.shape[1]} columns" in lines[2]
    assert lines[3].strip().startswith("converged: final error")
    assert "array(" not in text and not re.search(r"\d+\.\d+e[-+]\d+\s+\d", text)  # no number dumps

    html = res._repr_html_()
    assert html.count("<tr") == 2 and "final_error_mm" in html and "SimulationResult: high target" in html
    assert "&lt;" in html or "<" not in lines[3]   # the message is escaped, not markup


def test_repr_of_a_failed_and_of_a_closed_form_run(body):
    stuck = rl.simulate(body, "low", "power", max_iter=1)
    assert not stuck.converged
    assert "NOT converged after 1 iterations" in repr(stuck).splitlines()[0]
    assert "not converged:" in repr(stuck).splitlines()[3]
    jerk = rl.simulate(body, "middle", MIN_JERK_MOTION)
    text = repr(jerk)
    assert "converged without optimisation" in text and "0 parameters" in text
    assert f"movement time {rl.movement_duration_s('middle'):.4g} s" in text and "COM AP nan mm" in text
    assert np.isnan(jerk.metrics["com_ap_mm"])


def test_a_final_error_exactly_at_the_bound_is_converged_and_just_above_is_not():
    import types

    from reachlab.simulation.outcome import ERROR_BOUND_SLACK, _status

    tol = 0.002
    bound = tol * (1.0 + ERROR_BOUND_SLACK)
    stop = types.SimpleNamespace(stop_reason="error_tolerance", reason="the error is below its tolerance")
    assert _status(stop, bound, 0.0, tol)[0] is True
    ok, why = _status(stop, bound * (1 + 1e-12), 0.0, tol)
    assert ok is False and "> 2" in why and "mm" in why
    assert _status(stop, 0.0, 2e-9, tol)[0] is False   # a range violation beyond 1e-9 rad
    assert _status(stop, 0.0, 1e-9, tol)[0] is True
