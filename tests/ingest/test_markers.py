"""Marker trials end to end (reachlab.ingest.markers, worker, lab plates): the acceptance of issue 22 on synthetic
markers with known truth, and on the real quiet-standing Plug-in Gait trial of tests/data/vua-static."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from reachlab.ingest import ingest, load_trials
from reachlab.settings import IngestSettings
from reachlab.io import read_subjects
from reachlab.study.recovery import truth_errors

MARKERS = dict(kind="markers", static_file="{subject}_static.c3d", force_plates="{stem}_grf.mot",
               hand_loads="{stem}_hands.mot")
#: a short filter: the paper's 0.51 s window flattens the reach's accelerations (README, "Findings"): the top-down
#: moments then differ from the plates by the filter's bias, whatever the kinematics (benchmarks/bench_markers.py)
SHORT_WINDOW_S = 21 / 120


def _truth_errors(root, processed, *, load_kg=0.0, filtered=False):
    e = truth_errors(root, processed, load_kg=load_kg, filtered=filtered)
    return e.angles_deg, e.moments_Nm


def test_noise_free_markers_give_the_true_angles_and_moments(marker_cohort, tmp_path):
    out = tmp_path / "p"
    rep = ingest(marker_cohort / "markers" / "c3d", out, settings=IngestSettings(**MARKERS))
    assert rep.exit_code == 0 and len(rep.ok) == 3, rep.failed
    angles, _ = _truth_errors(marker_cohort, out, load_kg=10.0)
    assert all(v <= 2.0 for v in angles.values()), angles           # issue 22: ≤ 2° noise-free
    _, moments = _truth_errors(marker_cohort, out, load_kg=10.0, filtered=True)
    assert all(v <= 1.0 for v in moments.values()), moments         # what the markers cost: < 1 N·m
    trials = load_trials(out)
    assert (trials["marker_rmse_mm"] < 3.0).all() and (trials["feet_motion_mm"] < 5.0).all()
    assert trials["plate_mass_kg"].to_numpy() == pytest.approx(trials["plate_mass_kg"].iloc[0])
    rec = read_subjects(marker_cohort / "subjects.csv").iloc[0]
    assert trials["plate_mass_kg"].iloc[0] == pytest.approx(rec["mass_kg"] + 10.0, abs=0.05)   # body + object
    assert trials["synthetic"].all() and (trials["window_samples"] == 61).all()
    assert all("inverse kinematics" in n and "mean of the two legs" in n for n in trials["notes"])


def test_the_plates_and_the_hand_loads_agree_with_the_model(marker_cohort, tmp_path):
    cfg = IngestSettings(**MARKERS, window_s=SHORT_WINDOW_S)
    ingest(marker_cohort / "markers" / "c3d", tmp_path / "p", settings=cfg)
    _, moments = _truth_errors(marker_cohort, tmp_path / "p", load_kg=10.0)
    assert all(v <= 5.0 for v in moments.values()), moments         # issue 22: the true moments within 5 N·m
    trials = load_trials(tmp_path / "p")
    assert (trials["ankle_moment_rmse_Nm"] < 5.0).all(), trials["ankle_moment_rmse_Nm"]   # issue 22: ≤ 5 N·m
    assert (trials["ankle_moment_r"] > 0.99).all()
    # without the hand loads the model misses the object: the plates carry 10 kg more than the top-down model
    ingest(marker_cohort / "markers" / "c3d", tmp_path / "q", settings=IngestSettings(**{**MARKERS, "hand_loads": None},
                                                                                   window_s=SHORT_WINDOW_S))
    assert (load_trials(tmp_path / "q")["ankle_moment_rmse_Nm"] > 20.0).all()


def test_trc_files_ingest_like_c3d(marker_cohort, tmp_path):
    ingest(marker_cohort / "markers" / "c3d", tmp_path / "c", settings=IngestSettings(**MARKERS))
    ingest(marker_cohort / "markers" / "trc", tmp_path / "t", settings=IngestSettings(**{**MARKERS,
                                                                                      "static_file": "{subject}_static.trc"}))
    c, t = load_trials(tmp_path / "c"), load_trials(tmp_path / "t")
    np.testing.assert_allclose(c["peak_hand_speed_m_s"], t["peak_hand_speed_m_s"], rtol=1e-6)
    assert not t["synthetic"].any()          # a TRC file cannot say it is synthetic: the C3D's REACHLAB group does


def test_ten_mm_of_marker_noise(noisy_marker_cohort, tmp_path):
    ingest(noisy_marker_cohort / "markers" / "c3d", tmp_path / "p", settings=IngestSettings(**{**MARKERS, "hand_loads": None}))
    angles, _ = _truth_errors(noisy_marker_cohort, tmp_path / "p")
    assert all(v <= 4.0 for v in angles.values()), angles            # issue 22: ≤ 4° with 10 mm noise
    _, moments = _truth_errors(noisy_marker_cohort, tmp_path / "p", filtered=True)
    # the noise's share of the moments (measured 6.6, 4.0, 2.0, 1.2 N·m): the ankle's carries the whole body's
    assert moments["ankle"] <= 8.0 and all(moments[j] <= 5.0 for j in ("knee", "hip", "lumbar")), moments
    assert (load_trials(tmp_path / "p")["marker_rmse_mm"].between(5.0, 12.0)).all()   # the noise shows


def test_segment_fits_alone(marker_cohort, tmp_path):
    ingest(marker_cohort / "markers" / "c3d", tmp_path / "p", settings=IngestSettings(**MARKERS, marker_method="segments"))
    angles, _ = _truth_errors(marker_cohort, tmp_path / "p", load_kg=10.0)
    assert all(v <= 2.0 for v in angles.values()), angles
    assert all("segment-wise rigid fits" in n for n in load_trials(tmp_path / "p")["notes"])


def test_the_real_standing_trial_agrees_with_its_force_plates(vua, tmp_path):
    raw, cfg = vua
    rep = ingest(raw, tmp_path / "p", settings=cfg)
    assert rep.exit_code == 0 and rep.static == ("vua_stand_1.c3d",), rep.failed
    row = load_trials(tmp_path / "p").iloc[0]
    assert row["movement"] == "none" and row["target"] == "stand" and row["window_samples"] == 25   # 0.5 s at 50 Hz
    assert row["marker_rmse_mm"] <= 15.0                               # issue 22: ≤ 15 mm
    assert row["ankle_moment_rmse_Nm"] <= 5.0                         # issue 22: bottom-up = top-down within 5 N·m
    assert row["plate_mass_kg"] == pytest.approx(81.7, abs=0.1)      # the plates' 81.7 kg beside the given 81.0
    assert row["feet_motion_mm"] < 5.0 and "lab axes detected from the static trial: subject facing +x, +z up" in row["notes"]
