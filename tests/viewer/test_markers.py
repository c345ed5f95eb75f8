"""A marker trial's measured and model markers as the viewer packs them: the raw file's markers in the model's
world as ingest placed them, and the forward kinematics of the angles ingest solved."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from reachlab.body.forward_kinematics import segment_poses
from reachlab.ingest.layout import load_trials
from reachlab.io.marker_trial import read_marker_trial
from reachlab.synth.markers import LAB_ANKLE_XY_M
from reachlab.viewer.markers import MarkerSolver, trial_markers
from reachlab.viewer.pack import POINT_STEP_M, pack, unpack_markers
from reachlab.viewer.plates import ingest_config
from reachlab.viewer.study import trial_clips

TRIAL = "S01_middle_1"


@pytest.fixture(scope="module")
def solved(marker_study):
    raw, processed = marker_study
    return MarkerSolver(raw, ingest_config(processed)).trial(f"{TRIAL}.c3d")


@pytest.fixture(scope="module")
def clip(marker_study):
    raw, processed = marker_study
    return next(c for c in trial_clips(processed, subjects_csv=raw / "subjects.csv") if c.info["id"] == TRIAL)


def _raw_markers(raw, labels) -> np.ndarray:
    trial = read_marker_trial(raw / f"{TRIAL}.c3d")
    return trial.markers[:, [trial.labels.index(n) for n in labels]]


def test_measured_markers_are_the_raw_files_in_the_models_world(marker_study, solved, clip):
    raw, _ = marker_study
    x_lab = _raw_markers(raw, solved.labels)
    # the lab → model placement ingest uses for the trial's plates and hand loads (model = R (lab − origin))
    np.testing.assert_allclose(clip.markers["measured"], solved.lab.points(x_lab), rtol=0, atol=1e-9)
    # and the synthetic lab's own truth: the model world shifted by LAB_ANKLE_XY_M, same axes, floor at 0
    np.testing.assert_allclose(clip.markers["measured"], x_lab - [*LAB_ANKLE_XY_M, 0.0], rtol=0, atol=1e-7)
    assert clip.markers["labels"] == list(solved.labels) and len(solved.labels) == 30   # every Plug-in Gait marker


def test_model_markers_are_the_forward_kinematics_of_the_solved_angles(marker_study, solved, clip):
    _, processed = marker_study
    poses = segment_poses(solved.subject.body, solved.q)
    expected = np.stack([poses.R[j] @ local + poses.p[j]
                         for j, local in (solved.subject.sites[n] for n in solved.labels)], axis=1)
    np.testing.assert_allclose(clip.markers["model"], expected, rtol=0, atol=1e-9)
    # the solved angles are the ingest's: their markers give the trial's marker_rmse_mm, shown in the info panel
    d = np.linalg.norm(clip.markers["model"] - clip.markers["measured"], axis=2)
    rmse_mm = 1000 * np.sqrt(np.mean(d ** 2))
    row = load_trials(processed).set_index("trial_id").loc[TRIAL]
    assert rmse_mm == pytest.approx(float(row["marker_rmse_mm"]), rel=1e-9)
    assert clip.info["marker_rmse_mm"] == pytest.approx(float(row["marker_rmse_mm"]), rel=1e-12)
    assert 0 < rmse_mm < 3.0


def test_the_packed_markers_decode_within_half_a_step_and_keep_occlusions(clip):
    measured = clip.markers["measured"].copy()
    measured[5:9, 3] = np.nan                                     # an occluded marker for four frames
    clip = replace(clip, markers={**clip.markers, "measured": measured})
    meta, data = pack([clip])
    got = unpack_markers(meta, data)[0]
    assert meta[0]["markers"] == clip.markers["labels"]
    for kind in ("measured", "model"):
        np.testing.assert_array_equal(np.isnan(got[kind]), np.isnan(clip.markers[kind]))
        assert np.nanmax(np.abs(got[kind] - clip.markers[kind])) <= POINT_STEP_M / 2 + 1e-12


def test_no_markers_for_other_trials_and_a_reason_when_they_cannot_be_solved(marker_study):
    raw, processed = marker_study
    assert trial_markers(None, f"{TRIAL}.c3d", 600) == ({}, "")
    solver = MarkerSolver(raw, ingest_config(processed))
    markers, note = trial_markers(solver, "S09_middle_1.c3d", 600)
    assert markers == {} and note.startswith("markers not shown:") and "S09_middle_1.c3d" in note
    markers, note = trial_markers(solver, f"{TRIAL}.c3d", 599)
    assert markers == {} and "expected 599 frames" in note


def test_without_the_input_folder_the_page_says_why_no_markers(marker_study):
    _, processed = marker_study
    clip = next(c for c in trial_clips(processed) if c.info["id"] == TRIAL)
    assert clip.markers == {} and "--subjects" in clip.info["markers_note"]
