"""The clips of a study folder: a processed folder's trials (and their means), a simulations folder's runs.

:func:`trial_clips` reads an ingest output (``trials.parquet`` + ``trajectories/``): one clip per ok reach
trial, one mean reach per subject × target and one per target over all subjects (:func:`~reachlab.viewer.clips.mean_clip`).
Each trial's target is the target of the subject's body (:func:`reachlab.body.targets.target_position`), the
body built from ``subjects.csv`` where one is given or found, else from the stature the trial's own standing
posture shows (``info['body']`` says which).  :func:`simulation_clips` reads the run records of a simulations
folder (``runs/*.json`` + their trajectory tables): per target × strategy × body, the main run (start 0, the
comparison's formulation and target plane; min jerk's closed form), converged or flagged.

Units
-----
m (positions), s.
"""
from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from reachlab.body.anthropometry import Subject, _relative_params
from reachlab.body.model import build_body
from reachlab.body.targets import target_position
from reachlab.errors import FileFormatError, ParameterError
from reachlab.ingest.layout import (TRAJECTORY_DIR, TRIALS_FILE, load_trajectory, load_trials, reaches,
                                    trajectory_path, trial_lab_frame)
from reachlab.io.subjects import read_subjects
from reachlab.simulation.runner import read_run_trajectory
from reachlab.viewer.clips import POINTS, VIEW_COLUMNS, Clip, mean_clip, table_clip
from reachlab.viewer.markers import MARKER_KIND, MarkerSolver, trial_markers
from reachlab.viewer.plates import grf_curves, ingest_config
from reachlab.vocabulary import REFERENCE_MOTIONS

#: where the run records of a simulations folder are
RUNS_DIR = "runs"
#: the closed-form formulation of min jerk (a reference motion, not an optimisation)
CLOSED_FORM = "closed-form"
#: foot width as a fraction of its length (de Leva gives no foot width; typical adult feet 0.36–0.40), for the
#: base of support drawn under the model's fixed feet
FOOT_WIDTH_PER_LENGTH = 0.38
#: heel → ankle as a fraction of the foot length (the assumption of reachlab.dynamics.ground)
ANKLE_FROM_HEEL = 0.25
#: a standing model's vertex height per stature (the model's segments stack to the stature)
_VERTEX = POINTS.index("vertex")


@lru_cache(maxsize=64)
def _body(height_m: float, mass_kg: float, sex: str):
    return build_body(Subject(float(mass_kg), float(height_m), sex))


@lru_cache(maxsize=8)
def _foot_length_rel(sex: str) -> float:
    return float(_relative_params("foot", sex)["length_rel"])


def base_of_support(height_m: float, sex: str = "mixed", /) -> list[list[float]]:
    """The feet's outline on the floor ``[[x, y], …]`` m: heel → toe along x from de Leva's foot length
    (ankle at :data:`ANKLE_FROM_HEEL`), both feet side by side about y = 0 (:data:`FOOT_WIDTH_PER_LENGTH`)."""
    length = _foot_length_rel(sex) * float(height_m)
    heel, toe, half = -ANKLE_FROM_HEEL * length, (1 - ANKLE_FROM_HEEL) * length, FOOT_WIDTH_PER_LENGTH * length
    return [[heel, -half], [toe, -half], [toe, half], [heel, half]]


def find_subjects(processed_dir: Path) -> Path | None:
    """A ``subjects.csv`` beside the processed folder's inputs (``../raw/**/subjects.csv``), if exactly one."""
    found = sorted(Path(processed_dir).resolve().parent.glob("raw/**/subjects.csv"))
    return found[0] if len(found) == 1 else None


def _subject_bodies(subjects_csv, ids) -> dict:
    if subjects_csv is None:
        return {}
    table = read_subjects(subjects_csv)
    rows = {str(r.subject): r for r in table.itertuples(index=False)}
    return {s: (float(rows[s].height_m), float(rows[s].mass_kg), str(rows[s].sex)) for s in ids if s in rows}


