"""reachlab.figures.postures: Figure 5, a panel per target and strategy, and its single-panel layouts."""
from __future__ import annotations

import pytest

from reachlab.errors import ReachlabError
from reachlab.figures import figure5, legend_labels
from reachlab.figures.style import DEFAULT_STYLES
from tests.figures.synthetic import COSTS


def test_figure5_panels_one_per_target_and_strategy(study):
    fig = figure5(study)
    targets, strategies = study.targets, [c for c in DEFAULT_STYLES.order(study.costs) if c != "jerk"]
    assert len(strategies) == len(COSTS)
    assert len(fig.axes) == len(targets) * len(strategies) + len(targets)
    upper = fig.axes[:len(targets) * len(strategies)]
    titles = [ax.get_title() for ax in upper[:len(strategies)]]
    assert titles == [DEFAULT_STYLES.label(c) for c in strategies]
    assert len({ax.get_xlim() for ax in upper}) == 1 and len({ax.get_ylim() for ax in upper}) == 1, "same scale"
    fig.canvas.draw()
    for ax in upper:  # legible at print size: every stick-figure panel at least ~1.1 in tall and wide
        bbox = ax.get_window_extent().transformed(fig.dpi_scale_trans.inverted())
        assert bbox.height > 1.1 and bbox.width > 1.1, bbox
    lower = fig.axes[len(upper):]
    assert all("min Power+COM vs observed" in ax.get_title() for ax in lower)
    labels = legend_labels(fig)
    assert "Experiment (observed mean posture)" in labels and "min Jerk" not in labels


@pytest.mark.parametrize("layout", ["overlay", "shifted"])
def test_figure5_single_panel_layouts(study, layout):
    fig = figure5(study, layout=layout)
    assert len(fig.axes) == 2 * len(study.targets)
    assert {"min Error", "min Power+COM"} <= set(legend_labels(fig))
    with pytest.raises(ReachlabError, match="layout"):
        figure5(study, layout="tiny")
