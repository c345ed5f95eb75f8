"""reachlab.report.cells: headers with units, significant digits, ✓/✗, constant columns folded."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
from hypothesis import given
from hypothesis import strategies as st

from reachlab.report import column_label, display_table, format_number, parse_number


def test_labels_and_numbers():
    assert column_label("total_power_sq_J2") == "Total power² (J²)"
    assert column_label("peak_force_kg") == "Peak force (kg)" and column_label("odd_name") == "Odd name"
    assert [format_number(x) for x in (1.752e-05, 2241.74, -0.5, 0.0, 1.5e7, float("nan"))] == \
        ["1.752×10⁻⁵", "2242", "-0.5", "0", "1.5×10⁷", ""]
    assert parse_number("1.752×10⁻⁵") == 1.752e-05


@given(st.floats(allow_nan=False, allow_infinity=False, min_value=-1e12, max_value=1e12))
def test_format_then_parse_keeps_four_significant_digits(x):
    back = parse_number(format_number(x))
    assert math.isclose(back, x, rel_tol=5e-4, abs_tol=1e-300)
    text = format_number(x).replace("-", "").split("×")[0]
    # significant digits: leading zeros never count, trailing zeros of a whole number (12350) neither
    digits = text.replace(".", "").lstrip("0") if "." in text else text.lstrip("0").rstrip("0")
    assert len(digits) <= 4, text


def test_display_table_marks_bools_and_folds_constants():
    df = pd.DataFrame({"target": ["high", "middle", "low"], "cost": ["error", "power", "com"],
                       "formulation": ["paper"] * 3, "iterations": [3.0, np.nan, 12.0],
                       "converged": [True, False, True], "cpu_s": [0.1234567, 2.0, 30.5]})
    t = display_table(df)
    assert t.header == ("Target", "Strategy", "Iterations", "Converged", "CPU time (s)")
    assert t.rows[0] == ("High", "min Error", "3", "✓", "0.1235") and t.rows[1][2:4] == ("", "✗")
    assert t.constant == (("Formulation", "paper"),) and t.numeric == (False, False, True, False, True)
    shown = display_table(df, columns={"cost": "Who"}, fold_constant=False)
    assert shown.header == ("Who",) and shown.rows[2] == ("min COM",)


def test_infinities_nan_and_the_edges_of_plain_notation():
    assert [format_number(x) for x in (float("inf"), float("-inf"), float("nan"))] == ["∞", "-∞", ""]
    assert format_number(1e-3) == "0.001" and format_number(-1e-3) == "-0.001"   # 1e-3 itself is plain
    assert "×10" in format_number(9.99e-4) and "×10" in format_number(1e6) and "×10" not in format_number(999999.0)
