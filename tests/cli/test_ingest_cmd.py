"""``reachlab ingest``."""
from __future__ import annotations

import shutil
from pathlib import Path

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
    assert (f"1 quiet-standing trial(s) (movement = none; events and reach metrics left empty, not in the "
            f"statistics): {src.name}") in r.output
    assert "WARNING" not in r.output and "without a reach" not in r.output


# -- warnings on the terminal, --strict -------------------------------------------------------------------------

DATA = Path(__file__).parents[1] / "data"
IK_SUBJECT = "subject,sex,age_yr,mass_kg,height_m\nS01,male,30,72.0,1.80\n"


def _config(tmp_path, text: str) -> str:
    path = tmp_path / "reachlab.toml"
    path.write_text(text)
    return str(path)


def test_every_warning_is_printed_once_per_trial_and_counted(raw, tmp_path):
    cfg = _config(tmp_path, '[ingest]\nforce_plates = "{stem}.c3d"\n')
    victim = sorted(raw.glob("*.txt"))[0]
    (raw / f"{victim.stem}.c3d").write_bytes((DATA / "vua-static" / "neu_t169_f250f350.c3d").read_bytes()[:2048])
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "out"), "--config", cfg])
    assert r.exit_code == 0, r.output
    assert "2 ok, 0 skipped (up to date), 0 failed, 2 with warnings (2 warning(s))" in r.output
    lines = [ln.strip() for ln in r.output.splitlines() if ln.strip().startswith("WARNING")]
    assert len(lines) == 2 and all(ln.count("force plates not used") == 1 for ln in lines)
    truncated = [ln for ln in lines if ln.startswith(f"WARNING {victim.name}: force plates not used: ")]
    assert len(truncated) == 1 and f"{victim.stem}.c3d" in truncated[0]      # the truncated C3D, named
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "strict"), "--config", cfg, "--strict"])
    assert r.exit_code == 1 and "0 ok, 0 skipped (up to date), 2 failed" in r.output
    failed = [ln.strip() for ln in r.output.splitlines() if ln.strip().startswith("FAILED")]
    assert len(failed) == 2 and all("plates-unused: force plates not used" in ln and "ingest.strict" in ln
                                    for ln in failed)


def test_strict_in_the_configuration_and_no_strict_on_the_command_line(raw, tmp_path):
    cfg = _config(tmp_path, '[ingest]\nforce_plates = "{stem}_grf.mot"\nstrict = true\n')
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "a"), "--config", cfg])
    assert r.exit_code == 1 and "2 failed" in r.output
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "b"), "--config", cfg, "--no-strict"])
    assert r.exit_code == 0 and "2 with warnings" in r.output


def _joint_angle_folder(tmp_path, name: str, *companions: str) -> Path:
    raw = tmp_path / "raw"
    raw.mkdir()
    for f in (name, *companions):
        shutil.copy2(DATA / f, raw / f)
    (raw / "subjects.csv").write_text(IK_SUBJECT)
    return raw


def _ik_config(tmp_path, name: str, extra: str = "") -> str:
    return _config(tmp_path, f'[ingest]\nkind = "joint_angles"\npattern = "{name}"\n{extra}'
                             '[ingest.format]\nfile_name = "*"\nsubject = "S01"\ntarget = "middle"\ntrial = 1\n')


WALK, WALK_GRF = "std_subject01_walk1_ik.mot", "gait10dof18musc_subject01_walk_grf_0.4-1.6s_excerpt.mot"


def test_the_real_walking_ik_file_is_flagged_as_outside_the_model(tmp_path):
    """OpenSim's gait IK (+ its ground reactions, in OpenSim's frame of the same lab): never a quiet "ok"."""
    raw = _joint_angle_folder(tmp_path, WALK, WALK_GRF)
    cfg = _ik_config(tmp_path, WALK, f'force_plates = "{WALK_GRF}"\nankle_lab_m = [0.6, 0.0, 0.08]\n')
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "out"), "--config", cfg])
    assert r.exit_code == 0, r.output
    out = " ".join(r.output.split())
    assert "1 ok, 0 skipped (up to date), 0 failed, 1 with warnings" in out
    for text in ("outside the ankle-rooted model: the feet moved by", "relative to each other",
                 "the pelvis moved by", "net joint moments beyond physiological bounds for 72 kg",
                 "the ankle moment from the force plates and from inverse dynamics differ by",
                 "1 trial(s) without a reach (movement = other",
                 f"{WALK_GRF}: row 3: header says nRows=1501 but the table has 745 data rows"):   # the plate reader's
        assert text in out, text
    assert f"WARNING {WALK}: outside the ankle-rooted model" in out and "static" not in out and "quiet" not in out
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "strict"), "--config", cfg, "--strict"])
    assert r.exit_code == 1 and f"FAILED {WALK}" in r.output and "outside-model" in r.output


@pytest.mark.parametrize("name", ["moco_example3DWalking_coordinates_50hz_excerpt.sto",
                                  "subject02_running_arms_ik_1500ms_excerpt.mot"])
def test_moco_walking_and_hamner_running_are_flagged_as_outside_the_model(tmp_path, name):
    raw = _joint_angle_folder(tmp_path, name)
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "out"), "--config", _ik_config(tmp_path, name)])
    assert r.exit_code == 0, r.output
    out = " ".join(r.output.split())
    assert f"WARNING {name}: outside the ankle-rooted model: the feet moved by" in out and "the pelvis moved by" in out
    assert "net joint moments beyond physiological bounds" in out and "movement = other" in out
    assert "quiet-standing" not in out


