"""Typst markup of the report's pieces and its compilation to PDF (the ``typst`` package).

Every text that comes from data (captions, cells, configuration values, file names) enters the
source as a Typst *string literal* (:func:`s`), never as markup, so no character of it can be
read as Typst syntax.  Fonts are matplotlib's bundled DejaVu Sans (the figures' font) with system
fonts ignored, so the PDF is the same on every machine.

Units
-----
Lengths in the source are Typst lengths (pt, cm, %); page size A4.
"""
from __future__ import annotations

import datetime as _dt
import tempfile
import textwrap
from pathlib import Path

import matplotlib
import typst

from reachlab.errors import ParameterError
from reachlab.report.cells import DisplayTable

FONT_DIR = Path(matplotlib.get_data_path()) / "fonts" / "ttf"
ALERT = "rgb(\"#B00020\")"
#: a text column wider than this (characters) takes a share of the free width and wraps
WRAP_CHARS = 28
_ESCAPES = {"\\": "\\\\", '"': '\\"', "\n": "\\n", "\r": "\\r", "\t": "\\t"}


def s(text, /) -> str:
    """``text`` as a Typst string literal (quoted, escaped; control characters dropped)."""
    body = "".join(_ESCAPES.get(ch, ch) for ch in str(text) if ch in _ESCAPES or ch >= " ")
    return f'"{body}"'


def label(name: str, /) -> str:
    """A Typst label for ``name`` (letters, digits and '-' only): ``<sec-table-2>``."""
    slug = "".join(ch if ch.isascii() and ch.isalnum() else "-" for ch in str(name).lower()).strip("-")
    return f"<{slug or 'x'}>"


def text_block(text, /, *, size: float | None = None, weight: str | None = None, fill: str | None = None) -> str:
    """``#text(...)[#"..."]``: one paragraph of data text with optional size (pt), weight and colour."""
    opts = [f"size: {size}pt"] if size else []
    opts += [f'weight: "{weight}"'] if weight else []
    opts += [f"fill: {fill}"] if fill else []
    return f"#text({', '.join(opts)})[#{s(text)}]\n\n" if opts else f"#{s(text)}\n\n"


def heading(title: str, /, *, level: int = 1, key: str | None = None) -> str:
    """A heading (becomes a PDF bookmark) with the label of ``key`` (default the title)."""
    return f"#heading(level: {level}, {s(title)}) {label('sec-' + (key or title))}\n\n"


def _longest(table: DisplayTable, j: int) -> int:
    return max([len(r[j]) for r in table.rows] + [1])


def _column_spec(table: DisplayTable) -> str:
    """Long text columns share the free width (``fr``, and wrap); the others take their natural width."""
    specs = []
    for j, numeric in enumerate(table.numeric):
        longest = _longest(table, j)
        specs.append(f"{min(longest, 90) / WRAP_CHARS:.2f}fr" if not numeric and longest > WRAP_CHARS else "auto")
    return "(" + ", ".join(specs) + ("," if len(specs) == 1 else "") + ")"


