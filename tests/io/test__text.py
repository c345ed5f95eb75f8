"""The bulk sample parser (reachlab.io._text.parse_table_bulk) must agree exactly with the
row-by-row reference parser: same accepted input, bit-identical floats, identical errors."""
from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachlab.errors import FileFormatError
from reachlab.io import REQUIRED_SENSORS, _text, read_sensor_trial
from reachlab.io._text import parse_table, parse_table_bulk, parse_table_rowwise

from .test_sensor_trial import header_index, lines_of, save, set_cell, write_valid

PATH = Path("table.txt")
ALPHABET = "0123456789+-.eE"


# ----------------------------------------------------------------------------- helpers


def outcome(fn, *args, **kw):
    """``("ok", result)`` or ``("error", type, message, row, column)`` of ``fn(*args, **kw)``."""
    try:
        return ("ok", fn(*args, **kw))
    except FileFormatError as exc:
        return ("error", type(exc), str(exc), exc.row, exc.column)


def assert_same_table(a, b):
    """Both ``(rows, data)`` tables equal: same rows, same shape, bit-identical floats."""
    assert a[0] == b[0]
    assert a[1].shape == b[1].shape and a[1].dtype == b[1].dtype == np.float64
    np.testing.assert_array_equal(a[1].view(np.uint64), b[1].view(np.uint64))


def assert_same_outcome(a, b):
    assert a[0] == b[0], (a, b)
    if a[0] == "ok":
        assert_same_table(a[1], b[1])
    else:
        assert a == b


def table_lines(cells, delim, *, blanks=()):
    """A header line and one line per row of ``cells``; blank lines inserted before rows in ``blanks``."""
    n = max((len(r) for r in cells), default=1)
    lines = [delim.join(f"c{j}" for j in range(n))]
    for i, row in enumerate(cells):
        if i in blanks:
            lines.append(" " if i % 2 else "")
        lines.append(delim.join(row))
    return lines, [f"c{j}" for j in range(n)]


def both(lines, delim, columns):
    """Outcomes of the dispatching parser and of the row-by-row reference parser."""
    kw = dict(header="header row")
    return (outcome(parse_table, PATH, lines, 0, delim, columns, **kw),
            outcome(parse_table_rowwise, PATH, lines, 0, delim, columns, **kw))


# ----------------------------------------------------------------------------- strategies


def _short_forms(v: float) -> list[str]:
    s = repr(v)
    forms = [s, f"{v:.17g}", f"{v:e}", f"{v:.3E}", f"{v:+.6g}", f"{v:.12f}"]
    if s.startswith(("0.", "-0.")):
        forms.append(s.replace("0.", ".", 1))  # ".5", "-.5"
    if s.endswith(".0"):
        forms.append(s[:-1])  # "3."
    return forms


finite = st.floats(allow_nan=False, allow_infinity=False)
number_text = st.one_of(
    st.builds(lambda v, k: _short_forms(v)[k % len(_short_forms(v))], finite, st.integers(0, 7)),
    st.integers(-(10**20), 10**20).map(str),
    st.integers(-(10**6), 10**6).map(lambda i: f"{i:+d}"),
    st.floats(-1e3, 1e3).map(repr),
    st.sampled_from(["0", "-0", "+0", "-0.0", "007", "1e0", "1E+05", "5e-324", "1e-400", "2.5e-308",
                     "1.7976931348623157e308", "9007199254740993", "0.1000000000000000055511151231257827"]),
).filter(lambda s: math.isfinite(float(s)))  # e.g. f"{1.797e308:.3E}" rounds up to an overflow
junk_text = st.one_of(
    st.text(alphabet=ALPHABET, max_size=8),
    st.sampled_from(["", "nan", "NaN", "-nan", "+nan", "na", "N/A", "inf", "-Infinity", "1e400", "-1e999",
                     " 1.5", "1.5 ", "\t2", "1_000", "\u0661\u0662", "\u00a03", "1\r2", '"1"', "'1'",
                     "0x10", "1,5", "abc", "1.2.3", "--1", "1e", "e5", ".", "+", "\ufeff1"]),
)


