"""Processes shared by the commands that write folders: liveness, folder locks, worker pools, SIGTERM.

* :func:`pid_alive` — whether a process id belongs to a running process (a zombie counts as dead);
  :mod:`reachlab.io.atomic` names every temporary after its writer's pid and removes only those
  whose writer is dead.
* :func:`folder_lock` — an exclusive ``fcntl.flock`` lock on ``<folder>/.reachlab.lock`` (which
  holds the owner's pid while locked and is removed on release).  A second run into the same
  folder *waits* for the first one (up to ``timeout`` seconds, :data:`LOCK_TIMEOUT_S` by default)
  and then raises a :class:`~reachlab.errors.ParameterError` naming the folder and the pid using
  it (the command line's exit code 2).  The kernel drops the lock when its holder dies, even by
  ``kill -9``.  Without ``fcntl`` (Windows) there is no lock.
* :func:`worker_pool` — a :class:`~concurrent.futures.ProcessPoolExecutor` whose workers die
  with the process that started them (Linux ``prctl(PR_SET_PDEATHSIG, SIGKILL)``, and on every
  platform a watcher thread that notices a changed parent), ignore SIGINT (the parent stops
  them), die on SIGTERM (a forked worker does not keep the parent's :func:`sigterm_raises`
  handler) and are terminated at once when the ``with`` block ends with an exception.
* :func:`map_ordered` — a function over items on ``jobs`` such workers, results in the items' order;
  :func:`check_jobs` checks a ``jobs`` argument.
* :func:`sigterm_raises` — SIGTERM raises :class:`Terminated` in the main thread, as SIGINT raises
  :class:`KeyboardInterrupt`, so ``finally`` clauses run (temporaries removed, pools stopped);
  :func:`interrupt_exit_code` gives the shell convention 128 + signal (130, 143).

Units
-----
Seconds.
"""
from __future__ import annotations

import contextlib
import ctypes
import importlib
import os
import signal
import sys
import threading
import time
import warnings
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from reachlab.errors import ParameterError

try:
    import fcntl
except ImportError:  # not POSIX: folders are not locked
    fcntl = None

#: the lock file of a folder written by one run at a time
LOCK_FILE = ".reachlab.lock"
#: how long a run waits for another run's folder lock before giving up, s
LOCK_TIMEOUT_S = 600.0
#: how often a pool worker checks that its parent is alive, s
WATCH_INTERVAL_S = 0.5
#: how long a stopped worker gets between SIGTERM and SIGKILL, s
STOP_GRACE_S = 5.0
_PR_SET_PDEATHSIG = 1


class Terminated(BaseException):
    """SIGTERM received (raised in the main thread inside :func:`sigterm_raises`).

    A :class:`BaseException` like :class:`KeyboardInterrupt`, not an input error: the batch code
    that records failing trials or runs (``except Exception``) must let it through.
    """

    signum = signal.SIGTERM


class FolderBusyWarning(UserWarning):
    """A run waits for another process that holds the folder's lock."""


class WorkerWarning(UserWarning):
    """A warning raised while a run or fit unit was computed (perhaps in a worker process), raised again in the
    process that collects the results, so the command's summary can show and count it
    (:func:`recording_warnings`, :func:`replay_warnings`)."""


def recording_warnings(fn, *args):
    """``(fn(*args), [[category, message], …])``: the warnings ``fn`` raised, recorded (not shown) so they can travel
    back from a worker with its result; each distinct one once."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = fn(*args)
    seen = list(dict.fromkeys((type(w.message).__name__, str(w.message)) for w in caught))
    return result, [list(w) for w in seen]


def replay_warnings(caught) -> None:
    """Raise again, here, the warnings :func:`recording_warnings` recorded (as :class:`WorkerWarning`)."""
    for _, message in caught or ():
        warnings.warn(str(message), WorkerWarning, stacklevel=2)


def pid_alive(pid: int) -> bool:
    """Whether ``pid`` is a live process (of any user); zombies and pids ≤ 0 are not.

    Parameters
    ----------
    pid : process id.
    """
    if pid <= 0:
        return False
    if os.name == "nt":  # os.kill(pid, 0) would send CTRL_C_EVENT there: assume alive (keep its files)
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, belongs to someone else
        return True
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:  # no /proc (macOS) or it just went away
        return True
    return stat.rpartition(")")[2].split()[:1] not in (["Z"], ["X"])


def interrupt_exit_code(exc: BaseException) -> int:
    """The shell's exit code for a run stopped by ``exc``: 128 + signal (SIGINT 130, SIGTERM 143)."""
    signum = signal.SIGINT if isinstance(exc, KeyboardInterrupt) else getattr(exc, "signum", signal.SIGTERM)
    return 128 + int(signum)


