"""``reachlab model``: print the body model built for a subject."""
from __future__ import annotations

import typer

from reachlab.cli.common import console, emit_table, subject_from_options, user_errors


def model_summary(body) -> dict:
    """Numbers shown by ``reachlab model``: segments, total mass, COM height, targets."""
    import numpy as np

    from reachlab.body.targets import movement_duration_s, target_position
    from reachlab.dynamics.inverse import inverse_dynamics
    from reachlab.vocabulary import TARGETS

    z = np.zeros((1, body.n_dof))
    com = inverse_dynamics(body, z, z, z).com[0]
    return {
        "segments": body.segment_table(),
        "total_mass_kg": body.total_mass_kg,
        "com_height_m": float(com[2]),
        "targets": {t: (target_position(body, t), movement_duration_s(t)) for t in TARGETS},
    }


def command(
    mass: float = typer.Option(68.59, "--mass", help="Body mass, kg."),
    height: float = typer.Option(1.6912, "--height", help="Stature, m."),
    sex: str = typer.Option("mixed", "--sex", help="male, female or mixed (the paper's 7:8 average)."),
):
    """Print the 12-segment body model: segment masses, lengths, COM, targets."""
    from reachlab.body.model import build_body

    with user_errors():
        subj = subject_from_options(mass, height, sex)
        body = build_body(subj)
        s = model_summary(body)
    emit_table(f"reachlab body model — {subj.sex}, {subj.mass_kg:g} kg, {subj.height_m:g} m",
               ("segment", "mass (kg)", "length (m)", "COM from frame origin (m)"),
               [(r.segment, f"{r.mass_kg:.3f}", f"{r.length_m:.4f}", f"{r.com_local_z_m:+.4f}")
                for r in s["segments"].itertuples()], justify={1: "right", 2: "right", 3: "right"})
    console.print(f"total model mass: {s['total_mass_kg']:.3f} kg (feet excluded; thigh and shank doubled)")
    console.print(f"standing COM height: {s['com_height_m']:.4f} m "
                  f"({s['com_height_m'] / subj.height_m:.3f} × stature)")
    for t, (pos, dur) in s["targets"].items():
        console.print(f"target {t:<6}: x = {pos[0]:.4f} m, y = {pos[1]:.4f} m, z = {pos[2]:.4f} m; "
                      f"duration {dur:.3f} s")
