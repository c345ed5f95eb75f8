"""Force-plate data: ground reaction force, centre of pressure and free moment per plate.

The one type that every force-plate source (C3D force platforms, OpenSim GRF ``.mot``, columns of a
trial export) is read into, and that ingest consumes; its tidy-table form; the reader of OpenSim
ground-reaction ``.mot`` files; and the one place where a source's axes are mapped to reachlab's
world (:data:`AXIS_MAPPINGS`).

Units
-----
s, N, m, N·m; world (lab) frame of the source file, ``z`` up after the reader's axis mapping.
"""
from __future__ import annotations

import re
import warnings
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pandas as pd

from reachlab.errors import FileFormatError, InputShapeError, ParameterError, check_finite_array
from reachlab.io._text import emit
from reachlab.io.mot import read_mot
from reachlab.io.opensim_write import write_mot

#: OpenSim's ground frame (x forward, y up, z to the right) → reachlab's world (x anterior, y left,
#: z up, ``reachlab/body/geometry.py``): ``world = OPENSIM_TO_WORLD @ opensim``, i.e.
#: ``(x, y, z)_world = (x, -z, y)_opensim``; a proper rotation (det +1, +90° about x), so it applies
#: alike to positions, forces and torques.
OPENSIM_TO_WORLD = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
#: Axis mappings a reader may apply (``frame=`` keyword): ``"opensim"`` (y-up files written by OpenSim:
#: GRF ``.mot``, OpenSim ``.trc``) or ``"file"`` (keep the file's axes: z-up lab files such as C3D).
AXIS_MAPPINGS = {"opensim": OPENSIM_TO_WORLD, "file": np.eye(3)}
#: The header line of a GRF ``.mot`` whose coordinates are reachlab's model world, not a lab's
#: (``reachlab_origin=model``, written by the synthetic cohorts of sensor trials).
MODEL_ORIGIN_KEY = "reachlab_origin"
#: Default vertical load below which a plate counts as unloaded (its centre of pressure is NaN), N.
MIN_LOAD_N = 20.0
#: The vertical axis of an OpenSim ground-reaction file (y up, whatever ``frame`` a reader maps it to).
OPENSIM_VERTICAL = 1
#: Columns of the tidy plate table (:func:`plates_to_frame`), in order.
PLATE_COLUMNS = ("plate", "time_s", "grf_x_N", "grf_y_N", "grf_z_N", "cop_x_m", "cop_y_m", "cop_z_m",
                 "free_moment_x_Nm", "free_moment_y_Nm", "free_moment_z_Nm")
#: An OpenSim GRF column: ``<prefix>force_v<axis>`` (force, N), ``<prefix>force_p<axis>`` (point of
#: application, m), ``<prefix>torque_<axis>`` (torque about that point, N·m); the prefix names the plate.
GRF_COLUMN = re.compile(r"^(?P<prefix>.*?)(?P<kind>force_v|force_p|torque_)(?P<axis>[xyz])$")
_GRF_KINDS = {"force_v": "grf_N", "force_p": "cop_m", "torque_": "free_moment_Nm"}


