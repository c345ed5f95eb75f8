"""``reachlab synth``: write a synthetic cohort (sensor trials, subjects.csv, ground truth; optionally markers)."""
from __future__ import annotations

from pathlib import Path

import typer
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeElapsedColumn

from reachlab.cli.common import console, jobs_option, progress_bar, user_errors
from reachlab.cli.options import settings_options
from reachlab.settings import Config


def command(
    out: Path = typer.Option(Path("data/raw/synthetic"), "--out", help="Output directory."),
    jobs: int = jobs_option(1, "Worker processes, one subject each at a time (the files do not depend on it)."),
    config: Config = settings_options("synth"),
):
    """Write a synthetic cohort: sensor trials, subjects.csv and ground truth (all marked synthetic).

    Each subject reaches --trials times to each target: 5 s at 120 Hz, standing, ~0.6 s reach, 1 s pause, return.
    """
    from reachlab.synth import synth_cohort
    from reachlab.synth.weights import parse_weights

    from reachlab.io.atomic import check_writable

    check_writable(out)
    c = config.synth
    with user_errors():
        weights = None if c.from_weights is None else parse_weights(c.from_weights, where=c.where("from_weights"))
        with progress_bar(TextColumn("synth"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                          transient=True) as bar:
            task = bar.add_task("", total=c.subjects * c.trials * 3)
            written = synth_cohort(out, subjects=c.subjects, seed=c.seed, trials=c.trials,
                                   optional_sensors=c.optional_sensors, noise=c.noise, weights=weights,
                                   weight_sd=c.weight_sd, terms=list(c.terms) or None, jobs=jobs,
                                   markers=_marker_options(c),
                                   progress=lambda n: bar.update(task, advance=n))
    truth = "truth/*.parquet" if weights is None else "truth/*.parquet, truth/weights.csv"
    extra = "" if c.markers is None else ", markers/c3d, markers/trc"
    console.print(f"synth: {len(written)} synthetic trial(s) of {c.subjects} subject(s) (seed {c.seed}) → "
                  f"{escape(str(out))} (subjects.csv, *.txt, {truth}{extra})")


def _marker_options(c):
    """The ``[synth]`` marker settings → MarkerOptions (None without ``markers``)."""
    from reachlab.synth.marker_cohort import MarkerOptions
    from reachlab.units import mm_to_m

    if c.markers is None:
        return None
    return MarkerOptions(c.markers, float(mm_to_m(c.marker_noise_mm)), c.marker_noise_hz, c.hand_load_kg)
