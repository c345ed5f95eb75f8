"""reachlab.study.fit_quality: a fit that knows when it failed (issue 23 item 4).

The reproduction case of the issue: ``synth --from-weights power=0.25,com=0.75 --weight-sd 0.05 --terms
power,com --no-noise``, 3 subjects, seed 5 (here the high target only).  Before multi-start and the
window-matched duration, S01 high returned w_power 0.002 against a true 0.210, flagged converged, with a
D of 0.096 against 0.026 and 0.007 for the other subjects at high.
"""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from reachlab.ingest.batch import ingest
from reachlab.settings import FitSettings
from reachlab.study.fit_quality import check_quality, failures
from reachlab.study.fit_subjects import run_fit
from reachlab.synth import WEIGHTS_FILE, read_weights, synth_cohort

TERMS = ("power", "com")


def _row(subject, target, d, **kw):
    row = {"subject": subject, "target": target, "w_power": 0.5, "w_com": 0.5, "discrepancy": d, "converged": True,
           "kkt_residual": 0.0, "best_single": np.nan, "heldout_fitted": np.nan, "d_ratio": np.nan, "quality": "",
           "error": ""}
    return row | kw


def _check(rows, ratio=3.0):
    df = pd.DataFrame(rows)
    df["converged"] = df["converged"].astype("boolean")
    return check_quality(df, quality_ratio=ratio)


def test_each_check_flags_and_names_its_reason():
    out = _check([_row("S01", "high", 0.02), _row("S02", "high", 0.03), _row("S03", "high", 0.025),
                  _row("S04", "high", 0.2),                                    # 8× the others at high
                  _row("S05", "high", 0.03, best_single=0.029),                # a single term does better
                  _row("S06", "high", 0.03, heldout_fitted=0.02),              # other targets' weights do better
                  _row("S07", "high", 0.03, heldout_fitted=0.0295),            # … by less than 5 %: fine
                  _row("S08", "high", 0.03, quality="search: budget reached", converged=False),
                  _row("S09", "high", np.nan, error="fit: no trials", converged=pd.NA)])
    q = dict(zip(out["subject"], out["quality"]))
    conv = dict(zip(out["subject"], out["converged"]))
    assert [s for s in q if q[s]] == ["S04", "S05", "S06", "S08"], q
    assert "median of the comparable units" in q["S04"] and "best single term" in q["S05"]
    assert "other targets' weights" in q["S06"] and q["S08"] == "search: budget reached"
    assert not any(conv[s] for s in ("S04", "S05", "S06", "S08")) and conv["S01"] and conv["S07"]
    assert out.loc[out["subject"] == "S04", "d_ratio"].item() == pytest.approx(0.2 / 0.03)
    assert pd.isna(conv["S09"]) and q["S09"] == ""
    assert list(failures(out)["subject"]) == ["S04", "S05", "S06", "S08"]


def test_the_ratio_is_within_the_target_not_the_subject():
    """The low target's D are several times the high target's for every subject: within a subject that would flag
    a correct fit; against the other subjects at the same target it does not."""
    rows = [_row(s, t, d) for s in ("S01", "S02", "S03") for t, d in (("high", 0.01), ("low", 0.045))]
    assert not _check(rows)["quality"].any()
    alone = _check([_row("S01", "high", 0.01), _row("S01", "middle", 0.012), _row("S01", "low", 0.05)])
    assert alone["quality"].tolist()[2].startswith("D 4.5×")  # fewer than two other subjects: within the subject


@pytest.fixture(scope="module")
def issue_cohort(tmp_path_factory):
    root = tmp_path_factory.mktemp("issue23")
    synth_cohort(root / "raw", subjects=3, seed=5, trials=1, targets=("high",), weights={"power": 0.25, "com": 0.75},
                 weight_sd=0.05, terms=TERMS, noise=False)
    ingest(root / "raw", root / "processed")
    return root, read_weights(root / "raw" / WEIGHTS_FILE)


def _fit(root, truth, name, **kw):
    res = run_fit(root / "processed", root / "raw" / "subjects.csv", terms=TERMS, out_dir=root / name,
                  settings=FitSettings(terms=TERMS, cross_validation=False, **kw), jobs=2)
    t = res.table.merge(truth, on=["subject", "target"], suffixes=("", "_true"))
    t["l1"] = sum((t[f"w_{k}"] - t[f"w_{k}_true"]).abs() for k in TERMS)
    return res, t.set_index("subject")


def test_issue_reproduction_is_found(issue_cohort):
    """Multi-start and the window-matched duration: S01 high recovered (true w_power 0.210) and converged."""
    root, truth = issue_cohort
    res, t = _fit(root, truth, "default")
    assert t.loc["S01", "l1"] <= 0.03 and bool(t.loc["S01", "converged"]), t[["w_power", "w_power_true", "quality"]]
    assert (t["l1"] <= 0.05).all() and t["converged"].all() and (t["kkt_residual"] <= FitSettings.hypergradient_tol).all()


def test_issue_reproduction_planted_failure_is_flagged(issue_cohort):
    """The pre-issue search (one start, the measured duration) lands S01 high near com alone: it must be flagged,
    with its reason on the result (what the terminal and the report list), never converged."""
    root, truth = issue_cohort
    res, t = _fit(root, truth, "single", outer_starts=1, duration="measured")
    s01 = t.loc["S01"]
    assert s01["l1"] > 0.15, "the planted failure no longer fails: choose another"
    assert not bool(s01["converged"]) and "median of the comparable units" in s01["quality"]
    assert list(res.flagged["subject"]) == ["S01"]
    assert (t.loc[t["l1"] > 0.15, "converged"] == False).all()  # noqa: E712
