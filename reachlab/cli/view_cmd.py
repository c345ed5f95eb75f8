"""``reachlab view``: a self-contained HTML viewer of a processed, simulations, comparison or fit folder."""
from __future__ import annotations

import webbrowser
from pathlib import Path

import typer
from rich.markup import escape

from reachlab.cli.common import console, flag_option, status, user_errors


def command(
    path: Path = typer.Argument(..., help="A processed folder, a simulations folder, a comparison's reports "
                                "folder (or its workspace) or a fit folder."),
    out: Path = typer.Option(None, "--out", help="HTML file to write (default PATH/viewer.html)."),
    open_file: bool = flag_option(True, "open", "Open the file in the default web browser (--no-open: write it only)."),
    processed: Path = typer.Option(None, "--processed", help="Processed folder whose trials to show (default: the "
                                   "comparison's reference; required for a fit folder)."),
    subjects: Path = typer.Option(None, "--subjects", help="subjects.csv for the trials' bodies (their targets; "
                                  "default: one found in ../raw/ beside the processed folder, else each trial's "
                                  "standing stature)."),
):
    """Write one HTML file (no server, no internet) that animates the body with its curves, and open it."""
    from reachlab.study.fit_subjects import FIT_FILE, read_fit_table
    from reachlab.viewer import build_viewer

    with user_errors():
        fit_table = read_fit_table(path / FIT_FILE) if (path / FIT_FILE).is_file() else None
        target = out if out is not None else path / "viewer.html"
        with status("building the viewer …"):
            written = build_viewer(path, target, processed=processed, subjects_csv=subjects, fit_table=fit_table,
                                   fit_file=FIT_FILE)
    size_mb = written.stat().st_size / 1e6
    console.print(f"viewer: {escape(str(written))} ({size_mb:.1f} MB)")
    if open_file:
        webbrowser.open(written.resolve().as_uri())
