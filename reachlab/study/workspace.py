"""Study workspaces: ``data/raw/``, ``data/processed/``, ``reports/`` and a commented ``reachlab.toml``."""
from __future__ import annotations

from pathlib import Path

from reachlab.errors import ParameterError
from reachlab.io.atomic import write_text
from reachlab.settings import default_toml

CONFIG_FILE = "reachlab.toml"
RAW_DIR = Path("data") / "raw"
PROCESSED_DIR = Path("data") / "processed"
REPORTS_DIR = Path("reports")
LAYOUT = (RAW_DIR, PROCESSED_DIR, REPORTS_DIR)
#: inside a reports folder: the simulation runs, the tables (CSV/Markdown/LaTeX) and the figures
SIMULATIONS_DIR, TABLES_DIR, FIGURES_DIR = "simulations", "tables", "figures"
#: inside a reports folder: the outputs of ``reachlab fit`` (``fit.parquet``, its tables in ``tables/``)
FIT_DIR = "fit"


#: the workspace's own settings in its reachlab.toml: one start posture for ``simulate`` and ``compare`` alike
#: (the measured one, as the paper), so ``compare`` reuses the runs ``simulate`` computed
WORKSPACE_SETTINGS = {"simulate": {"initial_posture": (PROCESSED_DIR.as_posix(), (
    "this workspace: every simulation (simulate, compare, sweep, fit) starts from the mean measured standing "
    "posture of the ingested trials, so compare reuses simulate's runs"))}}


def init_workspace(directory, /, *, exist_ok: bool = False) -> Path:
    """Create a study workspace; an existing ``reachlab.toml`` is never overwritten."""
    ws = Path(directory)
    if ws.exists() and not ws.is_dir():
        raise ParameterError(f"workspace: {ws} exists and is not a directory")
    if (ws / CONFIG_FILE).exists() and not exist_ok:
        raise ParameterError(f"workspace: {ws / CONFIG_FILE} already exists (not overwritten)")
    for sub in LAYOUT:
        (ws / sub).mkdir(parents=True, exist_ok=True)
    if not (ws / CONFIG_FILE).exists():
        write_text(ws / CONFIG_FILE, default_toml(WORKSPACE_SETTINGS))
    return ws
