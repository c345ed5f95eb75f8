"""sniff_format / read_any: every kind reachlab reads is recognised; anything else is refused in one line."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from reachlab.errors import FileFormatError
from reachlab.io import (
    FORMATS,
    C3DFile,
    ForcePlate,
    MotionFile,
    OrientationFile,
    SensorTrial,
    TRCFile,
    read_any,
    sniff_format,
    write_subjects,
    write_trc,
)
from reachlab.io.formats import SNIFF_BYTES
from tests.io.helpers import raises_at
from tests.io.test_c3d import write_c3d
from tests.io.test_sensor_trial import write_valid

REFUSAL = ("not a file reachlab can read: expected a C3D, TRC, OpenSense quaternion .sto, OpenSim "
           "ground-reaction .mot, OpenSim .mot/.sto, reachlab sensor-trial or subjects table file; got ")


def mot_text(names, rows, header="walk\nversion=1\ninDegrees=yes\nendheader\n"):
    return header + "\t".join(names) + "\n" + "".join("\t".join(map(str, r)) + "\n" for r in rows)


def make(tmp_path, kind):
    """A small valid file of ``kind`` → (path, type read_any returns)."""
    if kind == "c3d":
        return write_c3d(tmp_path / "take.c3d"), C3DFile
    if kind == "trc":
        trc = TRCFile(None, ("a", "b"), 100.0, np.arange(1, 4), np.arange(3) / 100.0, np.ones((3, 2, 3)))
        return write_trc(trc, tmp_path / "m.trc"), TRCFile
    if kind == "orientations-sto":
        p = tmp_path / "q.sto"
        p.write_text("DataRate=100\nendheader\ntime\tpelvis_imu\n0\t1,0,0,0\n0.01\t1,0,0,0\n", encoding="utf-8")
        return p, OrientationFile
    if kind == "grf-mot":
        names = ["time"] + [f"ground_{k}_{a}" for k in ("force_v", "force_p", "torque") for a in "xyz"]
        names = [n.replace("force_v_", "force_v").replace("force_p_", "force_p") for n in names]
        p = tmp_path / "grf.mot"
        p.write_text(mot_text(names, [[0.0] + [1.0] * 9, [0.01] + [1.0] * 9]), encoding="utf-8")
        return p, tuple
    if kind == "mot":
        p = tmp_path / "ik.mot"
        p.write_text(mot_text(["time", "knee_angle_r"], [[0.0, 10.0], [0.01, 11.0]]), encoding="utf-8")
        return p, MotionFile
    if kind == "sensor-trial":
        return write_valid(tmp_path, "S01_middle_2.txt")[0], SensorTrial
    assert kind == "subjects"
    df = pd.DataFrame({"subject": ["01"], "sex": ["male"], "age_yr": [30.0], "mass_kg": [70.0], "height_m": [1.75]})
    return write_subjects(df, tmp_path / "subjects.csv"), pd.DataFrame


@pytest.mark.parametrize("kind", list(FORMATS))
def test_every_kind_is_recognised_and_read(tmp_path, kind):
    path, cls = make(tmp_path, kind)
    assert sniff_format(path) == kind
    result = read_any(path)
    assert isinstance(result, cls)
    if kind == "grf-mot":
        assert all(isinstance(p, ForcePlate) for p in result) and result[0].name == "ground"


def test_content_decides_not_the_extension(tmp_path):
    c3d, _ = make(tmp_path, "c3d")
    renamed = tmp_path / "take.dat"
    renamed.write_bytes(c3d.read_bytes())
    assert sniff_format(renamed) == "c3d"
    trc, _ = make(tmp_path, "trc")
    as_txt = tmp_path / "markers.txt"
    as_txt.write_text(trc.read_text(encoding="utf-8"), encoding="utf-8")
    assert sniff_format(as_txt) == "trc" and isinstance(read_any(as_txt), TRCFile)
    quats = tmp_path / "noheader.sto"  # no DataType: the w,x,y,z cells tell
    quats.write_text("endheader\ntime\ta\n0\t1,0,0,0\n0.1\t1,0,0,0\n", encoding="utf-8")
    assert sniff_format(quats) == "orientations-sto"


@pytest.mark.parametrize("content, got", [
    (b"# Notes\nnothing to see\n", "text starting '# Notes'"),
    (b"", "an empty file"),
    (b"  \n\t\n", "only whitespace"),
    (b"\x00\x01\x02binary", "binary data"),
    ("caf\xe9 ol\xe9".encode("latin-1"), "binary data (not UTF-8 text)"),
    (b"time\tknee\n0\t1\n", "text starting 'time\\tknee'"),  # a .mot without its header
])
def test_anything_else_is_refused_in_one_line(tmp_path, content, got):
    p = tmp_path / "x.mot"
    p.write_bytes(content)
    for fn in (sniff_format, read_any):
        with pytest.raises(FileFormatError) as info:
            fn(p)
        msg = str(info.value)
        assert "\n" not in msg and msg == f"{p}: {REFUSAL}{got}"


def test_missing_file_and_directory_are_refused(tmp_path):
    with raises_at(tmp_path / "gone.trc", match="got no such file"):
        sniff_format(tmp_path / "gone.trc")
    with raises_at(tmp_path, match="got a directory"):
        read_any(tmp_path)


def test_a_c3d_named_file_that_is_not_one_gets_the_c3d_readers_error(tmp_path):
    p = tmp_path / "fake.c3d"
    p.write_text("hello", encoding="utf-8")
    assert sniff_format(p) == "c3d"
    with raises_at(p, match="not readable as C3D"):
        read_any(p)


def test_a_multibyte_character_cut_by_the_sniff_window_is_still_text(tmp_path):
    p = tmp_path / "long.md"
    p.write_bytes(b"# t\n" + "é".encode() * SNIFF_BYTES)
    with raises_at(p, match="got text starting '# t'"):
        sniff_format(p)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.binary(max_size=2048) | st.text(max_size=400).map(lambda s: s.encode("utf-8")))
def test_arbitrary_bytes_give_a_result_or_a_file_format_error_never_another_exception(tmp_path, content):
    p = tmp_path / "any.bin"
    p.write_bytes(content)
    try:
        read_any(p)
    except FileFormatError as exc:
        assert str(exc).startswith(f"{p}: ")
