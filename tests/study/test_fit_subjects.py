"""reachlab.study.fit_subjects (+ fit_units, fit_tables): the per-subject inverse-optimal-control study.

Ground truth: ``synth_cohort(..., weights=..., weight_sd=...)`` (constrained simulations with known
weights per subject, ``truth/weights.csv``) → ``ingest`` → :func:`run_fit` → compare.  The cohorts
are tiny (2 subjects × 1 trial × the middle target, 3 terms; the hypergradient search, ≤ 30 inner
solves) to keep the file near two minutes.
"""
from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import reachlab as rl
from reachlab.errors import ParameterError
from reachlab.ingest.batch import ingest
from reachlab.io.subjects import read_subjects
from reachlab.settings import FitSettings
from reachlab.study.fit_subjects import (
    FIT_COLUMNS,
    FIT_FILE,
    assemble,
    check_fit_terms,
    fit_columns,
    plan_fit,
    read_fit_table,
    run_fit,
)
from reachlab.study.fit_tables import heldout_table, summary_table
from reachlab.study.fit_units import UNITS_DIR, FitUnit, comparators, slug
from reachlab.synth import WEIGHTS_FILE, read_weights, synth_cohort

TERMS = ("power", "com", "jerk")
MIX = {"power": 0.6, "com": 0.4}
FAST = FitSettings(terms=TERMS, method="hypergradient", max_inner_solves=24)
#: the issue's acceptance bounds on the mean L1 error on the simplex
L1_NOISE_FREE, L1_NOISY = 0.05, 0.15
#: ground truth is recorded with the paper's 11 sensors (no head or hand sensors): the processed cervical and
#: wrist angles are held at 0, and the discrepancy leaves those DoFs out and holds them at 0 in the simulated
#: paths (Reference.measured).  Before it did, D counted them and recovery was biased (L1 0.08-0.13 noise-free)
OPTIONAL_SENSORS = False


def _cohort(root, noise: bool, *, optional_sensors: bool = OPTIONAL_SENSORS):
    raw = root / ("noisy" if noise else "clean")
    synth_cohort(raw, subjects=2, seed=5, trials=1, targets=("middle",), weights=MIX, weight_sd=0.1, terms=TERMS,
                 noise=noise, optional_sensors=optional_sensors)
    ingest(raw, root / f"processed_{raw.name}")
    return raw, root / f"processed_{raw.name}"


@pytest.fixture(scope="module")
def clean(tmp_path_factory):
    """The noise-free cohort fitted once (plus a subject S09 with no trials in subjects.csv)."""
    root = tmp_path_factory.mktemp("fit")
    raw, processed = _cohort(root, noise=False)
    subjects = root / "subjects.csv"
    subjects.write_text((raw / "subjects.csv").read_text() + "S09,male,30,75,1.80,true\n")
    out = root / "out"
    result = run_fit(processed, subjects, terms=TERMS, out_dir=out, settings=FAST, jobs=2)
    return raw, processed, subjects, out, result


def _l1(table: pd.DataFrame, truth: pd.DataFrame) -> pd.Series:
    merged = table[table["error"] == ""].merge(truth, on=["subject", "target"], suffixes=("", "_true"))
    assert len(merged) == 2
    return sum((merged[f"w_{t}"] - merged[f"w_{t}_true"]).abs() for t in TERMS)


