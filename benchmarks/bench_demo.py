"""Benchmark: wall time of ``reachlab demo`` per stage (15 synthetic subjects, 2 jobs).

Same as running ``reachlab demo --workspace <tmp>``; prints each stage's time and the total.
Aim: ≤ 60 s on this 2-core machine.
"""
from __future__ import annotations

import sys
import tempfile
import time

from reachlab.study.demo import run_demo


def main():
    jobs = int(sys.argv[1]) if len(sys.argv) > 1 else 2
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        res = run_demo(d, subjects=15, seed=0, jobs=jobs)
        total = time.perf_counter() - t0
    print(f"reachlab demo, 15 subjects × 9 trials, {jobs} jobs")
    for name, s in res.stage_s.items():
        print(f"  {name:<28} {s:6.2f} s")
    print(f"  {'total (wall)':<28} {total:6.2f} s   (aim ≤ 60 s)")


if __name__ == "__main__":
    main()
