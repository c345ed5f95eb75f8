"""reachlab.synth.motion: the trial timeline, min-jerk and embedded reaches."""
from __future__ import annotations

import numpy as np
import pytest

from reachlab.errors import ParameterError
from reachlab.synth import Timing, embed_reach, min_jerk, trial_motion

TIMING = Timing(onset_s=1.2, reach_s=0.65, hold_s=1.0, return_s=0.85)
TIME = np.arange(600) / 120.0


def test_embedding_a_min_jerk_reach_is_the_min_jerk_trial():
    qf = np.linspace(-0.5, 0.7, 36)

    def reach(t, k):
        s = min_jerk(np.asarray(t) / TIMING.reach_s)[k] / TIMING.reach_s**k
        return np.outer(s, qf)

    for a, b in zip(embed_reach(TIME, reach, TIMING), trial_motion(TIME, qf, TIMING)):
        np.testing.assert_allclose(a, b, atol=1e-12)


def test_embedded_reach_from_a_non_zero_start_returns_there():
    q0, qf = np.full(3, 0.2), np.array([0.5, -0.4, 0.1])

    def reach(t, k):  # a cubic-free polynomial reach at rest at both ends (the min-jerk blend)
        s = min_jerk(np.asarray(t) / TIMING.reach_s)[k] / TIMING.reach_s**k
        return (q0 if k == 0 else 0.0) + np.outer(s, qf - q0)

    q, qd, qdd = embed_reach(TIME, reach, TIMING)
    np.testing.assert_allclose(q[TIME < TIMING.onset_s], q0[None].repeat((TIME < TIMING.onset_s).sum(), 0))
    np.testing.assert_allclose(q[TIME > TIMING.end_s], q0[None].repeat((TIME > TIMING.end_s).sum(), 0), atol=1e-15)
    pause = (TIME > TIMING.contact_s) & (TIME < TIMING.return_start_s)
    np.testing.assert_allclose(q[pause], qf[None].repeat(pause.sum(), 0))
    assert np.abs(np.gradient(q, TIME, axis=0) - qd)[1:-1].max() < 0.02
    assert np.abs(np.gradient(qd, TIME, axis=0) - qdd)[1:-1].max() < 0.5


def test_return_must_end_within_the_trial():
    with pytest.raises(ParameterError, match="timing"):
        embed_reach(TIME[:300], lambda t, k: np.zeros((len(t), 2)), TIMING)
