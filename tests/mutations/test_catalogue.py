"""The mutation study's catalogue stays replayable: ≥ 40 bugs over every package, each text found exactly once,
each naming tests that exist (the replay itself is run by hand: tests/MUTATIONS.md)."""
from __future__ import annotations

from collections import Counter
from pathlib import Path

from tests.mutations.catalogue import MUTATIONS
from tests.mutations.replay import ROOT, check


def test_every_planted_bug_applies_once_and_names_existing_tests():
    assert len(MUTATIONS) >= 40 and len({m.id for m in MUTATIONS}) == len(MUTATIONS)
    for m in MUTATIONS:
        check(m)
        assert m.old != m.new and m.tests, m.id
        assert all((ROOT / t.split("::")[0]).exists() for t in m.tests), m.id


def test_the_bugs_are_spread_over_the_packages_weighted_towards_the_pipeline():
    packages = Counter(Path(m.path).parts[1] for m in MUTATIONS)
    for heavy in ("ingest", "synth", "report", "simulation"):
        assert packages[heavy] >= 4, packages
    assert len(packages) >= 10, packages
