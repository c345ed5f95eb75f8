"""DataFrames as monospaced text tables: cell formatting, column widths, wrapping.

The report draws tables as real (extractable) text in DejaVu Sans Mono, whose advance width
is 0.6 em, so layout is exact from character counts.

Units
-----
Widths in characters; font sizes in points.
"""
from __future__ import annotations

import textwrap
from dataclasses import dataclass

import pandas as pd

from reachlab.errors import ParameterError
from reachlab.stats.textfmt import float_formatter, format_cell

MONO_EM = 0.6          # advance width of a DejaVu Sans Mono glyph, em
GAP = 2                # spaces between columns
MAX_CELL = 60          # wrap text cells wider than this (characters)
MIN_CELL = 6


@dataclass(frozen=True)
class TextTable:
    """Header, rows of cell strings and which columns are numeric (right-aligned)."""

    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    numeric: tuple[bool, ...]


def _selection(df: pd.DataFrame, columns) -> dict:
    if columns is None:
        columns = df.attrs.get("text_columns")
    if columns is None:
        return {c: str(c) for c in df.columns}
    mapping = dict(columns) if isinstance(columns, dict) else {c: str(c) for c in columns}
    missing = [c for c in mapping if c not in df.columns]
    if missing:
        raise ParameterError(f"table columns: expected columns of the table, missing {missing}")
    return mapping


def text_table(df: pd.DataFrame, /, *, columns=None, float_format="{:.4g}") -> TextTable:
    """Format ``df`` for the report.

    Parameters
    ----------
    columns : sequence or dict, optional
        Columns (or ``column -> header``) to show; default ``df.attrs['text_columns']``,
        else all.  (The builders of :mod:`reachlab.stats.tables` set it.)
    float_format : str or callable
        Float formatting (``'{:.4g}'``); strings are shown as given.

    Notes
    -----
    Units: cells printed as given (no conversion).
    """
    if not isinstance(df, pd.DataFrame):
        raise ParameterError(f"table: expected a pandas DataFrame, got {type(df).__name__}")
    mapping = _selection(df, columns)
    fmt = float_formatter(float_format)
    sub = df[list(mapping)]
    rows = tuple(tuple(format_cell(x, fmt) for x in rec) for rec in sub.itertuples(index=False, name=None))
    numeric = tuple(pd.api.types.is_numeric_dtype(sub[c]) and not pd.api.types.is_bool_dtype(sub[c])
                    for c in mapping)
    return TextTable(tuple(mapping.values()), rows, numeric)


def natural_widths(table: TextTable, /, *, cap: int = MAX_CELL) -> list[int]:
    """Column widths: the longest header word / cell, text cells capped at ``cap`` characters."""
    widths = []
    for j, head in enumerate(table.header):
        cells = [r[j] for r in table.rows]
        longest = max([len(c) for c in cells] + [max((len(w) for w in head.split()), default=0), 1])
        widths.append(longest if table.numeric[j] else min(longest, cap))
    return widths


def total_width(widths) -> int:
    """Characters of a rendered line with these column widths."""
    return sum(widths) + GAP * max(len(widths) - 1, 0)


def shrink_to(widths: list[int], max_chars: int, numeric) -> list[int]:
    """Narrow the widest text columns (never below :data:`MIN_CELL`) until the line fits."""
    widths = list(widths)
    while total_width(widths) > max_chars:
        text_cols = [j for j, w in enumerate(widths) if not numeric[j] and w > MIN_CELL]
        if not text_cols:
            break
        j = max(text_cols, key=lambda k: widths[k])
        widths[j] -= 1
    return widths


def _wrap(cell: str, width: int) -> list[str]:
    if len(cell) <= width:
        return [cell]
    return textwrap.wrap(cell, width, break_long_words=True, break_on_hyphens=False) or [""]


def row_lines(cells, widths, numeric) -> list[str]:
    """The text lines of one (possibly wrapped) row, columns padded and aligned."""
    wrapped = [_wrap(c, w) for c, w in zip(cells, widths)]
    n = max((len(w) for w in wrapped), default=1)
    lines = []
    for i in range(n):
        parts = []
        for j, w in enumerate(widths):
            piece = wrapped[j][i] if i < len(wrapped[j]) else ""
            parts.append(piece.rjust(w) if numeric[j] else piece.ljust(w))
        lines.append((" " * GAP).join(parts).rstrip())
    return lines


def header_lines(table: TextTable, widths) -> list[str]:
    """Header text lines (headers wrap at word boundaries)."""
    return row_lines(table.header, widths, table.numeric)
