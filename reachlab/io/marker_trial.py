"""Marker trials: a C3D or TRC file of one trial, with its identity (subject, task label, trial number).

:func:`read_marker_trial` reads the markers (m, the file's lab frame) with :func:`reachlab.io.read_c3d` or
:func:`reachlab.io.read_trc` and takes subject, target and trial from the file name (default pattern
``{subject}_{target}_{trial}.*``).  The target is any task label (``high``, ``middle``, ``low`` for the
paper's reaches, or e.g. ``stoop``, ``lift``); the statistics use only the paper's three.  A C3D's force
platforms come along (:attr:`MarkerTrial.force_plates`).

Units
-----
s, Hz, m (converted by the readers from the file's unit).
"""
from __future__ import annotations

import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from reachlab.errors import FileFormatError
from reachlab.io._text import FileFormatWarning
from reachlab.io.c3d import read_c3d
from reachlab.io.trc import read_trc
from reachlab.io.trial_format import file_name_regex

MARKER_SUFFIXES = (".c3d", ".trc")
#: a task label: letters, digits, '-' and '.', starting with a letter
TARGET_LABEL = re.compile(r"^[A-Za-z][A-Za-z0-9.-]*$")


@dataclass(frozen=True, eq=False)
class MarkerTrial:
    """Markers of one trial in the file's lab frame.

    Attributes
    ----------
    path : the file.
    subject, target, trial : identity (target: a task label).
    rate_hz : marker rate, Hz.
    time_s : ``(T,)`` s.
    labels : marker names.
    markers : ``(T, M, 3)`` m, NaN where a marker is missing.
    force_plates : the C3D's force platforms (:class:`reachlab.io.force_plates.ForcePlate`, lab frame).
    meta, warnings : as :class:`~reachlab.io.SensorTrial`.

    Units
    -----
    s, Hz, m.
    """

    path: Path | None
    subject: str
    target: str
    trial: int
    rate_hz: float
    time_s: np.ndarray
    labels: tuple[str, ...]
    markers: np.ndarray
    force_plates: tuple = ()
    meta: dict = field(default_factory=dict)
    warnings: tuple[str, ...] = ()

    @property
    def n_samples(self) -> int:
        """Number of frames ``T``."""
        return int(self.time_s.shape[0])

    def marker(self, label: str) -> np.ndarray:
        """``(T, 3)`` positions of one marker (a FileFormatError naming the file if it is absent)."""
        if label not in self.labels:
            raise FileFormatError(f"missing marker {label!r}: expected it among the file's {len(self.labels)} markers "
                                  f"({', '.join(self.labels[:12])}{', ...' if len(self.labels) > 12 else ''})",
                                  path=self.path)
        return self.markers[:, self.labels.index(label)]


def marker_identity(path, /, *, file_name: str = "{subject}_{target}_{trial}.*", subject: str | None = None,
                    target: str | None = None, trial: int | None = None) -> tuple[str, str, int]:
    """``(subject, target, trial)`` from the file name and the fixed values given (which take precedence).

    Raises
    ------
    FileFormatError
        The name does not match ``file_name`` where a value is not given, or a target label that is not
        a word (letters, digits, ``-``, ``.``).
    """
    path = Path(path)
    m = file_name_regex(file_name).match(path.name)
    got = {k: v for k, v in (m.groupdict() if m else {}).items() if v is not None}
    subject = subject or got.get("subject")
    target = target or got.get("target")
    trial = trial if trial is not None else (int(got["trial"]) if "trial" in got else None)
    if not subject or not target or trial is None:
        raise FileFormatError(f"file name does not match {file_name!r}: expected e.g. 'S01_high_1{path.suffix}' "
                              f"(subject, task label, trial number), got {path.name!r}", path=path)
    if not TARGET_LABEL.match(target):
        raise FileFormatError(f"task label {target!r}: expected a word (letters, digits, '-', '.'), e.g. high, "
                              f"middle, low, stoop", path=path)
    return str(subject), target.lower(), int(trial)


def read_marker_trial(path, /, *, file_name: str = "{subject}_{target}_{trial}.*", subject: str | None = None,
                      target: str | None = None, trial: int | None = None, min_samples: int = 2,
                      allow_plates: bool = True, allow_truncated: bool = False) -> MarkerTrial:
    """Read a C3D or TRC marker trial (module docstring).

    Raises
    ------
    FileFormatError
        Not a .c3d/.trc, unreadable, no markers, fewer than ``min_samples`` frames, a bad file name;
        the readers' own errors name the file.

    Units
    -----
    s, Hz, m.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in MARKER_SUFFIXES:
        raise FileFormatError(f"expected a marker file ({', '.join(MARKER_SUFFIXES)}), got {suffix or 'no suffix'}",
                              path=path)
    ident = marker_identity(path, file_name=file_name, subject=subject, target=target, trial=trial)
    notes: list[str] = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", FileFormatWarning)
        if suffix == ".c3d":
            c = read_c3d(path, force_plates=allow_plates, allow_truncated=allow_truncated)
            time, rate, labels, markers, plates = (c.marker_time_s, c.marker_rate_hz, c.marker_labels, c.markers,
                                                   c.force_plates)
            file_meta = c.meta
        else:
            t = read_trc(path)
            time, rate, labels, markers, plates = t.time_s, t.rate_hz, t.marker_labels, t.markers, ()
            file_meta = {}
    notes += [str(w.message) for w in caught]
    if not labels:
        raise FileFormatError("no markers: expected marker trajectories (POINT data / TRC columns), got none",
                              path=path)
    if time.size < int(min_samples):
        raise FileFormatError(f"trial too short: expected at least {min_samples} frames, got {time.size}", path=path)
    meta = {"format": "markers", "source_format": suffix[1:], "synthetic": bool(file_meta.get("synthetic", 0))}
    return MarkerTrial(path, *ident, float(rate), np.asarray(time, float), tuple(labels), np.asarray(markers, float),
                       tuple(plates), meta, tuple(notes))
