"""Profile: where ``rl.simulate(body, "high", "power+com")`` (paper formulation) spends its time.

Runs the simulation ``--runs`` times under cProfile and splits its wall time into: Pinocchio's
``computeRNEADerivatives`` itself (timed separately, alone, on the very states the simulation
evaluated — cProfile cannot see inside the C++ call), the Python around it in
``backend.rnea_derivatives_stacked`` (per-node copies, symmetrising M), the chain rule of those derivatives
to the polynomial parameters (``Evaluation.d_tau``: the gather to anatomical order and the basis products), the COM and hand
Jacobians, the normal equations, the final 1 ms trajectory and metrics, ``threadpoolctl``'s
set-up, and the rest.  Prints seconds per simulation and fractions, and the machine load.

``--against REV`` (default ``cd678fd``; ``''`` to skip) then times the simulation alternately with
this checkout's kernels and with revision ``REV``'s RNEA derivatives, forward kinematics and
``inverse_dynamics`` swapped in (the simulation code itself is this checkout's in both), so the
effect of the kernels on the paper simulation is measured side by side.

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

from _timing import interleaved
from bench_dynamics import old_modules

import reachlab as rl
import reachlab.simulation.outcome as outcome
import reachlab.simulation.problem as problem
from reachlab.body import forward_kinematics as forward
from reachlab.body import pinocchio_backend as backend

#: category → functions (file suffix, name, "cum" or "own" time); categories do not overlap (the
#: derivative chain rule's callers are counted by their own time only)
CATEGORIES = (
    ("RNEA derivatives: Python around the C++ call", (("pinocchio_backend.py", "rnea_derivatives_stacked", "cum"),)),
    ("chain rule of ∂τ to the parameters (d_tau: Pᵀ M P and the basis)", (("evaluate.py", "d_tau", "own"),)),
    ("COM and hand Jacobians (per-node Pinocchio)", (("pinocchio_backend.py", "com_and_jacobian", "cum"),
                                                   ("pinocchio_backend.py", "frame_position_and_jacobian", "cum"))),
    ("normal equations, term rows and Jacobians (problem.py, own)", (("problem.py", "normal_equations", "own"),
                                                                    ("problem.py", "<genexpr>", "own"),
                                                                    ("problem.py", "term_rows", "own"))),
    ("LM damped steps (linear solves)", (("optimiser.py", "_damped_step", "cum"),)),
    ("final 1 ms trajectory: inverse_dynamics", (("inverse.py", "inverse_dynamics", "cum"),)),
    ("final 1 ms trajectory: per-sample RNEA for the metrics", (("pinocchio_backend.py", "rnea", "cum"),)),
    ("final 1 ms trajectory: the pandas table", (("schema.py", "trajectory_table", "cum"),)),
    ("threadpoolctl set-up", (("threadpoolctl.py", "__init__", "cum"), ("threads.py", "one_blas_thread", "cum"))),
)


def _time(stats, file_suffix, name, kind):
    col = 3 if kind == "cum" else 2
    return sum(v[col] for (f, _, n), v in stats.stats.items() if f.endswith(file_suffix) and n == name)


class Recorder:
    """Wraps ``backend.rnea_derivatives_stacked`` to keep the states it is called on."""

    def __init__(self):
        self.calls, self._orig = [], backend.rnea_derivatives_stacked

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


def _kernels(backend_mod, forward_mod, inverse_mod) -> dict:
    """(module, attribute) → function: the kernels the simulation reaches, taken from the given modules."""
    return {(backend, "rnea_derivatives_stacked"): _stacked(backend_mod),
            (forward, "landmarks_and_coms"): forward_mod.landmarks_and_coms,
            (forward, "whole_body_com"): forward_mod.whole_body_com,
            (problem, "landmarks_and_coms"): forward_mod.landmarks_and_coms,
            (problem, "whole_body_com"): forward_mod.whole_body_com,
            (outcome, "landmark_positions"): forward_mod.landmark_positions,
            (outcome, "inverse_dynamics"): inverse_mod.inverse_dynamics}


def _stacked(backend_mod):
    """``rnea_derivatives_stacked`` of a backend module, or one made from an older revision's ``rnea_derivatives``."""
    if hasattr(backend_mod, "rnea_derivatives_stacked"):
        return backend_mod.rnea_derivatives_stacked

    def stacked(model, data, q, v, a):
        tau, dq, dv, da = backend_mod.rnea_derivatives(model, data, q, v, a)
        return tau, np.stack([dq, dv, da], axis=1)
    return stacked


def _install(kernels: dict) -> None:
    for (mod, name), fn in kernels.items():
        setattr(mod, name, fn)


def against(body, rev: str, rounds: int) -> None:
    """Time the simulation with this checkout's kernels and with ``rev``'s, alternately."""
    import reachlab.dynamics.inverse as inverse
    new, old = _kernels(backend, forward, inverse), _kernels(*(old_modules(rev)[k] for k in
                                                               ("pinocchio_backend", "forward_kinematics", "inverse")))

    def run(kernels):
        _install(kernels)
        return rl.simulate(body, "high", "power+com")

    try:
        x_new, x_old = run(new).x, run(old).x
        (n_best, n_med), (o_best, o_med) = interleaved([lambda: run(new), lambda: run(old)], repeats=rounds)
    finally:
        _install(new)
    print(f"\nkernels of this checkout vs {rev} ({rounds} alternating rounds, load average {os.getloadavg()[0]:.1f}):")
    print(f"   this checkout: best {n_best:.4f} s, median {n_med:.4f} s")
    print(f"   {rev:13s}: best {o_best:.4f} s, median {o_med:.4f} s")
    print(f"   ratio: best {n_best / o_best:.2f}×, median {n_med / o_med:.2f}×; "
          f"solutions differ by ≤ {np.abs(x_new - x_old).max():.1e} (parameters)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--against", default="cd678fd", metavar="REV", help="git revision whose kernels to time side by side")
    a = ap.parse_args()
    body = rl.build_body(rl.Subject(68.59, 1.6912, "mixed"))
    res = rl.simulate(body, "high", "power+com")  # warm-up: imports, caches
    walls = []
    for _ in range(a.runs):
        t0 = time.perf_counter()
        rl.simulate(body, "high", "power+com")
        walls.append(time.perf_counter() - t0)
    rec = Recorder()
    backend.rnea_derivatives_stacked = rec
    try:
        prof = cProfile.Profile()
        prof.enable()
        for _ in range(a.runs):
            rl.simulate(body, "high", "power+com")
        prof.disable()
    finally:
        backend.rnea_derivatives_stacked = rec._orig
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
    if a.against:
        against(body, a.against, a.runs)


if __name__ == "__main__":
    main()
