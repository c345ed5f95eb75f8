"""Physical bounds and rate limits of sensor trials (reachlab.io._sensor_checks, issue 11).

Impossible samples (non-finite, |angle| beyond 10 turns, a sensor beyond 100 m from the
transmitter) stop the read naming file, row and column; implausible sample steps (angular rate
beyond 50 rad/s, speed beyond 20 m/s, e.g. a one-sample spike) only warn.  A normal trial —
the synthetic cohort — gives no warning at all.
"""
from __future__ import annotations

import re
import warnings

import numpy as np
import pytest

from reachlab.io import REQUIRED_SENSORS, FileFormatWarning, read_sensor_trial, read_subjects, write_sensor_trial
from reachlab.io._sensor_checks import check_physical, check_rates
from reachlab.io.sensor_format import MAX_ABS_ANGLE_RAD, MAX_ABS_POSITION_M, MAX_ANGULAR_RATE_RAD_S, MAX_LINEAR_RATE_M_S
from reachlab.rotations import decompose_euler_zyx, rot_x, rot_y, rot_z
from reachlab.synth import synth_cohort

from .helpers import raises_at
from .test_sensor_trial import lines_of, make_fields, read_quiet, set_cell, write_valid

SPIKE_SAMPLE = 60  # mid-trial (121 samples at 120 Hz)


def cell(path, sample, column):
    """The text of one sample's cell (tab-separated file)."""
    lines = lines_of(path)
    h = next(i for i, ln in enumerate(lines) if ln.startswith("Sample #"))
    return lines[h + 1 + sample].split("\t")[lines[h].split("\t").index(column)]


def warns_at(path, *, row, column, match):
    """pytest.warns for a FileFormatWarning naming the file, row and column."""
    parts = [re.escape(path.name), re.escape(f"row {row}"), re.escape(f"column {column!r}"), match]
    return pytest.warns(FileFormatWarning, match=re.compile("".join(f"(?=.*{p})" for p in parts), re.DOTALL))


def test_bounds_are_the_documented_constants():
    assert MAX_ABS_ANGLE_RAD == pytest.approx(np.deg2rad(3600.0))
    assert (MAX_ABS_POSITION_M, MAX_ANGULAR_RATE_RAD_S, MAX_LINEAR_RATE_M_S) == (100.0, 50.0, 20.0)


# ----------------------------------------------------------------------------- impossible → error


@pytest.mark.parametrize("angle_unit", ["deg", "rad"])
def test_one_sample_1e300_angle_spike_inside_a_reach_is_rejected(tmp_path, angle_unit):
    path, _ = write_valid(tmp_path, angle_unit=angle_unit)
    row = set_cell(path, SPIKE_SAMPLE, "r_forearm_azimuth", "1e300")
    # in a rad file the spike is not mistaken for evidence of degrees: the row is named
    with raises_at(path, row=row, column="r_forearm_azimuth", match="impossible angle.*10 full turns"):
        read_sensor_trial(path)


@pytest.mark.parametrize("value", ["3601", "-5000", "1e6"])
def test_angles_beyond_ten_turns_are_rejected(tmp_path, value):
    path, _ = write_valid(tmp_path)
    row = set_cell(path, 3, "t1_elevation", value)
    with raises_at(path, row=row, column="t1_elevation", match=r"impossible angle: expected \|angle\| <= 62\.83"):
        read_sensor_trial(path)


@pytest.mark.parametrize("position_unit, value", [("mm", "1e300"), ("mm", "-100001"), ("m", "150"), ("cm", "1e5")])
def test_positions_beyond_100_m_are_rejected(tmp_path, position_unit, value):
    path, _ = write_valid(tmp_path, position_unit=position_unit)
    row = set_cell(path, SPIKE_SAMPLE, "l_shank_y", value)
    with raises_at(path, row=row, column="l_shank_y", match="impossible position.*<= 100 m"):
        read_sensor_trial(path)


def test_position_bound_is_the_distance_from_the_transmitter(tmp_path):
    # 70 m in each coordinate: every coordinate < 100 m but the sensor is 121 m away
    path, _ = write_valid(tmp_path, position_unit="m")
    for axis in "xyz":
        row = set_cell(path, 5, f"sacrum_{axis}", "70")
    with raises_at(path, row=row, column="sacrum_x", match="impossible position.*got 121\\.2"):
        read_sensor_trial(path)


