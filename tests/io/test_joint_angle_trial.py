"""Joint-angle trials through a DoF mapping: the packaged OpenSim mapping's signs, real .mot files, CSV, errors."""
from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from reachlab.errors import FileFormatError, ParameterError
from reachlab.io import read_mot
from reachlab.io.joint_angle_trial import check_mapping_name, load_dof_mapping, read_joint_angle_trial
from reachlab.io.trial_format import trial_format
from reachlab.rotations import decompose_joint_rotation
from reachlab.units import RAD_PER_DEG

DATA = Path(__file__).parents[1] / "data"
SHARED = Path(__file__).parents[2] / ".." / "shared" / "data"
EXCERPT = DATA / "std_subject01_walk1_ik_excerpt.mot"
#: rotation axis of each coordinate in the OpenSim body frame (x anterior, y up, z right), from the models'
#: .osim joint definitions (gait2392: hip/knee/ankle/back; Rajagopal 2015: acromial/elbow/radioulnar; Holzbaur 2005
#: elbow) rounded to the dominant axis
OPENSIM_AXES = {
    "hip_flexion": (0, 0, 1), "hip_adduction_r": (1, 0, 0), "hip_rotation_r": (0, 1, 0),
    "hip_adduction_l": (-1, 0, 0), "hip_rotation_l": (0, -1, 0), "knee_angle": (0, 0, 1), "ankle_angle": (0, 0, 1),
    "lumbar_extension": (0, 0, 1), "lumbar_bending": (1, 0, 0), "lumbar_rotation": (0, 1, 0),
    "arm_flex": (0, 0, 1), "arm_add_r": (1, 0, 0), "arm_add_l": (-1, 0, 0), "arm_rot_r": (0, 1, 0),
    "arm_rot_l": (0, -1, 0), "elbow_flex": (0, 0, 1), "elbow_flexion": (0, 0, 1), "pro_sup_r": (0, 1, 0),
    "pro_sup_l": (0, -1, 0),
}
OPENSIM_TO_REACHLAB = np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]])   # x → x, y (up) → z, z (right) → -y


def _axis(column: str):
    for key in sorted(OPENSIM_AXES, key=len, reverse=True):
        if column == key or column.startswith(key + "_") or column.rstrip("_rl") == key:
            return np.array(OPENSIM_AXES[key], dtype=float)
    raise KeyError(column)


def _rotation(axis, angle):
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k   # Rodrigues


@pytest.mark.parametrize("row", load_dof_mapping("opensim-gait").rows, ids=lambda r: r.column)
def test_packaged_mapping_sign_is_the_same_physical_rotation(row):
    """OpenSim's rotation of +0.3 rad about the coordinate's axis, seen in reachlab's frame and decomposed as
    Ry(flex)·Rx(abd)·Rz(rot), is ``sign · 0.3`` about the mapped DoF's axis and nothing about the others."""
    R = OPENSIM_TO_REACHLAB @ _rotation(_axis(row.column), 0.3) @ OPENSIM_TO_REACHLAB.T
    got = decompose_joint_rotation(R)
    want = np.zeros(3)
    want[("flex", "abd", "rot").index(row.dof.rsplit("_", 1)[1])] = row.sign * 0.3
    np.testing.assert_allclose(got, want, atol=1e-12)
    assert (row.unit, row.offset) == ("deg", 0.0)


def test_excerpt_mot_through_the_opensim_mapping():
    fmt = trial_format({"file_name": "std_{subject}_walk{trial}_ik_excerpt.mot", "target": "middle"})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        trial = read_joint_angle_trial(EXCERPT, load_dof_mapping("opensim-gait"), fmt=fmt, min_samples=20)
        raw = read_mot(EXCERPT)
    assert (trial.subject, trial.target, trial.trial, trial.n_samples) == ("subject01", "middle", 1, 20)
    assert trial.rate_hz == pytest.approx(60.0, rel=0.02)
    np.testing.assert_array_equal(trial.angles[("knee_flex", "r")],
                                  -(raw.columns["knee_angle_r"].to_numpy() * RAD_PER_DEG))
    np.testing.assert_array_equal(trial.angles[("lumbar_abd", "")], raw.columns["lumbar_bending"].to_numpy() * RAD_PER_DEG)
    assert trial.columns[("hip_flex", "l")] == "hip_flexion_l" and ("r_elbow_flex", "") not in trial.angles
    assert any("no inDegrees" in w for w in trial.warnings)
    assert not any("implausible" in w for w in trial.warnings)   # the mapping's unit (deg) settles it
    with pytest.raises(FileFormatError, match="trial too short"):
        read_joint_angle_trial(EXCERPT, load_dof_mapping("opensim-gait"), fmt=fmt)


