"""Running many simulations: content-hashed run specs, a result cache, local or cluster pools.

A :class:`RunSpec` holds every input of one simulation (its cost parsed once into a
:class:`~reachlab.simulation.costspec.CostSpec`); its :meth:`~RunSpec.key` is a SHA-256 of those
inputs (plus the reachlab version and, for plug-in costs, the plug-in files' bytes),
so a run already on disk is reused instead of recomputed.  Each run leaves
``runs/<target>__<cost>__<formulation>__<key12>.parquet`` (the 1 ms trajectory) and a ``.json``
beside it (the ``metrics.csv`` row, the status message, λ₀ and the spec).

Execution goes through a ``map`` function that may yield results in any order: the built-in one
runs a local process pool (``jobs``); :mod:`reachlab.study.cluster` passes Dask's.  Workers only
compute; the caller stores each result as it arrives (so no shared filesystem is needed).
"""
from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from reachlab._version import __version__
from reachlab.body.anthropometry import Subject
from reachlab.body.model import build_body
from reachlab.errors import FileFormatError
from reachlab.io.atomic import atomic_path
from reachlab.io.resumable import CacheWarning, file_digest, local_map, read_record, run_missing, unusable, write_record
from reachlab.settings import SimulationSettings
from reachlab.signals.smoothing import LAZY_MODULES
from reachlab.simulation.costspec import CLOSED_FORM, CostSpec, ReferenceMotion, parse_strategy
from reachlab.simulation.outcome import METRICS_COLUMNS
from reachlab.simulation.simulate import simulate
from reachlab.trajectory.metadata import SIMULATION, arrow_table
from reachlab.vocabulary import METRIC_NAMES

#: a simulation folder: one record + trajectory per run under ``runs/``, and the tables of a
#: ``reachlab simulate`` (start 0 and one row per start)
RUNS_DIR = "runs"
METRICS_FILE = "metrics.csv"
STARTS_FILE = "starts.csv"
#: the record field holding the SHA-256 of the run's trajectory file
TRAJECTORY_DIGEST = "trajectory_sha256"
_RERUN = "re-run 'reachlab compare' (or simulate)"
__all__ = ["CacheWarning", "RunSpec", "compute", "load_cached", "local_map", "run_specs", "store"]


@dataclass(frozen=True)
class RunSpec:
    """All inputs of one simulation (picklable): subject, target, strategy, settings, start posture, start.

    ``cost`` is a :class:`~reachlab.simulation.costspec.CostSpec` or a
    :class:`~reachlab.simulation.costspec.ReferenceMotion`; a string is parsed into a ``CostSpec``
    (once, here, with the λ₀ of ``settings``).
    """

    mass_kg: float
    height_m: float
    sex: str
    target: str
    cost: CostSpec | ReferenceMotion
    settings: SimulationSettings = field(default_factory=SimulationSettings)
    initial_posture: tuple | None = None
    start: int = 0
    label: str = ""

    def __post_init__(self):
        object.__setattr__(self, "cost", parse_strategy(self.cost, lambda0=self.settings.lambda0))

    def key(self) -> str:
        """Content hash of everything that determines the run (the label does not count)."""
        closed = self.cost.closed_form
        d = {"mass_kg": self.mass_kg, "height_m": self.height_m, "sex": self.sex, "target": self.target,
             "cost": self.cost.text, "initial_posture": self.initial_posture, "start": self.start,
             "settings": {k: getattr(self.settings, k) for k in ("target_plane", "dt_s")} if closed else
             self.settings.run_fields(self.start),
             "plugins": self.cost.digest, "version": __version__}
        blob = json.dumps(d, sort_keys=True, default=repr).encode()
        return hashlib.sha256(blob).hexdigest()

    @property
    def formulation(self) -> str:
        return CLOSED_FORM if self.cost.closed_form else self.settings.formulation

    def stem(self) -> str:
        tail = f"__s{self.start}" if self.start else ""
        return f"{self.target}__{self.cost.slug}__{self.formulation}__{self.key()[:12]}{tail}"


def with_starts(specs) -> list[RunSpec]:
    """Each spec once per start ``0 … settings.starts − 1`` (a reference motion, having no optimiser, once)."""
    return [dataclasses.replace(s, start=k) for s in specs
            for k in range(1 if s.cost.closed_form else s.settings.starts)]


