"""Reader for C3D motion-capture files (markers, analog channels, force platforms) via ``ezc3d``.

Markers come back in m (from the file's ``POINT:UNITS``), analog channels as stored (their units in
``ANALOG:UNITS``), and each force platform as a :class:`reachlab.io.force_plates.ForcePlate`
computed by ezc3d's force-platform filter and converted to SI.  Axes are the file's lab frame
(ezc3d's platform filter assumes z up).  See ``docs/formats.md``.
"""
from __future__ import annotations

import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import ezc3d  # ~6 ms on top of numpy: imported at module level
import numpy as np
import pandas as pd

from reachlab.errors import FileFormatError, ParameterError
from reachlab.io._text import FileFormatWarning
from reachlab.io.force_plates import MIN_LOAD_N, ForcePlate, cop_where_loaded, plates_to_frame
from reachlab.io.trc import markers_to_frame
from reachlab.units import length_factor

#: ``POINT`` parameters listing points that are model outputs (angles, forces, …), not markers.
NON_MARKER_POINT_GROUPS = ("ANGLES", "FORCES", "MOMENTS", "POWERS", "SCALARS", "REACTIONS")
_EXPECTED = "a C3D file (binary, parameter section with POINT and ANALOG groups)"


@dataclass(frozen=True, eq=False)
class C3DFile:
    """Contents of a C3D file, in SI units.

    Attributes
    ----------
    path : Path
    marker_labels : tuple of str
        ``POINT:LABELS`` without the model outputs listed in :data:`NON_MARKER_POINT_GROUPS`.
    marker_rate_hz : float
    marker_time_s : ndarray (F,)
        ``(first frame + k) / marker_rate_hz``.
    markers : ndarray (F, M, 3)
        Marker positions, m, lab frame; NaN where a marker is missing.
    analog_labels, analog_units : tuple of str
        ``ANALOG:LABELS`` and ``ANALOG:UNITS`` (``""`` when absent).
    analog_rate_hz : float
    analog_time_s : ndarray (A,)
    analogs : ndarray (A, C)
        Analog channels as stored (scaled by ezc3d, units ``analog_units``).
    force_plates : tuple of ForcePlate
        One per ``FORCE_PLATFORM`` (names ``"1"``, ``"2"``, …) on the analog time base.
    meta : dict
        The ``REACHLAB`` parameter group (:mod:`reachlab.io.c3d_write`), names lower-cased: text, or a
        number for a one-number parameter (e.g. ``{"synthetic": 1.0}``); empty for other files.
    reaction_sign : tuple of int
        Per plate, ``+1`` if the file stores the reaction on the body (vertical force mostly up),
        ``-1`` if it stores the action on the plate and the reader negated force and free moment.

    Units
    -----
    s, Hz, m, N, N·m; analog channels in ``analog_units``.
    """

    path: Path
    marker_labels: tuple[str, ...]
    marker_rate_hz: float
    marker_time_s: np.ndarray
    markers: np.ndarray
    analog_labels: tuple[str, ...]
    analog_units: tuple[str, ...]
    analog_rate_hz: float
    analog_time_s: np.ndarray
    analogs: np.ndarray
    force_plates: tuple[ForcePlate, ...] = ()
    reaction_sign: tuple[int, ...] = ()
    meta: dict = field(default_factory=dict)

    def to_frame(self) -> pd.DataFrame:
        """Markers as a long table: ``frame, time_s, marker, x_m, y_m, z_m`` (one row per frame and marker)."""
        return markers_to_frame(self.marker_time_s, self.marker_labels, self.markers)

    def plates_frame(self) -> pd.DataFrame:
        """Force plates as a long table (:func:`reachlab.io.force_plates.plates_to_frame`)."""
        return plates_to_frame(self.force_plates)

    def analogs_frame(self) -> pd.DataFrame:
        """Analog channels as a wide table: ``time_s`` then one column per channel label."""
        table = pd.DataFrame(self.analogs, columns=_unique(self.analog_labels))
        table.insert(0, "time_s", self.analog_time_s)
        return table


