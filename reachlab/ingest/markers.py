"""Marker trials into the pipeline: calibration per subject, joint angles, the model's markers, the checks.

For ``[ingest] kind = "markers"``: each subject's static trial calibrates the marker set and scales the
body (:func:`calibrate_subject`); each movement trial is tracked, its joint angles solved
(``marker_method = "global"``: the body's inverse kinematics, :mod:`reachlab.kinematics.ik`, started from
the segment-wise fit; ``"segments"``: the segment-wise fit alone) and run through the stages after the
angles (:func:`reachlab.ingest.pipeline.process_angles`) with the subject's scaled body.  Each trial
reports ``marker_rmse_mm`` (the body's markers against the measured ones) and its worst marker, how far
the feet moved (the model's feet are fixed: beyond :data:`FEET_MOVED_M` the trial is outside it, stated),
and how far the two legs' angles are apart (the one model leg takes their mean; beyond
:data:`LEGS_APART_RAD` it is stated).

Units
-----
m, s, rad; mm and deg only in the table columns and messages (via :mod:`reachlab.units`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachlab.body.model import build_body
from reachlab.ingest.trial_warnings import DEFAULT_KIND, TrialWarning, kinded
from reachlab.kinematics.angles import JointAngles
from reachlab.kinematics.ik import marker_ik
from reachlab.kinematics.markers import MarkerCalibration, calibrate_markers
from reachlab.kinematics.tracking import (
    MarkerTracking, model_marker_residuals, model_marker_sites, model_markers, track_markers,
)
from reachlab.signals.smoothing import savgol
from reachlab.units import DEG_PER_RAD, m_to_cm, m_to_mm
from reachlab.vocabulary import DOF_NAMES

#: foot markers or ankle joint centres moving more than this within a trial: outside the ankle-rooted model, m
FEET_MOVED_M = 0.03
#: the two legs' flexion angles (ankle, knee, hip) further apart than this somewhere in a trial: stated (the model's
#: one leg is their mean; ab/adduction and rotation mirror between the legs, so their mean is the midsagittal leg's)
LEGS_APART_RAD = np.deg2rad(10.0)
#: ``marker_method`` values
MARKER_METHODS = ("global", "segments")
_LEG_FLEXIONS = (0, 3, 6)   # ankle, knee, hip flexion among the nine leg DoFs


@dataclass(frozen=True, eq=False)
class MarkerSubject:
    """A subject's marker calibration, the body scaled by it, and the markers' sites on that body."""

    calibration: MarkerCalibration
    body: object
    sites: dict


def calibrate_subject(static, marker_set, subject, /, *, lab_axes: str = "auto", widths_m: dict | None = None,
                      end_effector: str = "r_fingertip") -> MarkerSubject:
    """Calibrate ``marker_set`` on a subject's static :class:`~reachlab.io.marker_trial.MarkerTrial` and scale the body.

    Raises
    ------
    ReachlabError
        As :func:`reachlab.kinematics.markers.calibrate_markers`; dimensions outside the body model's bounds.
    """
    cal = calibrate_markers(static, marker_set, subject, lab_axes=lab_axes, widths_m=widths_m)
    body = build_body(subject, end_effector=end_effector, geometry=cal.geometry)
    return MarkerSubject(cal, body, model_marker_sites(body, cal))


def _smoothed(x: np.ndarray, /, *, window: int | None = None, order: int = 4, rate_hz: float = 1.0) -> np.ndarray:
    """``x`` through the trial's Savitzky-Golay filter when a ``window`` is given and ``x`` is whole and long enough
    (else as it is): what the model uses, so marker noise is not read as motion or as a difference."""
    if window is None or len(x) < window or not np.isfinite(x).all():
        return x
    return savgol(x, window=window, order=order, rate_hz=rate_hz)


def feet_motion_m(trial, ms: MarkerSubject, tracking: MarkerTracking, **smooth) -> float:
    """The largest displacement of a foot marker or an ankle joint centre from its median over the trial, m
    (``smooth``: ``window``, ``order``, ``rate_hz`` of the trial's filter, applied to each path first)."""
    paths = list(tracking.ankles_m.values())
    for side in ms.calibration.marker_set.feet.values():
        paths += [tracking.markers[:, trial.labels.index(m)] for m in side if m in trial.labels]
    worst = 0.0
    for p in map(lambda p: _smoothed(p, **smooth), paths):
        ok = np.isfinite(p).all(axis=1)
        if ok.sum() >= 2:
            worst = max(worst, float(np.max(np.linalg.norm(p[ok] - np.median(p[ok], axis=0), axis=1))))
    return worst


def legs_difference_rad(angles: JointAngles, /, *, window: int | None = None, order: int = 4,
                        rate_hz: float = 1.0) -> np.ndarray:
    """``(T, 3)`` right minus left ankle, knee and hip flexion, rad; with ``window`` smoothed by the same
    Savitzky-Golay filter as the angles the model uses (their mean), so marker noise is not read as a
    difference between the legs."""
    d = angles.sides["r"][:, _LEG_FLEXIONS] - angles.sides["l"][:, _LEG_FLEXIONS]
    return _smoothed(d, window=window, order=order, rate_hz=rate_hz) if d.size else d


def legs_apart_rad(angles: JointAngles, /, **smooth) -> float:
    """The largest difference between the two legs' ankle, knee and hip flexion over the trial, rad
    (``smooth``: ``window``, ``order``, ``rate_hz`` of :func:`legs_difference_rad`)."""
    d = legs_difference_rad(angles, **smooth)
    return float(np.max(np.abs(d))) if d.size else 0.0


def solve_angles(trial, ms: MarkerSubject, /, *, method: str = "global", max_gap_samples: int = 6,
                 leg: str = "mean") -> tuple[JointAngles, MarkerTracking]:
    """Joint angles of a marker trial (module docstring) and the segment-wise tracking they started from."""
    tracking = track_markers(trial, ms.calibration, max_gap_samples=max_gap_samples, leg=leg)
    if method == "segments":
        return tracking.angles, tracking
    a = tracking.angles
    weights = None
    if leg != "mean":     # one leg drives the model: the other leg's markers do not pull on it
        other = {"right": "l", "left": "r"}[leg]
        weights = {m: 0.0 for seg, (names, _) in ms.calibration.clusters.items() if seg.startswith(f"{other}_")
                   and seg.endswith(("thigh", "shank")) for m in names}
    q = marker_ik(ms.body, ms.sites, trial.labels, tracking.markers, a.q, weights=weights).q
    return JointAngles(a.time_s, q, a.zero_joints, a.leg, a.sides), tracking


def measured_and_model(trial, ms: MarkerSubject, angles: JointAngles,
                       tracking: MarkerTracking) -> tuple[list[str], np.ndarray, np.ndarray]:
    """``(labels, measured (T, M, 3), model (T, M, 3))`` m, model world, of the trial's markers with a site on the body:
    as the tracking placed them (NaN: occluded) and where the body at ``angles`` puts them (the pair that
    ``marker_rmse_mm`` compares; read-only, used by :mod:`reachlab.viewer.markers`)."""
    labels = [n for n in trial.labels if n in ms.sites]
    measured = tracking.markers[:, [trial.labels.index(n) for n in labels]]
    return labels, measured, model_markers(ms.body, angles.q, ms.calibration, labels)


def marker_notes(trial, ms: MarkerSubject, angles: JointAngles, tracking: MarkerTracking,
                 feet_m: float, **smooth) -> list[TrialWarning]:
    """The trial's warnings (:mod:`reachlab.ingest.trial_warnings`): feet that moved, legs apart, gaps filled."""
    notes = kinded(DEFAULT_KIND, tracking.notes)
    if feet_m > FEET_MOVED_M:
        notes.append(TrialWarning("outside-model", (
            f"outside the ankle-rooted model: the feet moved by {m_to_cm(feet_m):.1f} cm (foot markers or ankle joint "
            f"centres; the model's feet are fixed, limit {m_to_cm(FEET_MOVED_M):g} cm)")))
    apart = legs_apart_rad(angles, **smooth)
    if apart > LEGS_APART_RAD:
        diff = np.abs(legs_difference_rad(angles, **smooth))
        i = _LEG_FLEXIONS[int(np.argmax(np.max(diff, axis=0)))]
        notes.append(TrialWarning("legs", f"the legs' {DOF_NAMES[i]} differ by up to {apart * DEG_PER_RAD:.1f} deg "
                                          f"(limit {LEGS_APART_RAD * DEG_PER_RAD:g} deg): the model's one leg is their "
                                          f"{angles.leg}"))
    return notes


def marker_columns(trial, ms: MarkerSubject, angles: JointAngles, tracking: MarkerTracking, *,
                   window: int | None = None, order: int = 4) -> tuple[dict, list, list]:
    """``(trials-row columns, warnings, notes)`` of a solved marker trial: the body's markers against the
    measured ones, the feet's motion and the legs' difference (:data:`reachlab.ingest.layout.KINEMATICS_COLUMNS`),
    these two smoothed with the trial's Savitzky-Golay ``window`` and ``order`` when given."""
    smooth = {"window": window, "order": order, "rate_hz": float(trial.rate_hz)}
    feet = feet_motion_m(trial, ms, tracking, **smooth)
    resid = model_marker_residuals(ms.body, angles.q, ms.calibration, tracking, trial.labels)
    row = {"marker_rmse_mm": resid.rmse_mm, "marker_worst": resid.describe(),
           "feet_motion_mm": float(m_to_mm(feet)), "legs_apart_deg": legs_apart_rad(angles, **smooth) * DEG_PER_RAD}
    method = "the body's inverse kinematics" if angles is not tracking.angles else "segment-wise rigid fits"
    notes = list(ms.calibration.notes) + [
        f"markers: {ms.calibration.marker_set.name} calibrated on {ms.calibration.source}; joint angles by {method}; "
        f"the model's one leg is the {angles.leg} of the two legs"]
    return row, marker_notes(trial, ms, angles, tracking, feet, **smooth), notes