_BODIES: dict = {}


def _body(spec: RunSpec):
    """The run's body: its subject holding ``settings.hand_load_kg`` in the right hand."""
    k = (spec.mass_kg, spec.height_m, spec.sex, spec.settings.hand_load_kg)
    if k not in _BODIES:
        _BODIES[k] = build_body(Subject(spec.mass_kg, spec.height_m, spec.sex), hand_load_kg=k[3])
    return _BODIES[k]


def _failure(spec: RunSpec, exc: Exception) -> dict:
    return {"key": spec.key(), "label": spec.label, "target": spec.target, "cost": spec.cost.text,
            "formulation": spec.formulation, "start": spec.start, "error": f"{type(exc).__name__}: {exc}"}


def compute(spec: RunSpec, keep_trajectory: bool = True):
    """Run one spec; returns ``(record, trajectory DataFrame or None)``. Never raises for a bad run.

    Pure (writes nothing), so it can run on any worker — a local process or a Dask cluster.  Under
    :func:`run_specs` the warnings the run raises travel back with the record and are raised again
    where the results are collected (:func:`reachlab.io.resumable.run_missing`).
    """
    try:
        q0 = None if spec.initial_posture is None else np.asarray(spec.initial_posture)
        res = simulate(_body(spec), spec.target, spec.cost, settings=spec.settings, initial_posture=q0,
                       start=spec.start)
    except Exception as exc:  # recorded, the batch goes on
        return _failure(spec, exc), None
    extra = {k: res.metrics[k] for k in METRIC_NAMES if k not in METRICS_COLUMNS}
    rec = {**res.row(), **extra, "cost": res.cost, "start": spec.start, "message": res.message,
           "lambda0": res.lambda0, "cost_terms": res.cost_terms, "x": [float(v) for v in res.x],
           "key": spec.key(), "label": spec.label,
           "trajectory": f"runs/{spec.stem()}.parquet" if keep_trajectory else "", "error": ""}
    return rec, (res.trajectory if keep_trajectory else None)


def load_cached(spec: RunSpec, out_dir, *, keep_trajectory: bool = True, strict: bool = False) -> dict | None:
    """The stored record of ``spec`` under ``out_dir/runs`` (None if not finished there).

    A record or trajectory that cannot be read (corrupt JSON or Parquet), or whose content no
    longer matches the digest stored with the record (:mod:`reachlab.io.resumable`), is reported
    with a :class:`CacheWarning` and counts as missing, so the run is recomputed; so does a record
    from another version's layout or one whose trajectory file is missing.  ``strict``: an
    unusable file is a :class:`~reachlab.errors.FileFormatError` instead (for readers that never
    recompute).
    """
    runs = Path(out_dir) / RUNS_DIR
    how = dict(strict=strict, what="cached run", rerun=_RERUN)
    rec = read_record(runs / f"{spec.stem()}.json", spec.key(), **how)
    if rec is None:
        return None
    if any(c not in rec for c in METRICS_COLUMNS):
        return None  # a record from before a metrics column existed (e.g. ``unique``): recomputed
    traj = runs / f"{spec.stem()}.parquet"
    if keep_trajectory:
        if not traj.exists():
            return None
        try:
            pq.read_metadata(traj)
        except (pa.ArrowException, OSError) as exc:
            unusable(traj, f"unreadable ({type(exc).__name__}: {exc})", **how)
            return None
        if rec.get(TRAJECTORY_DIGEST) != file_digest(traj):
            unusable(traj, "does not match the content digest in its record (edited or damaged since it was "
                     "written)", **how)
            return None
    return {**rec, "label": spec.label}


def read_run_trajectory(path, /, *, columns=None) -> pd.DataFrame:
    """A stored run's trajectory table; an unreadable file is a :class:`~reachlab.errors.FileFormatError`.

    For readers of runs that must not recompute (``report``): the message says to delete the
    file and re-run the command that made it.
    """
    try:
        return pd.read_parquet(path, columns=columns)
    except (pa.ArrowException, OSError, ValueError) as exc:
        raise FileFormatError(f"unreadable run trajectory ({type(exc).__name__}: {exc}); expected a Parquet "
                              "table: delete it and re-run 'reachlab compare' (or simulate) to recompute it",
                              path=path) from None


