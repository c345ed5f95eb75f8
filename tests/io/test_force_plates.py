"""ForcePlate, its tidy table, the axis mapping and read_grf_mot (OpenSim ground-reaction .mot)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachlab.errors import InputShapeError, ParameterError
from reachlab.io import FileFormatWarning, ForcePlate, plates_from_frame, plates_to_frame, read_grf_mot, read_mot
from reachlab.io.force_plates import (
    AXIS_MAPPINGS,
    OPENSIM_TO_WORLD,
    PLATE_COLUMNS,
    axis_mapping,
    cop_where_loaded,
    map_axes,
)
from tests.io.helpers import raises_at

DATA = Path(__file__).resolve().parents[1] / "data"
EXCERPT = DATA / "gait10dof18musc_subject01_walk_grf_excerpt.mot"
SHARED_GRF = (Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "opensim-core"
              / "gait10dof18musc_subject01_walk_grf.mot")


def plate(name="p", n=5, rate_hz=100.0):
    t = np.arange(n) / rate_hz
    ramp = np.column_stack([t, 2 * t, 3 * t + 700.0])
    return ForcePlate(name, t, ramp, ramp / 1000.0, ramp / 10.0)


def test_plate_checks_its_shapes_and_time():
    with pytest.raises(ParameterError, match="strictly increasing"):
        ForcePlate("a", [0.0, 0.0], np.zeros((2, 3)), np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(InputShapeError, match=r"'a' cop_m: expected shape \(2, 3\), got \(2, 2\)"):
        ForcePlate("a", [0.0, 1.0], np.zeros((2, 3)), np.zeros((2, 2)), np.zeros((2, 3)))


def test_resampling_a_linear_signal_is_exact_and_stays_inside_the_recording():
    p = plate(n=11)
    t = np.array([0.013, 0.05, 0.0999])
    r = p.resampled(t)
    np.testing.assert_allclose(r.grf_N, np.column_stack([t, 2 * t, 3 * t + 700.0]), rtol=1e-12)
    assert r.rate_hz == pytest.approx(2 / (0.0999 - 0.013))
    with pytest.raises(ParameterError, match=r"within the plate's \[0.0000, 0.1000\] s"):
        p.resampled([0.0, 0.2])


def test_tidy_table_round_trips():
    plates = (plate("left", 4), plate("right", 6, 50.0))
    table = plates_to_frame(plates)
    assert tuple(table.columns) == PLATE_COLUMNS and len(table) == 10
    assert table["grf_z_N"].iloc[1] == plates[0].grf_N[1, 2] and table["plate"].iloc[4] == "right"
    back = plates_from_frame(table)
    assert [p.name for p in back] == ["left", "right"]
    for a, b in zip(plates, back):
        for attr in ("time_s", "grf_N", "cop_m", "free_moment_Nm"):
            np.testing.assert_array_equal(getattr(a, attr), getattr(b, attr))
    assert plates[0].to_frame().equals(table.iloc[:4])
    assert tuple(plates_to_frame([]).columns) == PLATE_COLUMNS
    with pytest.raises(InputShapeError, match="missing \\['cop_x_m'\\]"):
        plates_from_frame(table.drop(columns="cop_x_m"))


def test_opensim_axes_map_to_the_z_up_world_by_a_proper_rotation():
    R = axis_mapping("opensim")
    assert R is OPENSIM_TO_WORLD and np.allclose(R @ R.T, np.eye(3)) and np.linalg.det(R) == pytest.approx(1.0)
    np.testing.assert_array_equal(R @ [0.0, 1.0, 0.0], [0.0, 0.0, 1.0])  # OpenSim y (up) → world z (up)
    np.testing.assert_array_equal(R @ [0.0, 0.0, 1.0], [0.0, -1.0, 0.0])  # OpenSim z (right) → world -y (y is left)
    np.testing.assert_array_equal(R @ [1.0, 0.0, 0.0], [1.0, 0.0, 0.0])  # forward stays x
    assert np.array_equal(axis_mapping("file"), np.eye(3)) and set(AXIS_MAPPINGS) == {"opensim", "file"}
    with pytest.raises(ParameterError, match="frame: expected one of \\['file', 'opensim'\\], got 'y_up'"):
        axis_mapping("y_up")


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-10, 10) | st.just(float("nan")), min_size=3, max_size=3))
def test_axis_mapping_equals_the_matrix_product_and_keeps_a_nan_in_its_own_axis(v):
    v = np.array(v)
    for rot in AXIS_MAPPINGS.values():
        out = map_axes(v, rot)
        np.testing.assert_array_equal(np.isnan(out), np.abs(rot) @ np.isnan(v) > 0)  # NaN moves with its axis
        np.testing.assert_array_equal(np.nan_to_num(out), rot @ np.nan_to_num(v))  # exact elsewhere
    general = np.array([[0.6, -0.8, 0.0], [0.8, 0.6, 0.0], [0.0, 0.0, 1.0]])  # not a permutation: matrix product
    np.testing.assert_allclose(map_axes(np.nan_to_num(v), general), general @ np.nan_to_num(v))


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-2000, 2000), min_size=3, max_size=30), st.floats(0, 100))
def test_cop_is_nan_exactly_where_the_vertical_load_is_below_the_threshold(fz, load):
    fz = np.array(fz)
    grf = np.column_stack([np.ones_like(fz), np.ones_like(fz), fz])
    cop = cop_where_loaded(grf, np.ones((fz.size, 3)), min_load_N=load)
    np.testing.assert_array_equal(np.isnan(cop[:, 0]), fz < load)
    assert np.all(cop[fz >= load] == 1.0)


def test_grf_excerpt_columns_land_on_the_world_axes():
    with pytest.warns(FileFormatWarning, match="nRows=1501 but the table has 20"):
        plates = read_grf_mot(EXCERPT)
    with pytest.warns(FileFormatWarning):
        cols = read_mot(EXCERPT).columns
    assert [p.name for p in plates] == ["ground", "1_ground"]
    right, left = plates
    assert right.time_s.size == 20 and right.rate_hz == pytest.approx(600.0, rel=0.01)
    for p, pre in ((right, ""), (left, "1_")):
        np.testing.assert_array_equal(p.grf_N[:, 0], cols[f"{pre}ground_force_vx"])
        np.testing.assert_array_equal(p.grf_N[:, 1], -cols[f"{pre}ground_force_vz"])
        np.testing.assert_array_equal(p.grf_N[:, 2], cols[f"{pre}ground_force_vy"])
        np.testing.assert_array_equal(p.cop_m[:, 1], -cols[f"{pre}ground_force_pz"])
        np.testing.assert_array_equal(p.free_moment_Nm[:, 2], cols[f"{pre}ground_torque_y"])
    assert right.grf_N[0, 2] == 745.4661142 and left.cop_m[0, 0] == 0.81009656
    with pytest.warns(FileFormatWarning):
        raw = read_grf_mot(EXCERPT, frame="file")
    np.testing.assert_array_equal(raw[0].grf_N[:, 1], cols["ground_force_vy"])


def test_the_cop_is_masked_by_opensims_vertical_in_either_frame():
    """An OpenSim GRF file is y up: a plate is loaded by its y force also with frame="file" (the file's axes
    kept).  The excerpt's lateral (z) forces are all negative, so a z mask would drop all 40 COP samples."""
    with pytest.warns(FileFormatWarning):
        cols = read_mot(EXCERPT).columns
    assert (cols["ground_force_vz"] < 0).all() and (cols["1_ground_force_vz"] < 0).all()
    for load, unloaded in ((20.0, 0), (30.0, 2)):   # plate 1_ground: 20.5 N, 28.8 N, 37.1 N, ...
        with pytest.warns(FileFormatWarning):
            raw = read_grf_mot(EXCERPT, frame="file", min_load_N=load)
        with pytest.warns(FileFormatWarning):
            world = read_grf_mot(EXCERPT, min_load_N=load)
        for p, q, pre in zip(raw, world, ("", "1_")):
            loaded = cols[f"{pre}ground_force_vy"].to_numpy() >= load
            np.testing.assert_array_equal(np.isfinite(p.cop_m).all(axis=1), loaded)
            np.testing.assert_array_equal(np.isfinite(q.cop_m).all(axis=1), loaded)
            np.testing.assert_array_equal(p.cop_m[loaded], cols[[f"{pre}ground_force_p{a}" for a in "xyz"]][loaded])
        assert np.isnan(raw[1].cop_m[:unloaded]).all() and np.isfinite(raw[1].cop_m[unloaded:]).all()


