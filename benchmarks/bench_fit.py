"""Weight fit: one subject × 3 targets × 3 terms, derivative-free (simplex) vs hypergradient, side by side.

Ground truth: a reference per target made from the constrained simulation with known weights
(noise-free), so the weight error (L1 on the simplex) is known.  Prints inner solves, seconds,
final discrepancy and weight error per target and method, the whole-subject totals, and the
hypergradient against central finite differences (h = 1e-4, along power − com at w = (0.6, 0.4)
for the truth (0.7, 0.3) at the middle target) — on the real problem (joint-range tangencies
active) and with the ranges widened by 3 rad (only the error bound active: a fixed active set).

    python benchmarks/bench_fit.py [--terms power,com,torque_change] [--truth 0.5,0.3,0.2] [--max-solves 30]
"""
from __future__ import annotations

import argparse
import time

import numpy as np

import reachlab as rl
from reachlab.body.targets import movement_duration_s
from reachlab.inverse.discrepancy import DiscrepancyModel
from reachlab.inverse.weight_fit import fit_weights
from reachlab.inverse.implicit import InnerProblem
from reachlab.inverse.reference import reference_from_simulation


def fit_table(body, terms, truth, max_solves: int) -> None:
    print(f"terms {terms}, truth {truth}")
    print(f"{'target':8} {'method':14} {'solves':>6} {'seconds':>8} {'D':>10} {'L1 error':>9}  weights")
    totals: dict = {}
    for target in rl.TARGETS:
        ip = InnerProblem(body, target, terms, duration_s=movement_duration_s(target))
        ref = reference_from_simulation(ip.result(ip.solve(truth, polish=False)))
        for method in ("simplex", "hypergradient"):
            t = time.perf_counter()
            fit = fit_weights(body, ref, terms, method=method, max_inner_solves=max_solves)
            sec = time.perf_counter() - t
            l1 = sum(abs(fit.weights[k] - truth[k]) for k in terms)
            n, s, worst = totals.get(method, (0, 0.0, 0.0))
            totals[method] = (n + fit.n_inner_solves, s + sec, max(worst, l1))
            w = ", ".join(f"{k}={v:.3f}" for k, v in fit.weights.items())
            print(f"{target:8} {method:14} {fit.n_inner_solves:6d} {sec:8.1f} {fit.discrepancy:10.3g} {l1:9.4f}  {w}")
    for method, (n, sec, worst) in totals.items():
        print(f"whole subject, {method:14}: {n:3d} inner solves, {sec:6.1f} s, worst L1 error {worst:.4f}")


def fd_check(body, *, margin_rad: float, h: float = 1e-4) -> tuple[float, float, float]:
    """(hypergradient, central difference, relative error) along power − com."""
    ip = InnerProblem(body, "middle", ("power", "com"), duration_s=0.575, range_margin_rad=margin_rad)
    truth = ip.solve({"power": 0.7, "com": 0.3})
    model = DiscrepancyModel(body, ip.ctrl, reference_from_simulation(ip.result(truth)))
    w0, v = np.array([0.6, 0.4]), np.array([1.0, -1.0])
    sol = ip.solve(dict(zip(ip.terms, w0)), x0=truth.x)
    hg = float(ip.hypergradient(sol, model(sol.x)[1]) @ v)
    d = [model(ip.solve(dict(zip(ip.terms, w0 + s * h * v)), x0=sol.x).x, gradient=False)[0].value for s in (1, -1)]
    fd = (d[0] - d[1]) / (2 * h)
    return hg, fd, abs(hg - fd) / abs(fd)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--terms", default="power,com,torque_change")
    ap.add_argument("--truth", default="0.5,0.3,0.2")
    ap.add_argument("--max-solves", type=int, default=30)
    args = ap.parse_args(argv)
    terms = args.terms.split(",")
    truth = dict(zip(terms, (float(v) for v in args.truth.split(","))))
    body = rl.build_body(rl.Subject(mass_kg=68.59, height_m=1.6912, sex="mixed"))
    fit_table(body, terms, truth, args.max_solves)
    for label, margin in (("ranges widened (fixed active set)", 3.0), ("real ranges (tangencies active)", 0.0)):
        hg, fd, rel = fd_check(body, margin_rad=margin)
        print(f"hypergradient vs central FD, {label}: {hg:.8g} vs {fd:.8g}, relative error {rel:.1e}")


if __name__ == "__main__":
    main()