def store(spec: RunSpec, rec: dict, trajectory, out_dir) -> None:
    """Write a finished run (trajectory first, then the record that marks it finished and vouches
    for the trajectory's bytes)."""
    runs = Path(out_dir) / RUNS_DIR
    rec = dict(rec)
    if trajectory is not None:
        table = arrow_table(trajectory, kind=SIMULATION, synthetic=True, rate_hz=1.0 / spec.settings.dt_s,
                            subject=spec.label or f"{spec.sex}, {spec.mass_kg:g} kg, {spec.height_m:g} m")
        path = runs / f"{spec.stem()}.parquet"
        with atomic_path(path, suffix=".parquet.tmp") as tmp:
            pq.write_table(table, tmp, use_dictionary=False, write_statistics=False)
        rec[TRAJECTORY_DIGEST] = file_digest(path)
    spec_json = {**{k: getattr(spec, k) for k in ("mass_kg", "height_m", "sex", "target", "start", "label")},
                 "cost": spec.cost.text,
                 "initial_posture": spec.initial_posture, "settings": spec.settings.to_dict()}
    write_record(runs / f"{spec.stem()}.json", {**rec, "spec": spec_json})


def run_specs(specs, out_dir, /, *, jobs: int = 1, mapper=None, progress=None,
              keep_trajectory: bool = True) -> pd.DataFrame:
    """Run every spec not already finished under ``out_dir`` and return one record per spec, in order.

    Finished runs are reused (``cached`` True); each new run is stored as soon as it arrives, so
    an interrupted batch resumes where it stopped.  ``progress(record)`` is called per run.
    The loop is :func:`reachlab.io.resumable.run_missing`: ``runs/`` is locked while inside (a
    second batch into the same folder waits, then reuses), temporaries a killed run left there
    (writer pid dead) are removed first, and when the batch is interrupted the mapper is closed
    at once (a local pool stops its workers).
    """
    specs = list(specs)
    done = run_missing(specs, Path(out_dir) / RUNS_DIR, key=RunSpec.key,
                       load=lambda s: load_cached(s, out_dir, keep_trajectory=keep_trajectory),
                       compute=functools.partial(compute, keep_trajectory=keep_trajectory),
                       store=lambda s, rec, traj: store(s, rec, traj, out_dir),
                       mapper=mapper or local_map(jobs, preload=LAZY_MODULES), progress=progress)
    return pd.DataFrame.from_records([{**done[s.key()], "label": s.label} for s in specs])


def succeeded(records: pd.DataFrame) -> pd.Series:
    """Boolean mask of the records that ran (no ``error``)."""
    if "error" not in records:
        return pd.Series(True, index=records.index)
    return records["error"].fillna("").astype(str) == ""


def _table(records: pd.DataFrame, cols) -> pd.DataFrame:
    ok = records[succeeded(records)]
    out = pd.DataFrame({c: ok[c] if c in ok else pd.Series(np.nan, index=ok.index) for c in cols})
    if "error_bound_active" in out:
        out["error_bound_active"] = out["error_bound_active"].astype("boolean")
    return out.reset_index(drop=True)


def metrics_table(records: pd.DataFrame, *, extra=()) -> pd.DataFrame:
    """The ``metrics.csv`` table (exactly its columns, plus ``extra`` metrics) of the successful
    runs from start 0 (the paper's start); empty, with those columns, when none succeeded."""
    if "start" in records:
        records = records[records["start"].fillna(0).astype(int) == 0]
    return _table(records, list(METRICS_COLUMNS) + [c for c in extra if c not in METRICS_COLUMNS])


def starts_table(records: pd.DataFrame, *, extra=()) -> pd.DataFrame:
    """The ``starts.csv`` table: one row per start (``target, cost, formulation, start`` + every metric)."""
    cols = ["target", "cost", "formulation", "start"] + [c for c in (*METRICS_COLUMNS, *extra)
                                                          if c not in ("target", "cost", "formulation")]
    return _table(records, cols)
