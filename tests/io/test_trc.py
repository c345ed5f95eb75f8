"""read_trc / write_trc: TRC marker files (real OpenSim excerpt, hand-built quirks, round trips)."""
from __future__ import annotations

import string
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from reachlab.errors import InputShapeError, ParameterError
from reachlab.io import FileFormatWarning, TRCFile, markers_to_frame, read_trc, write_trc
from tests.io.helpers import raises_at

DATA = Path(__file__).resolve().parents[1] / "data"
EXCERPT = DATA / "subject01_synthetic_marker_data_excerpt.trc"
SHARED = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "opensim-core"


def plain_rows(path):
    """The excerpt's numeric rows parsed with plain Python (independent of the reader)."""
    lines = path.read_text(encoding="utf-8").split("\n")[6:]
    return [[float(c) for c in ln.split("\t")] for ln in lines if ln.strip()]


def test_real_excerpt_labels_rate_and_values():
    with pytest.warns(FileFormatWarning, match="NumFrames=73 but the table has 10 frames"):
        trc = read_trc(EXCERPT)
    assert len(trc.marker_labels) == 31 and trc.marker_labels[:3] == ("Sternum", "R.Acromium", "L.Acromium")
    assert trc.marker_labels[-1] == "L.Toe.Tip" and trc.rate_hz == 60.0 and trc.header["Units"] == "m"
    rows = plain_rows(EXCERPT)
    assert trc.frame.tolist() == [int(r[0]) for r in rows] == list(range(1, 11))
    assert trc.time_s.tolist() == [r[1] for r in rows]
    np.testing.assert_array_equal(trc.markers.reshape(10, -1), [r[2:] for r in rows])
    np.testing.assert_array_equal(trc.marker("Top.Head")[0], [0.72424, 1.7815, -0.033277])


def test_opensim_frame_puts_the_head_on_top_and_the_right_side_at_negative_y():
    with pytest.warns(FileFormatWarning):
        trc = read_trc(EXCERPT, frame="opensim")
    head, heel = trc.marker("Top.Head")[0], trc.marker("R.Heel")[0]
    assert head[2] == 1.7815 and heel[2] < 0.3 and head[2] == np.nanmax(trc.markers[0, :, 2])
    assert trc.marker("R.Acromium")[0, 1] < 0 < trc.marker("L.Acromium")[0, 1]  # y is left
    with pytest.raises(ParameterError, match="marker: expected one of"):
        trc.marker("nope")


def test_whole_shared_file_reads_without_warnings():
    path = SHARED / "subject01_synthetic_marker_data.trc"
    if not path.is_file():
        pytest.skip(f"real sample file {path} not present")
    trc = read_trc(path)
    assert trc.warnings == () and trc.markers.shape == (73, 31, 3) and not np.isnan(trc.markers).any()


HEAD = ("PathFileType\t4\t(X/Y/Z)\tx.trc\n"
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
        "100\t100\t{n}\t2\tmm\n"
        "Frame#\tTime\tA\t\t\tB\t\t\n"
        "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n")


def trc_text(rows, n=None):
    return HEAD.format(n=len(rows) if n is None else n) + "".join(r + "\n" for r in rows)


def write(tmp_path, rows, n=None, name="x.trc"):
    p = tmp_path / name
    p.write_text(trc_text(rows, n), encoding="utf-8")
    return p


def test_blank_coordinates_are_nan_trailing_tabs_are_ignored_and_mm_become_m(tmp_path):
    p = write(tmp_path, ["1\t0.00\t1\t2\t3\t4\t5\t6\t\t", "2\t0.01\t\t\t\t4\t\t6", "3\t0.02\t7\t8\t9\t10\t11\t12"])
    trc = read_trc(p)
    assert trc.warnings == ()
    np.testing.assert_allclose(trc.markers[0], [[0.001, 0.002, 0.003], [0.004, 0.005, 0.006]], rtol=1e-15)
    assert np.isnan(trc.markers[1, 0]).all() and trc.markers[1, 1, 0] == 0.004 and np.isnan(trc.markers[1, 1, 1])
    table = trc.to_frame()
    assert list(table.columns) == ["frame", "time_s", "marker", "x_m", "y_m", "z_m"] and len(table) == 6
    assert table.iloc[3].to_dict() | {"y_m": 0} == {"frame": 2, "time_s": 0.01, "marker": "B", "x_m": 0.004,
                                                     "y_m": 0, "z_m": 0.006}


