"""The simulated reach seen through the data's event rule: its own 5 %-of-peak-speed window.

A trial's onset and contact are where its hand speed crosses 5 % of the reach's peak (ingest:
:func:`reachlab.signals.events.detect_events`), so a :class:`~reachlab.inverse.reference.Reference`
covers that measured window, not the whole movement.  A simulated reach starts and ends at
rest and spends a few % of its duration below the threshold at each end (a minimum-jerk
profile: 5.9 % at each end, the window 88.1 % of the duration: :data:`MIN_JERK_WINDOW`).  Simulating
for the measured movement time and comparing the whole simulation with the window (what the
fit did before) biases the recovered weights: the simulated reach is too short and its ends are
stretched over the reference's.

A :class:`Window` is the fraction ``[start, end]`` of a simulation's duration that its own
event rule keeps; it can begin before 0 and end after 1 (the ingest's Savitzky-Golay filter
spreads the speed into the rest before and after: :func:`speed_window`).  The fit simulates for ``measured / (end − start)`` and compares the
simulation's window with the reference (:class:`~reachlab.inverse.discrepancy.DiscrepancyModel`
``window``), updating the window from the fitted simulation (:func:`speed_window`) until they
agree to :data:`WINDOW_TOL` (:func:`reachlab.inverse.weight_fit.fit_weights`).

Units
-----
Window bounds are fractions of the simulation's duration (dimensionless); times s.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from reachlab.errors import ParameterError
from reachlab.settings.fit import DURATIONS
from reachlab.settings.ingest import PAPER_WINDOW_S, IngestSettings, window_samples
from reachlab.signals.events import EventError, crossing_time, detect_events
from reachlab.signals.smoothing import savgol
from reachlab.simulation.evaluate import Evaluation
from reachlab.simulation.problem import Problem
from reachlab.simulation.quadrature import Grid
from reachlab.trajectory.schema import vector

#: the ingest event rule's defaults (``[ingest] speed_threshold``, ``peak_fraction``)
THRESHOLD, PEAK_FRACTION = IngestSettings.speed_threshold, IngestSettings.peak_fraction
#: the ingest's hand-speed filter: the paper's rate and Savitzky-Golay order (window ``PAPER_WINDOW_S``)
RATE_HZ, ORDER = 120.0, IngestSettings.order
#: rest before and after a simulated reach when its speed is filtered, s (≥ half the filter window)
PAD_S = 0.5
#: windows whose bounds differ by less than this (fraction of the duration) are the same
WINDOW_TOL = 5e-3


@dataclass(frozen=True)
class Window:
    """The part ``[start, end]`` (fractions of its duration) of a simulated reach the event rule keeps.

    Units
    -----
    Dimensionless; :meth:`duration_s` and :meth:`times_s` in s.
    """

    start: float
    end: float

    def __post_init__(self):
        if not (-PAD_S < self.start < self.end < 1.0 + PAD_S):
            raise ParameterError(f"Window: expected −{PAD_S} < start < end < {1 + PAD_S} (fractions of the duration; "
                                 f"outside 0 … 1 the reach is at rest), got [{self.start!r}, {self.end!r}]")

    @property
    def span(self) -> float:
        return self.end - self.start

    def duration_s(self, measured_s: float) -> float:
        """The simulated duration whose window lasts ``measured_s``."""
        return float(measured_s) / self.span

    def times_s(self, duration_s: float, pct) -> np.ndarray:
        """Simulation times of normalised-time nodes ``pct`` (% of the window) for a reach of ``duration_s``, clipped
        to 0 … ``duration_s`` (before and after, the reach is at rest in its start and end postures)."""
        t = (self.start + self.span * np.asarray(pct, dtype=float) / 100.0) * float(duration_s)
        return np.clip(t, 0.0, float(duration_s))

    def differs(self, other: "Window", tol: float = WINDOW_TOL) -> bool:
        return max(abs(self.start - other.start), abs(self.end - other.end)) > tol


def _min_jerk_window(threshold: float = THRESHOLD) -> Window:
    # ds/dτ = 30τ²(1−τ)², peak 1.875 at τ = ½: crosses threshold × peak at τ(1−τ) = √(threshold·1.875/30)
    c = np.sqrt(threshold * 1.875 / 30.0)
    tau = 0.5 * (1.0 - np.sqrt(1.0 - 4.0 * c))
    return Window(float(tau), float(1.0 - tau))


#: the whole simulation (the comparison before the duration bias was removed)
WHOLE = Window(0.0, 1.0)
#: the window of a minimum-jerk reach by its exact speed (0.0593 … 0.9407)
MIN_JERK_WINDOW = _min_jerk_window()


def speed_window(sim, /, *, rate_hz: float = RATE_HZ, window_s: float = PAPER_WINDOW_S, order: int = ORDER,
                 threshold: float = THRESHOLD, peak_fraction: float = PEAK_FRACTION) -> Window:
    """The window of a simulation (:class:`~reachlab.simulation.outcome.SimulationResult`) as ingest would find it.

    The simulated hand path, at rest for :data:`PAD_S` before and after, is sampled at ``rate_hz``,
    differentiated by the ingest's Savitzky-Golay filter (``window_s``, ``order``: the paper's 61
    points at 120 Hz, 4th order) and the event rule applied to its speed; the crossings are placed
    between samples by linear interpolation.  The filter matters: over a 0.5 s window it widens a
    0.6 s reach's speed profile, so the measured onset → contact spans ~97 % of the movement,
    against 88 % of the exact speed.  :data:`WHOLE` when the rule finds no reach.

    Units
    -----
    Fractions of the simulation's duration.
    """
    df = sim.trajectory
    return path_window(df["time_s"].to_numpy(dtype=float), vector(df, "hand"), rate_hz=rate_hz, window_s=window_s,
                       order=order, threshold=threshold, peak_fraction=peak_fraction)


def path_window(t, hand, /, *, rate_hz: float = RATE_HZ, window_s: float = PAPER_WINDOW_S, order: int = ORDER,
                threshold: float = THRESHOLD, peak_fraction: float = PEAK_FRACTION) -> Window:
    """:func:`speed_window` of a hand path ``hand`` (T, 3) at times ``t`` (the reach from ``t[0]`` to ``t[-1]``)."""
    t, hand = np.asarray(t, dtype=float), np.asarray(hand, dtype=float)
    T = float(t[-1] - t[0])
    ts = np.arange(-PAD_S, T + PAD_S, 1.0 / rate_hz)
    path = np.column_stack([np.interp(np.clip(ts, 0.0, T), t - t[0], hand[:, k]) for k in range(3)])
    n = window_samples(window_s, rate_hz)
    v = np.linalg.norm(savgol(path, window=n, order=order, deriv=1, rate_hz=rate_hz), axis=1)
    try:
        ev = detect_events(v, threshold=threshold, peak_fraction=peak_fraction, source="simulation")
    except EventError:
        return WHOLE
    level = threshold * float(v[ev.peak])
    on, off = crossing_time(ts, v, ev.onset, level), crossing_time(ts, v, ev.contact, level)
    return Window(float(on / T), float(off / T))


def check_duration(duration: str) -> str:
    if duration not in DURATIONS:
        raise ParameterError(f"duration: expected one of {DURATIONS}, got {duration!r}")
    return duration


def matched(ref, duration: str) -> bool:
    """The simulation of ``ref`` is compared over its own window: ``duration == "window"`` and a reference cut at
    the speed events (not one made from a whole simulation)."""
    return check_duration(duration) == "window" and ref.cut == "events"


def min_jerk_window(measured_s: float, /) -> Window:
    """The filtered window (:func:`path_window`) of a minimum-jerk reach whose own window lasts ``measured_s``
    (two fixed-point steps from the measured duration)."""
    window = WHOLE
    for _ in range(3):
        T = window.duration_s(measured_s)
        t = np.linspace(0.0, T, max(int(T * 1000), 50) + 1)
        tau = t / T
        window = path_window(t, np.outer(tau**3 * (10 - 15 * tau + 6 * tau**2), [1.0, 0.0, 0.0]))  # min jerk
    return window


def first_window(ref, duration: str) -> Window:
    """The window a simulation of ``ref`` starts from: :func:`min_jerk_window` when :func:`matched`, else
    :data:`WHOLE`."""
    return min_jerk_window(ref.duration_s) if matched(ref, duration) else WHOLE


def own_window(sim, ref, duration: str, body=None) -> Window:
    """The window of ``sim`` its comparison with ``ref`` uses: :func:`speed_window` when :func:`matched`, of the hand
    path the data's sensors would have seen (the reference's unmeasured DoFs held at 0, as ingest does; needs
    ``body`` when some are)."""
    if not matched(ref, duration):
        return WHOLE
    if ref.measured.all() or body is None:
        return speed_window(sim)
    t = np.linspace(0.0, sim.controller.duration_s, int(round(sim.controller.duration_s * 1000)) + 1)
    return path_window(t, seen_hand_path(body, sim.controller, ref, sim.x, t))


def seen_hand_path(body, controller, ref, x, t, /) -> np.ndarray:
    """The hand path (len(t), 3) at times ``t`` with ``ref``'s unmeasured DoFs held at 0 (as ingest saw it), m."""
    seen = ref.measured
    ctrl = dataclasses.replace(controller, q0=np.where(seen, controller.q0, 0.0))
    grid = Grid(np.asarray(t, dtype=float), np.ones(len(t)), "path")
    problem = Problem.create(body, ctrl, np.zeros(3), [], [], grid)
    xm = np.where(np.tile(seen, controller.n_basis), np.asarray(x, dtype=float), 0.0)
    return Evaluation(problem, xm, grid, jacobian=False).hand
