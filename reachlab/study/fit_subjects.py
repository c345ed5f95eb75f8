"""``reachlab fit``: which mix of cost terms explains each subject's reaches (inverse optimal control).

For each subject (their own body from ``subjects.csv``) × target, :func:`run_fit` fits the weights
of the terms to the mean of the subject's trials (:func:`reachlab.inverse.weight_fit.fit_weights`), and,
with ``cross_validation``, predicts held-out data: leave-one-target-out (fitted jointly on the
subject's other targets, D at this target), leave-one-trial-out (fitted on the other trials at
this target, D against the trial left out, averaged over folds), against every single term and
each of the paper's strategies (constrained, equal weights of their terms; min Error itself:
:func:`reachlab.study.fit_units.comparators`); with ``bootstrap``
B > 0, percentile CIs of the weights over resamples of the trials.  Each unit of work is cached
under ``out_dir/units/`` (:mod:`reachlab.study.fit_units`), so a re-run computes only what is
missing.

Outputs in ``out_dir``: ``fit.parquet`` (schema: :func:`fit_columns`, ``docs/CONTRACTS.md``) and the
tables ``fit_weights``, ``fit_summary``, ``fit_heldout`` (CSV/MD/LaTeX under ``tables/``,
:mod:`reachlab.study.fit_tables`).  A subject or target that cannot be fitted (no trials, no data
at a target, an inner solve error) gets a row whose ``error`` says why; the others are fitted.

Leave-one-trial-out comparators are simulated from the start (mean onset posture and duration)
of all the subject's trials at the target, the fitted mix from the start of its training trials:
the comparators see a little more of the held-out trial, which can only favour them.  Every
simulation starts from the reference's mean onset posture moved 1e-6 rad inside the joint ranges
(:func:`reachlab.study.fit_units._reference`: measured postures can sit a hair beyond a bound).

Units
-----
Weights dimensionless; discrepancies D as :mod:`reachlab.inverse.discrepancy` (dimensionless).
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from reachlab._version import __version__
from reachlab.body.targets import check_target
from reachlab.errors import ParameterError
from reachlab.ingest.layout import TRIALS_FILE, load_trials, reaches
from reachlab.inverse.weight_fit import check_terms
from reachlab.io.atomic import OutputError, atomic_path
from reachlab.io.subjects import read_subjects
from reachlab.settings import FitSettings, SimulationSettings
from reachlab.stats.tables import synthetic_reference, write_table
from reachlab.study.cluster import dask_map
from reachlab.study.fit_tables import fit_tables
from reachlab.study.fit_quality import QUALITY_COLUMNS, best_single, check_quality, failures
from reachlab.study.fit_units import TERM_PREFIX, FitUnit, comparators, run_units, slug, trial_digests
from reachlab.study.workspace import TABLES_DIR
from reachlab.trajectory.metadata import SYNTHETIC_KEY, VERSION_KEY
from reachlab.vocabulary import TARGETS

FIT_FILE = "fit.parquet"
KIND_KEY, TERMS_KEY, TESTS_KEY = b"reachlab.kind", b"reachlab.terms", b"reachlab.tests"
#: the columns of ``fit.parquet`` that do not depend on the terms (see :func:`fit_columns` for the order)
ID_COLUMNS = ("subject", "target", "n_trials")
STATUS_COLUMNS = ("converged", *QUALITY_COLUMNS, "method", "n_inner", "error")
FIT_COLUMNS = (*ID_COLUMNS, "n_bootstrap", "discrepancy", "heldout_fitted", "lotrial_fitted", *STATUS_COLUMNS)


def weight_column(term: str) -> str:
    """``w_<term>`` (file-safe: ``w_torque_change``; a plug-in ``file.py:Name`` → ``w_name``)."""
    return f"w_{slug(term)}"


def fit_columns(terms) -> list[str]:
    """Every column of ``fit.parquet`` for ``terms``, in order (``docs/CONTRACTS.md``)."""
    w = [weight_column(t) for t in terms]
    comps = list(comparators(terms))
    return [*ID_COLUMNS, *w, *(f"{c}_{side}" for c in w for side in ("lo", "hi")), "n_bootstrap", "discrepancy",
            "heldout_fitted", *(f"heldout_{c}" for c in comps), "lotrial_fitted", *(f"lotrial_{c}" for c in comps),
            *STATUS_COLUMNS]


@dataclass(frozen=True, eq=False)
class FitResult:
    """What :func:`run_fit` wrote: ``table`` (``fit.parquet``), ``tables`` (name → DataFrame), ``failed``.

    Attributes
    ----------
    table : one row per subject × target (:func:`fit_columns`).
    tables : ``{"fit_weights", "fit_summary", "fit_heldout"}`` DataFrames.
    failed : the rows of ``table`` with an ``error`` (subject, target, error).
    flagged : the fitted rows that are not converged, with why (:func:`reachlab.study.fit_quality.failures`).
    terms : the fitted terms; out_dir : where everything is; computed, cached : units run / reused.
    """

    table: pd.DataFrame = field(repr=False)
    tables: dict = field(repr=False)
    failed: pd.DataFrame = field(repr=False)
    terms: tuple = ()
    out_dir: Path = Path(".")
    computed: int = 0
    cached: int = 0
    flagged: pd.DataFrame = field(default_factory=pd.DataFrame, repr=False)

    def __repr__(self) -> str:
        ok = self.table[self.table["error"] == ""]
        return (f"FitResult({ok['subject'].nunique()} subjects × {self.table['target'].nunique()} targets fitted, "
                f"terms {', '.join(self.terms)}; {len(self.failed)} failed, {len(self.flagged)} not converged; "
                f"{self.computed} units computed, {self.cached} reused → {self.out_dir})")

    def _repr_html_(self) -> str:
        cols = ["subject", "target", *(weight_column(t) for t in self.terms), "discrepancy", "heldout_fitted", "error"]
        return f"<p>{self.__repr__()}</p>" + self.table[cols].to_html(index=False, float_format="{:.3g}".format)


def check_fit_terms(terms, /, *, where: str = "terms") -> tuple[str, ...]:
    """``terms`` (a list or ``"power,com"``) as ≥ 2 distinct known cost terms; a one-line ParameterError naming ``where``."""
    items = [t.strip() for t in terms.split(",")] if isinstance(terms, str) else [str(t).strip() for t in terms]
    items = [t for t in items if t]
    if len(set(items)) < 2:
        raise ParameterError(f"{where}: nothing to fit: expected at least two terms, got {items}")
    try:
        return check_terms(items)
    except ParameterError as exc:
        raise ParameterError(f"{where}: {str(exc).removeprefix('cost: ').removeprefix('terms: ')}") from None


def _seed(seed: int, subject: str, target: str) -> list[int]:
    return [seed, int(hashlib.sha256(f"{subject}\0{target}".encode()).hexdigest()[:8], 16)]


def _select_targets(ok: pd.DataFrame, targets, processed_dir) -> list[str]:
    present = [t for t in TARGETS if t in set(ok["target"])]
    if not present:
        raise ParameterError(f"{Path(processed_dir) / TRIALS_FILE}: no ok reach trials to fit (run 'reachlab ingest')")
    asked = [targets] if isinstance(targets, str) else list(targets)
    if asked == ["all"]:
        return present
    chosen = [check_target(t) for t in asked]
    for t in chosen:
        if t not in present:
            raise ParameterError(f"{Path(processed_dir) / TRIALS_FILE}: target {t!r} has no processed data "
                                 f"(ok reach trials at {present})")
    return list(dict.fromkeys(chosen))


def _units(base: dict, subject: str, by_target: dict, settings: FitSettings, digests: dict) -> list[FitUnit]:
    """Every unit of one subject (``by_target``: target → trial ids with data)."""
    def unit(kind, target, train, heldout=(), fold=""):
        used = sorted({i for _, ids in (*train, *heldout) for i in ids})
        return FitUnit(kind, subject, target, fold, tuple(train), tuple(heldout),
                       digests=tuple((i, digests[i]) for i in used), **base)
    out = []
    for target, ids in by_target.items():
        out.append(unit("fit", target, [(target, ids)]))
        if settings.cross_validation:
            out.append(unit("comparators", target, [(target, ids)]))
            if len(ids) >= 2:
                out += [unit("trial", target, [(target, tuple(i for i in ids if i != k))], [(target, (k,))], k)
                        for k in ids]
            others = [(t, v) for t, v in by_target.items() if t != target]
            if others:
                out.append(unit("loto", target, others, [(target, ids)]))
        if settings.bootstrap and len(ids) >= 2:
            rng = np.random.default_rng(_seed(settings.seed, subject, target))
            for b in range(settings.bootstrap):
                pick = tuple(sorted(ids[i] for i in rng.integers(0, len(ids), len(ids))))
                out.append(unit("bootstrap", target, [(target, pick)], fold=f"b{b:03d}"))
    return out


def plan_fit(processed_dir, subjects: pd.DataFrame, /, *, terms, targets="all", settings: FitSettings = FitSettings(),
             simulation: SimulationSettings | None = None, source: str = "subjects.csv"):
    """``(units, cells)``: every unit of work, and per (subject, target) its trial ids or the reason it has none."""
    trials = load_trials(processed_dir)
    ok = trials[reaches(trials)]
    chosen = _select_targets(ok, targets, processed_dir)
    base = {"body": None, "terms": tuple(terms), "method": settings.method,
            "search": (settings.max_inner_solves, settings.grid_step, settings.start_grid_step,
                       settings.start_max_iter, settings.outer_starts, settings.hypergradient_tol, settings.duration),
            "weights": (settings.angles_per_rad, settings.hand_per_m, settings.com_per_m),
            "simulation": simulation or SimulationSettings(), "processed_dir": str(processed_dir),
            "inner_solver": settings.inner_solver}
    units, cells = [], {}
    where = Path(processed_dir) / TRIALS_FILE
    for row in subjects.itertuples(index=False):
        s = str(row.subject)
        mine = ok[ok["subject"].astype(str) == s]
        by_target = {t: tuple(mine.loc[mine["target"] == t, "trial_id"].astype(str)) for t in chosen}
        for t, ids in by_target.items():
            cells[(s, t)] = (ids, "" if ids else (f"subject {s!r} has no ok reach trials in {where}" if mine.empty
                                                  else f"subject {s!r} has no processed data at target {t!r}"))
        by_target = {t: ids for t, ids in by_target.items() if ids}
        if by_target:
            body = dict(base, body=(float(row.mass_kg), float(row.height_m), str(row.sex)))
            units += _units(body, s, by_target, settings, trial_digests(processed_dir, mine))
    known = set(subjects["subject"].astype(str))
    for s in sorted(set(ok["subject"].astype(str)) - known):
        for t in chosen:
            cells[(s, t)] = ((), f"subject {s!r} has trials in {where} but no row in {source}")
    return units, cells


def _ci(values: list[float], level: float) -> tuple[float, float]:
    if len(values) < 2:
        return np.nan, np.nan
    lo, hi = np.quantile(values, [(1 - level) / 2, (1 + level) / 2])
    return float(lo), float(hi)


def _num(v) -> float:
    return np.nan if v is None else float(v)


def _row(subject, target, ids, reason, recs, terms, settings: FitSettings) -> dict:
    """One ``fit.parquet`` row from the unit records of that subject × target."""
    row = dict.fromkeys(fit_columns(terms), np.nan)
    row.update(subject=subject, target=target, n_trials=len(ids), n_bootstrap=0, converged=pd.NA,
               method=settings.method, n_inner=0, error=reason, quality="")
    by_kind: dict = {}
    for rec in recs:
        by_kind.setdefault(rec["kind"], []).append(rec)
    errors = [f"{r['kind']}{' ' + r['fold'] if r['fold'] else ''}: {r['error']}" for r in recs if r.get("error")]
    fit = (by_kind.get("fit") or [None])[0]
    if fit is not None and not fit.get("error"):
        row.update({weight_column(t): _num(fit["weights"][t]) for t in terms})
        row.update(discrepancy=_num(fit["discrepancy"]), converged=bool(fit["converged"]), n_inner=int(fit["n_inner"]),
                   kkt_residual=_num(fit.get("kkt_residual")), quality="; ".join(fit.get("failures", [])))
    boots = [r for r in by_kind.get("bootstrap", []) if not r.get("error")]
    row["n_bootstrap"] = len(boots)
    for t in terms:
        row[f"{weight_column(t)}_lo"], row[f"{weight_column(t)}_hi"] = _ci([r["weights"][t] for r in boots],
                                                                           settings.ci_level)
    loto = [r for r in by_kind.get("loto", []) if not r.get("error")]
    if loto:
        row["heldout_fitted"] = _num(loto[0]["heldout"])
    comp = [r for r in by_kind.get("comparators", []) if not r.get("error")]
    folds = [r for r in by_kind.get("trial", []) if not r.get("error")]
    if comp:
        row.update({f"heldout_{c}": _num(v) for c, v in comp[0]["heldout"].items()})
    if folds and len(folds) == len(by_kind.get("trial", [])):
        row["lotrial_fitted"] = float(np.mean([_num(r["heldout"]) for r in folds]))
        if comp:
            for c, per in comp[0]["per_trial"].items():
                row[f"lotrial_{c}"] = float(np.mean([_num(per[r["fold"]]) for r in folds]))
    if not row["error"] and errors:
        row["error"] = "; ".join(errors)
    singles = [f"heldout_{TERM_PREFIX}{slug(t)}" for t in terms]
    row["best_single"] = best_single(row, singles, fit.get("single_terms") if fit else None)
    return row


def assemble(cells: dict, units, records: dict, terms, settings: FitSettings) -> pd.DataFrame:
    """The ``fit.parquet`` table (one row per subject × target, in ``cells`` order) from the unit records."""
    per_cell: dict = {}
    for u in units:
        per_cell.setdefault((u.subject, u.target), []).append(records[u.key()] | {"fold": u.fold})
    rows = [_row(s, t, ids, reason, per_cell.get((s, t), []), terms, settings)
            for (s, t), (ids, reason) in cells.items()]
    df = pd.DataFrame(rows, columns=fit_columns(terms))
    df["converged"] = df["converged"].astype("boolean")
    df = check_quality(df, quality_ratio=settings.quality_ratio)
    for c in ("n_trials", "n_bootstrap", "n_inner"):
        df[c] = df[c].astype("int64")
    for c in ("subject", "target", "method", "error", "quality"):
        df[c] = df[c].astype(str)
    return df


def write_fit_table(df: pd.DataFrame, path, /, *, terms, synthetic: bool, alpha: float = 0.05,
                    correction: str = "holm") -> Path:
    """Write ``fit.parquet`` atomically with its metadata (kind, terms, version, synthetic flag, and the α and
    correction of the held-out tests)."""
    table = pa.Table.from_pandas(df, preserve_index=False)
    meta = {**(table.schema.metadata or {}), KIND_KEY: b"fit", TERMS_KEY: json.dumps(list(terms)).encode(),
            VERSION_KEY: __version__.encode(), SYNTHETIC_KEY: b"true" if synthetic else b"false",
            TESTS_KEY: json.dumps({"alpha": float(alpha), "correction": str(correction)}).encode()}
    with atomic_path(path, suffix=".parquet.tmp") as tmp:
        pq.write_table(table.replace_schema_metadata(meta), tmp)
    return Path(path)


def read_fit_table(path, /) -> pd.DataFrame:
    """Read ``fit.parquet``; ``attrs`` get ``terms``, ``synthetic`` and (when recorded) ``alpha``, ``correction``
    from its metadata."""
    table = pq.read_table(path)
    meta = table.schema.metadata or {}
    df = table.to_pandas()
    df.attrs.update(terms=tuple(json.loads(meta.get(TERMS_KEY, b"[]"))), synthetic=meta.get(SYNTHETIC_KEY) == b"true",
                    **json.loads(meta.get(TESTS_KEY, b"{}")))
    return df


def _write_all(writes: dict, out_dir: Path) -> None:
    """Call every writer of ``writes`` (name → function), the later ones even when one fails.

    Raises
    ------
    OutputError
        The first failure's, its ``detail`` naming every output not written (``fit.parquet``,
        ``tables/fit_heldout``, …); the units stay, so a rerun writes only the tables.
    """
    failed: dict[str, OutputError] = {}
    for name, write in writes.items():
        try:
            write()
        except OutputError as exc:
            failed[name] = exc
    if failed:
        first = next(iter(failed.values()))
        err = OutputError(first.errno, first.strerror, first.filename)
        err.detail = f"not written: {', '.join(failed)} in {out_dir}; the fitted units are kept, rerun to write them"
        raise err


def run_fit(processed_dir, subjects_csv, /, *, terms, targets="all", out_dir, settings: FitSettings = FitSettings(),
            simulation: SimulationSettings | None = None, jobs: int = 1, scheduler=None, progress=None,
            on_plan=None) -> FitResult:
    """Fit every subject × target of ``processed_dir`` and write ``fit.parquet`` and the tables (module docstring).

    Parameters
    ----------
    processed_dir : the ingest output; subjects_csv : the subjects table (each subject's body).
    terms : ≥ 2 cost terms (names or plug-ins); targets : ``"all"`` (those with data) or a list.
    out_dir : output folder (``fit.parquet``, ``tables/``, ``units/``).
    settings : :class:`~reachlab.settings.FitSettings`; simulation : the inner problems'.
    jobs : local worker processes; scheduler : a Dask address or client instead.
    progress : ``progress(record)`` per unit; on_plan : ``on_plan(n_units)`` once, before any runs.

    Raises
    ------
    ParameterError
        An unknown term or fewer than two (nothing to fit), no processed data, a target asked for
        that has no data, or both ``jobs`` > 1 and ``scheduler``.  Per-subject problems are rows.

    Units
    -----
    See the module docstring.
    """
    terms = check_fit_terms(terms)
    if scheduler is not None and jobs > 1:
        raise ParameterError("jobs/scheduler: give local jobs or a Dask scheduler, not both")
    subjects = read_subjects(subjects_csv)
    units, cells = plan_fit(processed_dir, subjects, terms=terms, targets=targets, settings=settings,
                            simulation=simulation, source=str(subjects_csv))
    if on_plan is not None:
        on_plan(len({u.key() for u in units}))
    out_dir = Path(out_dir)
    mapper = dask_map(scheduler) if scheduler is not None else None
    records = run_units(units, out_dir, jobs=jobs, mapper=mapper, progress=progress)
    table = assemble(cells, units, records, terms, settings)
    synthetic = synthetic_reference(processed_dir)
    tables = fit_tables(table, terms, alpha=settings.alpha, correction=settings.correction)
    writes = {FIT_FILE: lambda: write_fit_table(table, out_dir / FIT_FILE, terms=terms, synthetic=synthetic,
                                                alpha=settings.alpha, correction=settings.correction)}
    writes.update({f"{TABLES_DIR}/{name}": (lambda name=name, df=df: write_table(
        df, out_dir / TABLES_DIR, name, caption=df.attrs.get("caption"), synthetic=synthetic))
        for name, df in tables.items()})
    _write_all(writes, out_dir)
    cached = sum(bool(r.get("cached")) for r in records.values())
    return FitResult(table, tables, table.loc[table["error"] != "", ["subject", "target", "error"]].reset_index(
        drop=True), terms, out_dir, len(records) - cached, cached, failures(table))
