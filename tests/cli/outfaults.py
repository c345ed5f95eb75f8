"""Output faults for the command-line tests: a folder made read-only or full by patching the system calls
reachlab's writers go through (the suite also runs as root, where ``chmod 0555`` stops nothing).

* :func:`read_only` — creating a file or folder under ``folder`` fails with ``EROFS`` (``os.open`` with
  ``O_CREAT``/``O_WRONLY``/``O_RDWR``, ``os.mkdir``), as on a read-only mount;
* :func:`full_disk` — files can be created but renaming a finished temporary onto its name under ``folder``
  fails with ``ENOSPC`` and no file name, as a ``write`` on a full disk does.
"""
from __future__ import annotations

import errno
import os
from pathlib import Path


def _inside(path, folder: Path) -> bool:
    try:
        p = Path(os.fsdecode(path)).resolve()
    except (TypeError, ValueError):
        return False
    return p == folder or folder in p.parents


def read_only(monkeypatch, folder) -> None:
    folder = Path(folder).resolve()
    real_open, real_mkdir = os.open, os.mkdir

    def fake_open(path, flags, mode=0o777, *, dir_fd=None):
        if flags & (os.O_CREAT | os.O_WRONLY | os.O_RDWR) and dir_fd is None and _inside(path, folder):
            raise OSError(errno.EROFS, os.strerror(errno.EROFS), os.fsdecode(path))
        return real_open(path, flags, mode, dir_fd=dir_fd)

    def fake_mkdir(path, mode=0o777, *, dir_fd=None):
        if dir_fd is None and _inside(path, folder) and not Path(path).exists():
            raise OSError(errno.EROFS, os.strerror(errno.EROFS), os.fsdecode(path))
        return real_mkdir(path, mode, dir_fd=dir_fd)

    monkeypatch.setattr(os, "open", fake_open)
    monkeypatch.setattr(os, "mkdir", fake_mkdir)


def full_disk(monkeypatch, folder) -> None:
    folder = Path(folder).resolve()
    real_replace = os.replace

    def fake_replace(src, dst, *, src_dir_fd=None, dst_dir_fd=None):
        if _inside(dst, folder):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_replace(src, dst, src_dir_fd=src_dir_fd, dst_dir_fd=dst_dir_fd)

    monkeypatch.setattr(os, "replace", fake_replace)


def leftovers(folder) -> list[str]:
    """Temporaries left anywhere under ``folder`` (there must be none: nothing half-written)."""
    return sorted(str(p) for p in Path(folder).rglob("*.tmp"))
