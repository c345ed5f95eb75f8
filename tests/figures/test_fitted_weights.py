"""reachlab.figures.fitted_weights: ternary coordinates, every subject drawn, bars on the simplex, CIs only when finite,
the synthetic label, the held-out figure."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.colors import to_hex
from pypdf import PdfReader

from reachlab.errors import InputShapeError, ReachlabError
from reachlab.figures import DEFAULT_STYLES
from reachlab.figures.fitted_weights import (
    CORNERS,
    FITTED_COLOR,
    comparator_kind,
    comparator_label,
    comparators,
    fit_weights_figure,
    heldout_figure,
    make_fit_figures,
    ternary_xy,
    weight_terms,
)
from reachlab.figures.layout import is_marked_synthetic
from reachlab.stats.textfmt import SYNTHETIC_NOTE
from reachlab.vocabulary import TARGETS
from tests.figures.fit_frames import TERMS3, fit_frame, tables, truth_frame


def artists(fig, gid):
    """Every line/collection/patch/text with ``gid`` in the figure's axes, per axes."""
    out = []
    for ax in fig.axes:
        found = [a for a in [*ax.lines, *ax.collections, *ax.patches, *ax.texts] if a.get_gid() == gid]
        out.append(found)
    return out


def test_ternary_corners_centroid_and_a_known_point():
    np.testing.assert_allclose(ternary_xy(np.eye(3)), CORNERS, atol=1e-15)
    np.testing.assert_allclose(ternary_xy([1 / 3, 1 / 3, 1 / 3]), [[0.5, np.sqrt(3) / 6]], atol=1e-15)
    np.testing.assert_allclose(ternary_xy([0.5, 0.5, 0.0]), [[0.5, 0.0]], atol=1e-15)  # mid bottom edge
    np.testing.assert_allclose(ternary_xy([0.0, 0.5, 0.5]), [[0.75, np.sqrt(3) / 4]], atol=1e-15)
    np.testing.assert_allclose(ternary_xy([2.0, 2.0, 0.0]), [[0.5, 0.0]], atol=1e-15), "normalised first"
    with pytest.raises(InputShapeError, match=r"shape \(n, 3\)"):
        ternary_xy([0.5, 0.5])
    with pytest.raises(ReachlabError, match="positive sum"):
        ternary_xy([0.0, 0.0, 0.0])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=3, max_size=3).filter(lambda w: sum(w) > 1e-3))
def test_ternary_point_lies_in_the_triangle_and_gives_back_its_weights(w):
    w = np.asarray(w) / np.sum(w)
    (x, y), = ternary_xy(w)
    # barycentric coordinates of (x, y) recovered by solving [corners; 1] b = [x, y, 1]
    b = np.linalg.solve(np.vstack([CORNERS.T, np.ones(3)]), [x, y, 1.0])
    np.testing.assert_allclose(b, w, atol=1e-12)
    assert y >= -1e-12 and y <= np.sqrt(3) * x + 1e-12 and y <= np.sqrt(3) * (1 - x) + 1e-12


def test_every_subject_drawn_at_its_ternary_position_with_ci_and_truth():
    fit = fit_frame(subjects=6)
    truth = truth_frame(fit, {"power": 0.6, "com": 0.3, "torque_change": 0.1})
    fig = fit_weights_figure(fit, truth=truth)
    assert len(fig.axes) == 3
    for ax, target, dots, cis, true in zip(fig.axes, TARGETS, artists(fig, "fit-subjects"), artists(fig, "fit-ci"),
                                           artists(fig, "fit-truth")):
        rows = fit[fit["target"] == target]
        assert target.capitalize() in ax.get_title() and "n = 6" in ax.get_title()
        np.testing.assert_allclose(dots[0].get_offsets(), ternary_xy(rows[[f"w_{t}" for t in TERMS3]]), atol=1e-12)
        assert len(cis) == 3 * 6, "one segment per term and subject"
        np.testing.assert_allclose(true[0].get_offsets(), ternary_xy([[0.6, 0.3, 0.1]] * 6), atol=1e-12)
    corners = [t.get_text() for t in fig.axes[0].texts if t.get_gid() == "ternary-corner"]
    assert corners == ["Power", "Final COM", "Torque change"]
    grid = artists(fig, "ternary-grid")[0]
    assert len(grid) == 3 * 4, "gridlines every 0.2 for each term"


