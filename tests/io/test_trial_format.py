"""Trial-format descriptions: parsing the [ingest.format] table, errors naming the key, file-name identities."""
from __future__ import annotations

import pytest

from reachlab.errors import FileFormatError, ParameterError
from reachlab.io.trial_format import TrialFormat, load_trial_format, peek_subject, trial_format, trial_identity

TEMPLATES = {"orientation_columns": ["{label} Az", "{label} El", "{label} Ro"],
             "position_columns": ["{label} X", "{label} Y", "{label} Z"]}


def test_labels_expand_templates_and_segments_name_sensors():
    fmt = trial_format({**TEMPLATES, "sensors": {"pelvis": "S7", "r_shank": {"orientation": ["a", "b", "c"]}}})
    assert [s.sensor for s in fmt.sensors] == ["r_shank", "sacrum"]   # SENSORS order
    assert fmt.sensors[1].orientation == ("S7 Az", "S7 El", "S7 Ro") and fmt.sensors[1].position[2] == "S7 Z"
    assert fmt.sensors[0].position == ()
    assert trial_format(fmt) is fmt and hash(fmt)


def test_identity_from_the_file_name_with_target_labels_and_fixed_values(tmp_path):
    fmt = trial_format({"file_name": "{subject}-T{target}-{trial}.tsv", "targets": {"1": "high", "3": "low"}})
    assert trial_identity(fmt, tmp_path / "P_07-T3-12.tsv") == ("P_07", "low", 12)
    assert peek_subject(fmt, tmp_path / "P_07-T3-12.tsv") == "P_07"
    with pytest.raises(FileFormatError, match=r"does not match the format's file_name .* got 'P07_3_1\.tsv'"):
        trial_identity(fmt, tmp_path / "P07_3_1.tsv")
    with pytest.raises(FileFormatError, match=r"unknown target '2'.*targets = \{2 = "):
        trial_identity(fmt, tmp_path / "P07-T2-1.tsv")
    fixed = trial_format({"file_name": "std_{subject}_walk*.mot", "target": "middle", "trial": 4})
    assert trial_identity(fixed, tmp_path / "std_subject01_walk1_ik.mot") == ("subject01", "middle", 4)
    with pytest.raises(FileFormatError, match="no trial"):
        trial_identity(trial_format({"file_name": "{subject}_{target}.csv"}), tmp_path / "S1_high.csv")


@pytest.mark.parametrize("table, match", [
    ({"delimitr": "tab"}, r"ingest\.format: unknown key 'delimitr'"),
    ({"delimiter": "|"}, r"ingest\.format\.delimiter: expected one of"),
    ({"euler_sequence": "ZZY"}, r"ingest\.format\.euler_sequence: expected one of XYZ"),
    ({"euler_frame": "fixed"}, r"euler_frame: expected one of 'intrinsic', 'extrinsic'"),
    ({"orientation": "axis-angle"}, r"orientation: expected one of 'euler', 'quaternion', 'matrix'"),
    ({"angle_unit": "grad"}, r"angle_unit"),
    ({"header_line": 0}, r"header_line: expected the 1-based line"),
    ({"time_column": ""}, r"rate_hz: expected a rate when there is no time_column"),
    ({"rate_hz": -1}, r"rate_hz: expected a positive number"),
    ({"target": "top"}, r"target: expected one of"),
    ({"sensors": {"nose": "S1"}}, r"sensors\.nose: expected a reachlab sensor"),
    ({"sensors": {"pelvis": "S1", "sacrum": "S2"}, **TEMPLATES}, r"sensor 'sacrum' is given twice"),
    ({"orientation": "quaternion", "sensors": {"t1": {"orientation": ["a", "b", "c"]}}},
     r"sensors\.t1: expected 4 orientation columns"),
    ({"transmitter_to_world": "z_up"}, r"transmitter_to_world: expected one of"),
    ({"file_name": "{trial}_{trial}.txt"}, r"file_name: .* repeats a placeholder"),
])
def test_errors_name_the_key(table, match):
    with pytest.raises(ParameterError, match=match):
        trial_format(table)


def test_a_description_file(tmp_path):
    p = tmp_path / "lab.toml"
    p.write_text('name = "lab"\ndelimiter = "comma"\nrate_hz = 100\n[sensors.l1]\norientation = ["q"]\n')
    fmt = load_trial_format(p)
    assert (fmt.name, fmt.separator, fmt.rate_hz, fmt.sensors[0].orientation) == ("lab", ",", 100.0, ("q",))
    assert isinstance(fmt.rate_hz, float) and TrialFormat().separator == "auto"
    p.write_text("rate_hz = \n")
    with pytest.raises(FileFormatError, match="lab.toml.*expected a TOML format description"):
        load_trial_format(p)
    p.write_text("header_line = -2\n")
    with pytest.raises(ParameterError, match=r"lab\.toml\.header_line"):
        load_trial_format(p)
    with pytest.raises(FileFormatError, match="not found"):
        load_trial_format(tmp_path / "missing.toml")
