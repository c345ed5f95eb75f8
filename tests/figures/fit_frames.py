"""Small synthetic ``reachlab fit`` outputs in the fit.parquet schema (``reachlab.study.fit_subjects.fit_columns``),
drawn from a seeded Generator, for the fit-figure and fit-report tests (never by running a fit); the
tables come from the real builders (``reachlab.study.fit_tables``)."""
from __future__ import annotations

import numpy as np
import pandas as pd

from reachlab.study.fit_subjects import fit_columns
from reachlab.study.fit_tables import fit_tables
from reachlab.study.fit_units import comparators
from reachlab.vocabulary import TARGETS

TERMS3 = ("power", "com", "torque_change")


def fit_frame(*, terms=TERMS3, subjects: int = 5, seed: int = 0, ci: bool = True, fitted_gain: float = 0.6):
    """One row per subject × target with exactly the columns of ``fit_columns(terms)``: weights on the
    simplex, bootstrap bounds (NaN unless ``ci``), discrepancies; the fitted mix's held-out
    discrepancy is ``fitted_gain`` × the best comparator's (both schemes)."""
    rng = np.random.default_rng(seed)
    comps = list(comparators(terms))
    rows = []
    for k in range(subjects):
        for target in TARGETS:
            w = rng.dirichlet(np.arange(len(terms), 0, -1) + 1.0)
            half = rng.uniform(0.02, 0.08, len(terms))
            row = {"subject": f"S{k + 1:02d}", "target": target, "n_trials": 3}
            for t, v, h in zip(terms, w, half):
                row[f"w_{t}"] = v
                row[f"w_{t}_lo"] = max(0.0, v - h) if ci else np.nan
                row[f"w_{t}_hi"] = min(1.0, v + h) if ci else np.nan
            row.update(n_bootstrap=20 if ci else 0, discrepancy=rng.uniform(0.05, 0.15))
            for prefix in ("heldout", "lotrial"):
                held = rng.uniform(0.2, 0.5, len(comps))
                row[f"{prefix}_fitted"] = fitted_gain * held.min()
                row.update({f"{prefix}_{c}": v for c, v in zip(comps, held)})
            row.update(converged=True, kkt_residual=rng.uniform(0.0, 0.05), best_single=held.min(), d_ratio=1.0,
                       quality="", method="hypergradient", n_inner=int(rng.integers(5, 30)), error="")
            rows.append(row)
    df = pd.DataFrame(rows)
    assert sorted(df.columns) == sorted(fit_columns(terms)), "the fit.parquet schema"
    return df[fit_columns(terms)]


def truth_frame(fit: pd.DataFrame, weights: dict) -> pd.DataFrame:
    """``truth/weights.csv`` of the fit's subjects and targets: the same ``weights`` for everyone."""
    out = fit[["subject", "target"]].copy()
    for t, v in weights.items():
        out[f"w_{t}"] = v
    return out


def tables(fit: pd.DataFrame, terms=TERMS3, *, alpha: float = 0.05) -> dict[str, pd.DataFrame]:
    """``fit_weights``, ``fit_summary`` and ``fit_heldout`` as ``reachlab fit`` builds them."""
    return fit_tables(fit, terms, alpha=alpha, correction="holm")
