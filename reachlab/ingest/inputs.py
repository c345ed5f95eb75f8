"""What the trial files of an ingest run are and how each is read (the ``kind``/``format``/``mapping`` settings).

* ``kind = "sensors"``: the built-in ``reachlab-sensor-trial 1`` reader
  (:func:`reachlab.io.read_sensor_trial`) unless ``format`` describes the lab's own export
  (:func:`reachlab.io.described.read_described_trial`).
* ``kind = "joint_angles"``: OpenSim ``.mot``/``.sto`` or a table (layout from ``format``) through
  the DoF ``mapping`` (:func:`reachlab.io.joint_angle_trial.read_joint_angle_trial`).
* ``kind = "markers"``: C3D or TRC marker trials (:func:`reachlab.io.marker_trial.read_marker_trial`),
  names ``format.file_name`` (default ``{subject}_{target}_{trial}.*``), through ``marker_set``.

Files of the input folder that are none of these (C3D, TRC, unknown types, files the pattern
misses) are listed by :func:`unusable_files`, each with the reason.

Units
-----
None (paths); the readers convert to SI.
"""
from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from reachlab.errors import FileFormatError, ParameterError
from reachlab.ingest.sources import peek_subject as preamble_subject
from reachlab.ingest.sources import sha256_file, static_regex
from reachlab.io import FileFormatWarning, read_sensor_trial
from reachlab.io.described import check_description, read_described_trial
from reachlab.io.formats import file_kind
from reachlab.io.joint_angle_trial import (
    MAPPINGS,
    DofMapping,
    check_mapping_name,
    load_dof_mapping,
    read_joint_angle_trial,
)
from reachlab.io.marker_trial import read_marker_trial
from reachlab.io.plate_table import PlateFormat, plate_format
from reachlab.io.trial_format import BUILTIN, TrialFormat, load_trial_format, peek_subject, trial_format
from reachlab.kinematics.markerset import MarkerSet, load_marker_set
from reachlab.settings import IngestSettings

#: file kinds (:func:`reachlab.io.formats.file_kind`, the one dispatcher) that only ``kind = "markers"``
#: reads → why a sensor or joint-angle ingest refuses them
FOREIGN = {
    "c3d": "C3D motion-capture file (markers and analog channels) with ingest.kind = 'sensors' or 'joint_angles': "
           "set kind = 'markers' (and a static_file per subject) to ingest markers",
    "trc": "TRC marker trajectories with ingest.kind = 'sensors' or 'joint_angles': set kind = 'markers' (and a "
           "static_file per subject) to ingest markers",
}
#: suffixes of files that accompany data (documentation, settings, images) and are never trials
COMPANIONS = frozenset({".md", ".rst", ".pdf", ".toml", ".json", ".yaml", ".yml", ".html", ".png", ".jpg",
                        ".jpeg", ".svg", ".log", ".xml", ".osim"})


@dataclass(frozen=True)
class Inputs:
    """The resolved reading settings: ``fmt`` ``None`` = the built-in format; ``files`` = description and
    mapping files read from the input folder (name → SHA-256, part of the run key)."""

    kind: str
    fmt: TrialFormat | None
    mapping: DofMapping | None
    files: dict
    marker_set: MarkerSet | None = None
    plate_format: PlateFormat | None = None


def described_format(cfg: IngestSettings, /) -> TrialFormat | str | None:
    """``ingest.format`` read: an ``[ingest.format]`` table as a :class:`TrialFormat`, a description file's
    name as written, ``None`` for the built-in layout.

    Raises
    ------
    ParameterError
        A bad table key or value, anything else than a table or a ``*.toml`` name, or the built-in
        sensor layout with ``kind = "joint_angles"`` (named with :meth:`~reachlab.settings.Settings.where`).
    """
    fmt = cfg.format
    if isinstance(fmt, (Mapping, TrialFormat)):
        return trial_format(fmt, where=cfg.where("format"))
    if fmt == BUILTIN and cfg.kind == "joint_angles":
        raise ParameterError(f"{cfg.where('format')}: {BUILTIN!r} holds sensor orientations, expected a joint-angle "
                             f"layout with kind = 'joint_angles'")
    if fmt is not None and fmt != BUILTIN and not (isinstance(fmt, str) and fmt.lower().endswith(".toml")):
        raise ParameterError(f"{cfg.where('format')}: expected {BUILTIN!r}, a description file (*.toml) or an "
                             f"[ingest.format] table, got {fmt!r}")
    return None if fmt == BUILTIN else fmt


def run_settings(cfg: IngestSettings, /) -> dict:
    """The settings an ingest run's key hashes (``manifest.json`` ``config.ingest``; a format table as read)."""
    fmt = described_format(cfg)
    return {**cfg.cache_fields(), "format": dataclasses.asdict(fmt) if isinstance(fmt, TrialFormat) else fmt}


