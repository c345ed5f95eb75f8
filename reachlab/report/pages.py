"""Report pages: a small flow layout (headings, paragraphs, notices, paginated tables).

Content is planned first (:class:`Flow` → list of :class:`Page`), then drawn page by page
with matplotlib text artists — real text, embedded as TrueType (``pdf.fonttype = 42``).

Units
-----
Layout in PostScript points (1/72 in); page sizes in inches.
"""
from __future__ import annotations

import textwrap
from dataclasses import dataclass, field
from typing import Callable

from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle

from reachlab.report.tabletext import (
    MONO_EM,
    TextTable,
    header_lines,
    natural_widths,
    row_lines,
    shrink_to,
    total_width,
)

A4_IN = (8.27, 11.69)
MARGIN_PT = 46.0
HEAD_PT = 62.0         # space reserved for the page heading
FOOT_PT = 34.0         # space reserved for the footer
SANS_EM = 0.56         # conservative mean advance width of DejaVu Sans, em
BOLD_EM = 0.64         # the same for DejaVu Sans Bold
LEADING = 1.3
ALERT = "#B00020"
TABLE_SIZES = (8.0, 7.0, 6.0)


@dataclass
class Page:
    """One planned page: heading, orientation, text operations or a figure to draw."""

    section: str
    heading: str
    landscape: bool = False
    ops: list = field(default_factory=list)          # callables op(fig, width_pt, height_pt)
    figure: Callable | None = None                   # draws into a SubFigure
    caption: str = ""

    @property
    def size_in(self) -> tuple[float, float]:
        """Page size, inches."""
        return (A4_IN[1], A4_IN[0]) if self.landscape else A4_IN


def _text_op(x, y, s, **kw):
    def op(fig, w, h):
        fig.text(x / w, 1 - y / h, s, va="top", ha="left", **kw)
    return op


class Flow:
    """Lays out blocks top to bottom, starting a new page when one is full.

    Parameters
    ----------
    section : str
        Section title; continuation pages are headed "<section> (continued)".
    landscape : bool
        Page orientation of every page of this flow.
    """

    def __init__(self, section: str, /, *, landscape: bool = False, heading: str | None = None):
        self.section, self.landscape = section, landscape
        self.heading = heading or section
        w, h = (A4_IN[1], A4_IN[0]) if landscape else A4_IN
        self.width_pt, self.height_pt = 72 * w, 72 * h
        self.pages: list[Page] = []
        self._new_page()

    @property
    def usable_pt(self) -> float:
        """Text width between the margins, pt."""
        return self.width_pt - 2 * MARGIN_PT

    def _new_page(self) -> None:
        head = self.heading if not self.pages else f"{self.heading} (continued)"
        self.pages.append(Page(self.section, head, self.landscape))
        self.y = MARGIN_PT + HEAD_PT

    def _reserve(self, height: float) -> None:
        if self.y + height > self.height_pt - MARGIN_PT - FOOT_PT and self.y > MARGIN_PT + HEAD_PT:
            self._new_page()

    def _add(self, op) -> None:
        self.pages[-1].ops.append(op)

    def space(self, pt: float) -> None:
        """Vertical space."""
        self.y += pt

    def subheading(self, text: str, /, *, size: float = 11.0) -> None:
        """A sub-heading kept together with at least three lines of what follows."""
        self.space(4)
        self.text(text, size=size, weight="bold", keep_pt=4 * size * LEADING)

    def text(self, text: str, /, *, size: float = 9.0, weight: str = "normal", color: str = "black",
             mono: bool = False, indent: float = 0.0, keep_pt: float = 0.0) -> None:
        """A wrapped paragraph; ``keep_pt`` more points must fit below its first line (headings)."""
        em = MONO_EM if mono else (BOLD_EM if weight == "bold" else SANS_EM)
        chars = max(int((self.usable_pt - indent) / (em * size)), 10)
        lines = [ln for para in str(text).split("\n") for ln in (textwrap.wrap(para, chars) or [""])]
        line_h = size * LEADING
        self._reserve(line_h + keep_pt)
        for line in lines:
            self._reserve(line_h)
            self._add(_text_op(MARGIN_PT + indent, self.y, line, fontsize=size, weight=weight, color=color,
                               family="monospace" if mono else "sans-serif"))
            self.y += line_h
        self.y += size * 0.4

    def text_later(self, getter, /, *, size: float = 9.0, mono: bool = False) -> None:
        """One line whose text ``getter()`` is computed when the page is drawn (page numbers)."""
        line_h = size * LEADING
        self._reserve(line_h)
        x, y, family = MARGIN_PT, self.y, "monospace" if mono else "sans-serif"

        def op(fig, w, h):
            fig.text(x / w, 1 - y / h, getter(), fontsize=size, family=family, va="top", ha="left")
        self._add(op)
        self.y += line_h

    def notice(self, lines, /, *, size: float = 12.0) -> None:
        """A prominent boxed red notice (bold, large)."""
        chars = max(int((self.usable_pt - 24) / (BOLD_EM * size)), 10)
        wrapped = [w for ln in lines for w in (textwrap.wrap(ln, chars) or [""])]
        height = len(wrapped) * size * LEADING + 20
        self._reserve(height)
        x0, y0 = MARGIN_PT, self.y

        def box(fig, w, h):
            fig.add_artist(Rectangle((x0 / w, 1 - (y0 + height) / h), self.usable_pt / w, height / h,
                                     transform=fig.transFigure, facecolor="#FDECEE", edgecolor=ALERT,
                                     linewidth=2.5))
        self._add(box)
        for i, line in enumerate(wrapped):
            self._add(_text_op(x0 + 12, y0 + 10 + i * size * LEADING, line, fontsize=size, weight="bold",
                               color=ALERT))
        self.y += height + 10

    def table(self, table: TextTable, /) -> None:
        """A table; rows never split across pages, the header repeats on every page."""
        widths, size, _ = table_layout(table, self.usable_pt)
        line_h = size * LEADING
        head = header_lines(table, widths)
        width_pt = min(total_width(widths) * MONO_EM * size, self.usable_pt)

        def put_header():
            self._reserve(line_h * (len(head) + 2))
            for line in head:
                self._add(_text_op(MARGIN_PT, self.y, line, fontsize=size, family="monospace", weight="bold"))
                self.y += line_h
            self._add(_rule(MARGIN_PT, self.y + 1, width_pt))
            self.y += 3

        put_header()
        page = len(self.pages)
        for k, cells in enumerate(table.rows):
            lines = row_lines(cells, widths, table.numeric)
            self._reserve(line_h * len(lines))
            if len(self.pages) != page:
                page = len(self.pages)
                put_header()
            if k % 2:
                self._add(_shade(MARGIN_PT - 2, self.y - 1, width_pt + 4, line_h * len(lines)))
            for line in lines:
                self._add(_text_op(MARGIN_PT, self.y, line, fontsize=size, family="monospace"))
                self.y += line_h
        self._add(_rule(MARGIN_PT, self.y + 1, width_pt))
        self.y += line_h


