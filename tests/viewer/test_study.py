"""Study clips: each trial with its subject's body and target, the means, the main simulation run per strategy."""
from __future__ import annotations

import numpy as np
import pytest

from reachlab.body.anthropometry import Subject, _relative_params
from reachlab.body.model import build_body
from reachlab.body.targets import target_position
from reachlab.errors import ParameterError
from reachlab.io.subjects import read_subjects
from reachlab.viewer.study import (ANKLE_FROM_HEEL, _main_run, base_of_support, find_subjects, simulation_clips,
                                   trial_clips)


def test_trials_have_their_subjects_target_and_the_means_follow(view_study):
    raw, processed, _ = view_study
    assert find_subjects(processed) == raw / "subjects.csv"
    clips = trial_clips(processed, subjects_csv=raw / "subjects.csv")
    assert [c.info["kind"] for c in clips] == ["trial", "mean", "mean"]
    assert [c.info["subject"] for c in clips] == ["S01", "S01", "all"]
    row = read_subjects(raw / "subjects.csv").iloc[0]
    body = build_body(Subject(float(row.mass_kg), float(row.height_m), str(row.sex)))
    np.testing.assert_allclose(clips[0].info["target_m"], target_position(body, "middle"), atol=1e-12)
    assert clips[0].info["synthetic"] and clips[1].info["synthetic"]
    assert "subjects.csv" in clips[0].info["body"]
    # without the subjects table: the stature of the standing posture, said so
    est = trial_clips(processed)[0]
    assert est.info["height_m"] == pytest.approx(float(row.height_m), abs=0.02)
    assert "standing posture" in est.info["body"]


def test_base_of_support_is_the_feet_around_the_ankle():
    bos = np.array(base_of_support(1.75, "male"))
    length = _relative_params("foot", "male")["length_rel"] * 1.75
    assert bos[:, 0].min() == pytest.approx(-ANKLE_FROM_HEEL * length)
    assert bos[:, 0].max() - bos[:, 0].min() == pytest.approx(length)
    assert bos[:, 1].min() == pytest.approx(-bos[:, 1].max()) and bos[:, 1].max() > 0


def test_simulations_one_clip_per_strategy_with_the_body_target(view_study, body):
    _, _, sims = view_study
    clips = simulation_clips(sims)
    assert sorted(c.info["cost"] for c in clips) == ["error", "min-jerk"]
    for c in clips:
        np.testing.assert_allclose(c.info["target_m"], target_position(body, "middle"), atol=1e-12)
    jerk = next(c for c in clips if c.info["cost"] == "min-jerk")
    assert jerk.info.get("hand_only") and not next(c for c in clips if c.info["cost"] == "error").info.get("hand_only")
    with pytest.raises(ParameterError, match="runs/"):
        simulation_clips(sims / "runs")


def _rec(formulation, plane, start, converged=True, cost="power"):
    return {"formulation": formulation, "converged": converged, "key": f"{formulation}{plane}{start}",
            "spec": {"cost": cost, "start": start, "settings": {"target_plane": plane}}}


def test_the_main_run_is_start_0_of_the_comparison_formulation_and_plane():
    recs = [_rec("paper", "protocol", 1), _rec("constrained", "protocol", 0), _rec("paper", "midsagittal", 0),
            _rec("paper", "protocol", 0)]
    assert _main_run(recs, "paper", "protocol") is recs[3]
    assert _main_run(recs, "constrained", "protocol") is recs[1]
    assert _main_run(recs, "paper", "midsagittal") is recs[2]
    jerk = [_rec("paper", "protocol", 0, cost="min-jerk"), _rec("closed-form", "protocol", 0, cost="min-jerk")]
    assert _main_run(jerk, "paper", "protocol") is jerk[1]


def test_trials_carry_the_ground_reaction_of_their_plates(view_study):
    raw, processed, _ = view_study
    from reachlab.ingest.layout import load_trials

    row = load_trials(processed).iloc[0]
    trial = trial_clips(processed, subjects_csv=raw / "subjects.csv")[0]
    quiet = slice(0, int(row["onset_idx"]))
    weight = float(np.mean(trial.curves["grf_z_N"][quiet]))
    assert weight == pytest.approx(float(row["plate_mass_kg"]) * 9.81, rel=0.01)  # the ingest's own plate mass
    bos = np.array(trial.info["bos"])
    assert bos[:, 0].min() < np.mean(trial.curves["cop_x_m"][quiet]) < bos[:, 0].max()
    assert trial.info["plates_note"] == ""
    assert "grf_z_N" not in trial_clips(processed)[0].curves  # no raw folder known: no plates
