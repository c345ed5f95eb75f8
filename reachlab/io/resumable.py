"""Resumable work: one content-keyed record per item, verified on load, the missing items computed.

Used by simulations and sweeps (:mod:`reachlab.simulation.runner`, one record per run under
``runs/``) and by ``reachlab fit`` (:mod:`reachlab.study.fit_units`, one per unit under
``units/``).  Each item has a *key* (a SHA-256 of every input that determines its record); its
record is a JSON file that carries that key and a *content digest* (:func:`record_digest`, a
SHA-256 of the record's own canonical JSON).  On load (:func:`read_record`):

* a missing file, a failed record or one with another key counts as missing (recomputed);
* an unreadable file (not JSON) or one whose content no longer matches its digest (edited by
  hand, truncated by a copy, written by a version that did not digest it) is reported with a
  :class:`CacheWarning` naming the file and counts as missing, so it is recomputed and rewritten;
  ``strict=True`` (readers that never recompute) makes it a
  :class:`~reachlab.errors.FileFormatError` instead.

:func:`run_missing` runs the loop the callers share: under the folder's lock
(:func:`reachlab.processes.folder_lock`, as ``ingest`` takes it: a second run into the same
folder waits for the first and then finds its records, so nothing is computed twice), remove
the temporaries of dead writers, load what is finished, compute the rest with a ``map`` (a local
process pool, :func:`local_map`, or Dask's), store each result as it arrives (an interrupted
batch resumes where it stopped) and close the map at once if the consumer stops early.

Units
-----
Seconds (lock timeout).
"""
from __future__ import annotations

import functools
import hashlib
import json
import warnings
from pathlib import Path

import numpy as np

from reachlab.errors import FileFormatError
from reachlab.io.atomic import remove_stale_temporaries, write_text
from reachlab.processes import LOCK_TIMEOUT_S, folder_lock, recording_warnings, replay_warnings, worker_pool

#: the field of a stored record that holds its content digest
DIGEST_FIELD = "digest"


class CacheWarning(UserWarning):
    """A stored record could not be used (unreadable, or its content does not match its digest):
    it is ignored and recomputed."""


def jsonable(obj):
    """``obj`` with numpy scalars as Python ones, tuples as lists, dict keys as strings and
    non-finite floats as ``None`` (JSON has no NaN: read back as null).

    Examples
    --------
    >>> jsonable({"a": (np.float64(1.5), float("nan")), 2: np.int64(3)})
    {'a': [1.5, None], '2': 3}
    """
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        obj = obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


def record_digest(record: dict, /) -> str:
    """SHA-256 of ``record``'s canonical JSON (sorted keys, :func:`jsonable`), its digest field left out.

    Examples
    --------
    >>> record_digest({"key": "k", "x": [1.0]}) == record_digest({"x": (1.0,), "key": "k", "digest": "old"})
    True
    >>> record_digest({"key": "k", "x": [1.0]}) == record_digest({"key": "k", "x": [1.5]})
    False
    """
    body = {k: v for k, v in jsonable(record).items() if k != DIGEST_FIELD}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()


