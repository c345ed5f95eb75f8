"""Benchmark: the study PDF typeset by Typst (what reachlab uses) vs a faithful ReportLab prototype.

Both build the same content from the same :class:`reachlab.report.ReportInputs`: the first page
(summary tables), every table of the report with the same cells and captions (proportional
DejaVu Sans, header repeated on each page), a bookmark per section, and Figures 2–6.  ReportLab
cannot place a PDF page as a vector drawing without extra packages (pdfrw/svglib), so the
prototype embeds the PNGs the study wrote beside the PDFs; Typst embeds the vector PDFs.

Usage::

    python benchmarks/bench_report.py [WORKSPACE]   # a 'reachlab demo' workspace; default: run the demo first

Prints seconds, page counts and file sizes side by side.
"""
from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path
from xml.sax.saxutils import escape

from reportlab.lib.pagesizes import A4
from reportlab.lib.styles import ParagraphStyle
from reportlab.lib.units import cm
from reportlab.pdfbase import pdfmetrics
from reportlab.pdfbase.ttfonts import TTFont
from reportlab.platypus import Image, PageBreak, Paragraph, SimpleDocTemplate, Spacer, Table, TableStyle

from reachlab.report import FIGURE_SECTIONS, OPTIONAL_TABLE_SECTIONS, TABLE_SECTIONS, build_report, display_table
from reachlab.report.build import TABLE1_CAPTION, table1_frame
from reachlab.report.captions import Numbering, table_caption
from reachlab.report.typeset import FONT_DIR
from reachlab.study.demo import run_demo
from reachlab.study.publish import study_report_inputs
from reachlab.study.workspace import PROCESSED_DIR, REPORTS_DIR


def _styles():
    pdfmetrics.registerFont(TTFont("DejaVuSans", str(FONT_DIR / "DejaVuSans.ttf")))
    pdfmetrics.registerFont(TTFont("DejaVuSans-Bold", str(FONT_DIR / "DejaVuSans-Bold.ttf")))
    return {"h1": ParagraphStyle("h1", fontName="DejaVuSans-Bold", fontSize=14, leading=18, spaceBefore=8),
            "body": ParagraphStyle("b", fontName="DejaVuSans", fontSize=9, leading=11),
            "cap": ParagraphStyle("c", fontName="DejaVuSans", fontSize=8, leading=10, spaceAfter=3),
            "cell": ParagraphStyle("t", fontName="DejaVuSans", fontSize=7.5, leading=9),
            "head": ParagraphStyle("th", fontName="DejaVuSans-Bold", fontSize=7.5, leading=9)}


class _Doc(SimpleDocTemplate):
    def afterFlowable(self, flowable):  # a bookmark per section heading
        if isinstance(flowable, Paragraph) and flowable.style.name == "h1":
            key = f"s{self.n_marks}"
            self.n_marks += 1
            self.canv.bookmarkPage(key)
            self.canv.addOutlineEntry(flowable.getPlainText(), key, level=0)


def _table(df, key, caption, inputs, numbers, st, columns=None):
    t = display_table(df, columns=columns)
    cap = table_caption(key, caption, inputs.statistics, constant=t.constant)
    data = [[Paragraph(escape(h), st["head"]) for h in t.header]]
    data += [[Paragraph(escape(c), st["cell"]) for c in row] for row in t.rows]
    table = Table(data, repeatRows=1, hAlign="LEFT")
    table.setStyle(TableStyle([("LINEABOVE", (0, 0), (-1, 0), 0.7, "black"),
                               ("LINEBELOW", (0, 0), (-1, 0), 0.4, "black"),
                               ("LINEBELOW", (0, -1), (-1, -1), 0.7, "black"),
                               ("ROWBACKGROUNDS", (0, 1), (-1, -1), ["white", "#f3f3f3"])]))
    return [Paragraph(f"<b>Table {numbers.table(key)}.</b> {escape(cap)}", st["cap"]), table, Spacer(1, 8)]


def reportlab_report(inputs, path: Path) -> Path:
    """The same content with ReportLab's platypus (figures as the PNGs written beside the PDFs)."""
    st, numbers = _styles(), Numbering()
    story = [Paragraph(escape(inputs.title), st["h1"]), Paragraph("Summary", st["h1"])]
    story += _table(inputs.tables["ranking"], "summary_ranking", inputs.tables["ranking"].attrs["caption"], inputs,
                    numbers, st)
    story += [PageBreak(), Paragraph("Table 1", st["h1"])]
    story += _table(table1_frame(inputs.joint_table), "table1", TABLE1_CAPTION, inputs, numbers, st)
    for key, section in {**TABLE_SECTIONS, **OPTIONAL_TABLE_SECTIONS}.items():
        if key in inputs.tables:
            df = inputs.tables[key]
            story += [Paragraph(escape(section), st["h1"])]
            story += _table(df, key, df.attrs.get("caption", section), inputs, numbers, st)
    for name, section in FIGURE_SECTIONS.items():
        png = Path(inputs.figures[name]).with_suffix(".png")
        story += [PageBreak(), Paragraph(section, st["h1"]), Image(str(png), width=17 * cm, height=17 * cm,
                                                                   kind="proportional")]
    doc = _Doc(str(path), pagesize=A4, leftMargin=1.7 * cm, rightMargin=1.7 * cm, topMargin=1.6 * cm,
               bottomMargin=1.8 * cm, title=inputs.title)
    doc.n_marks = 0
    doc.build(story)
    return path


def _pages(path: Path) -> int:
    import pypdf  # only to count pages (a test dependency, not the package's)
    return len(pypdf.PdfReader(path).pages)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        ws = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tmp) / "demo"
        if len(sys.argv) <= 1:
            print("running reachlab demo first (15 subjects) ...")
            run_demo(ws, subjects=15, seed=0, jobs=2)
        t0 = time.perf_counter()
        inputs = study_report_inputs(ws / REPORTS_DIR, processed_dir=ws / PROCESSED_DIR)
        t_inputs = time.perf_counter() - t0
        rows = []
        for name, build in (("typst", build_report), ("reportlab", reportlab_report)):
            out = Path(tmp) / f"{name}.pdf"
            t0 = time.perf_counter()
            build(inputs, out)
            rows.append((name, time.perf_counter() - t0, _pages(out), out.stat().st_size / 1e3))
    print(f"report inputs (comparison re-read, figures drawn and written): {t_inputs:.2f} s")
    print(f"{'engine':<10} {'seconds':>8} {'pages':>6} {'size (kB)':>10}")
    for name, seconds, pages, kb in rows:
        print(f"{name:<10} {seconds:8.2f} {pages:6d} {kb:10.0f}")


if __name__ == "__main__":
    main()
