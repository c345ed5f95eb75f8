"""Helpers shared by CLI commands: error reporting and subject options."""
from __future__ import annotations

import contextlib
import csv
import io
import warnings

import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import Progress
from rich.table import Table

from reachlab.errors import ReachlabError


def _width() -> int:
    """Terminal width, but never so narrow that the metric tables fold (pipes, CliRunner)."""
    import shutil

    return max(shutil.get_terminal_size(fallback=(180, 24)).columns, 180)


# emoji=False: user and file text such as "raises.py:Boom:" must not turn into emoji; all such text
# is also passed through rich.markup.escape so "[ingest]" keeps its brackets
console = Console(highlight=False, emoji=False, soft_wrap=True, width=_width())
err_console = Console(stderr=True, highlight=False, emoji=False, soft_wrap=True, width=_width())  # one line each


def _one_line_warning(message, category, filename, lineno, line=None) -> str:
    """Warnings shown by the command line: ``warning: <message>`` on one line (no source excerpt)."""
    return f"warning: {message}\n"


warnings.formatwarning = _one_line_warning


@contextlib.contextmanager
def user_errors():
    """Turn a :class:`ReachlabError` into a one-line message and exit code 2."""
    try:
        yield
    except ReachlabError as exc:
        err_console.print(f"[bold red]error:[/] {escape(str(exc))}")
        raise typer.Exit(2) from None


@contextlib.contextmanager
def interruptible(what: str, again: str = "run it again to finish"):
    """Ctrl-C or SIGTERM inside: workers stopped, one line ``interrupted: <what> stopped; <again>``, exit 130/143."""
    from reachlab.processes import Terminated, interrupt_exit_code, sigterm_raises

    try:
        with sigterm_raises():
            yield
    except (KeyboardInterrupt, Terminated) as exc:
        err_console.print(f"[bold red]interrupted:[/] {escape(what)} stopped; {escape(again)}")
        raise typer.Exit(interrupt_exit_code(exc)) from None


def subject_from_options(mass: float, height: float, sex: str):
    """Build a :class:`reachlab.Subject` from CLI options (errors become exit code 2)."""
    from reachlab.body.anthropometry import Subject

    return Subject(mass_kg=mass, height_m=height, sex=sex)


def simulate_settings(config_path, **given):
    """The ``[simulate]`` settings of ``config_path`` with the CLI options that were given on top.

    Options left at ``None`` take the configuration's value (or its default).  The result is a
    :class:`reachlab.study.config.SimulateConfig` (the one :class:`reachlab.simulation.settings.SimulationSettings`
    plus the simulated subject); invalid values raise a ``ReachlabError`` naming the setting.
    """
    import dataclasses

    from reachlab.study.config import load_config

    cfg = load_config(config_path).simulate
    return dataclasses.replace(cfg, **{k: v for k, v in given.items() if v is not None})


# --- options shared by every command that simulates (one declaration each) -------------------
def lambda0_option():
    return typer.Option(None, "--lambda0", help="paper (presets), rule (the paper's rule 1/J of min Error; "
                        "alias auto) or a number. \\[default: paper]")


def formulation_option():
    return typer.Option(None, "--formulation", help="paper (Eq. 2 product, Levenberg-Marquardt) or constrained "
                        "(min Σλ₀J s.t. error ≤ 2 mm, SLSQP). \\[default: paper]")


def damping_option():
    return typer.Option(None, "--damping", help="identity (σI, the paper's Eq. 7) or marquardt (diag JᵀJ). "
                        "\\[default: identity]")


def jacobian_option():
    return typer.Option(None, "--jacobian", help="analytic or fd (the paper's finite differences). "
                        "\\[default: analytic]")


def target_plane_option():
    return typer.Option(None, "--target-plane", help="protocol (the right hand in the paper's protocol posture) "
                        "or midsagittal (projected to y = 0). \\[default: protocol]")


def initial_posture_option():
    return typer.Option(None, "--initial-posture", help="auto (measured mean standing posture when there is "
                        "experimental data, else neutral), zero, or an ingest output DIR. \\[default: auto]")


def starts_option():
    return typer.Option(None, "--starts", help="Optimiser starts per run: start 0 is the paper's, the others "
                        "perturb it (robustness). \\[default: 1]")


def start_noise_option():
    return typer.Option(None, "--start-noise", help="SD of the start perturbation, rad. \\[default: 1e-4]")


def seed_option():
    return typer.Option(None, "--seed", help="Seed of the start perturbations. \\[default: 0]")


def lambda0_value(text):
    """``--lambda0`` text → 'paper' / 'rule' / 'auto' or a number."""
    if text is None:
        return None
    try:
        return float(text)
    except ValueError:
        return text


def split_values(values) -> list[str]:
    """Repeatable and comma-separated alike: ``--cost error,power --cost com`` → ``[error, power, com]``."""
    out: list[str] = []
    for v in values:
        for item in str(v).split(","):
            if item.strip() and item.strip() not in out:
                out.append(item.strip())
    return out


def expand(values: list[str], all_values, what: str) -> list[str]:
    """``all`` → every value; otherwise the values as given (repeated or comma-separated; order kept,
    duplicates dropped)."""
    out: list[str] = []
    for v in split_values(values):
        for item in (all_values if v == "all" else [v]):
            if item not in out:
                out.append(item)
    if not out:
        raise typer.BadParameter(f"no {what} given")
    return out


def emit_table(title: str, headers, rows, /, *, justify=None, out: Console | None = None) -> None:
    """A box-drawn table on a terminal; plain CSV lines (the title as a ``#`` comment) when piped.

    ``rows``: sequences of plain (unescaped) strings; ``justify``: per-column "left"/"right".
    """
    con = out or console
    if not con.is_terminal:
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow(headers)
        writer.writerows(rows)
        con.print(f"# {title}\n" + buf.getvalue().rstrip("\n"), markup=False, highlight=False, soft_wrap=True)
        return
    table = Table(title=escape(title))
    for k, head in enumerate(headers):
        table.add_column(escape(str(head)), justify=(justify or {}).get(k, "left"), no_wrap=k < 3)
    for row in rows:
        table.add_row(*[escape(str(v)) for v in row])
    con.print(table)


def progress_bar(*columns, transient: bool = False) -> Progress:
    """A progress bar on stderr, shown only on a terminal (no frames in a piped stderr)."""
    return Progress(*columns, console=err_console, transient=transient, disable=not err_console.is_terminal)


def status(message: str):
    """A spinner on a terminal; nothing when the output is piped."""
    return console.status(message) if console.is_terminal else contextlib.nullcontext()


def flag_option(default: bool, name: str, help: str):
    """A boolean ``--name/--no-name`` flag (no value placeholder in the help)."""
    return typer.Option(default, f"--{name}/--no-{name}", metavar="", help=help)


def jobs_option(default=1, help: str = "Worker processes."):
    """``-j/--jobs``, the same on every command that runs in parallel."""
    return typer.Option(default, "--jobs", "-j", min=1, help=help)
