"""reachlab.synth.subject_style: subjects' styles (standardised scores) and their desired COM displacements."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachlab.synth import SubjectStyle, draw_styles
from reachlab.synth.subject_style import AP_GAIN, COM_AP_MM, COM_ML_MM, DEPTH_SD, TRIAL_COM_SD_MM, standardised_scores


@settings(max_examples=30, deadline=None)
@given(st.integers(3, 40), st.integers(1, 4), st.integers(0, 2**32 - 1))
def test_scores_are_exactly_standardised(n, k, seed):
    z = standardised_scores(np.random.default_rng(seed), n, k)
    assert z.shape == (n, k)
    np.testing.assert_allclose(z.mean(axis=0), 0.0, atol=1e-12)
    np.testing.assert_allclose(z.std(axis=0, ddof=1), 1.0, rtol=1e-12)


def test_desired_com_follows_the_paper_table():
    rng = np.random.default_rng(1)
    avg = np.array([SubjectStyle().com_m("low", rng) for _ in range(4000)]) * 1000
    assert avg.mean(axis=0) == pytest.approx([COM_AP_MM["low"][0], COM_ML_MM["low"][0]], abs=0.5)
    assert avg.std(axis=0) == pytest.approx([TRIAL_COM_SD_MM] * 2, rel=0.05)
    forward = np.array([SubjectStyle(com_ap_z=1.0).com_m("high", rng) for _ in range(2000)])[:, 0] * 1000
    assert forward.mean() == pytest.approx(COM_AP_MM["high"][0] + AP_GAIN * COM_AP_MM["high"][1], abs=1.0)
    assert SubjectStyle(depth_z=2.0).knee_scale == pytest.approx(np.exp(2 * DEPTH_SD))


def test_draw_styles():
    styles = draw_styles(15, np.random.default_rng(0))
    z = np.array([[s.com_ap_z, s.com_ml_z, s.depth_z] for s in styles])
    np.testing.assert_allclose(z.std(axis=0, ddof=1), 1.0)
    assert len(draw_styles(1, np.random.default_rng(0))) == 1


def test_the_cohorts_com_targets_are_table_3s_experiment_row():
    """Table 3 of the paper, "Experiment" rows (mean ± SEM of 15 subjects, mm): AP 58.7±17.9, 67.8±20.8, 86.6±21.2;
    ML −8.5±6.7, −7.1±6.8, 3.5±7.1 — the synthetic cohort draws subjects around these (SD = SEM·√15)."""
    published = {"ap": {"high": (58.7, 17.9), "middle": (67.8, 20.8), "low": (86.6, 21.2)},
                 "ml": {"high": (-8.5, 6.7), "middle": (-7.1, 6.8), "low": (3.5, 7.1)}}
    for table, ours in (("ap", COM_AP_MM), ("ml", COM_ML_MM)):
        assert set(ours) == {"high", "middle", "low"}
        for target, (mean, sem) in published[table].items():
            assert ours[target][0] == mean and ours[target][1] == pytest.approx(sem * 15 ** 0.5, rel=1e-15)