def _header_text(table: DisplayTable, j: int) -> str:
    """A header much wider than its column's cells, broken over lines at spaces."""
    head, longest = table.header[j], _longest(table, j)
    if len(head) <= max(12, 1.4 * longest) or longest > WRAP_CHARS:
        return head
    return "\n".join(textwrap.wrap(head, max(longest, (len(head) + 2) // 3, 12), break_long_words=False))


def table_markup(table: DisplayTable, /, *, caption: str, number: str, key: str, size: float = 8.0) -> str:
    """A numbered, captioned table: proportional font, header repeated on every page, rows never split."""
    if not table.header:
        return text_block(f"Table {number}. {caption} (no columns)")
    align = ", ".join("right" if n else "left" for n in table.numeric)
    head = "table.hline(stroke: 0.7pt), " + ", ".join(f"strong({s(_header_text(table, j))})"
                                                      for j in range(len(table.header))) + \
        ", table.hline(stroke: 0.4pt)"
    body = ",\n  ".join(", ".join(s(c) for c in row) for row in table.rows)
    body = body or ", ".join('""' for _ in table.header)
    return (f"#figure(kind: table, supplement: [Table], numbering: _ => {s(number)}, caption: {s(caption)},\n"
            f" text(size: {size}pt, table(columns: {_column_spec(table)}, align: ({align},),\n"
            f"  table.header(repeat: true, {head}),\n  {body}, table.hline(stroke: 0.7pt)))) {label('tab-' + key)}\n\n")


def figure_markup(file: str, /, *, caption: str, number: str, key: str, width_cm: float) -> str:
    """A numbered, captioned vector figure (``file`` a PDF or SVG under the compilation root)."""
    return (f"#figure(kind: image, supplement: [Figure], numbering: _ => {s(number)}, caption: {s(caption)},\n"
            f" image({s(file)}, width: {width_cm:.2f}cm)) {label('fig-' + key)}\n\n")


def section_figure(fig, /, *, section: str, title: str, caption: str, key: str, max_cm, missing: str) -> str:
    """Figure ``fig`` (a :class:`~reachlab.report.vector.VectorFigure`, or None) of section ``section``
    ("Figure 5", numbered by its last word), at most ``max_cm`` = (width, height) cm; ``missing`` if None."""
    if fig is None:
        return text_block(missing)
    width = min(max_cm[0], max_cm[1] * fig.aspect)
    return figure_markup(fig.file, caption=f"{title}. {caption}", number=section.split()[-1], key=key,
                         width_cm=width)


def link(key: str, text: str, /) -> str:
    """An internal link (a PDF /Link annotation) to section ``key`` with its page number."""
    target = label("sec-" + key)
    return f"#link({target})[#{s(text)} (p. #context counter(page).at({target}).first())]"


def preamble(*, title: str, footer: str, alert: str) -> str:
    """Page, text, caption and table settings of the whole document."""
    alert_part = f"#text(fill: {ALERT}, weight: \"bold\")[#{s(alert)}]" if alert else ""
    return f"""#set document(title: {s(title)}, author: "reachlab")
#set page(paper: "a4", margin: (x: 1.7cm, top: 1.6cm, bottom: 1.8cm),
  footer: context text(size: 7pt, fill: luma(90))[#{s(footer)} · page #counter(page).display() of \
#counter(page).final().first() #h(1fr) {alert_part}])
#set text(font: "DejaVu Sans", size: 9pt, lang: "en")
#set par(justify: false, leading: 0.55em)
#show heading.where(level: 1): it => block(above: 1.1em, below: 0.7em, text(size: 14pt, it.body))
#show heading.where(level: 2): it => block(above: 0.9em, below: 0.5em, text(size: 10.5pt, it.body))
#show figure: set block(breakable: true)
#show figure.where(kind: table): set figure.caption(position: top)
#show figure.caption: it => align(left, text(size: 8pt)[*#it.supplement #context it.counter.display(it.numbering).*
#it.body])
#set table.cell(breakable: false)
#set table(stroke: none, inset: (x: 4pt, y: 2.2pt), fill: (_, y) => if y > 0 and calc.even(y) {{ luma(243) }})
#show table.cell.where(y: 0): set text(size: 7.5pt)
#show link: set text(fill: rgb("#1a4f9c"))
"""


def _timestamp(date) -> _dt.datetime | None:
    try:
        stamp = _dt.datetime.fromisoformat(str(date))
    except ValueError:
        return None
    return stamp if stamp.tzinfo is not None else stamp.replace(tzinfo=_dt.timezone.utc)


def compile_pdf(source: str, /, *, files: dict[str, bytes] | None = None, date=None) -> bytes:
    """Compile Typst ``source`` to PDF bytes; ``files`` (name -> bytes) are readable by name from it.

    Raises
    ------
    ParameterError
        When Typst rejects the source (its message and the offending line are included).
    """
    with tempfile.TemporaryDirectory(prefix="reachlab-typst-") as root:
        for name, data in (files or {}).items():
            (Path(root) / name).write_bytes(data)
        main = Path(root) / "report.typ"
        main.write_text(source, encoding="utf-8")
        try:
            return typst.compile(main, root=root, font_paths=[str(FONT_DIR)], ignore_system_fonts=True,
                                 format="pdf", timestamp=_timestamp(date))
        except typst.TypstError as exc:
            raise ParameterError(f"report source: Typst could not compile it: {exc.message} "
                                 f"({exc.diagnostic.strip()[:500]})") from None