def test_first_impossible_row_is_named(tmp_path):
    path, _ = write_valid(tmp_path)
    set_cell(path, 40, "t1_roll", "1e9")
    row = set_cell(path, 20, "sacrum_x", "1e9")
    with raises_at(path, row=row, column="sacrum_x", match="impossible position"):
        read_sensor_trial(path)


def test_non_finite_values_are_rejected_and_missing_cells_left_to_gap_filling():
    names = [f"{s}_{f}" for s in ("t1", "l1") for f in ("azimuth", "elevation", "roll", "x", "y", "z")]
    index = {n: j for j, n in enumerate(names)}
    data = np.zeros((5, len(names)))
    data[3, index["l1_elevation"]] = np.nan  # a gap: fill_gaps' business
    data[2, index["t1_z"]] = np.inf
    rows = [11, 12, 13, 14, 15]
    with raises_at("f.txt", row=13, column="t1_z", match="impossible position.*got inf m"):
        check_physical("f.txt", data, rows, ("t1", "l1"), index, np.pi / 180, 1e-3)
    data[2, index["t1_z"]] = 0.0
    check_physical("f.txt", data, rows, ("t1", "l1"), index, np.pi / 180, 1e-3)
    data[4, index["l1_roll"]] = -np.inf
    with raises_at("f.txt", row=15, column="l1_roll", match="impossible angle.*got -inf deg"):
        check_physical("f.txt", data, rows, ("t1", "l1"), index, np.pi / 180, 1e-3)


def test_a_spike_beside_a_gap_is_named_not_the_interpolated_cells(tmp_path):
    path, _ = write_valid(tmp_path)
    for k in (SPIKE_SAMPLE - 2, SPIKE_SAMPLE - 1):
        set_cell(path, k, "l_thigh_roll", "")
    row = set_cell(path, SPIKE_SAMPLE, "l_thigh_roll", "-1e300")
    with raises_at(path, row=row, column="l_thigh_roll", match="impossible angle.*got -1e\\+300 deg"):
        read_sensor_trial(path)


def test_values_just_inside_the_bounds_are_accepted(tmp_path):
    path, _ = write_valid(tmp_path, position_unit="m")
    for k in range(121):  # a constant (no rate) far-away sensor with a 3599° azimuth
        set_cell(path, k, "l1_azimuth", "3599")
        set_cell(path, k, "l1_x", "99.9")
    trial = read_quiet(path)
    assert trial.position_m["l1"][0, 0] == 99.9


# ----------------------------------------------------------------------------- implausible → warning


def test_one_sample_angle_spike_warns_and_is_kept(tmp_path):
    path, _ = write_valid(tmp_path)
    value = float(cell(path, SPIKE_SAMPLE, "r_forearm_roll")) + 90.0
    row = set_cell(path, SPIKE_SAMPLE, "r_forearm_roll", repr(value))
    with warns_at(path, row=row, column="r_forearm_roll",
                  match=f"implausible angular rate.*one-sample spike at row {row}.*at most 50 rad/s") as rec:
        trial = read_sensor_trial(path)
    assert len(rec) == 1 and trial.warnings == (str(rec[0].message),)
    assert "2 step(s)" in trial.warnings[0]
    assert trial.orientation_rad["r_forearm"][SPIKE_SAMPLE, 2] == pytest.approx(np.deg2rad(value))


def test_one_sample_position_spike_warns(tmp_path):
    path, _ = write_valid(tmp_path)  # positions in mm
    value = float(cell(path, SPIKE_SAMPLE, "r_upper_arm_z")) + 300.0  # 0.3 m in 1/120 s = 36 m/s
    row = set_cell(path, SPIKE_SAMPLE, "r_upper_arm_z", repr(value))
    with warns_at(path, row=row, column="r_upper_arm_z", match="implausible linear rate.*one-sample spike"):
        read_sensor_trial(path)


def test_a_jump_that_stays_is_called_a_jump(tmp_path):
    fields = make_fields()
    fields["position_m"]["l_forearm"][70:, 0] += 0.5
    path = write_sensor_trial(fields, tmp_path / "jump.txt")
    row = 10 + 71  # 9 preamble lines + header; sample 70 is on line 81
    with warns_at(path, row=row, column="l_forearm_x", match=r"linear rate \d+(\.\d+)? m/s.*\(a jump\).*1 step\(s\)"):
        read_sensor_trial(path)


