"""Benchmark: ground-truth recovery of ``reachlab fit`` (issue 23 acceptance), the fit unit only.

15 subjects × 3 targets × 1 trial, terms power, com, jerk, two cohort mixes the tests do not use
(``power=0.4,com=0.6`` and ``power=0.3,com=0.5,jerk=0.2``, ``--weight-sd 0.1``, seed 11),
noise-free and noisy; each synthesised, ingested and fitted (``cross_validation = false``,
``--jobs``) into a fresh folder.  Prints per configuration, side by side: mean and worst L1 on
the simplex against ``truth/weights.csv``, the units worse than 0.15 and how many of them are
flagged (not converged), all flagged units, the inner solves per unit and the wall time.
Bounds (issue 23): mean L1 ≤ 0.03 noise-free, ≤ 0.06 noisy; worst ≤ 0.15 noise-free, and every
unit worse than that flagged.

    python benchmarks/bench_fit_recovery.py [--subjects 15] [--jobs 2] [--noise both|on|off]
        [--mixes "power=0.4,com=0.6;power=0.3,com=0.5,jerk=0.2"] [--starts 3] [--duration measured]
"""
from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from reachlab.ingest.batch import ingest
from reachlab.settings import FitSettings
from reachlab.study.fit_subjects import run_fit, weight_column
from reachlab.synth import WEIGHTS_FILE, parse_weights, read_weights, synth_cohort

TERMS = ("power", "com", "jerk")
MIXES = "power=0.4,com=0.6;power=0.3,com=0.5,jerk=0.2"
WORST = 0.15


def run(mix: dict, noise: bool, a) -> dict:
    settings = FitSettings(terms=TERMS, cross_validation=False, outer_starts=a.starts, duration=a.duration)
    with tempfile.TemporaryDirectory() as d:
        root = Path(d)
        synth_cohort(root / "raw", subjects=a.subjects, seed=11, trials=1, weights=mix, weight_sd=0.1, terms=TERMS,
                     noise=noise, jobs=a.jobs)
        ingest(root / "raw", root / "processed", jobs=a.jobs)
        t0 = time.perf_counter()
        result = run_fit(root / "processed", root / "raw" / "subjects.csv", terms=TERMS, out_dir=root / "fit",
                         settings=settings, jobs=a.jobs)
        seconds = time.perf_counter() - t0
        truth = read_weights(root / "raw" / WEIGHTS_FILE)
    ok = result.table[result.table["error"] == ""].merge(truth, on=["subject", "target"], suffixes=("", "_true"))
    ok["l1"] = sum((ok[weight_column(t)] - ok[f"{weight_column(t)}_true"]).abs() for t in TERMS)
    flagged = ~ok["converged"].fillna(False).astype(bool)
    bad = ok["l1"] > WORST
    return {"mix": ",".join(f"{k}={v:g}" for k, v in mix.items() if v), "noise": "noisy" if noise else "noise-free",
            "n": len(ok), "mean": ok["l1"].mean(), "max": ok["l1"].max(), "bad": int(bad.sum()),
            "bad_flagged": int((bad & flagged).sum()), "flagged": int(flagged.sum()),
            "inner": ok["n_inner"].mean(), "seconds": seconds, "failed": len(result.failed),
            "rows": ok.loc[flagged | bad, ["subject", "target", "l1", "discrepancy", "kkt_residual", "quality"]]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--subjects", type=int, default=15)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--noise", default="both", choices=("both", "on", "off"))
    ap.add_argument("--mixes", default=MIXES)
    ap.add_argument("--starts", type=int, default=FitSettings.outer_starts)
    ap.add_argument("--duration", default=FitSettings.duration, choices=("measured", "window"))
    a = ap.parse_args()
    noises = {"both": (False, True), "on": (True,), "off": (False,)}[a.noise]
    results = []
    for text in a.mixes.split(";"):
        for noise in noises:
            results.append(run(parse_weights(text), noise, a))
            report(results[-1:], a)  # each configuration as it finishes (a run cut short still reports)
    report(results, a)


def report(results, a) -> None:
    print(f"\n{a.subjects} subjects × 3 targets × 1 trial, terms {', '.join(TERMS)}, starts {a.starts}, duration "
          f"{a.duration}, jobs {a.jobs} (bounds: mean ≤ 0.03 noise-free, ≤ 0.06 noisy; worst ≤ {WORST} noise-free)")
    print(f"{'mix':32s} {'data':10s} {'units':>5s} {'mean L1':>8s} {'max L1':>7s} {'>0.15':>6s} {'flagged':>8s} "
          f"{'all flagged':>11s} {'inner/unit':>10s} {'fit s':>7s}")
    for r in results:
        print(f"{r['mix']:32s} {r['noise']:10s} {r['n']:5d} {r['mean']:8.4f} {r['max']:7.4f} {r['bad']:6d} "
              f"{r['flagged']:8d} {str(r['bad'] == r['bad_flagged']):>11s} {r['inner']:10.1f} {r['seconds']:7.1f}")
    for r in results:
        for row in r["rows"].itertuples(index=False):
            print(f"  {r['mix']} {r['noise']} {row.subject} {row.target}: L1 {row.l1:.3f}, D {row.discrepancy:.4f}, "
                  f"kkt {row.kkt_residual:.3g} — {row.quality or 'converged'}", flush=True)


if __name__ == "__main__":
    main()