@dataclass(frozen=True, eq=False)
class ForcePlate:
    """One plate's signals on its own time base.

    Attributes
    ----------
    name : plate label (``"1"``, ``"left"``, …).
    time_s : ``(T,)`` sample times, s (strictly increasing).
    grf_N : ``(T, 3)`` ground reaction force acting on the body, N.
    cop_m : ``(T, 3)`` centre of pressure in the world frame, m (NaN where the plate is unloaded).
    free_moment_Nm : ``(T, 3)`` free moment about the COP, N·m (usually only the vertical part is non-zero).
    origin : where the coordinates are: ``"lab"`` (the file's lab, as every plate file) or ``"model"`` (reachlab's
        model world, origin on the floor below the ankle: synthetic plates written so, :data:`MODEL_ORIGIN_KEY`).
    """

    name: str
    time_s: np.ndarray
    grf_N: np.ndarray
    cop_m: np.ndarray
    free_moment_Nm: np.ndarray
    origin: str = "lab"

    def __post_init__(self):
        t = check_finite_array(f"force plate {self.name!r} time_s", self.time_s, ndim=1)
        if t.size < 2 or np.any(np.diff(t) <= 0):
            raise ParameterError(f"force plate {self.name!r} time_s: expected >= 2 strictly increasing "
                                 f"samples, got {t.size} samples")
        object.__setattr__(self, "time_s", t)
        for attr in ("grf_N", "cop_m", "free_moment_Nm"):
            a = np.asarray(getattr(self, attr), dtype=float)
            if a.shape != (t.size, 3):
                raise InputShapeError(f"force plate {self.name!r} {attr}: expected shape ({t.size}, 3), "
                                      f"got {a.shape}")
            object.__setattr__(self, attr, a)

    @property
    def rate_hz(self) -> float:
        """Mean sampling rate, Hz."""
        return float((self.time_s.size - 1) / (self.time_s[-1] - self.time_s[0]))

    def delayed(self, offset_s: float, /) -> "ForcePlate":
        """This plate with ``offset_s`` added to its sample times (its file's clock put on the trial's), s."""
        return replace(self, time_s=self.time_s + float(offset_s))

    def resampled(self, time_s, /) -> "ForcePlate":
        """This plate linearly interpolated onto ``time_s`` (must lie within the plate's time span).

        Raises
        ------
        ParameterError
            ``time_s`` reaches outside the plate's recording.
        """
        t = check_finite_array("time_s", time_s, ndim=1)
        lo, hi = self.time_s[0], self.time_s[-1]
        tol = 1e-9 * max(1.0, abs(hi))
        if t.size and (t[0] < lo - tol or t[-1] > hi + tol):
            raise ParameterError(f"force plate {self.name!r}: expected trial times within the plate's "
                                 f"[{lo:.4f}, {hi:.4f}] s, got [{t[0]:.4f}, {t[-1]:.4f}] s")
        cols = [np.column_stack([np.interp(t, self.time_s, a[:, k]) for k in range(3)])
                for a in (self.grf_N, self.cop_m, self.free_moment_Nm)]
        return ForcePlate(self.name, t, *cols, origin=self.origin)

    def to_frame(self) -> pd.DataFrame:
        """This plate as a tidy table, one row per sample, columns :data:`PLATE_COLUMNS`.

        Units
        -----
        As the attributes: s, N, m, N·m.
        """
        return plates_to_frame([self])


def plates_to_frame(plates, /) -> pd.DataFrame:
    """Plates as one long table: a row per plate and sample, columns :data:`PLATE_COLUMNS`.

    Parameters
    ----------
    plates : iterable of ForcePlate

    Returns
    -------
    pandas.DataFrame
        ``plate`` (name), ``time_s``, then the x/y/z parts of ``grf_N``, ``cop_m`` and
        ``free_moment_Nm``; plates follow each other in the given order.

    Units
    -----
    s, N, m, N·m.
    """
    blocks = []
    for p in plates:
        values = np.column_stack([p.time_s, p.grf_N, p.cop_m, p.free_moment_Nm])
        block = pd.DataFrame(values, columns=list(PLATE_COLUMNS[1:]))
        block.insert(0, "plate", p.name)
        blocks.append(block)
    if not blocks:
        return pd.DataFrame({c: pd.Series(dtype=object if c == "plate" else float) for c in PLATE_COLUMNS})
    return pd.concat(blocks, ignore_index=True)


def plates_from_frame(table: pd.DataFrame, /) -> tuple[ForcePlate, ...]:
    """Inverse of :func:`plates_to_frame`: one :class:`ForcePlate` per ``plate`` value, in order of appearance.

    Raises
    ------
    InputShapeError
        A column of :data:`PLATE_COLUMNS` is missing.
    ParameterError
        A plate's times are not strictly increasing (as :class:`ForcePlate`).

    Units
    -----
    s, N, m, N·m.
    """
    missing = [c for c in PLATE_COLUMNS if c not in table.columns]
    if missing:
        raise InputShapeError(f"plate table: expected columns {list(PLATE_COLUMNS)}, missing {missing}")
    plates = []
    for name in pd.unique(table["plate"]):
        rows = table[table["plate"] == name]
        a = rows[list(PLATE_COLUMNS[1:])].to_numpy(dtype=float)
        plates.append(ForcePlate(str(name), a[:, 0], a[:, 1:4], a[:, 4:7], a[:, 7:10]))
    return tuple(plates)


