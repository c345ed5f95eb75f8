"""reachlab.figures.layout: visible ± SE bands (fill + edge), the synthetic-data corner label."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from matplotlib.collections import PolyCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.patches import Ellipse

from reachlab.figures import FIGURES, StudyCurves, draw_figure, figure2, figure4, figure6
from reachlab.figures.layout import SYNTHETIC_GID, is_marked_synthetic
from reachlab.figures.strategy_style import BAND_EDGE_ALPHA, BAND_EDGE_WIDTH_PT, BAND_FACE_ALPHA, DEFAULT_STYLES
from reachlab.units import m_to_mm
from reachlab.vocabulary import EXPERIMENT

BLACK = to_rgba(DEFAULT_STYLES.style(EXPERIMENT).color)


def _bands(ax) -> list[PolyCollection]:
    return [c for c in ax.collections if isinstance(c, PolyCollection)]


@pytest.mark.parametrize("draw", [figure2, figure6], ids=["figure2", "figure6"])
def test_se_bands_have_translucent_fill_and_an_edge(study, draw):
    fig = draw(study)
    bands = [b for ax in fig.axes for b in _bands(ax)]
    assert len(bands) >= len(study.targets), "one band per experimental curve"
    for b in bands:
        face, edge = b.get_facecolor()[0], b.get_edgecolor()[0]
        np.testing.assert_allclose(face, (*BLACK[:3], BAND_FACE_ALPHA))
        np.testing.assert_allclose(edge, (*BLACK[:3], BAND_EDGE_ALPHA))
        assert b.get_linewidth()[0] == pytest.approx(BAND_EDGE_WIDTH_PT) and b.get_linewidth()[0] > 0
        assert 0.1 <= BAND_FACE_ALPHA < BAND_EDGE_ALPHA <= 1.0


def test_band_spans_mean_plus_minus_se(study):
    """The first band of Figure 6 (high target) encloses exactly mean ± SE of the experiment."""
    fig = figure6(study)
    s = study.summary("high", "total_power")
    band = _bands(fig.axes[0])[0]
    verts = band.get_paths()[0].vertices
    x_nodes = s.time_s
    for k in (10, 50, 90):
        at = verts[np.isclose(verts[:, 0], x_nodes[k], rtol=0, atol=1e-12), 1]
        np.testing.assert_allclose([at.min(), at.max()], [s.mean[k] - s.se[k], s.mean[k] + s.se[k]], rtol=1e-9)
        assert s.se[k] > 0


def test_figure4_se_ellipses_filled_and_outlined(study):
    fig = figure4(study, se_every=25.0)
    ellipses = [p for ax in fig.axes for p in ax.patches if isinstance(p, Ellipse)]
    assert ellipses and all(p.get_gid() == "se_ellipse" for p in ellipses)
    assert len(ellipses) <= 5 * len(study.targets)  # 0, 25, 50, 75, 100 %
    s = study.summary("high", "com_disp")
    first = [p for p in fig.axes[0].patches if isinstance(p, Ellipse)]
    widths = sorted(p.get_width() for p in first)
    expected = sorted(2 * m_to_mm(s.se[k, 0]) for k in (0, 25, 50, 75, 100) if s.se[k, 0] > 0 or s.se[k, 1] > 0)
    np.testing.assert_allclose(widths, expected, rtol=1e-9)
    for p in ellipses:
        assert p.get_facecolor()[3] == pytest.approx(BAND_FACE_ALPHA)
        assert p.get_edgecolor()[3] == pytest.approx(BAND_EDGE_ALPHA) and p.get_linewidth() > 0


def _as(study, **kw) -> StudyCurves:
    return dataclasses.replace(study, **kw)


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_synthetic_label_only_on_synthetic_studies(study, name):
    assert study.synthetic is False  # the shared test study's tables carry no synthetic flag
    real = draw_figure(name, study)
    assert not is_marked_synthetic(real)
    assert not [t for t in real.texts if "SYNTHETIC" in t.get_text()]
    fake = draw_figure(name, _as(study, synthetic=True))
    assert is_marked_synthetic(fake)
    label = [t for t in fake.texts if t.get_gid() == SYNTHETIC_GID]
    assert len(label) == 1 and label[0].get_text().startswith("SYNTHETIC DATA")
    fake.canvas.draw()  # the label sits above every panel (constrained layout keeps room for it)
    top = label[0].get_window_extent().y0
    assert all(ax.get_tightbbox().y1 <= top + 1.0 for ax in fake.axes)


def test_synthetic_label_drawn_into_a_subfigure(study):
    root = Figure(figsize=(7, 9), layout="constrained")
    head, body = root.subfigures(2, 1, height_ratios=(0.1, 0.9))
    draw_figure("figure6", _as(study, synthetic=True), fig=body)
    assert is_marked_synthetic(root) and is_marked_synthetic(body) and not is_marked_synthetic(head)
