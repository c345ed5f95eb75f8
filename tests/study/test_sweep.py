"""Sweeps: local pool vs Dask LocalCluster, resume, failing tasks, a killed sweep."""
import json
import signal

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from reachlab.cli.main import app
from reachlab.errors import ReachlabError
from reachlab.settings import SimulationSettings
from reachlab.simulation import runner
from reachlab.study.sweep import SWEEP_FILE, parse_grid, run_sweep, sweep_specs
from tests.ingest.faults import (
    assert_nothing_survives,
    expected_code,
    kill_when_busy,
    needs_proc,
    run_to_end,
    start,
    tree,
)

SUBJECTS = pd.DataFrame({"subject": ["s1", "s2"], "sex": ["male", "female"], "age_yr": [22.0, 23.0],
                         "mass_kg": [70.0, 60.0], "height_m": [1.75, 1.62]})
COMPARE = ["subject", "target", "cost", "converged", "iterations", "final_error_mm", "total_energy_J", "com_ap_mm",
           "lambda0_power"]


def _specs():
    return sweep_specs(SUBJECTS, ["high"], ["error", "power"], grid=parse_grid("power=1e-3:1e-2:2"))


def test_grid_and_product():
    g = parse_grid("power=1e-10:1e-6:5,com=1e1:1e4:4")
    np.testing.assert_allclose(g["power"], [1e-10, 1e-9, 1e-8, 1e-7, 1e-6])
    np.testing.assert_allclose(g["com"], [10, 100, 1000, 10000])
    specs = sweep_specs(SUBJECTS, ["high", "low"], ["error", "power", "com", "power+com"], grid=g)
    # per subject × target: error 1 + power 5 + com 4 + power+com 20
    assert len(specs) == 2 * 2 * 30
    assert len({s.key() for s in specs}) == len(specs)


@pytest.mark.parametrize("text", ["power=1:2", "power=0:1:3", "power=2:1:3", "power", "power=a:b:c"])
def test_bad_grid(text):
    with pytest.raises(ReachlabError, match="lambda0-grid"):
        parse_grid(text)


def test_grid_term_not_in_costs():
    with pytest.raises(ReachlabError, match="not in any cost"):
        sweep_specs(SUBJECTS, ["high"], ["error"], grid=parse_grid("com=1:10:2"))


def test_local_cluster_matches_local_pool(tmp_path):
    distributed = pytest.importorskip("distributed")
    specs = _specs()
    local = run_sweep(specs, tmp_path / "local", jobs=2)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        with distributed.Client(c) as client:
            dask = run_sweep(specs, tmp_path / "dask", scheduler=client)
    pd.testing.assert_frame_equal(local[COMPARE], dask[COMPARE])
    assert (tmp_path / "dask" / SWEEP_FILE).exists()
    assert pd.read_parquet(tmp_path / "dask" / SWEEP_FILE).shape[0] == len(specs)


def test_resume_after_interruption(tmp_path):
    specs = _specs()

    def interrupted(fn, items):
        for k, item in enumerate(items):
            if k == 3:
                raise KeyboardInterrupt
            yield fn(item)

    with pytest.raises(KeyboardInterrupt):
        runner.run_specs(specs, tmp_path, mapper=interrupted, keep_trajectory=False)
    assert len(list((tmp_path / "runs").glob("*.json"))) == 3
    table = run_sweep(specs, tmp_path, jobs=1)
    assert int(table["cached"].sum()) == 3 and int((~table["cached"]).sum()) == len(specs) - 3
    assert table["converged"].all()


def test_failing_task_is_reported_and_others_complete(tmp_path):
    plugin = tmp_path / "boom.py"
    plugin.write_text("class Boom:\n    name = 'boom'\n    kind = 'integral'\n"
                      "    def u(self, ev):\n        raise RuntimeError('boom at work')\n")
    specs = sweep_specs(SUBJECTS, ["middle"], ["error", f"error+{plugin}:Boom"], settings=SimulationSettings(lambda0=1.0))
    table = run_sweep(specs, tmp_path / "out", jobs=2)
    bad = table[table["error"] != ""]
    assert len(bad) == 2 and bad["error"].str.contains("boom at work").all()
    good = table[table["error"] == ""]
    assert len(good) == 2 and good["converged"].all()
    # failures are retried on the next run, successes reused
    again = run_sweep(specs, tmp_path / "out", jobs=1)
    assert again.loc[again["error"] == "", "cached"].all() and not again.loc[again["error"] != "", "cached"].any()


def test_default_jobs_is_cores(tmp_path, monkeypatch):
    seen = {}

    def fake_run_specs(specs, out, **kw):
        seen.update(kw)
        return pd.DataFrame([{"key": s.key(), "error": "x"} for s in specs])

    import reachlab.study.sweep as sw

    monkeypatch.setattr(sw, "run_specs", fake_run_specs)
    monkeypatch.setattr(sw.os, "cpu_count", lambda: 7)
    sw.run_sweep(_specs()[:1], tmp_path)
    assert seen["jobs"] == 7
    sw.run_sweep(_specs()[:1], tmp_path, jobs=3)
    assert seen["jobs"] == 3


#: 2 subjects × 3 targets × (error + power at 8 λ₀) = 54 runs (~3 s on two workers)
SWEEP = ["sweep", "--target", "all", "--cost", "error,power", "--lambda0-grid", "power=1e-4:1e-2:8", "--jobs", "2",
         "--trajectories"]


@pytest.fixture(scope="module")
def clean_sweep(tmp_path_factory):
    root = tmp_path_factory.mktemp("sweep_faults")
    subjects = root / "subjects.csv"
    SUBJECTS.to_csv(subjects, index=False)
    r = CliRunner().invoke(app, [*SWEEP, "--subjects", str(subjects), "--out", str(root / "clean")])
    assert r.exit_code == 0, r.output
    return subjects, root / "clean"


def _outputs(d):
    """A sweep folder's files without what differs between two clean runs (CPU times; which runs were reused)."""
    files = tree(d)
    table = pd.read_parquet(d / SWEEP_FILE).drop(columns=["cpu_s", "cached"])
    del files[SWEEP_FILE]
    for name in [n for n in files if n.endswith(".json")]:
        files[name] = {k: v for k, v in json.loads(files[name]).items() if k not in ("cpu_s", "digest")}  # the digest covers cpu_s
    return files, table


@needs_proc
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM], ids=["SIGKILL", "SIGTERM"])
def test_killed_sweep_leaves_no_worker_and_a_rerun_completes(clean_sweep, tmp_path, sig):
    subjects, clean = clean_sweep
    out = tmp_path / "out"
    args = [*SWEEP, "--subjects", subjects, "--out", out]
    proc = start(args, tmp_path / "killed.log")
    kill_when_busy(proc, sig, lambda: len(list((out / "runs").glob("*.json"))) >= 10)
    assert_nothing_survives(proc)
    assert proc.returncode == expected_code(sig), (tmp_path / "killed.log").read_text()
    assert len(list((out / "runs").glob("*.json"))) < 54  # stopped part-way
    if sig == signal.SIGTERM:
        assert not [p.name for p in out.rglob(".*")] and "interrupted" in (tmp_path / "killed.log").read_text()
    assert run_to_end(args, tmp_path / "rerun.log") == 0, (tmp_path / "rerun.log").read_text()
    assert "reused" in (tmp_path / "rerun.log").read_text()
    files, table = _outputs(out)
    clean_files, clean_table = _outputs(clean)
    assert files == clean_files
    pd.testing.assert_frame_equal(table, clean_table)
