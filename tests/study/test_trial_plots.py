"""Per-trial quality pages: the plate moments recomputed here agree with the ingest's own plate check; one page
per ok trial; a bad trial id is named."""
from __future__ import annotations

import numpy as np
import pytest

from reachlab.errors import ParameterError
from reachlab.ingest import ingest
from reachlab.ingest.layout import load_trajectory, load_trials
from reachlab.io.subjects import read_subjects
from reachlab.study.trial_plots import _ingest_config, _trial_body, plate_moments, trial_figure, write_trial_plots
from reachlab.viewer.markers import MarkerSolver
from reachlab.ingest.layout import trial_lab_frame
from tests.viewer.conftest import marker_study, view_study  # noqa: F401  (tiny synthetic studies with plates)


def test_plate_moments_agree_with_the_ingest_plate_check(view_study):
    raw, processed, _ = view_study
    row = load_trials(processed).iloc[0].to_dict()
    table = load_trajectory(processed, row["trial_id"])
    got = plate_moments(table, row, raw, _ingest_config(processed), read_subjects(raw / "subjects.csv"))
    assert got is not None
    w = slice(int(row["onset_idx"]), int(row["contact_idx"]) + 1)
    r = np.corrcoef(got["bottom_up_Nm"][w], got["top_down_Nm"][w])[0, 1]
    assert r == pytest.approx(row["ankle_moment_r"], abs=1e-6)  # the same Pearson r as trials.parquet


def test_pages_for_every_ok_trial(view_study, tmp_path):
    raw, processed, _ = view_study
    rep = write_trial_plots(processed, raw_dir=raw, out_dir=tmp_path, formats=("pdf", "png"))
    assert list(rep.written) == ["S01_middle_1"] and not rep.failed
    assert (tmp_path / "S01_middle_1.pdf").is_file() and (tmp_path / "S01_middle_1.png").is_file()
    rep = write_trial_plots(processed, raw_dir=raw, trial_ids=["nope"], out_dir=tmp_path)
    assert rep.failed and "nope" in rep.failed[0][1] and "S01_middle_1" in rep.failed[0][1]


def test_without_the_raw_folder_the_plate_panel_says_so(view_study):
    _, processed, _ = view_study
    fig = trial_figure(processed, "S01_middle_1")
    assert any("no force plates" in t.get_text() for t in fig.axes[3].texts)
    with pytest.raises(ParameterError, match="TRIAL"):
        trial_figure(processed, "S99_high_1")


def test_a_marker_trials_lab_frame_plates_agree_with_the_ingest_plate_check(marker_study):
    """Plates measured in the lab (the marker cohort's) are placed by the recorded lab frame, about the ankle of
    the body the static trial scaled: the same bottom-up vs top-down r as the ingest's."""
    raw, processed = marker_study
    row = load_trials(processed).iloc[0].to_dict()
    table = load_trajectory(processed, row["trial_id"])
    cfg = _ingest_config(processed)
    got = plate_moments(table, row, raw, cfg, read_subjects(raw / "subjects.csv"),
                        lab=trial_lab_frame(processed, row["trial_id"]))
    w = slice(int(row["onset_idx"]), int(row["contact_idx"]) + 1)
    r = np.corrcoef(got["bottom_up_Nm"][w], got["top_down_Nm"][w])[0, 1]
    assert r == pytest.approx(row["ankle_moment_r"], abs=1e-6)
    fig = trial_figure(processed, row["trial_id"], raw_dir=raw)   # the page draws them, with no note
    texts = [t.get_text() for ax in fig.axes for t in ax.texts] + [t.get_text() for t in fig.texts]
    assert not any("plates not drawn" in t or "no force plates" in t for t in texts), texts


def test_a_marker_trials_page_uses_the_body_its_static_trial_scaled(marker_study):
    raw, processed = marker_study
    row = load_trials(processed).iloc[0].to_dict()
    cfg, subjects = _ingest_config(processed), read_subjects(raw / "subjects.csv")
    scaled = MarkerSolver(raw, cfg).trial(str(row["source"])).subject.body
    got = _trial_body(row, raw, cfg, subjects)
    for a, b in zip(got.segments, scaled.segments):
        np.testing.assert_array_equal(a.offset_m, b.offset_m)
        assert a.mass_kg == b.mass_kg


def test_the_real_standing_trials_page_draws_its_lab_plates_as_the_ingest_checked_them(vua, tmp_path):
    """Real data: the quiet-standing Plug-in Gait trial (tests/data/vua-static) with its plates as a described CSV
    in the lab (a 5 s clock offset) — the page reads, places and compares them as the ingest did."""
    raw, cfg = vua
    assert ingest(raw, tmp_path / "p", settings=cfg).exit_code == 0
    row = load_trials(tmp_path / "p").iloc[0].to_dict()
    table = load_trajectory(tmp_path / "p", row["trial_id"])
    got = plate_moments(table, row, raw, _ingest_config(tmp_path / "p"), read_subjects(raw / "subjects.csv"),
                        lab=trial_lab_frame(tmp_path / "p", row["trial_id"]))
    diff = got["bottom_up_Nm"] - got["top_down_Nm"]
    assert np.sqrt(np.mean(diff ** 2)) <= row["ankle_moment_rmse_Nm"] + 1e-9   # the flexion part of the 3-D RMSE
    lever_m = np.median(np.abs(got["bottom_up_Nm"])) / (row["plate_mass_kg"] * 9.81)
    assert 0.02 < lever_m < 0.15                        # quiet standing: the COP a few cm in front of the ankles
    r = np.corrcoef(got["bottom_up_Nm"], got["top_down_Nm"])[0, 1]
    assert r == pytest.approx(row["ankle_moment_r"], abs=1e-6)


def test_the_pages_of_one_run_calibrate_a_marker_subject_once(marker_study, monkeypatch):
    from reachlab.study import trial_plots

    raw, processed = marker_study
    made = []

    class Counting(MarkerSolver):
        def __init__(self, *a):
            made.append(a)
            super().__init__(*a)
    monkeypatch.setattr(trial_plots, "MarkerSolver", Counting)
    row = load_trials(processed).iloc[0].to_dict()
    cfg, subjects, cache = _ingest_config(processed), read_subjects(raw / "subjects.csv"), {}
    bodies = [_trial_body(row, raw, cfg, subjects, cache) for _ in range(3)]
    assert len(made) == 1 and bodies[0] is bodies[1] is bodies[2]
