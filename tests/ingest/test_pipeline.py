"""reachlab.ingest.pipeline: the stages of one trial, composable from Python, and their accuracy
against the synthetic ground truth."""
from __future__ import annotations

import numpy as np
import pytest

import reachlab as rl
from reachlab.errors import ReachlabError
from reachlab.ingest import hand_kinematics, process_angles, process_trial, smooth_angles, trial_id
from reachlab.io import lookup_subject, read_sensor_trial, read_subjects
from reachlab.kinematics import calibrate, joint_angles
from reachlab.settings import IngestSettings
from reachlab.signals.events import detect_events
from reachlab.signals.metrics import movement_metrics
from reachlab.synth import read_truth, synth_cohort
from reachlab.trajectory.schema import columns
from reachlab.vocabulary import DOF_NAMES


@pytest.fixture(scope="module")
def one(noisy_cohort):
    raw, trials = noisy_cohort
    trial = read_sensor_trial(trials[1].sensor_file)
    rec = lookup_subject(read_subjects(raw / "subjects.csv"), trial.subject)
    return trial, rl.build_body(rl.Subject(rec["mass_kg"], rec["height_m"], rec["sex"]))


def test_stages_compose_to_process_trial(one):
    trial, body = one
    ang = joint_angles(trial, calibrate(trial, static_s=0.5))
    sg = dict(window=IngestSettings().window_samples(trial.rate_hz), order=IngestSettings().order)
    sm = smooth_angles(ang, rate_hz=trial.rate_hz, **sg)
    dyn = rl.inverse_dynamics(body, sm.q, sm.qd, sm.qdd)
    hk = hand_kinematics(dyn.hand, rate_hz=trial.rate_hz, **sg)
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
        process_trial(trial, body, settings=IngestSettings(static_s=2.0))


def test_leg_setting_changes_the_leg_only(one):
    trial, body = one
    a = process_trial(trial, body, settings=IngestSettings(leg="right"))
    b = process_trial(trial, body, settings=IngestSettings(leg="left"))
    m = process_trial(trial, body)
    assert np.allclose(m.smoothed.q[:, :9], 0.5 * (a.smoothed.q[:, :9] + b.smoothed.q[:, :9]), atol=1e-12)
    assert np.array_equal(a.smoothed.q[:, 9:], b.smoothed.q[:, 9:])
    assert not np.allclose(a.smoothed.q[:, 3], b.smoothed.q[:, 3])  # knee flexion differs


def test_trial_id_is_file_safe():
    assert trial_id("S 01/x", "high", 2) == "S-01-x_high_2"


# --- ground truth ------------------------------------------------------------
# Ground truth: the ingest pipeline on synthetic trials against inverse dynamics of the true motion.
#
# The truth is ``inverse_dynamics`` on the true q with analytic q̇, q̈ and the events of the ingest rule
# applied to the true hand speed.  Three settings:
#
# * noise-free sensors and a filter that does not limit accuracy (11 samples, order 6): every
#   stage (calibration, angles, dynamics, events, metrics) must meet the accuracy targets
#   (COM ≤ 2 mm, torques ≤ 5 % of each DoF's peak, events ≤ 2 samples);
# * noise-free sensors with the paper's 61-point 4th-order filter: the filter's own bias on a
#   ~0.65 s min-jerk reach (it spans 0.5 s) — it flattens peak torques by up to ≈ 34 % of the
#   DoF's peak (measured over synthetic seeds 0-7, 1 subject × 3 targets each: 23.5-34.2 %, worst
#   seed 3; RMS ≤ 4.4 %), onset 2-5 samples early and contact 1-4 samples late;
# * the paper's noise (0.5° per Euler angle) and filter: what an experiment would see (torque
#   errors dominated by the noise of the second derivative).
#
# Measured over the 15-subject cohort (135 trials) in the first setting: peak torque error ≤ 3.9 %
# of the DoF's peak, events exact, COM ≤ 0.001 mm.

FLEX = [DOF_NAMES.index(n) for n in ("ankle_flex", "knee_flex", "hip_flex", "lumbar_flex", "thoracic_flex",
                                     "r_shoulder_flex", "r_elbow_flex")]


