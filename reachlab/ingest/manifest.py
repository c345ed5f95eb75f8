"""The ingest manifest (``manifest.json``): what was read, with which settings, what came out.

::

    {"format": "reachlab-ingest-manifest 1", "reachlab_version": "0.1.0",
     "config": {"ingest": {...}}, "inputs": {"subjects.csv": "<sha256>", <static files>: ...},
     "sources": {"S01_high_1.txt": {"sha256": "...", "trial_id": "S01_high_1", "ok": true,
                                    "output": "trajectories/S01_high_1.parquet", "error": ""}, ...},
     "outputs": ["trials.parquet", "subject_means.parquet", "target_summary.parquet"]}

A source is up to date when it was processed successfully, the run key (version,
configuration, subjects/static hashes) and its own SHA-256 are unchanged and its output file
exists.  Failed trials are never up to date: they are retried on every run (the cause may have
been the environment — a full disk, an unreachable network share, memory — rather than the trial).

Units
-----
None.
"""
from __future__ import annotations

import json
from pathlib import Path

from reachlab.ingest.layout import MANIFEST_FILE, TRAJECTORY_DIR
from reachlab.io import atomic

FORMAT = "reachlab-ingest-manifest 1"


def run_key(manifest: dict) -> tuple:
    """What invalidates every source at once: version, configuration, subjects/static hashes."""
    return (manifest.get("format"), manifest.get("reachlab_version"),
            json.dumps(manifest.get("config"), sort_keys=True), json.dumps(manifest.get("inputs"), sort_keys=True))


def read_manifest(out_dir, /) -> dict | None:
    """The previous run's manifest, or ``None`` (absent or unreadable: everything is recomputed)."""
    path = Path(out_dir) / MANIFEST_FILE
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) and data.get("format") == FORMAT else None


def write_manifest(out_dir, manifest: dict, /) -> Path:
    """Write ``manifest.json`` atomically (sorted keys, stable layout)."""
    return atomic.write_text(Path(out_dir) / MANIFEST_FILE, json.dumps(manifest, indent=1, sort_keys=True) + "\n")


def remove_stale_temporaries(out_dir, /) -> list[Path]:
    """Delete the temporary files a killed run left in ``out_dir`` and its trajectories.

    Only temporaries whose writer is dead (or not named by :mod:`reachlab.io.atomic`) go; a live
    process's temporary is kept (see :func:`reachlab.io.atomic.remove_stale_temporaries`).

    Parameters
    ----------
    out_dir : the processed folder.
    """
    return [p for d in (Path(out_dir), Path(out_dir) / TRAJECTORY_DIR) for p in atomic.remove_stale_temporaries(d)]
