"""Benchmark: ``reachlab fit`` on the 15-subject ground-truth cohort with 2 local workers.

Writes ``synth --from-weights power=0.6,com=0.4 --weight-sd 0.1`` (terms power, com, jerk; one
trial per target by default; the paper's 11 sensors, so cervical and wrist angles are unmeasured
and left out of the discrepancy; ``--optional-sensors`` straps head and hands too), ingests it
(synth and ingest on the same 2 workers), fits every subject × target (``--jobs 2``, each run into
a fresh directory so nothing is reused) and prints the wall time (aim ≤ 10 min) and the recovery
error: L1 distance on the simplex between fitted and true weights, mean and max per subject.

    python benchmarks/bench_fit_cohort.py [--subjects 15] [--trials 1] [--targets high,middle,low]
        [--method hypergradient] [--max-inner 24] [--noise] [--cross-validation] [--optional-sensors]
        [--inner-solver newton|slsqp] [--against CHECKOUT]

``--against CHECKOUT``: first run the same benchmark of another checkout (e.g. ``/work/main``: its
own ``benchmarks/bench_fit_cohort.py`` with its code on the path), then this one, and print both
side by side — before/after in one run.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from reachlab.ingest.batch import ingest
from reachlab.settings import FitSettings
from reachlab.study.fit_subjects import run_fit, weight_column
from reachlab.synth import WEIGHTS_FILE, read_weights, synth_cohort

TERMS = ("power", "com", "jerk")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--subjects", type=int, default=15)
    ap.add_argument("--trials", type=int, default=1)
    ap.add_argument("--targets", default="high,middle,low")
    ap.add_argument("--method", default="hypergradient", choices=("simplex", "hypergradient"))
    ap.add_argument("--max-inner", type=int, default=24)
    ap.add_argument("--noise", action="store_true")
    ap.add_argument("--cross-validation", action="store_true")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--optional-sensors", action="store_true",
                    help="record with head and hand sensors too (default: the paper's 11 sensors, cervical and "
                         "wrist angles unmeasured and left out of the discrepancy)")
    ap.add_argument("--inner-solver", default="newton", choices=("newton", "slsqp"))
    ap.add_argument("--against", type=Path, default=None, help="another checkout to run first (before/after)")
    argv = sys.argv[1:]
    a = ap.parse_args(argv)
    before = _against(a.against, argv) if a.against is not None else None
    targets = tuple(a.targets.split(","))
    settings = FitSettings(terms=TERMS, method=a.method, max_inner_solves=a.max_inner,
                           cross_validation=a.cross_validation, inner_solver=a.inner_solver)
    with tempfile.TemporaryDirectory() as d:
        root = Path(d)
        t0 = time.perf_counter()
        synth_cohort(root / "raw", subjects=a.subjects, seed=0, trials=a.trials, targets=targets,
                     weights={"power": 0.6, "com": 0.4}, weight_sd=0.1, terms=TERMS, noise=a.noise,
                     optional_sensors=a.optional_sensors, jobs=a.jobs)
        ingest(root / "raw", root / "processed", jobs=a.jobs)
        t1 = time.perf_counter()
        result = run_fit(root / "processed", root / "raw" / "subjects.csv", terms=TERMS, targets=list(targets),
                         out_dir=root / "fit", settings=settings, jobs=a.jobs)
        t2 = time.perf_counter()
        truth = read_weights(root / "raw" / WEIGHTS_FILE)
    if before is not None:
        print(f"=== against {a.against} (before) ===\n{before}=== this checkout (after, inner solver "
              f"{a.inner_solver}) ===")
    ok = result.table[result.table["error"] == ""].merge(truth, on=["subject", "target"], suffixes=("", "_true"))
    ok["l1"] = sum((ok[weight_column(t)] - ok[f"{weight_column(t)}_true"]).abs() for t in TERMS)
    per_subject = ok.groupby("subject")["l1"].mean()
    print(f"{a.subjects} subjects × {len(targets)} targets × {a.trials} trial(s), terms {', '.join(TERMS)}, "
          f"{a.method} (≤ {a.max_inner} inner solves), noise {'on' if a.noise else 'off'}, jobs {a.jobs}")
    print(f"synth + ingest {t1 - t0:7.1f} s;  fit {t2 - t1:7.1f} s wall ({result.computed} units, "
          f"{len(result.failed)} failed; aim ≤ 600 s)")
    print(f"recovery L1 on the simplex: mean {ok['l1'].mean():.4f}, max {ok['l1'].max():.4f} over "
          f"{len(ok)} subject × target; per subject mean {per_subject.mean():.4f}, max {per_subject.max():.4f} "
          f"(issue bounds 0.05 noise-free, 0.15 noisy)")
    print(f"converged {int(ok['converged'].fillna(False).sum())}/{len(ok)}")
    for r in result.failed.itertuples(index=False):
        print(f"FAILED {r.subject} {r.target}: {r.error}")


def _against(checkout: Path, argv: list[str]) -> str:
    """The output of ``checkout``'s own cohort benchmark with the same arguments (less ours), its code on the path."""
    skip, args = False, []
    for arg in argv:
        if skip:
            skip = False
            continue
        if arg in ("--against", "--inner-solver"):
            skip = True
            continue
        if not arg.startswith(("--against=", "--inner-solver=")):
            args.append(arg)
    env = {**os.environ, "PYTHONPATH": str(checkout)}
    run = subprocess.run([sys.executable, str(checkout / "benchmarks" / "bench_fit_cohort.py"), *args], env=env,
                         capture_output=True, text=True, check=False)
    return run.stdout + (f"(exit {run.returncode}) {run.stderr[-2000:]}" if run.returncode else "")


if __name__ == "__main__":
    main()
