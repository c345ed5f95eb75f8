"""Figures 2 (end-effector trajectories) and 6 (total joint power) — curves over time.

The experimental curve is the mean ± SE of the time-normalised trials, drawn against
``pct / 100 × mean movement time`` (``x_axis="time"``) or against % of movement
(``x_axis="percent"``); simulations are drawn on their own time from onset (or their own %).

Units
-----
Distance mm (converted with :mod:`reachlab.units`), speed m/s, acceleration m/s²,
jerk m/s³, power W, time s.
"""
from __future__ import annotations

import numpy as np

from reachlab.errors import ParameterError
from reachlab.figures.inputs import StudyCurves
from reachlab.figures.layout import LegendEntries, band, figure_rc, mark_synthetic, new_figure, note, target_title
from reachlab.trajectory.curves import available, simulation_curve
from reachlab.units import m_to_mm
from reachlab.vocabulary import EXPERIMENT, REFERENCE_MOTIONS

X_LABELS = {"time": "Time from movement onset (s)", "percent": "Movement (%)"}
ACCELERATION_MODES = {
    "direction": ("hand_acc", "hand_jerk", "[along movement]"),
    "magnitude": ("hand_acc_mag", "hand_jerk_mag", "[magnitude]"),
}


def _check_study(study) -> StudyCurves:
    if not isinstance(study, StudyCurves):
        raise ParameterError(f"study: expected a reachlab.figures.StudyCurves, got {type(study).__name__}")
    return study


def _check_x_axis(x_axis: str) -> str:
    if x_axis not in X_LABELS:
        raise ParameterError(f"x_axis: expected one of {sorted(X_LABELS)}, got {x_axis!r}")
    return x_axis


def plot_series(ax, study: StudyCurves, target: str, qname: str, legend: LegendEntries, /, *,
                scale=lambda y: y, x_axis: str = "time", n_points: int = 101, skip=REFERENCE_MOTIONS) -> int:
    """Draw the experimental mean ± SE and every simulated curve of one quantity on ``ax``.

    Costs in ``skip`` are left out when their table lacks the quantity's columns (the
    minimum-jerk reference has hand columns only); any other cost lacking them raises.
    Returns the number of curves drawn.

    Notes
    -----
    Units: ``scale`` converts the SI quantity to the plotted unit (e.g. m → mm).
    """
    styles = legend.styles.resolve([EXPERIMENT, *study.costs])
    pos = study.target_position(target)
    drawn = 0
    trials = study.trials(target)
    if trials:
        s = study.summary(target, qname, n_points=n_points, target_position=pos)
        x = s.time_s if x_axis == "time" else s.pct
        legend.add(EXPERIMENT, band(ax, x, scale(s.mean), scale(s.se), style=styles[EXPERIMENT]))
        drawn += 1
    for cost in legend.styles.order(study.costs):
        df = study.simulation(target, cost)
        if df is None or (cost in skip and not available(df, qname, target_position=pos)):
            continue
        t, y = simulation_curve(df, qname, where=f"simulations[({target!r}, {cost!r})]", target_position=pos)
        x = t if x_axis == "time" else 100.0 * t / t[-1]
        line, = ax.plot(x, scale(y), **styles[cost].line_kwargs())
        legend.add(cost, line)
        drawn += 1
    return drawn


def figure2(study: StudyCurves, /, *, fig=None, styles=None, x_axis: str = "time",
            acceleration: str = "direction", n_points: int = 101, figsize=(7.0, 8.0)):
    """Figure 2: hand distance to target, speed, acceleration and jerk × high, middle, low.

    Parameters
    ----------
    study : StudyCurves
    fig : matplotlib Figure or SubFigure, optional
        Draw into it (e.g. a report page); default a new Figure of ``figsize`` (in).
    styles : StyleRegistry, optional
    x_axis : {'time', 'percent'}
        Time from onset in s (experiment: % × its mean movement time) or % of movement.
    acceleration : {'direction', 'magnitude'}
        Acceleration and jerk projected on the movement direction (onset → contact hand
        displacement; signed) or their vector magnitudes.
    n_points : int
        Nodes of the experimental time normalisation.

    Returns
    -------
    matplotlib.figure.Figure or SubFigure

    Notes
    -----
    Units: distance mm, speed m/s, acceleration m/s², jerk m/s³, time s.
    """
    study, x_axis = _check_study(study), _check_x_axis(x_axis)
    if acceleration not in ACCELERATION_MODES:
        raise ParameterError(f"acceleration: expected one of {sorted(ACCELERATION_MODES)}, got {acceleration!r}")
    acc, jerk, how = ACCELERATION_MODES[acceleration]
    rows = (("hand_dist", "Distance to target (mm)", m_to_mm), ("hand_speed", "Speed (m/s)", np.asarray),
            (acc, f"Acceleration (m/s²)\n{how}", np.asarray), (jerk, f"Jerk (m/s³)\n{how}", np.asarray))
    with figure_rc():
        fig = new_figure(fig, figsize)
        targets = study.targets
        axes = np.atleast_2d(fig.subplots(len(rows), len(targets), sharex="col", squeeze=False))
        legend = LegendEntries(styles)
        for j, target in enumerate(targets):
            axes[0, j].set_title(target_title(target))
            for i, (qname, ylabel, scale) in enumerate(rows):
                ax = axes[i, j]
                if not plot_series(ax, study, target, qname, legend, scale=scale, x_axis=x_axis, n_points=n_points):
                    note(ax, "no data")
                if j == 0:
                    ax.set_ylabel(ylabel)
                if i == len(rows) - 1:
                    ax.set_xlabel(X_LABELS[x_axis])
        legend.draw(fig)
        mark_synthetic(fig, study.synthetic)
    return fig


def figure6(study: StudyCurves, /, *, fig=None, styles=None, x_axis: str = "time", n_points: int = 101,
            figsize=(5.5, 7.5)):
    """Figure 6: total joint power Σ|τᵢq̇ᵢ| over time, one panel per target.

    Parameters as :func:`figure2`.  The minimum-jerk reference has no joint power and is
    not drawn; every other simulation must have ``total_abs_power_W``.

    Returns
    -------
    matplotlib.figure.Figure or SubFigure

    Notes
    -----
    Units: W, s.
    """
    study, x_axis = _check_study(study), _check_x_axis(x_axis)
    with figure_rc():
        fig = new_figure(fig, figsize)
        targets = study.targets
        axes = fig.subplots(len(targets), 1, sharex=True, squeeze=False)[:, 0]
        legend = LegendEntries(styles)
        for ax, target in zip(axes, targets):
            if not plot_series(ax, study, target, "total_power", legend, x_axis=x_axis, n_points=n_points):
                note(ax, "no data")
            ax.set_title(target_title(target))
            ax.set_ylabel("Total joint power Σ|τ·q̇| (W)")
        axes[-1].set_xlabel(X_LABELS[x_axis])
        legend.draw(fig)
        mark_synthetic(fig, study.synthetic)
    return fig
