"""reachlab.settings.compare: the [compare] section (CompareSettings) and the --tost text."""
from __future__ import annotations

import pytest

from reachlab.errors import ReachlabError
from reachlab.settings import CompareSettings
from reachlab.settings.compare import CORRECTIONS, parse_margins
from reachlab.settings.declare import Invalid
from reachlab.stats.corrections import METHODS
from reachlab.vocabulary import PAPER_METRICS


def test_defaults():
    c = CompareSettings()
    assert (c.reference, c.costs, c.correction, c.alpha, c.metrics, c.equivalence_margins) == \
        ("paper", (), "none", 0.05, PAPER_METRICS, None)
    assert set(CORRECTIONS) == set(METHODS)   # every correction offered is one the statistics apply


def test_margins_from_the_command_line_and_from_a_table():
    assert parse_margins("com_ap_mm=20, total_energy_J=10") == {"com_ap_mm": 20.0, "total_energy_J": 10.0}
    for bad in ("com_ap_mm", "com_ap_mm=-3", "com_ap_mm=x", "com_ap_mm=0"):
        with pytest.raises(Invalid, match="METRIC=MARGIN with a positive margin"):
            parse_margins(bad)
    assert CompareSettings(equivalence_margins={"com_ap_mm": 20}).equivalence_margins == {"com_ap_mm": 20.0}
    with pytest.raises(ReachlabError, match=r"compare\.equivalence_margins: expected a table metric = positive margin"):
        CompareSettings(equivalence_margins={"com_ap_mm": 0})


@pytest.mark.parametrize("kwargs, match", [
    (dict(reference=""), r"compare\.reference: expected 'paper' or an ingest output directory, got ''"),
    (dict(alpha=1.0), r"compare\.alpha: expected a number in \(0\.0, 1\.0\), got 1\.0"),
    (dict(correction="bonferroni"), r"compare\.correction: expected one of none, holm, fdr, got 'bonferroni'"),
    (dict(metrics=("com_ap_mm", 3)), r"compare\.metrics: expected a list of strings"),
])
def test_bad_values(kwargs, match):
    with pytest.raises(ReachlabError, match=match):
        CompareSettings(**kwargs)


def test_min_jerk_is_a_reference_motion_not_a_cost(tmp_path):
    from reachlab.settings import load_config

    assert CompareSettings().reference_motions == ("min-jerk",)
    cfg = tmp_path / "reachlab.toml"
    cfg.write_text('[compare]\nreference_motions = ["none"]\n')
    assert load_config(cfg).compare.reference_motions == ("none",)
    cfg.write_text('[compare]\ncosts = ["jerk", "error+jerk"]\n')
    with pytest.raises(ReachlabError, match=r"compare\.costs: expected costs to optimise: minimum jerk is a reference "
                                            r"motion now \(reference_motions = \[\"min-jerk\"\]"):
        load_config(cfg)
    assert CompareSettings(costs=("error+jerk",)).costs == ("error+jerk",)   # the hand-jerk term
    with pytest.raises(ReachlabError, match=r"compare\.reference_motions: expected reference motions among"):
        CompareSettings(reference_motions=("jerk",))


def test_robustness_noise_levels():
    from reachlab.settings.compare import parse_noise_levels

    assert CompareSettings().robustness_noise_rad == (1e-4, 1e-2)   # the default robustness runs: two levels
    assert parse_noise_levels("1e-3, 1e-2") == (1e-3, 1e-2)
    assert CompareSettings(robustness_noise_rad=[1e-3, 1e-3, 0.1]).robustness_noise_rad == (1e-3, 0.1)
    for bad in ([], [0.0], [-1e-3], ["x"], [True]):
        with pytest.raises(ReachlabError, match=r"compare\.robustness_noise_rad: expected a list of start-noise"):
            CompareSettings(robustness_noise_rad=bad)
    with pytest.raises(Invalid, match="comma-separated"):
        parse_noise_levels("1e-3;x")
