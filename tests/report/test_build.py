"""reachlab.report.build: the PDF report (sections and pages, real text, table numbers, notices, atomic
write)."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pypdf
import pytest

from reachlab.body.joints import joint_table
from reachlab.errors import ReachlabError
from reachlab.report import PAPER_REFERENCE_NOTICE, SECTIONS, SYNTHETIC_NOTICE, build_report, plan_report
from reachlab.stats import write_table
from tests.report.conftest import make_inputs, pdf_texts

SINGLE_PAGE = ("Methods", "Table 1", "Table 2", "Table 3", "Table 4", "Ranking", "Figure 2", "Figure 3",
               "Figure 4", "Figure 5", "Figure 6", "Self-checks")


def _collapse(sections):
    return [s for i, s in enumerate(sections) if i == 0 or sections[i - 1] != s]


def test_sections_pages_and_headings(full_report):
    path, inputs, texts = full_report
    pages = plan_report(inputs)
    assert len(texts) == len(pages) == len(pypdf.PdfReader(path).pages)
    sections = [p.section for p in pages]
    assert _collapse(sections) == list(SECTIONS)
    for s in SINGLE_PAGE:
        assert sections.count(s) == 1, s
    assert sections.count("Provenance") in (1, 2) and sections.count("Diagnostics") in (1, 2)
    assert len(texts) <= 16
    for k, (page, text) in enumerate(zip(pages, texts), start=1):
        assert page.heading in text, (k, page.heading)
        assert f"page {k} of {len(texts)}" in text
    for k in range(2, 7):
        assert any(t.count(f"Figure {k} - ") for t in texts), k
    assert texts[0].lstrip().startswith("Provenance")
    # the contents list gives each section's first page
    first = {s: sections.index(s) + 1 for s in SECTIONS}
    assert f"{'Self-checks':<28}{first['Self-checks']:>5}" in texts[0]


def test_text_is_truetype_not_type3(full_report):
    path, _, _ = full_report
    reader = pypdf.PdfReader(path)
    subtypes = set()
    for page in reader.pages:
        fonts = page["/Resources"].get("/Font", {})
        for ref in fonts.values():
            subtypes.add(ref.get_object()["/Subtype"])
    assert subtypes and "/Type3" not in subtypes, subtypes


def test_table3_and_table4_numbers_match_csv(full_report, tables, tmp_path):
    _, _, texts = full_report
    text = "\n".join(texts)
    for name, digits in (("table3", 1), ("table4", 2)):
        paths = write_table(tables[name], tmp_path, name)
        back = pd.read_csv(paths["csv"], keep_default_na=False, na_values=[""])
        found = 0
        for _, row in back.iterrows():
            for target in ("high", "middle", "low"):
                display = row[f"{target}_display"]
                assert display in text, (name, display)
                value = float(row[target])
                assert f"{value:.{digits}f}" in text, (name, target, value)
                if np.isfinite(row[f"{target}_sem"]):
                    assert f"{value:.{digits}f}±{row[f'{target}_sem']:.{digits}f}" in text
                found += 1
        assert found == 3 * len(back) > 0


def test_table1_in_degrees_and_paper_units(full_report):
    _, _, texts = full_report
    t1 = next(t for t in texts if t.lstrip().startswith("Table 1"))
    jt = joint_table()
    assert "141.2" in t1 and "-121.3" in t1 and "0.1571" in t1 and "0.0122" in t1
    assert "N·m/deg" in t1 and len(jt) == 36
    assert all(d in t1 for d in jt["dof"])


def test_notices_only_when_flagged(full_report, tmp_path, tables):
    _, inputs, flagged = full_report
    assert inputs.synthetic_data and inputs.reference_is_paper_summary
    title_page = flagged[0].replace("\n", " ")
    for notice in (SYNTHETIC_NOTICE, PAPER_REFERENCE_NOTICE):
        assert notice.split(":")[0] + ":" in title_page
    assert all("SYNTHETIC DATA" in t and "REFERENCE = PAPER SUMMARY" in t for t in flagged), "alert on every page"
    plain = "".join(pdf_texts(build_report(make_inputs(tables), tmp_path / "plain.pdf")))
    assert "SYNTHETIC DATA" not in plain and "PAPER SUMMARY" not in plain
    assert "No study curves were provided" in plain


def test_long_table_paginates_and_failed_checks_are_loud(tmp_path, tables):
    diag = pd.concat([tables["diagnostics"]] * 6, ignore_index=True)
    diag.attrs.update(tables["diagnostics"].attrs)
    checks = {"energy_balance_residual": (0.2, 1e-6, False), "jacobian_check": (1e-9, 1e-6, True)}
    inputs = make_inputs({**tables, "diagnostics": diag}, self_checks=checks)
    texts = pdf_texts(build_report(inputs, tmp_path / "long.pdf"))
    diag_pages = [t for t in texts if "Diagnostics" in t.split("\n")[0]]
    assert len(diag_pages) >= 3 and sum("Diagnostics (continued)" in t for t in diag_pages) == len(diag_pages) - 1
    assert all("message" in t for t in diag_pages), "header repeats on every page"
    assert "".join(texts).count("Table 4 power+com low total_energy_J") == 6
    assert "1 of 2 self-checks FAILED: energy_balance_residual" in "".join(texts)
    assert "Self-checks: 1 of 2 FAILED" in texts[0]


def test_failed_build_leaves_no_file(tmp_path, tables):
    def broken(fig):
        raise ReachlabError("figure data missing column 'x'")

    inputs = make_inputs(tables, figures={"figure3": broken})
    out = tmp_path / "r.pdf"
    with pytest.raises(ReachlabError, match="column 'x'"):
        build_report(inputs, out)
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_figure5_page_is_portrait(full_report):
    """Figure 5's panel grid (a row per target) is tall: drawn on a portrait page."""
    path, inputs, _ = full_report
    pages = plan_report(inputs)
    k = next(i for i, p in enumerate(pages) if p.section == "Figure 5")
    assert not pages[k].landscape
    box = pypdf.PdfReader(path).pages[k].mediabox
    assert float(box.height) > float(box.width)
