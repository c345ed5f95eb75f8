"""``reachlab sweep``: personalised simulations × targets × costs × λ₀ grid, locally or on Dask."""
from __future__ import annotations

from pathlib import Path

import typer
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from reachlab.cli.common import console, err_console, expand, interruptible, jobs_option, progress_bar, user_errors
from reachlab.cli.options import settings_options
from reachlab.settings import Config


def command(
    subjects: Path = typer.Option(..., "--subjects", help="subjects.csv (subject, sex, age_yr, mass_kg, height_m)."),
    target: list[str] = typer.Option(["all"], "--target", help="high, middle, low or all (repeatable)."),
    cost: list[str] = typer.Option(["all"], "--cost", help="Costs, repeatable or comma-separated: error, power, com, "
                                   "power+com, all (the four), a plug-in file.py:Name or module:Name."),
    processed: Path = typer.Option(None, "--processed", help="Ingest output: with initial posture 'auto', each "
                                   "subject starts from their own mean measured onset posture."),
    jobs: int = jobs_option(None, "Local worker processes (default: all cores)."),
    scheduler: str = typer.Option(None, "--scheduler", help="Dask scheduler address tcp://HOST:PORT "
                                  "(needs reachlab[cluster])."),
    out: Path = typer.Option(..., "--out", help="Output directory (sweep.parquet, runs/)."),
    config: Config = settings_options("simulate", "sweep"),
):
    """Sweep personalised simulations; resumable; one tidy Parquet table of inputs and metrics.

    Ctrl-C or SIGTERM stops the workers and exits with 130 or 143; a rerun resumes.
    """
    from reachlab.io.atomic import check_writable
    from reachlab.io.subjects import read_subjects
    from reachlab.study.sweep import SWEEP_FILE, parse_grid, run_sweep, subject_postures, sweep_specs
    from reachlab.vocabulary import PAPER_STRATEGIES, TARGETS

    if jobs is not None and scheduler is not None:
        raise typer.BadParameter("give --jobs or --scheduler, not both")
    check_writable(out)
    with user_errors():
        targets = expand(target, TARGETS, "target")
        bad = [t for t in targets if t not in TARGETS]
        if bad:
            raise typer.BadParameter(f"--target: expected one of {TARGETS} or all, got {bad}")
        sim, sweep = config.simulate, config.sweep
        specs = sweep_specs(read_subjects(subjects), targets, expand(cost, PAPER_STRATEGIES, "cost"),
                            grid=parse_grid(sweep.lambda0_grid, where=sweep.where("lambda0_grid")), settings=sim,
                            postures=subject_postures(sim.initial_posture, processed))
        columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                   TextColumn("ETA"), TimeRemainingColumn())
        with interruptible(f"sweep into {out}", "run it again to resume (finished runs are kept)"), \
                progress_bar(*columns) as bar:
            task = bar.add_task("sweep", total=len(specs))
            table = run_sweep(specs, out, jobs=jobs, scheduler=scheduler, keep_trajectory=sweep.trajectories,
                              progress=lambda rec: bar.advance(task))
    failed = table[table["error"] != ""]
    not_conv = table[(table["error"] == "") & ~table["converged"].fillna(False).astype(bool)]
    console.print(f"{len(table)} runs: {int((~table['cached']).sum())} new, {int(table['cached'].sum())} reused, "
                  f"{len(not_conv)} not converged, {len(failed)} failed → {out / SWEEP_FILE}")
    for r in failed.itertuples(index=False):
        err_console.print(f"[red]FAILED[/] {escape(str(r.subject))} {r.target} {escape(str(r.cost))}: {escape(str(r.error))}")
    for message, runs in not_conv.groupby("message", sort=False):   # every reason once, its runs counted
        names = [f"{r.subject} {r.target} {r.cost}" for r in runs.itertuples(index=False)]
        err_console.print(f"[yellow]NOT CONVERGED[/] {len(names)} run(s): {escape(str(message))}: "
                          f"{escape(', '.join(names[:5]))}{' …' if len(names) > 5 else ''}")
    if len(failed):
        raise typer.Exit(1)
