"""reachlab.report.fit_section: the section "Which cost explains the data" — present with a fit, absent without;
figures embedded as vectors; table numbers equal the CSVs; the page-1 line."""
from __future__ import annotations

import re

import numpy as np
import pypdf
import pytest

from reachlab.report import FIT_SECTION, build_report
from reachlab.report.fit_section import beats_best_single, fit_summary_line, mean_weights
from reachlab.stats import write_table
from reachlab.stats.tables import read_table_csv
from tests.figures.fit_frames import fit_frame, tables, truth_frame
from tests.report.conftest import make_inputs, pdf_texts
from tests.report.test_build import flat, outline_titles


def fit_inputs(*, subjects=10, fitted_gain=0.8, **kw):
    fit = fit_frame(subjects=subjects, fitted_gain=fitted_gain)
    t = tables(fit)
    t["fit_heldout"].attrs.update(alpha=0.05, correction="holm")
    return fit, t, make_inputs({"fit_summary": t["fit_summary"], "fit_heldout": t["fit_heldout"]}, fit=fit, **kw)


@pytest.fixture(scope="module")
def fit_report(tmp_path_factory):
    fit, t, inputs = fit_inputs(fit_truth=None, synthetic=True)
    inputs = make_inputs(dict(inputs.tables), fit=fit, synthetic=True,
                         fit_truth=truth_frame(fit, {"power": 0.5, "com": 0.3, "torque_change": 0.2}))
    path = build_report(inputs, tmp_path_factory.mktemp("fit") / "report.pdf")
    return path, fit, t, pdf_texts(path)


def test_section_and_figures_in_the_outline_and_embedded_as_vectors(fit_report):
    path, _, _, texts = fit_report
    reader = pypdf.PdfReader(path)
    entries = outline_titles(reader)
    titles = [t for t, _ in entries]
    assert FIT_SECTION in titles
    assert "Figure 7: Fitted cost weights" in titles and "Figure 8: Held-out error by strategy" in titles
    assert {"Fitted weights per target", "Held-out tests"} <= set(titles)
    for title, page in entries:
        assert title.split(":")[0] in texts[page], (title, page)
    for k in (7, 8):
        page = next(i for i, t in enumerate(texts) if f"Figure {k}. " in t)
        xobjects = [x.get_object() for x in reader.pages[page]["/Resources"]["/XObject"].values()]
        assert xobjects and all(x["/Subtype"] == "/Form" for x in xobjects), k
    text = flat(texts)
    assert "true weights" in text and "SYNTHETIC DATA: generated trials" in text


def test_table_numbers_equal_the_csvs(fit_report, tmp_path):
    _, _, t, texts = fit_report
    text = flat(texts)
    summary = read_table_csv(write_table(t["fit_summary"], tmp_path, "fit_summary")["csv"])
    cells = [c for c in summary.columns if c.endswith("_display")]
    assert len(cells) == 4
    for _, row in summary.iterrows():
        assert re.search(rf"{row['target'].capitalize()} {row['n']} " + " ".join(re.escape(row[c]) for c in cells),
                         text), row["target"]
    held = read_table_csv(write_table(t["fit_heldout"], tmp_path, "fit_heldout")["csv"])
    best = held[(held["comparator"] == "best_single") & (held["scheme"] == "target") & (held["target"] == "high")]
    row = best.iloc[0]
    found = re.search(r"leave-one-target-out High best single \(([^)]*)\) (\d+) ([-\d.]+) ([-\d.]+) ([-\d.]+) "
                      r"([-\d.]+) ([-\d.×⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+)", text)
    assert found, "the best-single row of the high target"
    assert int(found.group(2)) == row["n"]
    np.testing.assert_allclose([float(found.group(k)) for k in (3, 4, 5, 6)],
                               row[["mean_fitted", "mean_comparator", "mean_diff", "t"]].astype(float), rtol=5e-4)
    assert re.search(r"Table \d+\. Held-out discrepancy D .* α = 0\.05, multiple-comparison correction: "
                     r"Holm–Bonferroni, over the whole table\.", text)
    assert re.search(r"Table \d+\. Fitted weights across subjects per target", text)


def test_first_page_line_states_mean_weights_and_k_of_3(fit_report):
    _, fit, t, texts = fit_report
    first = flat(texts[:1])
    means = fit.groupby("target")[["w_power", "w_com"]].mean()
    assert f"high: Power {means.loc['high', 'w_power']:.2f}, Final COM {means.loc['high', 'w_com']:.2f}" in first
    held = t["fit_heldout"]
    best = held[(held["comparator"] == "best_single") & (held["scheme"] == "target") & (held["target"] != "all")]
    k = int(((best["p_adj"] < 0.05) & (best["mean_diff"] < 0)).sum())
    assert k > 0
    assert f"fitted mix predicts better than the best single cost at {k} of 3 targets" in first
    assert re.search(r"Holm-\s?corrected", first) and FIT_SECTION in first


def test_fitted_mix_worse_counts_zero_and_no_tests_said_so():
    fit, t, inputs = fit_inputs(fitted_gain=3.0)  # the fitted mix predicts worse everywhere
    assert beats_best_single(fit, t["fit_heldout"], alpha=0.05)[:2] == (0, 3)
    assert "at 0 of 3 targets" in fit_summary_line(inputs)
    bare = make_inputs({}, fit=fit)
    assert "no held-out tests were provided" in fit_summary_line(bare)
    w = mean_weights(fit)
    assert list(w) == ["high", "middle", "low"]
    np.testing.assert_allclose([sum(v.values()) for v in w.values()], 1.0)


def test_no_fit_no_section(tmp_path):
    path = build_report(make_inputs({}), tmp_path / "plain.pdf")
    titles = [t for t, _ in outline_titles(pypdf.PdfReader(path))]
    text = flat(pdf_texts(path))
    assert FIT_SECTION not in titles and FIT_SECTION not in text and "Figure 7" not in text


def test_failures_text_lists_each_unconverged_fit_with_why():
    from reachlab.report.fit_section import failures_text

    fit = fit_frame(subjects=2)
    assert failures_text(fit) == "All 6 fits converged (projected hypergradient within tolerance, no better single term)."
    fit.loc[1, ["converged", "quality"]] = [False, "D 5.8× the median of the comparable units"]
    fit.loc[5, "error"] = "fit: no trials"  # a failed row is listed as FAILED elsewhere, not here
    fit.loc[5, "converged"] = False
    text = failures_text(fit)
    assert text.startswith("Not converged (1 of 5 fits;") and "S01 middle: D 5.8× the median" in text
