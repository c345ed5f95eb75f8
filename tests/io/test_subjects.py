"""Tests for reachlab.io.subjects."""
from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from reachlab.errors import FileFormatError, ParameterError
from reachlab.io import SUBJECT_COLUMNS, FileFormatWarning, lookup_subject, read_subjects, write_subjects
from tests.io.helpers import raises_at

GOOD = """subject,sex,age_yr,mass_kg,height_m
01,male,24,72.5,1.78
02,F,31,58.0,1.62
S3,Female,,64.2,1.70
"""


def write(tmp_path, text, name="subjects.csv"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def replace_cell(text, row, column, value):
    """Replace one cell (row = 1-based file line) of a comma-separated text."""
    lines = text.splitlines()
    names = lines[0].split(",")
    fields = lines[row - 1].split(",")
    fields[names.index(column)] = value
    lines[row - 1] = ",".join(fields)
    return "\n".join(lines) + "\n"




def test_read_good_file(tmp_path):
    df = read_subjects(write(tmp_path, GOOD))
    assert list(df.columns) == list(SUBJECT_COLUMNS)
    assert df["subject"].tolist() == ["01", "02", "S3"]
    assert df["sex"].tolist() == ["male", "female", "female"]
    np.testing.assert_allclose(df["mass_kg"], [72.5, 58.0, 64.2])
    assert np.isnan(df["age_yr"].iloc[2]) and df["height_m"].dtype == float
    assert isinstance(df.index, pd.RangeIndex)


def test_tab_separated_and_extra_columns(tmp_path):
    text = GOOD.replace(",", "\t").replace("height_m\n", "height_m\tgroup\n")
    text = "\n".join(ln + "\tA" if i else ln for i, ln in enumerate(text.splitlines())) + "\n"
    df = read_subjects(write(tmp_path, text, "subjects.tsv"))
    assert df["group"].tolist() == ["A", "A", "A"]


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.tuples(
    st.text(alphabet="ABCS0123456789_-", min_size=1, max_size=8),
    st.sampled_from(["male", "female"]),
    st.one_of(st.none(), st.floats(0, 110)),
    st.floats(1.0, 250.0),
    st.floats(0.5, 2.5),
), min_size=1, max_size=12, unique_by=lambda r: r[0]))
def test_round_trip(tmp_path, rows):
    df = pd.DataFrame(rows, columns=list(SUBJECT_COLUMNS)).astype({"age_yr": float})
    with warnings.catch_warnings():  # masses/heights outside the plausible ranges warn (tested elsewhere)
        warnings.simplefilter("ignore", FileFormatWarning)
        got = read_subjects(write_subjects(df, tmp_path / "rt.csv"))
    assert got["subject"].tolist() == df["subject"].tolist()
    assert got["sex"].tolist() == df["sex"].tolist()
    for c in ("age_yr", "mass_kg", "height_m"):
        np.testing.assert_array_equal(got[c].to_numpy(), df[c].to_numpy())


def test_missing_column(tmp_path):
    path = write(tmp_path, GOOD.replace(",mass_kg", ",weight"))
    with raises_at(path, row=1, column="mass_kg", match="missing required column"):
        read_subjects(path)


def test_non_numeric(tmp_path):
    path = write(tmp_path, replace_cell(GOOD, 3, "mass_kg", "sixty"))
    with raises_at(path, row=3, column="mass_kg", match="expected a finite number, got 'sixty'"):
        read_subjects(path)


@pytest.mark.parametrize("column, value, match", [
    ("mass_kg", "0", "mass > 0"),
    ("mass_kg", "-70", "mass > 0"),
    ("mass_kg", "", "finite number"),
    ("height_m", "178", "looks like centimetres"),
    ("height_m", "1780", "looks like millimetres"),
    ("height_m", "0", r"> 0 and <= 3"),
    ("height_m", "-1.7", r"> 0 and <= 3"),
    ("age_yr", "-3", "age >= 0"),
    ("sex", "x", "male or female"),
    ("subject", "", "non-empty subject id"),
])
def test_bad_values(tmp_path, column, value, match):
    path = write(tmp_path, replace_cell(GOOD, 2, column, value))
    with raises_at(path, row=2, column=column, match=match):
        read_subjects(path)


def test_duplicate_subject(tmp_path):
    path = write(tmp_path, GOOD + "01,male,40,80,1.8\n")
    with raises_at(path, row=5, column="subject", match="duplicate subject id '01'.*row 2"):
        read_subjects(path)


def test_wrong_field_count(tmp_path):
    path = write(tmp_path, GOOD + "S4,male,40\n")
    with raises_at(path, row=5, match="expected 5 fields"):
        read_subjects(path)


def test_empty_and_header_only(tmp_path):
    path = write(tmp_path, "")
    with raises_at(path, match="empty file"):
        read_subjects(path)
    path = write(tmp_path, "subject,sex,age_yr,mass_kg,height_m\n", "header.csv")
    with raises_at(path, row=1, match="no subjects"):
        read_subjects(path)


