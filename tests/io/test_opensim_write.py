"""reachlab.io.opensim_write: OpenSim .mot/.sto writers — OpenSim's own header and number format, round trips
through read_mot, bad input."""
from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachlab.errors import InputShapeError, ParameterError
from reachlab.io import read_mot, write_mot, write_sto
from reachlab.io.opensim_write import DEGREES_LINE, SI_UNITS_LINE, format_number, storage_text

DATA = Path(__file__).resolve().parents[1] / "data"
SHARED = Path(__file__).resolve().parents[2] / ".." / "shared" / "data"
GRF = DATA / "gait10dof18musc_subject01_walk_grf_excerpt.mot"  # tab-separated, OpenSim's own writer
PYOMECA = DATA / "inverse_kin.mot"  # an OpenSim IK result saved comma-separated
HALF_ULP = 0.5e-8  # half the last printed decimal (8 decimals)


def _lines(path: Path, delim: str) -> list[str]:
    """The file's lines without the trailing delimiters of spreadsheet exports."""
    return [ln.rstrip(delim) for ln in path.read_text(encoding="utf-8").split("\n")]


def _ours(text: str, delim: str) -> list[str]:
    """Our text's lines with ``delim`` for the tab (to compare with a file saved comma-separated)."""
    return text.replace("\t", delim).split("\n")


def _header(lines: list[str]) -> list[str]:
    return lines[: next(i for i, ln in enumerate(lines) if ln.strip() == "endheader") + 1]