def axis_mapping(frame: str) -> np.ndarray:
    """The rotation ``(3, 3)`` taking a source's axes to reachlab's world for ``frame`` (see :data:`AXIS_MAPPINGS`).

    Raises
    ------
    ParameterError
        Unknown ``frame``.
    """
    try:
        return AXIS_MAPPINGS[frame]
    except (KeyError, TypeError):
        raise ParameterError(f"frame: expected one of {sorted(AXIS_MAPPINGS)}, got {frame!r}") from None


def map_axes(xyz, rotation, /) -> np.ndarray:
    """``rotation @ v`` for every row ``v`` of ``xyz`` (``(..., 3)``).

    A signed axis permutation (every mapping of :data:`AXIS_MAPPINGS`) is applied by indexing, so
    values stay exact and a NaN coordinate stays in its own axis instead of spreading to the others.
    """
    xyz = np.asarray(xyz, dtype=float)
    rot = np.asarray(rotation, dtype=float)
    mag = np.abs(rot)
    if np.all((mag == 0) | (mag == 1)) and np.all(mag.sum(axis=1) == 1) and np.all(mag.sum(axis=0) == 1):
        idx = mag.argmax(axis=1)
        return xyz[..., idx] * rot[np.arange(3), idx]
    return xyz @ rot.T


def cop_where_loaded(grf_N, cop_m, /, *, min_load_N: float = MIN_LOAD_N, vertical: int = 2) -> np.ndarray:
    """``cop_m`` with NaN rows where the vertical force ``grf_N[:, vertical]`` is below ``min_load_N``.

    ``vertical``: the index of the up axis in ``grf_N``'s axes (2: reachlab's world z, a C3D lab's z;
    1: an OpenSim file's y, :data:`OPENSIM_VERTICAL`).

    Units
    -----
    N, m.
    """
    load = float(min_load_N)
    if not (np.isfinite(load) and load >= 0):
        raise ParameterError(f"min_load_N: expected a finite number >= 0 N, got {min_load_N!r}")
    cop = np.array(cop_m, dtype=float)
    cop[~(np.asarray(grf_N, dtype=float)[:, vertical] >= load)] = np.nan
    return cop


def read_grf_mot(path, /, *, frame: str = "opensim", min_load_N: float = MIN_LOAD_N) -> tuple[ForcePlate, ...]:
    """Read an OpenSim ground-reaction ``.mot`` file into one :class:`ForcePlate` per plate.

    Columns ``<prefix>force_v[xyz]`` (force on the body, N), ``<prefix>force_p[xyz]`` (centre of
    pressure, m) and ``<prefix>torque_[xyz]`` (torque about that point: the free moment, N·m) are
    grouped by prefix (``ground_force_vx`` → plate ``"ground"``, ``1_ground_force_vx`` → ``"1_ground"``),
    plates in order of their first column.  Other columns are ignored.

    Parameters
    ----------
    path : str or Path
    frame : {"opensim", "file"}, keyword-only
        Axis mapping (:data:`AXIS_MAPPINGS`): ``"opensim"`` (default; OpenSim writes y-up) maps
        ``(x, y, z)`` to reachlab's ``(x, -z, y)``, z up; ``"file"`` keeps the file's axes.
    min_load_N : float, keyword-only
        Vertical force below which the centre of pressure is set to NaN: the file's y force (OpenSim's
        vertical) whatever ``frame`` says.

    Returns
    -------
    tuple of ForcePlate

    Raises
    ------
    FileFormatError
        As :func:`reachlab.io.read_mot`; no GRF columns; a plate without all three force or point
        columns (names the plate and the missing columns).

    Units
    -----
    s, N, m, N·m, as written by OpenSim (never converted; ``inDegrees`` is ignored).  A plate without
    torque columns gets a zero free moment and a warning.
    """
    path = Path(path)
    rot = axis_mapping(frame)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # inDegrees/nRows notes of the generic reader; re-issued below
        motion = read_mot(path)
    groups: dict[str, dict[str, dict[str, str]]] = {}
    for name in motion.columns.columns:
        m = GRF_COLUMN.match(name)
        if m:
            groups.setdefault(m["prefix"], {}).setdefault(m["kind"], {})[m["axis"]] = name
    if not groups:
        raise FileFormatError("no ground-reaction columns: expected names like 'ground_force_vx', "
                              f"'ground_force_px', 'ground_torque_x', got {', '.join(motion.columns.columns[:6])}",
                              path=path)
    notes = [w for w in motion.warnings if "inDegrees" not in w]
    origin = "model" if motion.header.get(MODEL_ORIGIN_KEY) == "model" else "lab"
    plates = [_grf_plate(path, motion, prefix, cols, rot, min_load_N, notes, origin) for prefix, cols in groups.items()]
    emit(notes)
    return tuple(plates)


