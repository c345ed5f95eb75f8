"""reachlab.study.fit_units: the units' cache (keys, digest-checked records, the folder lock).

The units' computations are covered end to end by tests/study/test_fit.py; here the cache
behaviour is checked with a stand-in computation so that it runs in well under a second.
"""
from __future__ import annotations

import dataclasses
import threading
import types
import warnings

import numpy as np
import pytest

from reachlab.io.resumable import CacheWarning
from reachlab.study import fit_units
from reachlab.study.fit_units import UNITS_DIR, FitUnit, load_unit, run_units, slug


def _units():
    base = dict(kind="fit", subject="S01", target="middle", fold="", train=(("middle", ("t1", "t2")),), heldout=(),
                body=(70.0, 1.75, "male"), terms=("power", "com"), method="hypergradient", weights=(1.0, 1.0, 1.0))
    return [FitUnit(**base), FitUnit(**{**base, "subject": "S02"}), FitUnit(**{**base, "kind": "trial", "fold": "t1"})]


@pytest.fixture
def computed(monkeypatch):
    """Replace the units' computation by a quick one that records what ran (and can be held)."""
    seen, inside, go = [], threading.Event(), threading.Event()
    go.set()

    def fake(unit):
        seen.append(unit.stem())
        inside.set()
        go.wait(30)
        return {"key": unit.key(), "kind": unit.kind, "subject": unit.subject, "weights": {"power": 0.25},
                "error": "", "seconds": 0.0}
    monkeypatch.setattr(fit_units, "compute_unit", fake)
    return seen, inside, go


def test_slug():
    assert slug("power+com") == "power_com" and slug("plugins/x.py:My Cost") == "my_cost" and slug("++") == "term"


def test_units_are_stored_and_reused(tmp_path, computed):
    seen, _, _ = computed
    first = run_units(_units() + _units()[:1], tmp_path)
    assert len(seen) == 3 and len(first) == 3 and len(list((tmp_path / UNITS_DIR).glob("*.json"))) == 3
    again = run_units(_units(), tmp_path)
    assert len(seen) == 3 and all(r["cached"] for r in again.values())
    assert load_unit(_units()[0], tmp_path)["weights"] == {"power": 0.25}


def test_an_edited_unit_is_recomputed(tmp_path, computed):
    seen, _, _ = computed
    run_units(_units(), tmp_path)
    path = tmp_path / UNITS_DIR / f"{_units()[1].stem()}.json"
    path.write_text(path.read_text().replace("0.25", "0.75"))
    with pytest.warns(CacheWarning, match=f"{path.name}: cached fit unit does not match its content digest"):
        got = run_units(_units(), tmp_path)
    assert len(seen) == 4 and seen[-1] == _units()[1].stem() and not got[_units()[1].key()]["cached"]
    assert load_unit(_units()[1], tmp_path)["weights"] == {"power": 0.25}


def test_two_concurrent_fits_into_one_folder_compute_each_unit_once(tmp_path, computed):
    """Issue 24 item 4: the second ``fit`` waits for the first's folder lock, then reuses its units."""
    seen, inside, go = computed
    go.clear()
    out = {}
    runs = [threading.Thread(target=lambda i=i: out.setdefault(i, run_units(_units(), tmp_path))) for i in (1, 2)]
    runs[0].start()
    assert inside.wait(30)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the waiting run's FolderBusyWarning
        runs[1].start()
        runs[1].join(1.0)  # time for it to (wrongly) start computing
        go.set()
        for t in runs:
            t.join(30)
    assert sorted(seen) == sorted(u.stem() for u in _units())
    assert all(r["cached"] for r in out[2].values())


def _family(kind="fit", target="middle", **kw):
    base = dict(kind=kind, subject="S01", target=target, fold="", train=((target, ("t1", "t2")),), heldout=(),
                body=(70.0, 1.75, "male"), terms=("power", "com"), method="hypergradient", weights=(1.0, 1.0, 1.0))
    return FitUnit(**{**base, **kw})


@pytest.fixture
def starts(monkeypatch):
    """A stand-in computation: the fit units return weights and x per target, the others record their start."""
    seen = []

    def fake(unit):
        seen.append((unit.kind, unit.target, unit.start))
        rec = {"key": unit.key(), "kind": unit.kind, "subject": unit.subject, "error": "", "seconds": 0.0}
        if unit.kind == "fit":
            w = {"middle": 0.2, "high": 0.6, "low": 0.9}[unit.target]
            rec.update(weights={"power": w, "com": 1 - w}, x={unit.target: [w] * 3})
        if unit.target == "low":
            rec["error"] = "no data"
        return rec
    monkeypatch.setattr(fit_units, "compute_unit", fake)
    return seen


def test_folds_and_comparators_start_from_the_fit_units_solution_after_it(tmp_path, starts):
    units = [_family("trial", fold="t1", train=(("middle", ("t2",)),), heldout=(("middle", ("t1",)),)),
             _family("comparators"), _family("fit")]
    records = run_units(units, tmp_path)
    assert [k for k, _, _ in starts] == ["fit", "trial", "comparators"]  # the fit first, whatever the order given
    for kind, _, start in starts[1:]:
        assert start == ((("power", 0.2), ("com", 0.8)), (("middle", (0.2, 0.2, 0.2)),))
    assert set(records) == {u.key() for u in units} and all(not r["error"] for r in records.values())


def test_a_failed_fit_fails_its_dependents_without_computing_them(tmp_path, starts):
    fold = _family("trial", "low", fold="t4", train=(("low", ("t5",)),), heldout=(("low", ("t4",)),))
    records = run_units([_family("fit", "low", train=(("low", ("t4", "t5")),)), fold], tmp_path)
    assert [k for k, _, _ in starts] == ["fit"]
    assert "the fit unit at target 'low' it starts from failed: no data" in records[fold.key()]["error"]
    assert not list((tmp_path / UNITS_DIR).glob("*trial*"))  # failed: nothing stored, retried next time


def test_loto_start_weights_are_the_mean_of_the_other_targets(tmp_path, starts):
    loto = _family("loto", target="middle", train=(("high", ("t3",)), ("low", ("t4",))),
                   heldout=(("middle", ("t1", "t2")),))
    fits = {"high": {"weights": {"power": 0.6, "com": 0.4}, "x": {"high": [1.0]}, "error": ""},
            "low": {"weights": {"power": 0.2, "com": 0.8}, "x": {"low": [2.0]}, "error": ""},
            "middle": {"weights": {"power": 0.5, "com": 0.5}, "x": {"middle": [3.0]}, "error": ""}}
    started = fit_units._with_start(loto, fits)
    assert started.start[0] == (("power", pytest.approx(0.4)), ("com", pytest.approx(0.6)))
    assert dict(started.start[1]) == {"high": (1.0,), "low": (2.0,), "middle": (3.0,)}
    assert started.key() == loto.key()  # the start follows from the unit's own inputs: not in the key
