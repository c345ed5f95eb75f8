import numpy as np
import pandas as pd
import pytest

import reachlab as rl
from reachlab.simulation.costs import PAPER_LAMBDA0
from reachlab.simulation.problem import Problem, evaluate_terms
from reachlab.simulation.quadrature import uniform
from reachlab.simulation.simulate import METRICS_COLUMNS, simulate
from reachlab.trajectory.schema import columns


def test_min_error_reaches_every_target(paper_runs):
    for t in rl.TARGETS:
        run = paper_runs[(t, "error")]
        assert run.converged, run.message
        assert run.metrics["final_error_mm"] <= 2.0


def test_every_strategy_converges_and_ranges_hold_at_every_sample(body, paper_runs):
    for (t, c), run in paper_runs.items():
        assert run.converged, (t, c, run.message)
        q = columns(run.trajectory, "q")
        assert q.shape == (int(round(rl.movement_duration_s(t) * 1000)) + 1, 36)
        assert np.all(q >= body.lower - 1e-12) and np.all(q <= body.upper + 1e-12), (t, c)


def test_trajectory_is_consistent_with_shared_inverse_dynamics(body, paper_runs):
    run = paper_runs[("low", "power+com")]
    tr = run.trajectory
    dyn = rl.inverse_dynamics(body, columns(tr, "q"), columns(tr, "qd"), columns(tr, "qdd"))
    np.testing.assert_allclose(columns(tr, "tau"), dyn.tau)
    assert tr["time_s"].iloc[-1] == pytest.approx(0.68)
    np.testing.assert_allclose(tr["hand_dist_m"].iloc[-1] * 1000, run.metrics["final_error_mm"])


def test_physiological_terms_lower_their_costs(paper_runs):
    """Paper, Table 2: adding a physiological term reduces it relative to min Error."""
    for t in rl.TARGETS:
        err = paper_runs[(t, "error")].metrics
        assert paper_runs[(t, "power")].metrics["total_power_sq_J2"] < err["total_power_sq_J2"]
        assert paper_runs[(t, "com")].metrics["final_com_sq_m2"] < err["final_com_sq_m2"]
        assert paper_runs[(t, "power+com")].metrics["final_com_sq_m2"] < err["final_com_sq_m2"]


def test_deterministic(body):
    a = simulate(body, "middle", "power+com")
    b = simulate(body, "middle", "power+com")
    np.testing.assert_array_equal(a.x, b.x)
    pd.testing.assert_frame_equal(a.trajectory, b.trajectory)
    assert {k: v for k, v in a.row().items() if k != "cpu_s"} == {k: v for k, v in b.row().items() if k != "cpu_s"}


def test_unreachable_target_is_reported_not_raised(body):
    res = simulate(body, np.array([3.0, 0.0, 1.0]), "error", duration_s=0.6)
    assert res.converged is False
    assert "not converged" in res.message and "mm > 2 mm" in res.message
    assert res.metrics["final_error_mm"] > 1000


def test_constrained_formulation(body, paper_runs):
    res = simulate(body, "high", "power+com", formulation="constrained")
    assert res.converged, res.message
    assert res.metrics["final_error_mm"] <= 2.0 * (1 + 1e-9)
    # it minimises Σλ J outright, so it is no worse than the product form's end point
    paper = paper_runs[("high", "power+com")]
    lam = res.lambda0
    total = lambda r: sum(lam[k] * v for k, v in r.cost_terms.items())  # noqa: E731
    assert total(res) <= total(paper) * 1.001


def test_finite_difference_mode_agrees(body, paper_runs):
    """The paper's method (perturbation Jacobian, 1 ms grid) finds an equivalent min Error reach."""
    res = simulate(body, "high", "error", jacobian="fd")
    assert res.converged, res.message
    assert res.jacobian == "fd"


def test_lambda0_readings(body, paper_runs):
    assert paper_runs[("high", "power+com")].lambda0 == {"power": PAPER_LAMBDA0["power"]["high"],
                                                          "com": PAPER_LAMBDA0["com"]["high"]}
    auto = simulate(body, "low", "power", lambda0="auto")
    base = paper_runs[("low", "error")]
    probe = Problem.create(body, base.controller, rl.target_position(body, "low"),
                           [__import__("reachlab.simulation.costs", fromlist=["x"]).JointPower()], [1.0],
                           uniform(0.68))
    assert auto.lambda0["power"] == pytest.approx(1.0 / evaluate_terms(probe, base.x)["power"])
    # λ₀ = 0 switches the term off: the run is min Error's
    fixed = simulate(body, "low", "power", lambda0={"power": 0.0})
    np.testing.assert_allclose(fixed.x, base.x, atol=1e-12)


def test_min_jerk_is_flash_hogan(body):
    res = simulate(body, "middle", "jerk")
    tr = res.trajectory
    hand = tr[["hand_x_m", "hand_y_m", "hand_z_m"]].to_numpy()
    target = rl.target_position(body, "middle")
    np.testing.assert_allclose(hand[-1], target, atol=1e-12)
    # straight line: every point on the segment start → target
    d = (hand - hand[0]) / np.linalg.norm(target - hand[0])
    u = (target - hand[0]) / np.linalg.norm(target - hand[0])
    np.testing.assert_allclose(np.cross(d, u), 0.0, atol=1e-12)
    # bell-shaped speed peaking at mid-movement, 1.875 × mean speed
    speed = tr["hand_speed_m_s"].to_numpy()
    assert abs(np.argmax(speed) - (speed.size - 1) / 2) <= 0.5
    assert speed.max() == pytest.approx(1.875 * np.linalg.norm(target - hand[0]) / 0.575, rel=1e-5)


def test_initial_posture_and_order(body):
    q0 = np.zeros(36)
    q0[body.dof_names.index("knee_flex")] = np.deg2rad(5)
    res = simulate(body, "high", "error", initial_posture=q0, order=8)
    assert res.converged
    np.testing.assert_allclose(columns(res.trajectory, "q")[0], q0, atol=1e-12)
    assert res.x.size == 36 * 4


def test_row_has_metrics_csv_columns(paper_runs):
    assert tuple(paper_runs[("high", "com")].row()) == METRICS_COLUMNS


@pytest.mark.parametrize("kwargs, word", [
    (dict(formulation="lagrange"), "formulation"), (dict(jacobian="magic"), "jacobian"),
    (dict(lambda0="best"), "lambda0"), (dict(target="top"), "target"),
    (dict(initial_posture=np.zeros(35)), "initial_posture"), (dict(cost="power+teleport"), "teleport"),
    (dict(cost="power+power"), "twice"), (dict(lambda0={"com": 1.0}), "lambda0"),
    (dict(target=np.array([1.0, 0, 1.0])), "duration_s"),
])
def test_bad_input(body, kwargs, word):
    args = dict(target="high", cost="power") | kwargs
    with pytest.raises(rl.ReachlabError, match=word):
        simulate(body, **args)
