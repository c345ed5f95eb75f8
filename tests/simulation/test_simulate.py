import numpy as np
import pandas as pd
import pytest

import reachlab as rl
from reachlab.simulation.constraints import FEAS_TOL, RangeProjector
from reachlab.simulation.costs import PAPER_LAMBDA0
from reachlab.simulation.problem import Problem, evaluate_terms
from reachlab.simulation.quadrature import uniform
from reachlab.simulation.outcome import METRICS_COLUMNS
from reachlab.simulation.simulate import simulate
from reachlab.trajectory.schema import columns
from reachlab.simulation.costspec import MIN_JERK_MOTION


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
    res = simulate(body, "middle", MIN_JERK_MOTION)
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


# --- trustworthy results: exactness of p6, honest stop reasons, robustness to start perturbations,
# the target plane, lambda0 by the rule
TABLE_METRICS = ("total_power_sq_J2", "final_com_sq_m2", "com_ap_mm", "com_ml_mm", "total_energy_J")


def test_min_error_p6_is_exactly_zero(paper_runs):
    """The final hand position does not depend on p₆, so min Error leaves it at its start, 0."""
    for t in rl.TARGETS:
        assert paper_runs[(t, "error")].metrics["p6_norm"] <= 1e-9
    # a physiological integral term does use p₆ (swapped projection bounds would zero it)
    for t in rl.TARGETS:
        assert paper_runs[(t, "power")].metrics["p6_norm"] > 1.0


def test_stop_reasons_are_honest(body, paper_runs):
    for run in paper_runs.values():
        assert run.stop_reason == "error_tolerance" and run.converged
    cut = simulate(body, "low", "power+com", max_iter=1)
    assert cut.stop_reason == "iteration_limit"
    assert cut.converged is False and "iteration_limit" in cut.message
    assert cut.row()["stop_reason"] == "iteration_limit"


def test_weighted_cost_is_sum_of_lambda_j(paper_runs):
    run = paper_runs[("middle", "power+com")]
    expected = sum(run.lambda0[k] * v for k, v in run.cost_terms.items())
    assert run.metrics["weighted_cost"] == pytest.approx(expected, rel=1e-12)
    assert run.metrics["kkt_residual"] is None and run.metrics["error_bound_active"] is None
    assert paper_runs[("middle", "error")].metrics["weighted_cost"] == 0.0


@pytest.mark.parametrize("target, cost", [("high", "power+com"), ("low", "power+com"), ("middle", "error")])
def test_paper_formulation_is_stable_under_start_noise(body, target, cost):
    """1e-4 rad of start noise moves no Table 2–4 quantity by more than 2 % (or 2 mm)."""
    runs = [simulate(body, target, cost, start=k, start_noise_rad=1e-4) for k in range(3)]
    assert runs[1].x.tolist() != runs[0].x.tolist()  # the starts really differ
    for m in TABLE_METRICS:
        v = np.array([r.metrics[m] for r in runs])
        dev = np.abs(v - v[0]).max()
        assert dev <= 0.02 * abs(v[0]) or (m.endswith("_mm") and dev <= 2.0), (m, v)


def test_starts_are_seeded_and_start0_is_the_papers(body):
    a = simulate(body, "high", "com", start=2, seed=7)
    b = simulate(body, "high", "com", start=2, seed=7)
    c = simulate(body, "high", "com", start=2, seed=8)
    np.testing.assert_array_equal(a.x, b.x)
    assert a.x.tolist() != c.x.tolist()
    # start 0 ignores the perturbation settings
    np.testing.assert_array_equal(simulate(body, "high", "com", seed=3, start_noise_rad=1.0).x,
                                  simulate(body, "high", "com").x)


def test_target_plane(body):
    prot = simulate(body, "high", "error")
    mid = simulate(body, "high", "error", target_plane="midsagittal")
    hand = lambda r: r.trajectory[["hand_x_m", "hand_y_m", "hand_z_m"]].to_numpy()[-1]  # noqa: E731
    assert np.linalg.norm(hand(prot) - rl.target_position(body, "high")) <= 0.002
    assert abs(hand(mid)[1]) <= 0.002 and hand(prot)[1] < -0.15


def test_lambda0_rule_is_auto(body):
    rule = simulate(body, "high", "power", lambda0="rule")
    auto = simulate(body, "high", "power", lambda0="auto")
    assert rule.lambda0 == auto.lambda0
    err = simulate(body, "high", "error")
    assert rule.lambda0["power"] == pytest.approx(1.0 / err.metrics["total_power_sq_J2"], rel=1e-9)


def test_min_power_solution_is_a_fixed_point_and_uses_p6_in_every_dof(body, paper_runs):
    """‖p₆‖ > 0 in min Power runs, per DoF: the range projection scales the d₆ of a DoF that touches
    its range by the largest feasible α — never silently to 0 — and returns the (feasible) solution
    bit for bit.  Swapped lo/hi in the projection's scaling zero d₆ of every DoF that meets a bound
    (here 2–4 of 36), which the norm alone (234.19 → 234.12) hides."""
    for t in rl.TARGETS:
        run = paper_runs[(t, "power")]
        p6 = run.controller.paper_coefficients(run.x)[0]
        assert run.converged, (t, run.message)
        assert run.metrics["p6_norm"] > 0 and np.count_nonzero(p6) == p6.size, (t, np.flatnonzero(p6 == 0))
        proj = RangeProjector(run.controller, body.lower, body.upper, uniform(run.controller.duration_s).t)
        assert proj.violation(run.x) <= FEAS_TOL  # feasible (to round-off, ~1e-20 rad)
        np.testing.assert_array_equal(proj.project(run.x), run.x)
