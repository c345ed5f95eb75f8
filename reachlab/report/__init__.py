"""The single-PDF report (matplotlib ``PdfPages``, real text, no LaTeX).

Usage::

    from reachlab.report import ReportInputs, build_report, make_provenance
    prov = make_provenance(config, inputs={"metrics": "out/metrics.csv"}, synthetic_data=True)
    inputs = ReportInputs(prov, tables={"table2": t2, "table3": t3, "table4": t4, "ranking": rk,
                                        "diagnostics": dg}, study=study,
                          self_checks={"energy_balance": (1e-9, 1e-6, True)})
    build_report(inputs, "reports/reachlab-report.pdf")

Units
-----
Tables as built by :mod:`reachlab.stats.tables`; Table 1 in deg, N·m/deg, N·m·s/deg.
"""
from reachlab.report.build import (
                    DEFAULT_PATH,
                    PAPER_REFERENCE_NOTICE,
                    SYNTHETIC_NOTICE,
                    build_report,
                    plan_report,
                    table1_frame,
)
from reachlab.report.inputs import FIGURE_SECTIONS, OPTIONAL_TABLE_SECTIONS, SECTIONS, TABLE_SECTIONS, ReportInputs
from reachlab.report.methods import methods_blocks
from reachlab.report.provenance import file_sha256, make_provenance, package_versions

__all__ = [
    "ReportInputs", "build_report", "plan_report", "make_provenance", "package_versions", "file_sha256",
    "methods_blocks", "table1_frame", "SECTIONS", "TABLE_SECTIONS", "OPTIONAL_TABLE_SECTIONS", "FIGURE_SECTIONS", "DEFAULT_PATH",
    "SYNTHETIC_NOTICE", "PAPER_REFERENCE_NOTICE",
]