def compare(cohort, cfg):
    """Per trial: dict of errors against the truth."""
    raw, trials = cohort
    subjects = read_subjects(raw / "subjects.csv")
    out = []
    for st in trials:
        trial, truth = read_sensor_trial(st.sensor_file), read_truth(st.truth_file)
        rec = lookup_subject(subjects, trial.subject)
        body = rl.build_body(rl.Subject(rec["mass_kg"], rec["height_m"], rec["sex"]))
        res = process_trial(trial, body, settings=cfg)
        dyn = rl.inverse_dynamics(body, truth.q, truth.qd, truth.qdd)
        m = movement_metrics(truth.time_s, dyn.power, dyn.com, dyn.hand, res.target, onset=truth.onset,
                             contact=truth.contact)
        w = cfg.window_samples(120.0)
        edge = slice(w // 2, -(w // 2))
        peak = np.abs(dyn.tau[edge]).max(axis=0)
        err = np.abs(res.dynamics.tau[edge] - dyn.tau[edge])
        big = peak >= 1.0  # N·m; DoFs with smaller moments (wrists, ...) are noise-level everywhere
        out.append({
            "com_mm": max(abs(res.row["com_ap_mm"] - m["com_ap_mm"]), abs(res.row["com_ml_mm"] - m["com_ml_mm"])),
            "events": max(abs(res.events.onset - truth.onset), abs(res.events.contact - truth.contact)),
            "tau_peak_rel": float((err.max(axis=0) / np.where(big, peak, np.inf)).max()),
            "tau_rms_rel": float((np.sqrt((err**2).mean(axis=0)) / np.where(big, peak, np.inf)).max()),
            "flex_rms_rel": float((np.sqrt((err[:, FLEX] ** 2).mean(axis=0)) / peak[FLEX]).max()),
            "angle_rmse_deg": float(np.rad2deg(np.sqrt(((res.smoothed.q - truth.q) ** 2).mean(axis=0))).max()),
            "energy_rel": abs(res.row["total_energy_J"] / m["total_energy_J"] - 1),
        })
    return {k: max(r[k] for r in out) for k in out[0]}


def test_pipeline_meets_targets_when_the_filter_is_not_limiting(clean_cohort):
    e = compare(clean_cohort, IngestSettings(window=11, order=6))
    assert e["com_mm"] <= 2.0
    assert e["events"] <= 2
    assert e["tau_peak_rel"] <= 0.05, e
    assert e["angle_rmse_deg"] < 0.01


#: synthetic seeds over which the paper filter's flattening of peak torques is bounded (see above)
FILTER_BIAS_SEEDS = range(8)


@pytest.mark.parametrize("seed", FILTER_BIAS_SEEDS)
def test_paper_filter_bias_without_noise(tmp_path, seed):
    e = compare((tmp_path, synth_cohort(tmp_path, subjects=1, seed=seed, trials=1, noise=False)), IngestSettings())
    # measured ≤ 2.10 mm over FILTER_BIAS_SEEDS (seed 7) since the cohort's COM excursions were
    # calibrated to the paper's Table 3 spread (larger AP/ML excursions, more smoothing bias)
    assert e["com_mm"] <= 2.3, e
    assert e["angle_rmse_deg"] < 0.1
    assert e["tau_rms_rel"] <= 0.05, e
    # the 0.5 s filter widens the ~0.65 s reach and flattens its accelerations (documented limits)
    assert e["events"] <= 4
    assert e["tau_peak_rel"] <= 0.36, e  # measured ≤ 0.342 over FILTER_BIAS_SEEDS (seed 3)


def test_paper_filter_with_sensor_noise(noisy_cohort):
    e = compare(noisy_cohort, IngestSettings())
    assert e["angle_rmse_deg"] < 0.5
    assert e["com_mm"] <= 4.0, e
    assert e["events"] <= 4
    # 0.5° white noise → SG second derivatives ≈ 47 × noise / dt²-scaled: torque noise dominates
    assert e["flex_rms_rel"] <= 0.25, e
    assert e["energy_rel"] <= 0.5, e


@pytest.mark.parametrize("order", [4, 6])
def test_metrics_agree_with_truth_in_sign_and_size(clean_cohort, order):
    e = compare(clean_cohort, IngestSettings(order=order))
    assert e["energy_rel"] < 0.1


def _standing_still(trial):
    """The trial with every sample equal to the first: a quiet-standing (static) trial."""
    import dataclasses

    hold = {k: np.repeat(v[:1], len(v), axis=0) for k, v in trial.orientation_rad.items()}
    pos = {k: np.repeat(v[:1], len(v), axis=0) for k, v in trial.position_m.items()}
    return dataclasses.replace(trial, orientation_rad=hold, position_m=pos)


def test_a_static_trial_is_ingested_with_movement_none(one):
    from reachlab.ingest.layout import STATIC, subject_means, trials_table

    trial, body = one
    still = _standing_still(trial)
    res = process_trial(still, body, source="stand.txt")
    row = res.row
    assert row["ok"] and row["movement"] == STATIC and res.events is None
    assert np.isnan(row["onset_s"]) and np.isnan(row["com_ap_mm"]) and np.isnan(row["movement_time_s"])
    assert row["peak_hand_speed_m_s"] < 1e-6 and "quiet standing (no movement: peak hand speed" in row["notes"]
    assert row["warnings"] == ""   # standing still is no warning
    assert np.isnan(row[f"q0_{DOF_NAMES[0]}"]) and len(res.table) == still.n_samples
    reach = process_trial(trial, body, source="reach.txt").row
    means = subject_means(trials_table([row, reach]))
    assert means["n_trials"].tolist() == [1] and means["com_ap_mm"].iloc[0] == pytest.approx(reach["com_ap_mm"])


def test_a_movement_without_a_reach_is_other_not_static(one):
    """Arms swinging throughout (as in gait): no onset, so no reach — ``movement = other`` with its reason in the
    notes, not "static"; a sensor trial (reach required) still fails."""
    from reachlab.ingest.layout import OTHER
    from reachlab.kinematics import JointAngles
    from reachlab.signals.events import EventError

    trial, body = one
    t = trial.time_s
    q = np.zeros((t.size, len(DOF_NAMES)))
    q[:, DOF_NAMES.index("r_shoulder_flex")] = 0.6 * np.sin(2 * np.pi * t / 1.1)
    q[:, DOF_NAMES.index("l_shoulder_flex")] = -0.6 * np.sin(2 * np.pi * t / 1.1)
    ang = JointAngles(t, q, (), "mean", {s: np.zeros((t.size, 9)) for s in "rl"})
    res = process_angles(trial, ang, body, source="swing.txt", reach_optional=True)
    assert res.row["movement"] == OTHER and res.events is None and np.isnan(res.row["movement_time_s"])
    assert "a movement without a reach (no movement onset" in res.row["notes"] and res.row["warnings"] == ""
    with pytest.raises(EventError, match="no movement onset"):
        process_angles(trial, ang, body, source="swing.txt")


def test_onset_and_contact_times_count_from_the_trials_first_sample(one):
    """A recording that starts at t = 2 s (a cut file): onset_s and contact_s are the same as from t = 0."""
    import dataclasses

    trial, body = one
    later = dataclasses.replace(trial, time_s=trial.time_s + 2.0)
    a, b = process_trial(trial, body).row, process_trial(later, body).row
    assert b["onset_idx"] == a["onset_idx"] and b["contact_idx"] == a["contact_idx"]
    assert b["onset_s"] == pytest.approx(a["onset_s"], abs=1e-12) and b["onset_s"] == pytest.approx(
        a["onset_idx"] / trial.rate_hz, abs=1e-9)
    assert b["contact_s"] == pytest.approx(a["contact_s"], abs=1e-12) and 0 < a["onset_s"] < a["contact_s"] < 5


def test_a_trial_of_exactly_the_window_length_is_filtered_and_one_shorter_is_refused(one):
    """The boundaries of the filter: window samples are enough (n == window), window − 1 are not; the order must be
    below the window (order == window refused, order == window − 1 accepted)."""
    import dataclasses

    from reachlab.ingest.pipeline import filter_window

    trial, _ = one

    def cut(n):
        return dataclasses.replace(trial, time_s=trial.time_s[:n],
                                   orientation_rad={k: v[:n] for k, v in trial.orientation_rad.items()},
                                   position_m={k: v[:n] for k, v in trial.position_m.items()})

    cfg = IngestSettings(window=11, order=4)
    assert filter_window(cfg, cut(11), "x") == 11
    with pytest.raises(ReachlabError, match="expected at least 11 samples, got 10"):
        filter_window(cfg, cut(10), "x")
    in_time = IngestSettings(window_s=5 / trial.rate_hz, order=4)
    assert filter_window(in_time, cut(20), "x") == 5
    with pytest.raises(ReachlabError, match="order = 5: expected below the filter window, 5 samples"):
        filter_window(dataclasses.replace(in_time, order=5), cut(20), "x")
