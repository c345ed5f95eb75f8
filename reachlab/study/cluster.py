"""Running simulation batches on a Dask cluster (optional extra ``reachlab[cluster]``).

Start a scheduler and workers with Dask's own commands, on one machine or many::

    dask scheduler                       # prints tcp://HOST:8786
    dask worker tcp://HOST:8786 --nworkers 2 --nthreads 1

then ``reachlab sweep … --scheduler tcp://HOST:8786``.  Workers need reachlab installed (and
any plug-in cost files at the same path); results come back to the client, which stores them,
so no shared filesystem is needed.
"""
from __future__ import annotations

import ctypes
import functools

from reachlab.errors import ParameterError

_TUNED = False


def tune_malloc() -> bool:
    """Undo Dask's ``MALLOC_TRIM_THRESHOLD_=65536`` for this worker process (glibc only).

    Dask's nanny starts workers with that setting, which also switches off glibc's dynamic mmap
    threshold: every medium-sized numpy temporary is then mmap'ed and unmapped again, and a
    simulation runs ~1.8× slower than in a plain process (measured).  Restoring large
    thresholds with ``mallopt`` gives the plain-process speed back.  Returns whether it applied.
    """
    global _TUNED
    if _TUNED:
        return True
    try:
        libc = ctypes.CDLL("libc.so.6")
        M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3
        ok = libc.mallopt(M_MMAP_THRESHOLD, 32 * 2**20) == 1 and libc.mallopt(M_TRIM_THRESHOLD, 64 * 2**20) == 1
    except (OSError, AttributeError):
        ok = False
    _TUNED = ok
    return ok


def _tuned_call(fn, item):
    tune_malloc()
    return fn(item)


def _distributed():
    try:
        import distributed  # the optional [cluster] extra (Dask)
    except ImportError:
        raise ParameterError('--scheduler needs Dask: pip install "reachlab[cluster]"') from None
    return distributed


def dask_map(scheduler):
    """A ``map(fn, items)`` for :func:`reachlab.simulation.runner.run_specs` on a Dask cluster.

    ``scheduler`` is an address (``tcp://HOST:PORT``) or a ``distributed.Client`` /
    ``LocalCluster``.  Results are yielded as they complete.
    """
    distributed = _distributed()

    def _map(fn, items):
        items = list(items)
        if not items:
            return
        own = not isinstance(scheduler, distributed.Client)
        try:
            client = distributed.Client(scheduler) if own else scheduler
        except OSError as exc:
            raise ParameterError(f"--scheduler: cannot connect to {scheduler!r} ({exc})") from None
        try:
            futures = client.map(functools.partial(_tuned_call, fn), items, pure=False)
            for fut in distributed.as_completed(futures):
                yield fut.result()
        finally:
            if own:
                client.close()
    return _map
