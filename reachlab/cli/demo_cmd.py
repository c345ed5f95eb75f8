"""``reachlab demo``: synthetic cohort → ingest → simulations → statistics → figures → PDF."""
from __future__ import annotations

from pathlib import Path

import typer
from rich.markup import escape

from reachlab.cli.common import console, jobs_option, user_errors


def command(
    workspace: Path = typer.Option(Path("reachlab-demo"), "--workspace", help="Workspace directory (created)."),
    subjects: int = typer.Option(15, "--subjects", min=2, help="Synthetic subjects (the paper had 15)."),
    seed: int = typer.Option(0, "--seed", help="Seed of the synthetic cohort."),
    jobs: int = jobs_option(2, "Worker processes."),
):
    """Run the whole study on built-in synthetic data and write the PDF report."""
    from reachlab.io.processed import TRIALS_FILE
    from reachlab.io.atomic import check_writable
    from reachlab.study.demo import STAGES, run_demo
    from reachlab.study.workspace import PROCESSED_DIR

    check_writable(workspace)
    console.print(f"[bold]reachlab demo[/] → {escape(str(workspace))}")
    with user_errors():
        result = run_demo(workspace, subjects=subjects, seed=seed, jobs=jobs,
                          on_stage=lambda name, s: console.print(f"  [green]✓[/] {name:<28} {s:6.1f} s"))
    if result.failed_trials:
        console.print(f"[yellow]{len(result.failed_trials)} trials failed to ingest[/] (listed in "
                      f"{workspace / PROCESSED_DIR / TRIALS_FILE})")
    console.print("stage times: " + ", ".join(f"{n} {result.stage_s[n]:.1f} s" for n in STAGES)
                  + f"; total {sum(result.stage_s.values()):.1f} s")
    console.print(f"PDF report: {escape(str(result.report))}")
    console.print(f"tables:     {escape(str(result.tables))}  (CSV, Markdown, LaTeX)")
    console.print(f"figures:    {escape(str(result.figures))}  (PDF, PNG)")