def test_upper_limb_file_declaring_degrees_is_not_converted_twice():
    path = DATA / "inverse_kin.mot"
    fmt = trial_format({"file_name": "inverse_kin.mot", "subject": "P1", "target": "high", "trial": 1})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        trial = read_joint_angle_trial(path, load_dof_mapping("opensim-gait"), fmt=fmt, min_samples=2)
        raw = read_mot(path)
    np.testing.assert_array_equal(trial.angles[("r_elbow_flex", "")], -raw.columns["elbow_flexion"].to_numpy())
    assert list(trial.angles) == [("r_elbow_flex", "")]


def test_csv_with_own_mapping_sign_offset_and_gaps(tmp_path):
    m = tmp_path / "map.csv"
    m.write_text("# my lab\ncolumn,dof,side,sign,offset,unit\nKnee R,knee_flex,r,1,5,deg\nTrunk,lumbar_flex,,-1,0,rad\n")
    data = tmp_path / "A_low_3.csv"
    data.write_text("time,Knee R,Trunk,Other\n" + "\n".join(f"{i / 100},{i},{'' if i == 2 else 0.01 * i},7"
                                                           for i in range(5)) + "\n")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        trial = read_joint_angle_trial(data, load_dof_mapping(m), min_samples=5)
    np.testing.assert_allclose(trial.angles[("knee_flex", "r")], (np.arange(5) + 5) * RAD_PER_DEG)
    np.testing.assert_allclose(trial.angles[("lumbar_flex", "")], -0.01 * np.arange(5))   # gap at sample 2 filled
    assert trial.rate_hz == pytest.approx(100.0) and any("interpolated 1" in w for w in trial.warnings)
    with pytest.raises(FileFormatError, match="no column of DoF mapping 'opensim-gait'"):
        read_joint_angle_trial(data, load_dof_mapping("opensim-gait"), min_samples=5)


@pytest.mark.parametrize("text, match", [
    ("col,dof\nx,knee_flex\n", r"map\.csv: DoF mapping header: expected column,dof,side,sign,offset,unit"),
    ("column,dof,side,sign,offset,unit\nx,knee_bend,r,1,0,deg\n", r"column 'dof': DoF mapping row 1: expected a reachlab DoF"),
    ("column,dof,side,sign,offset,unit\nx,knee_flex,,1,0,deg\n", r"column 'side'.*'r' or 'l'"),
    ("column,dof,side,sign,offset,unit\nx,lumbar_flex,r,1,0,deg\n", r"column 'side'"),
    ("column,dof,side,sign,offset,unit\nx,lumbar_flex,,2,0,deg\n", r"column 'sign'.*\+1 or -1"),
    ("column,dof,side,sign,offset,unit\nx,lumbar_flex,,1,zero,deg\n", r"column 'offset'"),
    ("column,dof,side,sign,offset,unit\nx,lumbar_flex,,1,0,grad\n", r"column 'unit'.*deg or rad"),
])
def test_bad_mappings_name_file_row_and_column(tmp_path, text, match):
    (tmp_path / "map.csv").write_text(text)
    with pytest.raises(FileFormatError, match=match):
        load_dof_mapping(tmp_path / "map.csv")


def test_a_dof_fed_twice_and_mapping_names(tmp_path):
    m = tmp_path / "map.csv"
    m.write_text("column,dof,side,sign,offset,unit\na,lumbar_flex,,1,0,deg\nb,lumbar_flex,,1,0,deg\n")
    (tmp_path / "S_high_1.csv").write_text("time,a,b\n0,1,2\n0.1,1,2\n")
    with pytest.raises(FileFormatError, match="DoF 'lumbar_flex' fed by two columns: 'a' and 'b'"):
        read_joint_angle_trial(tmp_path / "S_high_1.csv", load_dof_mapping(m), min_samples=2)
    with pytest.raises(FileFormatError, match="DoF mapping not found"):
        load_dof_mapping(tmp_path / "nope.csv")
    assert check_mapping_name("opensim-gait") == "opensim-gait"
    with pytest.raises(ParameterError, match="ingest.mapping: expected one of opensim-gait or a mapping CSV"):
        check_mapping_name("opensim")


def test_full_shared_ik_file_when_present():
    path = SHARED / "opensim-core" / "std_subject01_walk1_ik.mot"
    if not path.is_file():
        pytest.skip(f"shared data not present: {path}")
    fmt = trial_format({"file_name": "std_{subject}_walk{trial}_ik.mot", "target": "middle"})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        trial = read_joint_angle_trial(path, load_dof_mapping("opensim-gait"), fmt=fmt)
    assert trial.n_samples == 73 and len(trial.angles) == 13   # 10 leg (2 sides) + 3 lumbar
    assert (trial.angles[("knee_flex", "r")] > -0.02).all()     # OpenSim knee flexion negative → reachlab positive