@contextlib.contextmanager
def sigterm_raises():
    """While inside, SIGTERM raises :class:`Terminated` in the main thread (the first time; a second
    SIGTERM kills as usual).  Outside the main thread this does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        raise Terminated()
    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


# --- folder lock -------------------------------------------------------------------------------
def _holder(fd: int) -> str:
    text = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
    return f"pid {text}" if text.isdigit() else "another process"


def _try_lock(path: Path) -> tuple[int | None, str]:
    """``(fd, "")`` with the lock held on the file now at ``path``, or ``(None, who holds it)``."""
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        who = _holder(fd)
        os.close(fd)
        return None, who
    try:
        same = os.path.samestat(os.fstat(fd), os.stat(path))
    except FileNotFoundError:
        same = False
    if not same:  # the previous holder removed it as we opened it: lock the new one
        os.close(fd)
        return None, ""
    os.ftruncate(fd, 0)
    os.write(fd, f"{os.getpid()}\n".encode("ascii"))
    return fd, ""


def _acquire(folder: Path, timeout: float) -> int:
    path = folder / LOCK_FILE
    deadline, delay, warned = time.monotonic() + timeout, 0.02, False
    while True:
        fd, who = _try_lock(path)
        if fd is not None:
            return fd
        if who and time.monotonic() >= deadline:
            raise ParameterError(f"folder {folder} in use by {who}: expected no other reachlab run writing to "
                                 f"it, still locked ({path}) after waiting {timeout:g} s")
        if who and not warned:
            warnings.warn(f"folder {folder} in use by {who}; waiting up to {timeout:g} s for it to finish",
                          FolderBusyWarning, stacklevel=4)
            warned = True
        time.sleep(delay)
        delay = min(2 * delay, 0.25)


@contextlib.contextmanager
def folder_lock(folder, /, *, timeout: float = LOCK_TIMEOUT_S):
    """Hold the exclusive lock of ``folder`` (created) while inside; wait for another holder.

    Parameters
    ----------
    folder : the folder one run at a time may write.
    timeout : seconds to wait for another run's lock (0: do not wait).

    Raises
    ------
    ParameterError
        ``folder <dir> in use by pid N`` when the lock is still held after ``timeout``.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    if fcntl is None:
        yield folder / LOCK_FILE
        return
    fd = _acquire(folder, float(timeout))
    try:
        yield folder / LOCK_FILE
    finally:
        (folder / LOCK_FILE).unlink(missing_ok=True)  # while still locked: a waiter re-checks the inode
        fcntl.flock(fd, fcntl.LOCK_UN)
        os.close(fd)


# --- worker pools ------------------------------------------------------------------------------
def _set_pdeathsig() -> bool:
    """Linux: ask the kernel to SIGKILL this process when its parent dies. Returns whether it applied."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        return ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _watch_parent(owner: int, parent: int) -> None:
    while os.getppid() == parent and pid_alive(owner):
        time.sleep(WATCH_INTERVAL_S)
    os._exit(1)  # the pool's owner is gone: stop writing now


def die_with_parent(owner: int) -> None:
    """Pool initializer: this worker exits when ``owner`` (the process that made the pool) dies.

    Parameters
    ----------
    owner : pid of the process that created the pool.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the whole group: the owner stops us
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not the owner's handler (fork): terminate() ends us now
    _set_pdeathsig()
    parent = os.getppid()
    if not pid_alive(owner):  # died before the death signal was armed
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(owner, parent), name="reachlab-parent-watch", daemon=True).start()


def stop_pool(pool: ProcessPoolExecutor, *, grace: float = STOP_GRACE_S) -> None:
    """Cancel what is queued and end every worker now (SIGTERM, then SIGKILL after ``grace`` s).

    Uses the executor's private state (no public handle before Python 3.14): its processes, and
    its result pipe — a worker killed while sending a large result leaves the executor's manager
    thread waiting for the rest of the message forever (and the interpreter's exit waiting for that
    thread); closing this process's end of the pipe turns that into an end of file.
    """
    procs = list((getattr(pool, "_processes", None) or {}).values())
    results = getattr(pool, "_result_queue", None)
    manager = getattr(pool, "_executor_manager_thread", None)
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        p.terminate()
    deadline = time.monotonic() + grace
    for p in procs:
        p.join(max(deadline - time.monotonic(), 0.0))
        if p.exitcode is None:
            p.kill()
            p.join(1.0)
    writer = getattr(results, "_writer", None)
    if writer is not None:
        writer.close()
    if manager is not None:
        manager.join(grace)


@contextlib.contextmanager
def worker_pool(max_workers: int, *, preload=()):
    """A process pool whose workers die with this process; any exception in the block stops them at once.

    Parameters
    ----------
    max_workers : number of worker processes.
    preload : modules the workers need that are loaded on first use (``"scipy.signal"``): imported
        here, before the workers are forked, so they share them instead of each importing them.
    """
    for name in preload:
        importlib.import_module(name)
    pool = ProcessPoolExecutor(max_workers=max_workers, initializer=die_with_parent, initargs=(os.getpid(),))
    try:
        yield pool
    except BaseException:
        stop_pool(pool)
        raise
    pool.shutdown(wait=True)


def check_jobs(jobs, /, *, name: str = "jobs") -> int:
    """``jobs`` if it is a positive integer, else a :class:`~reachlab.errors.ParameterError` naming it."""
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ParameterError(f"{name}: expected a positive integer, got {jobs!r}")
    return jobs


def map_ordered(fn, items, /, *args, jobs: int = 1, on_result=None, preload=(), **kwargs) -> list:
    """``[fn(item, *args, **kwargs) for item in items]`` on ``jobs`` worker processes (1: in this one).

    Results come back in the order of ``items`` whatever the workers' order; ``on_result(result)``
    is called as each one arrives.  ``fn`` and its arguments must be picklable for ``jobs > 1``.
    """
    items = list(items)
    if check_jobs(jobs) == 1 or len(items) <= 1:
        out = []
        for item in items:
            out.append(fn(item, *args, **kwargs))
            if on_result is not None:
                on_result(out[-1])
        return out
    results: dict[int, object] = {}
    with worker_pool(min(jobs, len(items)), preload=preload) as pool:
        futures = {pool.submit(fn, item, *args, **kwargs): i for i, item in enumerate(items)}
        for fut in as_completed(futures):
            results[futures[fut]] = fut.result()
            if on_result is not None:
                on_result(results[futures[fut]])
    return [results[i] for i in range(len(items))]