def test_full_opensim_grf_file_keeps_every_loaded_cop_sample_in_either_frame():
    if not SHARED_GRF.is_file():
        pytest.skip(f"real sample file {SHARED_GRF} not present")
    cols = read_mot(SHARED_GRF).columns
    kept = {f: [int(np.isfinite(p.cop_m[:, 0]).sum()) for p in read_grf_mot(SHARED_GRF, frame=f)]
            for f in ("opensim", "file")}
    assert kept["opensim"] == kept["file"] == [int((cols[f"{pre}ground_force_vy"] >= 20.0).sum()) for pre in ("", "1_")]
    assert kept["file"] == [963, 961]   # measured; a z mask kept 52 and 678


GRF_HEADER = "grf\nversion=1\nnColumns={n}\ninDegrees=yes\nendheader\n"


def write_grf(path, names, rows):
    text = GRF_HEADER.format(n=len(names)) + "\t".join(names) + "\n"
    text += "".join("\t".join(repr(float(v)) for v in r) + "\n" for r in rows)
    path.write_text(text, encoding="utf-8")
    return path


def test_a_plate_without_torques_gets_a_zero_free_moment_and_a_warning(tmp_path):
    names = ["time"] + [f"r_ground_force_{k}{a}" for k in "vp" for a in "xyz"]
    f = write_grf(tmp_path / "grf.mot", names, [[0.0, 1, 800, 2, 0.1, 0, 0.2], [0.01, 1, 10, 2, 0.1, 0, 0.2]])
    with pytest.warns(FileFormatWarning, match="plate 'r_ground': no torque columns"):
        (p,) = read_grf_mot(f)
    assert (p.free_moment_Nm == 0).all()
    np.testing.assert_array_equal(p.grf_N, [[1.0, -2.0, 800.0], [1.0, -2.0, 10.0]])
    assert np.isnan(p.cop_m[1]).all() and np.allclose(p.cop_m[0], [0.1, -0.2, 0.0])  # 10 N < 20 N: unloaded