@pytest.mark.parametrize("rows, row, column, match", [
    (["1\t0.00\t1\t2\t3\t4\t5\t6", "2\t0.01\t1\t2\t3\t4\t5"], 8, None, "truncated last line: expected 8 fields"),
    (["1\t0.00\t1\t2\t3\t4\t5\t6\t7"], 7, None, "too many fields"),
    (["1\t0.00\t1\tabc\t3\t4\t5\t6"], 7, "A.Y", "non-numeric cell"),
    (["1\t0.00\t1\t2\t3\t4\t5\t6", "2\t0.00\t1\t2\t3\t4\t5\t6"], 8, "Time", "non-increasing time"),
    (["1\t\t1\t2\t3\t4\t5\t6"], 7, "Time", "expected a time in s"),
    (["1.5\t0.0\t1\t2\t3\t4\t5\t6"], 7, "Frame#", "expected an integer frame number"),
])
def test_bad_rows_name_the_row_and_column(tmp_path, rows, row, column, match):
    p = write(tmp_path, rows)
    with raises_at(p, row=row, column=column, match=match):
        read_trc(p)


@pytest.mark.parametrize("old, new, row, match", [
    ("PathFileType\t4", "Path\t4", 1, "first line: expected 'PathFileType"),
    ("\tmm\n", "\tinch\n", 3, "Units: expected mm, cm or m, got 'inch'"),
    ("100\t100\t", "fast\t100\t", 3, "DataRate: expected a rate > 0 Hz, got 'fast'"),
    ("\t2\tmm", "\t2\tmm\t7", 3, "header values: expected 5"),
    ("Frame#\tTime", "Frame#\tSeconds", 4, "marker row: expected 'Frame#', 'Time'"),
    ("\tB\t\t\n", "\tA\t\t\n", 4, "expected unique marker names, got 'A' twice"),
])
def test_bad_headers_are_refused(tmp_path, old, new, row, match):
    text = trc_text(["1\t0.00\t1\t2\t3\t4\t5\t6"])
    assert old in text
    p = tmp_path / "h.trc"
    p.write_text(text.replace(old, new, 1), encoding="utf-8")
    with raises_at(p, row=row, match=match):
        read_trc(p)


def test_header_counts_and_rate_that_disagree_only_warn(tmp_path):
    rows = [f"{k + 1}\t{k * 0.02!r}\t1\t2\t3\t4\t5\t6" for k in range(4)]  # 50 Hz, header says 100
    with pytest.warns(FileFormatWarning) as rec:
        trc = read_trc(write(tmp_path, rows, n=9))
    msgs = [str(w.message) for w in rec]
    assert any("NumFrames=9 but the table has 4" in m for m in msgs)
    assert any("DataRate=100 Hz but the Time column's mean rate is 50 Hz" in m for m in msgs)
    assert trc.rate_hz == 100.0 and len(trc.warnings) == 2


def test_no_data_and_binary_files(tmp_path):
    with raises_at(write(tmp_path, []), row=5, match="no data rows"):
        read_trc(tmp_path / "x.trc")
    b = tmp_path / "b.trc"
    b.write_bytes(b"\xff\xfe\x00garbage")
    with raises_at(b, match="expected UTF-8 text"):
        read_trc(b)


labels_st = st.lists(st.text(string.ascii_letters + "._", min_size=1, max_size=8), min_size=1, max_size=5,
                     unique=True).filter(lambda ls: all(lab.lower() not in ("frame#", "time") for lab in ls))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(labels=labels_st, n=st.integers(1, 12), rate=st.floats(1.0, 2000.0), data=st.data(),
       units=st.sampled_from(["m", "mm", "cm"]))
def test_write_then_read_round_trips(tmp_path, labels, n, rate, data, units):
    markers = data.draw(arrays(float, (n, len(labels), 3),
                               elements=st.floats(-5.0, 5.0, allow_nan=False) | st.just(np.nan)))
    time = np.arange(n) / rate + data.draw(st.floats(0.0, 10.0))
    trc = TRCFile(None, tuple(labels), rate, np.arange(1, n + 1), time, markers)
    path = write_trc(trc, tmp_path / "rt.trc", units=units)
    back = read_trc(path)
    assert back.marker_labels == tuple(labels) and back.rate_hz == rate and back.header["Units"] == units
    assert back.frame.tolist() == list(range(1, n + 1)) and back.time_s.tolist() == time.tolist()
    np.testing.assert_array_equal(np.isnan(back.markers), np.isnan(markers))
    if units == "m":
        np.testing.assert_array_equal(back.markers, markers)  # repr precision: exact
    else:
        np.testing.assert_allclose(back.markers, markers, rtol=1e-14, atol=1e-15)
    assert back.warnings == ()


def test_markers_to_frame_checks_shapes():
    with pytest.raises(InputShapeError, match=r"expected shape \(2, 1, 3\)"):
        markers_to_frame([0.0, 1.0], ["a"], np.zeros((2, 2, 3)))
