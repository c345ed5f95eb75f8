"""Write-to-temporary-then-rename helpers: no output is ever half-written.

A temporary is created beside its target as ``.<pid>.<name>.<random><suffix>`` (``suffix``
ends in ``.tmp``): the leading field is the writer's process id, so a later run can tell a
temporary left by a killed process (owner dead: removed by :func:`remove_stale_temporaries`)
from one another live process is still writing (kept).  The pid comes first because the
target's name may itself contain dots and digits.
"""
from __future__ import annotations

import contextlib
import errno
import os
import re
import tempfile
from pathlib import Path

from reachlab.processes import pid_alive

#: ``.<pid>.<rest>.tmp``: the writer's pid in a temporary's name
_OWNED = re.compile(r"^\.(?P<pid>[0-9]+)\..+\.tmp$")


def temporary_owner(path) -> int | None:
    """The pid that wrote the temporary ``path`` (``None``: not named by this module, e.g. an older
    version's ``.<name>.<random>.tmp``).

    Parameters
    ----------
    path : a temporary file's path or name.
    """
    m = _OWNED.match(Path(path).name)
    return int(m["pid"]) if m else None


def is_stale(path) -> bool:
    """Whether the temporary ``path`` may be removed: its writer is dead or unknown."""
    pid = temporary_owner(path)
    return pid is None or not pid_alive(pid)


def remove_stale_temporaries(folder, /) -> list[Path]:
    """Delete the temporaries (``.*.tmp``) of ``folder`` whose writer is no longer alive.

    Temporaries of live processes (another run writing the same folder) are kept.  Returns the
    removed paths, sorted; a missing folder has none.

    Parameters
    ----------
    folder : directory to clean (not recursive).
    """
    folder = Path(folder)
    if not folder.is_dir():
        return []
    removed = []
    for p in sorted(folder.glob(".*.tmp")):
        if p.is_file() and is_stale(p):
            p.unlink(missing_ok=True)
            removed.append(p)
    return removed


class OutputError(OSError):
    """Writing an output failed (read-only folder, full disk, a file where a folder is needed).

    An :class:`OSError` whose ``filename`` is the output reachlab meant to write (not a temporary's
    name); batches let it through instead of recording it against one trial or run, and the command
    line prints it as one line (:func:`fault_line`) with exit code 2.
    """


#: errno → the cause as a user reads it
_CAUSES = {errno.EROFS: "read-only file system", errno.EACCES: "permission denied (a read-only folder?)",
           errno.EPERM: "operation not permitted", errno.ENOSPC: "no space left on the device",
           errno.EDQUOT: "disk quota exceeded", errno.EFBIG: "file too large for the file system"}


def _blocking_file(path: Path) -> Path | None:
    """The first of ``path`` and its parents that exists and is not a folder (``None``: none)."""
    for p in (path, *path.parents):
        if p.exists():
            return None if p.is_dir() else p
    return None


def fault_cause(exc: OSError) -> str:
    """The cause of a failed write in words: ``read-only file system``, ``no space left on the device``,
    ``<path> exists and is a file, not a folder``, … (the system's message otherwise)."""
    path = Path(exc.filename) if exc.filename else None
    if exc.errno in (errno.EEXIST, errno.ENOTDIR) and path is not None:
        block = _blocking_file(path)
        if block is not None:
            return f"{block} exists and is a file, not a folder"
    if exc.errno in _CAUSES:
        return _CAUSES[exc.errno]
    text = exc.strerror or str(exc) or type(exc).__name__
    return text[:1].lower() + text[1:]


def fault_line(exc: OSError) -> str:
    """One line for the user: ``cannot write <path>: <cause>`` (``<path>`` omitted when unknown), then the
    error's ``detail`` if it has one (e.g. which tables were not written)."""
    where = f" {exc.filename}" if exc.filename else ""
    detail = getattr(exc, "detail", "")
    return f"cannot write{where}: {fault_cause(exc)}" + (f" ({detail})" if detail else "")


def check_writable(folder) -> Path:
    """Check, before any work, that files can be written in ``folder`` (or where it would be created).

    Raises
    ------
    OutputError
        ``folder`` or a parent is a file, or the nearest existing folder refuses a new file (read-only).
    """
    folder = Path(folder)
    block = _blocking_file(folder)
    if block is not None:
        code = errno.EEXIST if block == folder else errno.ENOTDIR
        raise OutputError(code, os.strerror(code), str(folder))
    existing = next(p for p in (folder, *folder.parents) if p.exists())
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{os.getpid()}.probe.", suffix=".tmp", dir=existing)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise output_error(exc, folder) from None
    return folder


def output_error(exc: OSError, path) -> OutputError:
    """``exc`` as an :class:`OutputError` naming ``path`` (the output, not its temporary)."""
    if isinstance(exc, OutputError):
        return exc
    name = exc.filename if exc.filename and exc.errno in (errno.EEXIST, errno.ENOTDIR) else str(path)
    return OutputError(exc.errno, exc.strerror or str(exc), name)


def make_folder(folder) -> Path:
    """``folder`` and its parents created (as ``mkdir -p``); a failure is an :class:`OutputError`."""
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise output_error(exc, folder) from None
    return folder


#: the mode of a new file before the umask, as ``open(path, "w")`` creates it
FILE_MODE = 0o666


def current_umask() -> int:
    """The process's umask, read without changing it where the system says it (Linux ``/proc``)."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except OSError:
        pass
    mask = os.umask(0o022)   # elsewhere: read by setting it back at once
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(path, *, suffix: str | None = None):
    """Yield a temporary path beside ``path``; rename it onto ``path`` on success.

    On any exception the temporary file is removed and ``path`` is untouched; an :class:`OSError`
    (read-only folder, full disk, a file in the way) becomes an :class:`OutputError` naming
    ``path``.  The file gets the
    permissions a plain ``open(path, "w")`` would give it (``0o666`` less the umask: 0644 under
    umask 022), not ``mkstemp``'s private 0600.

    Parameters
    ----------
    path : the final file.
    suffix : the temporary's suffix (default ``.tmp``; should end in ``.tmp``).
    """
    path = Path(path)
    make_folder(path.parent)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{os.getpid()}.{path.name}.", suffix=suffix or ".tmp", dir=path.parent)
    except OSError as exc:
        raise output_error(exc, path) from None
    tmp = Path(tmp)
    try:   # one try from the temporary's creation on: a signal (SIGTERM → exit) at any point removes it
        try:
            os.fchmod(fd, FILE_MODE & ~current_umask())   # mkstemp's 0600 → what open() would give (0644 under 022)
        finally:
            os.close(fd)
        yield tmp
        os.replace(tmp, path)
    except OSError as exc:
        raise output_error(exc, path) from None
    finally:
        tmp.unlink(missing_ok=True)


def write_text(path, text: str) -> Path:
    """Atomically write ``text`` to ``path``."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def write_parquet(df, path) -> Path:
    """Atomically write a DataFrame to Parquet (pyarrow)."""
    with atomic_path(path, suffix=".parquet.tmp") as tmp:
        df.to_parquet(tmp, engine="pyarrow", index=False)
    return Path(path)


def write_csv(df, path, **kwargs) -> Path:
    """Atomically write a DataFrame to CSV."""
    with atomic_path(path, suffix=".csv.tmp") as tmp:
        df.to_csv(tmp, index=False, **kwargs)
    return Path(path)