@st.composite
def valid_tables(draw):
    delim = draw(st.sampled_from(["\t", ","]))
    n = draw(st.integers(1, 8))
    cells = draw(st.lists(st.lists(number_text, min_size=n, max_size=n), min_size=1, max_size=25))
    blanks = draw(st.sets(st.integers(1, 25), max_size=3))
    lines, columns = table_lines(cells, delim, blanks=blanks)
    return lines, delim, columns


@st.composite
def messy_tables(draw):
    delim = draw(st.sampled_from(["\t", ","]))
    n = draw(st.integers(1, 6))
    cell = st.one_of(number_text, number_text, number_text, junk_text)
    cells = draw(st.lists(st.lists(cell, min_size=n, max_size=n), min_size=0, max_size=12))
    for row in cells:  # occasionally a short/long row or trailing delimiter(s)
        change = draw(st.sampled_from(["keep"] * 8 + ["drop", "extra", "trail", "trail2"]))
        if change == "drop" and row:
            row.pop()
        elif change == "extra":
            row.append(draw(cell))
        elif change.startswith("trail"):
            row.extend([""] * (1 if change == "trail" else 2))
    lines = [delim.join(f"c{j}" for j in range(n))] + [delim.join(row) for row in cells]
    return lines, delim, [f"c{j}" for j in range(n)]


# ----------------------------------------------------------------------------- properties


@settings(max_examples=300, deadline=None)
@given(valid_tables())
def test_bulk_equals_rowwise_on_valid_tables(table):
    lines, delim, columns = table
    bulk = parse_table_bulk(lines, 0, delim, len(columns))
    assert bulk is not None, "a plain numeric table must take the bulk path"
    assert_same_table(bulk, parse_table_rowwise(PATH, lines, 0, delim, columns, header="header row"))


@settings(max_examples=400, deadline=None)
@given(messy_tables())
def test_dispatch_equals_rowwise_on_messy_tables(table):
    lines, delim, columns = table
    got, ref = both(lines, delim, columns)
    assert_same_outcome(got, ref)
    bulk = parse_table_bulk(lines, 0, delim, len(columns))
    if bulk is not None:  # bulk only ever accepts complete, finite tables
        assert ref[0] == "ok" and not np.isnan(ref[1][1]).any()


@settings(max_examples=500, deadline=None)
@given(st.one_of(st.text(alphabet=ALPHABET, max_size=10), number_text), st.sampled_from(["\t", ","]))
def test_bulk_accepts_a_plain_cell_exactly_when_python_float_does(token, delim):
    """Over the bulk alphabet the Arrow/fast_float grammar and values match ``float()``."""
    lines = [delim.join(["a", "b"]), delim.join(["0", token])]
    try:
        expected = float(token)
    except ValueError:
        expected = None
    if expected is not None and not np.isfinite(expected):
        expected = None
    bulk = parse_table_bulk(lines, 0, delim, 2)
    assert (bulk is None) == (expected is None), (token, expected)
    if bulk is not None:
        assert np.float64(expected).view(np.uint64) == bulk[1][0, 1].view(np.uint64)


# ----------------------------------------------------------------------------- examples


@pytest.mark.parametrize("text", [
    "1\t2\n3\t4", "1\t2\n\n  \n3\t4",   # blank lines are skipped by both
])
def test_bulk_rows_are_file_rows(text):
    lines = ["a\tb"] + text.split("\n")
    rows, data = parse_table_bulk(lines, 0, "\t", 2)
    assert rows == [i + 1 for i, ln in enumerate(lines) if i and ln.strip()]
    np.testing.assert_array_equal(data, [[1, 2], [3, 4]])


@pytest.mark.parametrize("row", [
    "1\t", "1\t2\t", "1\t2\t3", "1", "\t2", "1\tnan", "1\tNaN", "1\t-inf", "1\t1e400", "1\t 2", "1\t2 ",
    "1\t1_0", "1\t\u0662", '1\t"2"', "1\t2\r", "1\tabc", "1\t1.2.3", "1\t--1", "1\t1e", "1,2",
])
def test_bulk_declines_anything_unusual(row):
    assert parse_table_bulk(["a\tb", "0\t0", row], 0, "\t", 2) is None
    got, ref = both(["a\tb", "0\t0", row], "\t", ["a", "b"])
    assert_same_outcome(got, ref)