def test_ci_segment_spans_the_bootstrap_interval_of_its_term():
    fit = fit_frame(subjects=1).iloc[:1]
    fig = fit_weights_figure(fit)
    segs = artists(fig, "fit-ci")[0]
    w = fit[[f"w_{t}" for t in TERMS3]].to_numpy(float)[0]
    for k, (t, seg) in enumerate(zip(TERMS3, segs)):
        xy = np.column_stack(seg.get_data())
        b = np.linalg.solve(np.vstack([CORNERS.T, np.ones(3)]), np.vstack([xy.T, np.ones(2)]))  # weights of the ends
        np.testing.assert_allclose(b[k], [fit[f"w_{t}_lo"].iloc[0], fit[f"w_{t}_hi"].iloc[0]], atol=1e-12)
        rest = np.delete(b, k, axis=0)
        np.testing.assert_allclose(rest[0] / rest[1], np.delete(w, k)[0] / np.delete(w, k)[1], rtol=1e-10)


def test_ci_drawn_only_where_finite_and_failed_fits_left_out():
    fit = fit_frame(subjects=4, ci=False)
    fig = fit_weights_figure(fit)
    assert all(len(c) == 0 for c in artists(fig, "fit-ci"))
    assert "bootstrap CI" not in [t.get_text() for leg in fig.legends for t in leg.get_texts()]
    fit = fit_frame(subjects=4)
    fit.loc[0, ["w_power_lo", "w_power_hi"]] = np.nan  # one term of one subject at the high target
    fit.loc[fit.index[-1], "w_com"] = np.nan  # a failed fit at the low target
    fig = fit_weights_figure(fit)
    counts = [len(c) for c in artists(fig, "fit-ci")]
    assert counts == [3 * 4 - 1, 3 * 4, 3 * 3]
    assert len(artists(fig, "fit-subjects")[2][0].get_offsets()) == 3
    assert "bootstrap CI" in [t.get_text() for leg in fig.legends for t in leg.get_texts()]


@pytest.mark.parametrize("terms", [("power", "com"), ("power", "com", "jerk", "torque_change")])
def test_bars_for_two_or_more_than_three_terms_sum_to_one(terms):
    fit = fit_frame(terms=terms, subjects=5, seed=3)
    truth = truth_frame(fit, {t: 1 / len(terms) for t in terms})
    fig = fit_weights_figure(fit, truth=truth)
    assert len(fig.axes) == 3
    for ax, target in zip(fig.axes, TARGETS):
        bars = {t: [p for p in ax.patches if p.get_gid() == f"fit-bar-{t}"] for t in terms}
        assert all(len(b) == 5 for b in bars.values()), "one bar segment per subject and term"
        heights = np.array([[p.get_height() for p in bars[t]] for t in terms])
        np.testing.assert_allclose(heights.sum(axis=0), 1.0, atol=1e-12)
        rows = fit[fit["target"] == target]
        np.testing.assert_allclose(heights, rows[[f"w_{t}" for t in terms]].to_numpy(float).T, atol=1e-12)
        color = DEFAULT_STYLES.resolve(terms)["power"].color
        assert to_hex(bars["power"][0].get_facecolor()) == to_hex(color), "the min Power colour"
        assert [t.get_text() for t in ax.get_xticklabels()] == list(rows["subject"])
        true = [c for c in ax.collections if c.get_gid() == "fit-truth"]
        assert len(true) == len(terms) - 1 and all(len(c.get_offsets()) == 5 for c in true)
        assert len([c for c in ax.collections if c.get_gid() == "fit-ci"]) == len(terms) - 1


def test_synthetic_label_present_only_when_synthetic(tmp_path):
    fit = fit_frame(subjects=3)
    assert not is_marked_synthetic(fit_weights_figure(fit)) and not is_marked_synthetic(heldout_figure(fit))
    truth = truth_frame(fit, {"power": 0.5, "com": 0.5, "torque_change": 0.0})
    assert is_marked_synthetic(fit_weights_figure(fit, truth=truth)), "ground truth: a synthetic cohort"
    assert not is_marked_synthetic(fit_weights_figure(fit, truth=truth, synthetic=False))
    fit.attrs["synthetic"] = True
    assert is_marked_synthetic(heldout_figure(fit)) and is_marked_synthetic(fit_weights_figure(fit))
    paths = make_fit_figures(fit, tmp_path / "figs", dpi=40)
    assert set(paths) == {"fit_weights", "fit_heldout"}
    for files in paths.values():
        assert files["pdf"].read_bytes().startswith(b"%PDF") and files["png"].stat().st_size > 2000
        assert PdfReader(files["pdf"]).metadata["/Subject"] == SYNTHETIC_NOTE
    fit.attrs["synthetic"] = False
    real = make_fit_figures(fit, tmp_path / "real", dpi=40)
    assert "/Subject" not in PdfReader(real["fit_weights"]["pdf"]).metadata


