"""reachlab.study.workspace: the study folder's names and init_workspace."""
from __future__ import annotations

from pathlib import Path

import pytest

from reachlab.errors import ParameterError
from reachlab.study import workspace as ws


def test_the_layout():
    assert ws.LAYOUT == (Path("data/raw"), Path("data/processed"), Path("reports")) and ws.CONFIG_FILE == "reachlab.toml"


def test_init_creates_the_folders_and_refuses_to_overwrite(tmp_path):
    root = ws.init_workspace(tmp_path / "study")
    assert all((root / d).is_dir() for d in ws.LAYOUT) and (root / ws.CONFIG_FILE).is_file()
    (root / ws.CONFIG_FILE).write_text("# mine\n")
    with pytest.raises(ParameterError, match=r"reachlab\.toml already exists \(not overwritten\)"):
        ws.init_workspace(root)
    assert ws.init_workspace(root, exist_ok=True) == root and (root / ws.CONFIG_FILE).read_text() == "# mine\n"
    (tmp_path / "file").write_text("")
    with pytest.raises(ParameterError, match="exists and is not a directory"):
        ws.init_workspace(tmp_path / "file")
