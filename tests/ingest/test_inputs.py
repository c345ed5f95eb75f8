"""Reading by kind/format/mapping in a whole ingest: a described export gives bit-for-bit the built-in outputs,
OpenSim IK files give processed trials within Table 1, unusable files are listed and fail the run."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from reachlab.body.joints import limits_rad
from reachlab.errors import ParameterError
from reachlab.ingest import ingest, load_trajectory, load_trials
from reachlab.ingest.inputs import resolve_inputs, unusable_files
from reachlab.io import read_sensor_trial
from reachlab.io.sensor_format import SENSORS
from reachlab.settings import IngestSettings
from reachlab.vocabulary import DOF_NAMES, METRIC_NAMES

DATA = Path(__file__).parents[1] / "data"
SHARED = Path(__file__).parents[2] / ".." / "shared" / "data" / "opensim-core"
LAB_FORMAT = """name = "lab tab export"
delimiter = "tab"
time_column = "time"
rate_hz = 120.0
angle_unit = "deg"
position_unit = "mm"
transmitter_to_world = "x_anterior_y_right_z_down"
file_name = "{subject}-{target}-{trial}.tsv"
orientation_columns = ["{label}_azimuth", "{label}_elevation", "{label}_roll"]
position_columns = ["{label}_x", "{label}_y", "{label}_z"]
[sensors]
"""
SUBJECT = "subject,sex,age_yr,mass_kg,height_m\nsubject01,male,30,72.0,1.80\n"


def test_described_export_gives_bit_identical_outputs(raw_dir, tmp_path):
    lab = tmp_path / "lab"
    lab.mkdir()
    shutil.copy2(raw_dir / "subjects.csv", lab / "subjects.csv")
    for p in sorted(raw_dir.glob("*.txt")):
        tr = read_sensor_trial(p)
        body = [x for x in p.read_text().splitlines() if not x.startswith("#")]
        (lab / f"{tr.subject}-{tr.target}-{tr.trial}.tsv").write_text("\n".join(body) + "\n")
    assert set(tr.sensors) < set(SENSORS)   # the synthetic cohort has no head or hand sensors
    (lab / "lab_format.toml").write_text(LAB_FORMAT + "".join(f'{s} = "{s}"\n' for s in tr.sensors))
    a = ingest(raw_dir, tmp_path / "a")
    b = ingest(lab, tmp_path / "b", settings=IngestSettings(format="lab_format.toml", pattern="*.tsv"))
    assert len(a.ok) == len(b.ok) == 3 and not a.failed and not b.failed
    ta, tb = load_trials(tmp_path / "a"), load_trials(tmp_path / "b")
    cols = list(METRIC_NAMES) + ["onset_idx", "contact_idx", "trial_id"] + [f"q0_{n}" for n in DOF_NAMES]
    pd.testing.assert_frame_equal(ta[cols], tb[cols], check_exact=True)
    for tid in ta["trial_id"]:
        pd.testing.assert_frame_equal(load_trajectory(tmp_path / "a", tid), load_trajectory(tmp_path / "b", tid),
                                      check_exact=True)
    again = ingest(lab, tmp_path / "b", settings=IngestSettings(format="lab_format.toml", pattern="*.tsv"))
    assert not again.wrote and len(again.skipped) == 3   # the description is part of the run key, unchanged
    (lab / "lab_format.toml").write_text((lab / "lab_format.toml").read_text() + "# edited\n")
    assert len(ingest(lab, tmp_path / "b", settings=IngestSettings(format="lab_format.toml", pattern="*.tsv")).ok) == 3


#: OpenSense's IMU orientations (tests/data/orientation_quats.sto: pelvis, femur, tibia and calcaneus IMUs), described
OPENSENSE = """name = "OpenSense quaternions"
header_line = 0
header_after = "endheader"
delimiter = "tab"
orientation = "quaternion"
transmitter_to_world = [1, 0, 0, 0, 0, -1, 0, 1, 0]
file_name = "{subject}_{target}_{trial}_orientations.sto"
[sensors]
pelvis = { orientation = ["pelvis_imu"] }
r_thigh = { orientation = ["femur_r_imu"] }
r_shank = { orientation = ["tibia_r_imu"] }
l_thigh = { orientation = ["femur_l_imu"] }
l_shank = { orientation = ["tibia_l_imu"] }
"""


def test_opensense_lower_body_imus_are_ingested_for_the_joints_they_measure(tmp_path):
    """The real OpenSense file has 7 IMUs, 5 of them on reachlab segments (the feet are the ground): the legs are
    measured, the trunk and arm joints held at 0, listed in zero_joints and stated in the notes."""
    raw = tmp_path / "imu"
    raw.mkdir()
    shutil.copy2(DATA / "orientation_quats.sto", raw / "subject01_middle_1_orientations.sto")
    shutil.copy2(DATA / "orientation_quats.sto", raw / "subject01_static.sto")
    (raw / "subjects.csv").write_text(SUBJECT)
    (raw / "imu_format.toml").write_text(OPENSENSE)
    cfg = IngestSettings(format="imu_format.toml", pattern="*_orientations.sto", static_file="{subject}_static.sto",
                       window=5, order=4, min_samples=6)
    rep = ingest(raw, tmp_path / "out", settings=cfg)
    assert rep.ok == rep.static == ("subject01_middle_1_orientations.sto",) and not rep.failed
    row = load_trials(tmp_path / "out").iloc[0]
    assert row["zero_joints"] == "lumbar,thoracic,cervical,r_shoulder,r_elbow,r_wrist,l_shoulder,l_elbow,l_wrist"
    for note in ("joint 'lumbar' held at 0: no sensor on abdomen", "joint 'r_elbow' held at 0: no sensor on "
                 "r_upper_arm or r_forearm", "no position columns for sensor(s) r_shank, l_shank, r_thigh, l_thigh, sacrum"):
        assert note in row["notes"] and note not in row["warnings"]
    traj = load_trajectory(tmp_path / "out", row["trial_id"])
    legs = traj[[f"q_{n}" for n in DOF_NAMES[:9]]].to_numpy()
    assert np.isfinite(legs).all() and 0 < np.abs(legs).max() < np.deg2rad(2)   # 50 ms of standing, calibrated
    assert not traj[[f"q_{n}" for n in DOF_NAMES[9:]]].to_numpy().any()


def _ik_folder(tmp_path, src: Path) -> Path:
    raw = tmp_path / "ik"
    raw.mkdir()
    shutil.copy2(src, raw / src.name)
    (raw / "subjects.csv").write_text(SUBJECT)
    return raw


def _check_knee_in_table1(out: Path, trial_id: str):
    lo, hi = limits_rad()
    k = DOF_NAMES.index("knee_flex")
    q = load_trajectory(out, trial_id)["q_knee_flex"].to_numpy()
    assert (q >= lo[k]).all() and (q <= hi[k]).all() and q.max() > 0.3   # flexed in swing, never hyperextended


def test_opensim_ik_excerpt_is_ingested_within_table1(tmp_path):
    raw = _ik_folder(tmp_path, DATA / "std_subject01_walk1_ik_excerpt.mot")
    cfg = IngestSettings(kind="joint_angles", pattern="*.mot", window=11, order=4, min_samples=11,
                       format={"file_name": "std_{subject}_walk{trial}_ik_excerpt.mot", "target": "middle"})
    rep = ingest(raw, tmp_path / "out", settings=cfg)
    assert rep.ok == rep.other == ("std_subject01_walk1_ik_excerpt.mot",) and not rep.failed and not rep.static
    assert {k for _, k, _ in rep.warnings} == {"outside-model", "moment", "data"}   # walking: not a quiet "ok"
    row = load_trials(tmp_path / "out").iloc[0]
    assert row["movement"] == "other" and row["zero_joints"].startswith("thoracic,cervical,r_shoulder")
    _check_knee_in_table1(tmp_path / "out", row["trial_id"])
    traj = load_trajectory(tmp_path / "out", row["trial_id"])
    assert np.isfinite(traj.filter(like="tau_").to_numpy()).all() and traj.filter(like="tau_").abs().to_numpy().max() > 1
    assert np.isfinite(traj.filter(like="com").to_numpy()).all()


def test_full_shared_ik_file_within_table1_and_range_check(tmp_path):
    src = SHARED / "std_subject01_walk1_ik.mot"
    if not src.is_file():
        pytest.skip(f"shared data not present: {src}")
    raw = _ik_folder(tmp_path, src)
    fmt = {"file_name": "std_{subject}_walk{trial}_ik.mot", "target": "middle"}
    rep = ingest(raw, tmp_path / "out", settings=IngestSettings(kind="joint_angles", pattern="*.mot", format=fmt))
    assert len(rep.ok) == 1 and not rep.failed
    _check_knee_in_table1(tmp_path / "out", load_trials(tmp_path / "out")["trial_id"][0])
    # a wrong sign convention (knee copied as OpenSim writes it) is caught by the Table 1 check
    (raw / "flip.csv").write_text("column,dof,side,sign,offset,unit\nknee_angle_r,knee_flex,r,1,0,deg\n"
                                  "knee_angle_l,knee_flex,l,1,0,deg\n")
    cfg = IngestSettings(kind="joint_angles", pattern="*.mot", format=fmt, mapping="flip.csv", range_check="error")
    rep = ingest(raw, tmp_path / "flip", settings=cfg)
    assert len(rep.failed) == 1 and "outside Table 1: DoF 'knee_flex' (from column 'knee_angle_r' + 'knee_angle_l')" \
        in rep.failed[0][1] and "std_subject01_walk1_ik.mot" in rep.failed[0][1]
    warn = ingest(raw, tmp_path / "warn", settings=IngestSettings(kind="joint_angles", pattern="*.mot", format=fmt,
                                                                mapping="flip.csv"))
    assert len(warn.ok) == 1 and "outside Table 1" in load_trials(tmp_path / "warn")["warnings"][0]


def test_unusable_files_are_listed_and_fail_the_run(raw_dir, tmp_path):
    (raw_dir / "walking2.c3d").write_bytes(b"\x02\x50binary")
    (raw_dir / "markers.trc").write_text("PathFileType\t4\n")
    (raw_dir / "ik.mot").write_text("endheader\ntime\n")
    (raw_dir / "notes.xlsx").write_bytes(b"PK")
    (raw_dir / "README.md").write_text("about this data\n")
    rep = ingest(raw_dir, tmp_path / "out")
    assert len(rep.ok) == 3 and rep.exit_code == 1
    why = dict(rep.failed)
    assert set(why) == {"walking2.c3d", "markers.trc", "ik.mot", "notes.xlsx"}
    assert "C3D motion-capture file" in why["walking2.c3d"] and "TRC marker" in why["markers.trc"]
    assert "kind = 'joint_angles'" in why["ik.mot"] and "not matched by ingest.pattern '*.txt'" in why["notes.xlsx"]
    cfg = IngestSettings(pattern="*.c3d")   # matched by the pattern: read, and refused with the reason
    (tmp_path / "empty").mkdir()
    with pytest.raises(ParameterError, match="no trial files") as err:
        ingest(tmp_path / "empty", tmp_path / "o2")
    assert "no other files" in str(err.value)
    only = tmp_path / "only"
    only.mkdir()
    shutil.copy2(raw_dir / "walking2.c3d", only)
    (only / "subjects.csv").write_text(SUBJECT)
    with pytest.raises(ParameterError, match=r"no trial files(.|\n)*walking2\.c3d: cannot ingest a C3D"):
        ingest(only, tmp_path / "o3")
    inputs = resolve_inputs(only, cfg)
    assert unusable_files(only, cfg, [], inputs)[0][0] == "walking2.c3d"
    rep = ingest(only, tmp_path / "o4", settings=cfg)
    assert rep.failed[0][0] == "walking2.c3d" and "cannot ingest a C3D" in rep.failed[0][1]


def test_a_marker_file_is_recognised_by_its_content_whatever_its_name(raw_dir, tmp_path):
    """One dispatcher (io.formats.file_kind): a TRC export saved as .txt, matched by the sensor pattern, is
    refused as a TRC with what to do, not parsed as a broken sensor trial."""
    (raw_dir / "S01_high_9.txt").write_text("PathFileType\t4\t(X/Y/Z)\tS01_high_9.trc\n")
    rep = ingest(raw_dir, tmp_path / "out")
    why = dict(rep.failed)
    assert "S01_high_9.txt" in why and "cannot ingest a TRC marker trajectories" in why["S01_high_9.txt"]
    assert "set kind = 'markers'" in why["S01_high_9.txt"]
