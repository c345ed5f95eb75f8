"""``reachlab init``: create a study workspace."""
from __future__ import annotations

from pathlib import Path

import typer
from rich.markup import escape

from reachlab.cli.common import console, user_errors


def command(directory: Path = typer.Argument(..., help="Workspace directory to create.")):
    """Create a study workspace: data/raw, data/processed, reports and a commented reachlab.toml."""
    from reachlab.study.workspace import CONFIG_FILE, LAYOUT, PROCESSED_DIR, RAW_DIR, init_workspace

    with user_errors():
        ws = init_workspace(directory)
    console.print(f"created {escape(str(ws))}/ with {', '.join(str(d) for d in LAYOUT)} and {CONFIG_FILE}")
    console.print(f"next: put subjects.csv and the trial files in {escape(str(ws / RAW_DIR))}, then\n"
                  f"  reachlab ingest {escape(str(ws / RAW_DIR))} --out {ws / PROCESSED_DIR} "
                  f"--config {ws / CONFIG_FILE}")