def test_degree_data_read_as_radians_is_a_unit_warning_on_the_terminal(tmp_path):
    """The issue's case: a mapping with unit = rad on degree data gives a knee of 3992 deg."""
    raw = _joint_angle_folder(tmp_path, WALK)
    (raw / "rad.csv").write_text("column,dof,side,sign,offset,unit\nknee_angle_r,knee_flex,r,-1,0,rad\n"
                                 "knee_angle_l,knee_flex,l,-1,0,rad\n")
    cfg = _ik_config(tmp_path, WALK, 'mapping = "rad.csv"\n')
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "out"), "--config", cfg])
    assert r.exit_code == 0, r.output
    out = " ".join(r.output.split())
    assert (f"WARNING {WALK}: column 'knee_angle_r' (DoF knee_flex (r)) reaches 3992.2 deg at 1.533 s, more than a "
            "full turn: the values look like degrees read as radians (mapping 'rad.csv'") in out
    assert "column 'knee_angle_l' (DoF knee_flex (l)) reaches" in out


def test_repaired_gaps_and_spikes_are_printed_on_one_line(raw, tmp_path):
    """Issue 24: reader repairs used to live in the warnings column only."""
    victim = sorted(raw.glob("*.txt"))[0]
    lines = victim.read_text().splitlines()
    first = next(k for k, ln in enumerate(lines) if not ln.startswith("#")) + 1      # the first data row
    gap = lines[first + 100].split("\t")
    gap[2] = ""                                          # r_shank_azimuth missing at one sample
    spike = lines[first + 300].split("\t")
    spike[3] = str(float(spike[3]) + 30.0)               # r_shank_elevation 30 deg off for one sample
    lines[first + 100], lines[first + 300] = "\t".join(gap), "\t".join(spike)
    victim.write_text("\n".join(lines) + "\n")
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "out")])
    assert r.exit_code == 0, r.output
    out = [" ".join(ln.split()) for ln in r.output.splitlines() if ln.strip().startswith("WARNING")]
    assert len(out) == 1 and out[0].startswith(f"WARNING {victim.name}: column 'r_shank_azimuth': interpolated 1 ")
    assert "one-sample spike" in out[0] and str(raw) not in out[0]      # the trial named once, at the start
    assert "1 with warnings (1 warning(s))" in " ".join(r.output.split())


# --- a configuration error of [ingest.format] is one error before any trial runs (issue 24 item 6)
OPENSENSE_TOML = """[ingest]
pattern = "*_orientations.sto"
static_file = "{{subject}}_static.sto"
window = 5
min_samples = 6
[ingest.format]
name = "OpenSense quaternions"
header_line = 0
header_after = "endheader"
delimiter = "tab"
orientation = "quaternion"
transmitter_to_world = {t2w}
file_name = "{{subject}}_{{target}}_{{trial}}_orientations.sto"
[ingest.format.sensors]
{sensors}"""
SENSORS = 'pelvis = { orientation = ["pelvis_imu"] }\nr_thigh = { orientation = ["femur_r_imu"] }\n'


@pytest.mark.parametrize("t2w, sensors, word", [
    ("[1, 0, 0, 0, 0, -1, 0, 1, 2]", SENSORS, "transmitter_to_world: expected a rotation matrix"),
    ("[1, 0, 0, 0, 0, -1, 0, 1, 0]", "", "sensors: expected one or more sensors"),
])
def test_a_bad_format_description_is_one_configuration_error(tmp_path, t2w, sensors, word):
    from pathlib import Path

    data = Path(__file__).parents[1] / "data" / "orientation_quats.sto"
    raw = tmp_path / "imu"
    raw.mkdir()
    for stem in ("subject01_middle_1_orientations", "subject01_high_1_orientations", "subject01_static"):
        (raw / f"{stem}.sto").write_bytes(data.read_bytes())
    (raw / "subjects.csv").write_text("subject,sex,age_yr,mass_kg,height_m\nsubject01,male,30,72.0,1.80\n")
    (tmp_path / "reachlab.toml").write_text(OPENSENSE_TOML.format(t2w=t2w, sensors=sensors))
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "out"), "--config",
                            str(tmp_path / "reachlab.toml")])
    assert r.exit_code == 2, r.output
    errors = [ln for ln in r.output.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1 and word in errors[0] and "FAILED" not in r.output, r.output
    assert not (tmp_path / "out" / "trials.parquet").exists()


def test_allow_truncated_c3d_reads_a_plate_file_shorter_than_its_header(raw, tmp_path):
    """[ingest] allow_truncated_c3d (issue 24 item 7): the plate C3D whose header declares 1249 frames but holds 40
    is read, and the trial's warning states both counts; without it the plates are refused, naming the setting."""
    victim = sorted(raw.glob("*.txt"))[0]
    (raw / f"{victim.stem}.c3d").write_bytes((DATA / "walking2_truncated_40_frames.c3d").read_bytes())
    on = _config(tmp_path, '[ingest]\nforce_plates = "{stem}.c3d"\nallow_truncated_c3d = true\n')
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "on"), "--config", on])
    assert r.exit_code == 0, r.output
    mine = [ln.strip() for ln in r.output.splitlines() if ln.strip().startswith(f"WARNING {victim.name}:")]
    assert any("truncated file: its header declares 1249 marker frames (frames 1-1249), 40 present; read the 40"
               in ln for ln in mine), r.output
    off = _config(tmp_path, '[ingest]\nforce_plates = "{stem}.c3d"\n')
    r = runner.invoke(app, ["ingest", str(raw), "--out", str(tmp_path / "off"), "--config", off])
    mine = [ln.strip() for ln in r.output.splitlines() if ln.strip().startswith(f"WARNING {victim.name}:")]
    assert r.exit_code == 0 and len(mine) == 1 and "force plates not used" in mine[0], r.output
    assert "expected 1249 marker frames (header frames 1-1249), got 40; allow_truncated" in mine[0]
