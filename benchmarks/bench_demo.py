"""Benchmark: wall time of ``reachlab demo`` per stage (15 synthetic subjects, 2 jobs).

Same as running ``reachlab demo --workspace <tmp>``; prints each stage's time and the total.
Aim: ≤ 60 s on this 2-core machine.

``--against REV`` also runs the demo of git revision ``REV`` (checked out in a temporary worktree)
in the same run, alternating with this checkout for ``--rounds`` rounds, and prints both side by
side with the ratio new/old per stage (medians over the rounds).  Each demo runs in its own
subprocess, so the two never share imported code.

    python benchmarks/bench_demo.py                      # this checkout only
    python benchmarks/bench_demo.py --against 390edfe    # side by side with the main the issue measured
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CHILD = """
import json, sys, tempfile, time
sys.path.insert(0, sys.argv[1])
from reachlab.study.demo import run_demo
with tempfile.TemporaryDirectory() as d:
    t0 = time.perf_counter()
    res = run_demo(d, subjects=int(sys.argv[2]), seed=0, jobs=int(sys.argv[3]))
    total = time.perf_counter() - t0
print(json.dumps({**res.stage_s, "total (wall)": total}))
"""


def run_once(root: Path, subjects: int, jobs: int) -> dict:
    """Stage times (s) of one demo of the checkout at ``root``, in a fresh interpreter."""
    out = subprocess.run([sys.executable, "-c", CHILD, str(root), str(subjects), str(jobs)], check=True,
                         capture_output=True, text=True, cwd=tempfile.gettempdir())
    return json.loads(out.stdout.strip().splitlines()[-1])


def worktree(rev: str, where: Path) -> Path:
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(where), rev], check=True)
    return where


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("jobs", nargs="?", type=int, default=2)
    ap.add_argument("--subjects", type=int, default=15)
    ap.add_argument("--against", metavar="REV", help="git revision to run side by side")
    ap.add_argument("--rounds", type=int, default=1)
    a = ap.parse_args()
    runs: dict[str, list[dict]] = {"this checkout": []}
    with tempfile.TemporaryDirectory() as tmp:
        roots = {"this checkout": ROOT}
        if a.against:
            roots = {a.against: worktree(a.against, Path(tmp) / "old"), **roots}
            runs = {a.against: [], **runs}
        try:
            for _ in range(a.rounds):
                for name, root in roots.items():   # alternate, so machine noise hits both alike
                    runs[name].append(run_once(root, a.subjects, a.jobs))
        finally:
            if a.against:
                subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(roots[a.against])],
                               check=False)
    report(runs, a)


def report(runs: dict, a) -> None:
    names = list(runs)
    stages = list(dict.fromkeys(k for r in runs[names[-1]] for k in r))
    median = {n: {s: float(np.median([r[s] for r in runs[n] if s in r])) if any(s in r for r in runs[n])
                  else float("nan") for s in stages} for n in names}
    print(f"reachlab demo, {a.subjects} subjects × 9 trials, {a.jobs} jobs, median of {a.rounds} round(s)")
    print(f"  {'stage':<28}" + "".join(f"{n:>16}" for n in names) + ("   new/old" if len(names) > 1 else ""))
    for s in stages:
        row = f"  {s:<28}" + "".join(f"{median[n][s]:14.2f} s" for n in names)
        if len(names) > 1:
            row += f"   {median[names[1]][s] / median[names[0]][s]:7.2f}×"
        print(row)
    print(f"  aim: total ≤ 60 s; this checkout {median[names[-1]]['total (wall)']:.1f} s")


if __name__ == "__main__":
    main()
