"""reachlab.processes: pid liveness, the folder lock, pools whose workers die with their parent, SIGTERM."""
from __future__ import annotations

import multiprocessing
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from reachlab import processes as pr
from reachlab.errors import ParameterError

FORK = multiprocessing.get_context("fork")
linux = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")


def _gone(pids, within: float) -> bool:
    deadline = time.monotonic() + within
    while any(pr.pid_alive(p) for p in pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    return not any(pr.pid_alive(p) for p in pids)


def test_pid_alive():
    assert pr.pid_alive(os.getpid()) and not pr.pid_alive(0) and not pr.pid_alive(-1)
    done = subprocess.Popen(["true"])
    done.wait()
    assert not pr.pid_alive(done.pid)


@linux
def test_a_zombie_is_not_alive():
    pid = os.fork()
    if pid == 0:
        os._exit(0)
    try:
        deadline = time.monotonic() + 10
        while Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[0] != "Z":
            assert time.monotonic() < deadline
            time.sleep(0.01)
        assert not pr.pid_alive(pid)
    finally:
        os.waitpid(pid, 0)


def test_interrupt_exit_codes():
    assert pr.interrupt_exit_code(KeyboardInterrupt()) == 130
    assert pr.interrupt_exit_code(pr.Terminated()) == 143
    assert not isinstance(pr.Terminated(), Exception)  # `except Exception` in the batches lets it through


def test_sigterm_raises_inside_only():
    before = signal.getsignal(signal.SIGTERM)
    with pytest.raises(pr.Terminated):
        with pr.sigterm_raises():
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(5)
    assert signal.getsignal(signal.SIGTERM) == before


def _hold(folder, seconds, ready):
    with pr.folder_lock(folder):
        ready.set()
        time.sleep(seconds)


def _holder(folder, seconds):
    ready = FORK.Event()
    p = FORK.Process(target=_hold, args=(folder, seconds, ready))
    p.start()
    assert ready.wait(20)
    return p


def test_folder_lock_waits_for_the_holder_then_takes_over(tmp_path):
    holder = _holder(tmp_path, 0.5)
    assert (tmp_path / pr.LOCK_FILE).read_text() == f"{holder.pid}\n"
    t = time.monotonic()
    with pytest.warns(pr.FolderBusyWarning, match=f"in use by pid {holder.pid}"):
        with pr.folder_lock(tmp_path, timeout=20):
            assert time.monotonic() - t > 0.3
            assert (tmp_path / pr.LOCK_FILE).read_text() == f"{os.getpid()}\n"
    holder.join()
    assert not (tmp_path / pr.LOCK_FILE).exists()


def test_folder_lock_timeout_names_the_folder_and_the_pid(tmp_path):
    holder = _holder(tmp_path, 30)
    try:
        with pytest.warns(pr.FolderBusyWarning), pytest.raises(
                ParameterError, match=rf"folder {tmp_path} in use by pid {holder.pid}: .* waiting 0.1 s"):
            with pr.folder_lock(tmp_path, timeout=0.1):
                pass
        os.kill(holder.pid, signal.SIGKILL)  # the kernel drops a dead holder's lock (its file stays)
        holder.join()
        with pr.folder_lock(tmp_path, timeout=0):
            pass
    finally:
        holder.kill()


def _sleep(seconds):
    time.sleep(seconds)
    return os.getpid()


def _pool_owner(queue, pdeathsig: bool):
    if not pdeathsig:
        pr._set_pdeathsig = lambda: False  # only the watcher thread (as on macOS)
    with pr.worker_pool(2) as pool:
        futures = [pool.submit(_sleep, 60) for _ in range(2)]
        time.sleep(0.5)
        queue.put(list(pool._processes))
        for f in futures:
            f.result()


@linux
@pytest.mark.parametrize("pdeathsig", [True, False], ids=["prctl", "watcher"])
def test_workers_die_with_a_killed_owner(pdeathsig):
    queue = FORK.Queue()
    owner = FORK.Process(target=_pool_owner, args=(queue, pdeathsig))
    owner.start()
    workers = queue.get(timeout=20)
    assert len(workers) == 2 and all(pr.pid_alive(w) for w in workers)
    os.kill(owner.pid, signal.SIGKILL)
    owner.join()
    try:
        assert _gone(workers, 3.0)
    finally:
        for w in workers:
            if pr.pid_alive(w):
                os.kill(w, signal.SIGKILL)


def test_an_exception_in_the_pool_block_stops_the_workers_now():
    t = time.monotonic()
    with pr.sigterm_raises(), pytest.raises(KeyboardInterrupt):  # forked workers must not keep this handler
        with pr.worker_pool(2) as pool:
            futures = [pool.submit(_sleep, 60) for _ in range(4)]
            time.sleep(0.3)
            workers = list(pool._processes)
            raise KeyboardInterrupt
    assert time.monotonic() - t < pr.STOP_GRACE_S - 1 and _gone(workers, 1.0)  # SIGTERM ended them, no SIGKILL
    assert all(f.cancelled() or f.done() for f in futures)


def test_a_pool_that_ends_normally_returns_its_results():
    with pr.worker_pool(2) as pool:
        pids = {pool.submit(_sleep, 0.01).result() for _ in range(3)}
    assert os.getpid() not in pids


def _square_after(x, delay):
    time.sleep(delay * (3 - x))   # later items finish first
    return x * x


def test_map_ordered_keeps_the_items_order_whatever_the_workers_order():
    from reachlab.processes import map_ordered

    seen = []
    assert map_ordered(_square_after, [0, 1, 2, 3], 0.05, jobs=2, on_result=seen.append) == [0, 1, 4, 9]
    assert sorted(seen) == [0, 1, 4, 9]
    assert map_ordered(_square_after, [2, 3], 0.0) == [4, 9]
    assert map_ordered(_square_after, [], 0.0, jobs=2) == []


@pytest.mark.parametrize("jobs", [0, -1, 1.5, True, "2"])
def test_check_jobs_names_the_parameter(jobs):
    from reachlab.errors import ParameterError
    from reachlab.processes import check_jobs

    with pytest.raises(ParameterError, match=r"workers: expected a positive integer, got"):
        check_jobs(jobs, name="workers")
