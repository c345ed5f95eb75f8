"""Report fixtures: the synthetic study, paper-style tables from its metrics, a built report."""
from __future__ import annotations

import pypdf
import pytest

from reachlab.report import ReportInputs, build_report, make_provenance
from reachlab.stats import compare_to_reference, diagnostics_table, ranking_table, table2, table3, table4

CONFIG = {"subject": {"mass_kg": 68.59, "height_m": 1.6912, "sex": "mixed"},
          "filter": {"window_s": 0.05, "polyorder": 3}, "costs": ["error", "power", "com", "power+com"],
          "lambda0": {"power": 0.001, "com": 10.0}, "optimizer": {"method": "SLSQP", "ftol": 1e-8},
          "polynomial_order": 6}
CHECKS = {"energy_balance_residual": (1.2e-9, 1e-6, True), "jacobian_check": (3.0e-7, 1e-5, True),
          "joint_range": (0.0, 0.0, True)}


@pytest.fixture(scope="session")
def tables(study_bundle):
    """Tables 2–4, ranking and diagnostics from the synthetic metrics vs the paper's reference."""
    _, metrics = study_bundle
    comp = compare_to_reference(metrics, "paper")
    return dict(table2=table2(metrics), table3=table3(metrics, comp), table4=table4(metrics, comp),
                ranking=ranking_table(comp), diagnostics=diagnostics_table(metrics))


def make_inputs(tables, study=None, *, synthetic=False, paper=False, **kw):
    prov = make_provenance(CONFIG, synthetic_data=synthetic, reference_is_paper_summary=paper,
                           date="2024-01-02T03:04:05+00:00")
    return ReportInputs(prov, tables=tables, study=study, self_checks=kw.pop("self_checks", CHECKS), **kw)


def pdf_texts(path) -> list[str]:
    return [p.extract_text() for p in pypdf.PdfReader(path).pages]


@pytest.fixture(scope="session")
def full_report(tmp_path_factory, tables, study_bundle):
    """(path, inputs, page texts) of a full report with figures, synthetic-data flag set."""
    inputs = make_inputs(tables, study_bundle[0], synthetic=True, paper=True)
    path = build_report(inputs, tmp_path_factory.mktemp("report") / "sub" / "reachlab-report.pdf")
    return path, inputs, pdf_texts(path)
