"""One ingest worker: reads, calibrates and processes the trials of one subject chunk (what ``ingest`` runs).

Per trial: read → (sensors: calibrate; markers: the subject's static calibration and scaled body) → joint
angles → the stages after the angles, with the trial's hand loads → force plates in the model's world
(:mod:`reachlab.ingest.lab_plates`) → the plate checks → the plausibility checks
(:mod:`reachlab.ingest.plausibility`) → one trajectory file and one ``trials`` row.  A problem with a
trial's plates or hand loads does not fail the trial: it is a warning in its row
(:mod:`reachlab.ingest.trial_warnings`); with ``ingest.strict`` every warning fails its trial.

Units
-----
SI; see :mod:`reachlab.ingest.layout` for the table units.
"""
from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from reachlab.body.anthropometry import Subject
from reachlab.body.model import build_body
from reachlab.errors import ParameterError, ReachlabError
from reachlab.ingest.angles import process_joint_angle_trial
from reachlab.ingest.inputs import read_static, read_trial, resolve_inputs
from reachlab.ingest.lab_plates import place_hand_loads, place_plates, plate_mass_kg, select_plates
from reachlab.ingest.layout import failed_row, trajectory_path, write_trajectory
from reachlab.ingest.markers import calibrate_subject, marker_columns, solve_angles
from reachlab.ingest.pipeline import process_angles, process_trial, trial_id
from reachlab.ingest.plates import find_plate_file, no_plate_metrics, plate_metrics, read_plate_file
from reachlab.ingest.plausibility import moment_warning, pelvis_warning, plates_warning, two_leg_warning
from reachlab.ingest.sources import Source, static_path
from reachlab.ingest.trial_warnings import (
    DEFAULT_KIND,
    TrialWarning,
    join_notes,
    join_warnings,
    kinded,
    parse_warnings,
    strict_error,
)
from reachlab.io import FileFormatWarning, lookup_subject, read_subjects
from reachlab.io.atomic import OutputError
from reachlab.io.hand_loads import read_hand_loads
from reachlab.kinematics import calibrate
from reachlab.kinematics.lab import LabFrame, lab_to_model, parse_lab_axes
from reachlab.settings import IngestSettings

#: subjects.csv columns of measured widths a marker set may use (``<name>_width_m``)
WIDTH_SUFFIX = "_width_m"


def message(exc: Exception, path: Path) -> str:
    """One line naming ``path`` for a trial that failed."""
    if isinstance(exc, ReachlabError):
        text = str(exc)
        return text if str(path) in text or path.name in text else f"{path}: {text}"
    return f"{path}: unexpected {type(exc).__name__}: {exc}"


