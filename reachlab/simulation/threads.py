"""One BLAS thread for the solver's small matrices, without re-scanning the loaded libraries each call.

``threadpoolctl.threadpool_limits`` inspects every loaded shared library on each call (~3–6 ms, as
much as a quarter of a paper simulation); a :class:`threadpoolctl.ThreadpoolController` made once
and asked for ``limit`` costs ~10 µs.  The controller is made on first use (by then NumPy's and
SciPy's BLAS are loaded); :func:`refresh` forgets it (after loading another BLAS library).

Units
-----
None.
"""
from __future__ import annotations

import threading

from threadpoolctl import ThreadpoolController

_LOCK = threading.Lock()
_STATE: dict = {}


def _controller() -> ThreadpoolController:
    with _LOCK:
        ctl = _STATE.get("controller")
        if ctl is None:
            ctl = _STATE["controller"] = ThreadpoolController()
        return ctl


def one_blas_thread():
    """Context manager: BLAS on one thread inside (the caller's limits restored on exit).

    The solver's matrices are small (~10³ × 72): multi-threaded BLAS only adds synchronisation
    (measured 6× slower on 2 cores), so simulations run on one BLAS thread.
    """
    return _controller().limit(limits=1, user_api="blas")


def refresh() -> None:
    """Forget the cached controller (after loading another BLAS library, e.g. in a test)."""
    with _LOCK:
        _STATE.pop("controller", None)