def _grf_plate(path, motion, prefix: str, cols, rot, min_load_N, notes: list[str], origin: str) -> ForcePlate:
    """One plate's columns → :class:`ForcePlate` in the world frame."""
    name = prefix.rstrip("_") or "0"
    arrays = {}
    for kind, attr in _GRF_KINDS.items():
        got = cols.get(kind, {})
        missing = [f"{prefix}{kind}{a}" for a in "xyz" if a not in got]
        if kind == "torque_" and len(missing) == 3:
            notes.append(f"{path}: plate {name!r}: no torque columns; free moment taken as 0")
            arrays[attr] = np.zeros((motion.time_s.size, 3))
            continue
        if missing:
            raise FileFormatError(f"plate {name!r}: expected columns {prefix}{kind}x/y/z, missing "
                                  f"{', '.join(missing)}", path=path, column=missing[0])
        arrays[attr] = motion.columns[[got[a] for a in "xyz"]].to_numpy(dtype=float)
    # loaded or not by the file's own vertical (OpenSim's y), before any axis mapping
    arrays["cop_m"] = cop_where_loaded(arrays["grf_N"], arrays["cop_m"], min_load_N=min_load_N,
                                       vertical=OPENSIM_VERTICAL)
    return ForcePlate(name, motion.time_s, *(map_axes(arrays[a], rot) for a in ("grf_N", "cop_m", "free_moment_Nm")),
                      origin)


def write_grf_mot(path, plates, /, *, frame: str = "opensim", decimals: int = 10) -> Path:
    """Write plates on one time base as an OpenSim ground-reaction ``.mot`` (atomically).

    Columns ``<i>_ground_force_v[xyz]``, ``<i>_ground_force_p[xyz]``, ``<i>_ground_torque_[xyz]``
    (``i`` = 1, 2, … in the order given), in the file axes of ``frame`` (``"opensim"``: y up, the
    inverse of :func:`read_grf_mot`'s mapping), so ``read_grf_mot(path, frame=frame)`` gives the
    plates back (names ``"1_ground"``, ``"2_ground"``…; an unloaded COP, NaN, is written as 0).

    Raises
    ------
    ParameterError
        No plates, or plates on different time bases.

    Units
    -----
    s, N, m, N·m.
    """
    plates = list(plates)
    if not plates or any(p.time_s.shape != plates[0].time_s.shape or np.any(p.time_s != plates[0].time_s)
                         for p in plates):
        raise ParameterError("plates: expected one or more ForcePlate on one time base")
    to_file = axis_mapping(frame).T
    cols = {}
    for i, p in enumerate(plates, start=1):
        for kind, arr in (("force_v", p.grf_N), ("force_p", np.nan_to_num(p.cop_m)), ("torque_", p.free_moment_Nm)):
            mapped = map_axes(arr, to_file)
            for k, axis in enumerate("xyz"):
                cols[f"{i}_ground_{kind}{axis}"] = mapped[:, k]
    origin = {p.origin for p in plates}
    if len(origin) > 1:
        raise ParameterError(f"plates: expected one origin (lab or model) for all plates, got {sorted(origin)}")
    header = {MODEL_ORIGIN_KEY: "model"} if origin == {"model"} else None
    return write_mot(path, plates[0].time_s, cols, name=Path(path).stem, in_degrees=False, decimals=decimals,
                     header=header)
