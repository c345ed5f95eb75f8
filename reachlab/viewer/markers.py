"""A marker trial's measured markers and the model's, frame by frame, for the viewer.

For a processed folder made by ``[ingest] kind = "markers"``, each trial is solved again exactly as the ingest
solved it, with the ingest's own code and the settings its manifest records: the ingest's
:class:`~reachlab.ingest.worker.Worker` reads the trial and the subject's static trial, calibrates the marker
set and scales the body (:func:`reachlab.ingest.markers.calibrate_subject`), and
:func:`reachlab.ingest.markers.solve_angles` tracks the markers and solves the joint angles.  The **measured**
markers are the trial's markers placed in the model's world as the tracking placed them
(:attr:`reachlab.kinematics.tracking.MarkerTracking.markers`: lab → model axes, then the shift that puts the
mid-ankle above the model's origin); the **model's** markers are where the scaled body at the solved angles puts
each marker's site (:func:`reachlab.ingest.markers.measured_and_model`, through
:func:`reachlab.kinematics.tracking.model_markers`), the posture the trial's
``marker_rmse_mm`` is measured at (the body drawn is the same angles after the Savitzky-Golay filter).  Only the
markers with a site on the model (those the marker set tracks) are returned.

Units
-----
m (model world: x anterior, y left, z up, origin on the floor below the ankles), rad.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from reachlab.errors import ReachlabError
from reachlab.ingest.inputs import read_trial
from reachlab.ingest.markers import measured_and_model, solve_angles
from reachlab.ingest.worker import Worker
from reachlab.io import lookup_subject
from reachlab.settings import IngestSettings

#: the ``[ingest] kind`` of marker trials
MARKER_KIND = "markers"


@dataclass(frozen=True, eq=False)
class TrialMarkers:
    """``labels`` (M,), ``measured_m`` and ``model_m`` ``(T, M, 3)`` m (NaN: occluded), the solved ``q`` ``(T, 36)``
    rad, the trial's :class:`~reachlab.kinematics.lab.LabFrame` (lab → model world) and its ``subject``'s
    :class:`~reachlab.ingest.markers.MarkerSubject` (calibration, scaled body, marker sites)."""

    labels: tuple[str, ...]
    measured_m: np.ndarray
    model_m: np.ndarray
    q: np.ndarray
    lab: object
    subject: object


class MarkerSolver:
    """Solves a processed folder's marker trials again as its ingest did (module docstring); caches each subject's
    calibration.  ``raw_dir``: the ingest's input folder; ``cfg``: the manifest's ``[ingest]`` settings."""

    def __init__(self, raw_dir, cfg: dict, /):
        self.settings = IngestSettings.from_dict(cfg)
        self.raw = Path(raw_dir)
        self.worker = Worker(self.raw, self.raw, self.settings)

    def trial(self, source: str, /) -> TrialMarkers:
        """The measured and model markers of the trial file ``source`` (relative to ``raw_dir``).

        Raises
        ------
        ReachlabError
            As the ingest would: the trial or static file cannot be read, the subject is not in subjects.csv,
            a segment cannot be tracked.
        """
        path, s = self.raw / str(source), self.settings
        trial = read_trial(path, self.worker.inputs, s)
        ms = self.worker.marker_subject(trial.subject, lookup_subject(self.worker.subjects, trial.subject, source=path))
        angles, tracking = solve_angles(trial, ms, method=s.marker_method, max_gap_samples=s.max_gap_samples, leg=s.leg)
        labels, measured, model = measured_and_model(trial, ms, angles, tracking)
        return TrialMarkers(tuple(labels), measured, model, angles.q, tracking.lab, ms)


def trial_markers(solver: MarkerSolver | None, source: str, n_frames: int, /) -> tuple[dict, str]:
    """``({labels, measured, model}, note)`` for a clip of ``n_frames``; ``({}, reason)`` when not shown."""
    if solver is None:
        return {}, ""
    try:
        tm = solver.trial(source)
    except ReachlabError as exc:
        return {}, f"markers not shown: {exc}"
    if tm.measured_m.shape[0] != n_frames or not tm.labels:
        return {}, (f"markers not shown: expected {n_frames} frames of tracked markers as the trajectory, the trial "
                    f"gives {tm.measured_m.shape[0]} frames of {len(tm.labels)} markers")
    return {"labels": list(tm.labels), "measured": tm.measured_m, "model": tm.model_m}, ""
