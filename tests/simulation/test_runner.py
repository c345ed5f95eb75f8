"""reachlab.simulation.runner: run specs (the cache key of the one settings object, the starts)."""
import dataclasses
from pathlib import Path

import pytest

from reachlab.settings import SimulationSettings
from reachlab.simulation.runner import RunSpec, with_starts
from reachlab.simulation.costspec import MIN_JERK_MOTION


def _spec(**settings):
    return RunSpec(68.59, 1.6912, "mixed", "high", "power", SimulationSettings(**settings))


def test_every_setting_that_matters_changes_the_run_key():
    base = _spec()
    changed = dict(lambda0="rule", formulation="constrained", damping="marquardt", mu0=0.5, jacobian="fd",
                   target_plane="midsagittal", error_tol_m=0.001, xtol=1e-7, ftol=1e-7, kkt_tol=1e-5, max_iter=50,
                   order=7, n_nodes=20, dt_s=2e-3, hand_load_kg=5.0)
    fields = {f.name for f in dataclasses.fields(SimulationSettings)}
    assert set(changed) | {"starts", "initial_posture", "start_noise_rad", "seed", "tie_break"} == fields
    for name, value in changed.items():
        assert _spec(**{name: value}).key() != base.key(), name
    # the number of starts and the (resolved elsewhere) posture option do not change one run
    assert _spec(starts=5).key() == base.key() and _spec(initial_posture="zero").key() == base.key()
    # no load: the key of a run made before hand_load_kg existed (caches stay valid)
    assert "hand_load_kg" not in SimulationSettings().run_fields() and _spec(hand_load_kg=0.0).key() == base.key()
    # the tie-break changes constrained runs only; 'none' (the unmodified problem) keeps the keys of before
    con = _spec(formulation="constrained")
    assert _spec(formulation="constrained", tie_break="least_power").key() != con.key()
    assert _spec(formulation="constrained", tie_break="none").key() != con.key()
    assert _spec(tie_break="none").key() == _spec(tie_break="least_power").key() == base.key()
    assert "tie_break" not in SimulationSettings(formulation="constrained", tie_break="none").run_fields()
    # start 0 ignores noise and seed; a perturbed start does not
    assert _spec(start_noise_rad=1e-2, seed=3).key() == base.key()
    one = dataclasses.replace(base, start=1)
    assert dataclasses.replace(_spec(seed=3), start=1).key() != one.key()
    assert dataclasses.replace(_spec(start_noise_rad=1e-2), start=1).key() != one.key()


def test_a_run_with_a_hand_load_simulates_the_body_holding_it():
    """simulate --hand-load-kg: the run's torques are the loaded body's inverse dynamics of its own motion."""
    import numpy as np

    import reachlab as rl
    from reachlab.dynamics.inverse import inverse_dynamics
    from reachlab.simulation.runner import compute
    from reachlab.vocabulary import DOF_NAMES

    spec = _spec(hand_load_kg=5.0)
    rec, traj = compute(spec)
    assert rec["error"] == "" and rec["converged"]
    q, qd, qdd = (traj[[f"{p}_{d}" for d in DOF_NAMES]].to_numpy() for p in ("q", "qd", "qdd"))
    subject = rl.Subject(spec.mass_kg, spec.height_m, spec.sex)
    tau = traj[[f"tau_{d}" for d in DOF_NAMES]].to_numpy()
    np.testing.assert_allclose(tau, inverse_dynamics(rl.build_body(subject, hand_load_kg=5.0), q, qd, qdd).tau,
                               atol=1e-9)
    unloaded = inverse_dynamics(rl.build_body(subject), q, qd, qdd).tau
    shoulder = np.abs(tau - unloaded)[:, DOF_NAMES.index("r_shoulder_flex")]
    assert shoulder[0] < 1e-6 < 5.0 * 9.81 * 0.2 < shoulder[-1]   # the arm hangs at the start, reaches out at contact
    assert rec["x"] != compute(_spec())[0]["x"]                          # and the optimum moves


def test_with_starts_expands_each_spec():
    spec = _spec(starts=3)
    jerk = dataclasses.replace(spec, cost=MIN_JERK_MOTION)
    got = with_starts([spec, jerk])
    assert [s.start for s in got] == [0, 1, 2, 0]
    assert len({s.key() for s in got}) == 4


def _stored(tmp_path):
    from reachlab.simulation.runner import load_cached, run_specs

    spec = RunSpec(68.59, 1.6912, "mixed", "high", "error", SimulationSettings())
    run_specs([spec], tmp_path)
    assert load_cached(spec, tmp_path) is not None
    return spec, tmp_path / "runs" / f"{spec.stem()}"


