"""Clips: the drawn points are the body model's forward kinematics; means and resampling; hand-only clips."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from reachlab.body.forward_kinematics import landmarks_and_coms, whole_body_com
from reachlab.errors import ParameterError
from reachlab.ingest.layout import load_trajectory
from reachlab.viewer.clips import CURVES, POINTS, SEGMENT_INDEX, Clip, mean_clip, resample, table_clip, table_points
from reachlab.units import DEG_PER_RAD, MM_PER_M


def test_every_segment_joins_two_drawn_points():
    assert len(SEGMENT_INDEX) == 12 and POINTS[-1] == "com"
    assert all(0 <= a < len(POINTS) - 1 and 0 <= b < len(POINTS) - 1 and a != b for a, b in SEGMENT_INDEX.values())


def test_points_without_landmark_columns_are_the_body_forward_kinematics(view_study, body):
    _, processed, _ = view_study
    table = load_trajectory(processed, "S01_middle_1")
    with_lm = table_points(table)
    bare = table.drop(columns=[c for c in table if c.startswith(("lm_", "com_"))])
    q = table[[f"q_{d}" for d in body.dof_names]].to_numpy()
    lm, seg_com = landmarks_and_coms(body, q, POINTS[:-1])
    from_fk = table_points(bare, body=body)
    np.testing.assert_allclose(from_fk[:, :-1], lm, atol=1e-12)
    np.testing.assert_allclose(from_fk[:, -1], whole_body_com(body, seg_com), atol=1e-12)
    # the ingest's own columns came from the subject's body: same points where the bodies agree (the ankle)
    np.testing.assert_allclose(with_lm[:, POINTS.index("ankle_jc")], lm[:, POINTS.index("ankle_jc")], atol=0.05)
    with pytest.raises(ParameterError, match="lm_<name>_x_m"):
        table_points(bare)


def test_curves_are_converted_to_display_units(view_study):
    _, processed, _ = view_study
    table = load_trajectory(processed, "S01_middle_1")
    clip = table_clip(table, {})
    np.testing.assert_allclose(clip.curves["knee_flex"], table["q_knee_flex"] * DEG_PER_RAD)
    np.testing.assert_allclose(clip.curves["com_ap"], table["com_x_m"] * MM_PER_M)
    np.testing.assert_allclose(clip.curves["tau_ankle_flex"], table["tau_ankle_flex"])
    assert set(clip.curves) == set(CURVES)
    assert clip.dt_s == pytest.approx(1 / 120)


def test_hand_path_without_angles_is_a_hand_only_clip():
    t = np.linspace(0, 1, 11)
    table = pd.DataFrame({"time_s": t, "q_hip_flex": np.nan, "hand_x_m": t, "hand_y_m": 0.0, "hand_z_m": 1.0,
                          "hand_speed_m_s": 1.0})
    clip = table_clip(table, {"kind": "sim"})
    assert clip.info["hand_only"] and set(clip.curves) == {"hand_speed"}
    np.testing.assert_allclose(clip.points[:, POINTS.index("r_fingertip"), 0], t)


def _clip(values, onset, contact, dt=0.01):
    pts = np.repeat(np.asarray(values, float)[:, None, None], len(POINTS), axis=1).repeat(3, axis=2)
    return Clip(pts, {"hand_speed": np.asarray(values, float)}, dt, {"onset_idx": onset, "contact_idx": contact})


def test_resample_keeps_the_ends_and_interpolates_linearly():
    c = _clip(np.arange(11.0), 0, 10)
    r = resample(c, 21, 1.0, start=2, stop=6)
    assert r.points[0, 0, 0] == 2.0 and r.points[-1, 0, 0] == 6.0
    np.testing.assert_allclose(r.curves["hand_speed"], np.linspace(2, 6, 21))
    assert r.dt_s == pytest.approx(1.0 / 20)


def test_mean_clip_averages_reaches_from_onset_to_contact():
    a = _clip(np.r_[np.zeros(5), np.linspace(0, 1, 11), np.ones(5)], 5, 15)   # 0.10 s reach
    b = _clip(np.r_[np.zeros(3), np.linspace(0, 3, 21), np.full(4, 3.0)], 3, 23)  # 0.20 s reach
    m = mean_clip([a, b], {"subject": "S", "target": "high"}, n=11)
    np.testing.assert_allclose(m.curves["hand_speed"], np.linspace(0, 2, 11))
    assert m.dt_s == pytest.approx(0.15 / 10) and m.info["n_trials"] == 2 and m.info["contact_idx"] == 10
    with pytest.raises(ParameterError, match="no trial with onset"):
        mean_clip([_clip(np.zeros(4), -1, -1)], {"subject": "S", "target": "high"})
