"""Movement shape: speed-profile peaks and path straightness (the measures behind claim C7)."""
from __future__ import annotations

import numpy as np
import pytest

from reachlab.errors import ParameterError
from reachlab.signals.shape import count_speed_peaks, path_deviation


def min_jerk(tau):
    return 10 * tau**3 - 15 * tau**4 + 6 * tau**5


def test_count_speed_peaks_definition():
    tau = np.linspace(0, 1, 1001)
    bell = np.gradient(min_jerk(tau), tau)
    assert count_speed_peaks(bell) == 1
    assert count_speed_peaks(np.sin(2 * np.pi * tau) ** 2) == 2
    assert count_speed_peaks(bell + 0.05 * bell.max() * np.exp(-((tau - 0.95) / 0.01) ** 2)) == 1  # < 10 % bump
    assert count_speed_peaks(np.minimum(bell, 0.8 * bell.max())) == 1                       # plateau
    noise = np.random.default_rng(0).normal(0, 1e-13, tau.size)
    assert count_speed_peaks(bell + noise) == 1                                             # round-off
    assert count_speed_peaks(1.0 - tau) == 1 and count_speed_peaks(tau) == 1                # end points
    assert count_speed_peaks(np.zeros(5)) == 0
    with pytest.raises(ParameterError, match="speed"):
        count_speed_peaks([0.0, np.nan, 0.0])


def test_path_deviation():
    tau = np.linspace(0, 1, 101)[:, None]
    straight = min_jerk(tau) * np.array([[0.3, -0.2, 0.5]])
    dev, length = path_deviation(straight)
    assert length == pytest.approx(np.sqrt(0.38)) and dev < 1e-15
    dev, length = path_deviation([[0, 0, 0], [0.5, 0.1, 0], [1, 0, 0]])
    assert (dev, length) == pytest.approx((0.1, 1.0))
    with pytest.raises(ParameterError, match="hand"):
        path_deviation(np.zeros((3, 2)))
