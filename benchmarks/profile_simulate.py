"""Profile: where ``rl.simulate(body, "high", "power+com")`` (paper formulation) spends its time.

Runs the simulation ``--runs`` times under cProfile and splits its wall time into: Pinocchio's
``computeRNEADerivatives`` itself (timed separately, alone, on the very states the simulation
evaluated — cProfile cannot see inside the C++ call), the Python around it in
``backend.rnea_derivatives`` (per-node copies, symmetrising M), the chain rule of those derivatives
to the polynomial parameters (``Evaluation.d_tau``, ``_to_anatomical``), the COM and hand
Jacobians, the normal equations, the final 1 ms trajectory and metrics, ``threadpoolctl``'s
set-up, and the rest.  Prints seconds per simulation and fractions, and the machine load.

    python benchmarks/profile_simulate.py --runs 20
"""
from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import time

import numpy as np
import pinocchio as pin

import reachlab as rl
from reachlab.body import pinocchio_backend as backend

#: category → functions (file suffix, name, "cum" or "own" time); categories do not overlap (the
#: derivative chain rule's callers are counted by their own time only)
CATEGORIES = (
    ("RNEA derivatives: Python around the C++ call", (("pinocchio_backend.py", "rnea_derivatives", "cum"),)),
    ("chain rule of ∂τ to the parameters (d_tau, Pᵀ M P)", (("evaluate.py", "d_tau", "own"),
                                                          ("evaluate.py", "_to_anatomical", "own"))),
    ("COM and hand Jacobians (per-node Pinocchio)", (("pinocchio_backend.py", "com_and_jacobian", "cum"),
                                                   ("pinocchio_backend.py", "frame_position_and_jacobian", "cum"))),
    ("normal equations, term rows and Jacobians (problem.py, own)", (("problem.py", "normal_equations", "own"),
                                                                    ("problem.py", "<genexpr>", "own"),
                                                                    ("problem.py", "term_rows", "own"))),
    ("LM damped steps (linear solves)", (("optimiser.py", "_damped_step", "cum"),)),
    ("final 1 ms trajectory: inverse_dynamics", (("inverse.py", "inverse_dynamics", "cum"),)),
    ("final 1 ms trajectory: per-sample RNEA for the metrics", (("pinocchio_backend.py", "rnea", "cum"),)),
    ("final 1 ms trajectory: the pandas table", (("schema.py", "trajectory_table", "cum"),)),
    ("threadpoolctl set-up", (("threadpoolctl.py", "__init__", "cum"),)),
)


def _time(stats, file_suffix, name, kind):
    col = 3 if kind == "cum" else 2
    return sum(v[col] for (f, _, n), v in stats.stats.items() if f.endswith(file_suffix) and n == name)


class Recorder:
    """Wraps ``backend.rnea_derivatives`` to keep the states it is called on."""

    def __init__(self):
        self.calls, self._orig = [], backend.rnea_derivatives

    def __call__(self, model, data, q, v, a):
        self.calls.append((q.copy(), v.copy(), a.copy()))
        return self._orig(model, data, q, v, a)


def bare_derivatives_s(model, calls, repeats: int = 5) -> float:
    """Best-of-``repeats`` seconds of a bare ``computeRNEADerivatives`` loop over all recorded nodes."""
    data, best = model.createData(), np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for q, v, a in calls:
            for t in range(q.shape[0]):
                pin.computeRNEADerivatives(model, data, q[t], v[t], a[t])
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=20)
    a = ap.parse_args()
    body = rl.build_body(rl.Subject(68.59, 1.6912, "mixed"))
    res = rl.simulate(body, "high", "power+com")  # warm-up: imports, caches
    walls = []
    for _ in range(a.runs):
        t0 = time.perf_counter()
        rl.simulate(body, "high", "power+com")
        walls.append(time.perf_counter() - t0)
    rec = Recorder()
    backend.rnea_derivatives = rec
    try:
        prof = cProfile.Profile()
        prof.enable()
        for _ in range(a.runs):
            rl.simulate(body, "high", "power+com")
        prof.disable()
    finally:
        backend.rnea_derivatives = rec._orig
    stats = pstats.Stats(prof)
    total = _time(stats, "simulate.py", "simulate", "cum") / a.runs
    nodes = sum(c[0].shape[0] for c in rec.calls) / a.runs
    bare = bare_derivatives_s(body.model, rec.calls) / a.runs
    print(f"rl.simulate(body, 'high', 'power+com'), paper formulation: {res.iterations} LM iterations, "
          f"{len(rec.calls) // a.runs} derivative evaluations × {nodes * a.runs / len(rec.calls):.0f} nodes")
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; wall without profiler: "
          f"best {min(walls):.4f} s, median {np.median(walls):.4f} s ({a.runs} runs)")
    print(f"under cProfile: {total:.4f} s per simulation (profiler overhead included)\n")
    rows = [("computeRNEADerivatives itself (bare loop, same states)", bare)]
    counted = bare
    for label, funcs in CATEGORIES:
        t = sum(_time(stats, *fn) for fn in funcs) / a.runs
        if label.startswith("RNEA derivatives"):
            t -= bare
        rows.append((label, t))
        counted += t
    rows.append(("everything else (controller basis, cost terms, projection, rest of the table…)", total - counted))
    for label, t in rows:
        print(f"{label:80s} {t * 1e3:8.2f} ms  {t / total:6.1%}")
    print(f"RNEA-derivative work (the C++ call) under cProfile: {bare / total:.1%} of the simulation; without the "
          f"profiler {bare / np.median(walls):.1%} of the median wall ({bare / min(walls):.1%} of the best)")


if __name__ == "__main__":
    main()