@pytest.mark.parametrize("suffix", [".json", ".parquet"])
def test_a_corrupt_cache_entry_is_reported_ignored_and_recomputed(tmp_path, suffix):
    from reachlab.simulation.runner import CacheWarning, load_cached, run_specs

    spec, stem = _stored(tmp_path)
    Path(f"{stem}{suffix}").write_bytes(b"{not json, not parquet")
    with pytest.warns(CacheWarning, match=rf"{spec.stem()}\{suffix}: cached run unreadable .*ignored and recomputed"):
        assert load_cached(spec, tmp_path) is None
    with pytest.warns(CacheWarning):  # run_specs meets the same entry, reports it and recomputes
        records = run_specs([spec], tmp_path)
    assert not bool(records["cached"].iloc[0]) and load_cached(spec, tmp_path) is not None


def test_a_corrupt_run_trajectory_is_a_one_line_file_error(tmp_path):
    from reachlab.errors import FileFormatError
    from reachlab.simulation.runner import read_run_trajectory

    _, stem = _stored(tmp_path)
    assert len(read_run_trajectory(f"{stem}.parquet")) > 100
    Path(f"{stem}.parquet").write_bytes(b"PAR1 garbage")
    with pytest.raises(FileFormatError, match=r"\.parquet: unreadable run trajectory .*re-run 'reachlab compare'"):
        read_run_trajectory(f"{stem}.parquet")


def test_stale_temporaries_in_runs_are_removed_live_ones_kept(tmp_path):
    import subprocess

    from reachlab.simulation.runner import RUNS_DIR, run_specs

    runs = tmp_path / RUNS_DIR
    runs.mkdir()
    other = subprocess.Popen(["sleep", "30"])  # e.g. a second sweep writing the same folder
    dead = subprocess.Popen(["true"])
    dead.wait()
    try:
        stale = runs / f".{dead.pid}.high__error__paper__0123456789ab.parquet.x1y2z3w4.parquet.tmp"
        live = runs / f".{other.pid}.high__error__paper__0123456789ab.json.x1y2z3w4.tmp"
        legacy = runs / ".high__error__paper__0123456789ab.json.k3j2x1y2.tmp"  # an older version's, no pid
        for p in (stale, live, legacy):
            p.write_bytes(b"partial")
        run_specs([], tmp_path)
        assert live.exists() and not stale.exists() and not legacy.exists()
    finally:
        other.kill()
        other.wait()


@pytest.mark.parametrize("what", ["record", "trajectory"])
def test_an_edited_run_is_reported_and_recomputed(tmp_path, what):
    """Valid JSON / Parquet with edited content: the digest stored with the record catches it."""
    import json

    import pandas as pd

    from reachlab.simulation.runner import CacheWarning, load_cached, run_specs

    spec, stem = _stored(tmp_path)
    if what == "record":
        rec = json.loads(Path(f"{stem}.json").read_text())
        rec["final_error_mm"] *= 0.5
        Path(f"{stem}.json").write_text(json.dumps(rec))
        suffix = ".json"
    else:
        df = pd.read_parquet(f"{stem}.parquet")
        df.iloc[-1, 1] += 1e-3
        df.to_parquet(f"{stem}.parquet")
        suffix = ".parquet"
    with pytest.warns(CacheWarning, match=rf"{spec.stem()}\{suffix}: cached run does not match .*content digest"):
        records = run_specs([spec], tmp_path)
    assert not bool(records["cached"].iloc[0])
    assert load_cached(spec, tmp_path) is not None
    assert bool(run_specs([spec], tmp_path)["cached"].iloc[0])


def test_every_field_of_a_run_spec_changes_its_key_and_the_label_does_not(tmp_path):
    """Each input of one run — body, target, cost, start posture, start, a plug-in's code — is in its cache key."""
    base = RunSpec(68.59, 1.6912, "mixed", "high", "power")
    changes = {"mass_kg": 70.0, "height_m": 1.70, "sex": "male", "target": "low", "cost": "com",
               "initial_posture": tuple([0.01] * 36), "start": 1, "settings": SimulationSettings(max_iter=50)}
    assert set(changes) | {"label"} == {f.name for f in dataclasses.fields(RunSpec)}
    keys = {name: dataclasses.replace(base, **{name: v}).key() for name, v in changes.items()}
    assert all(k != base.key() for k in keys.values()) and len(set(keys.values())) == len(keys), keys
    assert dataclasses.replace(base, label="S01").key() == base.key()
    plugin = tmp_path / "term.py"
    plugin.write_text("class T:\n    name = 't'\n    kind = 'integral'\n    def u(self, ev):\n        return ev.qd\n")
    spec = dataclasses.replace(base, cost=f"error+{plugin}:T")
    before = spec.key()
    plugin.write_text(plugin.read_text().replace("return ev.qd", "return 2 * ev.qd"))
    # the cost is parsed (and its plug-in file digested) when the spec is made: a spec made after the edit differs
    assert dataclasses.replace(base, cost=f"error+{plugin}:T").key() != before, "an edited plug-in is another run"
