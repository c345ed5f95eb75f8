"""Shared timing helper of the benchmarks (imported by the scripts in this folder)."""
from __future__ import annotations

import time

import numpy as np


def interleaved(fns, repeats=25):
    """Time several functions alternately (so machine noise hits them alike): (best, median) each, s."""
    times = [[] for _ in fns]
    for _ in range(repeats):
        for k, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            times[k].append(time.perf_counter() - t0)
    return [(min(t), float(np.median(t))) for t in times]
