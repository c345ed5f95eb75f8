"""Weight fit: one subject × 3 targets × 3 terms, derivative-free (simplex) vs hypergradient, side by side.

Ground truth: a reference per target made from the constrained simulation with known weights
(noise-free), so the weight error (L1 on the simplex) is known.  Prints inner solves, seconds,
final discrepancy and weight error per target and method.

    python benchmarks/bench_fit.py [--terms power,com,jerk] [--truth 0.5,0.3,0.2] [--max-solves 30]
"""
from __future__ import annotations

import argparse
import time

import reachlab as rl
from reachlab.body.targets import movement_duration_s
from reachlab.inverse.fit import fit_weights
from reachlab.inverse.implicit import InnerProblem
from reachlab.inverse.reference import reference_from_simulation


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--terms", default="power,com,jerk")
    ap.add_argument("--truth", default="0.5,0.3,0.2")
    ap.add_argument("--max-solves", type=int, default=30)
    args = ap.parse_args(argv)
    terms = args.terms.split(",")
    truth = dict(zip(terms, (float(v) for v in args.truth.split(","))))
    body = rl.build_body(rl.Subject(mass_kg=68.59, height_m=1.6912, sex="mixed"))
    print(f"terms {terms}, truth {truth}")
    print(f"{'target':8} {'method':14} {'solves':>6} {'seconds':>8} {'D':>10} {'L1 error':>9}  weights")
    totals: dict = {}
    for target in rl.TARGETS:
        ip = InnerProblem(body, target, terms, duration_s=movement_duration_s(target))
        ref = reference_from_simulation(ip.result(ip.solve(truth, polish=False)))
        for method in ("simplex", "hypergradient"):
            t = time.perf_counter()
            fit = fit_weights(body, ref, terms, method=method, max_inner_solves=args.max_solves)
            sec = time.perf_counter() - t
            l1 = sum(abs(fit.weights[k] - truth[k]) for k in terms)
            totals[method] = totals.get(method, 0.0) + sec
            w = ", ".join(f"{k}={v:.3f}" for k, v in fit.weights.items())
            print(f"{target:8} {method:14} {fit.n_inner_solves:6d} {sec:8.1f} {fit.discrepancy:10.3g} {l1:9.3f}  {w}")
    for method, sec in totals.items():
        print(f"whole subject, {method}: {sec:.1f} s")


if __name__ == "__main__":
    main()
