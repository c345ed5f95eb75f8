"""reachlab.trajectory.metadata: units per column, subject, rate, version and synthetic flag in the Parquet
schema of trajectory files — written by both writers (ingest layout, simulation runner), read back with
pyarrow, deterministic, invisible to the existing readers."""
from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from reachlab._version import __version__
from reachlab.errors import FileFormatError, ParameterError
from reachlab.ingest.layout import load_trajectory, trajectory_path, write_trajectory
from reachlab.settings import SimulationSettings
from reachlab.simulation.runner import RUNS_DIR, RunSpec, load_cached, read_run_trajectory, run_specs
from reachlab.trajectory.metadata import (
    KIND_KEY,
    LAB_FRAME_KEY,
    RATE_KEY,
    SUBJECT_KEY,
    SYNTHETIC_KEY,
    UNITS_KEY,
    VERSION_KEY,
    column_unit,
    column_units,
    nominal_rate_hz,
    read_metadata,
    schema_metadata,
)
from reachlab.vocabulary import DOF_NAMES


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """One stored simulation (high target, error cost, ~1 s): (spec, folder)."""
    out = tmp_path_factory.mktemp("meta_sim")
    spec = RunSpec(68.59, 1.6912, "mixed", "high", "error", SimulationSettings(), label="paper subject")
    records = run_specs([spec], out)
    assert records["error"].iloc[0] == "", records["error"].iloc[0]
    return spec, out


@pytest.fixture(scope="module")
def table(run):
    spec, out = run
    return read_run_trajectory(out / RUNS_DIR / f"{spec.stem()}.parquet")


@pytest.mark.parametrize("name, unit", [
    ("time_s", "s"), ("q_knee_flex", "rad"), ("qd_r_elbow_rot", "rad/s"), ("qdd_l_wrist_abd", "rad/s^2"),
    ("tau_hip_flex", "N·m"), ("power_lumbar_rot", "W"), ("total_abs_power_W", "W"), ("com_x_m", "m"),
    ("hand_vx_m_s", "m/s"), ("hand_az_m_s2", "m/s^2"), ("hand_jy_m_s3", "m/s^3"), ("hand_speed_m_s", "m/s"),
    ("hand_dist_m", "m"), ("lm_r_fingertip_z_m", "m"), ("q_not_a_dof", ""), ("phase", ""), ("tau", "")])
def test_the_unit_comes_from_the_column_name(name, unit):
    assert column_unit(name) == unit


def test_every_column_of_a_real_trajectory_table_has_a_unit(table):
    units = column_units(table.columns)
    assert list(units) == list(table.columns) and len(units) == 250
    assert not [c for c, u in units.items() if not u]
    assert {units[f"q_{n}"] for n in DOF_NAMES} == {"rad"} and {units[f"tau_{n}"] for n in DOF_NAMES} == {"N·m"}


def test_nominal_rate():
    assert nominal_rate_hz(np.arange(5) / 120.0) == pytest.approx(120.0, rel=1e-12)
    assert nominal_rate_hz([0.0, 0.01, 0.02, 0.5]) == pytest.approx(100.0)  # median interval: a gap does not count
    assert np.isnan(nominal_rate_hz([1.0]))


def test_simulation_runs_carry_the_metadata(run, table):
    spec, out = run
    path = out / RUNS_DIR / f"{spec.stem()}.parquet"
    raw = pq.read_schema(path).metadata  # plain pyarrow, keys as bytes
    assert raw[KIND_KEY] == b"simulation" and raw[SYNTHETIC_KEY] == b"true" and raw[RATE_KEY] == b"1000"
    assert raw[VERSION_KEY] == __version__.encode() and raw[SUBJECT_KEY] == b"paper subject"
    assert json.loads(raw[UNITS_KEY].decode("utf-8")) == column_units(table.columns)
    meta = read_metadata(path)
    assert (meta.kind, meta.subject, meta.rate_hz, meta.synthetic, meta.version) == \
        ("simulation", "paper subject", 1000.0, True, __version__)
    # the readers that ignore the metadata are unaffected: the cache still finds the run
    assert load_cached(spec, out) is not None
    assert np.diff(table["time_s"].to_numpy()) == pytest.approx(1e-3)


