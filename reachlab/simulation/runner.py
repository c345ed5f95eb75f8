"""Running many simulations: content-hashed run specs, a result cache, local or cluster pools.

A :class:`RunSpec` holds every input of one simulation; its :meth:`~RunSpec.key` is a SHA-256
of those inputs (plus the reachlab version and, for plug-in costs, the plug-in file's bytes),
so a run already on disk is reused instead of recomputed.  Each run leaves
``runs/<target>__<cost>__<formulation>__<key12>.parquet`` (the 1 ms trajectory) and a ``.json``
beside it (the ``metrics.csv`` row, the status message, λ₀ and the spec).

Execution goes through a ``map`` function that may yield results in any order: the built-in one
runs a local process pool (``jobs``); :mod:`reachlab.study.cluster` passes Dask's.  Workers only
compute; the caller stores each result as it arrives (so no shared filesystem is needed).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import re
import warnings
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
from reachlab.io.atomic import atomic_path, remove_stale_temporaries, write_text
from reachlab.processes import worker_pool
from reachlab.settings import SimulationSettings
from reachlab.signals.smoothing import LAZY_MODULES
from reachlab.simulation.simulate import METRICS_COLUMNS, simulate
from reachlab.trajectory.metadata import SIMULATION, arrow_table
from reachlab.vocabulary import JERK, METRIC_NAMES

#: a simulation folder: one record + trajectory per run under ``runs/``, and the tables of a
#: ``reachlab simulate`` (start 0 and one row per start)
RUNS_DIR = "runs"
METRICS_FILE = "metrics.csv"
STARTS_FILE = "starts.csv"


@dataclass(frozen=True)
class RunSpec:
    """All inputs of one simulation (picklable): subject, target, cost, settings, start posture, start."""

    mass_kg: float
    height_m: float
    sex: str
    target: str
    cost: str
    settings: SimulationSettings = field(default_factory=SimulationSettings)
    initial_posture: tuple | None = None
    start: int = 0
    label: str = ""

    def _plugin_digest(self) -> str:
        digest = hashlib.sha256()
        for token in self.cost.split("+"):
            where = token.rpartition(":")[0]
            if where and Path(where).is_file():
                digest.update(Path(where).read_bytes())
        return digest.hexdigest()

    def key(self) -> str:
        """Content hash of everything that determines the run (the label does not count)."""
        d = {"mass_kg": self.mass_kg, "height_m": self.height_m, "sex": self.sex, "target": self.target,
             "cost": self.cost, "initial_posture": self.initial_posture, "start": self.start,
             "settings": self.settings.run_fields(self.start) if self.cost != JERK else
             {k: getattr(self.settings, k) for k in ("target_plane", "dt_s")},
             "plugins": self._plugin_digest(), "version": __version__}
        blob = json.dumps(d, sort_keys=True, default=repr).encode()
        return hashlib.sha256(blob).hexdigest()

    @property
    def formulation(self) -> str:
        return "closed-form" if self.cost == JERK else self.settings.formulation

    def stem(self) -> str:
        shown = "+".join(t.rpartition(":")[2] if ":" in t else t for t in self.cost.split("+"))
        slug = re.sub(r"[^A-Za-z0-9+._-]+", "-", shown)[:60]
        tail = f"__s{self.start}" if self.start else ""
        return f"{self.target}__{slug}__{self.formulation}__{self.key()[:12]}{tail}"


def with_starts(specs) -> list[RunSpec]:
    """Each spec once per start ``0 … settings.starts − 1`` (min jerk, having no optimiser, once)."""
    return [dataclasses.replace(s, start=k) for s in specs
            for k in range(1 if s.cost == JERK else s.settings.starts)]


_BODIES: dict = {}


def _body(spec: RunSpec):
    """The run's body: its subject holding ``settings.hand_load_kg`` in the right hand."""
    k = (spec.mass_kg, spec.height_m, spec.sex, spec.settings.hand_load_kg)
    if k not in _BODIES:
        _BODIES[k] = build_body(Subject(spec.mass_kg, spec.height_m, spec.sex), hand_load_kg=k[3])
    return _BODIES[k]


def _failure(spec: RunSpec, exc: Exception) -> dict:
    return {"key": spec.key(), "label": spec.label, "target": spec.target, "cost": spec.cost,
            "formulation": spec.formulation, "start": spec.start, "error": f"{type(exc).__name__}: {exc}"}


