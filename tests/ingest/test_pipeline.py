"""reachlab.ingest.pipeline: the stages of one trial, composable from Python."""
from __future__ import annotations

import numpy as np
import pytest

import reachlab as rl
from reachlab.ingest.settings import IngestConfig
from reachlab.errors import ReachlabError
from reachlab.signals.events import detect_events
from reachlab.ingest import hand_kinematics, process_trial, smooth_angles, trial_id
from reachlab.io import lookup_subject, read_sensor_trial, read_subjects
from reachlab.kinematics import calibrate, joint_angles
from reachlab.trajectory.schema import columns


@pytest.fixture(scope="module")
def one(noisy_cohort):
    raw, trials = noisy_cohort
    trial = read_sensor_trial(trials[1].sensor_file)
    rec = lookup_subject(read_subjects(raw / "subjects.csv"), trial.subject)
    return trial, rl.build_body(rl.Subject(rec["mass_kg"], rec["height_m"], rec["sex"]))


def test_stages_compose_to_process_trial(one):
    trial, body = one
    ang = joint_angles(trial, calibrate(trial, static_s=0.5))
    sm = smooth_angles(ang, rate_hz=trial.rate_hz)
    dyn = rl.inverse_dynamics(body, sm.q, sm.qd, sm.qdd)
    hk = hand_kinematics(dyn.hand, rate_hz=trial.rate_hz)
    ev = detect_events(hk.speed)
    res = process_trial(trial, body)
    assert res.trial_id == "S01_middle_1"
    assert np.array_equal(res.smoothed.q, sm.q) and res.events == ev
    assert np.array_equal(columns(res.table, "tau"), dyn.tau)
    assert np.allclose(res.table["hand_speed_m_s"], hk.speed)
    row = res.row
    assert row["onset_idx"] == ev.onset and row["contact_idx"] == ev.contact and row["ok"]
    assert row["final_error_mm"] == pytest.approx(np.linalg.norm(dyn.hand[ev.contact] - res.target) * 1000)
    assert row["q0_hip_flex"] == sm.q[ev.onset, rl.DOF_NAMES.index("hip_flex")]
    assert 0.4 < row["movement_time_s"] < 0.9


def test_onset_inside_the_static_window_is_an_error(one):
    trial, body = one
    with pytest.raises(ReachlabError, match=r"inside the static calibration window.*static_s=2"):
        process_trial(trial, body, config=IngestConfig(static_s=2.0))


def test_leg_setting_changes_the_leg_only(one):
    trial, body = one
    a = process_trial(trial, body, config=IngestConfig(leg="right"))
    b = process_trial(trial, body, config=IngestConfig(leg="left"))
    m = process_trial(trial, body)
    assert np.allclose(m.smoothed.q[:, :9], 0.5 * (a.smoothed.q[:, :9] + b.smoothed.q[:, :9]), atol=1e-12)
    assert np.array_equal(a.smoothed.q[:, 9:], b.smoothed.q[:, 9:])
    assert not np.allclose(a.smoothed.q[:, 3], b.smoothed.q[:, 3])  # knee flexion differs


def test_trial_id_is_file_safe():
    assert trial_id("S 01/x", "high", 2) == "S-01-x_high_2"
