"""Exports for OpenSim users: a processed folder or a simulations folder → ``.mot``/``.sto`` or CSV files.

For every ok trial of a processed folder (``reachlab ingest``) or every succeeded run of a
simulations folder (``reachlab simulate``/``compare``), four tables are written into the output
folder, each named ``<trial id or run stem>_<table>.<ext>``:

``angles``
    ``time`` and the joint angles, one column per reachlab DoF (``knee_flex`` …); OpenSim
    ``.mot`` in degrees (``inDegrees=yes``).
``moments``
    The net joint moments, OpenSim inverse-dynamics names ``<coordinate>_moment`` (the
    coordinates are reachlab's DoF names), N·m; ``.sto`` (``inDegrees=no``).
``com``
    Whole-body centre of mass ``com_px, com_py, com_pz`` (m; the ``_p[xyz]`` point names of
    OpenSim's force files); ``.sto``.
``hand``
    End effector position ``hand_px …`` (m) and velocity ``hand_vx …`` (m/s); ``.sto``.

Formats: ``mot`` (angles ``.mot``, the rest ``.sto``, as OpenSim's tools write them), ``sto``
(all four ``.sto``, angles still in degrees), ``csv`` (plain CSV of the same tables in SI, the
units in the column names: ``time_s``, ``knee_flex_rad``, ``knee_flex_moment_N_m``, ``com_x_m``,
``hand_vx_m_s``) or ``trc`` (angles ``.mot``, moments ``.sto`` and the COM and hand as the two
points ``COM`` and ``HAND`` of a ``<item>_points.trc``, mm).

Frame (``frame=``): positions and velocities (COM, hand) are in reachlab's world frame (x anterior,
y left, z up; ``"reachlab"``, the default) or OpenSim's ground frame (x anterior, y up, z right;
``"opensim"``: reachlab's (x, y, z) → (x, z, −y), a proper rotation).  Joint angles and moments do not
depend on it.  Every file says its frame: a line of the ``.mot``/``.sto`` header, a ``#`` first line of
a CSV, the TRC's header comment; and ``index.csv`` lists every file written with its trial or run
(``file, table, item, kind, subject, target, trial, cost, formulation, start, frame``).
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from reachlab._version import __version__
from reachlab.errors import FileFormatError, ParameterError
from reachlab.ingest.layout import TRIALS_FILE, check_processed, load_trajectory, load_trials
from reachlab.io.atomic import write_csv, write_text
from reachlab.io.mot import read_mot
from reachlab.io.opensim_write import DEGREES_LINE, SI_UNITS_LINE, write_mot, write_sto
from reachlab.io.trc import TRCFile, write_trc
from reachlab.simulation.runner import RUNS_DIR, read_run_trajectory
from reachlab.trajectory.schema import XYZ
from reachlab.vocabulary import DOF_NAMES

#: the ``--format`` values
FORMATS = ("mot", "sto", "csv", "trc")
#: the ``--frame`` values and the line each file carries
FRAMES = ("reachlab", "opensim")
FRAME_LINES = {"reachlab": "Frame: reachlab world, x anterior, y left, z up (positions m, velocities m/s)",
               "opensim": "Frame: OpenSim ground, x anterior, y up, z right (reachlab (x, y, z) -> (x, z, -y); "
                          "positions m, velocities m/s)"}
#: the table of every file written, in the output folder
INDEX_FILE = "index.csv"
INDEX_COLUMNS = ("file", "table", "item", "kind", "subject", "target", "trial", "cost", "formulation", "start",
                 "frame")
#: reachlab world → OpenSim ground (rows: OpenSim's x, y, z)
TO_OPENSIM = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
#: the two kinds of folder exported
PROCESSED, SIMULATIONS = "processed", "simulations"
#: the tables written per trial or run, in order
TABLES = ("angles", "moments", "com", "hand")
_NAMES = {"angles": "Coordinates", "moments": "Inverse Dynamics Generalized Forces", "com": "Center of Mass",
          "hand": "Hand Kinematics"}


@dataclass(frozen=True)
class ExportResult:
    """What :func:`export` wrote.

    Attributes
    ----------
    kind : ``"processed"`` or ``"simulations"``
    format : one of :data:`FORMATS`
    out_dir : Path
    written : tuple of (str, tuple of Path)
        Per trial id / run stem exported, in order, the files written for it.
    skipped : tuple of (str, str)
        ``(what, reason)`` for runs left out (failed, no trajectory, unreadable record) and for
        tables not written because every value is NaN (``<item>_<table>``; e.g. the joint
        angles of a min-jerk run, which is a hand path only).
    """

    kind: str
    format: str
    out_dir: Path
    written: tuple[tuple[str, tuple[Path, ...]], ...]
    skipped: tuple[tuple[str, str], ...] = ()

    @property
    def items(self) -> tuple[str, ...]:
        """The trial ids / run stems exported."""
        return tuple(item for item, _ in self.written)

    @property
    def files(self) -> tuple[Path, ...]:
        """Every file written."""
        return tuple(p for _, paths in self.written for p in paths)


def detect_kind(folder, /) -> str:
    """``"processed"`` (the folder has ``trials.parquet``) or ``"simulations"`` (it has ``runs/``).

    Raises
    ------
    ParameterError
        The folder does not exist, or is neither.
    """
    root = Path(folder)
    if not root.is_dir():
        raise ParameterError(f"folder: expected a processed folder or a simulations folder, got {root}, which "
                             f"{'is not a folder' if root.exists() else 'does not exist'}")
    if (root / TRIALS_FILE).is_file():
        return PROCESSED
    if (root / RUNS_DIR).is_dir():
        return SIMULATIONS
    raise ParameterError(f"folder: expected a processed folder (with {TRIALS_FILE}, from 'reachlab ingest') or a "
                         f"simulations folder (with {RUNS_DIR}/, from 'reachlab simulate'), got {root}, which has "
                         "neither")


def _spec() -> dict[str, list[tuple[str, str, str]]]:
    """Per export table: ``(OpenSim-style name, CSV name with unit, trajectory column)``."""
    return {"angles": [(n, f"{n}_rad", f"q_{n}") for n in DOF_NAMES],
            "moments": [(f"{n}_moment", f"{n}_moment_N_m", f"tau_{n}") for n in DOF_NAMES],
            "com": [(f"com_p{a}", f"com_{a}_m", f"com_{a}_m") for a in XYZ],
            "hand": [(f"hand_p{a}", f"hand_{a}_m", f"hand_{a}_m") for a in XYZ]
            + [(f"hand_v{a}", f"hand_v{a}_m_s", f"hand_v{a}_m_s") for a in XYZ]}


def tables(trajectory: pd.DataFrame, /, *, csv_names: bool = False, frame: str = "reachlab") -> dict[str, pd.DataFrame]:
    """The four export tables of a trajectory table, SI, ``time`` first; COM and hand in ``frame``.

    Column names OpenSim-style (``time``, ``knee_flex``, ``knee_flex_moment``, ``com_px``,
    ``hand_vx``), or with ``csv_names`` carrying their units (``time_s``, ``knee_flex_rad``,
    ``knee_flex_moment_N_m``, ``com_x_m``, ``hand_vx_m_s``).

    Raises
    ------
    FileFormatError
        A column the tables need is missing (named).

    Units
    -----
    s, rad, N·m, m, m/s (the trajectory table's own units).
    """
    spec = _spec()
    need = ["time_s", *(col for rows in spec.values() for _, _, col in rows)]
    missing = [c for c in need if c not in trajectory.columns]
    if missing:
        raise FileFormatError(f"trajectory table: expected the columns of reachlab.trajectory.schema, got a "
                              f"table without {', '.join(missing[:5])}{' …' if len(missing) > 5 else ''}")
    frame = check_choice(frame, FRAMES, "frame")
    time = {"time_s" if csv_names else "time": trajectory["time_s"].to_numpy(dtype=float)}
    out = {name: pd.DataFrame({**time, **{(csv if csv_names else sto): trajectory[col].to_numpy(dtype=float)
                                          for sto, csv, col in rows}})
           for name, rows in spec.items()}
    if frame == "opensim":
        for name, rows in (("com", spec["com"]), ("hand", spec["hand"][:3]), ("hand", spec["hand"][3:])):
            cols = [csv if csv_names else sto for sto, csv, _ in rows]
            out[name][cols] = out[name][cols].to_numpy() @ TO_OPENSIM.T
    return out


def write_tables(trajectory: pd.DataFrame, out_dir, item: str, /, *, fmt: str = "mot", frame: str = "reachlab",
                 skipped: list | None = None) -> list[Path]:
    """Write the export tables of one trajectory as ``<out_dir>/<item>_<table>.<ext>`` (COM, hand in ``frame``).

    Returns the paths written (each atomically).  A table whose values are all NaN is not
    written; ``(<item>_<table>, reason)`` is appended to ``skipped`` if given.  See the module
    docstring for the formats.

    Units
    -----
    SI in; the files: degrees for the angles of ``mot``/``sto``, SI otherwise.
    """
    fmt = check_format(fmt)
    out = Path(out_dir)
    written = []
    every = tables(trajectory, csv_names=fmt == "csv", frame=frame)
    for name, table in every.items():
        columns = table.iloc[:, 1:]
        if columns.isna().to_numpy().all():
            if skipped is not None:
                skipped.append((f"{item}_{name}", "every value is NaN (not computed for this trajectory)"))
            continue
        if fmt == "csv":
            written.append(write_text(out / f"{item}_{name}.csv", f"# {FRAME_LINES[frame]}\n"
                                      + table.to_csv(index=False, lineterminator="\n")))
            continue
        if fmt == "trc" and name in ("com", "hand"):
            continue
        angles = name == "angles"
        ext = "mot" if fmt in ("mot", "trc") and angles else "sto"
        written.append((write_mot if ext == "mot" else write_sto)(
            out / f"{item}_{name}.{ext}", table["time"].to_numpy(), columns,
            name=f"{item} {_NAMES[name]} (reachlab {__version__})", in_degrees=angles,
            angles=list(columns.columns) if angles else None,
            description=SI_UNITS_LINE + ("\n" + DEGREES_LINE if angles else "") + "\n" + FRAME_LINES[frame]))
    if fmt == "trc":
        written.append(_write_points(every, out / f"{item}_points.trc", frame))
    return written


def _write_points(every: dict, path: Path, frame: str) -> Path:
    """The COM and hand positions as the points ``COM`` and ``HAND`` of a TRC (mm), its frame in the header."""
    time = every["com"]["time"].to_numpy(dtype=float)
    points = np.stack([every["com"][[f"com_p{a}" for a in XYZ]].to_numpy(dtype=float),
                       every["hand"][[f"hand_p{a}" for a in XYZ]].to_numpy(dtype=float)], axis=1)
    rate = 1.0 / float(np.median(np.diff(time))) if time.size > 1 else 1.0
    trc = TRCFile(None, ("COM", "HAND"), rate, np.arange(1, time.size + 1), time, points)
    return write_trc(trc, path, units="mm", comment=FRAME_LINES[frame])


def check_format(fmt: str, /) -> str:
    """The one of :data:`FORMATS` that ``fmt`` names, whatever its letter case; else :class:`ParameterError`."""
    return check_choice(fmt, FORMATS, "format")


def check_choice(value: str, choices, what: str, /) -> str:
    """The one of ``choices`` that ``value`` names, whatever its letter case; else :class:`ParameterError`."""
    found = [c for c in choices if c == str(value).lower()]
    if not found:
        raise ParameterError(f"{what}: expected one of {', '.join(choices)}, got {value!r}")
    return found[0]


def _processed_items(root: Path):
    """(trial id, loader) of every ok trial of a processed folder, in the trials-table order."""
    check_processed(root)
    trials = load_trials(root)
    ok = trials[trials["ok"].astype(bool)]
    return [(str(r.trial_id), (lambda tid=str(r.trial_id): load_trajectory(root, tid)),
             {"kind": "trial", "subject": str(r.subject), "target": str(r.target), "trial": r.trial})
            for r in ok.itertuples(index=False)], []


def _run_items(root: Path):
    """(run stem, loader) of every succeeded run with a trajectory; ``(stem, reason)`` for the others."""
    items, skipped = [], []
    for meta in sorted((root / RUNS_DIR).glob("*.json")):
        stem = meta.stem
        try:
            rec = json.loads(meta.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            skipped.append((stem, f"unreadable record {meta} ({type(exc).__name__})"))
            continue
        if not isinstance(rec, dict) or rec.get("error"):
            skipped.append((stem, f"failed run: {rec.get('error') if isinstance(rec, dict) else 'not a record'}"))
            continue
        traj = root / RUNS_DIR / f"{stem}.parquet"
        if not rec.get("trajectory") or not traj.is_file():
            skipped.append((stem, f"no trajectory {traj} (run without keeping trajectories?)"))
            continue
        info = {"kind": "run", "subject": rec.get("label") or "", "target": rec.get("target", ""),
                "cost": rec.get("cost", ""), "formulation": rec.get("formulation", ""), "start": rec.get("start", 0)}
        items.append((stem, (lambda traj=traj: read_run_trajectory(traj)), info))
    return items, skipped


def export(folder, /, *, out_dir, fmt: str = "mot", frame: str = "reachlab", progress=None) -> ExportResult:
    """Export every ok trial (processed folder) or succeeded run (simulations folder) of ``folder``.

    Parameters
    ----------
    folder : str or Path
        A processed folder (``trials.parquet``) or a simulations folder (``runs/``); detected.
    out_dir : str or Path, keyword-only
        Where the files go (created; existing files of the same names are replaced).
    fmt : ``"mot"``, ``"sto"``, ``"csv"`` or ``"trc"``, keyword-only
    frame : ``"reachlab"`` (x anterior, y left, z up) or ``"opensim"`` (x anterior, y up, z right), keyword-only
        The frame of the COM and hand positions and velocities (module docstring).
    progress : callable, keyword-only, optional
        Called with each item's id after its files are written.

    Raises
    ------
    ParameterError
        Unknown format, a folder that does not exist or is neither kind, or nothing to export.
    FileFormatError
        A processed folder whose ok trials lack trajectories, an unreadable trajectory.

    Units
    -----
    See :func:`write_tables`.
    """
    fmt, frame = check_format(fmt), check_choice(frame, FRAMES, "frame")
    root = Path(folder)
    kind = detect_kind(root)
    items, skipped = (_processed_items if kind == PROCESSED else _run_items)(root)
    if not items:
        what = "ok trial" if kind == PROCESSED else "succeeded run with a trajectory"
        raise ParameterError(f"folder: expected at least one {what} in {root}, got none"
                             + (f" ({len(skipped)} skipped: {skipped[0][1]})" if skipped else ""))
    written, index = [], []
    for item, load, info in items:
        paths = tuple(write_tables(load(), out_dir, item, fmt=fmt, frame=frame, skipped=skipped))
        written.append((item, paths))
        index += [{"file": p.name, "table": p.stem[len(item) + 1:], "item": item, **info, "frame": frame} for p in paths]
        if progress is not None:
            progress(item)
    write_csv(pd.DataFrame(index).reindex(columns=list(INDEX_COLUMNS)), Path(out_dir) / INDEX_FILE)
    return ExportResult(kind, fmt, Path(out_dir), tuple(written), tuple(skipped))


def exported_angles(path, /) -> tuple[np.ndarray, np.ndarray]:
    """Read an exported angles file (``.mot``/``.sto``/``.csv``) back → ``(time_s (T,), q (T, 36))`` in rad.

    For checks and round trips; the DoF columns in ``DOF_NAMES`` order.

    Units
    -----
    s, rad.
    """
    path = Path(path)
    if path.suffix == ".csv":
        df = pd.read_csv(path, comment="#")
        return df["time_s"].to_numpy(dtype=float), df[[f"{n}_rad" for n in DOF_NAMES]].to_numpy(dtype=float)
    motion = read_mot(path, angles=list(DOF_NAMES))
    return motion.joint_angles({n: n for n in DOF_NAMES})
