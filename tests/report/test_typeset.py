"""reachlab.report.typeset: data text enters Typst as string literals (any character survives), labels, errors."""
from __future__ import annotations

import io
import re

import pypdf
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachlab.errors import ReachlabError
from reachlab.report.cells import DisplayTable
from reachlab.report.typeset import compile_pdf, label, preamble, s, table_markup

def _covered() -> frozenset:
    """Code points the report's fonts have real glyphs for.  Others print with LastResort's one glyph per
    Unicode block, which a PDF text extractor cannot tell apart (found by hypothesis: U+10C80 read back
    as U+10CC1) — a limit of the fonts and the extraction, not of the escaping this test checks."""
    from fontTools.ttLib import TTFont

    from reachlab.report.typeset import FONT_DIR

    fonts = [f for f in FONT_DIR.glob("*.ttf") if not f.name.startswith("LastResort")]
    return frozenset().union(*(TTFont(f, lazy=True).getBestCmap() for f in fonts))


COVERED = _covered()
PRINTABLE = st.text(st.characters(whitelist_categories=("Lu", "Ll", "Nd", "Po", "Ps", "Pe", "Sm", "Sc", "Pd"))
                    .filter(lambda c: ord(c) in COVERED), min_size=1, max_size=30).filter(lambda t: t.strip())


def _text(pdf: bytes) -> str:
    return re.sub(r"\s+", "", pypdf.PdfReader(io.BytesIO(pdf)).pages[0].extract_text())


@settings(max_examples=15, deadline=None)
@given(PRINTABLE)
def test_any_text_is_printed_verbatim(text):
    markup = "#(" + s(text) + ")\n\n#" + s(f"*_#$@<{text}>[]\\\"") + "\n"
    got = _text(compile_pdf(markup))
    assert got == re.sub(r"\s+", "", text + f"*_#$@<{text}>[]\\\"")


def test_table_markup_and_labels():
    table = DisplayTable(("A (J²)", "B"), (("1.5", "✓"), ("2", "✗")), (True, False))
    pdf = compile_pdf(preamble(title="t", footer="f", alert="") +
                      table_markup(table, caption='Cap "quoted" #1', number="7", key="x y"))
    text = pypdf.PdfReader(io.BytesIO(pdf)).pages[0].extract_text()
    assert 'Table 7. Cap "quoted" #1' in text and "A (J²) B" in text and "1.5 ✓" in text
    assert label("Adaptive weights (λ₀)") == "<adaptive-weights>" and label("Table 2") == "<table-2>"


def test_bad_source_is_a_reachlab_error():
    with pytest.raises(ReachlabError, match="Typst could not compile"):
        compile_pdf("#let x = (\n")
