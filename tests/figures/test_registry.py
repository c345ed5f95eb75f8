"""reachlab.figures.registry: one registry for every figure; the report's sections and captions come from it."""
from __future__ import annotations

import pytest

from reachlab.errors import ParameterError
from reachlab.figures import FIGURES, REGISTRY, FigureEntry, figures_of
from reachlab.figures import fitted_weights as fit_figures
from reachlab.figures.registry import register
from reachlab.report.inputs import FIGURE_SECTIONS, FIT_FIGURE_SECTIONS, SECTIONS


def test_every_figure_once_in_the_papers_order():
    assert list(REGISTRY) == ["figure2", "figure3", "figure4", "figure5", "figure6", "fit_weights", "fit_heldout"]
    assert [e.section for e in REGISTRY.values()] == [f"Figure {k}" for k in range(2, 9)]
    assert REGISTRY["fit_weights"].draw is fit_figures.fit_weights_figure
    assert all(e.title and len(e.caption) > 40 for e in REGISTRY.values())


def test_the_views_are_the_registry():
    assert FIGURE_SECTIONS == {n: e.section for n, e in figures_of("study").items()}
    assert FIT_FIGURE_SECTIONS == {"fit_weights": "Figure 7", "fit_heldout": "Figure 8"}
    assert {n: v[1] for n, v in FIGURES.items()} == {n: e.title for n, e in figures_of("study").items()}
    assert [s for s in SECTIONS if s.startswith("Figure")] == [f"Figure {k}" for k in range(2, 7)]


def test_a_clashing_registration_is_refused():
    with pytest.raises(ParameterError, match="already registered"):
        register(FigureEntry("figure9", print, "t", "c", "Figure 2"))
    with pytest.raises(ParameterError, match="already registered"):
        register(FigureEntry("figure2", print, "t", "c", "Figure 9"))
    with pytest.raises(ParameterError, match="group expected one of"):
        register(FigureEntry("x", print, "t", "c", "Figure 10", group="other"))
    with pytest.raises(ParameterError, match="figure group"):
        figures_of("other")
    assert "figure9" not in REGISTRY and "x" not in REGISTRY
