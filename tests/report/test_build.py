"""reachlab.report.build: the typeset PDF (outline, fonts, captions, table numbers = CSVs, vector figures,
notices, atomic write)."""
from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pypdf
import pytest

from reachlab.body.joints import joint_table
from reachlab.errors import ReachlabError
from reachlab.report import (
    OPTIONAL_TABLE_SECTIONS,
    PAPER_REFERENCE_NOTICE,
    SECTIONS,
    SYNTHETIC_NOTICE,
    build_report,
    parse_number,
    report_source,
)
from reachlab.stats import write_table
from reachlab.vocabulary import COLUMN_LABELS, STRATEGY_LABELS, TARGETS
from tests.report.conftest import make_inputs, pdf_texts


def outline_titles(reader) -> list[tuple[str, int]]:
    """(title, 0-based page) of every outline entry, nested ones included."""
    out = []

    def walk(items):
        for it in items:
            if isinstance(it, list):
                walk(it)
            else:
                out.append((it.title, reader.get_destination_page_number(it)))
    walk(reader.outline)
    return out


def flat(texts) -> str:
    return re.sub(r"\s+", " ", " ".join(texts))


def test_outline_has_every_section_on_its_page(full_report):
    path, _, texts = full_report
    reader = pypdf.PdfReader(path)
    entries = outline_titles(reader)
    titles = [t for t, _ in entries]
    for section in SECTIONS:
        assert any(t == section or t.startswith(section + ":") for t in titles), (section, titles)
    for title, page in entries:
        first_line = title.split(":")[0]
        assert first_line in texts[page], (title, page)
    assert len(reader.pages) == len(texts) <= 16, "tables flow: no page per table"


def test_text_fonts_are_proportional_truetype(full_report):
    path, _, texts = full_report
    reader = pypdf.PdfReader(path)
    table_pages = [k for k, t in enumerate(texts) if re.search(r"Table S?\d+\. ", t)]
    assert len(table_pages) >= 4
    for k in table_pages:
        fonts = {f.get_object()["/BaseFont"]: f.get_object()["/Subtype"]
                 for f in reader.pages[k]["/Resources"]["/Font"].values()}
        assert fonts and not [f for f in fonts if "Mono" in f], (k, fonts)
        assert any("DejaVuSans" in f for f in fonts) and "/Type3" not in fonts.values()


def test_every_table_caption_states_alpha_and_correction(full_report):
    _, inputs, texts = full_report
    source = report_source(inputs).text
    captions = re.findall(r'#figure\(kind: table, supplement: \[Table\], numbering: _ => "(\w+)", caption: "((?:[^"\\]|'
                          r'\\.)*)"', source)
    assert len(captions) >= 8
    for number, caption in captions:
        assert "α = 0.05" in caption and "correction: none" in caption, (number, caption)
    text = flat(texts)
    numbers = [n for n, _ in captions]
    assert len(set(numbers)) == len(numbers) and {"1", "2", "3", "4", "S1", "S2"} <= set(numbers)
    for n in numbers:
        assert f"Table {n}. " in text, n
    assert text.count("α = 0.05") >= len(captions)
    assert "* p < α = 0.05" in text and "† not converged" in text


def _csv(tables, name, tmp_path):
    paths = write_table(tables[name], tmp_path, name)
    return pd.read_csv(paths["csv"], keep_default_na=False, na_values=[""], comment="#")


def test_table3_and_table4_numbers_match_csv(full_report, tables, tmp_path):
    text = flat(full_report[2])
    for name, digits in (("table3", 1), ("table4", 2)):
        back = _csv(tables, name, tmp_path)
        for _, row in back.iterrows():
            for target in TARGETS:
                assert row[f"{target}_display"] in text, (name, row[f"{target}_display"])
                assert f"{float(row[target]):.{digits}f}" in text
                if np.isfinite(row[f"{target}_sem"]):
                    assert f"{row[target]:.{digits}f}±{row[f'{target}_sem']:.{digits}f}" in text