def test_lookup(tmp_path):
    df = read_subjects(write(tmp_path, GOOD))
    rec = lookup_subject(df, "01")
    assert rec == {"subject": "01", "sex": "male", "age_yr": 24.0, "mass_kg": 72.5, "height_m": 1.78}
    assert type(rec["mass_kg"]) is float
    assert lookup_subject(df, " S3 ")["sex"] == "female"


def test_lookup_unknown_names_both_files(tmp_path):
    path = write(tmp_path, GOOD)
    df = read_subjects(path)
    trial = tmp_path / "S09_high_1.txt"
    with pytest.raises(FileFormatError, match=r"S09_high_1\.txt.*unknown subject 'S09'.*subjects\.csv") as exc:
        lookup_subject(df, "S09", source=trial)
    assert exc.value.path == trial
    with pytest.raises(ParameterError):
        lookup_subject(pd.DataFrame({"x": [1]}), "S09")


def test_write_rejects_bad_table_and_leaves_file_untouched(tmp_path):
    path = tmp_path / "out.csv"
    path.write_text("previous", encoding="utf-8")
    df = pd.DataFrame({"subject": ["a", "b"], "sex": ["m", "f"], "age_yr": [20, 30],
                       "mass_kg": [70, 60], "height_m": [175, 1.6]})
    with raises_at(path, row=2, column="height_m", match="centimetres"):
        write_subjects(df, path)
    with raises_at(path, row=3, column="subject", match="duplicate"):
        write_subjects(df.assign(subject=["a", "a"], height_m=[1.75, 1.6]), path)
    with pytest.raises(ParameterError):
        write_subjects(df.drop(columns="sex"), path)
    assert path.read_text(encoding="utf-8") == "previous"
    write_subjects(df.assign(height_m=[1.75, 1.6]), path)
    assert read_subjects(path)["sex"].tolist() == ["male", "female"]


# ----------------------------------------------------------------------------- issue 11: reliability


@pytest.mark.parametrize("text", [",,,\n,,,\n", ",,,,\n", " , , \n\n,,\n", ' , ,"" ,\n,,,\n'])
def test_delimiters_only_file_is_a_file_format_error(tmp_path, text):
    path = write(tmp_path, text)
    with raises_at(path, row=1, match="no header row: expected a header row subject, sex.*only delimiters"):
        read_subjects(path)


@pytest.mark.parametrize("column, value, match", [
    ("mass_kg", "500.5", r"mass > 0 kg and <= 500 kg"),
    ("mass_kg", "7250", r"mass > 0 kg and <= 500 kg"),
    ("mass_kg", "-0.1", r"mass > 0 kg and <= 500 kg"),
    ("height_m", "3.01", r"height in metres > 0 and <= 3"),
    ("height_m", "-0.1", r"height in metres > 0 and <= 3"),
    ("height_m", "290", "looks like centimetres"),
    ("height_m", "2900", "looks like millimetres"),
    ("height_m", "12", r"<= 3, got '12'$"),
])
def test_physically_impossible_mass_and_height(tmp_path, column, value, match):
    path = write(tmp_path, replace_cell(GOOD, 3, column, value))
    with raises_at(path, row=3, column=column, match=match):
        read_subjects(path)


@pytest.mark.parametrize("column, value", [
    ("mass_kg", "19.9"), ("mass_kg", "250.1"), ("mass_kg", "500"),
    ("height_m", "0.99"), ("height_m", "2.31"), ("height_m", "3"), ("height_m", "0.4"),
])
def test_implausible_mass_and_height_warn(tmp_path, column, value):
    path = write(tmp_path, replace_cell(GOOD, 4, column, value))
    pattern = rf"subjects\.csv: row 4, column '{column}': implausible value {value}"
    with pytest.warns(FileFormatWarning, match=pattern) as rec:
        df = read_subjects(path)
    assert len(rec) == 1 and df.attrs["warnings"] == (str(rec[0].message),)
    assert df.loc[2, column] == float(value)


@pytest.mark.parametrize("column, value", [
    ("mass_kg", "20"), ("mass_kg", "250"), ("height_m", "1.0"), ("height_m", "2.3"),
])
def test_plausible_range_edges_are_quiet(tmp_path, column, value):
    path = write(tmp_path, replace_cell(GOOD, 2, column, value))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert read_subjects(path).attrs["warnings"] == ()


def test_writer_warns_on_implausible_values_like_the_reader(tmp_path):
    df = pd.DataFrame({"subject": ["a", "b"], "sex": ["m", "f"], "age_yr": [20, 30],
                       "mass_kg": [70.0, 260.0], "height_m": [1.75, 1.6]})
    with pytest.warns(FileFormatWarning, match=r"out\.csv: row 3, column 'mass_kg': implausible value 260 kg"):
        path = write_subjects(df, tmp_path / "out.csv")
    with pytest.raises(FileFormatError, match=r"row 2, column 'mass_kg'.*<= 500 kg"):
        write_subjects(df.assign(mass_kg=[501.0, 60.0]), tmp_path / "bad.csv")
    assert not (tmp_path / "bad.csv").exists() and path.exists()
