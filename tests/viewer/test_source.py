"""What a folder is: processed, simulations, comparison (or its workspace), fit; clear errors otherwise."""
from __future__ import annotations

import json

import pandas as pd
import pytest

from reachlab.errors import FileFormatError, ParameterError
from reachlab.viewer.source import Source, detect, study_clips


def test_kinds_of_folder(view_study, tmp_path):
    _, processed, sims = view_study
    assert detect(processed) == Source("processed", processed)
    assert detect(sims) == Source("simulations", sim_dir=sims)
    reports = tmp_path / "ws" / "reports"
    reports.mkdir(parents=True)
    (reports / "compare.json").write_text(json.dumps({"reference": str(processed), "sim_dir": str(sims),
                                                      "simulation": {"formulation": "constrained",
                                                                     "target_plane": "midsagittal"}}))
    want = Source("comparison", processed, sims, "constrained", "midsagittal")
    assert detect(reports) == want and detect(reports.parent) == want
    (tmp_path / "fit").mkdir()
    (tmp_path / "fit" / "fit.parquet").write_bytes(b"")
    assert detect(tmp_path / "fit", processed=processed, fit_file="fit.parquet").kind == "fit"
    with pytest.raises(ParameterError, match="--processed"):
        detect(tmp_path / "fit", fit_file="fit.parquet")


def test_bad_folders_are_named(tmp_path):
    with pytest.raises(ParameterError, match="no such file"):
        detect(tmp_path / "nowhere")
    with pytest.raises(ParameterError, match=r"trials\.parquet"):
        detect(tmp_path)
    (tmp_path / "compare.json").write_text("{not json")
    with pytest.raises(FileFormatError, match="compare.json"):
        detect(tmp_path)


def test_a_fit_shows_its_weights_with_the_mean_reach(view_study):
    _, processed, _ = view_study
    fit = pd.DataFrame({"subject": ["S01"], "target": ["middle"], "w_power": [0.25], "w_com": [2.0]})
    clips = study_clips(Source("fit", processed), fit_table=fit)
    mean = next(c for c in clips if c.info["kind"] == "mean" and c.info["subject"] == "S01")
    assert mean.info["warnings"] == "fitted weights: power 0.25, com 2"
    assert all(c.info["warnings"] == "" for c in clips if c is not mean)
