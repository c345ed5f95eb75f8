"""Benchmark: inverse dynamics of 50 random states, reachlab (Pinocchio RNEA) vs MuJoCo ``mj_inverse``.

MuJoCo runs the MJCF written by ``reachlab.body.export.to_mjcf`` (springs, dampers and limits
off: the rigid-body part, the same quantity as the bare RNEA loop).  Prints the times side by side
(best and median of interleaved repeats) and the largest per-state relative difference
‖τ_mujoco − τ_reachlab‖ / ‖τ_reachlab‖ (acceptance < 1e-6).
"""
from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
from _timing import interleaved

import reachlab as rl
from reachlab.body.export import export_coordinates, to_mjcf


def main(n: int = 50):
    body = rl.build_body(rl.Subject(68.59, 1.6912, "mixed"))
    rng = np.random.default_rng(0)
    q, qd, qdd = rng.uniform(-1, 1, (n, 36)), rng.uniform(-3, 3, (n, 36)), rng.uniform(-30, 30, (n, 36))
    idx = export_coordinates(body)
    qf, vf, af = q[:, idx], qd[:, idx], qdd[:, idx]
    mm = mujoco.MjModel.from_xml_string(to_mjcf(body))
    bit = mujoco.mjtDisableBit
    mm.opt.disableflags |= bit.mjDSBL_SPRING | bit.mjDSBL_DAMPER | bit.mjDSBL_CONSTRAINT
    md = mujoco.MjData(mm)
    data = body.model.createData()

    def reachlab_id():
        return rl.inverse_dynamics(body, q, qd, qdd, data=data).tau_active

    def pinocchio_rnea():
        qt, vt, at = body.to_tree(q), body.to_tree(qd), body.to_tree(qdd)
        return body.from_tree(np.array([pin.rnea(body.model, data, qt[t], vt[t], at[t]) for t in range(n)]))

    def mujoco_inverse():
        out = np.empty((n, 36))
        for t in range(n):
            md.qpos[:], md.qvel[:], md.qacc[:] = qf[t], vf[t], af[t]
            mujoco.mj_inverse(mm, md)
            out[t] = md.qfrc_inverse
        return out

    ref = reachlab_id()
    rel = np.linalg.norm(mujoco_inverse() - ref[:, idx], axis=1) / np.linalg.norm(ref, axis=1)
    rel_rnea = np.linalg.norm(pinocchio_rnea() - ref, axis=1) / np.linalg.norm(ref, axis=1)
    timings = interleaved([reachlab_id, pinocchio_rnea, mujoco_inverse], repeats=50)
    print(f"{n} random states, 36 DoF, pinocchio {pin.__version__}, mujoco {mujoco.__version__}")
    for label, (best, med) in zip(("rl.inverse_dynamics (RNEA + COM, landmarks)", "bare pinocchio.rnea loop",
                                   "mujoco.mj_inverse loop (exported MJCF)"), timings):
        print(f"{label:<44}: best {best * 1e3:7.3f} ms   median {med * 1e3:7.3f} ms   "
              f"({best / n * 1e6:6.2f} µs/state)")
    print(f"max relative difference ‖τ_mujoco − τ_reachlab‖/‖τ_reachlab‖: {rel.max():.3e}   "
          "(acceptance < 1e-6)")
    print(f"max relative difference bare rnea vs rl.inverse_dynamics   : {rel_rnea.max():.3e}")


if __name__ == "__main__":
    main()
