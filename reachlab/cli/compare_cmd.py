"""``reachlab compare``: simulate the strategies, test them against the experiment, write the tables."""
from __future__ import annotations

from pathlib import Path

import typer
from rich.markup import escape

from reachlab.cli.common import (
    console,
    emit_table,
    err_console,
    flag_option,
    interruptible,
    jobs_option,
    status,
    subject_of,
    user_errors,
)
from reachlab.cli.options import settings_options
from reachlab.settings import Config
from reachlab.study.workspace import REPORTS_DIR, TABLES_DIR  # light: names only (no stage is imported)
from reachlab.vocabulary import METRIC_LABELS, REFERENCE_MOTIONS


def _print_display(df, title):
    text = df.attrs.get("text_columns") or {c: c for c in df.columns}
    emit_table(title, [head or "" for head in text.values()],
               [[f"{v:.3g}" if isinstance(v, float) else str(v) for v in row] for row in df[list(text)].itertuples(index=False)])


def print_summary(result, out: Path) -> None:
    """The readable summary: Tables 3–4, ranking, winner per metric, problems."""
    _print_display(result.tables["table3"], "Table 3 — final COM displacement (mm)")
    _print_display(result.tables["table4"], "Table 4 — total energy (J)")
    _print_display(result.tables["ranking"], "Ranking")
    for w in result.winners().itertuples(index=False):
        console.print(f"closest to experiment for {METRIC_LABELS.get(w.metric, w.metric)}: [bold]{escape(str(w.cost))}[/] "
                      f"(mean |t| {w.mean_abs_t:.2f}; {w.n_ns}/{w.n} not significantly different)")
    rec = result.records
    for r in rec.itertuples(index=False):
        if getattr(r, "error", ""):
            err_console.print(f"[red]FAILED[/] {r.target} / {escape(str(r.cost))}: {escape(str(r.error))}")
        elif r.cost not in REFERENCE_MOTIONS and not bool(r.converged):
            err_console.print(f"[yellow]NOT CONVERGED[/] {r.target} / {escape(str(r.cost))}: {escape(str(r.message))}")
    left = result.tables.get("left_out")
    if left is not None and len(left):
        kinds = ", ".join(f"{n} {why}" for why, n in left["reason"].value_counts().items())
        console.print(f"left out of Tables 2-4: {len(left)} ingested trial(s) ({escape(kinds)}): "
                      f"{escape(', '.join(left['trial_id'][:6]))}{' …' if len(left) > 6 else ''} (tables/left_out)")
    runs = result.all_records if result.all_records is not None else rec
    n_new = int((~runs["cached"].astype(bool)).sum())
    console.print(f"{len(runs)} simulations ({n_new} new, {len(runs) - n_new} reused: this configuration's "
                  f"{len(rec)} runs × starts and the claim variants); tables in {out / TABLES_DIR} (CSV, Markdown, LaTeX)")


def _personalised(spec, subjects, out, sim_dir, jobs):
    from reachlab.study.personalised import run_personalised

    cmp = spec.compare
    return run_personalised(subjects, cmp.reference, costs=cmp.costs, out_dir=out, sim_dir=sim_dir, jobs=jobs,
                            settings=spec.simulation, alpha=cmp.alpha, correction=cmp.correction)


def print_reproduction(result) -> None:
    """The paper's claims under this configuration, and the spread over starts if measured."""
    from reachlab.stats.claims import held_text

    claims = result.tables.get("claims")
    if claims is not None and len(claims):
        own = claims[claims["this_configuration"].astype(bool)]
        held = [c for c, h in zip(own["claim"], own["held"]) if held_text(h) == "held"]
        console.print(f"paper's claims held under this configuration: {len(held)} of {len(own)} "
                      f"({', '.join(held) or 'none'}; all variants in tables/claims.csv)")
    spread = result.tables.get("robustness")
    if spread is not None and len(spread):
        bad = spread[~spread["within"].astype(bool)]
        console.print(f"robustness over starts: {len(spread) - len(bad)} of {len(spread)} quantities within target"
                      + (f"; worst: {bad.iloc[0]['target']} {escape(str(bad.iloc[0]['cost']))} "
                         f"{bad.iloc[0]['metric']}" if len(bad) else ""))


def command(
    out: Path = typer.Option(REPORTS_DIR, "--out", help=f"Report directory (tables go to OUT/{TABLES_DIR})."),
    sim_dir: Path = typer.Option(None, "--sim-dir", help="Simulation cache (default OUT/simulations)."),
    jobs: int = jobs_option(1, "Parallel simulation processes."),
    personalised: bool = flag_option(False, "personalised", "Also simulate every subject with their own body and "
                                     "test against their own trials (needs --reference DIR, --subjects)."),
    subjects: Path = typer.Option(None, "--subjects", help="subjects.csv for --personalised."),
    config: Config = settings_options("simulate", "subject", "compare"),
):
    """Compare cost functions with the experiment: t-tests, Tables 2–4, the paper's claims, λ₀, robustness."""
    from reachlab.io.atomic import check_writable
    from reachlab.simulation.runner import succeeded
    from reachlab.study.compare import ComparisonSpec, run_comparison, start_posture_line

    check_writable(out)
    with user_errors():
        spec = ComparisonSpec(config.compare, subject=subject_of(config.subject), simulation=config.simulate)
        if personalised and (spec.compare.reference == "paper" or subjects is None):
            raise typer.BadParameter("--personalised needs --reference DIR (an ingest output) and --subjects CSV")
        with interruptible(f"compare into {out}", "run it again to resume (finished runs are kept)"), \
                status("simulating and testing …"):
            result = run_comparison(spec, out_dir=out, sim_dir=sim_dir, jobs=jobs)
            extra = _personalised(spec, subjects, out, sim_dir, jobs) if personalised else {}
    err_console.print(escape(start_posture_line(spec.simulation.initial_posture, reference=spec.compare.reference)))
    print_summary(result, out)
    print_reproduction(result)
    for name, df in extra.items():
        console.print(f"{name}: {len(df)} rows → {out / TABLES_DIR / name}.csv")
    if not succeeded(result.records).all():
        raise typer.Exit(1)
