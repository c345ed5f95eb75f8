"""reachlab.stats.ground: the per-target force-plate summary of a trials table."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachlab.errors import ParameterError
from reachlab.stats.ground import ALL, force_plate_summary, summary_columns
from reachlab.vocabulary import FORCE_PLATE_METRICS

NAN = math.nan


def _trials():
    """Six trials: low has plates on two, middle on one, high on none; one failed trial with values."""
    rows = [("low", 2.0, 0.9, 10.0, True), ("low", 4.0, 0.7, 30.0, True), ("middle", 3.0, 0.8, 20.0, True),
            ("middle", NAN, NAN, NAN, True), ("high", NAN, NAN, NAN, True), ("high", 99.0, 0.1, 999.0, False)]
    df = pd.DataFrame(rows, columns=["target", *FORCE_PLATE_METRICS, "ok"])
    df["subject"] = "S01"
    return df


def test_summary_per_target_and_overall():
    out = force_plate_summary(_trials())
    assert list(out.columns) == summary_columns()
    assert list(out["target"]) == ["middle", "low", ALL]   # the paper's order; high has no plates
    low = out.set_index("target").loc["low"]
    assert low["n_trials"] == 2
    assert low["ankle_moment_rmse_Nm_mean"] == pytest.approx(3.0)
    assert low["ankle_moment_rmse_Nm_sd"] == pytest.approx(np.sqrt(2.0))   # sample SD of (2, 4)
    assert low["cop_com_rmse_mm_mean"] == pytest.approx(20.0)
    mid = out.set_index("target").loc["middle"]
    assert mid["n_trials"] == 1 and mid["ankle_moment_r_mean"] == pytest.approx(0.8)
    assert math.isnan(mid["ankle_moment_r_sd"])
    every = out.set_index("target").loc[ALL]
    assert every["n_trials"] == 3   # the failed trial is left out
    assert every["cop_com_rmse_mm_mean"] == pytest.approx(20.0) and every["cop_com_rmse_mm_sd"] == pytest.approx(10.0)
    assert "COP" in out.attrs["caption"]


def test_no_plates_gives_an_empty_table():
    df = _trials()
    df[list(FORCE_PLATE_METRICS)] = NAN
    out = force_plate_summary(df)
    assert out.empty and list(out.columns) == summary_columns()


def test_missing_columns_are_named():
    with pytest.raises(ParameterError, match=r"expected columns \['cop_com_rmse_mm'\]"):
        force_plate_summary(_trials().drop(columns="cop_com_rmse_mm"))


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["high", "middle", "low"]), st.floats(0, 50), st.floats(-1, 1),
                          st.floats(0, 300)), min_size=1, max_size=20))
def test_overall_row_pools_the_targets(rows):
    """The 'all' row is the mean/SD over every trial with plates; per-target counts add up to it."""
    df = pd.DataFrame(rows, columns=["target", *FORCE_PLATE_METRICS])
    out = force_plate_summary(df).set_index("target")
    assert out.loc[ALL, "n_trials"] == len(df) == out.drop(index=ALL)["n_trials"].sum()
    for m in FORCE_PLATE_METRICS:
        assert out.loc[ALL, f"{m}_mean"] == pytest.approx(df[m].mean(), abs=1e-9)
        for t, g in df.groupby("target"):
            assert out.loc[t, f"{m}_mean"] == pytest.approx(g[m].mean(), abs=1e-9)