def resolve_inputs(raw_dir, cfg: IngestSettings, /) -> Inputs:
    """Load the format description and the DoF mapping ``cfg`` names (files relative to ``raw_dir``).

    Raises
    ------
    ReachlabError
        A bad ``format`` or ``mapping`` setting, a description or mapping file missing or invalid.
    """
    raw, files = Path(raw_dir), {}
    fmt = described_format(cfg)
    check_mapping_name(cfg.mapping, where=cfg.where("mapping"))
    if isinstance(fmt, str):
        path = raw / fmt
        fmt = load_trial_format(path)
        files[cfg.format] = sha256_file(path)
    mapping = None
    if cfg.kind == "joint_angles":
        if cfg.mapping not in MAPPINGS:
            files[cfg.mapping] = sha256_file(raw / cfg.mapping) if (raw / cfg.mapping).is_file() else ""
            mapping = load_dof_mapping(raw / cfg.mapping)
        else:
            mapping = load_dof_mapping(cfg.mapping)
        fmt = fmt or TrialFormat()
    marker_set = None
    if cfg.kind == "markers":
        packaged = not cfg.marker_set.lower().endswith(".toml")
        if not packaged:
            files[cfg.marker_set] = sha256_file(raw / cfg.marker_set) if (raw / cfg.marker_set).is_file() else ""
        marker_set = load_marker_set(cfg.marker_set if packaged else raw / cfg.marker_set)
        fmt = fmt or TrialFormat()
    if cfg.kind == "sensors" and isinstance(fmt, TrialFormat):
        check_description(fmt)   # once, before any trial: a configuration error (exit 2), not one per trial
    plates = None if cfg.plate_format is None else plate_format(cfg.plate_format, where=cfg.where("plate_format"))
    return Inputs(cfg.kind, fmt, mapping, files, marker_set, plates)


def source_subject(path, inputs: Inputs, /) -> str:
    """The subject of a trial file without reading it (for grouping; ``""`` if unknown)."""
    if inputs.fmt is None:
        return preamble_subject(path)
    return peek_subject(inputs.fmt, path)


def read_trial(path, inputs: Inputs, cfg: IngestSettings, /):
    """Read one trial file → :class:`~reachlab.io.SensorTrial` or :class:`~reachlab.io.joint_angle_trial.JointAngleTrial`.

    Reader warnings are not issued (they are kept in the trial's ``warnings``).

    Raises
    ------
    FileFormatError
        A foreign file type (:data:`FOREIGN`) or anything the reader rejects.
    """
    path = Path(path)
    if inputs.kind == "markers":
        fmt = inputs.fmt
        return read_marker_trial(path, file_name=fmt.file_name, subject=fmt.subject or None, target=fmt.target or None,
                                 trial=fmt.trial, min_samples=cfg.min_samples, allow_truncated=cfg.allow_truncated_c3d)
    if (found := file_kind(path)) in FOREIGN:
        raise FileFormatError(f"cannot ingest a {FOREIGN[found]}", path=path)
    kw = dict(min_samples=cfg.min_samples, max_gap_samples=cfg.max_gap_samples)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FileFormatWarning)
        if inputs.kind == "joint_angles":
            return read_joint_angle_trial(path, inputs.mapping, fmt=inputs.fmt, **kw)
        if inputs.fmt is None:
            return read_sensor_trial(path, **kw)
        return read_described_trial(path, inputs.fmt, **kw)


def read_static(path, subject: str, inputs: Inputs, cfg: IngestSettings, /):
    """A subject's static (calibration) trial: any length >= 2 samples; its name need not carry target or trial."""
    if inputs.kind == "markers":
        return read_marker_trial(path, subject=subject, target="static", trial=0, min_samples=2,
                                 allow_truncated=cfg.allow_truncated_c3d)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FileFormatWarning)
        if inputs.fmt is None:
            return read_sensor_trial(path, min_samples=2, max_gap_samples=cfg.max_gap_samples)
        fmt = dataclasses.replace(inputs.fmt, file_name="*", subject=subject, target=inputs.fmt.target or "middle",
                                  trial=0 if inputs.fmt.trial is None else inputs.fmt.trial)
        return read_described_trial(path, fmt, min_samples=2, max_gap_samples=cfg.max_gap_samples)


def unusable_files(raw_dir, cfg: IngestSettings, sources, inputs: Inputs, /) -> list[tuple[str, str]]:
    """``(name, why)`` of the input folder's top-level files ingest does not use.

    Not listed: the trial files (``sources``), the subjects table, static-trial files, the
    description/mapping files, hidden files and companions (:data:`COMPANIONS`: documentation,
    settings, images).  C3D/TRC files and ``.mot``/``.sto`` files of a sensor ingest say what to do
    instead; other files are of a type ingest cannot read or are missed by ``ingest.pattern``.
    """
    raw = Path(raw_dir)
    taken = {s.name for s in sources} | {cfg.subjects_file} | set(inputs.files)
    static = static_regex(cfg.static_file)
    out = []
    for p in sorted(raw.iterdir()):
        name, suffix = p.name, p.suffix.lower()
        if (not p.is_file() or name.startswith(".") or name in taken or suffix in COMPANIONS
                or (static is not None and static.match(name)) or name.upper().startswith(("README", "LICENSE"))):
            continue
        found = file_kind(p)
        if found in FOREIGN and cfg.kind != "markers":
            why = f"cannot ingest a {FOREIGN[found]}"
        elif suffix in (".mot", ".sto") and cfg.kind == "sensors":
            why = ("OpenSim motion/storage file: set ingest.kind = 'joint_angles' (and ingest.pattern) to ingest "
                   "joint angles")
        else:
            why = (f"not a trial file: not matched by ingest.pattern {'|'.join(cfg.patterns)!r} (kind {cfg.kind!r}); "
                   f"rename it, change the pattern, or move it out of the input folder")
        out.append((name, f"{raw / name}: {why}"))
    return out
