"""reachlab.inverse.timing: the simulated reach seen through the ingest's event rule."""
import numpy as np
import pytest

from reachlab.errors import ParameterError
from reachlab.ingest.pipeline import hand_kinematics
from reachlab.inverse.timing import (MIN_JERK_WINDOW, WHOLE, Window, first_window, matched, min_jerk_window,
                                     own_window, path_window, speed_window)
from reachlab.signals.events import detect_events


def _min_jerk_path(T: float, dt: float = 1e-3):
    t = np.linspace(0.0, T, int(round(T / dt)) + 1)
    tau = t / T
    return t, np.outer(tau**3 * (10 - 15 * tau + 6 * tau**2), [0.4, 0.1, 0.2])


def test_min_jerk_window_by_its_exact_speed_is_the_analytic_one():
    """A filter window of 5 samples at 10 kHz leaves the speed exact: the window is 30τ²(1−τ)² = 5 % of 1.875."""
    t, hand = _min_jerk_path(0.6, dt=1e-4)
    w = path_window(t, hand, rate_hz=10000.0, window_s=5e-4)
    tau = MIN_JERK_WINDOW.start
    assert 30 * tau**2 * (1 - tau) ** 2 == pytest.approx(0.05 * 1.875, rel=1e-9)
    assert w.start == pytest.approx(tau, abs=2e-4) and w.end == pytest.approx(1 - tau, abs=2e-4)


def test_filtered_window_matches_the_ingest_on_the_same_path():
    """The emulated window equals what the ingest's hand kinematics + event rule find on the same path sampled at
    120 Hz with rest around it (to the sample: interpolated crossings vs the first sample above / below)."""
    T, rate = 0.62, 120.0
    t, hand = _min_jerk_path(T)
    w = path_window(t, hand)
    ts = np.arange(-1.0, T + 1.0, 1.0 / rate) + 0.3 / rate  # an arbitrary phase
    path = np.column_stack([np.interp(np.clip(ts, 0, T), t, hand[:, k]) for k in range(3)])
    ev = detect_events(hand_kinematics(path, rate_hz=rate, window=61, order=4).speed)
    assert ts[ev.onset] - 1 / rate <= w.start * T <= ts[ev.onset] + 1e-12
    assert ts[ev.contact] - 1 / rate <= w.end * T <= ts[ev.contact] + 1e-12
    assert MIN_JERK_WINDOW.span + 0.05 < w.span  # the 0.5 s filter spreads a 0.6 s reach: 96.8 % against 88.1 %


def test_min_jerk_window_is_a_fixed_point_of_the_measured_duration():
    w = min_jerk_window(0.65)
    t, hand = _min_jerk_path(w.duration_s(0.65))
    again = path_window(t, hand)
    assert again.span * w.duration_s(0.65) == pytest.approx(0.65, abs=1e-3)


def test_window_times_clip_to_the_reach_and_bad_windows_are_errors():
    w = Window(-0.02, 1.03)
    t = w.times_s(0.6, [0.0, 50.0, 100.0])
    assert t[0] == 0.0 and t[2] == 0.6 and t[1] == pytest.approx((-0.02 + 1.05 * 0.5) * 0.6)
    assert w.duration_s(0.63) == pytest.approx(0.6)
    with pytest.raises(ParameterError, match="start < end"):
        Window(0.5, 0.4)
    assert not Window(0.0, 1.0).differs(Window(0.004, 0.996)) and Window(0.0, 1.0).differs(Window(0.006, 1.0))


def test_windows_of_references(truth, true_reference):
    """A reference made from a whole simulation is compared whole; one cut at the events with its own window."""
    import dataclasses

    sim = truth[1]
    assert not matched(true_reference, "window") and first_window(true_reference, "window") == WHOLE
    assert own_window(sim, true_reference, "window") == WHOLE
    cut = dataclasses.replace(true_reference, cut="events")
    assert matched(cut, "window") and not matched(cut, "measured")
    assert own_window(sim, cut, "window") == speed_window(sim) and own_window(sim, cut, "measured") == WHOLE
    with pytest.raises(ParameterError, match="duration"):
        matched(cut, "fitted")
