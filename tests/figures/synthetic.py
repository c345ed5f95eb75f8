"""A small synthetic study (trajectories, metrics, tables) shared by the figure and report tests.

Motions are minimum-jerk blends from neutral standing to a per-strategy final posture near the
protocol posture of each target; inverse dynamics and the trajectory table are the real ones.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

import reachlab as rl
from reachlab.body.targets import target_posture
from reachlab.figures import StudyCurves
from reachlab.signals.metrics import movement_metrics
from reachlab.trajectory.schema import columns, trajectory_table, vector

PLUGIN = "smooth_plugin"
COSTS = ("error", "power", "com", "power+com", PLUGIN)
#: per cost: (fraction of the target trunk flexion taken by the hip, knee flexion, ankle flexion, ankle
#: abduction (rad; lumbar rotation twice that))
_SHAPES = {"error": (1.0, 0.0, 0.0, 0.12), "power": (0.8, 0.15, -0.07, 0.04), "com": (0.6, 0.35, -0.17, -0.02),
           "power+com": (0.7, 0.25, -0.12, 0.01), PLUGIN: (0.9, 0.1, -0.05, 0.08)}


def _min_jerk(t, duration):
    tau = np.clip(t / duration, 0, 1)
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    sd = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / duration
    sdd = (60 * tau - 180 * tau**2 + 120 * tau**3) / duration**2
    return s, sd, sdd


def final_posture(body, target, cost, *, jitter=0.0, rng=None):
    """Final joint angles (36,) for a strategy; ``jitter`` scales random per-trial variation."""
    q = target_posture(body, target)
    hip_frac, knee, ankle, lateral = _SHAPES[cost]
    names = body.dof_names
    hip = q[names.index("hip_flex")]
    q[names.index("hip_flex")] = hip * hip_frac
    q[names.index("lumbar_flex")] = -hip * (1 - hip_frac)
    q[names.index("knee_flex")] = knee
    q[names.index("ankle_flex")] = ankle
    q[names.index("r_elbow_flex")] = -0.1
    q[names.index("ankle_abd")] = lateral
    q[names.index("lumbar_rot")] = 2 * lateral
    if jitter and rng is not None:
        q = q + rng.normal(0, jitter, q.size) * (np.abs(q) > 0)
    return q


def motion_table(body, target, q_final, duration, *, n=90, t0=0.0):
    """Trajectory table of a minimum-jerk joint motion from neutral to ``q_final``."""
    t = np.linspace(0.0, duration, n)
    s, sd, sdd = _min_jerk(t, duration)
    q, qd, qdd = np.outer(s, q_final), np.outer(sd, q_final), np.outer(sdd, q_final)
    dyn = rl.inverse_dynamics(body, q, qd, qdd)
    dt = t[1] - t[0]
    v, a, j = (rl.differentiate(dyn.hand, dt=dt, order=k) for k in (1, 2, 3))
    pos = rl.target_position(body, target, plane="protocol")
    return trajectory_table(t + t0, q, qd, qdd, dyn, pos, hand_velocity=v, hand_acceleration=a, hand_jerk=j)


def jerk_table(start, target_pos, duration, *, n=90, nan_columns=False):
    """Minimum-jerk straight hand path: time + hand columns only (optionally NaN others)."""
    t = np.linspace(0.0, duration, n)
    d = np.asarray(target_pos) - np.asarray(start)
    s, sd, sdd = _min_jerk(t, duration)
    tau = t / duration
    sddd = (60 - 360 * tau + 360 * tau**2) / duration**3
    cols = {"time_s": t}
    for k, ax in enumerate("xyz"):
        cols[f"hand_{ax}_m"] = start[k] + d[k] * s
        cols[f"hand_v{ax}_m_s"] = d[k] * sd
        cols[f"hand_a{ax}_m_s2"] = d[k] * sdd
        cols[f"hand_j{ax}_m_s3"] = d[k] * sddd
    cols["hand_speed_m_s"] = np.linalg.norm(d) * np.abs(sd)
    cols["hand_dist_m"] = np.linalg.norm(d) * (1 - s)
    df = pd.DataFrame(cols)
    if nan_columns:
        df["total_abs_power_W"] = np.nan
        df["com_x_m"] = np.nan
    return df


def build_study(body, *, n_trials=4, seed=3, targets=("high", "middle", "low")):
    """(StudyCurves, metrics DataFrame shaped like a simulation metrics.csv)."""
    rng = np.random.default_rng(seed)
    sims, experiment, rows, positions = {}, {}, [], {}
    for target in targets:
        duration = rl.movement_duration_s(target)
        pos = rl.target_position(body, target, plane="protocol")
        positions[target] = pos
        for cost in COSTS:
            df = motion_table(body, target, final_posture(body, target, cost), duration)
            sims[(target, cost)] = df
            m = movement_metrics(df["time_s"], columns(df, "power"), vector(df, "com"), vector(df, "hand"), pos)
            rows.append(dict(target=target, cost=cost, formulation="synthetic", converged=cost != "com" or
                             target != "low", iterations=12, cpu_s=1.5, p6_norm=0.0, message="synthetic", **m))
        start = vector(sims[(target, "error")], "hand")[0]
        sims[(target, "min-jerk")] = jerk_table(start, pos, duration, nan_columns=target == "middle")
        experiment[target] = [
            motion_table(body, target, final_posture(body, target, "power+com", jitter=0.08, rng=rng),
                         duration * rng.uniform(0.9, 1.1), n=int(rng.integers(60, 80)), t0=float(rng.uniform(1, 3)))
            for _ in range(n_trials)]
    study = StudyCurves(experiment=experiment, simulations=sims, target_positions=positions)
    return study, pd.DataFrame(rows)


_CACHE: dict = {}


def shared_study(body):
    """:func:`build_study` computed once per test session (figures and report tests share it)."""
    key = id(body)
    if key not in _CACHE:
        _CACHE[key] = build_study(body)
    return _CACHE[key]
