"""One settings object: every setting, changed once, reaches the runs of every command.

``simulate``, ``compare`` (``--personalised`` included) and ``sweep`` read the ``[simulate]``
section plus the options into one :class:`~reachlab.settings.SimulationSettings`; the runs
they schedule are captured (not computed) and must all carry the changed setting.  The options and
the ``[simulate]`` section are merged once by the generated options (:mod:`reachlab.cli.options`); that
``report`` re-reads what ``compare`` recorded is tested in ``tests/study/test_compare.py``.
"""
import dataclasses

import pytest
from typer.testing import CliRunner

import reachlab.study.compare
import reachlab.study.sweep
from reachlab.cli.main import app
from reachlab.errors import ReachlabError
from reachlab.settings import SimulationSettings
from reachlab.simulation import runner as sim_runner
from tests.conftest import CHANGES

runner = CliRunner()


class Captured(ReachlabError):
    """Raised by the stand-in runner once it has seen the specs (the CLI exits 2 on it)."""


@pytest.fixture
def captured(monkeypatch):
    seen = []

    def fake_run_specs(specs, out_dir, /, **kw):
        seen.extend(specs)
        raise Captured("captured")

    for mod in (sim_runner, reachlab.study.compare, reachlab.study.sweep):
        monkeypatch.setattr(mod, "run_specs", fake_run_specs)
    return seen


def _toml(name, value):
    text = f'"{value}"' if isinstance(value, str) else repr(value)
    return f"[simulate]\n{name} = {text}\n"


def _commands(tmp_path, subjects):
    return {
        "simulate": ["simulate", "--target", "high", "--cost", "power", "--out", str(tmp_path / "s")],
        "compare": ["compare", "--out", str(tmp_path / "c")],
        "sweep": ["sweep", "--subjects", str(subjects), "--target", "high", "--cost", "power", "--jobs", "1",
                  "--out", str(tmp_path / "w")],
    }


def test_every_setting_reaches_every_command(tmp_path, captured):
    assert set(CHANGES) == {f.name for f in dataclasses.fields(SimulationSettings)}
    subjects = tmp_path / "subjects.csv"
    subjects.write_text("subject,sex,age_yr,mass_kg,height_m\ns1,male,22,70,1.75\n")
    for name, value in CHANGES.items():
        cfg = tmp_path / f"{name}.toml"
        cfg.write_text(_toml(name, value))
        for command, args in _commands(tmp_path, subjects).items():
            captured.clear()
            r = runner.invoke(app, [*args, "--config", str(cfg)])
            assert r.exit_code == 2 and "captured" in r.output, (name, command, r.output)
            runs = [s for s in captured if not s.cost.closed_form]
            assert runs, (name, command)
            if command == "compare" and name in ("formulation", "target_plane"):
                # the claims are also checked under the other formulation and plane, by design
                runs = runs[:12]  # this configuration's own runs come first
            assert all(getattr(s.settings, name) == value for s in runs), (name, command)


def test_options_override_the_config(tmp_path, captured):
    cfg = tmp_path / "r.toml"
    cfg.write_text('[simulate]\ndamping = "marquardt"\nstarts = 3\n')
    r = runner.invoke(app, ["simulate", "--target", "low", "--cost", "com", "--out", str(tmp_path),
                            "--config", str(cfg), "--damping", "identity", "--target-plane", "midsagittal",
                            "--start-noise", "0.001", "--seed", "4", "--lambda0", "rule"])
    assert r.exit_code == 2, r.output
    s = captured[0].settings
    assert (s.damping, s.starts, s.target_plane, s.start_noise_rad, s.seed, s.lambda0) == \
        ("identity", 3, "midsagittal", 0.001, 4, "rule")
    assert [x.start for x in captured] == [0, 1, 2]


