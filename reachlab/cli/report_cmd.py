"""``reachlab report``: Figures 2–6 and one PDF from the saved comparison."""
from __future__ import annotations

from pathlib import Path

import typer
from rich.markup import escape

from reachlab.cli.common import console, jobs_option, status, user_errors
from reachlab.study.workspace import FIGURES_DIR, REPORTS_DIR, TABLES_DIR  # light: names only


def command(
    reports: Path = typer.Option(REPORTS_DIR, "--reports", help="Where 'reachlab compare' wrote its outputs."),
    processed: Path = typer.Option(None, "--processed", help="Ingest output for the experimental curves "
                                   "(default: the comparison's reference directory, if any)."),
    out: Path = typer.Option(None, "--out", help="PDF path (default REPORTS/reachlab-report.pdf)."),
    sim_dir: Path = typer.Option(None, "--sim-dir", help="Simulation folder (default: the one 'reachlab compare' "
                                 "recorded, else REPORTS/simulations)."),
    jobs: int = jobs_option(1, "Worker processes drawing the figures."),
):
    """Build the figures (REPORTS/figures, PDF + PNG) and the PDF report of the last comparison."""
    from reachlab.io.atomic import check_writable
    from reachlab.study.publish import build_study_report

    check_writable(reports if out is None else out.parent)
    with user_errors():
        with status("building figures and report …"):
            path = build_study_report(reports, processed_dir=processed, out=out, sim_dir=sim_dir, jobs=jobs)
    console.print(f"report: {escape(str(path))}")
    console.print(f"figures: {escape(str(reports / FIGURES_DIR))}  tables: {escape(str(reports / TABLES_DIR))}")
