"""``reachlab view``: one self-contained HTML page to watch a study's trials and simulations move.

Layers: :mod:`~reachlab.viewer.clips` (a trajectory table → the body's points and curves),
:mod:`~reachlab.viewer.study` (a processed folder's trials and means, a simulations folder's runs),
:mod:`~reachlab.viewer.plates` and :mod:`~reachlab.viewer.markers` (a trial's force plates; a marker trial's measured
and model markers, solved again by the ingest's code), :mod:`~reachlab.viewer.source` (what a folder is),
:mod:`~reachlab.viewer.pack` (compressed data) and
:mod:`~reachlab.viewer.page` (the HTML page with the inlined script).
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from reachlab.viewer.page import write_page
from reachlab.viewer.source import detect, study_clips

__all__ = ["VIEWER_FILE", "build_viewer"]

#: the viewer's file name in a reports folder (``reachlab report``) or a viewed folder (``reachlab view``)
VIEWER_FILE = "viewer.html"


def build_viewer(path, out, /, *, processed=None, sim_dir=None, subjects_csv=None, fit_table=None,
                 fit_file: str | None = None, title: str | None = None) -> Path:
    """Write the viewer of the study folder ``path`` to ``out`` (see :mod:`reachlab.viewer.source`);
    ``processed`` / ``sim_dir`` replace the processed and simulations folders that ``path`` names."""
    src = detect(path, processed=processed, fit_file=fit_file)
    if sim_dir is not None:
        src = replace(src, sim_dir=Path(sim_dir))
    clips = study_clips(src, subjects_csv=subjects_csv, fit_table=fit_table)
    synthetic = any(bool(c.info.get("synthetic")) for c in clips)
    n_trials = sum(c.info.get("kind") == "trial" for c in clips)
    n_sims = sum(c.info.get("kind") == "sim" for c in clips)
    footer = (f"reachlab view of {Path(path)} ({src.kind}): {n_trials} trials, {n_sims} simulations"
              + (f" ({src.formulation}, target plane {src.target_plane})" if n_sims else ""))
    return write_page(clips, out, title=title or f"reachlab — {Path(path).resolve().name}", synthetic=synthetic,
                      footer=footer)