def read_c3d(path, /, *, force_plates: bool = True, min_load_N: float = MIN_LOAD_N,
             allow_truncated: bool = False) -> C3DFile:
    """Read a C3D file: markers (m), analog channels and force platforms.

    Parameters
    ----------
    path : str or Path
    force_plates : bool, keyword-only
        Compute the force platforms (ezc3d's filter); ``False`` reads markers and analogs only.
    min_load_N : float, keyword-only
        Vertical force below which a plate's centre of pressure is NaN.
    allow_truncated : bool, keyword-only
        A file whose header declares more frames than it holds (an Optotrak-like export, a copy cut
        short) is read as far as it goes, with a :class:`~reachlab.io.FileFormatWarning` stating both
        frame counts; ``False`` (default) refuses it.

    Returns
    -------
    C3DFile

    Raises
    ------
    FileFormatError
        Missing file, bytes ezc3d cannot parse (not a C3D, corrupt parameters), fewer frames than the
        header declares (truncated; unless ``allow_truncated``), unknown ``POINT:UNITS``, force-platform units other than N and
        N·(length of ``POINT:UNITS``), or platforms ezc3d cannot compute (then ``force_plates=False``
        still reads the rest); every message names the file.

    Units
    -----
    Markers converted from ``POINT:UNITS`` (mm, cm, m) to m via :mod:`reachlab.units`; plate force in
    N, centre of pressure in m, free moment (ezc3d's ``Tz``, about the centre of pressure) in N·m.
    The force is the ground reaction on the body: a plate whose vertical force is mostly downward
    (the action on the plate) is negated, see :attr:`C3DFile.reaction_sign`.
    """
    path = Path(path)
    c = _open(path, force_plates)
    params, data = c["parameters"], c["data"]
    _check_frames(path, data, allow_truncated=allow_truncated)
    factor = _point_length_factor(path, params["POINT"])
    labels, rate, first, markers = _markers(path, params["POINT"], c["header"], data, factor)
    marker_time = (first + np.arange(markers.shape[0])) / rate
    analogs = np.asarray(data["analogs"][0].T, dtype=float) if data["analogs"].size else np.zeros((0, 0))
    a_rate = _rate(path, "ANALOG", float(c["header"]["analogs"]["frame_rate"]) or rate, analogs.shape[0])
    a_time = first / rate + np.arange(analogs.shape[0]) / a_rate
    a_labels = _padded(_strings(params.get("ANALOG", {}), "LABELS"), analogs.shape[1], "channel")
    a_units = _padded(_strings(params.get("ANALOG", {}), "UNITS"), analogs.shape[1], "")
    plates, signs = (), ()
    if force_plates and data.get("platform"):
        _check_plate_units(path, params, a_units)
        pairs = [_plate(path, i, pf, a_time, factor, min_load_N) for i, pf in enumerate(data["platform"])]
        plates, signs = tuple(p for p, _ in pairs), tuple(s for _, s in pairs)
    return C3DFile(path, labels, rate, marker_time, markers, a_labels, a_units, a_rate, a_time, analogs,
                   plates, signs, _meta(params))


def _meta(params) -> dict:
    """The ``REACHLAB`` group: ``{name: text or number}``."""
    out = {}
    for name, p in params.get("REACHLAB", {}).items():
        if name.startswith("__") or not isinstance(p, dict):
            continue
        value = p.get("value")
        if isinstance(value, str) or (isinstance(value, list) and value and isinstance(value[0], str)):
            out[name.lower()] = value if isinstance(value, str) else " ".join(value).strip()
        elif np.size(value) == 1:
            out[name.lower()] = float(np.asarray(value).ravel()[0])
    return out


