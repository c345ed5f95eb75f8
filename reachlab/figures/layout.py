"""Shared drawing helpers: figure creation, experimental bands, one figure-level legend, the
synthetic-data mark.

Figures are plain :class:`matplotlib.figure.Figure` objects (no pyplot, no global backend
switch): PNGs are rendered by Agg, PDFs by matplotlib's PDF backend.  A figure of a study whose
experimental data are synthetic (:attr:`StudyCurves.synthetic`) carries a corner label
(:func:`mark_synthetic`); :func:`reachlab.figures.output.save_figure` finds it and writes the
same statement into the PNG/PDF/SVG metadata.

Units
-----
Figure sizes in inches, line widths in points.
"""
from __future__ import annotations

import contextlib
import textwrap

import matplotlib
import numpy as np
from matplotlib.figure import Figure, SubFigure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from reachlab.errors import ParameterError
from reachlab.figures.strategy_style import DEFAULT_STYLES, RC_PARAMS, StyleRegistry, band_kwargs
from reachlab.stats.textfmt import SYNTHETIC_LABEL
from reachlab.vocabulary import EXPERIMENT

#: ``gid`` of the synthetic-data corner label (how :func:`is_marked_synthetic` finds it).
SYNTHETIC_GID = "reachlab-synthetic-data"
#: colour of the synthetic-data label (dark red, as the report's alert marks).
SYNTHETIC_COLOR = "#B22222"


@contextlib.contextmanager
def figure_rc():
    """Context with the reachlab rc settings (:data:`reachlab.figures.strategy_style.RC_PARAMS`)."""
    with matplotlib.rc_context(dict(RC_PARAMS)):
        yield


def new_figure(fig, figsize) -> Figure | SubFigure:
    """``fig`` itself (a Figure or SubFigure to draw into) or a new constrained-layout Figure."""
    if fig is None:
        return Figure(figsize=figsize, layout="constrained")
    if not isinstance(fig, (Figure, SubFigure)):
        raise ParameterError(f"fig: expected a matplotlib Figure or SubFigure, got {type(fig).__name__}")
    return fig


def target_title(target: str) -> str:
    """Panel title of a target: "High target"."""
    return f"{target.capitalize()} target"


class LegendEntries:
    """Collects one legend handle per strategy while plotting; draws one figure legend."""

    def __init__(self, styles: StyleRegistry | None, *, experiment_suffix: str = " (mean ± SE)"):
        self.styles = styles or DEFAULT_STYLES
        self.experiment_suffix = experiment_suffix
        self._handles: dict[str, object] = {}

    def add(self, name: str, handle) -> None:
        """Remember ``handle`` for strategy ``name`` (first one wins)."""
        self._handles.setdefault(name, handle)

    def add_style_line(self, name: str, style) -> None:
        """Add a plain line handle in ``style`` (for strategies drawn without a line artist)."""
        self.add(name, Line2D([], [], **style.line_kwargs()))

    def draw(self, fig, *, ncols: int | None = None, loc: str = "outside lower center"):
        """Draw the figure legend, strategies in :meth:`StyleRegistry.order` order."""
        if not self._handles:
            return None
        names = self.styles.order(self._handles)
        labels = [self.styles.label(n) + (self.experiment_suffix if n == EXPERIMENT else "") for n in names]
        handles = [self._handles[n] for n in names]
        if ncols is None:
            width_in = fig.get_figure(root=True).get_figwidth() if hasattr(fig, "get_figure") else 7.0
            ncols = max(1, min(len(names), 4, int(width_in / 1.65)))
        return fig.legend(handles, labels, loc=loc, ncols=ncols, frameon=False, handlelength=2.6)


def band(ax, x, mean, se, *, style, zorder: float = 1.0):
    """Experimental mean line with a ± SE band (:func:`~reachlab.figures.strategy_style.band_kwargs` in the
    strategy's colour); returns a legend handle ``(patch, line)``, or the line when SE is all NaN."""
    line, = ax.plot(x, mean, **style.line_kwargs())
    se = np.asarray(se, dtype=float)
    if not np.any(np.isfinite(se)):
        return line
    ax.fill_between(x, mean - se, mean + se, zorder=zorder, label="_se_band", **band_kwargs(style.color))
    return band_patch(style.color), line


def band_patch(color) -> Patch:
    """Legend patch of an SE band or ellipse in ``color``."""
    return Patch(**band_kwargs(color))


def mark_synthetic(fig, synthetic: bool, /) -> None:
    """Label ``fig`` (Figure or SubFigure) "SYNTHETIC DATA" in its top right corner if ``synthetic``.

    The label is the figure's super-title (constrained layout keeps room for it, so it never
    covers a panel) with ``gid`` :data:`SYNTHETIC_GID`.
    """
    if synthetic:
        fig.suptitle(SYNTHETIC_LABEL, x=0.995, ha="right", fontsize=7.5, weight="bold", color=SYNTHETIC_COLOR,
                     gid=SYNTHETIC_GID)


def is_marked_synthetic(fig) -> bool:
    """Whether ``fig`` or one of its subfigures carries the :func:`mark_synthetic` label."""
    figs = [fig, *getattr(fig, "subfigs", [])]
    return any(t.get_gid() == SYNTHETIC_GID and t.get_visible() for f in figs for t in f.texts)


def legend_labels(fig) -> list[str]:
    """Texts of every legend of a figure (figure-level, subfigure-level and axes legends)."""
    out = []
    figs = [fig, *getattr(fig, "subfigs", [])]
    for f in figs:
        for leg in list(f.legends) + [ax.get_legend() for ax in f.axes if ax.get_legend() is not None]:
            out += [t.get_text() for t in leg.get_texts()]
    return out


def note(ax, text: str) -> None:
    """A centred grey note in an (empty) panel."""
    ax.text(0.5, 0.5, textwrap.fill(text, 28), transform=ax.transAxes, ha="center", va="center",
            color="0.4", fontsize=7)
