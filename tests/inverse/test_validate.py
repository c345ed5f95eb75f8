import pytest

from reachlab.errors import ParameterError
from reachlab.inverse.validate import comparators, held_out_table, leave_one_target_out
from tests.inverse.conftest import TRUE_WEIGHTS


def test_comparators_are_single_terms_and_the_paper_strategies():
    c = comparators(["power", "com"])
    assert c["single:power"] == {"power": 1.0} and c["single:com"] == {"com": 1.0}
    assert c["paper:error"] is None and c["paper:power+com"] == {"power": 0.5, "com": 0.5}


def test_true_mix_predicts_better_than_every_comparator(body, true_reference):
    table = held_out_table(body, TRUE_WEIGHTS, [true_reference])
    d = dict(zip(table["model"], table["discrepancy"]))
    assert d["fitted"] < 1e-4
    assert all(v > 10 * d["fitted"] + 1e-3 for k, v in d.items() if k != "fitted"), d
    assert set(table.columns) == {"subject", "target", "model", "discrepancy", "converged"}


def test_leave_one_target_out_needs_two_targets(body, true_reference):
    with pytest.raises(ParameterError, match="at least 2 targets"):
        leave_one_target_out(body, [true_reference], "power,com")
