"""``reachlab synth``: write a synthetic cohort (sensor trials, subjects.csv, ground truth)."""
from __future__ import annotations

from pathlib import Path

import typer
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeElapsedColumn

from reachlab.cli.common import console, flag_option, jobs_option, progress_bar, split_values, user_errors


def command(
    subjects: int = typer.Option(15, "--subjects", help="Number of subjects (the paper had 15: 7 men, 8 women)."),
    seed: int = typer.Option(0, "--seed", help="Random seed; the same seed gives byte-identical files."),
    out: Path = typer.Option(Path("data/raw/synthetic"), "--out", help="Output directory."),
    trials: int = typer.Option(3, "--trials", help="Trials per target."),
    optional_sensors: bool = flag_option(False, "optional-sensors", "Also strap head and hand sensors (the paper "
                                         "had none)."),
    noise: bool = typer.Option(True, "--noise/--no-noise", metavar="",
                               help="Sensor noise: 0.5° per angle, 1.8 mm per coordinate (the paper's "
                                    "resolution)."),
    from_weights: str = typer.Option(None, "--from-weights", metavar="TERM=W,…",
                                     help="Reaches as constrained simulations min Σ wₖJₖ/Jₖ⁰ with known weights "
                                          "around this mix (w ≥ 0, Σw = 1), e.g. power=0.6,com=0.4; the true "
                                          "weights go to truth/weights.csv."),
    weight_sd: float = typer.Option(0.1, "--weight-sd", help="Between-subject SD of the largest weight "
                                    "(Dirichlet around the mix; 0 = every subject the mix). With --from-weights."),
    terms: list[str] = typer.Option([], "--terms", help="Terms of truth/weights.csv (repeatable or comma-separated; "
                                    "default those of --from-weights, others get weight 0)."),
    jobs: int = jobs_option(1, "Worker processes, one subject each at a time (the files do not depend on it)."),
):
    """Write a synthetic cohort: sensor trials, subjects.csv and ground truth (all marked synthetic).

    Each subject reaches --trials times to each target: 5 s at 120 Hz, standing, ~0.6 s reach, 1 s pause, return.
    """
    from reachlab.errors import ParameterError
    from reachlab.synth import synth_cohort
    from reachlab.synth.weights import OPTION, parse_weights

    with user_errors():
        if subjects < 1 or trials < 1:
            raise ParameterError(f"--subjects/--trials: expected positive integers, got {subjects}/{trials}")
        weights = None if from_weights is None else parse_weights(from_weights, where=OPTION)
        term_list = split_values(terms) or None
        if weights is None and (term_list or weight_sd != 0.1):
            raise ParameterError("--terms/--weight-sd: expected only with --from-weights")
        with progress_bar(TextColumn("synth"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                          transient=True) as bar:
            task = bar.add_task("", total=subjects * trials * 3)
            written = synth_cohort(out, subjects=subjects, seed=seed, trials=trials,
                                   optional_sensors=optional_sensors, noise=noise, weights=weights,
                                   weight_sd=weight_sd, terms=term_list, jobs=jobs,
                                   progress=lambda n: bar.update(task, advance=n))
    truth = "truth/*.parquet" if weights is None else "truth/*.parquet, truth/weights.csv"
    console.print(f"synth: {len(written)} synthetic trial(s) of {subjects} subject(s) (seed {seed}) → "
                  f"{escape(str(out))} (subjects.csv, *.txt, {truth})")
