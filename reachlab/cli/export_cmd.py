"""``reachlab export``: joint angles, moments, COM and hand of a processed or simulations folder for OpenSim."""
from __future__ import annotations

from pathlib import Path

import typer
from rich.markup import escape

from reachlab.cli.common import console, emit_table, err_console, user_errors


def command(
    folder: Path = typer.Argument(..., help="A processed folder (reachlab ingest: every ok trial) or a simulations "
                                  "folder (reachlab simulate: every succeeded run)."),
    fmt: str = typer.Option("mot", "--format", help="mot (angles .mot in degrees, moments/COM/hand .sto), sto "
                            "(all .sto), csv (plain CSV in SI, units in the column names) or trc (angles .mot, "
                            "moments .sto, COM and hand as the points of a .trc in mm)."),
    frame: str = typer.Option("reachlab", "--frame", help="Frame of the COM and hand: reachlab (x anterior, y left, "
                              "z up) or opensim (x anterior, y up, z right); stated in every file and in index.csv."),
    out: Path = typer.Option(..., "--out", help="Output directory (created; files of the same names are replaced)."),
):
    """Export joint angles (.mot, degrees), net joint moments, COM and hand trajectories (.sto) or CSV for OpenSim."""
    from reachlab.io.atomic import check_writable
    from reachlab.study.export import export

    check_writable(out)

    with user_errors():
        res = export(folder, out_dir=out, fmt=fmt, frame=frame)
    for item, reason in res.skipped:
        err_console.print(f"warning: skipped {escape(item)}: {escape(reason)}")
    rows = [[item, ", ".join(p.name for p in paths)] for item, paths in res.written]
    what = "trial" if res.kind == "processed" else "run"
    n = f"{len(res.items)} {what}{'' if len(res.items) == 1 else 's'}"
    emit_table(f"reachlab export — {n} of {folder} → {out}", [what, "files"], rows)
    console.print(f"wrote {len(res.files)} files (format {res.format}) for {n} ({res.kind} folder) "
                  f"to {escape(str(out))}" + (f"; {len(res.skipped)} skipped" if res.skipped else ""))
    console.print(f"index: {escape(str(out / 'index.csv'))} (file → trial or run); frame {frame.lower()}")
