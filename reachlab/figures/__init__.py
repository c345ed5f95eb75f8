"""Figures 2–6 of Sha & Thomas from experimental trials and simulated trajectories.

Usage::

    from reachlab.figures import StudyCurves, make_all_figures
    study = StudyCurves(experiment={"high": [trial_df, ...]},
                        simulations={("high", "power+com"): sim_df, ("high", "min-jerk"): jerk_df})
    paths = make_all_figures(study, "reports/figures")   # {"figure2": {"pdf": ..., "png": ...}, ...}

Each ``figureN(study, *, fig=None, styles=None, ...)`` returns a matplotlib Figure (or draws
into a given Figure/SubFigure, as the PDF report does).  The experimental mean ± SE curves
are computed once per study (:meth:`StudyCurves.summary`), so drawing the figures again for
the report reuses them; treat a study's tables as read-only.

Units
-----
SI inputs; mm on position/distance axes, m/s, m/s², m/s³, W, s.
"""
from reachlab.figures import fitted_weights as _fitted_weights  # registers Figures 7-8 (the registry is complete once figures is imported)
from reachlab.figures.inputs import StudyCurves
from reachlab.figures.layout import legend_labels
from reachlab.figures.output import DEFAULT_DIR, FIGURES, draw_figure, make_all_figures, save_figure
from reachlab.figures.paths import figure3, figure4
from reachlab.figures.postures import draw_stick, figure5
from reachlab.figures.registry import REGISTRY, FigureEntry, figures_of
from reachlab.figures.strategy_style import DEFAULT_STYLES, PLUGIN_PALETTE, StrategyStyle, StyleRegistry, strategy_label
from reachlab.figures.timeseries import figure2, figure6
from reachlab.trajectory.curves import (
                     QUANTITIES,
                     CurveSummary,
                     contact_posture,
                     experiment_summary,
                     mean_contact_posture,
                     normalise_curve,
                     posture_points,
                     quantity,
                     simulation_curve,
)
from reachlab.vocabulary import EXPERIMENT, MIN_JERK

__all__ = [
    "StudyCurves", "EXPERIMENT", "MIN_JERK",
    "StyleRegistry", "StrategyStyle", "DEFAULT_STYLES", "PLUGIN_PALETTE", "strategy_label",
    "QUANTITIES", "quantity", "CurveSummary", "experiment_summary", "normalise_curve", "simulation_curve",
    "contact_posture", "mean_contact_posture", "posture_points",
    "figure2", "figure3", "figure4", "figure5", "figure6", "draw_stick",
    "FIGURES", "REGISTRY", "FigureEntry", "figures_of", "DEFAULT_DIR", "draw_figure", "save_figure", "make_all_figures", "legend_labels",
]