def test_bulk_declines_other_delimiters_and_empty_tables():
    assert parse_table_bulk(["a;b", "1;2"], 0, ";", 2) is None
    assert parse_table_bulk(["a b", "1 2"], 0, None, 2) is None
    assert parse_table_bulk(["a\tb", "", "  "], 0, "\t", 2) is None


# ----------------------------------------------------------------------------- whole files


def _modify(path, kind):
    """Apply one modification (valid or malformed) to a written trial file."""
    if kind.startswith("cell:"):
        _, column, value = kind.split(":", 2)
        for k in (7, 8) if value in ("", "nan") else (7,):
            set_cell(path, k, column, value)
    elif kind == "blank_lines":
        lines = lines_of(path)
        h = header_index(lines)
        save(path, lines[: h + 5] + ["", "   "] + lines[h + 5:] + [""])
    elif kind == "trailing_delimiter":
        save(path, [ln if ln.startswith("#") else ln + "\t" for ln in lines_of(path)])
    elif kind == "extra_column":
        save(path, [ln + ("\tbattery" if ln.startswith("Sample #") else "\t1" if not ln.startswith("#") else "")
                    for ln in lines_of(path)])
    elif kind == "truncated_row":
        lines = lines_of(path)
        k = header_index(lines) + 10
        lines[k] = "\t".join(lines[k].split("\t")[:30])
        save(path, lines)
    elif kind == "truncated_last_line":
        text = path.read_text(encoding="utf-8")
        path.write_text(text[: len(text) - 200], encoding="utf-8")


VALID = ["none", "blank_lines", "extra_column"]
FALLBACK = ["trailing_delimiter", "truncated_row", "truncated_last_line", "cell:l_forearm_azimuth:abc",
            "cell:l_forearm_azimuth:1.2.3", "cell:l_forearm_azimuth:inf", "cell:l_forearm_azimuth:--1",
            "cell:l_forearm_azimuth:1e400", "cell:r_forearm_x:", "cell:r_forearm_x:nan", "cell:r_forearm_x:NaN",
            "cell:time:", "cell:t1_roll: 12.5", "cell:t1_roll:1_2", "cell:t1_roll:\u0661\u0662"]


def _read(path, monkeypatch, *, bulk: bool):
    """Outcome of read_sensor_trial, with the bulk path enabled or disabled; and whether it ran."""
    calls = []
    original = _text.parse_table_rowwise

    def spy(*args, **kw):
        calls.append(1)
        return original(*args, **kw)

    with monkeypatch.context() as m:
        m.setattr(_text, "parse_table_rowwise", spy)
        if not bulk:
            m.setattr(_text, "parse_table_bulk", lambda *a, **k: None)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return outcome(read_sensor_trial, path), bool(calls)


CASES = ([(kind, "\t") for kind in VALID + FALLBACK]
         + [(kind, ",") for kind in VALID + FALLBACK if kind == "none" or kind.startswith("cell:")])


@pytest.mark.parametrize("kind, delimiter", CASES)
def test_read_sensor_trial_is_unchanged_by_the_bulk_path(tmp_path, monkeypatch, kind, delimiter):
    path, _ = write_valid(tmp_path, delimiter=delimiter, sensors=REQUIRED_SENSORS + ("head",))
    _modify(path, kind)
    (fast, used_rowwise), (slow, _) = _read(path, monkeypatch, bulk=True), _read(path, monkeypatch, bulk=False)
    assert used_rowwise == (kind in FALLBACK)
    assert fast[0] == slow[0], (fast, slow)
    if fast[0] == "error":
        assert fast == slow
        return
    a, b = fast[1], slow[1]
    assert a.warnings == b.warnings and a.sensors == b.sensors
    for name in ("time_s", "orientation_rad", "position_m"):
        x, y = getattr(a, name), getattr(b, name)
        for key in (x if isinstance(x, dict) else [None]):
            u, v = (x, y) if key is None else (x[key], y[key])
            np.testing.assert_array_equal(u.view(np.uint64), v.view(np.uint64))
