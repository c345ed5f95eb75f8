"""reachlab.report.summary: a first page a reader can stop at (data, ranking, claims, runs, self-checks, links)."""
from __future__ import annotations

import pypdf

from reachlab.report import TABLE_SECTIONS
from reachlab.vocabulary import CORRECTION_LABELS
from tests.report.conftest import DATA
from tests.report.test_build import flat, outline_titles


def test_first_page_holds_the_answers(full_report, tables):
    _, _, texts = full_report
    first = flat(texts[:1])
    assert f"{DATA['subjects']} subjects, {DATA['trials']} trials" in first and DATA["source"] in first
    assert f"open {DATA['viewer']} (beside this report" in first  # the study viewer, named on page 1
    ranking = tables["ranking"]
    pos = [first.index(f"{r.rank} {r.strategy} {r.ns_display}") for r in ranking.itertuples()]
    assert pos == sorted(pos), "strategies listed in rank order"
    assert ranking.attrs["definition"][:60] in first
    own = tables["claims"][tables["claims"]["this_configuration"]]
    for r in own.itertuples():
        mark = "n/a" if r.held is None or str(r.held) == "<NA>" else ("✓ held" if r.held else "✗ not held")
        assert f"{r.claim} {r.statement[:20]}" in first and mark in first, r.claim
    assert "of 2" in first, "held in k of the 2 variants"
    assert "Every simulation converged." in first or "Not converged:" in first
    assert "All 3 self-checks passed" in first
    assert CORRECTION_LABELS["none"] in first


def test_first_page_links_go_to_their_sections(full_report):
    path, _, _ = full_report
    reader = pypdf.PdfReader(path)
    starts = {title: page for title, page in outline_titles(reader)}
    named = reader.named_destinations
    annots = [a.get_object() for a in reader.pages[0].get("/Annots", [])]
    links = [a for a in annots if a["/Subtype"] == "/Link"]
    targets = set()
    for a in links:
        dest = a["/Dest"] if "/Dest" in a else a["/A"]["/D"]
        targets.add(reader.get_destination_page_number(named[str(dest)]))
    text = flat(pypdf.PdfReader(path).pages[0].extract_text().split())
    for section in ("Provenance", "Ranking", TABLE_SECTIONS["claims"], "Diagnostics", "Self-checks"):
        assert starts[section] in targets, section
        assert f"→ {section} (p. {starts[section] + 1})" in text, section


# --- the first page's counts and cut-offs, exactly (no PDF: the Typst text of the two blocks)
def _inputs(**tables):
    import types

    return types.SimpleNamespace(tables=tables, statistics={"alpha": 0.05, "correction": "holm"})


def test_variants_where_a_claim_held_count_only_those_that_held():
    import pandas as pd

    from reachlab.report.summary import _claims

    df = pd.DataFrame({"claim": ["C1", "C1", "C2", "C2", "C3", "C3"], "statement": ["a", "a", "b", "b", "c", "c"],
                       "this_configuration": [True, False] * 3, "held": [True, False, False, False, True, None],
                       "formulation": ["paper", "constrained"] * 3, "target_plane": ["protocol"] * 6})
    text = _claims(_inputs(claims=df))
    assert '"C1", "a", "✓ held", "1 of 2"' in text and '"C2", "b", "✗ not held", "0 of 2"' in text
    assert '"C3", "c", "✓ held", "1 of 2"' in text   # an unevaluated variant (None) is not a held one


def test_not_converged_runs_are_listed_up_to_the_limit_then_counted():
    import pandas as pd

    from reachlab.report.summary import MAX_LISTED, _runs

    def diag(n):
        return pd.DataFrame({"check": ["not_converged"] * n, "cost": ["error"] * n, "target": ["high"] * n,
                             "message": [f"m{k}" for k in range(n)]})

    exactly = _runs(_inputs(diagnostics=diag(MAX_LISTED)))
    assert exactly.count("Not converged:") == MAX_LISTED and "more not-converged" not in exactly
    more = _runs(_inputs(diagnostics=diag(MAX_LISTED + 2)))
    assert more.count("Not converged:") == MAX_LISTED and "… and 2 more not-converged runs" in more
    assert "Every simulation converged." in _runs(_inputs(diagnostics=diag(0)))
