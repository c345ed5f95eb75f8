"""reachlab.io.atomic: temporary + rename, temporaries named after their writer, only dead writers' removed."""
from __future__ import annotations

import multiprocessing
import os
import signal
import subprocess
import time

import pytest

from reachlab.io import atomic


def _dead_pid() -> int:
    p = subprocess.Popen(["true"])
    p.wait()
    return p.pid


def test_a_temporary_carries_its_writers_pid(tmp_path):
    target = tmp_path / "sub" / "trials.parquet"
    with atomic.atomic_path(target, suffix=".parquet.tmp") as tmp:
        assert tmp.parent == target.parent and tmp.name.startswith(f".{os.getpid()}.trials.parquet.")
        assert tmp.name.endswith(".parquet.tmp") and atomic.temporary_owner(tmp) == os.getpid()
        tmp.write_text("done")
    assert target.read_text() == "done" and not tmp.exists()


def test_a_failed_write_removes_its_temporary_and_keeps_the_target(tmp_path):
    target = atomic.write_text(tmp_path / "a.json", "old")
    with pytest.raises(RuntimeError):
        with atomic.atomic_path(target) as tmp:
            tmp.write_text("half")
            raise RuntimeError("disk full")
    assert target.read_text() == "old" and os.listdir(tmp_path) == ["a.json"]


@pytest.mark.parametrize("name, owner", [
    (".123.trials.parquet.abcdefgh.parquet.tmp", 123),
    (".77.S01.2.parquet.12345678.parquet.tmp", 77),        # dots and digits in the target's name
    (".9.x.tmp", 9),
    (".trials.parquet.k3j2abcd.parquet.tmp", None),         # an older version's name: no writer known
    (".2024.tmp", None),
    ("trials.parquet", None),
])
def test_temporary_owner(name, owner):
    assert atomic.temporary_owner(name) == owner


def test_only_temporaries_of_dead_writers_are_removed(tmp_path):
    other = subprocess.Popen(["sleep", "30"])
    try:
        names = {"mine": f".{os.getpid()}.a.parquet.abcdefgh.parquet.tmp",
                 "live": f".{other.pid}.b.json.abcdefgh.tmp",
                 "dead": f".{_dead_pid()}.c.json.abcdefgh.tmp",
                 "legacy": ".d.json.abcdefgh.tmp",
                 "lock": ".reachlab.lock", "output": "c.json"}
        for n in names.values():
            (tmp_path / n).write_text("x")
        removed = atomic.remove_stale_temporaries(tmp_path)
        assert sorted(p.name for p in removed) == sorted([names["dead"], names["legacy"]])
        assert sorted(os.listdir(tmp_path)) == sorted(n for k, n in names.items() if k not in ("dead", "legacy"))
    finally:
        other.kill()
        other.wait()
    assert atomic.remove_stale_temporaries(tmp_path / "missing") == []


def test_another_runs_cleanup_does_not_break_a_write_in_progress(tmp_path):
    target = tmp_path / "trials.parquet"
    with atomic.atomic_path(target, suffix=".parquet.tmp") as tmp:
        tmp.write_text("written")
        assert atomic.remove_stale_temporaries(tmp_path) == []  # the writer (this process) is alive
    assert target.read_text() == "written"


def _write_forever(target, ready):
    with atomic.atomic_path(target) as tmp:
        tmp.write_text("half")
        ready.set()
        time.sleep(60)


def test_the_temporary_of_a_killed_writer_is_removed(tmp_path):
    ctx = multiprocessing.get_context("fork")
    ready = ctx.Event()
    writer = ctx.Process(target=_write_forever, args=(tmp_path / "out.json", ready))
    writer.start()
    assert ready.wait(20)
    tmp, = (p for p in tmp_path.iterdir() if p.name.endswith(".tmp"))
    assert atomic.temporary_owner(tmp) == writer.pid
    assert atomic.remove_stale_temporaries(tmp_path) == [] and tmp.exists()  # still being written
    os.kill(writer.pid, signal.SIGKILL)
    writer.join(10)
    assert atomic.remove_stale_temporaries(tmp_path) == [tmp] and not list(tmp_path.iterdir())


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o002, 0o664), (0o077, 0o600), (0o000, 0o666)])
def test_written_files_get_the_umasks_permissions(tmp_path, umask, mode):
    """A colleague or a web server can read what reachlab writes: the umask decides, as for open()."""
    import pandas as pd

    old = os.umask(umask)
    try:
        paths = [atomic.write_text(tmp_path / "a.json", "{}"),
                 atomic.write_csv(pd.DataFrame({"x": [1]}), tmp_path / "b.csv"),
                 atomic.write_parquet(pd.DataFrame({"x": [1]}), tmp_path / "c.parquet")]
        (tmp_path / "plain.txt").write_text("x")
    finally:
        os.umask(old)
    assert (tmp_path / "plain.txt").stat().st_mode & 0o777 == mode
    assert [oct(p.stat().st_mode & 0o777) for p in paths] == [oct(mode)] * 3


def test_current_umask_reads_without_changing_it():
    old = os.umask(0o027)
    try:
        assert atomic.current_umask() == 0o027 and atomic.current_umask() == 0o027
    finally:
        os.umask(old)
