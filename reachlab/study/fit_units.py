"""The units of work of ``reachlab fit`` and their cache: one content-hashed record per unit.

A :class:`FitUnit` is one subject × target × fold: the trials it fits on (``train``, one
``(target, trial ids)`` pair per reference), those it predicts (``heldout``), the subject's
body, the terms and every setting that changes the answer.  Its :meth:`~FitUnit.key` is a
SHA-256 of all of that plus the processed trials' content digests (:func:`trial_digests`) and
the reachlab version, so a finished unit is found again under ``units/`` and an interrupted run
resumes with only what is missing (as :mod:`reachlab.simulation.runner` does for sweeps).

Kinds (:data:`KINDS`)
---------------------
``fit``         the weights fitted to the mean of all the subject's trials at the target;
``comparators`` each single term (the simplex vertex, constrained) and each of the paper's
                strategies simulated from that mean's start, D against the mean and every trial;
``trial``       leave-one-trial-out: fitted on the other trials, D against the trial left out;
``bootstrap``   fitted to a resample (with replacement) of the trials;
``loto``        leave-one-target-out: fitted jointly on the other targets, simulated from the
                held-out target's mean start, D against its mean.

Workers only compute (:func:`compute_unit` never raises for a bad unit: the record carries the
one-line reason in ``error``); the caller stores each record as it arrives (:func:`run_units`).

Shared work (:data:`DEPENDENT`): :func:`run_units` runs the ``fit`` units first; every other unit
of that subject then starts from their solution (:attr:`FitUnit.start`) instead of from scratch —
the folds' and resamples' searches from the fitted weights (no grid start), ``loto``'s from the
mean of the other targets' fitted weights, and every inner solve warm-started from the fitted
parameters x of its target (the comparators' too).  A unit whose fit failed fails with that
reason (and is retried with it).  Within a unit, a simulation already run with the same terms,
duration, weights, warm start and solver is reused (the cache of
:func:`reachlab.inverse.predict.simulate_reference`; e.g. the ``term_power`` and ``paper_power``
comparators are one simulation).

Units
-----
Weights dimensionless; D as :mod:`reachlab.inverse.discrepancy`; seconds s.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from reachlab._version import __version__
from reachlab.body.anthropometry import Subject
from reachlab.body.joints import inside_limits
from reachlab.body.model import build_body
from reachlab.errors import ParameterError
from reachlab.ingest.layout import trajectory_path
from reachlab.inverse import validate
from reachlab.inverse.discrepancy import DiscrepancyWeights, discrepancy
from reachlab.inverse.predict import predicted_discrepancy, simulate_reference
from reachlab.inverse.weight_fit import fit_weights
from reachlab.inverse.reference import reference_from_processed
from reachlab.io.resumable import jsonable, local_map, read_record, run_missing, write_record
from reachlab.settings import SimulationSettings
from reachlab.settings.fit import KKT_TOL
from reachlab.vocabulary import DOF_NAMES

UNITS_DIR = "units"
KINDS = ("fit", "comparators", "trial", "bootstrap", "loto")
#: kinds that start from the subject's ``fit`` units (module docstring)
DEPENDENT = ("comparators", "trial", "bootstrap", "loto")
#: comparator names: ``term_<slug>`` per fitted term, ``paper_<slug>`` per paper strategy
TERM_PREFIX, PAPER_PREFIX = "term_", "paper_"
#: a start posture is kept this far inside the joint ranges (rad): see :func:`_reference`
START_MARGIN_RAD = 1e-6


def slug(name: str) -> str:
    """A column- and file-safe form of a term or strategy name (``power+com`` → ``power_com``)."""
    shown = name.rpartition(":")[2] if ":" in name else name
    return re.sub(r"[^A-Za-z0-9]+", "_", shown).strip("_").lower() or "term"


def comparators(terms) -> dict[str, dict | None]:
    """``{comparator column name: weights}`` (None = min Error), as :func:`reachlab.inverse.validate.comparators`.

    Each single term (``term_<slug>``, weight 1) then each paper strategy (``paper_<slug>``: the
    constrained formulation with equal weights of its terms, ``paper_error`` min Error itself).
    """
    out = {}
    for name, w in validate.comparators(list(terms)).items():
        kind, _, what = name.partition(":")
        out[f"{TERM_PREFIX if kind == 'single' else PAPER_PREFIX}{slug(what)}"] = w
    return out


def trial_digests(processed_dir, trials) -> dict[str, str]:
    """``{trial_id: sha256}`` of each trial's processed trajectory file and the trials-row values a fit reads.

    ``trials``: rows of the processed ``trials`` table (``trial_id``, ``onset_idx``, ``contact_idx``,
    ``onset_s``, ``contact_s``, ``q0_*``).
    """
    cols = ["onset_idx", "contact_idx", "onset_s", "contact_s", *(f"q0_{n}" for n in DOF_NAMES)]
    out = {}
    for row in trials.to_dict("records"):
        h = hashlib.sha256(trajectory_path(processed_dir, str(row["trial_id"])).read_bytes())
        h.update(json.dumps([float(row[c]) for c in cols]).encode())
        out[str(row["trial_id"])] = h.hexdigest()
    return out


@dataclass(frozen=True)
class FitUnit:
    """Every input of one unit of work (picklable); see the module docstring.

    Attributes
    ----------
    kind : one of :data:`KINDS`.
    subject, target : the row of ``fit.parquet`` it belongs to (the held-out target for ``loto``).
    fold : ``""``, the trial left out (``trial``) or the resample number (``bootstrap``).
    train, heldout : ``((target, (trial_id, …)), …)`` references fitted on and predicted.
    body : ``(mass_kg, height_m, sex)``.
    terms : the cost terms.
    method : the outer search; ``weights`` the discrepancy's (angles, hand, com); ``search``
        ``(max_inner_solves, grid_step, start_grid_step, start_max_iter, outer_starts, hypergradient_tol, duration)``
        (:class:`~reachlab.settings.FitSettings`; the last three default to 1, the default hypergradient_tol and
        ``"measured"`` when left out).
    simulation : the inner problems' settings.
    digests : ``((trial_id, sha256), …)`` of every trial used (:func:`trial_digests`).
    inner_solver : the warm-started inner solves' solver (:class:`~reachlab.settings.FitSettings`).
    start : for the :data:`DEPENDENT` kinds, set by :func:`run_units` from the subject's fit records:
        ``(((term, w), …), ((target, (x…)), …))`` — the weights to start the search from and the
        fitted parameters per target (not part of the key: they follow from the fit units' inputs,
        which are the unit's own).
    processed_dir : where the trials are read (not part of the key: moving the folder keeps the cache).
    """

    kind: str
    subject: str
    target: str
    fold: str
    train: tuple
    heldout: tuple
    body: tuple
    terms: tuple
    method: str
    weights: tuple
    search: tuple = (24, 0.25, 0.5, 100, 3, KKT_TOL, "window")
    simulation: SimulationSettings = field(default_factory=SimulationSettings)
    digests: tuple = ()
    inner_solver: str = "newton"
    start: tuple = field(default=(), compare=False, repr=False)
    processed_dir: str = field(default="", compare=False)

    def key(self) -> str:
        """Content hash of everything that determines the unit's record."""
        d = {"kind": self.kind, "subject": self.subject, "target": self.target, "fold": self.fold,
             "train": self.train, "heldout": self.heldout, "body": self.body, "terms": self.terms,
             "method": self.method if self.kind != "comparators" else "", "weights": self.weights,
             "search": self.search if self.kind != "comparators" else tuple(self.search[6:]),
             "simulation": self.simulation.run_fields(0), "digests": self.digests, "inner_solver": self.inner_solver,
             "starts_from_fit": self.kind in DEPENDENT, "version": __version__}
        return hashlib.sha256(json.dumps(d, sort_keys=True, default=repr).encode()).hexdigest()

    def stem(self) -> str:
        """File name (no suffix) of the unit's record under ``units/``."""
        fold = f"__{slug(self.fold)}" if self.fold else ""
        return f"{slug(self.subject)}__{self.target}__{self.kind}{fold}__{self.key()[:12]}"


_BODIES: dict = {}


def _body(unit: FitUnit):
    """The unit's body, holding the simulation's ``hand_load_kg`` in the right hand."""
    k = (*unit.body, unit.simulation.hand_load_kg)
    if k not in _BODIES:
        _BODIES[k] = build_body(Subject(*unit.body), hand_load_kg=k[-1])
    return _BODIES[k]


def _reference(unit: FitUnit, target: str, ids):
    """The reference of ``ids``, its start posture moved inside the body's joint ranges.

    A measured onset posture can sit on or a hair beyond a Table 1 bound (ingested trials: up to
    ~1e-3 rad); the simulation cannot start outside the ranges (its t = 0 range rows would be
    violated whatever the parameters), so the start is clipped to START_MARGIN_RAD inside them.
    """
    ref = reference_from_processed(unit.processed_dir, unit.subject, target, trial_ids=list(ids),
                                   subsample=_duration(unit) == "window")
    return dataclasses.replace(ref, q0_rad=inside_limits(ref.q0_rad, margin_rad=START_MARGIN_RAD))


def _start_x(unit: FitUnit, target: str):
    """The fitted parameters x at ``target`` from :attr:`FitUnit.start` (None without)."""
    if not unit.start:
        return None
    xs = dict(unit.start[1])
    return np.array(xs[target], dtype=float) if target in xs else None


def _fit(unit: FitUnit, refs):
    """fit_weights on ``refs`` (jointly when several): the multi-start hypergradient search from the start grid, or
    from :attr:`FitUnit.start` (its weights the one start, the fitted x per reference the warm starts)."""
    max_solves, grid_step, start_step, start_iter, *more = unit.search
    starts, kkt_tol, duration = (more + [1, KKT_TOL, "measured"][len(more):])[:3]
    ref = refs if len(refs) > 1 else refs[0]
    start = {}
    if unit.start:
        start = dict(w0=np.array([dict(unit.start[0])[t] for t in unit.terms]),
                     x0=[_start_x(unit, r.target) for r in refs])
    return fit_weights(_body(unit), ref, unit.terms, settings=unit.simulation, weights=DiscrepancyWeights(*unit.weights),
                       method=unit.method, max_inner_solves=int(max_solves), grid_step=float(grid_step),
                       start_grid_step=float(start_step), start_max_iter=int(start_iter), starts=int(starts),
                       kkt_tol=float(kkt_tol), duration=str(duration), inner_solver=unit.inner_solver, **start)


def _fit_record(fit, refs) -> dict:
    return {"weights": dict(fit.weights), "discrepancy": float(fit.discrepancy), "converged": bool(fit.converged),
            "n_inner": int(fit.n_inner_solves), "method": fit.method, "message": fit.message,
            "kkt_residual": float(fit.kkt_residual), "failures": list(fit.failures),
            "single_terms": dict(fit.single_terms), "windows": [[w.start, w.end] for w in fit.windows],
            "starts": [list(s) for s in fit.starts],
            "x": {r.target: [float(v) for v in sim.x] for r, sim in zip(refs, fit.simulations)}}


def _duration(unit: FitUnit) -> str:
    return str(unit.search[6]) if len(unit.search) > 6 else "measured"


def _predict(unit: FitUnit, weights: dict, ref) -> float:
    """D against ``ref`` of the constrained simulation with ``weights`` from ``ref``'s start."""
    return predicted_discrepancy(_body(unit), ref, weights, unit.terms, settings=unit.simulation,
                                 dweights=DiscrepancyWeights(*unit.weights), duration=_duration(unit),
                                 x0=_start_x(unit, ref.target), solver=unit.inner_solver)[0]


def _comparators(unit: FitUnit) -> dict:
    """Each comparator simulated once from the start of all the trials; D against their mean and each trial."""
    (target, ids), = unit.train
    full = _reference(unit, target, ids)
    singles = {tid: _reference(unit, target, (tid,)) for tid in ids}
    dw, body, x0 = DiscrepancyWeights(*unit.weights), _body(unit), _start_x(unit, target)
    heldout, per_trial, converged, cache = {}, {}, {}, {}
    for name, w in comparators(unit.terms).items():
        sim, win = simulate_reference(body, full, w, settings=unit.simulation, duration=_duration(unit), cache=cache,
                                      x0=x0, solver=unit.inner_solver)
        heldout[name] = discrepancy(sim, full, weights=dw, body=body, window=win)
        per_trial[name] = {tid: discrepancy(sim, ref, weights=dw, body=body, window=win)
                           for tid, ref in singles.items()}
        converged[name] = bool(sim.converged)
    return {"heldout": heldout, "per_trial": per_trial, "comparator_converged": converged}


def _compute(unit: FitUnit) -> dict:
    if unit.kind == "comparators":
        return _comparators(unit)
    refs = [_reference(unit, t, ids) for t, ids in unit.train]
    fit = _fit(unit, refs)
    rec = _fit_record(fit, refs)
    if unit.kind == "trial":
        (target, ids), = unit.heldout
        rec["heldout"] = discrepancy(fit.simulation, _reference(unit, target, ids),
                                     weights=DiscrepancyWeights(*unit.weights), body=_body(unit),
                                     window=fit.windows[0])
    elif unit.kind == "loto":
        (target, ids), = unit.heldout
        rec["heldout"] = _predict(unit, fit.weights, _reference(unit, target, ids))
    return rec


def compute_unit(unit: FitUnit) -> dict:
    """The record of one unit (pure: writes nothing). Never raises for a bad unit: ``error`` says why.  Under
    :func:`run_units` the warnings it raises travel back and are raised again where the records are collected."""
    t0 = time.perf_counter()
    head = {"key": unit.key(), "kind": unit.kind, "subject": unit.subject, "target": unit.target, "fold": unit.fold}
    try:
        rec = _compute(unit)
    except Exception as exc:  # recorded with its reason; the other units go on
        reason = " ".join(str(exc).split()) or type(exc).__name__
        return {**head, "error": f"{type(exc).__name__}: {reason}" if not isinstance(exc, ParameterError)
                else reason, "seconds": time.perf_counter() - t0}
    return {**head, **jsonable(rec), "error": "", "seconds": time.perf_counter() - t0}


def load_unit(unit: FitUnit, out_dir) -> dict | None:
    """The stored record of ``unit`` (None when missing, failed or from other inputs; None with a
    :class:`~reachlab.io.resumable.CacheWarning` when unreadable or edited since it was written)."""
    return read_record(Path(out_dir) / UNITS_DIR / f"{unit.stem()}.json", unit.key(), what="cached fit unit",
                       rerun="re-run 'reachlab fit'")


def store_unit(unit: FitUnit, rec: dict, out_dir) -> Path:
    """Write a finished unit's record atomically (NaN as null) with its content digest."""
    return write_record(Path(out_dir) / UNITS_DIR / f"{unit.stem()}.json", rec)


def _compute_pair(unit: FitUnit):
    return compute_unit(unit), None


def _with_start(unit: FitUnit, fits: dict) -> FitUnit | str:
    """``unit`` with :attr:`FitUnit.start` from the fit records ``fits`` (``{target: record}`` of its subject), or
    the reason it cannot start (a fit it needs failed)."""
    need = [unit.target] if unit.kind != "loto" else [t for t, _ in unit.train] + [unit.target]
    for t in need:
        rec = fits.get(t)
        if rec is None or rec.get("error"):
            return f"the fit unit at target {t!r} it starts from failed: {rec['error'] if rec else 'not run'}"
        if "x" not in rec or set(rec.get("weights", {})) != set(unit.terms):
            return unit  # a record without the solution (made by hand): from scratch
    w = [[float(fits[t]["weights"][k]) for k in unit.terms] for t in need[:-1 if unit.kind == "loto" else None]]
    weights = tuple(zip(unit.terms, np.mean(w, axis=0).tolist()))
    xs = tuple((t, tuple(fits[t]["x"][t])) for t in need)
    return dataclasses.replace(unit, start=(weights, xs))


def run_units(units, out_dir, /, *, jobs: int = 1, mapper=None, progress=None) -> dict[str, dict]:
    """Run every unit not already finished under ``out_dir``; ``{key: record}`` (``cached`` True when reused).

    Units with equal keys run once.  Successful records are stored as they arrive (so an
    interrupted run resumes); failed ones are kept in memory only and retried next time.
    ``progress(record)`` is called once per unit.  The ``fit`` units run first, then the others,
    started from them (module docstring), so the order holds with any number of jobs.  Each pass
    is :func:`reachlab.io.resumable.run_missing`: ``units/`` is locked while inside, so a second
    ``fit`` into the same folder waits for the first and then reuses its units.
    """
    mapper = mapper or local_map(jobs)

    def run(items):
        return run_missing(items, Path(out_dir) / UNITS_DIR, key=FitUnit.key, load=lambda u: load_unit(u, out_dir),
                           compute=_compute_pair, store=lambda u, rec, _: store_unit(u, rec, out_dir),
                           mapper=mapper, progress=progress)

    first = [u for u in units if u.kind not in DEPENDENT]
    records = run(first)
    fits: dict = {}
    for u in first:
        fits.setdefault(_family(u), {})[u.target] = records[u.key()]
    later, failed = [], {}
    for u in units:
        if u.kind in DEPENDENT:
            started = _with_start(u, fits.get(_family(u), {}))
            if isinstance(started, str):
                failed[u.key()] = {"key": u.key(), "kind": u.kind, "subject": u.subject, "target": u.target,
                                   "fold": u.fold, "error": started, "seconds": 0.0}
            else:
                later.append(started)
    for rec in failed.values():
        if progress is not None:
            progress(rec)
    return {**records, **failed, **run(later)}


def _family(unit: FitUnit) -> tuple:
    """What a unit shares with the fit units it starts from: the subject and every input but the trials."""
    return (unit.subject, unit.body, unit.terms, unit.method, unit.weights, unit.search, unit.inner_solver,
            json.dumps(unit.simulation.run_fields(0), sort_keys=True, default=repr))
