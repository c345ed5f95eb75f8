"""reachlab.synth.calibration: the default cohort's between-subject variability against the paper.

Aim (issue 14, point 4): for every Table 3 COM AP/ML and Table 4 energy cell of the 15-subject
cohort (seed 0, as ``reachlab demo`` makes it), the mean within one paper SEM of the paper's mean
and the SEM within a factor 1.5 of the paper's.  Computed on the cohort's true motions with
reachlab's own inverse dynamics and movement metrics (~10 s).
"""
from __future__ import annotations

import numpy as np
import pytest

import reachlab as rl
from reachlab.io import read_subjects
from reachlab.signals.metrics import movement_metrics
from reachlab.stats.reference import load_reference
from reachlab.synth import read_truth, synth_cohort
from reachlab.synth.calibration import CALIBRATED_METRICS, cohort_summary, truth_metrics

SEM_FACTOR = 1.5


@pytest.fixture(scope="module")
def table():
    summary = cohort_summary(truth_metrics(subjects=15, seed=0, trials=3)).set_index(["target", "metric"])
    paper = load_reference("paper", metrics=list(CALIBRATED_METRICS)).set_index(["target", "metric"])
    return summary.join(paper[["mean", "sem"]].add_suffix("_paper"))


@pytest.mark.parametrize("metric", ["com_ap_mm", "com_ml_mm"])
def test_com_cells_meet_the_aim(table, metric):
    cells = table.xs(metric, level="metric")
    assert len(cells) == 3 and (cells["n"] == 15).all()
    assert ((cells["mean"] - cells["mean_paper"]).abs() <= cells["sem_paper"]).all(), cells
    ratio = cells["sem"] / cells["sem_paper"]
    assert ((ratio >= 1 / SEM_FACTOR) & (ratio <= SEM_FACTOR)).all(), cells


def test_energy_means_within_one_paper_sem(table):
    cells = table.xs("total_energy_J", level="metric")
    assert ((cells["mean"] - cells["mean_paper"]).abs() <= cells["sem_paper"]).all(), cells
    assert (cells["mean"].diff().dropna() > 0).all()  # high < middle < low, as in the paper


@pytest.mark.xfail(strict=True, reason="known gap: the paper's energy SEMs (12.4/21.5/61.3 J, i.e. subject SDs of "
                   "48/83/238 J for means of 28/51/99 J) need a few subjects at several times the mean; the cohort's "
                   "true energies stay within a factor ~2.6 of each other (high target 23.8-61.9 J; SEM ratio "
                   "~0.2-0.3); what was tried: reachlab.synth.subject_style")
def test_energy_sems_within_the_factor(table):
    ratio = table.xs("total_energy_J", level="metric")["sem"] / table.xs("total_energy_J", level="metric")["sem_paper"]
    assert ((ratio >= 1 / SEM_FACTOR) & (ratio <= SEM_FACTOR)).all(), ratio


def test_truth_metrics_are_those_of_the_written_truth(tmp_path):
    # the calibration sees the same motions synth_cohort writes (same streams), metrics recomputed from the files
    kw = dict(subjects=2, seed=0, trials=1, targets=("low",))
    per_trial = truth_metrics(**kw)
    trials = synth_cohort(tmp_path, noise=False, **kw)
    subjects = read_subjects(tmp_path / "subjects.csv").set_index("subject")
    for t, row in zip(trials, per_trial.itertuples(index=False)):
        tr = read_truth(t.truth_file)
        s = subjects.loc[tr.meta["subject"]]
        body = rl.build_body(rl.Subject(s["mass_kg"], s["height_m"], s["sex"]))
        dyn = rl.inverse_dynamics(body, tr.q, tr.qd, tr.qdd)
        m = movement_metrics(tr.time_s, dyn.power, dyn.com, dyn.hand, rl.target_position(body, "low"),
                             onset=tr.onset, contact=tr.contact)
        assert row.subject == tr.meta["subject"]
        for metric in CALIBRATED_METRICS:
            assert getattr(row, metric) == pytest.approx(m[metric], rel=1e-9, abs=1e-9)
    assert np.isfinite(per_trial["total_energy_J"]).all()
