from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from reachlab.cli.main import app
from reachlab.simulation.outcome import METRICS_COLUMNS

runner = CliRunner()
EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "costs"


def test_simulate_writes_metrics_and_trajectories(tmp_path):
    out = tmp_path / "sim"
    r = runner.invoke(app, ["simulate", "--target", "high", "--cost", "error", "--cost", "power+com",
                            "--reference-motion", "min-jerk", "--out", str(out)])
    assert r.exit_code == 0, r.output
    m = pd.read_csv(out / "metrics.csv")
    assert tuple(m.columns) == METRICS_COLUMNS
    assert list(m["cost"]) == ["error", "power+com", "min-jerk"] and m["converged"].all()
    assert len(list((out / "runs").glob("*.parquet"))) == 3
    assert "power+com" in r.output and "3 new trajectories (0 reused)" in " ".join(r.output.split())
    again = runner.invoke(app, ["simulate", "--target", "high", "--cost", "error", "--cost", "power+com",
                                "--reference-motion", "min-jerk", "--out", str(out)])
    assert again.exit_code == 0 and "0 new trajectories (3 reused)" in " ".join(again.output.split())
    pd.testing.assert_frame_equal(pd.read_csv(out / "metrics.csv"), m)


def test_example_plugins_end_to_end(tmp_path):
    args = ["simulate", "--target", "middle", "--out", str(tmp_path)]
    for f, cls in (("torque_change", "MinTorqueChange"), ("discomfort", "JointDiscomfort"),
                   ("angular_jerk", "MinAngularJerk")):
        args += ["--cost", f"error+{EXAMPLES}/{f}.py:{cls}"]
    r = runner.invoke(app, args)
    assert r.exit_code == 0, r.output
    m = pd.read_csv(tmp_path / "metrics.csv")
    assert list(m["cost"]) == ["error+torque_change_min", "error+discomfort", "error+angular_jerk"]
    assert m["converged"].all()


def test_an_unknown_cost_is_a_bad_option_before_anything_runs(tmp_path):
    """Each --cost is parsed once, before the batch: an unknown term names itself and nothing is written."""
    r = runner.invoke(app, ["simulate", "--target", "low", "--cost", "error", "--cost", "power+warp",
                            "--out", str(tmp_path)])
    assert r.exit_code == 2
    assert "unknown term 'warp'" in " ".join(r.output.split())
    assert not (tmp_path / "metrics.csv").exists()


@pytest.mark.parametrize("args, says", [
    (["--cost", "jerk"], "--reference-motion min-jerk"), (["--cost", "min-jerk"], "--reference-motion min-jerk"),
    (["--cost", "error", "--reference-motion", "max-jerk"], "expected one of ['min-jerk', 'none']"),
])
def test_old_spellings_say_the_new_one(tmp_path, args, says):
    r = runner.invoke(app, ["simulate", "--target", "low", *args, "--out", str(tmp_path)])
    text = " ".join(r.output.split())
    assert r.exit_code == 2 and says in text, r.output
    assert not (tmp_path / "metrics.csv").exists()


def test_cost_all_runs_the_four_strategies_and_min_jerk_unless_told_otherwise(monkeypatch, tmp_path):
    from reachlab.simulation import runner as run_module

    seen = []
    monkeypatch.setattr(run_module, "run_specs", lambda specs, *a, **k: seen.append(specs) or (_ for _ in ()).throw(
        KeyboardInterrupt))
    for args, want in [([], ["error", "power", "com", "power+com", "min-jerk"]),
                       (["--reference-motion", "none"], ["error", "power", "com", "power+com"]),
                       (["--cost", "error+jerk"], ["error+jerk"]),
                       (["--cost", "error", "--reference-motion", "min-jerk"], ["error", "min-jerk"])]:
        runner.invoke(app, ["simulate", "--target", "low", *args, "--out", str(tmp_path)])
        assert [s.cost.name for s in seen.pop()] == want, args


def test_bad_options(tmp_path):
    r = runner.invoke(app, ["simulate", "--target", "top", "--out", str(tmp_path)])
    assert r.exit_code != 0 and "top" in r.output
    r = runner.invoke(app, ["simulate", "--mass", "-3", "--out", str(tmp_path)])
    assert r.exit_code == 2 and "mass_kg" in r.output


def test_every_run_failing_is_reported_not_a_traceback(tmp_path):
    boom = tmp_path / "boom.py"
    boom.write_text("class Boom:\n    name, kind = 'boom', 'integral'\n    def u(self, ev):\n"
                    "        raise RuntimeError('kaput')\n")
    r = runner.invoke(app, ["simulate", "--target", "high", "--cost", f"error+{boom}:Boom", "--out",
                            str(tmp_path / "out")])
    assert r.exit_code == 1, r.output
    text = " ".join(r.output.split())
    assert "FAILED" in text and "kaput" in text and "Traceback" not in text
    assert "0 new trajectories (0 reused)" in text
    assert pd.read_csv(tmp_path / "out" / "metrics.csv").empty


def test_simulate_from_ingested_initial_posture(small_study, tmp_path):
    import numpy as np
    import pandas as pd

    from reachlab.body.joints import limits_rad
    from reachlab.ingest import mean_initial_posture
    from reachlab.trajectory.schema import columns

    _, processed = small_study
    r = runner.invoke(app, ["simulate", "--target", "middle", "--cost", "error", "--initial-posture", str(processed),
                            "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    traj = pd.read_parquet(next((tmp_path / "runs").glob("*.parquet")))
    lower, upper = limits_rad()   # the measured mean, moved inside Table 1 where a locked DoF's noise left it
    np.testing.assert_allclose(columns(traj, "q")[0], np.clip(mean_initial_posture(processed, target="middle"),
                                                              lower, upper), atol=1e-12)


def test_hand_load_from_the_command_line_or_the_config(tmp_path):
    """--hand-load-kg (or [simulate] hand_load_kg): the runs hold the load, are cached apart and record it."""
    import json

    base = ["simulate", "--target", "high", "--cost", "power"]
    plain = runner.invoke(app, [*base, "--out", str(tmp_path / "a")])
    held = runner.invoke(app, [*base, "--hand-load-kg", "5", "--out", str(tmp_path / "a")])
    assert plain.exit_code == 0 and held.exit_code == 0, held.output
    assert "holding 5 kg in the right hand" in " ".join(held.output.split())
    assert "1 new trajectories (0 reused)" in " ".join(held.output.split())       # not the unloaded run's cache
    loads = sorted(json.loads(p.read_text())["spec"]["settings"]["hand_load_kg"]
                   for p in (tmp_path / "a" / "runs").glob("*.json"))
    assert loads == [0.0, 5.0]
    cfg = tmp_path / "reachlab.toml"
    cfg.write_text("[simulate]\nhand_load_kg = 5.0\n")
    again = runner.invoke(app, [*base, "--config", str(cfg), "--out", str(tmp_path / "a")])
    assert again.exit_code == 0 and "0 new trajectories (1 reused)" in " ".join(again.output.split())
    bad = runner.invoke(app, [*base, "--hand-load-kg", "500", "--out", str(tmp_path / "b")])
    assert bad.exit_code == 2 and ("--hand-load-kg (simulate.hand_load_kg): expected a number in [0.0, 100.0], "
                                   "got 500.0") in " ".join(bad.output.split())