def _markers(path: Path, point, header, data, factor: float):
    """→ (labels without model outputs, rate Hz, first frame, ``(F, M, 3)`` positions in m)."""
    labels = list(_strings(point, "LABELS"))[: data["points"].shape[1]]
    labels += [f"point{k + 1}" for k in range(len(labels), data["points"].shape[1])]
    skip = {lab for g in NON_MARKER_POINT_GROUPS for lab in _strings(point, g)}
    keep = [i for i, lab in enumerate(labels) if lab not in skip]
    markers = np.transpose(data["points"][:3, keep, :], (2, 1, 0)) * factor
    rate = _rate(path, "POINT", float(header["points"]["frame_rate"]), max(markers.shape[0], 1))
    return tuple(labels[i] for i in keep), rate, int(header["points"]["first_frame"]), markers


def _rate(path: Path, group: str, rate: float, n: int) -> float:
    """A sampling rate that must be > 0 Hz when there are ``n`` > 0 samples (1.0 placeholder otherwise)."""
    if n and not (np.isfinite(rate) and rate > 0):
        raise FileFormatError(f"{group} rate: expected > 0 Hz for {n} samples, got {rate!r}", path=path)
    return rate if n else (rate if rate > 0 else 1.0)


def _open(path: Path, force_plates: bool):
    """``ezc3d.c3d`` of ``path``; its errors (and a missing file) as :class:`FileFormatError`."""
    if not path.is_file():
        what = "is a directory" if path.is_dir() else "file not found"
        raise FileFormatError(f"{what}: expected {_EXPECTED}", path=path)
    try:
        return ezc3d.c3d(str(path), extract_forceplat_data=force_plates)
    except (OSError, RuntimeError, ValueError, IndexError, MemoryError) as exc:
        reason = _one_line(exc)
    if force_plates:
        try:
            ezc3d.c3d(str(path), extract_forceplat_data=False)
        except (OSError, RuntimeError, ValueError, IndexError, MemoryError):
            pass
        else:
            raise FileFormatError(f"force platforms: ezc3d could not compute them ({reason}); pass "
                                  "force_plates=False to read the markers and analog channels only", path=path)
    raise FileFormatError(f"not readable as C3D: expected {_EXPECTED}, got ezc3d error: {reason}", path=path)


def _one_line(exc: BaseException) -> str:
    text = re.sub(r"\s+", " ", str(exc)).strip().rstrip(":").strip()
    return text or type(exc).__name__


def _check_frames(path: Path, data, *, allow_truncated: bool = False) -> None:
    """Fewer marker frames than the file's header declares → the file is truncated.

    ezc3d shortens its own header (and ``POINT:FRAMES``) to the frames it could read, so the declared
    range is read from the raw header: 16-bit words 4 and 5 (first and last frame), in the byte order
    of the processor type stored in the parameter section (86 = MIPS, big-endian).
    """
    with open(path, "rb") as f:
        head = f.read(512)
        f.seek(max(head[0] - 1, 0) * 512)
        param = f.read(4)
    order = "big" if len(param) == 4 and param[3] == 86 else "little"
    first, last = int.from_bytes(head[6:8], order), int.from_bytes(head[8:10], order)
    declared, n = last - first + 1, data["points"].shape[2]
    if 0 < declared and last < 0xFFFF and n < declared:  # 0xFFFF: count kept elsewhere (long recordings)
        if not allow_truncated:
            raise FileFormatError(f"truncated file: expected {declared} marker frames (header frames "
                                  f"{first}-{last}), got {n}; allow_truncated reads the {n} present", path=path)
        warnings.warn(f"{path}: truncated file: its header declares {declared} marker frames (frames {first}-{last}), "
                      f"{n} present; read the {n} (allow_truncated)", FileFormatWarning, stacklevel=3)


def _strings(group, name: str) -> tuple[str, ...]:
    """A text parameter of ``group`` (``POINT``, ``ANALOG`` …) as a tuple of stripped strings."""
    try:
        value = group[name]["value"]
    except (KeyError, TypeError):
        return ()
    if isinstance(value, str):
        value = [value]
    return tuple(str(v).strip() for v in value)


