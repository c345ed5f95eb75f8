"""Synthetic cohorts in the raw-data formats, with ground truth (for tests and benchmarks)."""
from reachlab.synth.cohort import PAPER_SAMPLE, SynthTrial, draw_subjects, synth_cohort, synth_trial
from reachlab.synth.motion import Timing, min_jerk, trial_motion
from reachlab.synth.posture import reach_posture
from reachlab.synth.sensors import Mounting, draw_mounting, random_rotation, sensor_fields
from reachlab.synth.truth import Truth, read_truth, true_hand_speed

__all__ = [
    "PAPER_SAMPLE", "Mounting", "SynthTrial", "Timing", "Truth", "draw_mounting", "draw_subjects",
    "min_jerk", "random_rotation", "reach_posture", "read_truth", "sensor_fields", "synth_cohort",
    "synth_trial", "trial_motion", "true_hand_speed",
]
