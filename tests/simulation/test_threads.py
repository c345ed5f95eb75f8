"""reachlab.simulation.threads: one BLAS thread inside the block, the caller's limits after it."""
from threadpoolctl import threadpool_info, threadpool_limits

from reachlab.simulation.threads import one_blas_thread, refresh


def _blas_threads():
    return [d["num_threads"] for d in threadpool_info() if d["user_api"] == "blas"]


def test_one_blas_thread_inside_restored_after():
    with threadpool_limits(limits=2, user_api="blas"):   # the caller's setting, as on this 2-core machine
        before = _blas_threads()
        with one_blas_thread():
            inside = _blas_threads()
        after = _blas_threads()
    assert inside and all(n == 1 for n in inside), inside
    assert after == before


def test_refresh_makes_a_new_controller_that_still_limits():
    refresh()
    with one_blas_thread():
        assert all(n == 1 for n in _blas_threads())
