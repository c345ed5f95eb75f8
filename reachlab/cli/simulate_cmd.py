"""``reachlab simulate``: the paper's predictive simulations (and plug-in costs) from the shell."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import typer
from rich.markup import escape
from rich.progress import BarColumn, TextColumn, TimeElapsedColumn

from reachlab.cli.common import (
    console,
    emit_table,
    err_console,
    expand,
    flag_option,
    interruptible,
    jobs_option,
    progress_bar,
    split_values,
    subject_of,
    user_errors,
)
from reachlab.cli.options import settings_options
from reachlab.settings import Config
from reachlab.study.workspace import REPORTS_DIR, SIMULATIONS_DIR  # light: names only
from reachlab.vocabulary import PAPER_STRATEGIES, REFERENCE_MOTIONS


def print_metrics(records, *, title: str) -> int:
    """Print the metrics table and every non-converged/failed run with its reason; return #problems."""
    from reachlab.simulation.runner import metrics_table

    cols = ("target", "cost", "formulation", "converged", "stop_reason", "iterations", "final_error_mm",
            "total_power_sq_J2", "final_com_sq_m2", "com_ap_mm", "com_ml_mm", "total_energy_J", "weighted_cost",
            "kkt_residual", "p6_norm", "n_flat", "cpu_s")
    ok = metrics_table(records) if len(records) else records
    if len(ok):  # every run failed: no empty table, only the reasons below
        emit_table(title, cols, [[_fmt(getattr(r, c)) for c in cols] for r in ok.itertuples(index=False)],
                   justify={k: "right" for k, c in enumerate(cols) if c not in cols[:3] + ("stop_reason",)})
    problems = 0
    for r in records.itertuples(index=False):
        if getattr(r, "error", ""):
            err_console.print(f"[red]FAILED[/] {escape(str(r.target))} / {escape(str(r.cost))}: {escape(str(r.error))}")
            problems += 1
        elif not r.converged:
            start = f" start {int(r.start)}" if getattr(r, "start", 0) else ""
            err_console.print(f"[yellow]NOT CONVERGED[/] {r.target} / {escape(str(r.cost))} ({r.formulation}{start}): "
                              f"{escape(str(r.message))}")
            problems += 1
    return problems


def _fmt(v):
    if v is None or v is pd.NA:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "NO"
    if isinstance(v, float):
        return "" if v != v else f"{v:.4g}"
    return str(v)


def _strategies(cost: list[str], motions: list[str] | None, lambda0) -> list:
    """Each ``--cost`` parsed once, then the reference motions (min jerk by default with ``--cost all``)."""
    from reachlab.simulation.costspec import CostSpec, reference_motions

    costs = [CostSpec.parse(c, lambda0=lambda0) for c in expand(cost, PAPER_STRATEGIES, "cost")]
    if motions is None:
        motions = list(REFERENCE_MOTIONS) if "all" in split_values(cost) else []
    return [*costs, *reference_motions(split_values(motions))]


def command(
    target: list[str] = typer.Option(["all"], "--target", help="high, middle, low or all (repeatable or "
                                     "comma-separated)."),
    cost: list[str] = typer.Option(["all"], "--cost", help="error, power, com, power+com, all (the four), a "
                                   "'+'-joined combination of terms (e.g. error+jerk: the hand-jerk term), or a plug-in "
                                   "file.py:Name / module:Name (repeatable or comma-separated)."),
    reference_motion: list[str] = typer.Option(None, "--reference-motion", help="Reference motions computed in "
                                               "closed form beside the costs: min-jerk (Flash & Hogan's hand path, "
                                               "hand quantities only) or none [default: min-jerk with --cost all, "
                                               "else none]."),
    out: Path = typer.Option(REPORTS_DIR / SIMULATIONS_DIR, "--out", help="Output directory."),
    jobs: int = jobs_option(1, "Parallel worker processes."),
    strict: bool = flag_option(False, "strict", "Exit 1 if any run did not converge."),
    config: Config = settings_options("simulate", "subject"),
):
    """Run the optimisation-based reaching simulations; write Parquet trajectories, metrics.csv and starts.csv."""
    from reachlab.io.atomic import check_writable, write_csv
    from reachlab.simulation.runner import (
        METRICS_FILE,
        RUNS_DIR,
        STARTS_FILE,
        RunSpec,
        metrics_table,
        run_specs,
        starts_table,
        succeeded,
        with_starts,
    )
    from reachlab.study.compare import initial_postures, start_posture_line
    from reachlab.vocabulary import TARGETS

    check_writable(out)
    with user_errors():
        subj = subject_of(config.subject)
        targets = expand(target, TARGETS, "target")
        for t in targets:
            if t not in TARGETS:
                raise typer.BadParameter(f"--target: expected one of {TARGETS} or all, got {t!r}")
        strategies = _strategies(cost, reference_motion, config.simulate.lambda0)
        q0 = initial_postures(config.simulate.initial_posture, targets)
        err_console.print(escape(start_posture_line(config.simulate.initial_posture)))
        specs = with_starts([RunSpec(subj.mass_kg, subj.height_m, subj.sex, t, c, config.simulate, q0[t])
                             for t in targets for c in strategies])
        with interruptible(f"simulate into {out}", "run it again to resume (finished runs are kept)"), \
                progress_bar(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/{task.total}"),
                         TimeElapsedColumn(), transient=True) as bar:
            task = bar.add_task("simulating", total=len(specs))
            records = run_specs(specs, out, jobs=jobs, progress=lambda rec: bar.advance(task))
        write_csv(metrics_table(records), out / METRICS_FILE)
        write_csv(starts_table(records), out / STARTS_FILE)
    load = config.simulate.hand_load_kg
    held = f", holding {load:g} kg in the right hand" if load else ""
    problems = print_metrics(records, title=f"reachlab simulate — {len(specs)} runs{held} → {out}")
    ok = succeeded(records)
    cached = records["cached"].astype(bool) if "cached" in records else pd.Series(False, index=records.index)
    n_new, n_cached = int((ok & ~cached).sum()), int((ok & cached).sum())
    console.print(f"wrote {escape(str(out / METRICS_FILE))}, {escape(str(out / STARTS_FILE))} and {n_new} new "
                  f"trajectories ({n_cached} reused) under {escape(str(out / RUNS_DIR))}")
    failed = not succeeded(records).all()
    if failed or (strict and problems):
        raise typer.Exit(1)
