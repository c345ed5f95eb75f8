"""reachlab.signals.events: onset, peak and contact of the first movement."""
from __future__ import annotations

import numpy as np
import pytest

from reachlab.errors import ReachlabError
from reachlab.signals.events import MIN_PEAK_SPEED_M_S, EventError, NoMovement, detect_events

T = np.arange(600) / 120.0


def bell(t, t0, dur, peak):
    tau = np.clip((t - t0) / dur, 0, 1)
    return peak * 16 * tau**2 * (1 - tau) ** 2


def reach_and_return(return_peak=2.0):
    return bell(T, 1.0, 0.7, 1.5) + bell(T, 2.7, 0.9, return_peak)


def test_onset_peak_contact_of_the_reach_not_the_return():
    v = reach_and_return(return_peak=2.0)  # the return is faster than the reach
    ev = detect_events(v)
    assert abs(T[ev.peak] - 1.35) < 1 / 120
    assert ev.peak_speed == pytest.approx(v[ev.peak])
    level = 0.05 * v[ev.peak]
    assert v[ev.onset] >= level > v[ev.onset - 1]
    assert v[ev.contact] < level <= v[ev.contact - 1]
    assert T[ev.contact] < 1.7 + 1e-9  # before the return starts


def test_threshold_is_configurable():
    v = reach_and_return()
    a, b = detect_events(v, threshold=0.05), detect_events(v, threshold=0.2)
    assert b.onset > a.onset and b.contact < a.contact


def test_small_wiggle_before_the_reach_is_not_the_peak():
    v = reach_and_return() + bell(T, 0.2, 0.2, 0.3)  # 0.3 < 50 % of the max speed
    ev = detect_events(v)
    assert abs(T[ev.peak] - 1.35) < 1 / 120
    assert T[ev.onset] > 0.5


def test_peak_fraction_selects_the_first_large_movement():
    v = reach_and_return(return_peak=2.0)
    ev = detect_events(v, peak_fraction=0.8)  # the reach (1.5) is below 80 % of 2.0: the return is taken
    assert T[ev.peak] > 2.7


def test_no_contact_names_source():
    v = bell(T, 4.0, 2.0, 1.0)  # still moving at the end
    with pytest.raises(EventError, match=r"trial\.txt: no target contact"):
        detect_events(v, source="trial.txt")


def test_no_onset_and_no_movement():
    v = np.concatenate([np.linspace(1, 2, 100), np.linspace(2, 0, 100)])
    with pytest.raises(EventError, match="no movement onset"):
        detect_events(v)
    with pytest.raises(ReachlabError, match="no movement"):
        detect_events(np.zeros(100))


def test_bad_arguments():
    with pytest.raises(ReachlabError, match="speed"):
        detect_events(np.array([1.0, np.nan, 2.0]))
    with pytest.raises(ReachlabError, match="threshold"):
        detect_events(reach_and_return(), threshold=1.5)


def test_round_off_speed_is_no_movement_with_a_floor():
    # a quiet-standing trial: the hand speed is round-off (1.96e-16 m/s), not a reach
    v = np.full(600, 1.96e-16)
    v[300] = 2e-16
    with pytest.raises(NoMovement, match=r"stand\.txt: no movement: peak hand speed 2e-16 m/s is below the floor"):
        detect_events(v, source="stand.txt")
    with pytest.raises(NoMovement):
        detect_events(np.full(100, 0.9 * MIN_PEAK_SPEED_M_S))
    assert detect_events(reach_and_return() * 0.1).peak_speed > MIN_PEAK_SPEED_M_S  # a slow reach still counts
    with pytest.raises(NoMovement):
        detect_events(reach_and_return() * 0.1, min_peak_speed=1.0)


def test_a_speed_exactly_at_the_threshold_is_still_moving():
    """Ties: onset is the sample after the last one strictly below 5 % of the peak, contact the first strictly below
    (a sample exactly at 0.05 m/s of a 1 m/s peak counts as moving, at either end); the floor is exactly 0.05 m/s."""
    from reachlab.signals.events import MIN_PEAK_SPEED_M_S, NoMovement

    v = np.array([0.0, 0.05, 0.4, 1.0, 0.5, 0.05, 0.0, 0.0])
    ev = detect_events(v)
    assert (ev.onset, ev.peak, ev.contact, ev.peak_speed) == (1, 3, 6, 1.0)
    assert MIN_PEAK_SPEED_M_S == 0.05
    assert detect_events(v * 0.05).peak == 3          # a peak of exactly the floor is a movement
    with pytest.raises(NoMovement):
        detect_events(v * 0.0499)


def test_crossing_time_places_an_event_between_samples():
    from reachlab.signals.events import crossing_time

    t = np.arange(6) * 0.01
    v = np.array([0.0, 0.1, 0.3, 1.0, 0.4, 0.02])
    ev = detect_events(v, threshold=0.2, peak_fraction=0.5)      # level 0.2: onset sample 2, contact sample 5
    assert (ev.onset, ev.contact) == (2, 5)
    assert crossing_time(t, v, ev.onset, 0.2) == pytest.approx(0.015)          # halfway from 0.1 to 0.3
    assert crossing_time(t, v, ev.contact, 0.2) == pytest.approx(0.04 + 0.01 * 0.2 / 0.38)
    assert crossing_time(t, v, 0, 0.2) == 0.0 and crossing_time(t, np.ones(6), 3, 0.5) == pytest.approx(0.03)
    assert crossing_time(t, v, 3, 0.2) == pytest.approx(0.02)                  # level below both: clipped to t[i-1]
