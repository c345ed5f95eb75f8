"""``reachlab ingest``: sensor trials → joint angles, dynamics, events, metrics (Parquet tables)."""
from __future__ import annotations

from pathlib import Path

import typer
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeElapsedColumn

from reachlab.cli.common import console, flag_option, interruptible, jobs_option, progress_bar, user_errors
from reachlab.cli.options import settings_options
from reachlab.settings import Config
from reachlab.study.workspace import PROCESSED_DIR  # light: names only (no stage is imported)


def print_summary(report) -> None:
    """The closing summary: counts, every failed trial with its reason, every warning (one line per trial and
    kind), then the trials without a reach."""
    n = len(report.ok) + len(report.skipped) + len(report.failed)
    warned = (f", [yellow]{len(report.warned)} with warnings[/] ({len(report.warnings)} warning(s))"
              if report.warnings else "")
    console.print(f"ingest: {n} trial file(s) → {escape(str(report.out_dir))}: "
                  f"[green]{len(report.ok)} ok[/], {len(report.skipped)} skipped (up to date), "
                  f"[{'red' if report.failed else 'green'}]{len(report.failed)} failed[/]{warned}"
                  + (f", {len(report.removed)} removed" if report.removed else "")
                  + ("" if report.wrote else " — nothing changed, no file written"))
    for source, reason in report.failed:
        console.print(f"  [red]FAILED[/] {escape(source)}: {escape(reason)}")
    for source, _, message in report.warnings:
        console.print(f"  [yellow]WARNING[/] {escape(source)}: {escape(message)}")
    for names, what in ((report.static, "quiet-standing trial(s) (movement = none"),
                        (report.other, "trial(s) without a reach (movement = other: gait, running or another task")):
        if names:
            console.print(f"  {len(names)} {what}; events and reach metrics left empty, not in the statistics): "
                          f"{escape(', '.join(names[:5]))}{' …' if len(names) > 5 else ''}")


def command(
    raw_dir: Path = typer.Argument(..., help="Directory with the trial files (sensor trials, a described export or joint angles: [ingest] kind/format/mapping) and subjects.csv."),
    out: Path = typer.Option(PROCESSED_DIR, "--out", help="Output directory."),
    jobs: int = jobs_option(1, "Worker processes (per-subject chunks)."),
    force: bool = flag_option(False, "force", "Recompute every trial even if its inputs are unchanged."),
    plots: bool = flag_option(False, "plots", "Also write each ok trial's quality page to OUT/plots/<trial>.pdf "
                              "(angles, moments, hand speed with onset/contact, plate moments, warnings)."),
    config: Config = settings_options("ingest"),
):
    """Ingest sensor trials: joint angles, inverse dynamics, events and metrics into Parquet tables.

    Outputs: trajectories/<trial>.parquet, trials, subject_means, target_summary, manifest.json.

    Unchanged inputs are not recomputed (--force recomputes).

    A bad trial is listed with its reason and the batch goes on; exit code 1 if any trial failed
    or the folder holds files ingest cannot use (C3D, TRC, unknown types: listed with the reason).
    Every warning of a trial is printed (one line per trial and kind); --strict makes them failures.

    One run at a time per output folder: a second one waits for the first (exit code 2 if the
    folder is still in use after 10 minutes).  Ctrl-C or SIGTERM stops the workers, removes the
    temporaries and exits with 130 or 143; a rerun completes the folder.
    """
    from reachlab.io.atomic import check_writable

    check_writable(out)
    with interruptible(f"ingest into {out}"):
        report = _run(raw_dir, out, jobs, force, config.ingest)
    print_summary(report)
    failed_plots = _plots(raw_dir, out) if plots else 0
    raise typer.Exit(report.exit_code or (1 if failed_plots else 0))


def _plots(raw_dir, out) -> int:
    """``--plots``: the quality page of every ok trial; the number that failed (each listed)."""
    from reachlab.study.trial_plots import PLOTS_DIR, write_trial_plots

    with user_errors():
        res = write_trial_plots(out, raw_dir=raw_dir)
    console.print(f"plots: {len(res.written)} trial page(s) → {escape(str(Path(out) / PLOTS_DIR))}")
    for trial_id, reason in res.failed:
        console.print(f"  [red]FAILED[/] plot {escape(trial_id)}: {escape(reason)}")
    return len(res.failed)


def _run(raw_dir, out, jobs, force, settings):
    """The ingest with its progress bar (errors of the inputs → exit code 2)."""
    from reachlab.ingest.batch import ingest

    with user_errors():
        with progress_bar(TextColumn("ingest"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                          TextColumn("{task.description}"), transient=True) as bar:
            task = bar.add_task("", total=None)

            def plan(n_pending, n_cached):
                bar.update(task, total=n_pending)

            def progress(name, ok):
                bar.update(task, advance=1, description=escape(name))

            return ingest(raw_dir, out, settings=settings, jobs=jobs, force=force, progress=progress, plan=plan)