def test_table2_numbers_read_back_equal_the_csv(full_report, tables, tmp_path):
    """Every Table 2 row, found in the PDF by its target and strategy, holds the CSV's numbers (4 digits)."""
    text = flat(full_report[2])
    back = _csv(tables, "table2", tmp_path)
    numeric = ["total_power_sq_J2", "final_com_sq_m2", "cpu_s", "iterations", "final_error_mm"]
    assert COLUMN_LABELS["total_power_sq_J2"] in text and "total_power_sq_J2" not in text
    number = r"(-?[\d.]+(?:×10[⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+)?)"
    for _, row in back.iterrows():
        lead = f"{row['target'].capitalize()} {STRATEGY_LABELS.get(row['cost'], row['cost'])} "
        found = re.search(re.escape(lead) + r"\s".join([number] * len(numeric)) + r"\s([✓✗])", text)
        assert found, lead
        got = [parse_number(g) for g in found.groups()[:-1]]
        np.testing.assert_allclose(got, row[numeric].astype(float).to_numpy(), rtol=5e-4)
        assert found.groups()[-1] == ("✓" if str(row["converged"]).lower() == "true" else "✗")
    assert "True" not in text and "False" not in text


def test_table1_in_degrees_and_paper_units(full_report):
    _, _, texts = full_report
    t1 = flat(t for t in texts if "Table 1. " in t or "l_wrist_rot" in t)
    jt = joint_table()
    assert "141.2" in t1 and "-121.3" in t1 and "0.1571" in t1 and "0.0122" in t1
    assert "K (N·m/deg)" in t1 and len(jt) == 36
    assert all(d in t1 for d in jt["dof"])


def test_figures_are_embedded_as_vectors(full_report):
    path, _, texts = full_report
    reader = pypdf.PdfReader(path)
    for k in range(2, 7):
        page = next(i for i, t in enumerate(texts) if t.lstrip().startswith(f"Figure {k}:"))
        assert f"Figure {k}. " in texts[page]
        xobjects = [x.get_object() for x in reader.pages[page]["/Resources"]["/XObject"].values()]
        assert xobjects and all(x["/Subtype"] == "/Form" for x in xobjects), k
        box = reader.pages[page].mediabox
        assert float(box.height) > float(box.width), "portrait A4"


def test_notices_only_when_flagged(full_report, tmp_path, tables):
    _, inputs, flagged = full_report
    assert inputs.synthetic_data and inputs.reference_is_paper_summary
    first = flat(flagged[:1])
    for notice in (SYNTHETIC_NOTICE, PAPER_REFERENCE_NOTICE):
        assert notice in first
    assert all("SYNTHETIC DATA" in t and "REFERENCE = PAPER SUMMARY" in t for t in flagged), "alert on every page"
    plain = flat(pdf_texts(build_report(make_inputs(tables), tmp_path / "plain.pdf")))
    assert "SYNTHETIC DATA" not in plain and "PAPER SUMMARY" not in plain
    assert "No study curves were provided" in plain


def test_long_table_flows_with_repeated_header_and_failed_checks_are_loud(tmp_path, tables):
    diag = pd.concat([tables["diagnostics"]] * 8, ignore_index=True)
    diag.attrs.update(tables["diagnostics"].attrs)
    checks = {"energy_balance_residual": (0.2, 1e-6, False), "jacobian_check": (1e-9, 1e-6, True)}
    inputs = make_inputs({**tables, "diagnostics": diag}, self_checks=checks)
    texts = pdf_texts(build_report(inputs, tmp_path / "long.pdf"))
    pages = [t for t in texts if "Message" in t and "Check Target" in t]
    assert len(pages) >= 2, "diagnostics flow over pages, header on each"
    assert "1 of 2 self-checks FAILED: energy_balance_residual" in flat(texts)
    assert "energy_balance_residual = 0.2 (threshold 1×10⁻⁶)" in flat(texts[:1])


def test_optional_tables_get_their_section_and_numbers(tmp_path, tables):
    extra = tables["table2"].head(3).copy()
    extra.attrs["caption"] = "Lambda zero test table."
    inputs = make_inputs({**tables, "lambda0": extra})
    path = build_report(inputs, tmp_path / "opt.pdf")
    titles = [t for t, _ in outline_titles(pypdf.PdfReader(path))]
    assert OPTIONAL_TABLE_SECTIONS["lambda0"] in titles
    assert re.search(r"Table \d+\. Lambda zero test table\.", flat(pdf_texts(path)))


def test_failed_build_leaves_no_file(tmp_path, tables):
    def broken(fig):
        raise ReachlabError("figure data missing column 'x'")

    inputs = make_inputs(tables, figures={"figure3": broken})
    out = tmp_path / "r.pdf"
    with pytest.raises(ReachlabError, match="column 'x'"):
        build_report(inputs, out)
    assert not out.exists() and list(tmp_path.iterdir()) == []
