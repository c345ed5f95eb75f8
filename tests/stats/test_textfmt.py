"""reachlab.stats.textfmt: Markdown/LaTeX formatting, and the synthetic-data statement in both."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from reachlab.errors import ParameterError
from reachlab.stats.textfmt import SYNTHETIC_NOTE, format_cell, latex_escape, to_latex, to_markdown

DF = pd.DataFrame({"strategy": ["min Error", "Experiment"], "high": [172.25, np.nan], "n": [15, 15]})


def test_markdown_synthetic_line_first_and_absent_for_real_data():
    md = to_markdown(DF, caption="Table 3", synthetic=True)
    first, blank, caption = md.splitlines()[:3]
    assert first == f"*{SYNTHETIC_NOTE}.*" and blank == "" and caption == "Table 3"
    real = to_markdown(DF, caption="Table 3")
    assert "SYNTHETIC" not in real and real.startswith("Table 3\n\n| strategy | high | n |")
    assert md.endswith(real), "the mark only adds a line in front"


def test_latex_synthetic_comment_and_caption():
    tex = to_latex(DF, caption="Table 3", label="tab:t3", synthetic=True)
    lines = tex.splitlines()
    assert lines[0] == f"% {SYNTHETIC_NOTE}" and lines[1] == r"\begin{table}[ht]"
    caption = next(ln for ln in lines if ln.startswith(r"\caption{"))
    assert caption == r"\caption{" + latex_escape(f"{SYNTHETIC_NOTE}. Table 3") + "}"
    no_caption = to_latex(DF, synthetic=True)
    assert r"\caption{" + latex_escape(f"{SYNTHETIC_NOTE}.") + "}" in no_caption
    real = to_latex(DF, caption="Table 3")
    assert "SYNTHETIC" not in real and not real.startswith("%") and r"\caption{Table 3}" in real
    assert "172.25" in tex and r"\toprule" in tex


def test_synthetic_flag_must_be_a_bool():
    with pytest.raises(ParameterError, match="synthetic: expected True or False, got 'no'"):
        to_markdown(DF, synthetic="no")
    with pytest.raises(ParameterError, match="synthetic"):
        to_latex(DF, synthetic=1)
    assert to_markdown(DF, synthetic=np.bool_(True)).startswith("*SYNTHETIC DATA")


def test_format_cell():
    fmt = "{:.3g}".format
    assert [format_cell(x, fmt) for x in (None, np.nan, True, 3, 2.34567, "x")] == ["", "", "True", "3", "2.35", "x"]


def test_missing_values_are_empty_cells_in_every_format():
    import math

    import pandas as pd

    from reachlab.stats.textfmt import format_cell, to_latex, to_markdown

    assert format_cell(math.nan, str) == "" and format_cell(None, str) == "" and format_cell(pd.NA, str) == ""
    df = pd.DataFrame({"a": [1.5, math.nan]})
    assert "nan" not in to_markdown(df).lower() and "nan" not in to_latex(df).lower()
