"""reachlab.figures.postures: Figure 5, a panel per target and strategy, and its single-panel layouts."""
from __future__ import annotations

import numpy as np
import pytest
from matplotlib.patches import Circle

from reachlab.errors import ReachlabError
from reachlab.figures import figure5, legend_labels
from reachlab.figures.postures import JOINT_LANDMARKS, SEGMENT_WIDTHS, simulated_posture
from reachlab.figures.strategy_style import DEFAULT_STYLES
from tests.figures.synthetic import COSTS


def test_figure5_panels_one_per_target_and_strategy(study):
    fig = figure5(study)
    targets, strategies = study.targets, [c for c in DEFAULT_STYLES.order(study.costs) if c != "min-jerk"]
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


def _segments(ax) -> dict:
    return {ln.get_gid().removeprefix("segment:"): ln for ln in ax.lines if (ln.get_gid() or "").startswith("segment:")}


def test_stick_figure_segment_widths_joints_head_and_floor(study):
    fig = figure5(study)
    ax = fig.axes[0]  # high target, first strategy in legend order (min Error)
    style = DEFAULT_STYLES.style("error")
    seg = _segments(ax)
    assert {"thorax", "thigh", "shank", "r_upper_arm", "r_forearm", "r_hand", "l_hand", "r_shoulder"} <= set(seg)
    widths = {name: line.get_linewidth() for name, line in seg.items()}
    assert widths["thorax"] == pytest.approx(style.linewidth * SEGMENT_WIDTHS["thorax"])
    assert widths["thorax"] > widths["thigh"] > widths["shank"] > widths["r_upper_arm"] > widths["r_forearm"] \
        > widths["r_hand"], widths
    assert widths["l_forearm"] < widths["r_forearm"] and seg["l_forearm"].get_alpha() < 1.0
    assert len(set(np.round(list(widths.values()), 6))) >= 5, "segment widths vary by body part"
    joints = [ln for ln in ax.lines if ln.get_gid() == "joints"]
    assert len(joints) == 1 and joints[0].get_marker() == "o" and joints[0].get_linestyle() == "None"
    pts = simulated_posture(study, "high", "error")
    xz = np.column_stack(joints[0].get_data())
    expected = np.array([[pts[n][0], pts[n][2]] for n in JOINT_LANDMARKS]) * 1000.0
    np.testing.assert_allclose(xz, expected, atol=1e-9)
    heads = [p for p in ax.patches if isinstance(p, Circle) and p.get_gid() == "head"]
    assert len(heads) == 1
    top = np.array([pts["vertex"][0], pts["vertex"][2]]) * 1000.0
    assert np.linalg.norm(np.asarray(heads[0].center) - top) == pytest.approx(heads[0].radius), "head touches vertex"
    floor = [ln for ln in ax.lines if ln.get_gid() == "floor"]
    assert len(floor) == 1 and ax.get_ylim()[0] < 0 < ax.get_ylim()[1]
    assert all(ln.get_color() == style.color for ln in seg.values())


def test_observed_posture_drawn_thinner_over_the_simulation(study):
    fig = figure5(study)
    lower = fig.axes[-1]
    exp, sim = DEFAULT_STYLES.style("experiment"), DEFAULT_STYLES.style("power+com")
    by_colour = {}
    for ln in lower.lines:
        if (ln.get_gid() or "") == "segment:thorax":
            by_colour[ln.get_color()] = ln
    assert set(by_colour) == {exp.color, sim.color}
    assert by_colour[exp.color].get_linewidth() < by_colour[sim.color].get_linewidth()
    assert by_colour[exp.color].get_zorder() > by_colour[sim.color].get_zorder()
