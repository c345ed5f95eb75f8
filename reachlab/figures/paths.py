"""Figures 3 (end-effector paths) and 4 (COM path in the horizontal plane).

Experimental paths are the node-wise mean of the time-normalised trials.  In Figure 4 the
bidirectional standard error of the experiment is drawn as SE ellipses (semi-axes SE_x,
SE_y) every ``se_every`` % of the movement.

Units
-----
Positions and displacements in mm (converted with :mod:`reachlab.units`).
"""
from __future__ import annotations

import numpy as np
from matplotlib.patches import Ellipse

from reachlab.errors import ParameterError
from reachlab.figures.inputs import StudyCurves
from reachlab.figures.layout import LegendEntries, band_patch, figure_rc, mark_synthetic, new_figure, note, target_title
from reachlab.figures.strategy_style import band_kwargs
from reachlab.figures.timeseries import _check_study
from reachlab.trajectory.curves import available, quantity
from reachlab.units import m_to_mm
from reachlab.vocabulary import EXPERIMENT, REFERENCE_MOTIONS

#: plane -> (horizontal axis, vertical axis, their labels) of the path panels.
PLANES = {
    "sagittal": ("x", "z", "Anterior x (mm)", "Vertical z (mm)"),
    "frontal": ("y", "z", "Lateral y, left + (mm)", "Vertical z (mm)"),
    "transverse": ("x", "y", "Anterior x (mm)", "Lateral y, left + (mm)"),
}
_AXIS = {"x": 0, "y": 1, "z": 2}


def _paths(study: StudyCurves, target: str, qname: str, legend: LegendEntries, n_points: int):
    """Yield ``(name, style, (N, 3) path in mm, summary or None)`` for experiment and simulations."""
    styles = legend.styles.resolve([EXPERIMENT, *study.costs])
    trials = study.trials(target)
    if trials:
        s = study.summary(target, qname, n_points=n_points)
        yield EXPERIMENT, styles[EXPERIMENT], m_to_mm(s.mean), s
    for cost in legend.styles.order(study.costs):
        df = study.simulation(target, cost)
        if df is None or (cost in REFERENCE_MOTIONS and not available(df, qname)):
            continue
        yield cost, styles[cost], m_to_mm(quantity(df, qname, where=f"simulations[({target!r}, {cost!r})]")), None


def _draw_plane(ax, study, targets, plane: str, legend: LegendEntries, n_points: int) -> None:
    ix, iy, xlabel, ylabel = PLANES[plane]
    i, j = _AXIS[ix], _AXIS[iy]
    drawn = 0
    for target in targets:
        for name, style, path, _ in _paths(study, target, "hand_pos", legend, n_points):
            line, = ax.plot(path[:, i], path[:, j], **style.line_kwargs())
            legend.add(name, line)
            drawn += 1
        pos = study.target_position(target)
        if pos is not None:
            p = m_to_mm(pos)
            ax.plot(p[i], p[j], marker="x", color="k", markersize=6, linestyle="none", zorder=4)
            if len(targets) > 1:
                ax.annotate(target[0].upper(), (p[i], p[j]), textcoords="offset points", xytext=(4, 4), fontsize=7)
    if not drawn:
        note(ax, "no data")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_aspect("equal", adjustable="datalim")


def figure3(study: StudyCurves, /, *, fig=None, styles=None, n_points: int = 101, figsize=(7.0, 6.5)):
    """Figure 3: hand paths — A sagittal (x–z) and B frontal (y–z) planes for all targets,
    C–E transverse plane (x–y) per target.

    Returns
    -------
    matplotlib.figure.Figure or SubFigure

    Notes
    -----
    Units: mm (world frame: x anterior, y left, z up, origin on the floor below the ankle).
    """
    study = _check_study(study)
    with figure_rc():
        fig = new_figure(fig, figsize)
        targets = study.targets
        n = max(len(targets), 1)
        gs = fig.add_gridspec(2, 2 * n)
        legend = LegendEntries(styles, experiment_suffix=" (mean)")
        ax_a, ax_b = fig.add_subplot(gs[0, :n]), fig.add_subplot(gs[0, n:])
        _draw_plane(ax_a, study, targets, "sagittal", legend, n_points)
        ax_a.set_title("A  Sagittal plane, all targets", loc="left")
        _draw_plane(ax_b, study, targets, "frontal", legend, n_points)
        ax_b.set_title("B  Frontal plane, all targets", loc="left")
        for k, target in enumerate(targets):
            ax = fig.add_subplot(gs[1, 2 * k:2 * k + 2])
            _draw_plane(ax, study, [target], "transverse", legend, n_points)
            ax.set_title(f"{'CDEFGH'[k]}  Transverse, {target}", loc="left")
        legend.draw(fig)
        mark_synthetic(fig, study.synthetic)
    return fig


def _se_ellipses(ax, mean_mm, se_mm, pct, every: float, color) -> int:
    """SE ellipses (:func:`~reachlab.figures.strategy_style.band_kwargs` in ``color``); returns how many."""
    wanted = np.arange(0.0, 100.0 + 1e-9, every)
    drawn = 0
    for k in np.unique(np.abs(pct[None, :] - wanted[:, None]).argmin(axis=1)):
        sx, sy = se_mm[k, 0], se_mm[k, 1]
        if np.isfinite(sx) and np.isfinite(sy) and (sx > 0 or sy > 0):
            ax.add_patch(Ellipse((mean_mm[k, 0], mean_mm[k, 1]), 2 * sx, 2 * sy, zorder=1, gid="se_ellipse",
                                 **band_kwargs(color)))
            drawn += 1
    return drawn


def figure4(study: StudyCurves, /, *, fig=None, styles=None, n_points: int = 101, se_every: float = 10.0,
            figsize=(5.5, 7.5)):
    """Figure 4: COM displacement from the start posture in the horizontal plane, per target.

    Parameters
    ----------
    se_every : float
        Draw the experiment's bidirectional SE ellipse every ``se_every`` % of the movement.

    Returns
    -------
    matplotlib.figure.Figure or SubFigure

    Notes
    -----
    Units: mm; AP = x (anterior +), ML = y (left +).  The minimum-jerk reference has no COM.
    """
    study = _check_study(study)
    if not (np.isfinite(se_every) and 0 < se_every <= 100):
        raise ParameterError(f"se_every: expected a percentage in (0, 100], got {se_every!r}")
    with figure_rc():
        fig = new_figure(fig, figsize)
        targets = study.targets
        axes = fig.subplots(len(targets), 1, squeeze=False)[:, 0]
        legend = LegendEntries(styles)
        for ax, target in zip(axes, targets):
            drawn = 0
            for name, style, path, summary in _paths(study, target, "com_disp", legend, n_points):
                line, = ax.plot(path[:, 0], path[:, 1], **style.line_kwargs())
                ax.plot(path[-1, 0], path[-1, 1], marker="o", markersize=3, color=style.color, zorder=style.zorder)
                if summary is not None and _se_ellipses(ax, path, m_to_mm(summary.se), summary.pct, se_every,
                                                        style.color):
                    line = (band_patch(style.color), line)
                legend.add(name, line)
                drawn += 1
            if not drawn:
                note(ax, "no data")
            ax.axhline(0, color="0.85", linewidth=0.6, zorder=0)
            ax.axvline(0, color="0.85", linewidth=0.6, zorder=0)
            ax.set_title(target_title(target))
            ax.set_ylabel("ML displacement, left + (mm)")
        axes[-1].set_xlabel("AP displacement, anterior + (mm)")
        legend.draw(fig)
        mark_synthetic(fig, study.synthetic)
    return fig
