"""``reachlab plot``: the quality page of one or more ingested trials (PDF/PNG)."""
from __future__ import annotations

from pathlib import Path

import typer
from rich.markup import escape

from reachlab.cli.common import console, err_console, split_values, user_errors
from reachlab.study.workspace import PROCESSED_DIR  # light: names only


def command(
    trial: list[str] = typer.Argument(..., help="Trial id(s) of the processed folder (e.g. S01_high_1), or 'all'."),
    processed: Path = typer.Option(PROCESSED_DIR, "--processed", help="Ingest output directory."),
    raw: Path = typer.Option(None, "--raw", help="The ingest's input directory (subjects.csv, plate files): draws "
                             "the ankle moment bottom-up (plates) vs top-down; without it that panel is left out."),
    out: Path = typer.Option(None, "--out", help="Output directory (default PROCESSED/plots)."),
    fmt: str = typer.Option("pdf", "--format", help="pdf, png or both (pdf,png)."),
):
    """Per-trial quality page: angles, moments, hand speed with onset/contact, plate moments, warnings."""
    from reachlab.study.trial_plots import write_trial_plots

    with user_errors():
        ids = None if [t.lower() for t in trial] == ["all"] else split_values(trial)
        formats = tuple(split_values([fmt]))
        report = write_trial_plots(processed, raw_dir=raw, trial_ids=ids, out_dir=out, formats=formats)
    for trial_id, paths in report.written.items():
        console.print(f"{escape(trial_id)}: {escape(', '.join(str(p) for p in paths.values()))}")
    for trial_id, reason in report.failed:
        err_console.print(f"FAILED {escape(trial_id)}: {escape(reason)}")
    raise typer.Exit(1 if report.failed else 0)
