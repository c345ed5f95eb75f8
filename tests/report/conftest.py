"""Report fixtures: the synthetic study, paper-style tables from its metrics, a built report."""
from __future__ import annotations

import pandas as pd
import pypdf
import pytest

from reachlab.report import ReportInputs, build_report, make_provenance
from reachlab.stats import compare_to_reference, diagnostics_table, paper_claims, ranking_table, table2, table3, table4
from reachlab.vocabulary import TARGETS

CONFIG = {"subject": {"mass_kg": 68.59, "height_m": 1.6912, "sex": "mixed"},
          "filter": {"window_s": 0.05, "polyorder": 3}, "costs": ["error", "power", "com", "power+com"],
          "lambda0": {"power": 0.001, "com": 10.0}, "optimizer": {"method": "SLSQP", "ftol": 1e-8},
          "polynomial_order": 6}
DATA = {"source": "synthetic trials (test cohort)", "subjects": 3, "trials": 27, "targets": list(TARGETS),
        "viewer": "viewer.html"}
CHECKS = {"energy_balance_residual": (1.2e-9, 1e-6, True), "jacobian_check": (3.0e-7, 1e-5, True),
          "joint_range": (0.0, 0.0, True)}


@pytest.fixture(scope="session")
def tables(study_bundle):
    """Tables 2–4, ranking and diagnostics from the synthetic metrics vs the paper's reference."""
    _, metrics = study_bundle
    comp = compare_to_reference(metrics, "paper")
    return dict(table2=table2(metrics), table3=table3(comp), table4=table4(comp),
                ranking=ranking_table(comp), diagnostics=diagnostics_table(metrics), claims=claims(metrics, comp),
                _comparisons=comp)


def claims(metrics, comp):
    """The claims of the metrics under two variants: as computed, and with every claim flipped."""
    own = paper_claims(metrics, comp, None).assign(formulation="paper", target_plane="protocol",
                                                   this_configuration=True, why_not="")
    other = own.assign(formulation="constrained", this_configuration=False, held=~own["held"],
                       why_not="flipped for the test")
    out = pd.concat([own, other], ignore_index=True)
    out.attrs["caption"] = "Reproduction of the paper: its checkable claims (α = 0.05, correction: none)."
    return out


def make_inputs(tables, study=None, *, synthetic=False, paper=False, **kw):
    prov = make_provenance(CONFIG, synthetic_data=synthetic, reference_is_paper_summary=paper,
                           date="2024-01-02T03:04:05+00:00")
    comp = tables.get("_comparisons")
    stats = kw.pop("statistics", None) or ({"alpha": float(comp["alpha"].iloc[0]),
                                            "correction": str(comp["correction"].iloc[0])} if comp is not None else None)
    tables = {k: v for k, v in tables.items() if not k.startswith("_")}
    return ReportInputs(prov, tables=tables, study=study, self_checks=kw.pop("self_checks", CHECKS),
                        statistics=stats, data=kw.pop("data", DATA), **kw)


def pdf_texts(path) -> list[str]:
    return [p.extract_text() for p in pypdf.PdfReader(path).pages]


@pytest.fixture(scope="session")
def full_report(tmp_path_factory, tables, study_bundle):
    """(path, inputs, page texts) of a full report with figures, synthetic-data flag set."""
    inputs = make_inputs(tables, study_bundle[0], synthetic=True, paper=True)
    path = build_report(inputs, tmp_path_factory.mktemp("report") / "sub" / "reachlab-report.pdf")
    return path, inputs, pdf_texts(path)
