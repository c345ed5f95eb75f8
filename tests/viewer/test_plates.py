"""A trial's force plates as the viewer and the quality pages place them: model-frame files as they are, lab-frame
files (the marker cohort's plates, measured in the lab) through the lab frame the ingest recorded in the trial."""
from __future__ import annotations

import numpy as np
import pytest

from reachlab.ingest.layout import load_trials
from reachlab.ingest.plates import read_plate_file
from reachlab.synth.markers import LAB_ANKLE_XY_M
from reachlab.ingest.layout import trial_lab_frame
from reachlab.viewer.plates import grf_curves, ingest_config, trial_plates

TRIAL = "S01_middle_1"


def _clock(processed):
    row = load_trials(processed).set_index("trial_id").loc[TRIAL]
    return row, np.arange(int(row["n_samples"])) / 120.0


def test_the_marker_trial_records_the_lab_frame_the_markers_gave(marker_study):
    _, processed = marker_study
    lab = trial_lab_frame(processed, TRIAL)
    assert lab is not None
    np.testing.assert_allclose(lab.rotation @ lab.rotation.T, np.eye(3), atol=1e-9)
    # the synthetic lab has the model's axes and the ankles above (0.6, 0.8) on its floor
    np.testing.assert_allclose(lab.rotation, np.eye(3), atol=2e-3)
    np.testing.assert_allclose(lab.origin_lab_m, [*LAB_ANKLE_XY_M, 0.0], atol=5e-3)


def test_sensor_trials_without_a_lab_record_none(view_study):
    _, processed, _ = view_study
    tid = str(load_trials(processed)["trial_id"].iloc[0])
    assert trial_lab_frame(processed, tid) is None


def test_lab_frame_plates_land_where_the_lab_file_puts_them_in_the_models_world(marker_study):
    raw, processed = marker_study
    row, t = _clock(processed)
    cfg = ingest_config(processed)
    curves, note = grf_curves(raw, f"{TRIAL}.c3d", t, cfg, lab=trial_lab_frame(processed, TRIAL))
    assert note == "" and set(curves) == {"cop_x_m", "cop_y_m", "grf_x_N", "grf_y_N", "grf_z_N"}
    # the body weight the ingest read from the same plates
    np.testing.assert_allclose(np.median(curves["grf_z_N"]) / 9.81, row["plate_mass_kg"], rtol=0.03)
    # the lab file's net COP, moved by the synthetic lab's known offset (an independent placement)
    plates = read_plate_file(raw / f"{TRIAL}_grf.mot")
    fz = np.stack([p.grf_N[:, 2] for p in plates])
    cop_lab = np.nansum([p.cop_m * p.grf_N[:, 2:3] for p in plates], axis=0) / fz.sum(0)[:, None]
    truth = np.stack([np.interp(t, plates[0].time_s, cop_lab[:, k] - off) for k, off in enumerate(LAB_ANKLE_XY_M)], 1)
    got = np.stack([curves["cop_x_m"], curves["cop_y_m"]], 1)
    assert np.max(np.abs(got - truth)) < 5e-3


def test_lab_frame_plates_without_a_lab_are_refused_with_the_reason(marker_study):
    raw, processed = marker_study
    _, t = _clock(processed)
    with pytest.raises(ValueError, match="lab frame"):
        trial_plates(raw, f"{TRIAL}.c3d", t, ingest_config(processed))
    curves, note = grf_curves(raw, f"{TRIAL}.c3d", t, ingest_config(processed))
    assert curves == {} and note.startswith("force plates not shown:") and "lab frame" in note