def compute(spec: RunSpec, keep_trajectory: bool = True):
    """Run one spec; returns ``(record, trajectory DataFrame or None)``. Never raises for a bad run.

    Pure (writes nothing), so it can run on any worker — a local process or a Dask cluster.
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


class CacheWarning(UserWarning):
    """A cached run file could not be read: it is ignored and the run recomputed."""


def _unreadable(path: Path, exc: Exception, strict: bool) -> None:
    if strict:  # a reader that must not recompute (report): name the file and what to do
        raise FileFormatError(f"cached run unreadable ({type(exc).__name__}: {exc}); delete it and re-run "
                              "'reachlab compare' (or simulate) to recompute it", path=path) from None
    warnings.warn(f"{path}: cached run unreadable ({type(exc).__name__}: {exc}); ignored and recomputed",
                  CacheWarning, stacklevel=3)


def load_cached(spec: RunSpec, out_dir, *, keep_trajectory: bool = True, strict: bool = False) -> dict | None:
    """The stored record of ``spec`` under ``out_dir/runs`` (None if not finished there).

    A record or trajectory that cannot be read (corrupt JSON or Parquet) is reported with a
    :class:`CacheWarning` and counts as missing, so the run is recomputed; so does a record from
    another version's layout or one whose trajectory file is missing.  ``strict``: an unreadable
    file is a :class:`~reachlab.errors.FileFormatError` instead (for readers that never recompute).
    """
    runs = Path(out_dir) / RUNS_DIR
    meta = runs / f"{spec.stem()}.json"
    if not meta.exists():
        return None
    try:
        rec = json.loads(meta.read_text())
    except (ValueError, OSError) as exc:
        _unreadable(meta, exc, strict)
        return None
    if not isinstance(rec, dict) or rec.get("error") or rec.get("key") != spec.key():
        return None  # failed runs are retried
    if any(c not in rec for c in METRICS_COLUMNS):
        return None  # a record from before a metrics column existed (e.g. ``unique``): recomputed
    traj = runs / f"{spec.stem()}.parquet"
    if keep_trajectory:
        if not traj.exists():
            return None
        try:
            pq.read_metadata(traj)
        except (pa.ArrowException, OSError) as exc:
            _unreadable(traj, exc, strict)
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
    """Write a finished run (trajectory first, then the record that marks it finished)."""
    runs = Path(out_dir) / RUNS_DIR
    if trajectory is not None:
        table = arrow_table(trajectory, kind=SIMULATION, synthetic=True, rate_hz=1.0 / spec.settings.dt_s,
                            subject=spec.label or f"{spec.sex}, {spec.mass_kg:g} kg, {spec.height_m:g} m")
        with atomic_path(runs / f"{spec.stem()}.parquet", suffix=".parquet.tmp") as tmp:
            pq.write_table(table, tmp, use_dictionary=False, write_statistics=False)
    spec_json = {**{k: getattr(spec, k) for k in ("mass_kg", "height_m", "sex", "target", "cost", "start",
                                                  "label")},
                 "initial_posture": spec.initial_posture, "settings": spec.settings.to_dict()}
    write_text(runs / f"{spec.stem()}.json", json.dumps(_jsonable({**rec, "spec": spec_json}), indent=1, sort_keys=True))


def _jsonable(obj):
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        obj = obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


def _compute_star(args):
    return compute(*args)


def local_map(jobs: int):
    """A ``map(fn, items)`` yielding results as they finish, on a local process pool (in-process for 1 job).

    The workers die with this process (:func:`reachlab.processes.worker_pool`) and are stopped
    at once when the consumer stops early (an exception, Ctrl-C, SIGTERM closes the generator).
    """
    def _map(fn, items):
        items = list(items)
        if jobs <= 1 or len(items) <= 1:
            yield from map(fn, items)
            return
        with worker_pool(jobs, preload=LAZY_MODULES) as pool:
            yield from pool.map(fn, items, chunksize=1)
    return _map


def run_specs(specs, out_dir, /, *, jobs: int = 1, mapper=None, progress=None,
              keep_trajectory: bool = True) -> pd.DataFrame:
    """Run every spec not already finished under ``out_dir`` and return one record per spec, in order.

    Finished runs are reused (``cached`` True); each new run is stored as soon as it arrives, so
    an interrupted batch resumes where it stopped.  ``progress(record)`` is called per spec.
    Temporaries a killed run left under ``runs/`` (writer pid dead) are removed first; when the
    batch is interrupted the mapper is closed at once (a local pool stops its workers).
    """
    specs = list(specs)
    remove_stale_temporaries(Path(out_dir) / RUNS_DIR)
    mapper = mapper or local_map(jobs)
    records: dict[int, dict] = {}
    todo = []
    for i, spec in enumerate(specs):
        rec = load_cached(spec, out_dir, keep_trajectory=keep_trajectory)
        if rec is None:
            todo.append(i)
        else:
            records[i] = {**rec, "cached": True}
            if progress is not None:
                progress(records[i])
    by_key = {specs[i].key(): i for i in todo}
    results = iter(mapper(_compute_star, [(specs[i], keep_trajectory) for i in todo]))
    try:
        for rec, traj in results:
            i = by_key[rec["key"]]
            if not rec.get("error"):
                store(specs[i], rec, traj, out_dir)
            records[i] = {**rec, "label": specs[i].label, "cached": False}
            if progress is not None:
                progress(records[i])
    finally:
        getattr(results, "close", lambda: None)()  # a generator's pool or client goes now, not at GC
    return pd.DataFrame.from_records([records[i] for i in range(len(specs))])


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
