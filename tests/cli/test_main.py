"""The command line's conventions: --version, flags, -j/--jobs, --cost forms, piped vs terminal output."""
from __future__ import annotations

import io
import re

import pytest
from rich.console import Console
from typer.testing import CliRunner

from reachlab._version import __version__
from reachlab.cli import common
from reachlab.cli.main import app

runner = CliRunner()
PARALLEL = ("ingest", "simulate", "compare", "sweep", "demo")
FLAGS = {"ingest": "force", "simulate": "strict", "compare": "personalised", "sweep": "trajectories",
         "synth": "optional-sensors"}


def _help(command: str) -> str:
    r = runner.invoke(app, [command, "--help"], env={"COLUMNS": "200"})
    assert r.exit_code == 0, r.output
    return r.output


def test_version():
    r = runner.invoke(app, ["--version"])
    assert r.exit_code == 0 and r.output.strip() == f"reachlab {__version__}"


@pytest.mark.parametrize("command, name", sorted(FLAGS.items()))
def test_boolean_flags_have_a_negative_form_and_no_placeholder(command, name):
    text = _help(command)
    line = next((ln for ln in text.splitlines() if f"--no-{name[:10]}" in ln), "")
    assert re.search(rf"--{name}\s", line) and "<bool>" not in line, text


@pytest.mark.parametrize("command", PARALLEL)
def test_every_parallel_command_takes_j(command):
    assert re.search(r"-j, --jobs\b", _help(command))


def test_cost_is_repeatable_and_comma_separated(tmp_path):
    one = runner.invoke(app, ["simulate", "--target", "high", "--cost", "error,power", "--out", str(tmp_path / "a")])
    two = runner.invoke(app, ["simulate", "--target", "high", "--cost", "error", "--cost", "power",
                              "--out", str(tmp_path / "b")])
    assert one.exit_code == two.exit_code == 0, one.output + two.output
    runs = [[ln.split(",")[1] for ln in r.stdout.splitlines() if ln.startswith("high,")] for r in (one, two)]
    assert runs == [["error", "power"], ["error", "power"]]


def test_piped_output_is_plain_text(tmp_path):
    r = runner.invoke(app, ["simulate", "--target", "high", "--cost", "error", "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    assert r.stdout.splitlines()[0] == "# reachlab simulate — 1 runs → " + str(tmp_path)
    assert r.stdout.splitlines()[1].startswith("target,cost,formulation,converged,stop_reason")
    box = set("┏┓┗┛━┃│─╭╮╰╯")
    assert not box & set(r.stdout) and not box & set(r.stderr)   # no table boxes, no progress-bar frames


def test_a_terminal_gets_the_box_drawn_table(monkeypatch):
    buf = io.StringIO()
    monkeypatch.setattr(common, "console", Console(file=buf, force_terminal=True, width=160, emoji=False))
    common.emit_table("t [x]:Boom:", ["a", "b"], [["1", "[red]2"]])
    out = buf.getvalue()
    assert "┏" in out and "t [x]:Boom:" in out and "[red]2" in out   # escaped, no emoji
    buf2 = io.StringIO()
    monkeypatch.setattr(common, "console", Console(file=buf2, force_terminal=False, width=160))
    common.emit_table("t", ["a", "b"], [["1", "x,y"]])
    assert buf2.getvalue() == '# t\na,b\n1,"x,y"\n'


@pytest.mark.parametrize("command", sorted(__import__("reachlab.cli.main", fromlist=["COMMANDS"]).COMMANDS))
def test_help_fits_80_columns_without_losing_a_word(command):
    """Wrapped, never cut with '…', no '<bool>' placeholder, no markup escapes: every option's whole help is there."""
    import typer

    r = runner.invoke(app, [command, "--help"], env={"COLUMNS": "80"})
    assert r.exit_code == 0, r.output
    lines = r.output.splitlines()
    assert max(len(ln) for ln in lines) <= 80, max(lines, key=len)
    assert "<bool>" not in r.output and "\\[" not in r.output
    flat = "".join(r.output.split())
    params = typer.main.get_command(app).commands[command].params
    for p in params:
        if getattr(p, "help", None):
            assert "".join(p.help.split()) in flat, (p.name, p.help)
        assert all(o in flat for o in (*p.opts, *p.secondary_opts) if o.startswith("--")), p.opts


def test_the_command_list_fits_80_columns_without_cutting_a_summary():
    from reachlab.cli.main import COMMANDS

    r = runner.invoke(app, ["--help"], env={"COLUMNS": "80"})
    listed = r.output.split("Commands:", 1)[1]   # (the usage line's "[ARGS]..." is click's own)
    assert r.exit_code == 0 and "..." not in listed and "…" not in listed, r.output
    assert max(len(ln) for ln in r.output.splitlines()) <= 80
    flat = "".join(r.output.split())
    for name, module in COMMANDS.items():
        first = __import__(f"reachlab.cli.{module}", fromlist=["command"]).command.__doc__.strip().split("\n")[0]
        assert "".join(first.split()) in flat, name
