"""Which reader a file needs: :func:`sniff_format` (from its extension and first bytes) and :func:`read_any`.

Anything reachlab cannot read is refused with a one-line :class:`~reachlab.errors.FileFormatError`
naming the file, what was expected and what arrived, so that a caller (ingest) can list the files
of a folder it cannot use.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from reachlab.errors import FileFormatError
from reachlab.io.c3d import read_c3d
from reachlab.io.force_plates import GRF_COLUMN, read_grf_mot
from reachlab.io.mot import read_mot
from reachlab.io.sensor_trial import read_sensor_trial
from reachlab.io.sto import read_orientations_sto
from reachlab.io.subjects import SUBJECT_COLUMNS, read_subjects
from reachlab.io.trc import read_trc

#: Bytes read to recognise a file.
SNIFF_BYTES = 65536
_SENSOR_TRIAL = re.compile(r"^#\s*format_version\s*:", re.IGNORECASE)


@dataclass(frozen=True)
class Format:
    """A file kind reachlab reads: its short name (used in refusals) and its reader ``reader(path)``."""

    name: str
    reader: Callable[[Any], Any]


#: Kind → :class:`Format`; :func:`sniff_format` returns one of these keys, :func:`read_any` calls the reader.
FORMATS = {
    "c3d": Format("C3D", read_c3d),
    "trc": Format("TRC", read_trc),
    "orientations-sto": Format("OpenSense quaternion .sto", read_orientations_sto),
    "grf-mot": Format("OpenSim ground-reaction .mot", read_grf_mot),
    "mot": Format("OpenSim .mot/.sto", read_mot),
    "sensor-trial": Format("reachlab sensor-trial", read_sensor_trial),
    "subjects": Format("subjects table", read_subjects),
}


def sniff_format(path, /) -> str:
    """The kind of file ``path`` is (a key of :data:`FORMATS`), from its extension and first bytes.

    ``.c3d`` files (or any file whose second byte is C3D's ``0x50`` key) are ``"c3d"``; text is
    recognised by content: ``PathFileType`` first line (TRC), a ``# format_version:`` preamble line
    (sensor trial), an ``endheader`` line (OpenSim: quaternion cells → ``"orientations-sto"``,
    ``*force_v[xyz]`` columns → ``"grf-mot"``, else ``"mot"``), or a header row with the subject
    columns.  Only the kind is decided here: the reader still checks the whole file.

    Raises
    ------
    FileFormatError
        One line: "<file>: not a file reachlab can read: expected <the kinds>, got <what it is>"
        (binary data, text starting '…', an empty file, a directory, no such file).
    """
    path = Path(path)
    head = _head(path)
    if path.suffix.lower() == ".c3d" or (len(head) >= 512 and head[1] == 0x50 and b"\x00" in head[:512]):
        return "c3d"
    text = _text(path, head)
    lines = [ln.strip() for ln in text.splitlines()]
    first = next((ln for ln in lines if ln), "")
    if first.lower().startswith("pathfiletype"):
        return "trc"
    if any(_SENSOR_TRIAL.match(ln) for ln in lines[:100]):
        return "sensor-trial"
    end = next((i for i, ln in enumerate(lines) if ln.rstrip(",\t ").lower() == "endheader"), None)
    if end is not None:
        return _opensim_kind(lines, end)
    names = {c.strip().lower() for c in re.split(r"[,\t]", first)}
    if set(SUBJECT_COLUMNS) <= names:
        return "subjects"
    raise _refusal(path, f"text starting {first[:40]!r}")


#: the kinds a file's extension names when its content cannot tell (an empty or damaged file)
SUFFIX_KINDS = {".c3d": "c3d", ".trc": "trc"}


def file_kind(path, /) -> str | None:
    """The kind of ``path`` (:func:`sniff_format`), else the kind its extension names
    (:data:`SUFFIX_KINDS`), else None — for callers with readers of their own (ingest's
    described formats), which use this to recognise the files they must refuse.

    Examples
    --------
    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> _ = (folder / "walk.txt").write_text("PathFileType\\t4\\t(X/Y/Z)\\twalk.trc\\n")
    >>> _ = (folder / "empty.c3d").write_bytes(b"")
    >>> _ = (folder / "lab.csv").write_text("time,a,b\\n0,1,2\\n")
    >>> file_kind(folder / "walk.txt"), file_kind(folder / "empty.c3d"), file_kind(folder / "lab.csv")
    ('trc', 'c3d', None)
    """
    try:
        return sniff_format(path)
    except FileFormatError:
        return SUFFIX_KINDS.get(Path(path).suffix.lower())


def read_any(path, /):
    """Read ``path`` with the reader its kind needs (:func:`sniff_format`, :data:`FORMATS`).

    Returns
    -------
    The reader's result: :class:`~reachlab.io.c3d.C3DFile`, :class:`~reachlab.io.trc.TRCFile`,
    :class:`~reachlab.io.sto.OrientationFile`, a tuple of :class:`~reachlab.io.force_plates.ForcePlate`
    (ground-reaction ``.mot``), :class:`~reachlab.io.mot.MotionFile`,
    :class:`~reachlab.io.sensor_trial.SensorTrial` or the subjects DataFrame.

    Raises
    ------
    FileFormatError
        From :func:`sniff_format` (not a kind reachlab reads) or from the reader.

    Units
    -----
    SI, as each reader returns them.
    """
    return FORMATS[sniff_format(path)].reader(path)


def _head(path: Path) -> bytes:
    try:
        with open(path, "rb") as f:
            head = f.read(SNIFF_BYTES)
    except FileNotFoundError:
        raise _refusal(path, "no such file") from None
    except IsADirectoryError:
        raise _refusal(path, "a directory") from None
    if not head.strip():
        raise _refusal(path, "an empty file" if not head else "only whitespace")
    return head


def _text(path: Path, head: bytes) -> str:
    """``head`` decoded as UTF-8 (a multi-byte character cut at the end is dropped); binary → refusal."""
    if b"\x00" in head:
        raise _refusal(path, "binary data")
    for cut in range(4):
        try:
            return head[: len(head) - cut].decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            if exc.start < len(head) - 4:
                break
    raise _refusal(path, "binary data (not UTF-8 text)")


def _opensim_kind(lines: list[str], end: int) -> str:
    header = {k.strip().lower(): v.strip().lower() for k, _, v in (ln.partition("=") for ln in lines[:end])}
    rest = [ln for ln in lines[end + 1:] if ln]
    if header.get("datatype") == "quaternion":
        return "orientations-sto"
    if len(rest) >= 2 and "\t" in rest[0] and any("," in c for c in rest[1].split("\t")[1:]):
        return "orientations-sto"
    names = re.split(r"[\t,]|\s+", rest[0]) if rest else []
    if any((m := GRF_COLUMN.match(n)) and m["kind"] == "force_v" for n in names):
        return "grf-mot"
    return "mot"


def _refusal(path: Path, got: str) -> FileFormatError:
    names = [f.name for f in FORMATS.values()]
    kinds = ", ".join(names[:-1]) + " or " + names[-1]
    return FileFormatError(f"not a file reachlab can read: expected a {kinds} file; got {got}", path=path)
