"""reachlab.ingest.layout: the processed folder — its check before use, reach vs static trials."""
from __future__ import annotations

import shutil

import pytest

from reachlab.errors import FileFormatError
from reachlab.ingest.layout import TRAJECTORY_DIR, TRIALS_FILE, check_processed, load_trials, reaches


@pytest.fixture
def processed(small_study, tmp_path):
    dst = tmp_path / "processed"
    shutil.copytree(small_study[1], dst)
    return dst


def test_a_complete_folder_passes(processed):
    assert check_processed(processed) == int(load_trials(processed)["ok"].sum()) == 9


def test_a_missing_or_unreadable_trajectory_names_it_and_counts(processed):
    files = sorted((processed / TRAJECTORY_DIR).glob("*.parquet"))
    files[0].unlink()
    files[1].write_bytes(b"not parquet")
    with pytest.raises(FileFormatError, match=rf"{files[0].name}: trajectory of ok trial {files[0].stem} is "
                                              r"missing \(2 of 9 trajectories affected\).*reachlab ingest --force"):
        check_processed(processed)


def test_a_folder_without_the_tables(tmp_path):
    with pytest.raises(FileFormatError, match=rf"{TRIALS_FILE}: expected an ingest output directory"):
        check_processed(tmp_path)


def test_static_trials_are_not_reaches(processed):
    trials = load_trials(processed)
    assert reaches(trials).all()
    trials.loc[0, "movement"] = "none"
    assert reaches(trials).tolist() == [False] + [True] * (len(trials) - 1)
    trials.loc[1, "movement"] = "other"      # gait, running, a task without a reach: no reach metrics either
    assert reaches(trials).tolist() == [False, False] + [True] * (len(trials) - 2)


def test_target_summary_every_stored_column_by_hand():
    """mean, sd (ddof 1), sem = sd/√n and n of known subject means, NaN means left out of n; one subject: no sd."""
    import math

    import numpy as np
    import pandas as pd

    from reachlab.ingest.layout import target_summary
    from reachlab.vocabulary import METRIC_NAMES

    m = METRIC_NAMES[0]
    rows = [{"subject": s, "target": "high", **dict.fromkeys(METRIC_NAMES, v)} for s, v in
            (("S1", 1.0), ("S2", 2.0), ("S3", 4.0), ("S4", float("nan")))]
    rows.append({"subject": "S1", "target": "low", **dict.fromkeys(METRIC_NAMES, 7.0)})
    out = target_summary(pd.DataFrame(rows)).set_index(["target", "metric"])
    high = out.loc[("high", m)]
    sd = math.sqrt(((1 - 7 / 3) ** 2 + (2 - 7 / 3) ** 2 + (4 - 7 / 3) ** 2) / 2)
    assert high["n"] == 3 and high["mean"] == pytest.approx(7 / 3, rel=1e-15)
    assert high["sd"] == pytest.approx(sd, rel=1e-14) and high["sem"] == pytest.approx(sd / math.sqrt(3), rel=1e-14)
    low = out.loc[("low", m)]
    assert low["n"] == 1 and low["mean"] == 7.0 and np.isnan(low["sd"]) and np.isnan(low["sem"])
    assert list(out.index.get_level_values("target").unique()) == ["high", "low"]   # the paper's order