def test_fit_table_schema_and_files(clean):
    raw, processed, subjects, out, result = clean
    table = read_fit_table(out / FIT_FILE)
    assert list(table.columns) == fit_columns(TERMS) and set(FIT_COLUMNS) <= set(table.columns)
    assert table.attrs == {"terms": TERMS, "synthetic": True, "alpha": 0.05, "correction": "holm"}
    meta = pq.read_schema(out / FIT_FILE).metadata
    assert meta[b"reachlab.kind"] == b"fit" and meta[b"reachlab.version"] == rl.__version__.encode()
    pd.testing.assert_frame_equal(table, result.table)
    ok = table[table["error"] == ""]
    w = ok[[f"w_{t}" for t in TERMS]].to_numpy()
    np.testing.assert_allclose(w.sum(axis=1), 1.0, atol=1e-9)
    assert (w >= 0).all() and (ok["n_inner"] > 0).all() and (ok["method"] == "hypergradient").all()
    # one trial, one target: no leave-one-out folds, no bootstrap; comparators at every row
    assert ok["heldout_fitted"].isna().all() and ok["lotrial_fitted"].isna().all() and (ok["n_bootstrap"] == 0).all()
    for c in comparators(TERMS):
        assert (ok[f"heldout_{c}"] > 0).all()
    # the fitted mix is at least as good as every single term (vertex of the simplex) on the data it was fitted to
    singles = ok[[f"heldout_term_{t}" for t in TERMS]].min(axis=1)
    assert (ok["discrepancy"] <= singles * (1 + 1e-4)).all()
    for name in ("fit_weights", "fit_summary", "fit_heldout"):
        text = (out / "tables" / f"{name}.csv").read_text()
        assert text.startswith("# SYNTHETIC DATA") and (out / "tables" / f"{name}.tex").is_file()
    assert repr(result).startswith("FitResult(2 subjects × 1 targets fitted, terms power, com, jerk; 1 failed")
    assert rl.fit is run_fit and set(result.tables) == {"fit_weights", "fit_summary", "fit_heldout"}
    assert "<table" in result._repr_html_()


def test_failing_subject_recorded_others_fitted(clean):
    _, _, _, _, result = clean
    assert list(result.failed["subject"]) == ["S09"]
    assert result.failed["error"].iloc[0] == f"subject 'S09' has no ok reach trials in {clean[1] / 'trials.parquet'}"
    assert (result.table.loc[result.table["subject"] != "S09", "error"] == "").all()


def test_weight_recovery_noise_free(clean):
    """The issue's bound: mean L1 error on the simplex <= 0.05 noise-free, 3 terms (measured 0.0035, 0.014)."""
    raw, _, _, _, result = clean
    l1 = _l1(result.table, read_weights(raw / WEIGHTS_FILE))
    print(f"noise-free L1 per subject: {l1.round(4).tolist()}")
    assert l1.mean() <= L1_NOISE_FREE and l1.max() <= L1_NOISE_FREE


def test_weight_recovery_noisy(tmp_path):
    raw, processed = _cohort(tmp_path, noise=True)
    result = run_fit(processed, raw / "subjects.csv", terms=TERMS, out_dir=tmp_path / "out",
                     settings=FitSettings(**{**FAST.to_dict(), "cross_validation": False}), jobs=2)
    l1 = _l1(result.table, read_weights(raw / WEIGHTS_FILE))
    print(f"noisy L1 per subject: {l1.round(4).tolist()}")
    assert l1.mean() <= L1_NOISY and l1.max() <= L1_NOISY


def test_resume_recomputes_nothing_then_only_the_deleted_unit(clean):
    _, processed, subjects, out, first = clean
    before = (out / FIT_FILE).read_bytes()
    again = run_fit(processed, subjects, terms=TERMS, out_dir=out, settings=FAST, jobs=1)
    assert again.computed == 0 and again.cached == first.computed + first.cached
    assert (out / FIT_FILE).read_bytes() == before
    victim = sorted((out / UNITS_DIR).glob("s02__middle__comparators__*.json"))
    assert len(victim) == 1
    old = json.loads(victim[0].read_text())
    victim[0].unlink()
    seen = []
    third = run_fit(processed, subjects, terms=TERMS, out_dir=out, settings=FAST, jobs=1,
                    progress=lambda rec: seen.append((rec["kind"], rec["subject"], rec["cached"])))
    assert third.computed == 1 and [s for s in seen if not s[2]] == [("comparators", "S02", False)]
    new = json.loads(victim[0].read_text())
    # deterministic: the recomputed record and fit.parquet are the same to the bit
    assert {k: v for k, v in new.items() if k not in ("seconds", "digest")} == {k: v for k, v in old.items()
                                                                              if k not in ("seconds", "digest")}
    assert (out / FIT_FILE).read_bytes() == before


