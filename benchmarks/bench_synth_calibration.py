"""Benchmark: the default synthetic cohort's between-subject variability against the paper's experiment.

Synthesises the cohort's *true* motions (no files: :func:`reachlab.synth.calibration.truth_metrics`),
computes Table 3 COM AP/ML and Table 4 total energy per trial with reachlab's own inverse dynamics
and movement metrics, averages each subject's trials and prints, per target, the paper's mean ± SEM
(n = 15) next to the cohort's, with the aim's two checks: |mean − paper mean| ≤ paper SEM and
SEM ratio (cohort / paper) within [1/1.5, 1.5].  Also the true movement time (paper: 0.56, 0.575,
0.68 s) and the wall time.

Usage: ``python benchmarks/bench_synth_calibration.py [--subjects 15] [--seed 0] [--trials 3]``
"""
from __future__ import annotations

import argparse
import time

from reachlab.stats.reference import load_reference
from reachlab.synth.calibration import CALIBRATED_METRICS, cohort_summary, truth_metrics

SEM_FACTOR = 1.5


def comparison(summary, paper):
    """Rows (target, metric, paper mean, paper SEM, cohort mean, cohort SEM, mean ok, SEM ratio, ok)."""
    ref = paper.set_index(["target", "metric"])
    rows = []
    for r in summary.itertuples(index=False):
        if r.metric not in CALIBRATED_METRICS:
            rows.append((r.target, r.metric, None, None, r.mean, r.sem, None, None, None))
            continue
        p = ref.loc[(r.target, r.metric)]
        ratio = r.sem / p["sem"]
        ok = abs(r.mean - p["mean"]) <= p["sem"] and 1 / SEM_FACTOR <= ratio <= SEM_FACTOR
        rows.append((r.target, r.metric, p["mean"], p["sem"], r.mean, r.sem, abs(r.mean - p["mean"]) / p["sem"],
                     ratio, ok))
    return rows


def main(subjects: int = 15, seed: int = 0, trials: int = 3) -> None:
    t0 = time.perf_counter()
    summary = cohort_summary(truth_metrics(subjects=subjects, seed=seed, trials=trials))
    wall = time.perf_counter() - t0
    rows = comparison(summary, load_reference("paper", metrics=list(CALIBRATED_METRICS)))
    print(f"synthetic cohort truth: {subjects} subjects × {trials} trials, seed {seed} ({wall:.1f} s)")
    print(f"{'target':7s} {'metric':16s} {'paper mean±SEM':>18s} {'cohort mean±SEM':>18s} "
          f"{'|Δmean|/SEM':>11s} {'SEM ratio':>9s}  aim")
    for target, metric, pm, ps, cm, cs, dm, ratio, ok in rows:
        paper = f"{pm:8.2f} ± {ps:6.2f}" if pm is not None else f"{'':18s}"
        extra = f"{dm:11.2f} {ratio:9.2f}  {'ok' if ok else 'MISS'}" if ok is not None else ""
        print(f"{target:7s} {metric:16s} {paper:>18s} {cm:8.3f} ± {cs:6.3f}  {extra}")
    n_ok = sum(1 for r in rows if r[-1])
    print(f"aim met in {n_ok} of {sum(1 for r in rows if r[-1] is not None)} cells")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--subjects", type=int, default=15)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--trials", type=int, default=3)
    main(**vars(ap.parse_args()))
