"""Dependency-free Markdown (pipe table) and LaTeX (booktabs) formatting of DataFrames.

pandas' ``to_markdown`` needs ``tabulate`` and ``Styler.to_latex`` needs
``jinja2``; neither is a reachlab dependency, so tables are formatted here.

Units
-----
Cells are printed as given; no unit conversion happens here.
"""
from __future__ import annotations

import math
import numbers

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError

DEFAULT_FLOAT_FORMAT = "{:.6g}"
_LATEX_SPECIAL = {"\\": r"\textbackslash{}", "_": r"\_", "%": r"\%", "&": r"\&", "#": r"\#", "$": r"\$",
                  "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}"}
_LATEX_UNICODE = {"±": r"$\pm$", "×": r"$\times$", "²": r"$^{2}$", "†": r"\textdagger{}", "–": "--",
                  "|": r"\textbar{}", "<": r"\textless{}", ">": r"\textgreater{}"}


def float_formatter(float_format):
    """A callable formatting one float from a format string (``'{:.4g}'``) or a callable."""
    if callable(float_format):
        return float_format
    if isinstance(float_format, str):
        try:
            float_format.format(1.5)
        except (IndexError, KeyError, ValueError) as exc:
            raise ParameterError(f"float_format: expected a format string like '{{:.4g}}', got {float_format!r}"
                                 f" ({exc})") from None
        return float_format.format
    raise ParameterError(f"float_format: expected a format string or a callable, got {type(float_format).__name__}")


def format_cell(x, fmt) -> str:
    """Text of one cell: '' for missing, ``fmt`` for floats, ``str`` otherwise."""
    if x is None or x is pd.NA or x is pd.NaT:
        return ""
    if isinstance(x, (bool, np.bool_)):
        return str(bool(x))
    if isinstance(x, numbers.Integral):
        return str(int(x))
    if isinstance(x, numbers.Real):
        return "" if math.isnan(float(x)) else fmt(float(x))
    return str(x)


def _cells(df: pd.DataFrame, float_format) -> tuple[list[str], list[list[str]], list[bool]]:
    fmt = float_formatter(float_format)
    header = [str(c) for c in df.columns]
    rows = [[format_cell(x, fmt) for x in rec] for rec in df.itertuples(index=False, name=None)]
    numeric = [pd.api.types.is_numeric_dtype(df[c]) and not pd.api.types.is_bool_dtype(df[c]) for c in df.columns]
    return header, rows, numeric


def to_markdown(df: pd.DataFrame, *, caption: str | None = None, float_format=DEFAULT_FLOAT_FORMAT) -> str:
    """GitHub pipe table of ``df`` (numeric columns right-aligned), caption first.

    Notes
    -----
    Units: cells printed as given.
    """
    header, rows, numeric = _cells(df, float_format)

    def line(cells):
        return "| " + " | ".join(c.replace("|", r"\|").replace("\n", " ") for c in cells) + " |"

    sep = "| " + " | ".join("---:" if num else "---" for num in numeric) + " |"
    text = [line(header), sep] + [line(r) for r in rows]
    prefix = f"{caption}\n\n" if caption else ""
    return prefix + "\n".join(text) + "\n"


def latex_escape(text: str) -> str:
    """Escape LaTeX special characters (``_ % & # $ { } ~ ^ \\``) and common symbols (±, ×, ², †)."""
    out = "".join(_LATEX_SPECIAL.get(ch, ch) for ch in str(text))
    return "".join(_LATEX_UNICODE.get(ch, ch) for ch in out)


def to_latex(df: pd.DataFrame, *, caption: str | None = None, label: str | None = None,
             float_format=DEFAULT_FLOAT_FORMAT) -> str:
    """booktabs ``table``/``tabular`` of ``df`` (needs ``\\usepackage{booktabs}``).

    Notes
    -----
    Units: cells printed as given.
    """
    header, rows, numeric = _cells(df, float_format)
    spec = "".join("r" if num else "l" for num in numeric) or "l"
    body = [" & ".join(latex_escape(c) for c in r) + r" \\" for r in rows]
    lines = [r"\begin{table}[ht]", r"\centering"]
    if caption:
        lines.append(r"\caption{" + latex_escape(caption) + "}")
    if label:
        lines.append(r"\label{" + label + "}")
    lines += [r"\begin{tabular}{" + spec + "}", r"\toprule", " & ".join(latex_escape(h) for h in header) + r" \\",
              r"\midrule", *body, r"\bottomrule", r"\end{tabular}", r"\end{table}"]
    return "\n".join(lines) + "\n"
