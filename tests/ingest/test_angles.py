"""Joint-angle trials → the one-leg JointAngles and the Table 1 range check (analytic cases)."""
from __future__ import annotations

import numpy as np
import pytest

from reachlab.errors import FileFormatError
from reachlab.ingest.angles import check_ranges, trial_angles
from reachlab.io.joint_angle_trial import JointAngleTrial
from reachlab.vocabulary import DOF_NAMES


def _trial(angles: dict) -> JointAngleTrial:
    t = np.arange(4) / 100
    cols = {k: f"col_{k[0]}_{k[1]}" for k in angles}
    return JointAngleTrial(None, "S", "high", 1, 100.0, t, {k: np.asarray(v, float) for k, v in angles.items()}, cols)


def test_sides_are_combined_as_the_leg_setting_says():
    tr = _trial({("knee_flex", "r"): [0.2] * 4, ("knee_flex", "l"): [0.4] * 4, ("hip_flex", "r"): [-0.1] * 4,
                 ("lumbar_abd", ""): [0.05] * 4})
    k, h, lum = (DOF_NAMES.index(n) for n in ("knee_flex", "hip_flex", "lumbar_abd"))
    ang, notes = trial_angles(tr, leg="mean")
    assert ang.q[0, k] == pytest.approx(0.3) and ang.q[0, h] == pytest.approx(-0.1) and ang.q[0, lum] == 0.05
    assert len(notes) == 1 and "'hip_flex': only the right side" in notes[0]
    assert trial_angles(tr, leg="left")[0].q[0, k] == 0.4 and trial_angles(tr, leg="right")[0].q[0, k] == 0.2
    assert ang.zero_joints == ("ankle", "thoracic", "cervical", "r_shoulder", "r_elbow", "r_wrist", "l_shoulder",
                               "l_elbow", "l_wrist")
    assert np.count_nonzero(ang.q[0]) == 3


def test_range_check_warns_or_errors_beyond_the_margin():
    tr = _trial({("knee_flex", "r"): [0.0, -0.05, -0.2, 0.1], ("knee_flex", "l"): [0.0, -0.05, -0.2, 0.1]})
    ang, _ = trial_angles(tr)
    assert check_ranges(tr, ang, margin_rad=0.25) == [] and check_ranges(tr, ang, margin_rad=0.0, mode="off") == []
    notes = check_ranges(tr, ang, margin_rad=0.1)
    assert len(notes) == 1 and "DoF 'knee_flex' (from column 'col_knee_flex_r' + 'col_knee_flex_l')" in notes[0]
    assert "got -11.46 deg at time 0.02 s (1 sample(s) outside)" in notes[0]
    with pytest.raises(FileFormatError, match=r"column 'col_knee_flex_r': angle outside Table 1"):
        check_ranges(tr, ang, margin_rad=0.1, mode="error")