def _rewrite(path: Path) -> tuple[str, object]:
    """Read an OpenSim file with read_mot and write it again with the writer (same name, description)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = read_mot(path)
    text = storage_text(m.time_s, m.columns, name=m.header["name"], in_degrees=m.header["inDegrees"] == "yes",
                        description=m.header.get("description"))
    return text, m


@pytest.mark.parametrize("path, delim", [(GRF, "\t"), (PYOMECA, ",")], ids=["opensim-grf", "opensim-ik"])
def test_rewriting_opensim_files_reproduces_them_line_for_line(path, delim):
    # OpenSim's header (name, version=1, nRows, nColumns, inDegrees, [blank, text, blank], endheader), its
    # column row and its number format (8 decimals, trailing zeros dropped) — only nRows differs, because these
    # excerpts keep the original header (nRows=1501 / 250) over fewer rows
    text, m = _rewrite(path)
    original, ours = _lines(path, delim), _ours(text, delim)
    assert len(ours) == len(original)
    differ = [(a, b) for a, b in zip(original, ours) if a != b]
    assert differ == [(f"nRows={m.header['nRows']}", f"nRows={m.time_s.size}")]


def test_header_keys_order_and_format_are_opensims():
    text = storage_text([0.0, 0.01], {"knee_flex": [0.0, 0.1]}, name="Coordinates", in_degrees=True,
                        description=f"{SI_UNITS_LINE}\n{DEGREES_LINE}")
    ours = _header(text.split("\n"))
    for path, delim in ((GRF, "\t"), (PYOMECA, ",")):
        theirs = _header(_lines(path, delim))
        keys = [ln.split("=")[0] for ln in theirs if "=" in ln]
        assert keys == ["version", "nRows", "nColumns", "inDegrees"]
        assert [ln.split("=")[0] for ln in ours if "=" in ln] == keys
        assert theirs[1] == ours[1] == "version=1" and theirs[-1] == ours[-1] == "endheader"
    # the IK header's free-text block is OpenSim's, line for line (blank, units, degrees, blank)
    assert ours[5:] == _header(_lines(PYOMECA, ","))[5:]
    assert ours[:5] == ["Coordinates", "version=1", "nRows=2", "nColumns=2", "inDegrees=yes"]
    assert text.split("\n")[len(ours)] == "time\tknee_flex"


@pytest.mark.parametrize("name", ["opensim-core/gait10dof18musc_subject01_walk_grf.mot", "opensim-mot/inverse_kin.mot"])
def test_full_real_files_are_reproduced(name):
    path = SHARED / name
    if not path.is_file():
        pytest.skip(f"{path} not available")
    delim = "," if name.startswith("opensim-mot") else "\t"
    text, m = _rewrite(path)
    differ = [(a, b) for a, b in zip(_lines(path, delim), _ours(text, delim)) if a != b]
    # the full GRF file's header is right (1501 rows): identical; the pyomeca file says 250 rows for 88
    assert differ == ([] if m.time_s.size == int(m.header["nRows"]) else
                      [(f"nRows={m.header['nRows']}", f"nRows={m.time_s.size}")])


@pytest.mark.parametrize("value, text", [(0.0017, "0.0017"), (745.4661142, "745.4661142"), (0.0, "0"), (-0.0, "0"),
                                         (100.0, "100"), (2.5, "2.5"), (-1e-9, "0"), (4e-9, "0"), (6e-9, "0.00000001"),
                                         (-0.00008378, "-0.00008378"), (1 / 3, "0.33333333"), (np.nan, "nan")])
def test_numbers_are_printed_as_opensim_prints_them(value, text):
    assert format_number(value) == text
    assert format_number(1 / 3, decimals=3) == "0.333"


def test_angles_are_written_in_degrees_and_read_back_in_radians(tmp_path):
    t = np.array([0.0, 0.5, 1.0])
    cols = {"knee_flex": [0.0, np.pi / 2, -np.pi], "pelvis_tx": [0.1, 0.2, 0.3], "hip_moment": [10.0, -5.5, 0.25]}
    path = write_mot(tmp_path / "a.mot", t, cols, name="Coordinates")
    rows = path.read_text().split("\n")
    assert rows[4] == "inDegrees=yes" and rows[6] == "time\tknee_flex\tpelvis_tx\thip_moment"
    assert rows[7:10] == ["0\t0\t0.1\t10", "0.5\t90\t0.2\t-5.5", "1\t-180\t0.3\t0.25"]  # m and N·m untouched
    m = read_mot(path)
    assert m.converted_columns == ("knee_flex",) and m.header["name"] == "Coordinates"
    np.testing.assert_allclose(m.columns["knee_flex"], cols["knee_flex"], rtol=0, atol=1e-15)
    for name in ("pelvis_tx", "hip_moment"):
        assert m.columns[name].tolist() == cols[name]
    # the same columns as radians (.sto default): values as given
    sto = write_sto(tmp_path / "a.sto", t, pd.DataFrame(cols), name="Coordinates")
    assert sto.read_text().split("\n")[4] == "inDegrees=no"
    assert read_mot(sto).columns["knee_flex"].tolist() == [0.0, 1.57079633, -3.14159265]


def test_angles_option_chooses_the_columns_converted(tmp_path):
    t, cols = [0.0, 1.0], {"box_force": [0.5, 1.0], "x": [1.0, 2.0]}  # 'box_force' is no angle by its name
    path = write_mot(tmp_path / "b.mot", t, cols, name="n", angles=["box_force"])
    assert path.read_text().split("\n")[-3:-1] == ["0\t28.64788976\t57.29577951", "1\t57.29577951\t114.59155903"]
    m = read_mot(path, angles=["box_force", "x"])
    np.testing.assert_allclose(m.columns.to_numpy(), np.array([[0.5, 1.0], [1.0, 2.0]]), atol=1e-9)


def test_nan_is_written_and_read_back(tmp_path):
    path = write_sto(tmp_path / "n.sto", [0.0, 1.0], {"a_moment": [np.nan, 2.0]}, name="n")
    assert path.read_text().split("\n")[-3:] == ["0\tnan", "1\t2", ""]
    with pytest.warns(UserWarning, match="NaN values"):
        m = read_mot(path)
    assert np.isnan(m.columns["a_moment"].iloc[0]) and m.columns["a_moment"].iloc[1] == 2.0


names = st.lists(st.sampled_from(["knee_flex", "hip_abd", "pelvis_tx", "com_px", "hand_vz", "knee_flex_moment",
                                  "lumbar_rot", "box_transX"]), min_size=1, max_size=6, unique=True)


@settings(max_examples=40, deadline=None)
@given(names=names, n=st.integers(1, 12), seed=st.integers(0, 2**32 - 1), in_degrees=st.booleans(),
       scale=st.sampled_from([1e-6, 1.0, 3.0, 500.0]))
def test_round_trip_through_read_mot_equals_to_the_printed_precision(tmp_path_factory, names, n, seed, in_degrees,
                                                                     scale):
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(1e-3, 0.1, n)) - 0.05
    values = {c: rng.uniform(-scale, scale, n) for c in names}
    path = tmp_path_factory.mktemp("rt") / "x.mot"
    write_mot(path, t, values, name="round trip", in_degrees=in_degrees)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # plausibility warnings for large 'angles'
        m = read_mot(path)
    assert m.header["nRows"] == str(n) and m.header["nColumns"] == str(len(names) + 1)
    assert list(m.columns.columns) == names
    np.testing.assert_allclose(m.time_s, t, rtol=0, atol=HALF_ULP * 1.0001)
    for c in names:
        tol = HALF_ULP * (np.pi / 180 if c in m.converted_columns else 1.0) * 1.0001 + 1e-15 * scale
        np.testing.assert_allclose(m.columns[c], values[c], rtol=0, atol=tol, err_msg=c)
    assert bool(m.converted_columns) == (in_degrees and bool(m.angle_columns))


def test_dict_and_dataframe_give_the_same_file_and_nothing_is_left_behind(tmp_path):
    cols = {"a": [1.0, 2.0], "b_moment": [3.0, 4.0]}
    one = write_sto(tmp_path / "x.sto", [0, 1], cols, name="x").read_bytes()
    two = write_sto(tmp_path / "x.sto", np.array([0, 1]), pd.DataFrame(cols), name="x").read_bytes()
    assert one == two and sorted(p.name for p in tmp_path.iterdir()) == ["x.sto"]


@pytest.mark.parametrize("kwargs, error, match", [
    (dict(columns={"time": [1.0, 2.0]}), ParameterError, "names other than 'time'"),
    (dict(columns={"a b\t": [1.0, 2.0]}), ParameterError, "without tabs"),
    (dict(columns={"": [1.0, 2.0]}), ParameterError, "non-empty"),
    (dict(columns=[1.0, 2.0]), ParameterError, "expected a dict"),
    (dict(columns={"a": [1.0]}), InputShapeError, r"columns\['a'\]: expected shape \(2,\) like time_s, got \(1,\)"),
    (dict(columns={"a": [1.0, np.inf]}), ParameterError, r"columns\['a'\]: expected finite values or NaN, got inf at "
                                                         "sample 1"),
    (dict(columns={"a": ["x", "y"]}), ParameterError, r"columns\['a'\]: expected numbers"),
    (dict(time_s=[0.0, 0.0]), ParameterError, "strictly increasing"),
    (dict(time_s=[0.0, 1e-10]), ParameterError, r"strictly increasing times \(at 8 decimals\)"),
    (dict(time_s=[[0.0, 1.0]]), InputShapeError, "1-D"),
    (dict(time_s=[0.0, np.nan]), ParameterError, "finite times, got nan at sample 1"),
    (dict(name="a=b"), ParameterError, "name: expected one line of free text without '='"),
    (dict(name="endheader"), ParameterError, "not 'endheader'"),
    (dict(name=""), ParameterError, "non-empty first header line"),
    (dict(description="one\nk=v"), ParameterError, "description"),
    (dict(angles=["nope"]), ParameterError, r"angles: expected names of the given columns, got unknown \['nope'\]"),
    (dict(decimals=0), ParameterError, "decimals"),
])
def test_bad_input_names_what_is_wrong(tmp_path, kwargs, error, match):
    args = {"time_s": [0.0, 1.0], "columns": {"a": [1.0, 2.0]}, "name": "x", **kwargs}
    with pytest.raises(error, match=match):
        write_mot(tmp_path / "bad.mot", args.pop("time_s"), args.pop("columns"), **args)
    assert not list(tmp_path.iterdir())  # nothing written


@given(st.lists(st.floats(allow_infinity=False, width=64), min_size=1, max_size=40), st.integers(0, 12))
def test_row_formatting_equals_format_number(values, decimals):
    """The fast row formatter writes every cell exactly as format_number does."""
    from reachlab.io.opensim_write import _format_rows, format_number
    data = np.array(values, dtype=float).reshape(1, -1)
    assert _format_rows(data, decimals) == ["\t".join(format_number(v, decimals=decimals) for v in values)]
