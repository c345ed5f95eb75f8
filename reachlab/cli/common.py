"""Helpers shared by CLI commands: error reporting, tables, progress, shared options (the settings' options are
generated: reachlab/cli/options.py)."""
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


#: exit code of an output fault (and of bad input): apart from 1, "some trials, runs or units failed"
EXIT_FAULT = 2


@contextlib.contextmanager
def output_faults():
    """An :class:`OSError` (read-only folder, full disk, ``--out`` an existing file) → one line naming the path
    and the cause, exit code 2 — never a traceback."""
    from reachlab.io.atomic import fault_line

    try:
        yield
    except OSError as exc:
        err_console.print(f"[bold red]error:[/] {escape(fault_line(exc))}")
        raise typer.Exit(EXIT_FAULT) from None


@contextlib.contextmanager
def summarised_warnings():
    """Every warning raised while a command runs (in this process, or in a worker and raised again here:
    :class:`reachlab.processes.WorkerWarning`) is shown once, at the command's end: one line per distinct
    message, ``(×n)`` when it came n times, after a line with the count.  A wait for a busy folder is also
    shown at once."""
    from reachlab.processes import FolderBusyWarning

    counts: dict[str, int] = {}

    def collect(message, category, filename, lineno, file=None, line=None):
        text = " ".join(str(message).split())
        if issubclass(category, FolderBusyWarning):
            err_console.print(f"warning: {escape(text)}")
        counts[text] = counts.get(text, 0) + 1

    with warnings.catch_warnings():
        warnings.simplefilter("always")   # every occurrence reaches collect(), which counts it
        for quiet in (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning):
            warnings.simplefilter("ignore", quiet)   # as Python's default filters: for developers, not users
        warnings.showwarning = collect
        try:
            yield counts
        finally:
            print_warnings(counts)


def print_warnings(counts: dict[str, int]) -> None:
    """``warnings: N (k distinct)`` then ``warning: <message> (×n)``, one line each (nothing without warnings)."""
    if not counts:
        return
    total = sum(counts.values())
    err_console.print(f"warnings: {total} ({len(counts)} distinct)")
    for text, n in counts.items():
        err_console.print(f"warning: {escape(text)}" + (f" (×{n})" if n > 1 else ""))


def guarded(command):
    """``command`` run inside :func:`output_faults` and :func:`summarised_warnings` (applied to every command by
    ``reachlab/cli/main.py``)."""
    import functools

    @functools.wraps(command)
    def run(*args, **kwargs):
        with output_faults(), summarised_warnings():
            return command(*args, **kwargs)

    return run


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


def subject_of(settings):
    """The :class:`reachlab.Subject` of the ``[simulate]`` subject settings (errors become exit code 2)."""
    from reachlab.body.anthropometry import Subject

    return Subject(**settings.to_dict())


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
    duplicates dropped); ``ALL``, ``High`` … name ``all``, ``high`` (letter case does not matter)."""
    known = {str(a).casefold(): a for a in all_values}
    out: list[str] = []
    for v in split_values(values):
        v = "all" if v.casefold() == "all" else known.get(v.casefold(), v)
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
