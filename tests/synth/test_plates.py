"""reachlab.synth.plates: force plates of a synthetic cohort carry the trials' true motion."""
from __future__ import annotations

import numpy as np
import pytest

import reachlab as rl
from reachlab.dynamics.ground import (
    ankle_position_m,
    bottom_up_ankle_moment,
    feet_mass_properties,
    top_down_ankle_moment,
)
from reachlab.io import lookup_subject, read_grf_mot, read_subjects
from reachlab.synth import synth_cohort
from reachlab.synth.plates import COP_NOISE_M, GRF_NOISE_N, PLATE_PATTERN, synth_plates
from reachlab.synth.truth import read_truth


@pytest.fixture(scope="module")
def cohort(tmp_path_factory):
    out = tmp_path_factory.mktemp("plates")
    trials = synth_cohort(out, subjects=1, seed=2, trials=1, targets=("middle",))
    return out, trials


def _body(out, truth):
    rec = lookup_subject(read_subjects(out / "subjects.csv"), truth.meta["subject"])
    return rl.build_body(rl.Subject(rec["mass_kg"], rec["height_m"], rec["sex"]))


def test_noise_free_plates_carry_the_true_motion(cohort):
    out, trials = cohort
    [path] = synth_plates(out, trials, noise=False)
    assert path == out / PLATE_PATTERN.format(stem=trials[0].sensor_file.stem)
    truth = read_truth(trials[0].truth_file)
    body = _body(out, truth)
    plates = read_grf_mot(path)
    assert len(plates) == 2 and plates[0].time_s.size == truth.time_s.size
    mass, com = feet_mass_properties(body)
    up = bottom_up_ankle_moment(plates, ankle_position_m(body), foot_mass_kg=mass, foot_com_m=com,
                                gravity_m_s2=body.gravity_m_s2)
    down = top_down_ankle_moment(body, truth.q, truth.qd, truth.qdd)
    assert np.max(np.abs(up - down)) < 1e-6 * np.max(np.abs(down))   # the file's 10 decimals, not the physics
    total = sum(p.grf_N[:, 2] for p in plates)
    assert np.mean(total) == pytest.approx(body.subject.mass_kg * body.gravity_m_s2, rel=0.02)


def test_plate_noise_is_seeded_and_of_the_stated_size(cohort, tmp_path):
    out, trials = cohort
    clean = read_grf_mot(synth_plates(out, trials, noise=False)[0])
    a = synth_plates(out, trials, seed=5)[0].read_bytes()
    noisy = read_grf_mot(synth_plates(out, trials, seed=5)[0])
    assert synth_plates(out, trials, seed=5)[0].read_bytes() == a
    assert synth_plates(out, trials, seed=6)[0].read_bytes() != a
    d_force = np.concatenate([n.grf_N - c.grf_N for n, c in zip(noisy, clean)])
    d_cop = np.concatenate([n.cop_m[:, :2] - c.cop_m[:, :2] for n, c in zip(noisy, clean)])
    assert np.std(d_force) == pytest.approx(GRF_NOISE_N, rel=0.1)
    assert np.nanstd(d_cop) == pytest.approx(COP_NOISE_M, rel=0.1)


def test_workers_write_the_same_plates_as_one_process(tmp_path):
    trials = synth_cohort(tmp_path / "c", subjects=2, seed=3, trials=1, targets=("high",))
    one = [p.read_bytes() for p in synth_plates(tmp_path / "c", trials, seed=1, jobs=1)]
    paths = synth_plates(tmp_path / "c", trials, seed=1, jobs=2)
    assert [p.name for p in paths] == ["S01_high_1_grf.mot", "S02_high_1_grf.mot"]
    assert [p.read_bytes() for p in paths] == one
