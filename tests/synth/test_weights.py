"""reachlab.synth.weights: known cost weights per subject, and the cohort built on them."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline

import reachlab as rl
from reachlab.errors import ParameterError
from reachlab.io import read_sensor_trial, read_subjects
from reachlab.simulation.weighted import simulate_weighted
from reachlab.synth import WEIGHTS_FILE, draw_weights, parse_weights, read_truth, read_weights, synth_cohort
from reachlab.synth.weights import check_mix
from reachlab.vocabulary import DOF_NAMES

MIX = {"power": 0.6, "com": 0.4}


@pytest.fixture(scope="module")
def cohort(tmp_path_factory):
    out = tmp_path_factory.mktemp("weights")
    trials = synth_cohort(out, subjects=2, seed=3, trials=2, targets=("middle",), weights=MIX, weight_sd=0.1,
                          terms=("power", "com", "jerk"), noise=False)
    return out, trials


def test_parse_weights():
    assert parse_weights("power=0.6, com=0.4") == {"power": 0.6, "com": 0.4}
    assert parse_weights("com=1") == {"com": 1.0}
    for bad, match in [("power=0.6,com=0.5", "summing to 1"), ("power=1.2,com=-0.2", "≥ 0"),
                       ("speed=0.5,com=0.5", "unknown cost term 'speed'"), ("power=0.6;com=0.4", "term=weight"),
                       ("power=a", "term=weight"), ("power=0.5,power=0.5", "twice"),
                       ("power+com=1", "single cost term")]:
        with pytest.raises(ParameterError, match=match) as exc:
            parse_weights(bad)
        assert str(exc.value).startswith("--from-weights") and "\n" not in str(exc.value)


def test_check_mix_terms():
    assert check_mix(MIX, terms=("power", "com", "jerk")) == {"power": 0.6, "com": 0.4, "jerk": 0.0}
    with pytest.raises(ParameterError, match="not among --terms"):
        check_mix(MIX, terms=("power",))


def test_dirichlet_moments():
    rng = np.random.default_rng(0)
    mix = {"power": 0.5, "com": 0.3, "jerk": 0.2, "torque_change": 0.0}
    draws = pd.DataFrame([draw_weights(mix, rng, sd=0.1) for _ in range(4000)])
    assert (draws["torque_change"] == 0).all()
    np.testing.assert_allclose(draws.mean()[list(mix)], list(mix.values()), atol=0.006)
    # the largest weight has the requested SD; the others the Dirichlet's √(w(1−w)/(κ+1))
    assert draws["power"].std() == pytest.approx(0.1, rel=0.05)
    kappa1 = 0.25 / 0.01
    assert draws["jerk"].std() == pytest.approx(np.sqrt(0.2 * 0.8 / kappa1), rel=0.05)
    assert draw_weights(mix, rng, sd=0.0) == mix
    with pytest.raises(ParameterError, match="--weight-sd"):
        draw_weights(mix, rng, sd=0.6)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=2, max_size=5).filter(lambda v: sum(v) > 0.1),
       st.floats(0.0, 0.2), st.integers(0, 2**32 - 1))
def test_draws_stay_on_the_simplex(raw, sd, seed):
    total = sum(raw)
    mix = {f"t{i}": v / total for i, v in enumerate(raw)}
    mix[max(mix, key=mix.get)] += 1.0 - sum(mix.values())  # exact sum, on the largest (a zero stays 0, not -2e-16)
    top = max(mix.values())
    if sd > 0 and sd**2 >= top * (1 - top):
        return
    w = draw_weights(mix, np.random.default_rng(seed), sd=sd)
    assert set(w) == set(mix) and min(w.values()) >= 0 and sum(w.values()) == pytest.approx(1.0, abs=1e-12)
    assert all(w[k] == 0 for k, v in mix.items() if v == 0)


def test_weights_file_content(cohort):
    out, trials = cohort
    df = read_weights(out / WEIGHTS_FILE)
    assert list(df.columns) == ["subject", "target", "w_power", "w_com", "w_jerk"]
    assert list(df["subject"]) == ["S01", "S02"] and set(df["target"]) == {"middle"}
    w = df[["w_power", "w_com", "w_jerk"]].to_numpy()
    np.testing.assert_allclose(w.sum(axis=1), 1.0, atol=1e-12)
    assert (w >= 0).all() and (w[:, 2] == 0).all()
    assert w[0, 0] != w[1, 0] and abs(w[:, 0] - 0.6).max() < 0.4  # drawn around the mix
    # every trial's truth records its subject's weights
    for t in trials:
        meta = read_truth(t.truth_file).meta
        row = df[df["subject"] == meta["subject"]].iloc[0]
        assert meta["simulation"]["weights"] == {"power": row["w_power"], "com": row["w_com"], "jerk": 0.0}
        assert meta["simulation"]["converged"] is True
    assert "--from-weights power=0.6,com=0.4" in (out / "README.md").read_text()


def test_reach_is_the_weighted_simulation(cohort):
    out, trials = cohort
    subj = read_subjects(out / "subjects.csv").set_index("subject")
    truth = read_truth(trials[1].truth_file)  # S01, trial 2
    sim = truth.meta["simulation"]
    s = subj.loc[truth.meta["subject"]]
    body = rl.build_body(rl.Subject(s["mass_kg"], s["height_m"], s["sex"]))
    weights = {k: v for k, v in sim["weights"].items() if v > 0}
    res = simulate_weighted(body, "middle", weights, normalisers=sim["normalisers"], duration_s=sim["duration_s"])
    design = truth.meta["design"]
    assert design["reach_s"] == sim["duration_s"]
    traj = res.trajectory
    spline = CubicSpline(traj["time_s"], traj[[f"q_{d}" for d in DOF_NAMES]].to_numpy())
    rel = truth.time_s - design["onset_s"]
    reach = (rel >= 0) & (rel <= design["reach_s"])
    assert reach.sum() > 60
    np.testing.assert_allclose(truth.q[reach], spline(rel[reach]), atol=1e-7)
    assert np.all(truth.q[rel < 0] == 0.0)  # standing until onset
    hold = (rel > design["reach_s"]) & (rel < design["reach_s"] + design["hold_s"])
    np.testing.assert_allclose(truth.q[hold], np.repeat(traj[[f"q_{d}" for d in DOF_NAMES]].to_numpy()[-1:],
                                                        hold.sum(), axis=0), atol=1e-12)
    # the fingertip rests within the 2 mm bound of the target during the pause
    hand = rl.inverse_dynamics(body, truth.q[hold][:1], truth.qd[hold][:1], truth.qdd[hold][:1]).hand[0]
    assert np.linalg.norm(hand - rl.target_position(body, "middle")) <= 0.002 * (1 + 1e-6)
    # q̇ is the analytic derivative
    assert np.abs(np.gradient(truth.q, truth.time_s, axis=0) - truth.qd)[1:-1].max() < 0.05


def test_sensor_files_readable(cohort):
    out, trials = cohort
    trial = read_sensor_trial(trials[0].sensor_file)
    assert trial.meta["synthetic"] is True and trial.n_samples == 600


def test_deterministic_and_seeded(tmp_path):
    kw = dict(subjects=1, trials=1, targets=("high",), weights=MIX)
    synth_cohort(tmp_path / "a", seed=7, **kw)
    synth_cohort(tmp_path / "b", seed=7, **kw)
    files = lambda d: {p.relative_to(d).as_posix(): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}  # noqa: E731
    a, b = files(tmp_path / "a"), files(tmp_path / "b")
    assert WEIGHTS_FILE in a and a == b


def test_bad_weights_before_any_file(tmp_path):
    for weights, match in [({"power": 0.7, "com": 0.4}, "summing"), ({"foo": 1.0}, "unknown"),
                           ({"power": -0.5, "com": 1.5}, "≥ 0")]:
        with pytest.raises(ParameterError, match=match):
            synth_cohort(tmp_path / "x", subjects=1, weights=weights)
    with pytest.raises(ParameterError, match="--weight-sd"):
        synth_cohort(tmp_path / "x", subjects=1, weights=MIX, weight_sd=0.5)
    assert not (tmp_path / "x").exists()
