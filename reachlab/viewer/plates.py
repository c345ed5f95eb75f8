"""A processed trial's force plates on its clock, in the model's world: the net ground reaction and its COP.

The plate file is found and read as the ingest found and read it (the ``force_plates`` pattern, time offset and
plate names recorded in the processed folder's manifest; :func:`reachlab.ingest.plates.find_plate_file`,
:func:`~reachlab.ingest.plates.read_plate_file`, :func:`reachlab.ingest.lab_plates.select_plates`).  Plates in
a lab frame (a C3D's FORCE_PLATFORM) are put in the model's world with the lab frame the ingest placed the body
with (marker trials, ``ingest.ankle_lab_m``), which the processed trial's file records
(:func:`reachlab.ingest.layout.trial_lab_frame`); a lab-frame plate without it is not shown, and the reason is
returned instead.  Used by the viewer (the GRF vector at the COP) and the per-trial pages
(:mod:`reachlab.study.trial_plots`).

Units
-----
s, m, N (model world: x anterior, y left, z up, origin on the floor below the ankle).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from reachlab.dynamics.ground import cop_combined, total_ground_force
from reachlab.errors import ReachlabError
from reachlab.ingest.lab_plates import place_plates, select_plates
from reachlab.ingest.manifest import read_manifest
from reachlab.ingest.plates import find_plate_file, read_plate_file
from reachlab.io.plate_table import plate_format

#: the plate-file pattern when the manifest records none (the synthetic plates' layout)
DEFAULT_PATTERN = "plates/{stem}_grf.mot"


def ingest_config(processed_dir, /) -> dict:
    """The ``[ingest]`` settings the processed folder was made with (its manifest), ``{}`` if unknown."""
    manifest = read_manifest(processed_dir) or {}
    return dict((manifest.get("config") or {}).get("ingest") or {})


def trial_plates(raw_dir, source: str, time_s, cfg: dict, /, *, lab=None) -> list | None:
    """The plates of the trial file ``source`` (in ``raw_dir``) resampled to ``time_s``, model world (lab-frame
    plates through ``lab``, the trial's :class:`~reachlab.kinematics.lab.LabFrame`:
    :func:`reachlab.ingest.layout.trial_lab_frame`); None when the trial has no plate file.

    Raises
    ------
    ReachlabError
        The file cannot be read, is in a lab frame and ``lab`` is None, names no loaded plate, or does not
        cover the trial.
    """
    path = find_plate_file(Path(raw_dir) / str(source), pattern=cfg.get("force_plates") or DEFAULT_PATTERN)
    if path is None:
        return None
    described = None if not cfg.get("plate_format") else plate_format(cfg["plate_format"])
    raw = read_plate_file(path, allow_truncated=bool(cfg.get("allow_truncated_c3d")), plate_format=described)
    plates, _ = select_plates(place_plates(raw, lab, source=path),
                              names=tuple(cfg.get("plates") or ()), source=path)
    offset = float(cfg.get("plate_time_offset_s") or 0.0)
    t = np.asarray(time_s, dtype=float)
    return [p.delayed(offset).resampled(t) for p in plates]


def grf_curves(raw_dir, source: str, time_s, cfg: dict, /, *, lab=None) -> tuple[dict, str]:
    """``({cop_x_m, cop_y_m, grf_x_N, grf_y_N, grf_z_N} → (T,), note)``: the net ground reaction at the net COP
    (``{}`` and the reason when not shown; the COP held where unloaded); ``lab`` as :func:`trial_plates`."""
    try:
        plates = trial_plates(raw_dir, source, time_s, cfg, lab=lab)
    except ReachlabError as exc:
        return {}, f"force plates not shown: {exc}"
    if plates is None:
        return {}, ""
    force, cop = total_ground_force(plates), cop_combined(plates)
    ok = np.isfinite(cop[:, 0]) & np.isfinite(cop[:, 1])
    if not ok.any():
        return {}, "force plates not shown: no loaded sample"
    idx = np.maximum.accumulate(np.where(ok, np.arange(len(ok)), 0))
    idx[: int(np.argmax(ok))] = int(np.argmax(ok))
    cop = cop[idx]
    return {"cop_x_m": cop[:, 0], "cop_y_m": cop[:, 1], "grf_x_N": force[:, 0], "grf_y_N": force[:, 1],
            "grf_z_N": force[:, 2]}, ""