def test_changed_settings_change_the_keys(clean):
    _, processed, subjects, _, _ = clean
    subj = read_subjects(subjects)
    a, _ = plan_fit(processed, subj, terms=TERMS, settings=FAST)
    b, _ = plan_fit(processed, subj, terms=TERMS, settings=FitSettings(**{**FAST.to_dict(), "hand_per_m": 3.0}))
    c, _ = plan_fit(processed, subj, terms=TERMS, settings=FitSettings(**{**FAST.to_dict(), "method": "simplex"}))
    keys = lambda units, kind: {u.key() for u in units if u.kind == kind}  # noqa: E731
    assert keys(a, "fit").isdisjoint(keys(b, "fit")) and keys(a, "fit").isdisjoint(keys(c, "fit"))
    assert keys(a, "comparators") == keys(c, "comparators")  # comparators do not depend on the outer search


def test_bad_input(clean, tmp_path):
    _, processed, subjects, _, _ = clean
    kw = dict(out_dir=tmp_path / "x", settings=FAST)
    for terms, match in [(["power"], "nothing to fit: expected at least two terms"),
                         (["power", "power"], "nothing to fit"), (["power", "speed"], "unknown term 'speed'")]:
        with pytest.raises(ParameterError, match=match):
            run_fit(processed, subjects, terms=terms, **kw)
    with pytest.raises(ParameterError, match="target 'high' has no processed data"):
        run_fit(processed, subjects, terms=TERMS, targets=["high"], **kw)
    with pytest.raises(ParameterError, match="target"):
        run_fit(processed, subjects, terms=TERMS, targets=["top"], **kw)
    assert not (tmp_path / "x").exists()
    assert check_fit_terms("power, com", where="--terms") == ("power", "com")


def test_settings_checked():
    for kw, match in [({"method": "newton"}, "fit.method"), ({"bootstrap": -1}, "fit.bootstrap"),
                      ({"terms": "power"}, "fit.terms"), ({"alpha": 1.5}, "fit.alpha"), ({"grid_step": 0.3}, "grid_step"),
                      ({"angles_per_rad": 0, "hand_per_m": 0, "com_per_m": 0}, "at least one"),
                      ({"cross_validation": "yes"}, "cross_validation"), ({"start_max_iter": 0}, "start_max_iter"),
                      ({"start_max_iter": 2.5}, "start_max_iter")]:
        with pytest.raises(ParameterError, match=match):
            FitSettings(**kw)
    assert FitSettings(terms=["power", "com"]).terms == ("power", "com")


# --- the table layer on synthetic records (no simulations) ----------------------------------------
def _unit(kind, subject, target, fold="", ids=("a", "b")):
    return FitUnit(kind, subject, target, fold, ((target, ids),), (), (70.0, 1.7, "male"), TERMS, "simplex",
                   (1.0, 2.0, 10.0))


def test_a_fit_unit_simulates_the_body_holding_the_simulation_hand_load():
    import dataclasses

    from reachlab.settings import SimulationSettings
    from reachlab.study.fit_units import _body

    plain = _unit("fit", "s1", "middle")
    held = dataclasses.replace(plain, simulation=SimulationSettings(hand_load_kg=4.0))
    assert _body(plain).hand_load_kg == 0.0 and _body(held).hand_load_kg == 4.0
    assert held.key() != plain.key()
    assert math.isclose(_body(held).total_mass_kg - _body(plain).total_mass_kg, 4.0)


