"""Personalised comparison: every subject simulated with their own anthropometrics and compared
with their own trials.

Per target × cost × metric, a paired two-sided t-test across subjects of observed (the subject's
mean over trials) against simulated (the subject's own simulation); per subject × target × cost,
the RMSE of each simulated curve against the subject's mean curve.

Units
-----
Metrics in the units their names carry; curve RMSE in each curve's SI unit.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from reachlab.body.anthropometry import Subject
from reachlab.body.model import build_body
from reachlab.body.targets import target_position
from reachlab.errors import ParameterError
from reachlab.ingest import load_subject_means
from reachlab.io.subjects import read_subjects
from reachlab.settings import SimulationSettings
from reachlab.simulation.runner import read_run_trajectory, succeeded
from reachlab.stats import adjust_pvalues, compare_curves, paired_ttest, write_table
from reachlab.stats.tables import synthetic_reference
from reachlab.study.compare import AGREEMENT_QUANTITIES, experimental_trials_by_subject, strategies
from reachlab.study.sweep import run_sweep, subject_postures, sweep_specs
from reachlab.study.workspace import REPORTS_DIR, SIMULATIONS_DIR, TABLES_DIR
from reachlab.trajectory.curves import experiment_summary, simulation_curve
from reachlab.vocabulary import PAPER_METRICS, TARGETS


def paired_table(sweep: pd.DataFrame, subject_means: pd.DataFrame, /, *, metrics=PAPER_METRICS, alpha: float = 0.05,
                 correction: str = "none") -> pd.DataFrame:
    """Paired tests of each subject's simulation against their own mean (see module docstring)."""
    sims = sweep[succeeded(sweep)].copy()
    if "start" in sims:  # each subject's start-0 solution (the paper's start)
        sims = sims[sims["start"] == 0]
    sims["subject"] = sims["subject"].astype(str)
    obs = subject_means.assign(subject=subject_means["subject"].astype(str))
    rows = []
    for (target, cost), group in sims.groupby(["target", "cost"], sort=False):
        merged = group.merge(obs[obs["target"] == target], on=["subject", "target"], suffixes=("_sim", "_obs"))
        for m in metrics:
            if len(merged) < 2:
                continue
            res = paired_ttest(merged[f"{m}_obs"], merged[f"{m}_sim"], alpha=alpha)
            rows.append({"target": target, "cost": cost, "metric": m, "n": res.n,
                         "mean_observed": float(merged[f"{m}_obs"].mean()),
                         "mean_simulated": float(merged[f"{m}_sim"].mean()), "mean_diff": res.mean_diff,
                         "ci_low": res.ci_low, "ci_high": res.ci_high, "t": res.t, "df": res.df, "p": res.p,
                         "d_z": res.d})
    if not rows:
        raise ParameterError("personalised: no subject has both simulations and ingested trials "
                             "(check that subject ids in subjects.csv match the trials)")
    out = pd.DataFrame(rows)
    out["p_adj"] = np.nan
    for metric, idx in out.groupby("metric").groups.items():
        out.loc[idx, "p_adj"] = adjust_pvalues(out.loc[idx, "p"].to_numpy(), method=correction)
    out["marker"] = np.where(out["p_adj"] < alpha, "*", "ns")
    out.attrs["caption"] = ("Personalised comparison: paired t-tests across subjects of observed (subject mean) "
                            "vs simulated (subject's own body); d_z = mean difference / SD of differences.")
    return out


def curve_table(sweep: pd.DataFrame, sim_dir, processed_dir, /, *, curves=None, n_points: int = 101,
                plane: str = "protocol") -> pd.DataFrame:
    """Per subject × target × cost × curve: RMSE (SI) and NRMSE against the subject's mean curve."""
    curves = curves or AGREEMENT_QUANTITIES
    trials = experimental_trials_by_subject(processed_dir)
    rows = []
    start0 = sweep["start"] == 0 if "start" in sweep else True
    for rec in sweep[succeeded(sweep) & (sweep["trajectory"] != "") & start0].itertuples(index=False):
        own = trials.get((str(rec.subject), rec.target), [])
        if not own:
            continue
        body = build_body(Subject(rec.mass_kg, rec.height_m, rec.sex))
        tpos = target_position(body, rec.target, plane=plane)
        df = read_run_trajectory(Path(sim_dir) / rec.trajectory)
        exp = {n: experiment_summary(own, n, n_points=n_points, target_position=tpos) for n in curves}
        got = compare_curves({n: simulation_curve(df, n, target_position=tpos) for n in curves},
                             {n: (s.pct, s.mean) for n, s in exp.items()}, n_points=n_points)
        rows.append(got.assign(subject=str(rec.subject), target=rec.target, cost=rec.cost))
    if not rows:
        return pd.DataFrame(columns=["subject", "target", "cost", "curve", "rmse", "nrmse", "r"])
    out = pd.concat(rows, ignore_index=True)[["subject", "target", "cost", "curve", "rmse", "nrmse", "r"]]
    out.attrs["caption"] = "Personalised curve agreement: each subject's simulation vs that subject's mean curve."
    return out


def run_personalised(subjects_csv, processed_dir, /, *, costs=(), out_dir=REPORTS_DIR, sim_dir=None, jobs=1,
                     scheduler=None, settings=None, alpha=0.05, correction="none",
                     progress=None) -> dict[str, pd.DataFrame]:
    """Simulate every subject (paper strategies + ``costs``) with the one ``settings``, test, write the tables.

    Each subject starts from their own mean measured onset posture when
    ``settings.initial_posture`` is ``auto`` (see :func:`reachlab.study.sweep.subject_postures`).
    """
    settings = settings or SimulationSettings()
    out_dir = Path(out_dir)
    sim_dir = Path(sim_dir) if sim_dir is not None else out_dir / SIMULATIONS_DIR
    subjects = read_subjects(subjects_csv)
    specs = sweep_specs(subjects, TARGETS, strategies(costs), settings=settings,
                        postures=subject_postures(settings.initial_posture, processed_dir))
    sweep = run_sweep(specs, sim_dir, jobs=jobs, scheduler=scheduler, keep_trajectory=True, progress=progress)
    tables = {"personalised": paired_table(sweep, load_subject_means(processed_dir), alpha=alpha,
                                           correction=correction),
              "personalised_curves": curve_table(sweep, sim_dir, processed_dir, plane=settings.target_plane)}
    synthetic = synthetic_reference(processed_dir)
    for name, df in tables.items():
        write_table(df, out_dir / TABLES_DIR, name, caption=df.attrs.get("caption"), synthetic=synthetic)
    return tables