def test_trial_trajectories_carry_the_metadata_and_read_back_identically(table, tmp_path):
    processed = tmp_path / "processed"
    path = write_trajectory(table, trajectory_path(processed, "S01_high_1"), subject="S01", synthetic=True)
    meta = read_metadata(path)
    assert (meta.kind, meta.subject, meta.synthetic, meta.version) == ("trial", "S01", True, __version__)
    assert meta.rate_hz == pytest.approx(1000.0, rel=1e-9)  # from time_s
    assert meta.units == column_units(table.columns)
    pd.testing.assert_frame_equal(load_trajectory(processed, "S01_high_1"), table)
    pd.testing.assert_frame_equal(pd.read_parquet(path), table)
    # not told: empty in the file, None when read
    bare = read_metadata(write_trajectory(table.iloc[:3], tmp_path / "bare.parquet", rate_hz=120))
    assert (bare.subject, bare.synthetic, bare.rate_hz) == (None, None, 120.0)
    assert pq.read_schema(tmp_path / "bare.parquet").metadata[SUBJECT_KEY] == b""


def test_writing_is_deterministic(table, tmp_path):
    one = write_trajectory(table, tmp_path / "a.parquet", subject="S01", synthetic=False).read_bytes()
    two = write_trajectory(table, tmp_path / "b.parquet", subject="S01", synthetic=False).read_bytes()
    assert one == two
    assert read_metadata(tmp_path / "a.parquet").synthetic is False
    assert schema_metadata(table, kind="trial") == schema_metadata(table.copy(), kind="trial")


def test_files_without_metadata_and_bad_files(tmp_path):
    pd.DataFrame({"time_s": [0.0, 1.0]}).to_parquet(tmp_path / "plain.parquet")
    meta = read_metadata(tmp_path / "plain.parquet")
    assert (meta.units, meta.kind, meta.subject, meta.rate_hz, meta.version, meta.synthetic) == \
        ({}, None, None, None, None, None)
    (tmp_path / "junk.parquet").write_bytes(b"not parquet")
    with pytest.raises(FileFormatError, match="junk.parquet: cannot read the Parquet schema"):
        read_metadata(tmp_path / "junk.parquet")
    table = pq.read_table(tmp_path / "plain.parquet").replace_schema_metadata({UNITS_KEY: b"[1, 2]"})
    pq.write_table(table, tmp_path / "list.parquet")
    with pytest.raises(FileFormatError, match="reachlab.units: expected a JSON object, got list"):
        read_metadata(tmp_path / "list.parquet")


@pytest.mark.parametrize("kwargs, match", [(dict(kind="trials"), "kind: expected 'trial' or 'simulation'"),
                                           (dict(kind="trial", rate_hz=0.0), "rate_hz: expected a positive"),
                                           (dict(kind="trial", rate_hz=float("nan")), "rate_hz")])
def test_bad_arguments(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        schema_metadata(pd.DataFrame({"time_s": [0.0, 1.0]}), **kwargs)


def test_a_lab_frame_is_recorded_only_when_given_and_read_back(table, tmp_path):
    c, s = np.cos(0.3), np.sin(0.3)
    frame = {"rotation": [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]], "origin_lab_m": [0.6, 0.8, 0.0]}
    path = write_trajectory(table.iloc[:5], tmp_path / "lab.parquet", lab_frame=frame)
    got = read_metadata(path).lab_frame
    np.testing.assert_array_equal(got["rotation"], frame["rotation"])
    np.testing.assert_array_equal(got["origin_lab_m"], frame["origin_lab_m"])
    plain = write_trajectory(table.iloc[:5], tmp_path / "plain.parquet")
    assert read_metadata(plain).lab_frame is None and LAB_FRAME_KEY not in pq.read_schema(plain).metadata


@pytest.mark.parametrize("frame, match", [
    ({"rotation": np.eye(3).tolist()}, "lab_frame: expected"),                                 # no origin
    ({"rotation": (2 * np.eye(3)).tolist(), "origin_lab_m": [0, 0, 0]}, "3×3 rotation"),      # not orthonormal
    ({"rotation": np.diag([1.0, 1.0, -1.0]).tolist(), "origin_lab_m": [0, 0, 0]}, "rotation"),  # a reflection
    ({"rotation": np.eye(3).tolist(), "origin_lab_m": [0, float("nan"), 0]}, "finite 3-vector")])
def test_a_bad_lab_frame_is_refused_when_written_and_when_read(frame, match, tmp_path):
    df = pd.DataFrame({"time_s": [0.0, 1.0]})
    with pytest.raises(ParameterError, match=match):
        schema_metadata(df, kind="trial", lab_frame=frame)
    table = pq.read_table(write_trajectory(df, tmp_path / "t.parquet"))
    meta = {**table.schema.metadata, LAB_FRAME_KEY: json.dumps(frame).encode()}
    pq.write_table(table.replace_schema_metadata(meta), tmp_path / "bad.parquet")
    with pytest.raises(FileFormatError, match=f"bad.parquet.*reachlab.lab_frame"):
        read_metadata(tmp_path / "bad.parquet")