def _records(rng, subjects, *, better: float):
    units, records, cells = [], {}, {}
    comps = list(comparators(TERMS))
    for s in subjects:
        cells[(s, "middle")] = (("a", "b"), "")
        w = rng.dirichlet([1, 1, 1])
        fit = _unit("fit", s, "middle")
        boots = [_unit("bootstrap", s, "middle", f"b{b}", ids=(f"{b}",)) for b in range(5)]
        comp = _unit("comparators", s, "middle")
        folds = [_unit("trial", s, "middle", k, ids=(k,)) for k in ("a", "b")]
        base = {c: 1.0 + rng.random() for c in comps}
        base.update(paper_power=base["term_power"], paper_com=base["term_com"])  # the same simulations
        records[fit.key()] = {"kind": "fit", "weights": dict(zip(TERMS, w)), "discrepancy": 0.5,
                              "converged": True, "n_inner": 9, "error": ""}
        for b in boots:
            records[b.key()] = {"kind": "bootstrap", "weights": dict(zip(TERMS, rng.dirichlet([5, 5, 5]))), "error": ""}
        records[comp.key()] = {"kind": "comparators", "heldout": base, "error": "",
                               "per_trial": {c: {"a": v, "b": v} for c, v in base.items()}}
        for f in folds:
            records[f.key()] = {"kind": "trial", "heldout": min(base.values()) - better + 0.01 * rng.random(),
                                "weights": dict(zip(TERMS, w)), "error": ""}
        units += [fit, *boots, comp, *folds]
    return cells, units, records


def test_assemble_and_heldout_tests_on_known_records():
    rng = np.random.default_rng(0)
    cells, units, records = _records(rng, [f"S{i:02d}" for i in range(8)], better=0.3)
    table = assemble(cells, units, records, TERMS, FitSettings(terms=TERMS))
    assert list(table.columns) == fit_columns(TERMS) and (table["n_bootstrap"] == 5).all()
    assert (table["w_power_lo"] <= table["w_power_hi"]).all()
    held = heldout_table(table, TERMS, alpha=0.05, correction="holm")
    trial = held[(held["scheme"] == "trial") & (held["target"] == "middle")]
    best = trial[trial["comparator"] == "best_single"].iloc[0]
    assert best["mean_diff"] < -0.25 and best["p_adj"] < 0.05 and best["marker"] == "fitted better*"
    # paper_power and paper_com are the single terms: tested once (distinct columns only)
    assert not {"paper_power", "paper_com"} & set(trial["comparator"])
    assert (held["p_adj"] >= held["p"] - 1e-15).all()


@settings(max_examples=25, deadline=None)
@given(st.lists(st.lists(st.floats(0.01, 1.0), min_size=3, max_size=3), min_size=2, max_size=6))
def test_summary_is_mean_and_sd(raw):
    w = np.array(raw) / np.sum(raw, axis=1, keepdims=True)
    fit = pd.DataFrame({"subject": [f"S{i}" for i in range(len(w))], "target": "low", "error": "",
                        "discrepancy": w[:, 0], **{f"w_{t}": w[:, k] for k, t in enumerate(TERMS)}})
    s = summary_table(fit, TERMS).iloc[0]
    assert s["n"] == len(w)
    assert math.isclose(s["w_com_mean"], float(w[:, 1].mean()), rel_tol=1e-12, abs_tol=1e-15)
    assert math.isclose(s["w_com_sd"], float(w[:, 1].std(ddof=1)), rel_tol=1e-9, abs_tol=1e-12)


def test_slug_is_file_safe():
    assert slug("power+com") == "power_com" and slug("examples/costs/discomfort.py:JointDiscomfort") == "jointdiscomfort"
    assert fit_columns(["power", "torque_change"])[3:5] == ["w_power", "w_torque_change"]


def test_fit_table_records_the_tests_settings(tmp_path):
    """fit.parquet's metadata carries alpha and the correction of the held-out tests (the report reads them)."""
    from reachlab.study.fit_subjects import read_fit_table, write_fit_table
    df = pd.DataFrame({"subject": ["S1"], "target": ["high"], "w_power": [0.5], "w_com": [0.5]})
    path = write_fit_table(df, tmp_path / "fit.parquet", terms=("power", "com"), synthetic=True, alpha=0.01,
                           correction="fdr")
    back = read_fit_table(path)
    assert back.attrs["alpha"] == 0.01 and back.attrs["correction"] == "fdr"
    assert back.attrs["synthetic"] is True and back.attrs["terms"] == ("power", "com")


