"""Benchmark: non-unique optima detected, and the tie-break's spread over starts (issue 23 items 1–2).

Prints, measured side by side in one run:

1. the reduced-Hessian verdict of every paper strategy, both formulations, three targets, starts 0
   and perturbed by 1e-4 and 1e-2 rad: flat directions and the smallest κ/κ_f (the tolerance
   FLAT_RTOL sits between the flat and the unique ones; the margins are printed);
2. constrained min COM and min Error over 8 starts at 1e-2 rad, per target: the spread
   (max − min) / min of power² and energy, the range of ‖p₆‖ and the wall time per run, with
   tie-break ``none`` (the unmodified problem), ``nearest_start`` and ``least_power`` side by side
   (acceptance: min COM spread ≤ 1 % with the tie-break on).

``--quick``: two starts per target in 2.
"""
from __future__ import annotations

import sys
import time

import numpy as np

import reachlab as rl
from reachlab.settings import SimulationSettings
from reachlab.simulation.simulate import simulate
from reachlab.simulation.uniqueness import FLAT_RTOL

STRATEGIES = ("error", "power", "com", "power+com")
TIE_BREAKS = ("none", "nearest_start", "least_power")
NOISE_RAD = 1e-2


def verdicts(body):
    print(f"1. reduced-Hessian verdicts (flat: κ ≤ {FLAT_RTOL:g} κ_f); starts 0, 1 (1e-4 rad), 1 (1e-2 rad)")
    print(f"{'formulation':12}{'strategy':11}{'target':8}{'n_flat (3 starts)':>20}{'min κ/κ_f':>24}")
    worst_unique = np.inf
    for form in ("paper", "constrained"):
        for cost in STRATEGIES:
            for t in rl.TARGETS:
                got = [simulate(body, t, cost, formulation=form, start=k, start_noise_rad=n, tie_break="none")
                       for k, n in ((0, 1e-4), (1, 1e-4), (1, 1e-2))]
                flats = [r.n_flat for r in got]
                ratios = [r.metrics["flat_min_ratio"] for r in got]
                print(f"{form:12}{cost:11}{t:8}{' '.join(f'{n:>5d}' for n in flats):>20}"
                      f"{' '.join(f'{v:7.1e}' for v in ratios):>24}")
                for r, v in zip(got, ratios):
                    if r.unique:
                        worst_unique = min(worst_unique, v)
    print(f"   smallest κ/κ_f of a unique optimum: {worst_unique:.2e} ({worst_unique / FLAT_RTOL:.1f}× the tolerance)\n")


def spread(values) -> float:
    v = np.asarray(values, dtype=float)
    return float((v.max() - v.min()) / abs(v.min())) if v.min() != 0 else float("inf")


def tie_breaks(body, n_starts):
    print(f"2. constrained min COM / min Error over {n_starts} starts at {NOISE_RAD:g} rad: spread (max − min)/min")
    head = "".join(f"{tb + ' P²':>18}{'E':>9}{'‖p6‖ max':>10}{'s/run':>7}" for tb in TIE_BREAKS)
    print(f"{'cost':7}{'target':8}{head}")
    for cost in ("com", "error"):
        for t in rl.TARGETS:
            cells = []
            for tb in TIE_BREAKS:
                s = SimulationSettings(formulation="constrained", tie_break=tb, start_noise_rad=NOISE_RAD)
                t0 = time.perf_counter()
                runs = [simulate(body, t, cost, settings=s, start=k) for k in range(n_starts)]
                wall = (time.perf_counter() - t0) / n_starts
                ok = all(r.converged for r in runs)
                p2 = spread([r.metrics["total_power_sq_J2"] for r in runs])
                en = spread([r.metrics["total_energy_J"] for r in runs])
                p6 = max(r.metrics["p6_norm"] for r in runs)
                cells.append(f"{p2:>17.2%}{'' if ok else '!'}{en:>9.2%}{p6:>10.3g}{wall:>7.2f}")
            print(f"{cost:7}{t:8}{''.join(cells)}")
    print("   (! : a start did not converge)")


def main(argv):
    body = rl.build_body(rl.Subject(68.59, 1.6912, "mixed"))
    verdicts(body)
    tie_breaks(body, 2 if "--quick" in argv else 8)


if __name__ == "__main__":
    main(sys.argv[1:])
