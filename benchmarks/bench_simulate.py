"""Benchmark: the 12 paper simulations in both formulations, starts, spreads, and the paper's method.

Prints, measured side by side in one run:

1. the 12 paper simulations (3 targets × min Error/Power/COM/Power+COM), paper formulation
   (Eq. 2, Levenberg-Marquardt with σI damping, analytic Jacobian): median and total wall s,
   each run's Table 2 quantities beside the paper's (aim: median ≤ 0.1 s);
2. the same 12 in the constrained formulation (SLSQP to a KKT point): median and total, stop
   reason, KKT residual, whether the error bound is active (aim: median ≤ 0.5 s);
3. ``--starts 8`` on all 12 (paper formulation) with 2 worker processes through the run cache
   machinery (aim ≤ 10 s);
4. the spreads of point 5 of the issue: Table 2–4 quantities over 8 starts with 1e-4 rad of
   start noise (paper formulation; target ≤ 2 % or ≤ 2 mm), and the constrained weighted cost
   over 8 starts with 1e-2 rad (target ≤ 1 %);
5. the paper's method (forward-difference Jacobian on the 1 ms grid) on one run and its ratio
   to the analytic Jacobian (aim ≥ 50×).

``--quick`` skips the 1e-2 constrained spread.

``--against REV`` instead times only points 1 and 2 (the 12 paper and the 12 constrained
simulations, after a warm-up) with this checkout and with git revision ``REV`` (checked out in a
temporary worktree), each in its own interpreter, alternating for ``--rounds`` rounds, and prints
the medians side by side with the ratio new/old, the machine load, and whether the two give the
same parameters (largest difference).

    python benchmarks/bench_simulate.py --against 583b614 --rounds 3
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import pandas as pd

import reachlab as rl
from reachlab.settings import SimulationSettings
from reachlab.simulation.runner import RunSpec, run_specs, starts_table, with_starts
from reachlab.simulation.simulate import simulate
from reachlab.stats import load_paper_simulations
from reachlab.stats.robustness import start_spread, weighted_cost_spread

STRATEGIES = ("error", "power", "com", "power+com")
METRICS = ("total_power_sq_J2", "final_com_sq_m2", "com_ap_mm", "com_ml_mm", "total_energy_J")


def timed(body, target, cost, **kw):
    t0 = time.perf_counter()
    res = simulate(body, target, cost, **kw)
    return res, time.perf_counter() - t0


def paper_formulation(body, paper):
    runs, walls = {}, {}
    for t in rl.TARGETS:
        for c in STRATEGIES:
            runs[(t, c)], walls[(t, c)] = timed(body, t, c)
    print("1. paper formulation (Eq. 2, LM σI damping, analytic Jacobian; metrics on the 1 ms grid)")
    print(f"{'target':7}{'strategy':11}{'stop':>17}{'iter':>5}{'wall s':>8}{'err mm':>8}{'P² J²':>10}{'paper':>9}"
          f"{'COM² m²':>11}{'paper':>10}{'‖p6‖':>10}")
    for (t, c), r in runs.items():
        m = r.metrics
        print(f"{t:7}{c:11}{r.stop_reason:>17}{r.iterations:>5}{walls[(t, c)]:>8.3f}{m['final_error_mm']:>8.2f}"
              f"{m['total_power_sq_J2']:>10.1f}{paper[(t, c, 'total_power_sq_J2')]:>9.1f}"
              f"{m['final_com_sq_m2']:>11.5f}{paper[(t, c, 'final_com_sq_m2')]:>10.5f}{m['p6_norm']:>10.3g}")
    w = list(walls.values())
    print(f"   paper formulation: median {statistics.median(w):.3f} s, total {sum(w):.3f} s (aim median ≤ 0.1 s); "
          f"min Error max ‖p6‖ = {max(runs[(t, 'error')].metrics['p6_norm'] for t in rl.TARGETS):.3g} "
          f"(acceptance ≤ 1e-9)")
    return walls


def constrained(body):
    print("2. constrained formulation (min Σλ₀J s.t. ‖e_f‖ ≤ 2 mm and ranges; SLSQP, analytic gradients)")
    walls = []
    for t in rl.TARGETS:
        for c in STRATEGIES:
            r, w = timed(body, t, c, formulation="constrained")
            walls.append(w)
            m = r.metrics
            kkt = "" if m["kkt_residual"] is None else f"{m['kkt_residual']:.2g}"
            print(f"   {t:7}{c:11}{r.stop_reason:>17}{w:>7.3f} s  err {m['final_error_mm']:.4f} mm  "
                  f"Σλ₀J {m['weighted_cost']:.5g}  KKT {kkt:>8}  bound active {m['error_bound_active']}  "
                  f"converged {r.converged}")
    print(f"   constrained: median {statistics.median(walls):.3f} s, total {sum(walls):.3f} s (aim median ≤ 0.5 s)")


def starts_run(settings: SimulationSettings, label: str, jobs: int = 2):
    s = rl.Subject(68.59, 1.6912, "mixed")
    specs = with_starts([RunSpec(s.mass_kg, s.height_m, s.sex, t, c, settings) for t in rl.TARGETS
                         for c in STRATEGIES])
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        records = run_specs(specs, tmp, jobs=jobs, keep_trajectory=False)
        wall = time.perf_counter() - t0
    print(f"3. {label}: {len(specs)} runs with {jobs} jobs in {wall:.2f} s")
    return starts_table(records)


def spreads(starts: pd.DataFrame, what: str):
    spread = start_spread(starts, metrics=METRICS)
    bad = spread[~spread["within"].astype(bool)]
    print(f"4. spread over starts, {what}: {len(spread) - len(bad)} of {len(spread)} quantities within "
          f"2 % or 2 mm; largest relative deviation per metric:")
    for m, g in spread.groupby("metric", sort=False):
        worst = g.loc[g["rel_dev"].idxmax()]
        print(f"   {m:18} {worst['target']:7}{worst['cost']:11} rel {worst['rel_dev'] * 100:6.2f} %  "
              f"abs {worst['max_abs_dev']:.3g}")
    for r in bad.itertuples(index=False):
        print(f"   NOT within: {r.target} {r.cost} {r.metric}: {r.rel_dev * 100:.2f} % ({r.max_abs_dev:.3g})")


ROOT = Path(__file__).resolve().parents[1]
CHILD = """
import json, sys, time
sys.path.insert(0, sys.argv[1])
import numpy as np
import reachlab as rl
body = rl.build_body(rl.Subject(68.59, 1.6912, "mixed"))
rl.simulate(body, "high", "power")
rl.simulate(body, "high", "power", formulation="constrained")
out = {}
for form in ("paper", "constrained"):
    walls, xs = [], []
    for t in rl.TARGETS:
        for c in ("error", "power", "com", "power+com"):
            t0 = time.perf_counter()
            r = rl.simulate(body, t, c, formulation=form)
            walls.append(time.perf_counter() - t0)
            xs.append(r.x.tolist())
    out[form] = {"walls": walls, "x": xs}