def file_digest(path, /) -> str:
    """SHA-256 of a file's bytes (for a record to vouch for a companion file, e.g. a trajectory)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def unusable(path, reason: str, /, *, strict: bool = False, what: str = "cached record",
             rerun: str = "re-run the command that made it") -> None:
    """Report a stored file that cannot be used: a :class:`CacheWarning` (ignored, recomputed), or with
    ``strict`` a :class:`~reachlab.errors.FileFormatError` saying to delete it and ``rerun``."""
    if strict:
        raise FileFormatError(f"{what} {reason}; delete it and {rerun} to recompute it", path=path) from None
    warnings.warn(f"{path}: {what} {reason}; ignored and recomputed", CacheWarning, stacklevel=3)


def read_record(path, key: str, /, *, strict: bool = False, what: str = "cached record",
                rerun: str = "re-run the command that made it") -> dict | None:
    """The finished record stored at ``path`` for ``key`` (its digest field removed), or None.

    None when the file is missing, holds a failed record (``error`` set) or another key; an
    unreadable file or a digest mismatch is reported (:func:`unusable`) and also gives None.

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "unit.json"
    >>> _ = write_record(path, {"key": "k1", "value": 2.0})
    >>> read_record(path, "k1")
    {'key': 'k1', 'value': 2.0}
    >>> read_record(path, "k2") is None   # another item's inputs
    True
    >>> _ = path.write_text(path.read_text().replace("2.0", "3.0"))   # edited by hand
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     read_record(path, "k1") is None, "does not match its content digest" in str(caught[0].message)
    (True, True)
    """
    path = Path(path)
    try:
        rec = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return None
    except (ValueError, OSError) as exc:
        unusable(path, f"unreadable ({type(exc).__name__}: {exc})", strict=strict, what=what, rerun=rerun)
        return None
    if not isinstance(rec, dict) or rec.get("error") or rec.get("key") != key:
        return None  # failed records are retried; other inputs are another item
    if rec.get(DIGEST_FIELD) != record_digest(rec):
        found = "has no content digest" if DIGEST_FIELD not in rec else "does not match its content digest"
        unusable(path, f"{found} (edited or damaged since it was written)", strict=strict, what=what, rerun=rerun)
        return None
    return {k: v for k, v in rec.items() if k != DIGEST_FIELD}


def write_record(path, record: dict, /) -> Path:
    """Atomically write ``record`` (:func:`jsonable`, sorted keys) with its content digest."""
    rec = jsonable(record)
    rec[DIGEST_FIELD] = record_digest(rec)
    return write_text(path, json.dumps(rec, indent=1, sort_keys=True))


def local_map(jobs: int, /, *, preload=()):
    """A ``map(fn, items)`` yielding results as they finish, on a local process pool (in-process for 1 job).

    The workers die with this process (:func:`reachlab.processes.worker_pool`, ``preload``
    modules imported in each) and are stopped at once when the consumer stops early (an
    exception, Ctrl-C, SIGTERM closes the generator).
    """
    def _map(fn, items):
        items = list(items)
        if jobs <= 1 or len(items) <= 1:
            yield from map(fn, items)
            return
        with worker_pool(jobs, preload=preload) as pool:
            yield from pool.map(fn, items, chunksize=1)
    return _map


def _recorded(compute, item):
    """``compute(item)`` with the warnings it raised recorded in the record's ``warnings`` (not shown where it ran:
    a worker's warnings travel back with its result and :func:`run_missing` raises them again, each once)."""
    (rec, payload), caught = recording_warnings(compute, item)
    return {**rec, "warnings": caught}, payload


def run_missing(items, folder, /, *, key, load, compute, store, mapper=None, progress=None,
                lock_timeout: float = LOCK_TIMEOUT_S) -> dict[str, dict]:
    """Load every finished item of ``folder``, compute the others, store each as it arrives.

    Parameters
    ----------
    items : the work; items with equal ``key(item)`` run once.
    folder : where the records live (locked while inside; its dead writers' temporaries removed).
    key : ``key(item) -> str``.
    load : ``load(item) -> record | None`` (None: compute it).
    compute : a picklable ``compute(item) -> (record, payload)``; the record holds ``"key"`` and
        ``"error"`` (empty when it succeeded) and never raises for a bad item.  The warnings it raises
        (on whichever worker) are recorded there and raised again here, once per item.
    store : ``store(item, record, payload)``, called for the successful ones only (failed items are
        kept in memory and retried next time).
    mapper : ``mapper(fn, items)`` yielding results in any order (default :func:`local_map` (1)).
    progress : ``progress(record)`` once per item, with ``cached`` set.
    lock_timeout : seconds to wait for another run holding ``folder``'s lock.

    Returns
    -------
    ``{key: record}`` with ``cached`` True for the loaded ones.
    """
    unique = {key(it): it for it in items}
    out: dict[str, dict] = {}
    with folder_lock(folder, timeout=lock_timeout):
        remove_stale_temporaries(folder)
        todo = []
        for k, item in unique.items():
            rec = load(item)
            if rec is None:
                todo.append(item)
                continue
            out[k] = {**rec, "cached": True}
            if progress is not None:
                progress(out[k])
        results = iter((mapper or local_map(1))(functools.partial(_recorded, compute), todo))
        try:
            for rec, payload in results:
                replay_warnings(rec.pop("warnings", ()))   # what the worker warned, said here once
                if not rec.get("error"):
                    store(unique[rec["key"]], rec, payload)
                out[rec["key"]] = {**rec, "cached": False}
                if progress is not None:
                    progress(out[rec["key"]])
        finally:
            getattr(results, "close", lambda: None)()  # a generator's pool or client goes now, not at GC
    return out
