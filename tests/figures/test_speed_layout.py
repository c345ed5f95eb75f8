"""Memoised experiment summaries, cheap column access, one layout per saved figure, Figure 5 panels."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import reachlab.trajectory.curves as curves
from reachlab.errors import ReachlabError
from reachlab.figures import StudyCurves, draw_figure, experiment_summary, figure5, legend_labels, quantity, save_figure
from reachlab.trajectory.schema import finite_columns, has_columns
from reachlab.figures.style import DEFAULT_STYLES
from tests.figures.synthetic import COSTS


def _fresh(study) -> StudyCurves:
    """The shared study's tables in a new StudyCurves (an empty memo)."""
    return StudyCurves(experiment=dict(study.experiment), simulations=dict(study.simulations),
                       target_positions=dict(study.target_positions))


def test_summary_is_memoised_and_equals_experiment_summary(study):
    st = _fresh(study)
    pos = st.target_position("high")
    s = st.summary("high", "hand_dist", n_points=51)
    assert st.summary("high", "hand_dist", n_points=51) is s
    assert st.summary("high", "hand_dist", n_points=51, target_position=pos) is s, "default position = study's"
    ref = experiment_summary(st.trials("high"), "hand_dist", n_points=51, target_position=pos)
    np.testing.assert_array_equal(s.mean, ref.mean)
    np.testing.assert_array_equal(s.se, ref.se)
    assert (s.n, s.mean_duration_s) == (ref.n, ref.mean_duration_s)
    assert st.summary("high", "hand_dist") is not s and st.summary("high", "hand_dist").pct.size == 101
    assert st.summary("high", "hand_dist", target_position=pos + 0.1) is not st.summary("high", "hand_dist")
    with pytest.raises(ValueError):
        s.mean[0] = 0.0  # shared between figures: read-only
    with pytest.raises(ReachlabError, match="at least one experimental trial"):
        st.summary("nowhere", "hand_speed")


def test_redrawing_figures_reuses_summaries(study, monkeypatch):
    st = _fresh(study)
    calls = []
    real = curves.experiment_summary
    monkeypatch.setattr(curves, "experiment_summary", lambda *a, **k: calls.append(a[1]) or real(*a, **k))
    for name in ("figure2", "figure3", "figure4", "figure6"):
        draw_figure(name, st)
    first = len(calls)
    # figure2: 4 quantities, figure3: hand_pos, figure4: com_disp, figure6: power; each once per target
    assert first == 7 * len(st.targets), calls
    for name in ("figure2", "figure3", "figure4", "figure6"):  # the report draws them again
        draw_figure(name, st)
    assert len(calls) == first, "second drawing must not recompute experimental summaries"


def test_finite_columns_and_quantity_fallbacks():
    t = np.linspace(0, 1, 501)
    df = pd.DataFrame({"time_s": t, "hand_x_m": 0.2 * t**2, "hand_y_m": 0 * t, "hand_z_m": 1 + 0 * t,
                       "hand_vx_m_s": 0.4 * t, "hand_vy_m_s": 0 * t, "hand_vz_m_s": 0 * t, "label": "a"})
    np.testing.assert_array_equal(finite_columns(df, ["hand_x_m", "hand_z_m"]),
                                  df[["hand_x_m", "hand_z_m"]].to_numpy())
    assert finite_columns(df, ["hand_x_m", "nope"]) is None
    assert has_columns(df, ["hand_vx_m_s"]) and not has_columns(df, ["hand_vx_m_s", "nope"])
    df.loc[3, "hand_vx_m_s"] = np.nan  # a NaN velocity column: speed from differentiated positions
    assert finite_columns(df, ["hand_vx_m_s"]) is None and not has_columns(df, ["hand_vx_m_s"])
    np.testing.assert_allclose(quantity(df, "hand_speed"), 0.4 * t, atol=1e-9)
    out = quantity(df, "hand_pos")
    out[:] = 0.0  # callers get a copy, never a view on the table
    assert df["hand_x_m"].iloc[-1] == pytest.approx(0.2)
    with pytest.raises(ReachlabError, match=r"missing or NaN \['com_x_m', 'com_y_m', 'com_z_m'\]"):
        quantity(df, "com_disp", where="t")
    with pytest.raises(ReachlabError, match=r"missing or NaN \['total_abs_power_W'\]"):
        quantity(df, "total_power")


def test_save_figure_lays_out_once_and_restores_engine(tmp_path, study):
    fig = draw_figure("figure6", study)
    engine = fig.get_layout_engine()
    paths = save_figure(fig, tmp_path, "f6", dpi=40)
    assert set(paths) == {"pdf", "png"} and all(p.stat().st_size > 1000 for p in paths.values())
    assert fig.get_layout_engine() is engine, "the caller's layout engine is put back"
    before = [ax.get_position().bounds for ax in fig.axes]
    save_figure(fig, tmp_path, "f6b", formats=("png",), dpi=40)
    np.testing.assert_allclose([ax.get_position().bounds for ax in fig.axes], before, atol=0.02)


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