def recorded(read, /, *args) -> tuple[object, list[TrialWarning]]:
    """``(read(*args), its FileFormatWarnings as data warnings)``: a companion file's repairs (plates, hand loads)
    are the trial's warnings, printed in the summary; other warnings are issued as usual."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", FileFormatWarning)
        out = read(*args)
    ours = [w for w in caught if issubclass(w.category, FileFormatWarning)]
    for w in caught:
        if w not in ours:
            warnings.warn(w.message, w.category, stacklevel=2)
    return out, kinded(DEFAULT_KIND, [str(w.message) for w in ours])


def _widths(rec: dict) -> dict:
    out = {}
    for key, value in rec.items():
        if str(key).endswith(WIDTH_SUFFIX) and str(value).strip() not in ("", "nan"):
            try:
                out[str(key)[:-len(WIDTH_SUFFIX)]] = float(value)
            except ValueError:
                raise ParameterError(f"subjects.csv column {key!r}: expected a width in m, got {value!r}") from None
    return out


class Worker:
    """Processes sources of one subject chunk; caches bodies, static calibrations and marker calibrations."""

    def __init__(self, raw_dir: Path, out_dir: Path, cfg: IngestSettings):
        self.raw, self.out, self.cfg = raw_dir, out_dir, cfg
        self.subjects = read_subjects(raw_dir / cfg.subjects_file)
        self.inputs = resolve_inputs(raw_dir, cfg)
        self.bodies: dict = {}
        self.static: dict = {}
        self.markers: dict = {}

    def body(self, rec: dict):
        subj = Subject(rec["mass_kg"], rec["height_m"], rec["sex"])
        if subj not in self.bodies:
            self.bodies[subj] = build_body(subj, end_effector=self.cfg.end_effector)
        return self.bodies[subj]

    def _static(self, subject: str):
        path = static_path(self.raw, subject, self.cfg)
        if path is not None and not path.is_file():
            raise ParameterError(f"static_file: expected the static trial {path} for subject {subject!r}, "
                                 f"but it does not exist")
        return path

    def calibration(self, subject: str):
        path = self._static(subject)
        if path is None:
            return None
        if subject not in self.static:
            self.static[subject] = calibrate(read_static(path, subject, self.inputs, self.cfg), whole=True)
        return self.static[subject]

    def marker_subject(self, subject: str, rec: dict):
        """The subject's :class:`~reachlab.ingest.markers.MarkerSubject` (static trial → calibration, scaled body)."""
        if subject not in self.markers:
            static = read_static(self._static(subject), subject, self.inputs, self.cfg)
            subj = Subject(rec["mass_kg"], rec["height_m"], rec["sex"])
            self.markers[subject] = calibrate_subject(static, self.inputs.marker_set, subj, lab_axes=self.cfg.lab_axes,
                                                      widths_m=_widths(rec), end_effector=self.cfg.end_effector)
        return self.markers[subject]

    def settings_lab(self, body):
        """The lab frame of a sensor/joint-angle trial: ``ankle_lab_m`` and ``lab_axes`` (auto: the model's axes)."""
        if self.cfg.ankle_lab_m is None:
            return None
        axes = parse_lab_axes(self.cfg.lab_axes) or ("+x", "+z")
        return LabFrame.from_ankle(lab_to_model(*axes), self.cfg.ankle_lab_m, float(body.segments[0].offset_m[2]))

    def hand_loads(self, src: Source, trial, lab) -> tuple[list, list[TrialWarning]]:
        """``(model-world PointLoads, warnings)`` of the trial's hand-loads file (none: ``([], [])``)."""
        if not self.cfg.hand_loads:
            return [], []
        path = find_plate_file(src.path, pattern=self.cfg.hand_loads)
        if path is None:
            return [], [TrialWarning("hand-loads", f"hand loads not used: expected {self.cfg.hand_loads!r} beside "
                                                   f"the trial, not found")]
        loads, found = recorded(read_hand_loads, path)
        loads = loads.resampled(np.asarray(trial.time_s, float) - self.cfg.plate_time_offset_s)
        return place_hand_loads(loads, lab, source=path), found

    def _read_plates(self, path: Path, row: dict):
        """The plates of ``path``; the reader's warnings go to the trial's ``row`` (``data`` warnings)."""
        plates, found = recorded(lambda p: read_plate_file(p, allow_truncated=self.cfg.allow_truncated_c3d,
                                                            plate_format=self.inputs.plate_format), path)
        row["warnings"] = join_warnings(row["warnings"], *found)
        return plates

    def plates(self, src: Source, res, body, lab, *, feet=None, foot_com=None, loads=()) -> dict:
        """The trial's force-plate metrics and plate mass (NaN without plates; a plate problem is a warning)."""
        try:
            path = find_plate_file(src.path, pattern=self.cfg.force_plates)
            if path is None:
                res.row["warnings"] = join_warnings(res.row["warnings"], TrialWarning("plates-unused", (
                    f"force plates not used: expected the plate file {self.cfg.force_plates!r} beside the trial, "
                    "not found (no plate checks)")))
                return {**no_plate_metrics(), "plate_mass_kg": float("nan")}
            plates = place_plates(self._read_plates(path, res.row), lab, source=path)
            plates, notes = select_plates(plates, names=self.cfg.plates, feet_m=feet, source=path)
            metrics = plate_metrics(res, body, plates, time_offset_s=self.cfg.plate_time_offset_s,
                                    foot_com_m=foot_com, loads=loads)
            t = res.table["time_s"].to_numpy(float)
            on_clock = [p.delayed(self.cfg.plate_time_offset_s).resampled(t) for p in plates]
            quiet = slice(None) if res.events is None else slice(0, max(res.events.onset, 2))
            metrics["plate_mass_kg"] = plate_mass_kg(on_clock, gravity_m_s2=body.gravity_m_s2, samples=quiet)
            res.row["notes"] = join_notes(res.row.get("notes", ""), *notes)
            res.row["warnings"] = join_warnings(res.row["warnings"], plates_warning(metrics))
            return metrics
        except ReachlabError as exc:
            unused = TrialWarning("plates-unused", f"force plates not used: {exc}")
            res.row["warnings"] = join_warnings(res.row["warnings"], unused)
            return {**no_plate_metrics(), "plate_mass_kg": float("nan")}

    def _process(self, src: Source, trial, rec: dict):
        """``(TrialResult, body, lab, feet, foot_com, loads)`` of one trial."""
        if self.inputs.kind == "markers":
            ms = self.marker_subject(trial.subject, rec)
            angles, tracking = solve_angles(trial, ms, method=self.cfg.marker_method,
                                            max_gap_samples=self.cfg.max_gap_samples, leg=self.cfg.leg)
            loads, load_note = self.hand_loads(src, trial, tracking.lab)
            res = process_angles(trial, angles, ms.body, settings=self.cfg, source=src.name, reach_optional=True,
                                 loads=loads)
            row, marker_warnings, notes = marker_columns(trial, ms, angles, tracking,
                                                         window=res.row["window_samples"], order=self.cfg.order)
            res.row.update(row)
            res.row["warnings"] = join_warnings(res.row["warnings"], *load_note, *marker_warnings)
            res.row["notes"] = join_notes(res.row.get("notes", ""), *notes)
            feet = np.array([tracking.markers[:, trial.labels.index(m)] for side in ms.calibration.marker_set.feet.values()
                             for m in side if m in trial.labels] + list(tracking.ankles_m.values()))
            feet = np.nanmedian(feet, axis=1) if feet.size else None
            return res, ms.body, tracking.lab, feet, ms.calibration.foot_com_m, loads
        body = self.body(rec)
        lab = self.settings_lab(body)
        loads, load_note = self.hand_loads(src, trial, lab)
        if self.inputs.kind == "joint_angles":
            res = process_joint_angle_trial(trial, body, settings=self.cfg, source=src.name, loads=loads)
        else:
            res = process_trial(trial, body, settings=self.cfg, calibration=self.calibration(trial.subject),
                                source=src.name, loads=loads)
        res.row["warnings"] = join_warnings(res.row["warnings"], *load_note,
                                            two_leg_warning(body, res.angles.sides),
                                            pelvis_warning(getattr(trial, "translations_m", {}), body, res.angles.q))
        feet = None if lab is None else np.array([body.segments[0].offset_m])
        return res, body, lab, feet, None, loads

    def run(self, src: Source, taken: dict) -> tuple[dict, dict]:
        trial = None
        try:
            trial = read_trial(src.path, self.inputs, self.cfg)  # reader warnings kept in trial.warnings
            tid = trial_id(trial.subject, trial.target, trial.trial)
            if tid in taken:
                raise ParameterError(f"{src.path}: duplicate trial {tid!r} (subject, target, trial already "
                                     f"given by {taken[tid]})")
            taken[tid] = src.name
            rec = lookup_subject(self.subjects, trial.subject, source=src.path)
            res, body, lab, feet, foot_com, loads = self._process(src, trial, rec)
            if self.cfg.force_plates:
                res.row.update(self.plates(src, res, body, lab, feet=feet, foot_com=foot_com, loads=loads))
            res.row["warnings"] = join_warnings(res.row["warnings"], moment_warning(
                res.dynamics.tau_active, trial.time_s, float(rec["mass_kg"])))
            if self.cfg.strict and (found := parse_warnings(res.row["warnings"])):
                raise strict_error(src.path, found, where=self.cfg.where("strict"))
            out = trajectory_path(self.out, tid)
            write_trajectory(res.table, out, subject=str(trial.subject), synthetic=bool(res.row["synthetic"]),
                             lab_frame=None if lab is None else lab.as_dict())
            return res.row, {"sha256": src.sha256, "trial_id": tid, "ok": True,
                             "output": out.relative_to(self.out).as_posix(), "error": ""}
        except OutputError:   # an output that cannot be written stops the batch (one line, exit code 2)
            raise
        except Exception as exc:  # the batch goes on; KeyboardInterrupt etc. still stop it
            msg = message(exc, src.path)
            who = dict(subject=trial.subject, target=trial.target, trial=trial.trial) if trial else \
                dict(subject=src.subject)
            return failed_row(src.name, msg, **who), {"sha256": src.sha256, "trial_id": "", "ok": False,
                                                      "output": "", "error": msg}


def run_chunk(raw_dir: Path, out_dir: Path, cfg: IngestSettings, chunk: list[Source], taken: dict):
    """Worker entry point: process one chunk → ``[(source name, row, manifest entry)]``."""
    worker = Worker(raw_dir, out_dir, cfg)
    taken = dict(taken)
    return [(src.name, *worker.run(src, taken)) for src in chunk]
