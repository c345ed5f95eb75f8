"""Per-trial quality pages (``reachlab ingest --plots``, ``reachlab plot TRIAL``): one PDF/PNG per trial.

For each trial of a processed folder: :func:`reachlab.figures.trial.trial_page` with the trial's trajectory
table and its ``trials.parquet`` row, the ingest's settings as recorded in its manifest (the onset/contact
threshold, the plate-file pattern and time offset), and — where the raw folder is given and the trial has a
plate file — the ankle flexion moment bottom-up from the plates
(:func:`reachlab.dynamics.ground.bottom_up_ankle_moment`) and top-down from the recorded angles
(:func:`reachlab.dynamics.ground.top_down_ankle_wrench`).  The body is the one the ingest used: from
``subjects.csv`` (de Leva), or for marker trials the subject's body scaled by its static trial (calibrated again
as the ingest did, :class:`reachlab.viewer.markers.MarkerSolver`).  Lab-frame plates (a C3D's FORCE_PLATFORM)
are placed with the lab frame the trial's file records (:func:`reachlab.ingest.layout.trial_lab_frame`); a plate file
the page cannot place is named in the page's note instead.

Pages go to ``<processed>/plots/<trial_id>.<fmt>`` by default, written atomically.

Units
-----
SI inside; the page converts at its edge.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from reachlab.body.anthropometry import Subject
from reachlab.body.model import build_body
from reachlab.dynamics.ground import (ankle_position_m, bottom_up_ankle_moment, feet_mass_properties,
                                      project_on_axes, top_down_ankle_wrench)
from reachlab.errors import ParameterError, ReachlabError
from reachlab.figures.layout import figure_rc
from reachlab.figures.output import save_figure
from reachlab.figures.trial import trial_page
from reachlab.ingest.layout import load_trajectory, load_trials, trial_lab_frame
from reachlab.io.subjects import lookup_subject, read_subjects
from reachlab.viewer.markers import MARKER_KIND, MarkerSolver
from reachlab.viewer.plates import ingest_config as _ingest_config
from reachlab.viewer.plates import trial_plates
from reachlab.vocabulary import DOF_NAMES

#: the folder of the pages inside a processed folder
PLOTS_DIR = "plots"


@dataclass(frozen=True)
class PlotReport:
    """What :func:`write_trial_plots` did: ``written`` trial id → paths, ``failed`` (trial id, reason)."""

    written: dict = field(default_factory=dict)
    failed: list = field(default_factory=list)


def _trial_body(row: dict, raw_dir, cfg: dict, subjects, cache: dict | None = None):
    """The body the ingest processed the trial with (module docstring); ``cache`` keeps a marker folder's solver
    (and so each subject's calibration) across the pages of one run."""
    s = lookup_subject(subjects, row["subject"], source=row["source"])
    if cfg.get("kind") == MARKER_KIND:
        cache = {} if cache is None else cache
        if "solver" not in cache:
            cache["solver"] = MarkerSolver(raw_dir, cfg)
        return cache["solver"].worker.marker_subject(str(row["subject"]), s).body
    return build_body(Subject(float(s["mass_kg"]), float(s["height_m"]), str(s["sex"])))


def plate_moments(table, row: dict, raw_dir, cfg: dict, subjects, *, lab=None,
                  cache: dict | None = None) -> dict | None:
    """The ankle flexion moment bottom-up and top-down, ``(T,)`` N·m each, or None without a plate file;
    ``lab``: the trial's :class:`~reachlab.kinematics.lab.LabFrame` for lab-frame plates; ``cache``: as
    :func:`_trial_body` (one per processed and raw folder).

    Raises
    ------
    ReachlabError
        The plate file cannot be read, placed in the model's frame or does not cover the trial; a marker
        trial's static trial cannot be calibrated.
    """
    t = table["time_s"].to_numpy(float)
    plates = trial_plates(raw_dir, str(row["source"]), t, cfg, lab=lab)
    if plates is None:
        return None
    body = _trial_body(row, raw_dir, cfg, subjects, cache)
    m_f, c_f = feet_mass_properties(body)
    bottom_up = bottom_up_ankle_moment(plates, ankle_position_m(body), foot_mass_kg=m_f, foot_com_m=c_f,
                                       gravity_m_s2=body.gravity_m_s2)
    q, qd, qdd = ([table[f"{p}_{d}"].to_numpy(float) for d in DOF_NAMES] for p in ("q", "qd", "qdd"))
    wrench = top_down_ankle_wrench(body, np.stack(q, 1), np.stack(qd, 1), np.stack(qdd, 1))
    return {"bottom_up_Nm": project_on_axes(bottom_up, wrench.axes)[:, 0], "top_down_Nm": wrench.projected()[:, 0]}


def _row_dict(row) -> dict:
    return {k: (None if isinstance(v, float) and np.isnan(v) else v) for k, v in row.items()}


def trial_figure(processed_dir, trial_id: str, /, *, raw_dir=None, cache: dict | None = None):
    """The quality page (a matplotlib Figure) of ``trial_id`` in ``processed_dir``; ``raw_dir`` for its plates;
    ``cache``: shared by the pages of one processed and raw folder (:func:`plate_moments`)."""
    processed = Path(processed_dir)
    trials = load_trials(processed)
    match = trials[trials["trial_id"].astype(str) == str(trial_id)]
    if match.empty:
        known = sorted(trials["trial_id"].astype(str))
        raise ParameterError(f"TRIAL: expected a trial id of {processed} ({', '.join(known[:8])}"
                             f"{' …' if len(known) > 8 else ''}), got {trial_id!r}")
    row = _row_dict(match.iloc[0].to_dict())
    table = load_trajectory(processed, str(trial_id))
    cfg = _ingest_config(processed)
    plate, note = None, ""
    if raw_dir is not None:
        try:
            subjects = read_subjects(Path(raw_dir) / (cfg.get("subjects_file") or "subjects.csv"))
            plate = plate_moments(table, row, raw_dir, cfg, subjects, lab=trial_lab_frame(processed, str(trial_id)),
                                  cache=cache)
        except ReachlabError as exc:
            note = f"plates not drawn: {exc}"
    if note:
        row["warnings"] = "; ".join(w for w in (str(row.get("warnings") or ""), note) if w)
    with figure_rc():
        return trial_page(table, row, plate=plate, speed_threshold=cfg.get("speed_threshold"))


def write_trial_plots(processed_dir, /, *, raw_dir=None, trial_ids=None, out_dir=None,
                      formats=("pdf",)) -> PlotReport:
    """Write the quality page of each trial (default: every ok trial) to ``out_dir`` (default
    ``<processed>/plots``); a trial that fails is listed with its reason and the others go on."""
    processed = Path(processed_dir)
    if trial_ids is None:
        trials = load_trials(processed)
        trial_ids = trials.loc[trials["ok"].astype(bool), "trial_id"].astype(str).tolist()
    out = Path(out_dir) if out_dir is not None else processed / PLOTS_DIR
    report, cache = PlotReport(), {}
    for trial_id in trial_ids:
        try:
            fig = trial_figure(processed, trial_id, raw_dir=raw_dir, cache=cache)
            report.written[trial_id] = save_figure(fig, out, str(trial_id), formats=tuple(formats))
        except ReachlabError as exc:
            report.failed.append((str(trial_id), str(exc)))
    return report