def test_heldout_figure_joins_subjects_and_marks_significant_comparators():
    fit = fit_frame(subjects=10, seed=2, fitted_gain=0.8)
    tests = tables(fit)["fit_heldout"]
    fig = heldout_figure(fit, tests=tests)
    names = comparators(fit)
    assert names[0] == "term_power" and "paper_power_com" in names and "fitted" not in names
    for ax, target in zip(fig.axes, TARGETS):
        lines = [ln for ln in ax.lines if ln.get_gid() == "fit-subject-line"]
        assert len(lines) == 10, "one line per subject"
        assert all(len(ln.get_xdata()) == 1 + len(names) for ln in lines)
        labels = [t.get_text() for t in ax.get_xticklabels()]
        assert labels[0] == "Fitted mix" and "Power only" in labels and "min Power+COM" in labels
        fitted_box = next(p for p in ax.patches if p.get_gid() == "fit-box-fitted")
        assert to_hex(fitted_box.get_edgecolor()) == FITTED_COLOR and fitted_box.get_linewidth() > 1.5
        power = next(p for p in ax.patches if p.get_gid() == "fit-box-term_power")
        assert to_hex(power.get_edgecolor()) == to_hex(DEFAULT_STYLES.style("power").color)
        assert next(p for p in ax.patches if p.get_gid() == "fit-box-paper_com").get_hatch()
        assert not power.get_hatch()
        rows = fit[fit["target"] == target].sort_values("subject")
        pts = next(c for c in ax.collections if c.get_gid() == "fit-points-fitted").get_offsets()
        np.testing.assert_allclose(pts[:, 1], rows["heldout_fitted"], atol=1e-12)
        sel = tests[(tests["target"] == target) & (tests["scheme"] == "target") & (tests["p_adj"] < 0.05)
                    & (tests["mean_diff"] < 0) & tests["comparator"].isin(names)]
        stars = [t for t in ax.texts if t.get_gid() == "fit-better"]
        assert len(stars) == len(sel) > 0
    trial = heldout_figure(fit, prefix="lotrial")
    pts = next(c for c in trial.axes[0].collections if c.get_gid() == "fit-points-fitted").get_offsets()
    np.testing.assert_allclose(pts[:, 1], fit[fit["target"] == "high"].sort_values("subject")["lotrial_fitted"])
    plain = heldout_figure(fit)
    assert not [t for ax in plain.axes for t in ax.texts if t.get_gid() == "fit-better"]


def test_comparator_names_of_fit_parquet_and_of_the_library():
    assert comparator_kind("term_torque_change") == ("single", "torque_change")
    assert comparator_kind("paper_power_com") == ("paper", "power+com")
    assert comparator_kind("single:power") == ("single", "power") and comparator_kind("paper:com") == ("paper", "com")
    assert comparator_kind("error") == ("paper", "error") and comparator_kind("com") == ("single", "com")
    assert comparator_label("paper:power") == "min Power" and comparator_label("term_jerk") == "Hand jerk only"
    labels = [t.get_text() for t in heldout_figure(fit_frame(subjects=3)).axes[0].get_xticklabels()]
    assert labels == ["Fitted mix", "Power only", "Final COM only", "Torque change only", "min Error", "min Power",
                      "min COM", "min Power+COM"]
    with pytest.raises(ReachlabError, match="prefix"):
        heldout_figure(fit_frame(subjects=2), prefix="loo")


def test_bad_fit_tables_are_named():
    fit = fit_frame(subjects=2)
    assert weight_terms(fit) == list(TERMS3)
    with pytest.raises(InputShapeError, match="at least 2 terms"):
        fit_weights_figure(fit.drop(columns=["w_com", "w_torque_change"]))
    with pytest.raises(InputShapeError, match=r"missing \['subject'\]"):
        fit_weights_figure(fit.drop(columns=["subject"]))
    with pytest.raises(InputShapeError, match=r"heldout_fitted"):
        heldout_figure(fit.drop(columns=["heldout_fitted"]))
    with pytest.raises(InputShapeError, match="truth/weights.csv"):
        fit_weights_figure(fit, truth=fit[["subject", "target", "w_power"]])
    with pytest.raises(ReachlabError, match="fit.parquet DataFrame"):
        fit_weights_figure(fit.to_dict())
