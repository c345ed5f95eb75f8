"""``reachlab ingest``."""
from __future__ import annotations

import shutil

import pytest
from typer.testing import CliRunner

from reachlab.cli.main import app
from reachlab.ingest import load_trials
from reachlab.synth import synth_cohort

runner = CliRunner()


@pytest.fixture(scope="module")
def cohort(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_raw")
    synth_cohort(out, subjects=1, seed=1, trials=1, targets=("high", "low"))
    return out


@pytest.fixture
def raw(cohort, tmp_path):
    dst = tmp_path / "raw"
    shutil.copytree(cohort, dst, ignore=shutil.ignore_patterns("truth"))
    return dst


def test_ingest_ok_then_nothing_to_do(raw, tmp_path):
    out = tmp_path / "out"
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert "2 ok, 0 skipped (up to date), 0 failed" in r.output
    assert len(load_trials(out)) == 2
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(out), "--jobs", "2"])
    assert r.exit_code == 0
    assert "0 ok, 2 skipped (up to date), 0 failed" in r.output and "nothing changed" in r.output
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(out), "--force"])
    assert "2 ok, 0 skipped" in r.output


def test_failed_trial_exit_code_1_and_reason(raw, tmp_path):
    (raw / "broken.txt").write_text("")
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "out")])
    assert r.exit_code == 1, r.output
    assert "2 ok" in r.output and "1 failed" in r.output
    assert "FAILED broken.txt" in r.output and "empty file" in r.output


def test_config_file(raw, tmp_path):
    cfg = tmp_path / "reachlab.toml"
    cfg.write_text("[ingest]\nspeed_threshold = 0.1\n")
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "out"), "--config", str(cfg)])
    assert r.exit_code == 0, r.output
    cfg.write_text("[ingest]\nthreshold = 0.1\n")
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "out"), "--config", str(cfg)])
    assert r.exit_code == 2
    assert "unknown key 'threshold'" in r.output and "reachlab.toml" in r.output


def test_unusable_input_exit_code_2(tmp_path):
    r = runner.invoke(app, ["ingest", str(tmp_path / "missing"), "--out", str(tmp_path / "out")])
    assert r.exit_code == 2 and "input directory" in r.output


def test_a_static_trial_is_listed_as_static(raw, tmp_path):
    import dataclasses

    import numpy as np

    from reachlab.io import read_sensor_trial, write_sensor_trial

    src = sorted(raw.glob("*.txt"))[0]
    tr = read_sensor_trial(src)
    still = dataclasses.replace(tr, path=None, orientation_rad={k: np.repeat(v[:1], len(v), 0) for k, v in
                                                                tr.orientation_rad.items()},
                                position_m={k: np.repeat(v[:1], len(v), 0) for k, v in tr.position_m.items()})
    write_sensor_trial(still, src)
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "out")])
    assert r.exit_code == 0, r.output
    assert f"1 static trial(s), no reach (movement = none; events and reach metrics left empty): {src.name}" in r.output
