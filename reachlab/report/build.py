"""Build the single-PDF report, typeset by Typst: a first page to stop at, provenance, methods,
Tables 1–4, claims, ranking, diagnostics, Figures 2–6 (embedded vector PDF), the section of a
``reachlab fit`` when one is given (Figures 7–8, its tables) and self-checks.

The report is a Typst source generated from :class:`ReportInputs` (:func:`report_source`) and
compiled in-process by the ``typst`` package: proportional fonts, tables that flow over pages
with their header repeated, numbered captions, a PDF outline (bookmarks) of every section,
internal links, selectable text.

Units
-----
Tables as built by :mod:`reachlab.stats.tables`; Table 1 in deg, N·m/deg, N·m·s/deg.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from reachlab.errors import ParameterError
from reachlab.io.atomic import atomic_path
from reachlab.report.captions import Numbering
from reachlab.report.fit_section import fit_section
from reachlab.report.inputs import (
    OPTIONAL_TABLE_SECTIONS,
    PAPER_REFERENCE_NOTICE,
    SYNTHETIC_NOTICE,
    TABLE_SECTIONS,
    ReportInputs,
)
from reachlab.report.sections import (
    RANKING_COLUMNS,
    claims_section,
    figure_sections,
    methods_section,
    provenance_section,
    self_check_section,
    table1_frame,
    table_section,
)
from reachlab.report.summary import first_page
from reachlab.report.typeset import compile_pdf, preamble
from reachlab.report.vector import vector_figures

DEFAULT_PATH = Path("reports") / "reachlab-report.pdf"
TABLE1_CAPTION = ("Joint ranges of motion and viscoelastic coefficients as used (converted from the SI values "
                  "the model uses).")
__all__ = ["DEFAULT_PATH", "SYNTHETIC_NOTICE", "PAPER_REFERENCE_NOTICE", "ReportSource", "report_source",
           "build_report", "table1_frame"]


@dataclass(frozen=True)
class ReportSource:
    """The Typst source of a report and the files (figures) it reads, by name."""

    text: str
    files: dict


def _columns(key: str, df):
    if key in ("ranking", "ranking_paper") and df is not None:
        return {k: v for k, v in RANKING_COLUMNS.items() if k in df.columns}
    return None


def _tables(inputs: ReportInputs, numbers: Numbering) -> list[str]:
    t1 = table1_frame(inputs.joint_table)
    out = [table_section("table1", "Table 1", t1, inputs, numbers, caption=TABLE1_CAPTION,
                         columns=[c for c in t1.columns if c != "Joint"])]  # the DoF names the joint
    for key, section in TABLE_SECTIONS.items():
        df = inputs.tables.get(key)
        if key == "claims":
            out.append(claims_section(key, section, df, inputs, numbers))
        else:
            out.append(table_section(key, section, df, inputs, numbers, columns=_columns(key, df)))
    for key, section in OPTIONAL_TABLE_SECTIONS.items():
        if key in inputs.tables:
            df = inputs.tables[key]
            out.append(table_section(key, section, df, inputs, numbers, columns=_columns(key, df)))
    return out


def report_source(inputs: ReportInputs, /) -> ReportSource:
    """The Typst source of the report of ``inputs`` (figures drawn to vector PDF when needed)."""
    if not isinstance(inputs, ReportInputs):
        raise ParameterError(f"inputs: expected a reachlab.report.ReportInputs, got {type(inputs).__name__}")
    prov = inputs.provenance
    footer = f"reachlab {prov['versions'].get('reachlab', '?')} report · {prov['date']}"
    figures = vector_figures(inputs)
    numbers = Numbering()
    parts = [preamble(title=inputs.title, footer=footer, alert=inputs.alert), first_page(inputs),
             provenance_section(inputs), methods_section(inputs), *_tables(inputs, numbers),
             figure_sections(inputs, figures), fit_section(inputs, figures, numbers), "#pagebreak(weak: true)\n",
             self_check_section(inputs, numbers)]
    return ReportSource("".join(parts), {f.file: f.data for f in figures.values()})


def build_report(inputs: ReportInputs, path=DEFAULT_PATH, /) -> Path:
    """Write the PDF report atomically and return its path.

    Parameters
    ----------
    inputs : ReportInputs
    path : path
        Output file (default ``reports/reachlab-report.pdf``; parent created).

    Returns
    -------
    pathlib.Path

    Notes
    -----
    Units: see the tables and figures; nothing is converted here except Table 1 (deg).
    """
    source = report_source(inputs)
    pdf = compile_pdf(source.text, files=source.files, date=inputs.provenance["date"])
    path = Path(path)
    with atomic_path(path, suffix=".pdf.tmp") as tmp:
        Path(tmp).write_bytes(pdf)
    return path
