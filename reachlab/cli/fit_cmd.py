"""``reachlab fit``: which mix of cost terms explains each subject's reaches (inverse optimal control)."""
from __future__ import annotations

from pathlib import Path

import typer
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeElapsedColumn

from reachlab.cli.common import (
    console,
    emit_table,
    err_console,
    interruptible,
    jobs_option,
    progress_bar,
    split_values,
    user_errors,
)
from reachlab.cli.options import settings_options
from reachlab.settings import Config


def _fmt(v) -> str:
    if v is None or (isinstance(v, float) and v != v):
        return ""
    if isinstance(v, bool):
        return "yes" if v else "NO"
    return f"{v:.3f}" if isinstance(v, float) else str(v)


def _print(result) -> None:
    from reachlab.study.fit_subjects import FIT_FILE, weight_column

    ok = result.table[result.table["error"] == ""]
    cols = ["subject", "target", *(weight_column(t) for t in result.terms), "discrepancy", "heldout_fitted",
            "lotrial_fitted", "kkt_residual", "converged"]
    if len(ok):
        rows = [[_fmt(v.item() if hasattr(v, "item") else v) for v in (r[c] for c in cols)] for _, r in ok.iterrows()]
        emit_table(f"reachlab fit — weights of {', '.join(result.terms)}", cols, rows,
                   justify={k: "right" for k in range(2, len(cols))})
    flagged = result.flagged
    console.print(f"{len(ok)} subject × target fitted ({result.computed} units computed, {result.cached} reused), "
                  f"{len(flagged)} not converged, {len(result.failed)} failed → "
                  f"{escape(str(result.out_dir / FIT_FILE))}")
    for r in flagged.itertuples(index=False):
        err_console.print(f"[yellow]NOT CONVERGED[/] {escape(str(r.subject))} {escape(str(r.target))}: "
                          f"{escape(str(r.quality) or 'see fit.parquet')}")
    for r in result.failed.itertuples(index=False):
        err_console.print(f"[red]FAILED[/] {escape(str(r.subject))} {escape(str(r.target))}: {escape(str(r.error))}")


def _targets(values):
    """``--target`` values in any letter case (``HIGH``, ``All``); ``all`` = those with data."""
    from reachlab.vocabulary import TARGETS

    names = [v.lower() if v.lower() in (*TARGETS, "all") else v for v in split_values(values)]
    return "all" if not names or "all" in names else names


def command(
    processed: Path = typer.Option(..., "--processed", help="Ingest output directory (trials.parquet, trajectories/)."),
    subjects: Path = typer.Option(..., "--subjects", help="subjects.csv (subject, sex, age_yr, mass_kg, height_m): "
                                  "each subject's own body."),
    target: list[str] = typer.Option(["all"], "--target", help="high, middle, low or all (those with data); "
                                     "repeatable or comma-separated."),
    out: Path = typer.Option(..., "--out", help="Output directory (fit.parquet, tables/, units/)."),
    jobs: int = jobs_option(None, "Local worker processes. [default: 1]"),
    scheduler: str = typer.Option(None, "--scheduler", help="Dask scheduler address tcp://HOST:PORT "
                                  "(needs reachlab[cluster])."),
    config: Config = settings_options("fit", also=("simulate",)),
):
    """Fit each subject's cost weights per target; cross-validate; tables; resumable (finished units are kept).

    Exit 0 when every subject × target was fitted, 1 when some failed (listed), 2 on bad input.
    Ctrl-C or SIGTERM stops the workers and exits with 130 or 143; a rerun resumes.
    """
    from reachlab.io.atomic import check_writable
    from reachlab.study.fit_subjects import check_fit_terms, run_fit

    check_writable(out)

    if jobs is not None and scheduler is not None:
        raise typer.BadParameter("give --jobs or --scheduler, not both")
    with user_errors():
        settings = config.fit
        chosen = check_fit_terms(list(settings.terms), where=settings.where("terms"))
        columns = (TextColumn("fit"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
        with interruptible(f"fit into {out}", "run it again to resume (finished units are kept)"), \
                progress_bar(*columns, transient=True) as bar:
            task = bar.add_task("", total=None)
            result = run_fit(processed, subjects, terms=chosen, targets=_targets(target), out_dir=out,
                             settings=settings, simulation=config.simulate, jobs=jobs or 1, scheduler=scheduler,
                             progress=lambda rec: bar.advance(task),
                             on_plan=lambda n: bar.update(task, total=n))
    _print(result)
    if len(result.failed):
        raise typer.Exit(1)
