"""reachlab.report.inputs: what a report is built from; errors name the problem."""
from __future__ import annotations

import pytest

from reachlab.errors import ReachlabError
from reachlab.report import ReportInputs, make_provenance
from tests.report.conftest import CONFIG


def test_bad_inputs_name_the_problem(tables):
    prov = make_provenance(CONFIG)
    with pytest.raises(ReachlabError, match=r"missing \['input_hashes'"):
        ReportInputs({k: v for k, v in prov.items() if k != "input_hashes"})
    with pytest.raises(ReachlabError, match="unknown"):
        ReportInputs(prov, tables={"table9": tables["table2"]})
    with pytest.raises(ReachlabError, match="value, threshold, passed"):
        ReportInputs(prov, self_checks={"energy": 0.1})
    with pytest.raises(ReachlabError, match="StudyCurves"):
        ReportInputs(prov, study="not a study")


def test_statistics_and_data_are_checked(tables):
    prov = make_provenance({"statistics": {"alpha": 0.01, "correction": "fdr"}})
    assert dict(ReportInputs(prov).statistics) == {"alpha": 0.01, "correction": "fdr"}
    with pytest.raises(ReachlabError, match=r"statistics\['alpha'\].*\(0, 1\)"):
        ReportInputs(prov, statistics={"alpha": 5, "correction": "none"})
    with pytest.raises(ReachlabError, match="correction"):
        ReportInputs(prov, statistics={"alpha": 0.05, "correction": "bonferroni"})
    with pytest.raises(ReachlabError, match=r"data\['subjects'\]"):
        ReportInputs(prov, data={"subjects": -1})
