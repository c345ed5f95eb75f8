"""Benchmark: rl.inverse_dynamics vs a bare loop of pinocchio.rnea, T = 600 samples.

Prints both timings (best of several repeats, same model, same run) and their ratio.
Aim ≤ 1.5×, acceptance ≤ 2×.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin
from _timing import interleaved

import reachlab as rl


def main(T: int = 600):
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

    def full():
        return rl.inverse_dynamics(body, q, qd, qdd, data=data)

    bare(); full()
    (b_best, b_med), (f_best, f_med) = interleaved([bare, full])
    print(f"T = {T} samples, 36 DoF, pinocchio {pin.__version__}")
    print(f"bare pinocchio.rnea loop : best {b_best * 1e3:7.3f} ms   median {b_med * 1e3:7.3f} ms   "
          f"({b_best / T * 1e6:.2f} µs/sample)")
    print(f"rl.inverse_dynamics      : best {f_best * 1e3:7.3f} ms   median {f_med * 1e3:7.3f} ms   "
          f"(τ, passive, power, COM, 17 landmarks)")
    print(f"ratio inverse_dynamics / bare rnea: best {f_best / b_best:.2f}×   median {f_med / b_med:.2f}×"
          f"   (aim ≤ 1.5×, acceptance ≤ 2×)")


if __name__ == "__main__":
    main()
