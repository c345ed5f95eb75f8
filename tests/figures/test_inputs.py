"""reachlab.figures.inputs: StudyCurves, what the figures draw from (validation, memoised summaries)."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import reachlab.trajectory.curves as curves
from reachlab.errors import ReachlabError
from reachlab.figures import StudyCurves, draw_figure, experiment_summary, figure5, figure6


def _fresh(study) -> StudyCurves:
    """The shared study's tables in a new StudyCurves (an empty memo)."""
    return StudyCurves(experiment=dict(study.experiment), simulations=dict(study.simulations),
                       target_positions=dict(study.target_positions))


def test_summary_is_memoised_and_equals_experiment_summary(study):
    st = _fresh(study)
    pos = st.target_position("high")
    s = st.summary("high", "hand_dist", n_points=51)
    assert st.summary("high", "hand_dist", n_points=51) is s
    assert st.summary("high", "hand_dist", n_points=51, target_position=pos) is s, "default position = study's"
    ref = experiment_summary(st.trials("high"), "hand_dist", n_points=51, target_position=pos)
    np.testing.assert_array_equal(s.mean, ref.mean)
    np.testing.assert_array_equal(s.se, ref.se)
    assert (s.n, s.mean_duration_s) == (ref.n, ref.mean_duration_s)
    assert st.summary("high", "hand_dist") is not s and st.summary("high", "hand_dist").pct.size == 101
    assert st.summary("high", "hand_dist", target_position=pos + 0.1) is not st.summary("high", "hand_dist")
    with pytest.raises(ValueError):
        s.mean[0] = 0.0  # shared between figures: read-only
    with pytest.raises(ReachlabError, match="at least one experimental trial"):
        st.summary("nowhere", "hand_speed")


def test_redrawing_figures_reuses_summaries(study, monkeypatch):
    st = _fresh(study)
    calls = []
    real = curves.experiment_summary
    monkeypatch.setattr(curves, "experiment_summary", lambda *a, **k: calls.append(a[1]) or real(*a, **k))
    for name in ("figure2", "figure3", "figure4", "figure6"):
        draw_figure(name, st)
    first = len(calls)
    # figure2: 4 quantities, figure3: hand_pos, figure4: com_disp, figure6: power; each once per target
    assert first == 7 * len(st.targets), calls
    for name in ("figure2", "figure3", "figure4", "figure6"):  # the report draws them again
        draw_figure(name, st)
    assert len(calls) == first, "second drawing must not recompute experimental summaries"


def test_study_validation_messages(study):
    with pytest.raises(ReachlabError, match="no simulations"):
        StudyCurves(experiment={}, simulations={})
    good = study.simulation("high", "power")
    with pytest.raises(ReachlabError, match="time_s"):
        StudyCurves(experiment={}, simulations={("high", "power"): good.drop(columns=["time_s"])})
    with pytest.raises(ReachlabError, match=r"\(target, cost\)"):
        StudyCurves(experiment={}, simulations={"high": good})
    broken = StudyCurves(experiment={}, simulations={("high", "power"): good.drop(columns=["total_abs_power_W"])})
    with pytest.raises(ReachlabError, match=r"simulations\[\('high', 'power'\)\].*total_abs_power_W"):
        figure6(broken)
    no_lm = good[[c for c in good.columns if not c.startswith("lm_")]]
    with pytest.raises(ReachlabError, match="landmark"):
        figure5(StudyCurves(experiment={}, simulations={("high", "power"): no_lm}))


def test_synthetic_comes_from_the_trials_or_is_given(study):
    """``synthetic`` from the trial tables' ``attrs['synthetic']`` (any trial), else as given; never assumed."""
    assert _fresh(study).synthetic is False
    trials = {t: [df.copy() for df in dfs] for t, dfs in study.experiment.items()}
    assert all(not df.attrs.get("synthetic") for dfs in trials.values() for df in dfs)
    trials["low"][1].attrs["synthetic"] = True
    marked = StudyCurves(experiment=trials, simulations=dict(study.simulations))
    assert marked.synthetic is True
    trials["low"][1].attrs["synthetic"] = False
    assert StudyCurves(experiment=trials, simulations=dict(study.simulations)).synthetic is False
    assert StudyCurves(experiment={}, simulations=dict(study.simulations), synthetic=True).synthetic is True
    assert StudyCurves(experiment=marked.experiment, simulations=marked.simulations, synthetic=False).synthetic is False
    again = dataclasses.replace(study, synthetic=True)  # the study's own read-only mappings are accepted
    assert again.synthetic is True and again.targets == study.targets and again.costs == study.costs
    with pytest.raises(ReachlabError, match=r"synthetic: expected True, False or None.*'yes'"):
        StudyCurves(experiment={}, simulations=dict(study.simulations), synthetic="yes")
