"""Figures 2–6 as vector files for the report: a given PDF/SVG as is, or drawn to PDF by matplotlib.

Units
-----
Figure sizes in inches; aspect ratios dimensionless (width / height).
"""
from __future__ import annotations

import io
import re
from dataclasses import dataclass
from pathlib import Path

from matplotlib.figure import Figure

from reachlab.errors import FileFormatError
from reachlab.figures.fitted_weights import FIT_FIGURES
from reachlab.figures.layout import figure_rc
from reachlab.figures.output import draw_figure
from reachlab.report.inputs import FIGURE_SECTIONS, FIT_FIGURE_SECTIONS, ReportInputs

#: size of the figure a drawing callable gets (A4 text width), inches
CALLABLE_FIGSIZE_IN = (7.0, 8.0)


@dataclass(frozen=True)
class VectorFigure:
    """One figure ready to embed: file name inside the compilation root, its bytes, width / height."""

    file: str
    data: bytes
    aspect: float


def _pdf_bytes(fig) -> bytes:
    buf = io.BytesIO()
    with figure_rc():
        fig.savefig(buf, format="pdf", metadata={"Creator": "reachlab", "CreationDate": None})
    return buf.getvalue()


def _aspect(data: bytes, suffix: str, where: str) -> float:
    """width / height of a PDF's first /MediaBox or an SVG's width and height attributes."""
    number = rb"(-?[\d.]+)"
    if suffix == ".pdf":
        found = re.search(rb"/MediaBox\s*\[\s*" + rb"\s+".join([number] * 4), data)
        values = [float(v) for v in found.groups()] if found else None
        size = (values[2] - values[0], values[3] - values[1]) if values else None
    else:
        head = data[:4000]
        w, h = (re.search(rb"\b" + k + rb'="' + number, head) for k in (b"width", b"height"))
        size = (float(w.group(1)), float(h.group(1))) if w and h else None
    if not size or size[0] <= 0 or size[1] <= 0:
        raise FileFormatError(f"{where}: expected a vector figure ({suffix[1:].upper()}) with a page size "
                              f"(PDF /MediaBox or SVG width/height), found none")
    return size[0] / size[1]


def _draw_fit(name: str, inputs: ReportInputs):
    """A fit figure drawn from ``inputs.fit`` (None when no fit table is given)."""
    if inputs.fit is None:
        return None
    kwargs = {"truth": inputs.fit_truth} if name == "fit_weights" else {
        "tests": inputs.tables.get("fit_heldout"), "alpha": inputs.fit_statistics["alpha"]}
    synthetic = bool(inputs.fit.attrs.get("synthetic", False)) or inputs.synthetic_data or inputs.fit_truth is not None
    with figure_rc():
        return FIT_FIGURES[name][0](inputs.fit, synthetic=synthetic, **kwargs)


def vector_figures(inputs: ReportInputs, /) -> dict[str, VectorFigure]:
    """``figure2 … figure6`` (and ``fit_weights``, ``fit_heldout``) ``-> VectorFigure`` for each figure that
    can be shown (given, or drawn from ``study`` / ``fit``)."""
    out = {}
    for name in (*FIGURE_SECTIONS, *(FIT_FIGURE_SECTIONS if inputs.has_fit else ())):
        given = inputs.figures.get(name)
        if isinstance(given, Path):
            data, suffix = given.read_bytes(), given.suffix.lower()
            out[name] = VectorFigure(f"{name}{suffix}", data, _aspect(data, suffix, str(given)))
            continue
        if given is not None:
            fig = Figure(figsize=CALLABLE_FIGSIZE_IN, layout="constrained")
            with figure_rc():
                given(fig)
        elif name in FIT_FIGURE_SECTIONS:
            fig = _draw_fit(name, inputs)
            if fig is None:
                continue
        elif inputs.study is not None:
            with figure_rc():
                fig = draw_figure(name, inputs.study)
        else:
            continue
        w, h = fig.get_size_inches()
        out[name] = VectorFigure(f"{name}.pdf", _pdf_bytes(fig), float(w / h))
    return out