@pytest.mark.parametrize("rate, warns", [(0.8 * MAX_ANGULAR_RATE_RAD_S, False), (1.2 * MAX_ANGULAR_RATE_RAD_S, True)])
def test_angular_rate_limit(tmp_path, rate, warns):
    fields = make_fields()
    t = fields["time_s"]
    spin = np.where((t > 0.4) & (t < 0.5), rate * (t - 0.4), 0.0) + np.where(t >= 0.5, rate * 0.1, 0.0)
    fields["orientation_rad"]["l_upper_arm"][:, 0] = (spin + np.pi) % (2 * np.pi) - np.pi
    path = write_sensor_trial(fields, tmp_path / "spin.txt", angle_unit="rad")
    if warns:
        with pytest.warns(FileFormatWarning, match="'l_upper_arm_azimuth': implausible angular rate"):
            read_sensor_trial(path)
    else:
        read_quiet(path)


@pytest.mark.parametrize("speed, warns", [(0.8 * MAX_LINEAR_RATE_M_S, False), (1.2 * MAX_LINEAR_RATE_M_S, True)])
def test_linear_rate_limit(tmp_path, speed, warns):
    fields = make_fields()
    t = fields["time_s"]
    fields["position_m"]["r_shank"][:, 1] = np.clip(speed * (t - 0.4), 0.0, 2.0)
    path = write_sensor_trial(fields, tmp_path / "fast.txt", position_unit="m")
    if warns:
        with pytest.warns(FileFormatWarning, match="'r_shank_y': implausible linear rate"):
            read_sensor_trial(path)
    else:
        read_quiet(path)


def test_wrap_around_is_not_a_spike(tmp_path):
    fields = make_fields()
    az = np.deg2rad(170.0) + np.linspace(0.0, np.deg2rad(20.0), 121)  # 170° .. 190° → wraps to -170°
    fields["orientation_rad"]["t1"][:, 0] = (az + np.pi) % (2 * np.pi) - np.pi
    path = write_sensor_trial(fields, tmp_path / "wrap.txt")
    trial = read_quiet(path)
    assert np.abs(np.diff(trial.orientation_rad["t1"][:, 0])).max() > np.deg2rad(350)  # the raw jump


def test_gimbal_lock_is_not_a_spike(tmp_path):
    # a slow tilt through elevation 90°: the Euler angles flip (azimuth and roll by 180°) between
    # two samples, the orientation itself moves by 0.55 rad/s
    fields = make_fields()
    t = fields["time_s"]
    R = rot_z(np.full_like(t, 0.2)) @ rot_y(1.3 + 0.55 * t) @ rot_x(np.full_like(t, 0.1))
    fields["orientation_rad"]["t1"] = euler = decompose_euler_zyx(R)
    assert np.abs(np.diff(euler[:, 0])).max() > 3.0 and np.abs(np.diff(euler[:, 2])).max() > 3.0
    path = write_sensor_trial(fields, tmp_path / "gimbal.txt", angle_unit="rad")
    read_quiet(path)


def test_check_rates_reports_each_sensor_once():
    n = 10
    time = np.arange(n) / 120.0
    orientation = {s: np.zeros((n, 3)) for s in ("t1", "l1")}
    position = {s: np.zeros((n, 3)) for s in ("t1", "l1")}
    orientation["t1"][[2, 6], 1] = 1.0  # two spikes of 1 rad (120 rad/s)
    notes = []
    check_rates("f.txt", time, list(range(5, 15)), orientation, position, notes)
    assert len(notes) == 1
    assert notes[0].startswith("f.txt: row 7, column 't1_elevation': implausible angular rate 120 rad/s")
    assert "one-sample spike at row 7" in notes[0] and "4 step(s)" in notes[0]


# ----------------------------------------------------------------------------- a normal trial: no warning


def test_synthetic_cohort_reads_without_any_warning(tmp_path):
    trials = synth_cohort(tmp_path, subjects=2, seed=5, trials=1, optional_sensors=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert read_subjects(tmp_path / "subjects.csv").attrs["warnings"] == ()
    for t in trials:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            trial = read_sensor_trial(t.sensor_file)
        assert trial.warnings == () and len(trial.sensors) == len(REQUIRED_SENSORS) + 3
