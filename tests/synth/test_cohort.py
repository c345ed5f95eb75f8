"""reachlab.synth: synthetic cohorts in the raw formats, with ground truth."""
from __future__ import annotations

import warnings

import numpy as np
import pytest

import reachlab as rl
from reachlab.body.forward_kinematics import landmarks_and_coms, whole_body_com
from reachlab.errors import ParameterError
from reachlab.io import read_sensor_trial, read_subjects
from reachlab.synth import PAPER_SAMPLE, draw_subjects, min_jerk, read_truth, synth_cohort


@pytest.fixture(scope="module")
def cohort(tmp_path_factory):
    out = tmp_path_factory.mktemp("synth")
    return out, synth_cohort(out, subjects=1, seed=0)


def files(d):
    return {p.relative_to(d).as_posix(): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def test_same_seed_byte_identical_other_seed_different(tmp_path):
    kw = dict(subjects=1, trials=1, targets=("middle",))
    synth_cohort(tmp_path / "a", seed=4, **kw)
    synth_cohort(tmp_path / "b", seed=4, **kw)
    synth_cohort(tmp_path / "c", seed=5, **kw)
    a, b, c = files(tmp_path / "a"), files(tmp_path / "b"), files(tmp_path / "c")
    assert set(a) == {"README.md", "subjects.csv", "S01_middle_1.txt", "truth/S01_middle_1.parquet"}
    assert a == b
    assert a["S01_middle_1.txt"] != c["S01_middle_1.txt"]


def test_paper_sample():
    df = draw_subjects(15, np.random.default_rng(0))
    assert (df["sex"] == "male").sum() == PAPER_SAMPLE["n_male"] == 7
    assert (df["sex"] == "female").sum() == 8
    assert df["age_yr"].mean() == pytest.approx(22.93, abs=0.05)
    assert df["age_yr"].std() == pytest.approx(1.79, abs=0.05)
    assert df["mass_kg"].mean() == pytest.approx(68.59, abs=0.05)
    assert df["mass_kg"].std() == pytest.approx(10.69, abs=0.05)
    assert df["height_m"].mean() == pytest.approx(1.6912, abs=0.001)
    assert df["height_m"].std() == pytest.approx(0.0774, abs=0.001)
    assert list(df["subject"][:3]) == ["S01", "S02", "S03"]
    with pytest.raises(ParameterError, match="subjects"):
        draw_subjects(0, np.random.default_rng(0))


def test_files_are_marked_synthetic_and_readable(cohort):
    out, trials = cohort
    assert len(trials) == 9
    subj = read_subjects(out / "subjects.csv")
    assert list(subj["synthetic"]) == ["true"]
    assert "synthetic: true" in (out / "README.md").read_text()
    for t in trials:
        assert "# synthetic: true" in t.sensor_file.read_text().splitlines()[:20]
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # no repairs needed
            trial = read_sensor_trial(t.sensor_file)
        assert trial.meta["synthetic"] is True
        assert trial.n_samples == 600 and trial.rate_hz == 120.0
        assert read_truth(t.truth_file).meta["synthetic"] is True
    names = [t.sensor_file.name for t in trials]
    assert names[:3] == ["S01_high_1.txt", "S01_high_2.txt", "S01_high_3.txt"]


def test_truth_protocol(cohort):
    out, trials = cohort
    subj = read_subjects(out / "subjects.csv").iloc[0]
    body = rl.build_body(rl.Subject(subj["mass_kg"], subj["height_m"], subj["sex"]))
    durations = []
    for t in trials:
        tr = read_truth(t.truth_file)
        d = tr.meta["design"]
        assert d["onset_s"] >= 1.0 and d["hold_s"] == pytest.approx(1.0, abs=0.1)
        assert d["onset_s"] + d["reach_s"] + d["hold_s"] + d["return_s"] <= 5.0
        assert np.all(tr.q[tr.time_s < 1.0] == 0.0)  # quiet standing
        assert np.all(tr.q >= body.lower - 1e-12) and np.all(tr.q <= body.upper + 1e-12)
        # analytic derivatives agree with numerical ones
        assert np.abs(np.gradient(tr.q, tr.time_s, axis=0) - tr.qd)[1:-1].max() < 0.05
        # the fingertip rests on the subject's own target during the pause; COM moves tens of mm
        hold = np.searchsorted(tr.time_s, d["onset_s"] + d["reach_s"] + 0.5)
        lm, seg = landmarks_and_coms(body, tr.q[[0, hold]], (body.end_effector,))
        target = rl.target_position(body, tr.meta["target"])
        assert np.linalg.norm(lm[1, 0] - target) < 0.002
        com = whole_body_com(body, seg)
        assert 0.0 < (com[1, 0] - com[0, 0]) < 0.3
        durations.append(tr.time_s[tr.contact] - tr.time_s[tr.onset])
        assert tr.time_s[tr.onset] > 1.0
    assert 0.5 < np.mean(durations) < 0.75  # about the paper's 0.6 s


def test_legs_differ_slightly(cohort):
    out, trials = cohort
    trial = read_sensor_trial(trials[0].sensor_file)
    assert not np.allclose(trial.orientation_rad["r_shank"], trial.orientation_rad["l_shank"])


def test_min_jerk():
    tau = np.linspace(0, 1, 1001)
    s, ds, dds = min_jerk(tau)
    assert s[0] == 0 and s[-1] == 1 and ds[0] == ds[-1] == 0 and dds[0] == dds[-1] == 0
    assert np.allclose(np.gradient(s, tau, edge_order=2), ds, atol=1e-4)
    assert np.allclose(np.gradient(ds, tau, edge_order=2), dds, atol=1e-3)


def test_bad_arguments(tmp_path):
    with pytest.raises(ParameterError, match="targets"):
        synth_cohort(tmp_path, subjects=1, targets=("top",))
    with pytest.raises(ParameterError, match="trials"):
        synth_cohort(tmp_path, subjects=1, trials=0)


def test_noise_free_twin_of_a_noisy_cohort(tmp_path):
    # the noise has its own stream: the same seed without noise gives the same subjects, mountings and
    # motions, and the sensor data differ from the noisy cohort by the noise only
    from reachlab.synth.sensors import ORIENTATION_NOISE_RAD, POSITION_NOISE_M

    noisy, exact = tmp_path / "noisy", tmp_path / "exact"
    synth_cohort(noisy, subjects=2, seed=5, trials=1, targets=("high",))
    synth_cohort(exact, subjects=2, seed=5, trials=1, targets=("high",), noise=False)
    assert (noisy / "subjects.csv").read_bytes() == (exact / "subjects.csv").read_bytes()
    for f in sorted((noisy / "truth").glob("*.parquet")):
        np.testing.assert_array_equal(read_truth(f).q, read_truth(exact / "truth" / f.name).q)
        a, b = read_sensor_trial(noisy / f"{f.stem}.txt"), read_sensor_trial(exact / f"{f.stem}.txt")
        for s in a.orientation_rad:
            d_ang = np.angle(np.exp(1j * (a.orientation_rad[s] - b.orientation_rad[s])))
            d_pos = a.position_m[s] - b.position_m[s]
            assert 0 < np.abs(d_ang).max() < 6 * ORIENTATION_NOISE_RAD + 1e-6
            assert 0 < np.abs(d_pos).max() < 6 * POSITION_NOISE_M + 1e-6
            assert np.std(d_pos) == pytest.approx(POSITION_NOISE_M, rel=0.25)


def test_workers_write_the_same_files_as_one_process(tmp_path):
    kw = dict(subjects=3, seed=6, trials=1, targets=("low",))
    one = synth_cohort(tmp_path / "one", jobs=1, **kw)
    two = synth_cohort(tmp_path / "two", jobs=2, **kw)
    assert [t.sensor_file.name for t in two] == [t.sensor_file.name for t in one] == [
        "S01_low_1.txt", "S02_low_1.txt", "S03_low_1.txt"]
    assert files(tmp_path / "one") == files(tmp_path / "two")
    seen = []
    synth_cohort(tmp_path / "three", jobs=2, progress=seen.append, **kw)
    assert sum(seen) == 3
    with pytest.raises(ParameterError, match="jobs: expected a positive integer, got 0"):
        synth_cohort(tmp_path / "x", jobs=0, **kw)


def test_every_subject_has_its_own_random_stream_and_keeps_it():
    """Streams: one child of the seed per subject (none shared), the same child whatever the cohort's size."""
    from reachlab.synth.cohort import cohort_plans

    _, plans = cohort_plans(subjects=4, seed=7, trials=1)
    keys = [p.seed_seq.spawn_key for p in plans]
    assert len(set(keys)) == 4 and all(p.seed_seq.entropy == 7 for p in plans)
    _, more = cohort_plans(subjects=6, seed=7, trials=1)
    assert [p.seed_seq.spawn_key for p in more[:4]] == keys
    draws = [np.random.default_rng(p.seed_seq).standard_normal(5) for p in plans]
    assert all(not np.allclose(draws[0], d) for d in draws[1:])


def test_the_sensor_noise_has_a_stream_of_its_own_not_the_motions():
    """Within a subject: motion, noise and weights are three children of the subject's stream; the noise generator
    handed to the trials starts where the noise child starts (never a replay of the motion stream)."""
    from reachlab.synth.cohort import cohort_plans, subject_trials

    def fresh():
        return cohort_plans(subjects=1, seed=11, trials=1, targets=("high",))[1][0]

    motion_seq, noise_seq, _ = fresh().seed_seq.spawn(3)
    first = next(subject_trials(fresh()))
    state = first.noise_rng.bit_generator.state
    assert state == np.random.default_rng(noise_seq).bit_generator.state
    assert state != np.random.default_rng(motion_seq).bit_generator.state
