"""``reachlab`` — the command-line entry point; each command lives in its own module."""
from __future__ import annotations

import importlib

import typer

from reachlab._version import __version__
from reachlab.cli.common import guarded
from reachlab.cli.options import expand

app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  help="reachlab: optimisation-based full-body reaching (Sha & Thomas) on Pinocchio.")

#: command name → module under reachlab.cli exposing ``command`` (a plain function; its settings parameter,
#: if any, becomes the generated options: reachlab.cli.options.expand; an OSError of any command is one line, exit
#: code 2: reachlab.cli.common.guarded)
COMMANDS = {
    "model": "model_cmd",
    "ingest": "ingest_cmd",
    "synth": "synth_cmd",
    "simulate": "simulate_cmd",
    "compare": "compare_cmd",
    "sweep": "sweep_cmd",
    "fit": "fit_cmd",
    "report": "report_cmd",
    "demo": "demo_cmd",
    "init": "init_cmd",
    "export": "export_cmd",
    "view": "view_cmd",
    "plot": "plot_cmd",
}


def _version(value: bool):
    if value:
        typer.echo(f"reachlab {__version__}")
        raise typer.Exit()


@app.callback()
def _root(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True, metavar="",
                                       help="Print the version and exit.")):
    """reachlab: optimisation-based full-body reaching (Sha & Thomas) on Pinocchio."""


for _name, _module in COMMANDS.items():
    _mod = importlib.import_module(f"reachlab.cli.{_module}")
    _doc = _mod.command.__doc__ or ""
    app.command(_name, help=_doc, short_help=_doc.strip().split("\n")[0])(guarded(expand(_mod.command)))  # wrapped, never cut


def main():
    app()


if __name__ == "__main__":  # python -m reachlab.cli.main
    main()
