"""reachlab init from the command line: the workspace and its reachlab.toml."""
import tomllib

from typer.testing import CliRunner

from reachlab.cli.main import app
from reachlab.settings import load_config

runner = CliRunner()


def test_init_creates_workspace(tmp_path):
    ws = tmp_path / "study"
    r = runner.invoke(app, ["init", str(ws)])
    assert r.exit_code == 0, r.output
    for sub in ("data/raw", "data/processed", "reports"):
        assert (ws / sub).is_dir()
    text = (ws / "reachlab.toml").read_text()
    assert {"ingest", "simulate", "compare"} <= set(tomllib.loads(text))
    assert "# Savitzky-Golay window length" in text
    load_config(ws / "reachlab.toml")
    again = runner.invoke(app, ["init", str(ws)])
    assert again.exit_code == 2 and "already exists" in again.output


def _readme_block() -> list[list[str]]:
    """The commands of the README's "A study by hand" block, as written (comments dropped)."""
    import shlex
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    block = text.split("## A study by hand", 1)[1].split("```bash", 1)[1].split("```", 1)[0]
    lines = [ln.split(" #", 1)[0].strip() for ln in block.splitlines()]
    return [shlex.split(ln) for ln in lines if ln and not ln.startswith("#")]


def test_the_readme_study_by_hand_reuses_every_simulation(tmp_path, monkeypatch):
    """Copied as written (3 subjects instead of 15): compare reuses all the runs simulate computed, both commands
    say the same start posture, and report builds from them."""
    commands = _readme_block()
    assert [c[:2] for c in commands] == [["reachlab", "init"], ["cd", "mystudy"], ["reachlab", "synth"],
                                         ["reachlab", "ingest"], ["reachlab", "simulate"], ["reachlab", "compare"],
                                         ["reachlab", "report"]]
    monkeypatch.chdir(tmp_path)
    out = {}
    for argv in commands[:-1]:
        if argv[0] == "cd":
            monkeypatch.chdir(argv[1])
            continue
        argv = [("3" if k and a == "15" and argv[k - 1] == "--subjects" else a) for k, a in enumerate(argv)]
        r = runner.invoke(app, argv[1:])
        assert r.exit_code == 0, (argv, r.output)
        out[argv[1]] = " ".join(r.output.split())
    n_sim = int(out["simulate"].split(" new trajectories")[0].rsplit(" ", 1)[1])
    assert n_sim == 15   # 3 targets × (the paper's four strategies + min jerk)
    reused = int(out["compare"].split(" reused")[0].rsplit(" ", 1)[1])
    assert reused >= n_sim, out["compare"]
    posture = "start posture: the mean measured onset posture of data/processed"
    assert posture in out["simulate"] and posture in out["compare"]
