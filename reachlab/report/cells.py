"""DataFrames as report tables: readable headers with units, numbers to significant digits, ✓/✗.

A :class:`DisplayTable` holds the header and cell strings of one table as printed; the
typesetter (:mod:`reachlab.report.typeset`) only lays them out.

Units
-----
Cells keep the unit of their column (given in the header); nothing is converted here.
"""
from __future__ import annotations

import math
import numbers
import re
from dataclasses import dataclass

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError
from reachlab.vocabulary import COLUMN_LABELS, STRATEGY_LABELS, TARGETS, UNIT_SUFFIX_LABELS

SIGNIFICANT_DIGITS = 4
YES, NO = "✓", "✗"
#: columns whose values are strategy (cost) names, printed with their labels
STRATEGY_COLUMNS = frozenset({"cost"})
#: columns whose values are metric names, printed with their labels
NAME_COLUMNS = frozenset({"metric"})
_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
#: a text cell that reads as a number ("145.7*", "-2.0±3.7", "3/9"): such columns are right-aligned
_NUMBER_LIKE = re.compile(r"^[-+]?(\d|n/a$)")


@dataclass(frozen=True)
class DisplayTable:
    """Header, rows of cell strings and which columns are numeric (right-aligned).

    ``constant`` lists ``(header, value)`` of columns left out because every row holds the same
    text (stated in the caption instead).
    """

    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    numeric: tuple[bool, ...]
    constant: tuple[tuple[str, str], ...] = ()


def column_label(name: str, /) -> str:
    """Header of column ``name``: :data:`COLUMN_LABELS`, else the words of the name and its unit.

    >>> column_label("final_error_mm"), column_label("peak_speed_m_s")
    ('Final error (mm)', 'Peak speed (m/s)')
    """
    name = str(name)
    if name in COLUMN_LABELS:
        return COLUMN_LABELS[name]
    for suffix in sorted(UNIT_SUFFIX_LABELS, key=len, reverse=True):
        if name.endswith(suffix) and len(name) > len(suffix):
            words = name[: -len(suffix)].replace("_", " ")
            return f"{words[:1].upper()}{words[1:]} ({UNIT_SUFFIX_LABELS[suffix]})"
    words = name.replace("_", " ")
    return f"{words[:1].upper()}{words[1:]}"


def format_number(x: float, /, *, digits: int = SIGNIFICANT_DIGITS) -> str:
    """``x`` to ``digits`` significant digits; ×10ⁿ outside 10⁻³ … 10⁶; '' for NaN.

    >>> format_number(1.752e-05), format_number(2241.74), format_number(-0.5)
    ('1.752×10⁻⁵', '2242', '-0.5')
    """
    x = float(x)
    if math.isnan(x):
        return ""
    if math.isinf(x):
        return "∞" if x > 0 else "-∞"
    if x != 0 and not 1e-3 <= abs(x) < 1e6:
        mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
        mantissa = mantissa.rstrip("0").rstrip(".")
        return f"{mantissa}×10{str(int(exponent)).translate(_SUPERSCRIPT)}"
    text = f"{x:.{digits}g}"
    if "e" in text:  # e.g. 1.235e+04 from .4g: spell it out, rounded to the same digits (12350)
        text = f"{float(text):.0f}"
    return text


def parse_number(text: str, /) -> float:
    """Inverse of :func:`format_number` (for reading numbers back from the PDF)."""
    text = str(text).strip()
    if "×10" in text:
        mantissa, exponent = text.split("×10")
        back = str.maketrans("⁻⁰¹²³⁴⁵⁶⁷⁸⁹", "-0123456789")
        return float(mantissa) * 10.0 ** int(exponent.translate(back))
    return float(text)


def format_value(x, /, *, column: str = "") -> str:
    """Text of one cell: '' for missing, ✓/✗ for booleans, labels for strategy/target names."""
    if x is None or x is pd.NA or x is pd.NaT:
        return ""
    if isinstance(x, (bool, np.bool_)):
        return YES if x else NO
    if isinstance(x, numbers.Integral):
        return str(int(x))
    if isinstance(x, numbers.Real):
        return format_number(x)
    text = str(x)
    if column in STRATEGY_COLUMNS:
        return STRATEGY_LABELS.get(text, text)
    if column in NAME_COLUMNS:
        return column_label(text)
    if column == "target" and text in TARGETS:
        return text.capitalize()
    return text


def _selection(df: pd.DataFrame, columns) -> dict:
    if columns is None:
        columns = df.attrs.get("text_columns")
    if columns is None:
        columns = list(df.columns)
    mapping = dict(columns) if isinstance(columns, dict) else {c: column_label(c) for c in columns}
    missing = [c for c in mapping if c not in df.columns]
    if missing:
        raise ParameterError(f"table columns: expected columns of the table, missing {missing}")
    if "strategy" in mapping and "cost" in mapping:  # the label column says it already
        del mapping["cost"]
    return mapping


def _integral(series: pd.Series) -> bool:
    values = pd.to_numeric(series, errors="coerce").to_numpy(dtype=float)
    finite = values[np.isfinite(values)]
    return finite.size > 0 and bool(np.all(finite == np.round(finite))) and bool(np.all(np.abs(finite) < 1e9))


def _column_cells(series: pd.Series, column: str) -> list[str]:
    if pd.api.types.is_float_dtype(series) and _integral(series):
        return ["" if pd.isna(v) else str(int(v)) for v in series]
    if pd.api.types.is_bool_dtype(series) or series.map(lambda v: isinstance(v, (bool, np.bool_))).all():
        return [format_value(bool(v)) if not pd.isna(v) else "" for v in series]
    return [format_value(v, column=column) for v in series]


def display_table(df: pd.DataFrame, /, *, columns=None, fold_constant: bool = True) -> DisplayTable:
    """Format ``df`` for the report.

    Parameters
    ----------
    df : pandas.DataFrame
    columns : sequence or dict, optional
        Columns (or ``column -> header``) to show; default ``df.attrs['text_columns']``, else
        all, with headers from :func:`column_label`.
    fold_constant : bool
        Leave out text columns whose every row holds the same value (tables of > 2 rows);
        they are returned in ``constant`` for the caption.

    Notes
    -----
    Units: cells printed in the unit of their column.
    """
    if not isinstance(df, pd.DataFrame):
        raise ParameterError(f"table: expected a pandas DataFrame, got {type(df).__name__}")
    mapping = _selection(df, columns)
    cols, constant = [], []
    for c, head in mapping.items():
        cells = _column_cells(df[c], c)
        numeric = pd.api.types.is_numeric_dtype(df[c]) and not pd.api.types.is_bool_dtype(df[c])
        numeric = numeric or (any(cells) and all(_NUMBER_LIKE.match(x) for x in cells if x))
        if fold_constant and not numeric and len(cells) > 2 and len(set(cells)) == 1 and cells[0] and head:
            constant.append((head, cells[0]))
            continue
        cols.append((head, cells, numeric))
    rows = tuple(zip(*(cells for _, cells, _ in cols))) if cols and len(df) else ()
    return DisplayTable(tuple(h for h, _, _ in cols), tuple(tuple(r) for r in rows), tuple(n for _, _, n in cols),
                        tuple(constant))
