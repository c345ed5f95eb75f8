"""Fault-test helpers (tests/ingest, tests/study): run a ``reachlab`` command in its own session, wait
until its pool workers are busy, kill it, and check that nothing of it survives (Linux ``/proc``)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

#: ``python -m reachlab.cli.main`` has no ``__main__`` guard, so the entry point is called directly
CLI = "import sys; from reachlab.cli.main import app; sys.argv[0] = 'reachlab'; app()"

needs_proc = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")


def processes() -> dict[int, tuple[str, int, int]]:
    """``pid -> (state, ppid, process group)`` of every process."""
    out = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                fields = (d / "stat").read_text().rpartition(")")[2].split()
            except OSError:
                continue
            out[int(d.name)] = (fields[0], int(fields[1]), int(fields[2]))
    return out


def alive(group: int) -> list[int]:
    """Live (not zombie) processes of a process group."""
    return sorted(p for p, (state, _, g) in processes().items() if g == group and state not in "ZX")


def children(pid: int) -> list[int]:
    return sorted(p for p, (state, ppid, _) in processes().items() if ppid == pid and state not in "ZX")


def start(args, log: Path) -> subprocess.Popen:
    """``reachlab ARGS`` in a new session (its own process group), output to ``log``."""
    with open(log, "w") as fh:
        return subprocess.Popen([sys.executable, "-c", CLI, *map(str, args)], stdout=fh, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, start_new_session=True)


def wait_until(condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(0.02)


def kill_when_busy(proc: subprocess.Popen, sig: int, busy, *, workers: int = 2, timeout: float = 30.0) -> list[int]:
    """Send ``sig`` to the command once it has ``workers`` pool processes and ``busy()`` holds; its workers."""
    try:
        wait_until(lambda: proc.poll() is not None or (len(children(proc.pid)) >= workers and busy()), timeout,
                   "the pool workers")
    except AssertionError:
        _kill_group(proc)
        raise
    assert proc.poll() is None, "the command finished before it could be killed: make the job bigger"
    found = children(proc.pid)
    os.kill(proc.pid, sig)
    return found


def assert_nothing_survives(proc: subprocess.Popen, within: float = 5.0) -> None:
    """The command exits and no process of its group is alive ``within`` seconds (stragglers are killed)."""
    try:
        proc.wait(within)
    except subprocess.TimeoutExpired:
        _kill_group(proc)
        raise AssertionError(f"the killed command did not exit within {within} s") from None
    deadline = time.monotonic() + within
    while alive(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    left = alive(proc.pid)
    if left:
        _kill_group(proc)
    assert not left, f"processes of the killed command still alive after {within} s: {left}"


def _kill_group(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait()


def run_to_end(args, log: Path, timeout: float = 60.0) -> int:
    """``reachlab ARGS`` to its end (killed with its group after ``timeout`` s); its exit code."""
    proc = start(args, log)
    try:
        return proc.wait(timeout)
    except subprocess.TimeoutExpired:
        _kill_group(proc)
        raise AssertionError(f"reachlab {' '.join(map(str, args))} did not finish in {timeout} s") from None


def tree(d: Path) -> dict[str, bytes]:
    """Every file under ``d`` (dot files included) → its bytes."""
    return {p.relative_to(d).as_posix(): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def expected_code(sig: int) -> int:
    """Popen's return code of a command stopped by ``sig``: SIGKILL cannot be handled, SIGTERM exits 143."""
    return -signal.SIGKILL if sig == signal.SIGKILL else 128 + sig