print(json.dumps(out))
"""


def _child(root: Path) -> dict:
    res = subprocess.run([sys.executable, "-c", CHILD, str(root)], check=True, capture_output=True, text=True,
                         cwd=tempfile.gettempdir())
    return json.loads(res.stdout.strip().splitlines()[-1])


def against(rev: str, rounds: int) -> None:
    """Points 1 and 2 timed with this checkout and with ``rev``, alternately (see the module docstring)."""
    with tempfile.TemporaryDirectory() as tmp:
        old = Path(tmp) / "old"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(old), rev], check=True)
        runs = {rev: [], "this checkout": []}
        loads = []
        try:
            for _ in range(rounds):
                for name, root in ((rev, old), ("this checkout", ROOT)):
                    loads.append(os.getloadavg()[0])
                    runs[name].append(_child(root))
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(old)], check=False)
    print(f"12 paper simulations and 12 constrained, {rounds} alternating round(s), load average "
          f"{min(loads):.1f}–{max(loads):.1f} on {os.cpu_count()} cores")
    print(f"  {'formulation':<13}{rev:>16}{'this checkout':>16}   new/old   (median over runs and rounds)")
    for form in ("paper", "constrained"):
        med = {n: statistics.median(w for r in runs[n] for w in r[form]["walls"]) for n in runs}
        dx = max(float(np.abs(np.subtract(a, b)).max()) for a, b in
                 zip(runs[rev][0][form]["x"], runs["this checkout"][0][form]["x"]))
        print(f"  {form:<13}{med[rev]:14.4f} s{med['this checkout']:14.4f} s   {med['this checkout'] / med[rev]:6.2f}×"
              f"   parameters differ by ≤ {dx:.1e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="skip the 1e-2 constrained spread")
    ap.add_argument("--against", metavar="REV", help="time points 1-2 side by side with git revision REV")
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    if a.against:
        against(a.against, a.rounds)
        return
    body = rl.build_body(rl.Subject(68.59, 1.6912, "mixed"))
    simulate(body, "high", "power")  # warm-up (imports, caches)
    paper = load_paper_simulations().set_index(["target", "cost", "metric"])["value"]
    walls = paper_formulation(body, paper)
    constrained(body)
    st = starts_run(SimulationSettings(starts=8, start_noise_rad=1e-4), "--starts 8, paper formulation, 1e-4 rad")
    spreads(st, "paper formulation, 8 starts, 1e-4 rad")
    if not a.quick:
        cs = starts_run(SimulationSettings(formulation="constrained", starts=8, start_noise_rad=1e-2),
                        "--starts 8, constrained, 1e-2 rad")
        w = weighted_cost_spread(cs[cs["cost"] != "error"])
        print("4. constrained weighted cost Σλ₀J over 8 starts, 1e-2 rad (target spread ≤ 1 %):")
        for r in w.itertuples(index=False):
            print(f"   {r.target:7}{r.cost:11} start0 {r.value_start0:.5g}  min {r.min:.5g}  max {r.max:.5g}  "
                  f"spread {r.rel_spread * 100:.3f} %  within {r.within}  (best start {r.best_start})")
    fd, wall = timed(body, "low", "power+com", jacobian="fd")
    print(f"5. paper's method (finite differences, 1 ms grid) low/power+com: {wall:.2f} s, {fd.iterations} iterations, "
          f"stop {fd.stop_reason}; analytic {walls[('low', 'power+com')]:.3f} s → ratio "
          f"{wall / walls[('low', 'power+com')]:.0f}× (aim ≥ 50×)")


if __name__ == "__main__":
    main()
