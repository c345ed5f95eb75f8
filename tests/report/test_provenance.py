"""reachlab.report.provenance: versions, input hashes and flags of a report."""
from __future__ import annotations

import hashlib

import pytest

from reachlab.errors import ReachlabError
from reachlab.report import make_provenance
from tests.report.conftest import CONFIG


def test_provenance_versions_and_hashes(tmp_path):
    f = tmp_path / "metrics.csv"
    f.write_text("a,b\n1,2\n")
    prov = make_provenance(CONFIG, inputs={"metrics": f, "dir": tmp_path}, date="2024-01-01")
    assert {"reachlab", "numpy", "scipy", "pandas", "pinocchio", "statsmodels", "matplotlib"} <= set(prov["versions"])
    assert prov["input_hashes"]["metrics"] == hashlib.sha256(f.read_bytes()).hexdigest()
    assert len(prov["input_hashes"]["dir"]) == 64 and prov["date"] == "2024-01-01"
    assert prov["synthetic_data"] is False and prov["config"] is CONFIG
    with pytest.raises(ReachlabError, match="existing file"):
        make_provenance(CONFIG, inputs=[tmp_path / "missing.csv"])
    with pytest.raises(ReachlabError, match="bool"):
        make_provenance(CONFIG, synthetic_data="yes")