def test_incomplete_plates_and_files_without_grf_columns_are_refused(tmp_path):
    names = ["time", "ground_force_vx", "ground_force_vy", "ground_force_px", "ground_force_py", "ground_force_pz"]
    f = write_grf(tmp_path / "short.mot", names, [[0.0, 1, 2, 3, 4, 5], [0.1, 1, 2, 3, 4, 5]])
    with raises_at(f, column="ground_force_vz", match="plate 'ground': expected columns ground_force_vx/y/z"):
        read_grf_mot(f)
    g = write_grf(tmp_path / "angles.mot", ["time", "knee_angle_r"], [[0.0, 1.0], [0.1, 2.0]])
    with raises_at(g, match="no ground-reaction columns"):
        read_grf_mot(g)


def test_full_opensim_grf_file_carries_a_body_weight():
    if not SHARED_GRF.is_file():
        pytest.skip(f"real sample file {SHARED_GRF} not present")
    right, left = read_grf_mot(SHARED_GRF)
    assert right.time_s.size == 1501
    total = right.grf_N[:, 2] + left.grf_N[:, 2]
    assert min(right.grf_N[:, 2].min(), left.grf_N[:, 2].min()) >= 0.0  # z up: the ground only pushes
    assert 400.0 < float(np.mean(total)) < 1200.0  # measured: ~715 N over the walk
    both = (right.grf_N[:, 2] > 50) & (left.grf_N[:, 2] > 50)
    assert 400.0 < float(np.mean(total[both])) < 1200.0


def test_write_grf_mot_round_trip(tmp_path):
    """write_grf_mot → read_grf_mot gives the plates back (OpenSim y-up axes in the file)."""
    from reachlab.io.force_plates import ForcePlate, read_grf_mot, write_grf_mot
    rng = np.random.default_rng(3)
    t = np.arange(50) / 100.0
    plates = [ForcePlate(n, t, rng.normal(0, 50, (50, 3)) + [0, 0, 400], rng.normal(0, 0.1, (50, 3)) * [1, 1, 0],
                         rng.normal(0, 1, (50, 3)) * [0, 0, 1]) for n in ("left", "right")]
    path = write_grf_mot(tmp_path / "t_grf.mot", plates)
    head = path.read_text().splitlines()[:8]
    assert head[1] == "version=1" and "endheader" in head
    back = read_grf_mot(path)
    assert [p.name for p in back] == ["1_ground", "2_ground"]
    for a, b in zip(plates, back):
        np.testing.assert_allclose(b.time_s, a.time_s, atol=1e-10)
        np.testing.assert_allclose(b.grf_N, a.grf_N, atol=1e-9)
        np.testing.assert_allclose(b.cop_m, a.cop_m, atol=1e-9)
        np.testing.assert_allclose(b.free_moment_Nm, a.free_moment_Nm, atol=1e-9)


def test_write_grf_mot_refuses_plates_on_different_clocks(tmp_path):
    from reachlab.errors import ParameterError
    from reachlab.io.force_plates import ForcePlate, write_grf_mot
    z = np.zeros((5, 3)) + [0, 0, 100]
    a = ForcePlate("a", np.arange(5) / 10, z, z * 0, z * 0)
    b = ForcePlate("b", np.arange(5) / 20, z, z * 0, z * 0)
    with pytest.raises(ParameterError, match="one time base"):
        write_grf_mot(tmp_path / "x.mot", [a, b])
    assert not list(tmp_path.iterdir())


def test_delayed_moves_the_clock_and_keeps_the_signals():
    p = plate(n=5)
    late = p.delayed(0.25)
    assert np.array_equal(late.time_s, p.time_s + 0.25) and late.name == p.name and late.origin == p.origin
    for attr in ("grf_N", "cop_m", "free_moment_Nm"):
        assert np.array_equal(getattr(late, attr), getattr(p, attr))
    assert np.allclose(late.resampled([0.26, 0.27]).grf_N, p.resampled([0.01, 0.02]).grf_N)   # the same, 0.25 s later
