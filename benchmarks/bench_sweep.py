"""Benchmark: 15 subjects × 3 targets × 4 costs = 180 personalised simulations.

Runs the same sweep with 1 and 2 local worker processes and on a 2-worker Dask LocalCluster
(each into a fresh directory, so nothing is reused) and prints wall time, simulations/s and
the speed-up over 1 worker.  Aim: ≤ 60 s with 2 workers on this 2-core machine.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from reachlab.study.sweep import run_sweep, sweep_specs
from reachlab.synth.cohort import draw_subjects
from reachlab.vocabulary import TARGETS


def timed(label, specs, **kw):
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        table = run_sweep(specs, Path(d), **kw)
        wall = time.perf_counter() - t0
    ok = int(table["converged"].fillna(False).sum())
    print(f"{label:28s} {wall:7.2f} s  {len(specs) / wall:6.1f} sims/s  ({ok}/{len(specs)} converged, "
          f"{int((table['error'] != '').sum())} failed)")
    return wall


def main():
    subjects = draw_subjects(15, np.random.default_rng(0))
    specs = sweep_specs(subjects, TARGETS, ["error", "power", "com", "power+com"])
    print(f"{len(specs)} personalised simulations (15 subjects × 3 targets × 4 costs)")
    one = timed("local pool, 1 worker", specs, jobs=1)
    two = timed("local pool, 2 workers", specs, jobs=2)
    try:
        import distributed
    except ImportError:
        print("dask.distributed not installed: pip install 'reachlab[cluster]' for the LocalCluster run")
        dask = None
    else:
        t0 = time.perf_counter()
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      dashboard_address=None) as cluster, distributed.Client(cluster) as client:
            start = time.perf_counter() - t0
            dask = timed("Dask LocalCluster, 2 workers", specs, scheduler=client)
        print(f"  (cluster start-up {start:.2f} s, not included)")
    print(f"speed-up 2 workers / 1: {one / two:.2f}×" + (f"; LocalCluster / 1: {one / dask:.2f}×" if dask else "")
          + "  (aim: ≤ 60 s with 2 workers)")


if __name__ == "__main__":
    main()
