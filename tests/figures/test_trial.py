"""The per-trial quality page: four panels on the trial's clock, onset/contact where the row puts them, the
plate panel or its note, the warnings, the synthetic label."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from reachlab.errors import ParameterError
from reachlab.figures.layout import is_marked_synthetic
from reachlab.figures.trial import CONTACT_GID, ONSET_GID, PLATE_GID, WARNINGS_GID, trial_page

T = np.linspace(0, 2, 241)


def _table():
    reach = np.exp(-((T - 1.0) / 0.15) ** 2)
    speed = reach + 1.3 * np.exp(-((T - 1.7) / 0.1) ** 2)  # the return is faster than the reach
    return pd.DataFrame({"time_s": T, "q_knee_flex": np.radians(10 * reach), "tau_hip_flex": 5 * reach,
                         "hand_speed_m_s": speed})


ROW = {"trial_id": "S01_high_1", "subject": "S01", "target": "high", "trial": 1, "onset_idx": 80, "contact_idx": 160,
       "peak_idx": 120, "warnings": "plates: the ankle moments differ", "synthetic": True, "final_error_mm": 3.2}


def _artists(fig, gid):
    return [a for ax in fig.axes for a in (*ax.lines, *ax.texts) if a.get_gid() == gid] + \
           [t for t in fig.texts if t.get_gid() == gid]


def test_events_angles_and_warnings():
    fig = trial_page(_table(), ROW, speed_threshold=0.05)
    assert len(fig.axes) == 4
    onsets, contacts = _artists(fig, ONSET_GID), _artists(fig, CONTACT_GID)
    assert len(onsets) == len(contacts) == 4
    assert all(line.get_xdata()[0] == pytest.approx(T[80]) for line in onsets)
    assert all(line.get_xdata()[0] == pytest.approx(T[160]) for line in contacts)
    knee = next(line for line in fig.axes[0].lines if line.get_label() == "knee flex")
    assert np.max(knee.get_ydata()) == pytest.approx(10.0, rel=1e-6)  # degrees at the edge
    threshold = [line for line in fig.axes[2].lines if "threshold" in str(line.get_label())]
    assert threshold[0].get_ydata()[0] == pytest.approx(0.05 * _table()["hand_speed_m_s"][120])
    (text,) = _artists(fig, WARNINGS_GID)
    assert "plates: the ankle moments differ" in text.get_text() and "final error 3.2 mm" in text.get_text()
    assert is_marked_synthetic(fig)
    assert "no force plates" in _artists(fig, PLATE_GID)[0].get_text()


def test_plate_moments_are_drawn_both_ways():
    plate = {"bottom_up_Nm": np.sin(T), "top_down_Nm": np.cos(T)}
    fig = trial_page(_table(), {**ROW, "warnings": "", "synthetic": False}, plate=plate, fig=Figure())
    lines = fig.axes[3].lines
    np.testing.assert_allclose(lines[0].get_ydata(), np.sin(T))
    np.testing.assert_allclose(lines[1].get_ydata(), np.cos(T))
    assert "no warnings" in _artists(fig, WARNINGS_GID)[0].get_text() and not is_marked_synthetic(fig)
    with pytest.raises(ParameterError, match="bottom_up_Nm"):
        trial_page(_table(), ROW, plate={"bottom_up_Nm": T[:-1], "top_down_Nm": T})
