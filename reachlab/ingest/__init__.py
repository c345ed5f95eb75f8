"""Experimental trials → joint angles, dynamics, events, metrics and tidy tables.

Stages (each usable alone): :func:`reachlab.kinematics.calibrate` /
:func:`~reachlab.kinematics.joint_angles` → :func:`smooth_angles` →
:func:`reachlab.inverse_dynamics` → :func:`hand_kinematics` → :func:`reachlab.signals.events.detect_events`
→ :func:`reachlab.signals.metrics.movement_metrics`; :func:`process_trial` chains them for one trial and
:func:`ingest` for a directory; joint-angle trials (OpenSim IK, tables) enter after the angles
(:func:`process_joint_angle_trial` → :func:`process_angles`).  Later stages read the outputs with :func:`load_trials`,
:func:`load_trajectory` and :func:`mean_initial_posture`.
"""
from reachlab.ingest.angles import process_joint_angle_trial, trial_angles
from reachlab.ingest.batch import IngestReport, ingest
from reachlab.ingest.layout import (
                       load_subject_means,
                       load_target_summary,
                       load_trajectory,
                       load_trials,
                       mean_initial_posture,
                       subject_means,
                       target_summary,
                       trials_table,
)
from reachlab.ingest.pipeline import (
                       HandKinematics,
                       Smoothed,
                       TrialResult,
                       hand_kinematics,
                       process_angles,
                       process_trial,
                       smooth_angles,
                       trial_id,
)

__all__ = [
    "HandKinematics", "IngestReport", "Smoothed", "TrialResult", "hand_kinematics", "ingest", "load_subject_means",
    "load_target_summary", "load_trajectory", "load_trials", "mean_initial_posture", "process_angles",
    "process_joint_angle_trial", "process_trial",
    "smooth_angles", "subject_means", "target_summary", "trial_angles", "trial_id", "trials_table",
]
