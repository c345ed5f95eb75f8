"""read_orientations_sto: OpenSense quaternion .sto files; quaternion_to_matrix (reachlab.rotations)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from reachlab.errors import ParameterError
from reachlab.io import FileFormatWarning, read_orientations_sto
from reachlab.rotations import quaternion_to_matrix, rot_x, rot_y, rot_z
from tests.io.helpers import raises_at

SHARED = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "opensim-core" / "orientation_quats.sto"
HEADER = "DataRate=100.000000\nDataType=Quaternion\nversion=3\nOpenSimVersion=4.2\nendheader\n"


def write_sto(path, rows, names=("time", "a_imu", "b_imu"), header=HEADER):
    path.write_text(header + "\t".join(names) + "\n" + "".join("\t".join(r) + "\n" for r in rows), encoding="utf-8")
    return path


def q(*v):
    return ",".join(repr(float(x)) for x in v)


@pytest.mark.parametrize("axis, rot", [(0, rot_x), (1, rot_y), (2, rot_z)])
def test_axis_quaternions_give_the_elementary_rotations(axis, rot):
    a = np.linspace(-3.0, 3.0, 7)
    quat = np.zeros((7, 4))
    quat[:, 0], quat[:, axis + 1] = np.cos(a / 2), np.sin(a / 2)
    np.testing.assert_allclose(quaternion_to_matrix(quat), rot(a), atol=1e-15)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 1e-3),
       st.floats(0.1, 10.0))
def test_matrices_match_scipy_for_any_quaternion_scale(v, scale):
    R = quaternion_to_matrix(np.array(v) * scale)
    np.testing.assert_allclose(R, Rotation.from_quat(v, scalar_first=True).as_matrix(), atol=1e-12)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)


def test_real_opensense_file():
    if not SHARED.is_file():
        pytest.skip(f"real sample file {SHARED} not present")
    o = read_orientations_sto(SHARED)
    assert o.sensors == ("pelvis_imu", "tibia_r_imu", "femur_r_imu", "tibia_l_imu", "femur_l_imu",
                         "calcn_l_imu", "calcn_r_imu")
    assert o.rate_hz == 100.0 and o.time_s.tolist() == [0.0, 0.01, 0.02, 0.03, 0.04, 0.05] and o.warnings == ()
    first = SHARED.read_text(encoding="utf-8").split("\n")[6].split("\t")[1]
    np.testing.assert_allclose(o.quaternion("pelvis_imu")[0], [float(x) for x in first.split(",")], rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(o.quaternions, axis=-1), 1.0, atol=1e-15)
    R = o.rotation_matrices()
    assert R.shape == (6, 7, 3, 3)
    np.testing.assert_allclose(R[:, 2], o.rotation_matrices("femur_r_imu"))
    table = o.to_frame()
    assert list(table.columns) == ["time_s", "sensor", "qw", "qx", "qy", "qz"] and len(table) == 42
    assert table.iloc[8]["sensor"] == "tibia_r_imu" and table.iloc[8]["time_s"] == 0.01


def test_hand_built_file_normalises_with_a_warning_and_checks_the_rate(tmp_path):
    p = write_sto(tmp_path / "o.sto", [["0", q(2, 0, 0, 0), q(0, 0, 0, 1)], ["0.01", q(1, 0, 0, 0), q(0, 1, 0, 0)]])
    with pytest.warns(FileFormatWarning, match="row 7, column 'a_imu': quaternion norm 2 .*1 such sample"):
        o = read_orientations_sto(p)
    np.testing.assert_array_equal(o.quaternion("a_imu"), [[1, 0, 0, 0], [1, 0, 0, 0]])
    np.testing.assert_allclose(o.rotation_matrices("b_imu")[0], rot_z(np.pi), atol=1e-15)
    with pytest.raises(ParameterError, match="sensor: expected one of a_imu, b_imu, got 'c'"):
        o.quaternion("c")
    slow = write_sto(tmp_path / "slow.sto", [["0", q(1, 0, 0, 0), q(1, 0, 0, 0)], ["0.02", q(1, 0, 0, 0),
                                                                                    q(1, 0, 0, 0)]])
    with pytest.warns(FileFormatWarning, match="DataRate=100 Hz but the time column's mean rate is 50 Hz"):
        assert read_orientations_sto(slow).rate_hz == 100.0
    no_rate = write_sto(tmp_path / "nr.sto", [["0", q(1, 0, 0, 0), q(1, 0, 0, 0)], ["0.25", q(1, 0, 0, 0),
                                                                                   q(1, 0, 0, 0)]],
                        header="endheader\n")
    assert read_orientations_sto(no_rate).rate_hz == 4.0


@pytest.mark.parametrize("cell, match", [
    ("0.5,0.5,0.5", "expected 4 comma-separated finite numbers w,x,y,z, got 3 part"),
    ("0.5,0.5,0.5,0.5,0", "got 5 part"),
    ("0.5,abc,0.5,0.5", "got 4 part"),
    ("0.5,nan,0.5,0.5", "got 4 part"),
    ("0,0,0,0", "expected a non-zero quaternion"),
    ("0.7", "got 1 part"),
])
def test_bad_quaternion_cells_name_row_and_column(tmp_path, cell, match):
    p = write_sto(tmp_path / "b.sto", [["0", q(1, 0, 0, 0), q(1, 0, 0, 0)], ["0.01", q(1, 0, 0, 0), cell]])
    with raises_at(p, row=8, column="b_imu", match=match):
        read_orientations_sto(p)


@pytest.mark.parametrize("header, names, rows, row, column, match", [
    ("DataType=Vec3\nendheader\n", ("time", "a_imu"), [["0", "1,2,3"]], 1, None, "DataType: expected Quaternion"),
    ("DataRate=100\n", ("time", "a_imu"), [["0", "1,0,0,0"]], None, None, "missing 'endheader'"),
    ("DataRate=-5\nendheader\n", ("time", "a_imu"), [["0", "1,0,0,0"]], None, None, "DataRate: expected a rate"),
    (HEADER, ("t", "a_imu"), [["0", "1,0,0,0"]], 6, None, "column row: expected 'time' first"),
    (HEADER, ("time", "a", "a"), [["0", "1,0,0,0", "1,0,0,0"]], 6, "a", "unique, non-empty names"),
    (HEADER, ("time",), [["0"]], 6, None, "at least one sensor"),
    (HEADER, ("time", "a"), [["0", "1,0,0,0"], ["0", "1,0,0,0"]], 8, "time", "non-increasing time"),
    (HEADER, ("time", "a"), [["x", "1,0,0,0"]], 7, "time", "expected a time in s"),
    (HEADER, ("time", "a", "b"), [["0", "1,0,0,0"]], 7, None, "truncated last line"),
    (HEADER, ("time", "a"), [], 6, None, "no data rows"),
])
def test_bad_files_are_refused(tmp_path, header, names, rows, row, column, match):
    p = write_sto(tmp_path / "f.sto", rows, names=names, header=header)
    with raises_at(p, row=row, column=column, match=match):
        read_orientations_sto(p)
