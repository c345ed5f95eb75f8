"""Inner solve of ``reachlab fit``: SLSQP vs Newton-KKT on the warm-started problems a real fit solves, side by side.

Collects the problems: one subject × 3 targets × 3 terms (power, com, jerk; a noise-free
reference made with known weights at each target), the fit unit's path — the grid start (step
0.5, 100 SLSQP iterations per solve) then one hypergradient search over the measured duration
(``starts=1, duration="measured"``: the problems of the fit before multi-start and window
matching, which only repeat such solves) — with SLSQP,
recording every inner solve's (target, weights, warm start x0, iteration limit, cold retry).
Then solves each recorded problem with both solvers (``InnerProblem.solve(solver=…)``) and
prints per problem and in total: seconds, converged, KKT residual, the relative difference of
the weighted cost, and whether the active sets agree (error bound and the (joint, side) pairs
at a bound; rows at the same samples).

    python benchmarks/bench_inner_solve.py [--truth 0.55,0.35,0.10] [--problems FILE.pkl]

``--problems``: reuse (or write, when missing) the collected problems.
"""
from __future__ import annotations

import argparse
import pickle
import time
from pathlib import Path

import numpy as np

import reachlab as rl
from reachlab.body.targets import movement_duration_s
from reachlab.inverse.discrepancy import DiscrepancyWeights
from reachlab.inverse.implicit import InnerProblem
from reachlab.inverse.reference import reference_from_simulation
from reachlab.inverse.weight_fit import fit_weights

TERMS = ("power", "com", "jerk")
SOLVERS = ("slsqp", "newton")


def collect(body, truth: dict) -> list[dict]:
    """Every inner solve of one fit unit per target (today's SLSQP path): target, w, x0, max_iter, fallback."""
    records, original = [], InnerProblem.solve

    def recording(self, weights, *, x0=None, polish=True, max_iter=None, fallback=True, solver="slsqp"):
        records.append({"target": self.name, "w": self.wvec(weights), "x0": None if x0 is None else np.array(x0),
                        "max_iter": max_iter, "fallback": fallback})
        return original(self, weights, x0=x0, polish=polish, max_iter=max_iter, fallback=fallback, solver="slsqp")

    for target in rl.TARGETS:
        ip = InnerProblem(body, target, TERMS, duration_s=movement_duration_s(target))
        ref = reference_from_simulation(ip.result(ip.solve(truth, polish=False)))
        InnerProblem.solve = recording
        try:
            fit_weights(body, ref, TERMS, max_inner_solves=60, start_grid_step=0.5, start_max_iter=100, starts=1,
                        duration="measured", inner_solver="slsqp", weights=DiscrepancyWeights())
        finally:
            InnerProblem.solve = original
    return [r for r in records if r["x0"] is not None]  # the warm-started ones


def active_set(ip, sol, *, samples: bool):
    """(error bound active, the signed (joint, side[, sample]) of the active range rows)."""
    p = ip.rows.n_series
    rows = {(int(np.sign(i)), (abs(i) - 1) % p) + (((abs(i) - 1) // p,) if samples else ()) for i in sol.row_ids
            if i != 0}
    return bool(sol.error_active), frozenset(rows)


def compare(body, problems) -> None:
    ips = {t: InnerProblem(body, t, TERMS, duration_s=movement_duration_s(t)) for t in rl.TARGETS}
    print(f"{'#':>3} {'target':7} {'limit':>5} | {'slsqp s':>8} {'conv':>5} {'KKT':>8} | {'newton s':>8} {'conv':>5} "
          f"{'KKT':>8} | {'ratio':>6} {'Δcost rel':>10} {'joints':>6} {'rows':>5}  newton path")
    tot = {s: 0.0 for s in SOLVERS}
    worst, same_j, same_r, n_conv_both = 0.0, 0, 0, 0
    for k, pr in enumerate(problems):
        ip = ips[pr["target"]]
        out = {}
        for s in SOLVERS:
            t = time.perf_counter()
            sol = ip.solve(dict(zip(TERMS, pr["w"])), x0=pr["x0"], polish=False, max_iter=pr["max_iter"],
                           fallback=pr["fallback"], solver=s)
            out[s] = (time.perf_counter() - t, sol, float(pr["w"] @ sol.values))
            tot[s] += out[s][0]
        (ta, a, fa), (tb, b, fb) = out["slsqp"], out["newton"]
        rel = (fb - fa) / max(abs(fa), 1e-12)
        sj = active_set(ip, a, samples=False) == active_set(ip, b, samples=False)
        sr = active_set(ip, a, samples=True) == active_set(ip, b, samples=True)
        if a.converged and b.converged:
            n_conv_both += 1
            worst = max(worst, abs(rel))
            same_j += sj
            same_r += sr
        path = "Newton" if "Newton-KKT" in b.message else ("SLSQP" if "then" not in b.message else "SLSQP+SLSQP")
        print(f"{k:3d} {pr['target']:7} {str(pr['max_iter'] or ''):>5} | {ta:8.2f} {str(a.converged):>5} "
              f"{a.kkt_residual:8.1e} | {tb:8.2f} {str(b.converged):>5} {b.kkt_residual:8.1e} | {ta / tb:6.1f} "
              f"{rel:+10.1e} {str(sj):>6} {str(sr):>5}  {path}", flush=True)
    n = len(problems)
    print(f"\n{n} warm-started problems: seconds per solve slsqp {tot['slsqp'] / n:.3f}, newton {tot['newton'] / n:.3f}, "
          f"ratio {tot['slsqp'] / tot['newton']:.2f}×")
    print(f"both converged on {n_conv_both}: max |relative cost difference| {worst:.1e}; same active joints/sides "
          f"{same_j}/{n_conv_both}, same active rows {same_r}/{n_conv_both}")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--truth", default="0.55,0.35,0.10")
    ap.add_argument("--problems", type=Path, default=None)
    a = ap.parse_args(argv)
    body = rl.build_body(rl.Subject(mass_kg=68.59, height_m=1.6912, sex="mixed"))
    if a.problems is not None and a.problems.exists():
        problems = pickle.loads(a.problems.read_bytes())
    else:
        problems = collect(body, dict(zip(TERMS, (float(v) for v in a.truth.split(",")))))
        if a.problems is not None:
            a.problems.write_bytes(pickle.dumps(problems))
    compare(body, problems)


if __name__ == "__main__":
    main()
