"""reachlab.io.processed: the processed folder's names and readers (no pipeline, no Pinocchio)."""
from __future__ import annotations

import subprocess
import sys

import pandas as pd
import pytest

from reachlab.errors import FileFormatError, ParameterError
from reachlab.io import processed as pr


def test_readers_round_trip_and_name_what_is_missing(tmp_path):
    trials = pd.DataFrame({"trial_id": ["S01_high_1"], "ok": [True]})
    trials.to_parquet(tmp_path / pr.TRIALS_FILE)
    pd.testing.assert_frame_equal(pr.load_trials(tmp_path), trials)
    with pytest.raises(ParameterError, match=rf"expected .*{pr.SUBJECT_MEANS_FILE} \(run 'reachlab ingest' first\)"):
        pr.load_subject_means(tmp_path)
    (tmp_path / pr.TARGET_SUMMARY_FILE).write_bytes(b"PAR1 not parquet")
    with pytest.raises(FileFormatError, match=rf"{pr.TARGET_SUMMARY_FILE}: cannot read as Parquet"):
        pr.load_target_summary(tmp_path)
    traj = pd.DataFrame({"time_s": [0.0, 0.01]})
    path = pr.trajectory_path(tmp_path, "S01_high_1")
    assert path == tmp_path / pr.TRAJECTORY_DIR / "S01_high_1.parquet"
    path.parent.mkdir()
    traj.to_parquet(path)
    pd.testing.assert_frame_equal(pr.load_trajectory(tmp_path, "S01_high_1"), traj)
    with pytest.raises(ParameterError, match=r"trial_id: expected one of \['S01_high_1'\] .* got 'S01_high_2'"):
        pr.load_trajectory(tmp_path, "S01_high_2")


def test_the_layout_names_are_these():
    from reachlab.ingest import layout

    assert (layout.TRIALS_FILE, layout.SUBJECT_MEANS_FILE, layout.load_trials) == (
        pr.TRIALS_FILE, pr.SUBJECT_MEANS_FILE, pr.load_trials)


def test_the_t_test_tables_do_not_load_the_pipeline_or_pinocchio():
    code = "import sys, reachlab.stats.tables; print(sorted({'pinocchio', 'reachlab.ingest'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
