"""reachlab.errors: the error family (all ValueErrors) and the messages that name where and what."""
from __future__ import annotations

import numpy as np
import pytest

from reachlab.errors import FileFormatError, InputShapeError, ParameterError, ReachlabError, check_finite_array


def test_the_family_is_value_errors():
    for cls in (InputShapeError, ParameterError, FileFormatError):
        assert issubclass(cls, ReachlabError) and issubclass(cls, ValueError)


def test_file_errors_name_path_row_and_column():
    e = FileFormatError("expected a number, got 'x'", path="a/b.txt", row=3, column="mass_kg")
    assert str(e) == "a/b.txt, row 3, column 'mass_kg': expected a number, got 'x'"
    assert (e.path, e.row, e.column) == ("a/b.txt", 3, "mass_kg")
    assert str(FileFormatError("bad")) == "bad" and str(FileFormatError("bad", row=0)) == "row 0: bad"


def test_check_finite_array():
    a = check_finite_array("q", [[1, 2], [3, 4]], shape=(None, 2))
    assert a.dtype == float and a.shape == (2, 2)
    with pytest.raises(InputShapeError, match=r"q: expected shape \(T, 3\), got \(2, 2\)"):
        check_finite_array("q", a, shape=(None, 3))
    with pytest.raises(InputShapeError, match=r"q: expected a 1-D array, got shape \(2, 2\)"):
        check_finite_array("q", a, ndim=1)
    with pytest.raises(InputShapeError, match=r"q: expected finite values, got nan at index \(1, 0\)"):
        check_finite_array("q", [[1.0, 2.0], [np.nan, 4.0]])
