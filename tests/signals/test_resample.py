"""time_normalise (reachlab.signals.resample): a curve resampled onto 0-100 % of its duration."""
from __future__ import annotations

import numpy as np
import pytest

from reachlab.errors import ReachlabError
from reachlab.signals.resample import time_normalise


def test_time_normalise_linear():
    t = np.array([1.0, 1.5, 3.0])
    y = 2.0 * t + 1.0
    pct, yn = time_normalise(t, y, n_points=5)
    np.testing.assert_allclose(pct, [0, 25, 50, 75, 100])
    np.testing.assert_allclose(yn, 2.0 * np.array([1.0, 1.5, 2.0, 2.5, 3.0]) + 1.0)


def test_time_normalise_2d():
    t = np.linspace(0, 0.6, 73)
    y = np.column_stack([t, t ** 2])
    pct, yn = time_normalise(t, y)
    assert pct.shape == (101,) and yn.shape == (101, 2)
    assert yn[0, 1] == 0.0 and yn[-1, 1] == pytest.approx(0.36)


@pytest.mark.parametrize("t, y, kw", [
    ([0.0, 1.0, 1.0], [1, 2, 3], {}),
    ([0.0], [1.0], {}),
    ([0.0, 1.0], [1.0, 2.0, 3.0], {}),
    ([0.0, 1.0], [1.0, np.nan], {}),
    ([0.0, 1.0], [1.0, 2.0], {"n_points": 1}),
])
def test_time_normalise_bad(t, y, kw):
    with pytest.raises(ReachlabError):
        time_normalise(t, y, **kw)