def table_layout(table: TextTable, usable_pt: float, /, *, min_wrap: int = 24):
    """``(widths, font size, ok)`` of a table in ``usable_pt``: the largest size at which it fits,
    else the largest at which wrapping text columns keeps them >= ``min_wrap`` characters wide
    (``ok`` False when even the smallest size needs narrower columns)."""
    widths = natural_widths(table)
    for size in TABLE_SIZES:
        if total_width(widths) <= int(usable_pt / (MONO_EM * size)):
            return widths, size, True
    for size in TABLE_SIZES:
        max_chars = int(usable_pt / (MONO_EM * size))
        shrunk = shrink_to(widths, max_chars, table.numeric)
        narrow = [s < min(w, min_wrap) for s, w in zip(shrunk, widths)]
        if total_width(shrunk) <= max_chars and not any(narrow):
            return shrunk, size, True
    size = TABLE_SIZES[-1]
    return shrink_to(widths, int(usable_pt / (MONO_EM * size)), table.numeric), size, False


def _rule(x, y, length):
    def op(fig, w, h):
        fig.add_artist(Line2D([x / w, (x + length) / w], [1 - y / h] * 2, transform=fig.transFigure,
                              color="0.3", linewidth=0.6))
    return op


def _shade(x, y, width, height):
    def op(fig, w, h):
        fig.add_artist(Rectangle((x / w, 1 - (y + height) / h), width / w, height / h, transform=fig.transFigure,
                                 facecolor="0.94", edgecolor="none", zorder=0))
    return op


def render_page(page: Page, /, *, number: int, total: int, footer: str, alert: str = "") -> Figure:
    """Draw a planned page (heading, content, footer "page i of N" and an alert mark)."""
    fig = Figure(figsize=page.size_in, layout="constrained" if page.figure else None)
    w, h = 72 * page.size_in[0], 72 * page.size_in[1]
    fig.text(MARGIN_PT / w, 1 - MARGIN_PT / h, page.heading, fontsize=17, weight="bold", va="top")
    foot = f"{footer} · page {number} of {total}"
    fig.text(MARGIN_PT / w, (MARGIN_PT - 16) / h, foot, fontsize=7, color="0.35", va="bottom")
    if alert:
        fig.text(1 - MARGIN_PT / w, (MARGIN_PT - 16) / h, alert, fontsize=7.5, color=ALERT, weight="bold",
                 va="bottom", ha="right")
    for op in page.ops:
        op(fig, w, h)
    if page.figure is not None:
        _figure_body(fig, page, h)
    return fig


def _figure_body(fig: Figure, page: Page, h: float) -> None:
    top = (MARGIN_PT + HEAD_PT - 14) / h
    cap_lines = len(textwrap.wrap(page.caption, 120)) if page.caption else 0
    bottom = (MARGIN_PT + FOOT_PT + cap_lines * 10) / h
    head, body, cap = fig.subfigures(3, 1, height_ratios=[top, 1 - top - bottom, bottom])
    del head
    page.figure(body)
    if page.caption:
        cap.text(0.06, 1.0, textwrap.fill(page.caption, 120), fontsize=7.5, va="top", ha="left")
