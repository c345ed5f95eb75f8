"""Synthetic cohorts in the raw-data formats, with ground truth (for tests and benchmarks)."""
from reachlab.synth.cohort import (
    PAPER_SAMPLE,
    CohortTrial,
    SynthTrial,
    TrialMotion,
    cohort_trials,
    draw_subjects,
    draw_trial_motion,
    synth_cohort,
    synth_trial,
    write_trial,
)
from reachlab.synth.motion import Timing, embed_reach, min_jerk, trial_motion
from reachlab.synth.posture import reach_posture
from reachlab.synth.sensors import Mounting, draw_mounting, random_rotation, sensor_fields
from reachlab.synth.subject_style import SubjectStyle, draw_styles
from reachlab.synth.truth import Truth, read_truth, true_hand_speed
from reachlab.synth.weights import WEIGHTS_FILE, WeightedReach, draw_weights, parse_weights, read_weights

__all__ = [
    "PAPER_SAMPLE", "WEIGHTS_FILE", "CohortTrial", "Mounting", "SubjectStyle", "SynthTrial", "Timing", "TrialMotion",
    "Truth", "WeightedReach", "cohort_trials", "draw_mounting", "draw_styles", "draw_subjects", "draw_trial_motion",
    "draw_weights", "embed_reach", "min_jerk", "parse_weights", "random_rotation", "reach_posture", "read_truth",
    "read_weights", "sensor_fields", "synth_cohort", "synth_trial", "trial_motion", "true_hand_speed", "write_trial",
]
