"""Parameter sweeps: personalised bodies × targets × costs × λ₀ grid points.

Every run is an independent :class:`~reachlab.simulation.runner.RunSpec`, executed on a local
process pool or a Dask cluster (:mod:`reachlab.study.cluster`), stored as soon as it finishes (so an
interrupted sweep resumes with only what is missing) and collected into one tidy table: a row
per run with its inputs (subject, anthropometrics, target, cost, λ₀ of each term) and every
``metrics.csv`` metric.

Grid syntax: ``power=1e-10:1e-6:5,com=1e1:1e4:4`` — per term, ``lo:hi:n`` values spaced
geometrically (λ₀ in SI, see :mod:`reachlab.simulation.costs`).  A cost uses the grid values of
its own terms; terms without a grid keep ``--lambda0`` (paper presets or auto).

Units
-----
Metrics in the units their names carry; λ₀ in SI.
"""
from __future__ import annotations

import dataclasses
import itertools
import os
from pathlib import Path

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError
from reachlab.io.atomic import write_parquet
from reachlab.settings import SimulationSettings
from reachlab.simulation.costspec import CostSpec
from reachlab.simulation.runner import RunSpec, run_specs, with_starts
from reachlab.simulation.outcome import METRICS_COLUMNS
from reachlab.study.cluster import dask_map
from reachlab.study.compare import initial_postures

SWEEP_FILE = "sweep.parquet"


def parse_grid(text: str | None, /, *, where: str = "--lambda0-grid") -> dict[str, np.ndarray]:
    """``"power=1e-10:1e-6:5,com=1e1:1e4:4"`` → ``{"power": array(5), "com": array(4)}`` (``where`` names it in errors)."""
    grid: dict[str, np.ndarray] = {}
    if not text:
        return grid
    for item in text.split(","):
        name, sep, rng = item.partition("=")
        parts = rng.split(":")
        try:
            lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
            ok = sep and len(parts) == 3 and lo > 0 and hi >= lo and n >= 1
        except (ValueError, IndexError):
            ok = False
        if not ok:
            raise ParameterError(f"{where}: expected TERM=LO:HI:N with 0 < LO ≤ HI and N ≥ 1, got {item!r}")
        grid[name.strip()] = np.geomspace(lo, hi, n)
    return grid


def _grid_points(cost: CostSpec, grid, default):
    """λ₀ settings of one cost: a dict per grid point, or the default alone."""
    names = cost.term_names
    swept = [n for n in names if n in grid]
    if not swept:
        return [default]
    if not isinstance(default, str) and not isinstance(default, (int, float)):
        raise ParameterError(f"lambda0: expected 'paper', 'auto' or a number with a grid, got {default!r}")
    points = []
    for values in itertools.product(*(grid[n] for n in swept)):
        lam = dict(zip(swept, map(float, values)))
        for n in names:
            lam.setdefault(n, default)
        points.append(lam)
    return points


def subject_postures(spec: str, processed_dir=None):
    """``(subject, target) -> start posture`` for ``initial_posture = spec`` in personalised runs.

    The option is resolved as in :func:`reachlab.study.compare.initial_postures`, restricted to
    the subject's own trials: ``auto`` with an ingest output, each subject's own mean onset
    posture at that target (the paper started from measured standing posture); ``auto`` without
    one, or ``zero``: neutral; a directory: the subject's own mean there.
    """
    if spec == "zero" or (spec == "auto" and processed_dir is None):
        return lambda subject, target: None
    cache: dict = {}

    def posture(subject, target):
        key = (str(subject), target)
        if key not in cache:
            cache[key] = initial_postures(spec, [target], reference=processed_dir, subject=str(subject))[target]
        return cache[key]
    return posture


def sweep_specs(subjects: pd.DataFrame, targets, costs, *, grid=None,
                settings: SimulationSettings = SimulationSettings(), postures=None) -> list[RunSpec]:
    """The cartesian product subjects × targets × costs × grid points × starts as run specs.

    ``postures(subject, target)`` gives each run's start posture (default neutral); the λ₀ of
    terms without a grid is ``settings.lambda0``.
    """
    grid = grid or {}
    costs = [CostSpec.parse(c) if isinstance(c, str) else c for c in costs]
    unused = set(grid) - {n for c in costs for n in c.term_names}
    if unused:
        raise ParameterError(f"--lambda0-grid: terms {sorted(unused)} are not in any cost of "
                             f"{[c.text for c in costs]}")
    postures = postures or (lambda subject, target: None)
    specs = []
    for row in subjects.itertuples(index=False):
        for target in targets:
            q0 = postures(row.subject, target)
            for cost in costs:
                for lam in _grid_points(cost, grid, settings.lambda0):
                    run = settings if lam == settings.lambda0 else dataclasses.replace(settings, lambda0=lam)
                    specs.append(RunSpec(float(row.mass_kg), float(row.height_m), str(row.sex), target, cost, run,
                                         q0, label=str(row.subject)))
    return with_starts(specs)


def tidy(specs, records: pd.DataFrame) -> pd.DataFrame:
    """One row per run: inputs + metrics + status."""
    rows = []
    for spec, rec in zip(specs, records.to_dict("records")):
        row = {"subject": spec.label, "sex": spec.sex, "mass_kg": spec.mass_kg, "height_m": spec.height_m,
               "target": spec.target, "cost_spec": spec.cost.text, "start": spec.start,
               "jacobian": spec.settings.jacobian, "damping": spec.settings.damping,
               "target_plane": spec.settings.target_plane}
        row.update({c: rec.get(c, np.nan) for c in METRICS_COLUMNS if c != "target"})
        row["cost"] = rec.get("cost", spec.cost.text)
        row["formulation"] = rec.get("formulation", spec.formulation)
        used = rec.get("lambda0") if isinstance(rec.get("lambda0"), dict) else {}
        for k, v in used.items():
            row[f"lambda0_{k}"] = v
        row.update(message=rec.get("message", ""), error=rec.get("error", "") or "", key=spec.key(),
                   cached=bool(rec.get("cached", False)), trajectory=rec.get("trajectory", "") or "")
        rows.append(row)
    df = pd.DataFrame(rows)
    df["converged"] = df["converged"].astype("boolean")
    return df


def run_sweep(specs, out_dir, /, *, jobs: int | None = None, scheduler=None, keep_trajectory: bool = False,
              progress=None) -> pd.DataFrame:
    """Run (or resume) a sweep and write ``out_dir/sweep.parquet``; returns the tidy table."""
    mapper = None
    if scheduler is not None:
        mapper = dask_map(scheduler)
    jobs = (os.cpu_count() or 1) if jobs is None else jobs
    records = run_specs(specs, out_dir, jobs=jobs, mapper=mapper, progress=progress,
                        keep_trajectory=keep_trajectory)
    table = tidy(specs, records)
    write_parquet(table, Path(out_dir) / SWEEP_FILE)
    return table