def _padded(values: tuple[str, ...], n: int, stem: str) -> tuple[str, ...]:
    """``values`` cut or extended to ``n`` entries (missing labels: ``<stem><k>``, 1-based)."""
    return tuple(values[:n]) + tuple(f"{stem}{k + 1}" if stem else "" for k in range(len(values), n))


def _unique(labels) -> list[str]:
    seen: dict[str, int] = {}
    out = []
    for lab in labels:
        seen[lab] = seen.get(lab, 0) + 1
        out.append(lab if seen[lab] == 1 else f"{lab}.{seen[lab] - 1}")
    return out


def _point_length_factor(path: Path, point) -> float:
    units = _strings(point, "UNITS")
    unit = units[0] if units else "m"
    try:
        return length_factor(unit)
    except ParameterError:
        raise FileFormatError(f"POINT:UNITS: expected mm, cm or m, got {unit!r}", path=path) from None


def _unit_key(unit: str) -> str:
    """``"N.mm"``, ``"N·mm"``, ``"Nmm"``, ``"N mm"`` → ``"nmm"``."""
    return re.sub(r"[\s.·*\-]", "", unit).lower()


def _check_plate_units(path: Path, params, analog_units: tuple[str, ...]) -> None:
    """Force channels in N and moment channels in N·(POINT:UNITS), as ezc3d's filter assumes (types 2, 4)."""
    fp = params["FORCE_PLATFORM"]
    units = _strings(params["POINT"], "UNITS")
    length = _unit_key(units[0]) if units else "m"
    force_units = _strings(fp, "UNITS")
    if force_units and _unit_key(force_units[0]) != "n":
        raise FileFormatError(f"FORCE_PLATFORM:UNITS: expected N, got {force_units[0]!r}", path=path)
    types = np.atleast_1d(fp["TYPE"]["value"]).astype(int)
    channels = np.asarray(fp["CHANNEL"]["value"], dtype=int)  # (channel, plate), 1-based analog indices
    if channels.ndim != 2 or channels.shape[1] < types.size:
        return
    for i, kind in enumerate(types):
        if kind not in (2, 4) or channels.shape[0] < 6:
            continue
        for j, expected in ((0, "n"), (1, "n"), (2, "n"), (3, "n" + length), (4, "n" + length), (5, "n" + length)):
            k = channels[j, i] - 1
            got = analog_units[k] if 0 <= k < len(analog_units) else ""
            if got and _unit_key(got) != expected:
                raise FileFormatError(f"force platform {i + 1}: analog channel {k + 1} in {got!r}: expected "
                                      f"{'N' if expected == 'n' else 'N' + units[0]} (forces in N, moments in "
                                      f"N times POINT:UNITS), as ezc3d's platform filter assumes", path=path)


def _plate(path: Path, i: int, pf, time_s: np.ndarray, factor: float, min_load_N: float) -> tuple[ForcePlate, int]:
    """ezc3d's platform ``i`` → (:class:`ForcePlate` in SI, reaction sign)."""
    force = np.asarray(pf["force"], dtype=float).T
    cop = np.asarray(pf["center_of_pressure"], dtype=float).T * factor
    free = np.asarray(pf["Tz"], dtype=float).T * factor  # N·<length> → N·m
    if force.shape != (time_s.size, 3):
        raise FileFormatError(f"force platform {i + 1}: expected {time_s.size} samples, got {force.shape[0]}",
                              path=path)
    loaded = np.linalg.norm(force, axis=1) >= min_load_N
    sign = -1 if np.sum(force[loaded, 2]) < 0 else 1
    force, free = sign * force, sign * free
    cop = cop_where_loaded(force, cop, min_load_N=min_load_N)
    free[np.isnan(cop[:, 0])] = 0.0  # unloaded: no moment (ezc3d's value there divides by ~0 N)
    return ForcePlate(str(i + 1), time_s, force, cop, free), sign
