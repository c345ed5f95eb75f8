"""reachlab.report.captions: numbering and α/correction in every caption."""
from __future__ import annotations

from reachlab.report.captions import Numbering, statistics_text, table_caption


def test_numbering_keeps_paper_numbers():
    n = Numbering()
    assert [n.table(k) for k in ("claims", "table2", "ranking", "table1", "x")] == ["5", "2", "6", "1", "7"]


def test_captions_state_alpha_and_correction():
    st = {"alpha": 0.01, "correction": "holm"}
    t3 = table_caption("table3", "Table 3 - Final COM (mm): sim vs exp; * p < alpha, ns not significant.", st)
    assert t3.startswith("Final COM (mm): sim vs exp.") and "* p < α = 0.01" in t3 and "Holm–Bonferroni" in t3
    t2 = table_caption("table2", "Table 2 - Costs.", st, constant=(("Formulation", "paper"),))
    assert t2.startswith("Costs. All rows: formulation paper.") and "No significance tests" in t2
    cl = table_caption("claims", "Claims (α = 0.05, correction: none).", st)
    assert "0.05" not in cl and "α = 0.01" in cl
    assert statistics_text({"alpha": None, "correction": None}) == \
        "α not recorded, multiple-comparison correction: not recorded"
