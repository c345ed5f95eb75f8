"""Key-value metadata of trajectory Parquet files: units per column, subject, rate, version, synthetic flag.

Both writers of trajectory tables (``reachlab.ingest.layout.write_trajectory`` for ingested
trials, the simulation runner for runs) build their Arrow table with :func:`arrow_table`, which
puts these keys into the Parquet schema (bytes → bytes):

``reachlab.units``
    JSON object ``{column: unit}`` in column order, the unit read from the column's name
    (:func:`column_unit`: ``q_*`` rad, ``tau_*`` N·m, ``*_m_s`` m/s …).
``reachlab.kind``
    ``trial`` (ingested) or ``simulation``.
``reachlab.subject``
    The subject's id (trials) or description (runs); empty when the writer was not told.
``reachlab.rate_hz``
    Sampling rate, Hz (given, or the reciprocal of the median sample interval).
``reachlab.version``
    The reachlab version that wrote the file.
``reachlab.synthetic``
    ``true`` (synthetic cohort or simulation: not measured on a person), ``false``, or empty
    when the writer was not told.
``reachlab.lab_frame``
    Only in trials whose ingest placed the body in a lab (marker trials; ``ingest.ankle_lab_m``):
    JSON ``{"rotation": 3×3 lab → model, "origin_lab_m": [x, y, z]}`` with ``model = R (lab −
    origin)`` (:class:`reachlab.kinematics.lab.LabFrame`), so what was measured in the lab (force
    plates in a C3D) can be put in the model's world again later (the viewer, the trial pages).

The metadata depends on nothing but the table and these arguments (no clock, no host), so a file
written twice is the same byte for byte.  Readers that ignore it (``pandas.read_parquet``) are
unaffected.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from reachlab._version import __version__
from reachlab.errors import FileFormatError, ParameterError
from reachlab.vocabulary import DOF_NAMES

UNITS_KEY = b"reachlab.units"
KIND_KEY = b"reachlab.kind"
SUBJECT_KEY = b"reachlab.subject"
RATE_KEY = b"reachlab.rate_hz"
VERSION_KEY = b"reachlab.version"
SYNTHETIC_KEY = b"reachlab.synthetic"
LAB_FRAME_KEY = b"reachlab.lab_frame"
#: the values of ``reachlab.kind``
TRIAL, SIMULATION = "trial", "simulation"

#: per-DoF columns ``<prefix>_<dof>`` → unit
_PER_DOF_UNITS = {"q": "rad", "qd": "rad/s", "qdd": "rad/s^2", "qddd": "rad/s^3", "tau": "N·m", "power": "W"}
#: other columns by the unit their name ends with (longest first)
_SUFFIX_UNITS = (("_m_s3", "m/s^3"), ("_m_s2", "m/s^2"), ("_m_s", "m/s"), ("_m", "m"), ("_W", "W"), ("_s", "s"))
_DOFS = frozenset(DOF_NAMES)


def column_unit(name: str, /) -> str:
    """The unit of a trajectory-table column, from its name (``""`` if the name carries none).

    Examples: ``q_knee_flex`` → ``rad``, ``qd_…`` → ``rad/s``, ``tau_…`` → ``N·m``, ``power_…`` →
    ``W``, ``time_s`` → ``s``, ``com_x_m`` → ``m``, ``hand_vx_m_s`` → ``m/s``, ``hand_jx_m_s3`` →
    ``m/s^3``, ``total_abs_power_W`` → ``W``.
    """
    prefix, _, rest = name.partition("_")
    if rest in _DOFS and prefix in _PER_DOF_UNITS:
        return _PER_DOF_UNITS[prefix]
    return next((unit for suffix, unit in _SUFFIX_UNITS if name.endswith(suffix)), "")


def column_units(columns, /) -> dict[str, str]:
    """``{column: unit}`` for the columns of a trajectory table, in their order."""
    return {str(c): column_unit(str(c)) for c in columns}


def nominal_rate_hz(time_s, /) -> float:
    """The reciprocal of the median sample interval (NaN with fewer than two samples).

    Units
    -----
    ``time_s`` in s; Hz.
    """
    t = np.asarray(time_s, dtype=float)
    if t.size < 2:
        return math.nan
    return float(1.0 / np.median(np.diff(t)))


def schema_metadata(df: pd.DataFrame, /, *, kind: str, subject: str | None = None, synthetic: bool | None = None,
                    rate_hz: float | None = None, lab_frame: dict | None = None) -> dict[bytes, bytes]:
    """The key-value metadata of a trajectory table (see the module docstring).

    Parameters
    ----------
    df : DataFrame
        The trajectory table (``time_s`` first).
    kind : ``"trial"`` or ``"simulation"``, keyword-only
    subject : str, keyword-only, optional
        Empty in the file when not given.
    synthetic : bool, keyword-only, optional
        Empty in the file when not given.
    rate_hz : float, keyword-only, optional
        Default: :func:`nominal_rate_hz` of ``time_s`` (if the table has that column).
    lab_frame : dict, keyword-only, optional
        ``{"rotation": (3, 3), "origin_lab_m": (3,)}``; the key is left out when not given.

    Raises
    ------
    ParameterError
        Unknown ``kind``; ``rate_hz`` not a positive finite number; a ``lab_frame`` that is not a
        finite 3×3 rotation and a finite 3-vector.

    Units
    -----
    ``rate_hz`` in Hz.
    """
    if kind not in (TRIAL, SIMULATION):
        raise ParameterError(f"kind: expected {TRIAL!r} or {SIMULATION!r}, got {kind!r}")
    if rate_hz is None:
        rate_hz = nominal_rate_hz(df["time_s"]) if "time_s" in df.columns else math.nan
    elif not (isinstance(rate_hz, (int, float, np.number)) and math.isfinite(rate_hz) and rate_hz > 0):
        raise ParameterError(f"rate_hz: expected a positive finite number of Hz, got {rate_hz!r}")
    meta = {UNITS_KEY: json.dumps(column_units(df.columns), ensure_ascii=False),
            KIND_KEY: kind,
            SUBJECT_KEY: "" if subject is None else str(subject),
            RATE_KEY: "" if not math.isfinite(rate_hz) else f"{float(rate_hz):.12g}",
            VERSION_KEY: __version__,
            SYNTHETIC_KEY: "" if synthetic is None else ("true" if synthetic else "false")}
    if lab_frame is not None:
        meta[LAB_FRAME_KEY] = json.dumps(_checked_lab_frame(lab_frame, where="lab_frame"))
    return {k: v.encode("utf-8") for k, v in meta.items()}


def _checked_lab_frame(frame, *, where: str) -> dict:
    """``{"rotation": 3×3 list, "origin_lab_m": 3 list}`` of ``frame``, checked (ParameterError naming ``where``)."""
    try:
        R = np.asarray(frame["rotation"], dtype=float)
        o = np.asarray(frame["origin_lab_m"], dtype=float)
    except (KeyError, TypeError, ValueError):
        raise ParameterError(f"{where}: expected {{'rotation': 3×3, 'origin_lab_m': [x, y, z]}}, got {frame!r}") from None
    if R.shape != (3, 3) or o.shape != (3,) or not (np.isfinite(R).all() and np.isfinite(o).all()) \
            or not np.allclose(R @ R.T, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0:
        raise ParameterError(f"{where}: expected a finite 3×3 rotation and a finite 3-vector (m), got rotation "
                             f"{R.tolist()} and origin {o.tolist()}")
    return {"rotation": R.tolist(), "origin_lab_m": o.tolist()}


def arrow_table(df: pd.DataFrame, /, *, kind: str, subject: str | None = None, synthetic: bool | None = None,
                rate_hz: float | None = None, lab_frame: dict | None = None) -> pa.Table:
    """A trajectory table (all-float columns) as one float Arrow table carrying :func:`schema_metadata`.

    No pandas metadata is stored (the default index is not kept), so ``pandas.read_parquet``
    returns the same columns with a fresh ``RangeIndex``.
    """
    arr = df.to_numpy(dtype=float)
    table = pa.Table.from_arrays([pa.array(arr[:, k]) for k in range(arr.shape[1])], names=[str(c) for c in df.columns])
    meta = schema_metadata(df, kind=kind, subject=subject, synthetic=synthetic, rate_hz=rate_hz, lab_frame=lab_frame)
    return table.replace_schema_metadata(meta)


@dataclass(frozen=True)
class TrajectoryMetadata:
    """The metadata of a trajectory Parquet file (None: absent or empty in the file).

    Units
    -----
    ``rate_hz`` in Hz; ``units`` maps each column to its unit (``""``: none known); ``lab_frame``
    ``{"rotation", "origin_lab_m"}`` in m.
    """

    units: dict = field(default_factory=dict)
    kind: str | None = None
    subject: str | None = None
    rate_hz: float | None = None
    version: str | None = None
    synthetic: bool | None = None
    lab_frame: dict | None = None


def read_metadata(path, /) -> TrajectoryMetadata:
    """The :class:`TrajectoryMetadata` of a trajectory Parquet file (all None for a file without it).

    Raises
    ------
    FileFormatError
        Not a readable Parquet file, a ``reachlab.units`` entry that is not a JSON object, or a
        ``reachlab.lab_frame`` that is not a rotation and an origin.
    """
    path = Path(path)
    try:
        raw = pq.read_schema(path).metadata or {}
    except (OSError, pa.ArrowException) as exc:
        raise FileFormatError(f"cannot read the Parquet schema ({type(exc).__name__}: {exc})", path=path) from None
    text = {k.decode("utf-8"): v.decode("utf-8") for k, v in raw.items() if k.startswith(b"reachlab.")}
    try:
        units = json.loads(text.get(UNITS_KEY.decode(), "{}"))
    except ValueError as exc:
        raise FileFormatError(f"metadata {UNITS_KEY.decode()}: expected a JSON object, got invalid JSON ({exc})",
                              path=path) from None
    if not isinstance(units, dict):
        raise FileFormatError(f"metadata {UNITS_KEY.decode()}: expected a JSON object, got {type(units).__name__}",
                              path=path)

    def get(key: bytes):
        return text.get(key.decode()) or None

    rate, synthetic = get(RATE_KEY), get(SYNTHETIC_KEY)
    return TrajectoryMetadata(units=units, kind=get(KIND_KEY), subject=get(SUBJECT_KEY),
                              rate_hz=None if rate is None else float(rate), version=get(VERSION_KEY),
                              synthetic=None if synthetic is None else synthetic == "true",
                              lab_frame=_read_lab_frame(get(LAB_FRAME_KEY), path))


def _read_lab_frame(text: str | None, path: Path) -> dict | None:
    if text is None:
        return None
    try:
        return _checked_lab_frame(json.loads(text), where=f"metadata {LAB_FRAME_KEY.decode()}")
    except ValueError as exc:  # invalid JSON, or ParameterError (a ValueError) from the check
        raise FileFormatError(str(exc), path=path) from None