def test_grid_start_ranks_capped_solves_and_skips_solutions_that_are_not_unique(clean, monkeypatch):
    """The hypergradient start: 6 grid solves (3 terms, step 0.5), each capped at start_max_iter SLSQP iterations
    and not retried cold; COM alone and jerk alone leave the posture free (flat directions), so neither can be
    the start however low its start-dependent D."""
    from reachlab.inverse.implicit import InnerProblem
    from reachlab.study import fit_units

    _, processed, subjects, _, _ = clean
    units, _ = plan_fit(processed, read_subjects(subjects), terms=TERMS, settings=FAST)
    unit = next(u for u in units if u.kind == "fit")
    refs = [fit_units._reference(unit, t, ids) for t, ids in unit.train]
    calls, flat = [], {}
    solve, flat_directions = InnerProblem.solve, InnerProblem.flat_directions

    def recording_solve(self, weights, **kw):
        calls.append(kw)
        return solve(self, weights, **kw)

    def recording_flat(self, sol, **kw):
        flat[tuple(sol.weights[t] for t in TERMS)] = n = flat_directions(self, sol, **kw)
        return n

    monkeypatch.setattr(InnerProblem, "solve", recording_solve)
    monkeypatch.setattr(InnerProblem, "flat_directions", recording_flat)
    from reachlab.inverse.discrepancy import DiscrepancyWeights
    from reachlab.inverse.outer_search import grid_ranking
    from reachlab.inverse.timing import first_window

    ranking, used = grid_ranking(fit_units._body(unit), refs, unit.terms, settings=unit.simulation,
                                 weights=DiscrepancyWeights(*unit.weights), step=0.5, max_iter=FAST.start_max_iter,
                                 windows=[first_window(r, FAST.duration) for r in refs])
    w0 = ranking[0][1]
    assert used == 6 and len(calls) == 6
    assert all(tuple(w) not in {(0.0, 1.0, 0.0), (0.0, 0.0, 1.0)} for _, w in ranking)  # not ranked
    assert all(c["max_iter"] == FAST.start_max_iter == 100 and c["fallback"] is False for c in calls)
    assert flat[(0.0, 1.0, 0.0)] > 0 and flat[(0.0, 0.0, 1.0)] > 0   # COM alone, jerk alone
    assert flat[tuple(w0)] == 0 and w0[0] > 0


def test_an_edited_unit_is_recomputed_with_a_warning(clean):
    """Issue 24 item 4: a unit with valid JSON but edited content is not reused as is."""
    from reachlab.io.resumable import CacheWarning

    _, processed, subjects, out, _ = clean
    before = (out / FIT_FILE).read_bytes()
    victim, = sorted((out / UNITS_DIR).glob("s01__middle__comparators__*.json"))
    rec = json.loads(victim.read_text())
    name = sorted(rec["heldout"])[0]
    rec["heldout"][name] *= 0.5  # a plausible hand edit: the JSON and the key are still valid
    victim.write_text(json.dumps(rec, indent=1, sort_keys=True))
    with pytest.warns(CacheWarning, match=rf"{victim.name}: cached fit unit does not match its content digest"):
        again = run_fit(processed, subjects, terms=TERMS, out_dir=out, settings=FAST, jobs=1)
    assert again.computed == 1
    assert json.loads(victim.read_text())["heldout"][name] == pytest.approx(2 * rec["heldout"][name], rel=1e-12)
    assert (out / FIT_FILE).read_bytes() == before


def test_each_subject_and_target_has_its_own_bootstrap_stream():
    """The bootstrap resamples of one subject × target come from a stream of its own (seeded by the setting, the
    subject and the target): equal for equal inputs, different for another subject or target, independent of order."""
    import numpy as np

    from reachlab.study.fit_subjects import _seed

    def draws(*args):
        return np.random.default_rng(_seed(*args)).integers(0, 1_000_000, 8).tolist()

    assert draws(0, "S01", "high") == draws(0, "S01", "high")
    others = [draws(0, "S02", "high"), draws(0, "S01", "low"), draws(1, "S01", "high"), draws(0, "S1", "0high")]
    assert all(d != draws(0, "S01", "high") for d in others) and len({tuple(d) for d in others}) == 4