def test_personalised_runs_see_the_settings(small_study, tmp_path, captured):
    raw, processed = small_study
    r = runner.invoke(app, ["compare", "--reference", str(processed), "--personalised", "--subjects",
                            str(raw / "subjects.csv"), "--out", str(tmp_path), "--damping", "marquardt"])
    assert r.exit_code == 2, r.output
    captured.clear()
    from reachlab.study.personalised import run_personalised

    with pytest.raises(Captured):
        run_personalised(raw / "subjects.csv", processed, out_dir=tmp_path,
                         settings=SimulationSettings(damping="marquardt", target_plane="midsagittal"))
    assert captured and all(s.settings.damping == "marquardt" and s.settings.target_plane == "midsagittal"
                            for s in captured)
    # 'auto' starts each subject from their own measured posture
    assert all(s.initial_posture is not None for s in captured)


@pytest.mark.parametrize("args, word", [
    (["--damping", "levenberg"], "damping"), (["--target-plane", "coronal"], "target_plane"),
    (["--starts", "0"], "starts"), (["--start-noise", "-0.1"], "start_noise_rad"),
])
@pytest.mark.parametrize("command", ["simulate", "compare", "sweep"])
def test_bad_settings_are_one_line_errors(tmp_path, command, args, word):
    subjects = tmp_path / "subjects.csv"
    subjects.write_text("subject,sex,age_yr,mass_kg,height_m\ns1,male,22,70,1.75\n")
    r = runner.invoke(app, [*_commands(tmp_path, subjects)[command], *args])
    assert r.exit_code == 2, r.output
    lines = [ln for ln in r.output.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and word in lines[0] and "Traceback" not in r.output, r.output


def test_compare_reference_motions_from_the_option_and_the_file(tmp_path, captured):
    """--reference-motion / [compare] reference_motions choose the closed-form rows; --cost jerk says the new spelling."""
    def own(args, n):   # this configuration's n runs come first (3 targets × strategies), then the claims' variants
        captured.clear()
        r = runner.invoke(app, ["compare", "--out", str(tmp_path / "c"), *args])
        assert r.exit_code == 2 and "captured" in r.output, r.output
        return sorted({s.cost.name for s in captured[:n]})

    assert own([], 15) == ["com", "error", "min-jerk", "power", "power+com"]
    assert own(["--reference-motion", "none"], 12) == ["com", "error", "power", "power+com"]
    cfg = tmp_path / "c.toml"
    cfg.write_text('[compare]\nreference_motions = ["none"]\ncosts = ["error+jerk"]\n')
    assert own(["--config", str(cfg)], 15) == ["com", "error", "error+jerk", "power", "power+com"]
    r = runner.invoke(app, ["compare", "--out", str(tmp_path / "c"), "--cost", "jerk"])
    assert r.exit_code == 2 and "--reference-motion min-jerk" in " ".join(r.output.split()), r.output


# --- every warning of a command once in its summary, grouped and counted (issue 24 item 3)
NOISY = '''import warnings
import numpy as np


class Noisy:
    """A term that warns each time it is evaluated."""
    name = "noisy"
    kind = "integral"

    def u(self, ev):
        warnings.warn("noisy: evaluated again")
        return 1e-3 * ev.qd

    def partials(self, ev):
        return {"qd": np.full_like(ev.qd, 1e-3)}
'''


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_the_warnings_of_runs_are_printed_once_grouped_and_counted(tmp_path, jobs):
    (tmp_path / "noisy.py").write_text(NOISY)
    (tmp_path / "fast.toml").write_text("[simulate]\nmax_iter = 2\n")
    r = runner.invoke(app, ["simulate", "--target", "low,middle", "--cost", f"error+{tmp_path / 'noisy.py'}:Noisy",
                            "--out", str(tmp_path / "sims"), "--jobs", jobs, "--config", str(tmp_path / "fast.toml")])
    assert r.exit_code in (0, 1), r.output
    lines = r.output.splitlines()
    heads = [ln for ln in lines if ln.startswith("warnings: ")]
    noisy = [ln for ln in lines if "noisy: evaluated again" in ln]
    # once per run that raised it (2 runs; each run's repeats are one), on one line, in one counted summary
    assert heads == ["warnings: 2 (1 distinct)"] and noisy == ["warning: noisy: evaluated again (×2)"], r.output
    assert lines.index(heads[0]) > max(i for i, ln in enumerate(lines) if ln.startswith("wrote ")), \
        "the warnings come in the summary, after the command's own lines"
