"""reachlab.figures.output: Figures 2–6 drawn and saved (files not blank, legends, one layout per save)."""
from __future__ import annotations

import dataclasses

import matplotlib.image as mpimg
import numpy as np
import pytest
from PIL import Image
from pypdf import PdfReader

from reachlab.errors import ReachlabError
from reachlab.figures import (
    FIGURES,
    StudyCurves,
    draw_figure,
    figure5,
    legend_labels,
    make_all_figures,
    posture_points,
    save_figure,
)
from reachlab.stats.textfmt import SYNTHETIC_NOTE
from tests.figures.synthetic import PLUGIN


def test_make_all_figures_writes_nonblank_pdf_and_png(tmp_path, study):
    paths = make_all_figures(study, tmp_path / "figs", dpi=50)
    assert set(paths) == {"figure2", "figure3", "figure4", "figure5", "figure6"}
    for name, files in paths.items():
        assert set(files) == {"pdf", "png"}
        pdf = files["pdf"].read_bytes()
        assert pdf.startswith(b"%PDF") and len(pdf) > 5000, name
        img = mpimg.imread(files["png"])
        assert img.ndim == 3 and img.shape[0] > 200 and img.shape[1] > 200, name
        assert float(img[..., :3].std()) > 0.05, f"{name}.png looks blank"
    leftovers = [p.name for p in (tmp_path / "figs").iterdir() if p.name.startswith(".")]
    assert leftovers == [], "temporary files left behind"


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_plugin_and_builtins_in_every_legend(study, name):
    labels = legend_labels(draw_figure(name, study))
    assert PLUGIN in labels
    assert {"min Error", "min Power", "min COM", "min Power+COM"} <= set(labels)
    assert any(lb.startswith("Experiment") for lb in labels)
    # the minimum-jerk reference has hand data only: in the hand figures, not in COM/posture/power ones
    assert ("min Jerk" in labels) == (name in ("figure2", "figure3"))


def test_figures_without_experiment_and_with_given_posture(study):
    sims = {k: v for k, v in study.simulations.items() if k[0] == "low"}
    pts = posture_points(study.simulation("low", "com"))
    only = StudyCurves(experiment={}, simulations=sims, observed_posture={"low": pts})
    labels = legend_labels(figure5(only))
    assert "Experiment (observed mean posture)" in labels and PLUGIN in labels
    for name in FIGURES:
        assert legend_labels(draw_figure(name, only))


def test_save_figure_lays_out_once_and_restores_engine(tmp_path, study):
    fig = draw_figure("figure6", study)
    engine = fig.get_layout_engine()
    paths = save_figure(fig, tmp_path, "f6", dpi=40)
    assert set(paths) == {"pdf", "png"} and all(p.stat().st_size > 1000 for p in paths.values())
    assert fig.get_layout_engine() is engine, "the caller's layout engine is put back"
    before = [ax.get_position().bounds for ax in fig.axes]
    save_figure(fig, tmp_path, "f6b", formats=("png",), dpi=40)
    np.testing.assert_allclose([ax.get_position().bounds for ax in fig.axes], before, atol=0.02)


def _pdf_info(path) -> dict:
    return dict(PdfReader(path).metadata or {})


def test_synthetic_study_files_say_so_in_metadata(tmp_path, study):
    """A synthetic study's PNG/PDF/SVG files carry the statement; a real study's carry none of it."""
    fake = dataclasses.replace(study, synthetic=True)
    for label, st in (("synthetic", fake), ("real", study)):
        fig = draw_figure("figure6", st)
        paths = save_figure(fig, tmp_path / label, "figure6", formats=("pdf", "png", "svg"), dpi=40)
        png = Image.open(paths["png"]).text
        pdf = _pdf_info(paths["pdf"])
        svg = paths["svg"].read_text()
        assert png["Software"] == "reachlab" and pdf["/Title"] == "reachlab figure6"
        if label == "synthetic":
            assert png["Description"] == png["Comment"] == SYNTHETIC_NOTE
            assert pdf["/Subject"] == SYNTHETIC_NOTE and "synthetic data" in pdf["/Keywords"]
            assert SYNTHETIC_NOTE in svg and "SYNTHETIC DATA" in svg
        else:
            assert not {"Description", "Comment"} & set(png), png
            assert "/Subject" not in pdf and "/Keywords" not in pdf
            assert "SYNTHETIC" not in svg and "synthetic" not in svg.lower()


def test_save_figure_synthetic_override_and_make_all(tmp_path, study):
    fig = draw_figure("figure4", study)
    png = save_figure(fig, tmp_path, "forced", formats=("png",), dpi=30, synthetic=True)["png"]
    assert Image.open(png).text["Description"] == SYNTHETIC_NOTE  # metadata even without the label
    with pytest.raises(ReachlabError, match="synthetic"):
        save_figure(fig, tmp_path, "bad", formats=("png",), synthetic="yes")
    paths = make_all_figures(dataclasses.replace(study, synthetic=True), tmp_path / "all", formats=("png",), dpi=30)
    assert all(Image.open(p["png"]).text.get("Description") == SYNTHETIC_NOTE for p in paths.values())


def test_a_study_survives_pickling_and_workers_draw_the_same_figures(tmp_path, study):
    import pickle

    copy = pickle.loads(pickle.dumps(study))
    assert copy.targets == study.targets and copy.synthetic == study.synthetic
    assert set(copy.simulations) == set(study.simulations)
    with pytest.raises(TypeError):
        copy.experiment["high"] = []   # still read-only after the round trip
    one = make_all_figures(study, tmp_path / "one", dpi=40, formats=("png",))
    two = make_all_figures(copy, tmp_path / "two", dpi=40, formats=("png",), jobs=2)
    assert list(two) == list(one) == list(FIGURES)
    for name in FIGURES:
        assert two[name]["png"].read_bytes() == one[name]["png"].read_bytes(), name
