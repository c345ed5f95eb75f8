"""Benchmark: ingest the synthetic 15-subject cohort (135 trials) with 1 and 2 worker processes.

Synthesises the cohort into a temporary directory (not timed), then runs
``reachlab.ingest.ingest(..., force=True)`` with ``jobs=1`` and ``jobs=2`` and prints wall
seconds, trials/s and the speed-up.  Aim: ≤ 10 s on a 2-core machine.

Then, side by side in the same run, the reader throughput of the built-in fast path
(:func:`reachlab.io.read_sensor_trial`) and of the description-based reader
(:func:`reachlab.io.described.read_described_trial`) on the same trials exported as headerless
tab files with a format description, best of 3, and the ratio (target ≤ 1.5×); and the read time
of OpenSim's ``walking2.c3d`` (markers + force plates, :func:`reachlab.io.read_c3d`).

Usage: ``python benchmarks/bench_ingest.py [--subjects 15] [--seed 0]``
"""
from __future__ import annotations

import argparse
import os
import tempfile
import time
import warnings
from pathlib import Path

from reachlab.ingest import ingest
from reachlab.io import read_c3d, read_sensor_trial
from reachlab.io.described import read_described_trial
from reachlab.io.trial_format import trial_format
from reachlab.synth import synth_cohort


def _described_copy(raw: Path, lab: Path):
    """The trials as headerless tab files named ``<subject>_<target>_<trial>.tsv`` and their description."""
    lab.mkdir()
    sensors = ()
    for p in sorted(raw.glob("*.txt")):
        tr = read_sensor_trial(p)
        sensors = tr.sensors
        body = [x for x in p.read_text().splitlines() if not x.startswith("#")]
        (lab / f"{tr.subject}_{tr.target}_{tr.trial}.tsv").write_text("\n".join(body) + "\n")
    return trial_format({
        "delimiter": "tab", "rate_hz": 120.0, "angle_unit": "deg", "position_unit": "mm",
        "transmitter_to_world": "x_anterior_y_right_z_down", "file_name": "{subject}_{target}_{trial}.tsv",
        "orientation_columns": ["{label}_azimuth", "{label}_elevation", "{label}_roll"],
        "position_columns": ["{label}_x", "{label}_y", "{label}_z"], "sensors": {s: s for s in sensors}})


def _best_of(n: int, read, paths) -> float:
    best = float("inf")
    for _ in range(n):
        t0 = time.perf_counter()
        for p in paths:
            read(p)
        best = min(best, time.perf_counter() - t0)
    return best


def bench_readers(raw: Path, lab: Path) -> None:
    """Built-in vs description-based reader on the same trials, side by side; prints the ratio."""
    fmt = _described_copy(raw, lab)
    builtin, described = sorted(raw.glob("*.txt")), sorted(lab.glob("*.tsv"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t_b = _best_of(3, read_sensor_trial, builtin)
        t_d = _best_of(3, lambda p: read_described_trial(p, fmt), described)
    n = len(builtin)
    print(f"read built-in  ({n} trials): {t_b:6.3f} s  {n / t_b:7.1f} trials/s")
    print(f"read described ({n} trials): {t_d:6.3f} s  {n / t_d:7.1f} trials/s")
    print(f"described / built-in: {t_d / t_b:.2f}x (target <= 1.5x)")


WALKING2 = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "opensim-core" / "walking2.c3d"


def bench_c3d(path: Path = WALKING2, repeats: int = 5) -> None:
    """Read OpenSim's walking2.c3d (markers + 2 force plates, SI) and print best/median wall time."""
    if not path.is_file():
        print(f"read_c3d: {path} not present, skipped")
        return
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        c3d = read_c3d(path)
        times.append(time.perf_counter() - t0)
    print(f"read_c3d walking2.c3d ({c3d.markers.shape[0]} frames x {c3d.markers.shape[1]} markers, "
          f"{len(c3d.force_plates)} plates): best {min(times) * 1e3:.0f} ms, median {sorted(times)[repeats // 2] * 1e3:.0f} ms")


def main(subjects: int = 15, seed: int = 0) -> None:
    with tempfile.TemporaryDirectory(prefix="reachlab-bench-") as tmp:
        raw, out = Path(tmp) / "raw", Path(tmp) / "processed"
        t0 = time.perf_counter()
        trials = synth_cohort(raw, subjects=subjects, seed=seed)
        print(f"synthesised {len(trials)} trials of {subjects} subjects in {time.perf_counter() - t0:.1f} s "
              f"({os.cpu_count()} CPUs)")
        wall = {}
        for jobs in (1, 2):
            t0 = time.perf_counter()
            report = ingest(raw, out, jobs=jobs, force=True)
            wall[jobs] = time.perf_counter() - t0
            n = len(report.ok)
            print(f"ingest jobs={jobs}: {wall[jobs]:6.2f} s  {n / wall[jobs]:6.1f} trials/s  "
                  f"({n} ok, {len(report.failed)} failed)")
        t0 = time.perf_counter()
        report = ingest(raw, out, jobs=2)
        print(f"re-run on unchanged inputs: {time.perf_counter() - t0:.2f} s ({len(report.skipped)} up to date, "
              f"wrote files: {report.wrote})")
        print(f"speed-up jobs=2 vs jobs=1: {wall[1] / wall[2]:.2f}x")
        bench_readers(raw, Path(tmp) / "lab")
    bench_c3d()


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--subjects", type=int, default=15)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    main(args.subjects, args.seed)