def _trial_info(row, body_key, estimated: bool, plane: str) -> dict:
    h, m, sex = body_key
    target = target_position(_body(h, m, sex), str(row.target), plane=plane)
    return {"kind": "trial", "subject": str(row.subject), "target": str(row.target), "trial": int(row.trial),
            "id": str(row.trial_id), "onset_idx": int(row.onset_idx), "contact_idx": int(row.contact_idx),
            "peak_idx": int(row.peak_idx), "warnings": str(row.warnings or ""), "synthetic": bool(row.synthetic),
            "final_error_mm": float(row.final_error_mm), "movement_time_s": float(row.movement_time_s),
            "target_m": target.tolist(), "height_m": h, "sex": sex, "bos": base_of_support(h, sex),
            "body": f"{'stature from the standing posture' if estimated else 'subjects.csv'}: {h:.3f} m, {sex}",
            "marker_rmse_mm": float(getattr(row, "marker_rmse_mm", np.nan))}


def _trial_clip(processed_dir: Path, trial_id: str) -> Clip:
    """The clip of one trial, reading only :data:`VIEW_COLUMNS` when they are all there and finite."""
    path = trajectory_path(processed_dir, trial_id)
    try:
        names = set(pq.read_schema(path).names)
    except (OSError, pa.ArrowException) as exc:
        raise FileFormatError(f"unreadable trajectory ({exc}); expected the Parquet table ingest writes",
                              path=path) from None
    if set(VIEW_COLUMNS) <= names:
        clip = table_clip(pd.read_parquet(path, columns=list(VIEW_COLUMNS)), {}, where=str(path))
        if np.isfinite(clip.points).all() and not clip.info.get("hand_only"):
            return clip
    return table_clip(load_trajectory(processed_dir, trial_id), {}, where=str(path))


def trial_clips(processed_dir, /, *, subjects_csv=None, target_plane: str = "protocol") -> list[Clip]:
    """Clips of the ok reach trials of ``processed_dir``, then the means (per subject × target, per target);
    with ``subjects_csv`` (in the ingest's input folder) the trials' plates too (:mod:`reachlab.viewer.plates`) and,
    for marker trials, their measured and model markers (:mod:`reachlab.viewer.markers`)."""
    processed_dir = Path(processed_dir)
    if not (processed_dir / TRIALS_FILE).is_file():
        raise ParameterError(f"{processed_dir}: expected a processed folder ({TRIALS_FILE}, {TRAJECTORY_DIR}/), "
                             f"found no {TRIALS_FILE}")
    trials = load_trials(processed_dir)
    trials = trials[reaches(trials)].sort_values(["subject", "target", "trial"])
    bodies = _subject_bodies(subjects_csv, set(trials["subject"].astype(str)))
    raw_dir = Path(subjects_csv).parent if subjects_csv is not None else None  # the ingest's input folder
    cfg = ingest_config(processed_dir)
    solver = MarkerSolver(raw_dir, cfg) if raw_dir is not None and cfg.get("kind") == MARKER_KIND else None
    clips = []
    for row in trials.itertuples(index=False):
        clip = _trial_clip(processed_dir, str(row.trial_id))
        if raw_dir is not None:  # the GRF at the COP, where the trial has plates
            grf, note = grf_curves(raw_dir, str(row.source), clip.dt_s * np.arange(clip.n_frames), cfg,
                                   lab=trial_lab_frame(processed_dir, str(row.trial_id)))
            clip.curves.update(grf)
            clip.info["plates_note"] = note
            markers, clip.info["markers_note"] = trial_markers(solver, str(row.source), clip.n_frames)
            clip.markers.update(markers)
        elif cfg.get("kind") == MARKER_KIND:
            clip.info["markers_note"] = ("markers not shown: the ingest's input folder is not known (give --subjects "
                                         "<input folder>/subjects.csv)")
        key = bodies.get(str(row.subject))
        if key is None:
            key = (round(float(clip.points[0, _VERTEX, 2]), 3), 70.0, "mixed")  # mass does not move a target
        clip.info.update(_trial_info(row, key, str(row.subject) not in bodies, target_plane))
        clips.append(clip)
    return clips + _means(clips)


