"""Benchmark: read the real C3D walking trial (markers + 2 force plates) and the other readers' sample files.

Reads ``../shared/data/opensim-core/walking2.c3d`` (44 markers at 250 Hz, 12 analog channels at 2 kHz,
2 force plates) with ``reachlab.io.read_c3d`` — best and median of several repeats — next to ezc3d's own
read (with and without its force-platform filter), so the cost of the conversion to SI is visible;
then the TRC, quaternion ``.sto`` and GRF ``.mot`` samples.

Usage: ``python benchmarks/bench_readers.py [--repeats 5] [--data ../shared/data]``
"""
from __future__ import annotations

import argparse
import time
import warnings
from pathlib import Path

import ezc3d
import numpy as np

from reachlab.io import read_c3d, read_grf_mot, read_orientations_sto, read_trc

DATA = Path(__file__).resolve().parents[1] / ".." / "shared" / "data"


def timed(fn, repeats: int) -> tuple[float, float]:
    """(best, median) wall seconds of ``fn()`` over ``repeats`` calls."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times))


def main(repeats: int = 5, data: Path = DATA) -> None:
    core = Path(data) / "opensim-core"
    c3d = core / "walking2.c3d"
    if not c3d.is_file():
        raise SystemExit(f"{c3d} not present")
    cases = [
        ("read_c3d (markers + plates, SI)", lambda: read_c3d(c3d)),
        ("read_c3d (force_plates=False)", lambda: read_c3d(c3d, force_plates=False)),
        ("ezc3d.c3d (with platform filter)", lambda: ezc3d.c3d(str(c3d), extract_forceplat_data=True)),
        ("ezc3d.c3d (no platform filter)", lambda: ezc3d.c3d(str(c3d))),
        ("read_trc (73 frames x 31 markers)", lambda: read_trc(core / "subject01_synthetic_marker_data.trc")),
        ("read_orientations_sto (6 x 7 quaternions)", lambda: read_orientations_sto(core / "orientation_quats.sto")),
        ("read_grf_mot (1501 samples, 2 plates)",
         lambda: read_grf_mot(core / "gait10dof18musc_subject01_walk_grf.mot")),
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name, fn in cases:
            best, median = timed(fn, repeats)
            print(f"{name:45s} best {best * 1e3:8.1f} ms   median {median * 1e3:8.1f} ms")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--data", type=Path, default=DATA)
    args = parser.parse_args()
    main(args.repeats, args.data)
