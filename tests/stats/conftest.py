"""Shared fixtures for the statistics tests."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest


@pytest.fixture
def paper_sim() -> pd.DataFrame:
    """The paper's simulated Table 3/4 values shaped like a simulation metrics.csv."""
    from reachlab.stats import load_paper_simulations

    p = load_paper_simulations()
    p = p[p["table"].isin([3, 4])]
    wide = p.pivot(index=["target", "cost"], columns="metric", values="value").reset_index()
    wide.columns.name = None
    wide["formulation"] = "paper"
    wide["converged"] = True
    wide["iterations"] = 10
    wide["final_error_mm"] = 1.5
    wide["total_power_sq_J2"] = 100.0
    wide["final_com_sq_m2"] = 0.01
    wide["cpu_s"] = 3600.0
    wide["message"] = "ok"
    return wide


@pytest.fixture
def subject_dir(tmp_path):
    """An ingest output directory with subject_means.parquet (5 subjects × 3 targets)."""
    rng = np.random.default_rng(7)
    rows = []
    for target, shift in (("high", 0.0), ("middle", 10.0), ("low", 20.0)):
        for s in range(5):
            rows.append(dict(subject=f"S{s:02d}", target=target, n_trials=3,
                             com_ap_mm=50 + shift + rng.normal(0, 15), com_ml_mm=rng.normal(0, 5),
                             total_energy_J=30 + shift + rng.normal(0, 8)))
    df = pd.DataFrame(rows)
    df.to_parquet(tmp_path / "subject_means.parquet", index=False)
    return tmp_path, df