def _means(clips) -> list[Clip]:
    out, frame = [], pd.DataFrame([c.info for c in clips])
    if frame.empty:
        return out
    for (subject, target), idx in frame.groupby(["subject", "target"]).groups.items():
        group = [clips[i] for i in idx]
        out.append(mean_clip(group, _mean_info(group, subject, target)))
    for target, idx in frame.groupby("target").groups.items():
        group = [clips[i] for i in idx]
        out.append(mean_clip(group, _mean_info(group, "all", target)))
    return out


def _mean_info(group, subject, target) -> dict:
    first = group[0].info
    return {"kind": "mean", "subject": str(subject), "target": str(target), "trial": 0, "id": f"mean {subject} {target}",
            "synthetic": any(c.info["synthetic"] for c in group), "warnings": "",
            "height_m": float(np.mean([c.info["height_m"] for c in group])), "sex": first["sex"],
            "bos": base_of_support(float(np.mean([c.info["height_m"] for c in group])), first["sex"]),
            "body": "mean of the trials' bodies"}


def _main_run(records: list[dict], formulation: str, plane: str) -> dict:
    def rank(r):
        spec = r["spec"]
        want = CLOSED_FORM if spec["cost"] in REFERENCE_MOTIONS else formulation
        return (r.get("formulation") != want, spec["settings"].get("target_plane") != plane,
                int(spec.get("start", 0)) != 0, not r.get("converged", False), str(r.get("key", "")))
    return min(records, key=rank)


def read_run_records(sim_dir) -> list[dict]:
    """The run records (``runs/*.json``) of a simulations folder that have a trajectory table."""
    runs = Path(sim_dir) / RUNS_DIR
    if not runs.is_dir():
        raise ParameterError(f"{sim_dir}: expected a simulations folder with {RUNS_DIR}/*.json, found no {RUNS_DIR}/")
    out = []
    for path in sorted(runs.glob("*.json")):
        try:
            rec = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise FileFormatError(f"unreadable run record ({exc}); expected JSON", path=path) from None
        if rec.get("trajectory") and (Path(sim_dir) / rec["trajectory"]).is_file() and "spec" in rec:
            out.append(rec)
    return out


def simulation_clips(sim_dir, /, *, formulation: str = "paper", target_plane: str = "protocol") -> list[Clip]:
    """One clip per target × strategy × body: the main run (module docstring)."""
    groups: dict = {}
    for rec in read_run_records(sim_dir):
        s = rec["spec"]
        key = (s["target"], rec.get("label") or s["cost"], s["height_m"], s["mass_kg"], s.get("sex", "mixed"))
        groups.setdefault(key, []).append(rec)
    clips = []
    for (target, cost, h, m, sex), recs in sorted(groups.items()):
        rec = _main_run(recs, formulation, target_plane)
        plane = rec["spec"]["settings"].get("target_plane", "protocol")
        body = _body(h, m, sex)
        path = Path(sim_dir) / rec["trajectory"]
        info = {"kind": "sim", "cost": str(cost), "target": str(target), "id": f"{cost} {target}",
                "converged": bool(rec.get("converged", False)), "message": str(rec.get("message", "")),
                "final_error_mm": float(rec.get("final_error_mm", np.nan)), "height_m": float(h), "sex": str(sex),
                "mass_kg": float(m), "target_m": target_position(body, str(target), plane=plane).tolist(),
                "body": f"{h:.3f} m, {m:.1f} kg, {sex}", "synthetic": False, "bos": base_of_support(h, sex)}
        clips.append(table_clip(read_run_trajectory(path), info, body=body, where=str(path)))
    return clips
