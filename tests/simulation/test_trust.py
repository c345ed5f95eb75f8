"""Trustworthy simulations: results belong to the cost function and the stated method.

Exactness of p₆, honest stop reasons, robustness to start perturbations, the target plane and
the one settings object (its cache key).
"""
import dataclasses

import numpy as np
import pytest

import reachlab as rl
from reachlab.simulation.settings import SimulationSettings
from reachlab.simulation.runner import RunSpec, with_starts
from reachlab.simulation.simulate import simulate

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


def _spec(**settings):
    return RunSpec(68.59, 1.6912, "mixed", "high", "power", SimulationSettings(**settings))


def test_every_setting_that_matters_changes_the_run_key():
    base = _spec()
    changed = dict(lambda0="rule", formulation="constrained", damping="marquardt", mu0=0.5, jacobian="fd",
                   target_plane="midsagittal", error_tol_m=0.001, xtol=1e-7, ftol=1e-7, kkt_tol=1e-5, max_iter=50,
                   order=7, n_nodes=20, dt_s=2e-3)
    fields = {f.name for f in dataclasses.fields(SimulationSettings)}
    assert set(changed) | {"starts", "initial_posture", "start_noise_rad", "seed"} == fields
    for name, value in changed.items():
        assert _spec(**{name: value}).key() != base.key(), name
    # the number of starts and the (resolved elsewhere) posture option do not change one run
    assert _spec(starts=5).key() == base.key() and _spec(initial_posture="zero").key() == base.key()
    # start 0 ignores noise and seed; a perturbed start does not
    assert _spec(start_noise_rad=1e-2, seed=3).key() == base.key()
    one = dataclasses.replace(base, start=1)
    assert dataclasses.replace(_spec(seed=3), start=1).key() != one.key()
    assert dataclasses.replace(_spec(start_noise_rad=1e-2), start=1).key() != one.key()


def test_with_starts_expands_each_spec():
    spec = _spec(starts=3)
    jerk = dataclasses.replace(spec, cost="jerk")
    got = with_starts([spec, jerk])
    assert [s.start for s in got] == [0, 1, 2, 0]
    assert len({s.key() for s in got}) == 4


@pytest.mark.parametrize("kwargs, word", [
    (dict(damping="levenberg"), "damping"), (dict(target_plane="coronal"), "target_plane"),
    (dict(starts=0), "starts"), (dict(start_noise_rad=-1e-3), "start_noise_rad"), (dict(seed=-1), "seed"),
    (dict(mu0=0.0), "mu0"), (dict(dt_s="fast"), "dt_s"), (dict(lambda0="best"), "lambda0"),
])
def test_bad_settings(kwargs, word):
    with pytest.raises(rl.ReachlabError, match=word):
        SimulationSettings(**kwargs)


def test_settings_round_trip():
    s = SimulationSettings(lambda0={"power": 1e-3, "com": "paper"}, starts=4, damping="marquardt")
    assert SimulationSettings.from_dict(s.to_dict()) == s
    with pytest.raises(rl.ReachlabError, match="unknown"):
        SimulationSettings.from_dict({"dampng": "identity"})
