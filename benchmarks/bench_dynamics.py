"""Benchmark: rl.inverse_dynamics vs a bare loop of pinocchio.rnea, T = 600 samples.

Times, alternately in one run (so machine noise hits them alike), a bare ``pinocchio.rnea`` loop,
this checkout's ``rl.inverse_dynamics`` and — with ``--against REV`` (default ``cd678fd``, the
main issue 27 measured; ``--against ''`` to skip) — the ``inverse_dynamics`` of git revision
``REV``: its ``reachlab/dynamics/inverse.py``, ``reachlab/body/forward_kinematics.py`` and
``reachlab/body/pinocchio_backend.py`` read with ``git show`` and imported side by side under
private names.  Prints best and median of each, the ratios to the bare loop, the largest
difference between the two implementations' outputs, and the machine load.

    python benchmarks/bench_dynamics.py                 # against cd678fd, 200 rounds
    python benchmarks/bench_dynamics.py --against HEAD~3 --repeats 400

Acceptance (issue 27): ≤ 1.4× the bare loop.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pinocchio as pin
from _timing import interleaved

import reachlab as rl

ROOT = Path(__file__).resolve().parents[1]
#: modules of the old revision loaded privately, in dependency order, and the import lines they rewrite
_OLD = (("pinocchio_backend", "reachlab/body/pinocchio_backend.py"),
        ("forward_kinematics", "reachlab/body/forward_kinematics.py"),
        ("inverse", "reachlab/dynamics/inverse.py"))
_REWRITES = (("from reachlab.body import pinocchio_backend as backend", "backend = _old['pinocchio_backend']"),
             ("from reachlab.body.forward_kinematics import ", "from _old_forward_kinematics import "))


def old_modules(rev: str) -> dict[str, types.ModuleType]:
    """Revision ``rev``'s backend, forward kinematics and inverse modules, by short name."""
    loaded: dict[str, types.ModuleType] = {}
    for name, path in _OLD:
        src = subprocess.run(["git", "-C", str(ROOT), "show", f"{rev}:{path}"], check=True,
                             capture_output=True, text=True).stdout
        for old, new in _REWRITES:
            src = src.replace(old, new)
        mod = types.ModuleType(f"_old_{name}")
        mod.__dict__["_old"] = loaded
        sys.modules[mod.__name__] = mod  # dataclasses and `from _old_x import` resolve through it
        exec(compile(src, f"{rev}:{path}", "exec"), mod.__dict__)
        loaded[name] = mod
    return loaded


def old_inverse_dynamics(rev: str):
    """``inverse_dynamics`` of revision ``rev`` (its inverse, forward kinematics and backend modules)."""
    return old_modules(rev)["inverse"].inverse_dynamics


def max_relative_difference(a, b) -> float:
    """Largest |a − b| / max|b| over τ, power, COM, hand and landmarks."""
    fields = ("tau", "power", "total_abs_power", "com", "hand", "landmarks")
    return max(float(np.abs(getattr(a, f) - getattr(b, f)).max() / np.abs(getattr(b, f)).max()) for f in fields)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--against", default="cd678fd", metavar="REV", help="git revision to time side by side")
    ap.add_argument("--repeats", type=int, default=200, help="alternating rounds")
    ap.add_argument("-T", type=int, default=600, help="samples")
    a = ap.parse_args()
    T = a.T
    body = rl.build_body(rl.Subject(68.59, 1.6912, "mixed"))
    rng = np.random.default_rng(0)
    q, qd, qdd = (rng.uniform(-0.5, 0.5, (T, 36)) for _ in range(3))
    model, data = body.model, body.model.createData()
    qt, vt, at = body.to_tree(q), body.to_tree(qd), body.to_tree(qdd)

    def bare():
        out = np.empty((T, model.nv))
        for i in range(T):
            out[i] = pin.rnea(model, data, qt[i], vt[i], at[i])
        return out

    fns = {"bare pinocchio.rnea loop": bare,
           "rl.inverse_dynamics (this checkout)": lambda: rl.inverse_dynamics(body, q, qd, qdd, data=data)}
    if a.against:
        old = old_inverse_dynamics(a.against)
        fns[f"rl.inverse_dynamics ({a.against})"] = lambda: old(body, q, qd, qdd, data=data)
    for fn in fns.values():
        fn()
    load_before = os.getloadavg()[0]
    times = dict(zip(fns, interleaved(list(fns.values()), repeats=a.repeats)))
    print(f"T = {T} samples, 36 DoF, pinocchio {pin.__version__}; {a.repeats} alternating rounds; "
          f"load average {load_before:.1f} → {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    (b_best, b_med) = times["bare pinocchio.rnea loop"]
    print(f"{'':38s} {'best ms':>9s} {'median ms':>10s} {'best/bare':>10s} {'median/bare':>12s}")
    for name, (best, med) in times.items():
        print(f"{name:38s} {best * 1e3:9.3f} {med * 1e3:10.3f} {best / b_best:9.2f}× {med / b_med:11.2f}×")
    print(f"bare loop: {b_best / T * 1e6:.2f} µs/sample; inverse_dynamics = τ, passive, power, COM, 17 landmarks")
    if a.against:
        new_best, new_med = times["rl.inverse_dynamics (this checkout)"]
        old_best, old_med = times[f"rl.inverse_dynamics ({a.against})"]
        diff = max_relative_difference(rl.inverse_dynamics(body, q, qd, qdd), old(body, q, qd, qdd))
        print(f"this checkout / {a.against}: best {new_best / old_best:.2f}×   median {new_med / old_med:.2f}×;"
              f"   outputs differ by ≤ {diff:.1e} relative")
    print("acceptance (issue 27): inverse_dynamics ≤ 1.4× the bare loop")


if __name__ == "__main__":
    main()
