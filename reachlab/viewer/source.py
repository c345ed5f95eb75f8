"""Which folder the viewer was pointed at, and the clips it holds: ``reachlab view PATH``.

``PATH`` may be a processed folder (``trials.parquet``), a simulations folder (``runs/``), a comparison's
reports folder (``compare.json``: its reference processed folder and its simulations), a workspace (its
``reports/``) or a fit's output folder (its table given as ``fit_table``, with the processed folder it was
fitted on: each subject × target's fitted weights are shown with its mean reach).

Units
-----
m, s (see :mod:`reachlab.viewer.clips`).
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from reachlab.errors import FileFormatError, ParameterError
from reachlab.ingest.layout import TRIALS_FILE
from reachlab.viewer.study import RUNS_DIR, find_subjects, simulation_clips, trial_clips

#: the comparison record written by ``reachlab compare`` in its reports folder
COMPARE_FILE = "compare.json"


@dataclass(frozen=True)
class Source:
    """What ``PATH`` is (``kind``: processed, simulations, comparison, fit) and where its parts are."""

    kind: str
    processed: Path | None = None
    sim_dir: Path | None = None
    formulation: str = "paper"
    target_plane: str = "protocol"


def _comparison(reports: Path) -> Source:
    path = reports / COMPARE_FILE
    try:
        rec = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise FileFormatError(f"unreadable comparison record ({exc}); expected the JSON 'reachlab compare' writes",
                              path=path) from None
    ref = rec.get("reference")
    processed = Path(ref) if isinstance(ref, str) and (Path(ref) / TRIALS_FILE).is_file() else None
    sim = Path(rec["sim_dir"]) if rec.get("sim_dir") else reports / "simulations"
    settings = rec.get("simulation") or {}
    return Source("comparison", processed, sim if (sim / RUNS_DIR).is_dir() else None,
                  str(settings.get("formulation", "paper")), str(settings.get("target_plane", "protocol")))


def detect(path, /, *, processed=None, fit_file: str | None = None) -> Source:
    """The :class:`Source` of ``path`` (module docstring); ``processed`` overrides the processed folder."""
    path = Path(path)
    if not path.exists():
        raise ParameterError(f"PATH: expected a processed, simulations, comparison or fit folder, got {path} "
                             "(no such file or folder)")
    if (path / COMPARE_FILE).is_file():
        src = _comparison(path)
    elif (path / "reports" / COMPARE_FILE).is_file():
        src = _comparison(path / "reports")
    elif (path / TRIALS_FILE).is_file():
        src = Source("processed", path)
    elif (path / RUNS_DIR).is_dir():
        src = Source("simulations", sim_dir=path)
    elif fit_file and (path / fit_file).is_file():
        src = Source("fit")
    else:
        raise ParameterError(f"PATH: expected a processed folder ({TRIALS_FILE}), a simulations folder "
                             f"({RUNS_DIR}/), a comparison ({COMPARE_FILE}) or a fit ({fit_file}), got {path}")
    if processed is not None:
        src = Source(src.kind, Path(processed), src.sim_dir, src.formulation, src.target_plane)
    if src.kind == "fit" and src.processed is None:
        raise ParameterError(f"--processed: a fit folder ({path}) is shown over the processed folder it was fitted "
                             "on; expected --processed DIR, got none")
    return src


def _weights_text(row) -> str:
    parts = [f"{k[2:]} {v:.3g}" for k, v in row.items() if k.startswith("w_") and isinstance(v, (int, float))]
    return "fitted weights: " + (", ".join(parts) if parts else "–")


def _with_fit(clips, fit_table: pd.DataFrame) -> None:
    rows = {(str(r["subject"]), str(r["target"])): r for r in fit_table.to_dict("records")}
    for c in clips:
        r = rows.get((c.info.get("subject"), c.info.get("target")))
        if r is not None and c.info.get("kind") == "mean":
            c.info["warnings"] = _weights_text(r)


def study_clips(src: Source, /, *, subjects_csv=None, fit_table: pd.DataFrame | None = None) -> list:
    """The clips of ``src``: the processed folder's trials and means, then the simulations."""
    clips = []
    if src.processed is not None:
        subjects_csv = subjects_csv if subjects_csv is not None else find_subjects(src.processed)
        clips += trial_clips(src.processed, subjects_csv=subjects_csv, target_plane=src.target_plane)
    if src.sim_dir is not None:
        clips += simulation_clips(src.sim_dir, formulation=src.formulation, target_plane=src.target_plane)
    if fit_table is not None:
        _with_fit(clips, fit_table)
    if not clips:
        raise ParameterError(f"{src.processed or src.sim_dir}: nothing to view (no ok reach trial, no simulation)")
    return clips
