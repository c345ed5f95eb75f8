"""Command-line options generated from the settings declarations (:mod:`reachlab.settings`).

A command asks for its settings with one parameter::

    def command(out: Path = ..., config: Config = settings_options("simulate", "subject")):
        config.simulate.start_noise_rad   # reachlab.toml [simulate], --start-noise on top

:func:`expand` (applied to every command by ``reachlab/cli/main.py``) gives Typer, in that
parameter's place, one option per declared ``flag`` of those stages and ``--config FILE``;
it reads the file once with the options given on top (:func:`reachlab.settings.load_config`:
one check of every value, errors naming the flag or ``<file>: section.key``) and calls the
command with the resulting :class:`~reachlab.settings.Config`.  A setting's help is its doc,
unit and declared default.
"""
from __future__ import annotations

import functools
import inspect
import typing
from dataclasses import dataclass
from pathlib import Path

import typer

from reachlab.cli.common import split_values, user_errors
from reachlab.settings import STAGES, Invalid, Setting, SettingError, load_config
from reachlab.settings.config import described, toml_value


@dataclass(frozen=True)
class SettingsOptions:
    """The marker of a command's settings parameter: which stages' flags it offers, which it reads from the
    file without flags (``also``), and whether it takes ``--config`` (``file``)."""

    stages: tuple[str, ...]
    also: tuple[str, ...] = ()
    file: bool = True


def settings_options(*stages: str, also=(), file: bool = True) -> SettingsOptions:
    """Default of a command's ``Config`` parameter: the flags of ``stages``, and ``--config`` if ``file``
    (its help naming the sections of ``stages`` and ``also``)."""
    unknown = [s for s in (*stages, *also) if s not in STAGES]
    if unknown:
        raise ValueError(f"settings_options: unknown stages {unknown}; expected among {list(STAGES)}")
    return SettingsOptions(tuple(stages), tuple(also), file)


def flagged(stages) -> list[tuple[str, Setting]]:
    """``[(stage, Setting)]`` of every declared setting of ``stages`` that has a command-line flag."""
    return [(stage, d) for stage in stages for d in STAGES[stage].declarations().values() if d.flag]


def option_help(decl: Setting) -> str:
    """``Doc [unit]. [default: value]`` (plain text: the help is click's, wrapped, no markup)."""
    text = described(decl)
    shown = "" if decl.default is None else f" [default: {_shown(decl.default)}]"
    first = text[:1].upper() if text[:1].isascii() else text[:1]   # 'λ₀ of …' stays λ
    return first + text[1:] + "." + shown


def _shown(v) -> str:
    if isinstance(v, bool):
        return "on" if v else "off"
    if isinstance(v, (list, tuple)):
        return ", ".join(map(str, v)) or "none"
    return toml_value(v).strip('"') if isinstance(v, str) else str(v)


def _parameter(stage: str, decl: Setting) -> inspect.Parameter:
    """The Typer parameter of one flagged setting (``None`` = not given)."""
    if decl.kind is bool:
        opt = typer.Option(None, f"{decl.flag}/--no-{decl.flag[2:]}", metavar="", help=option_help(decl))
        kind = bool
    else:
        opt = typer.Option(None, decl.flag, help=option_help(decl))
        kind = list[str] if decl.kind is tuple else decl.kind if decl.kind in (int, float) and not decl.parse else str
    return inspect.Parameter(f"{stage}__{decl.name}", inspect.Parameter.KEYWORD_ONLY, default=opt, annotation=kind)


def _config_parameter(marker: SettingsOptions) -> inspect.Parameter:
    tables = " and ".join(dict.fromkeys(f"[{STAGES[s].section}]" for s in (*marker.stages, *marker.also)))
    opt = typer.Option(None, "--config", help=f"reachlab.toml: its {tables} settings (options override).")
    return inspect.Parameter("config_file", inspect.Parameter.KEYWORD_ONLY, default=opt, annotation=Path)


def given_values(marker: SettingsOptions, values: dict) -> dict[str, dict]:
    """``{stage: {key: value}}`` of the flags given (a list split at commas, text through the declared ``parse``).

    Raises
    ------
    SettingError
        A text its ``parse`` refuses, named at the flag.
    """
    out: dict[str, dict] = {}
    for stage, decl in flagged(marker.stages):
        v = values.get(f"{stage}__{decl.name}")
        if v is None or (decl.kind is tuple and not v):
            continue
        if decl.kind is tuple:
            v = tuple(split_values(v))
        elif decl.parse is not None:
            try:
                v = decl.parse(v)
            except Invalid as exc:
                raise SettingError(f"{decl.flag} ({decl.key})", str(exc), v, key=decl.name) from None
        out.setdefault(stage, {})[decl.name] = v
    return out


def expand(command):
    """``command`` as Typer should see it: its ``SettingsOptions`` parameter replaced by the generated options.

    A command without such a parameter is returned as it is.
    """
    sig = inspect.signature(command)
    marked = [p for p in sig.parameters.values() if isinstance(p.default, SettingsOptions)]
    if not marked:
        return command
    target, marker = marked[0].name, marked[0].default
    generated = [_parameter(stage, decl) for stage, decl in flagged(marker.stages)]
    generated += [_config_parameter(marker)] if marker.file else []
    own = [p.replace(kind=inspect.Parameter.KEYWORD_ONLY) for p in sig.parameters.values() if p.name != target]
    hints = typing.get_type_hints(command)

    @functools.wraps(command)
    def run(**kwargs):
        values = {p.name: kwargs.pop(p.name) for p in generated}
        with user_errors():
            config = load_config(values.pop("config_file", None), given=given_values(marker, values))
        return command(**kwargs, **{target: config})

    del run.__wrapped__   # Typer reads the signature below, not the command's
    run.__signature__ = sig.replace(parameters=own + generated)
    run.__annotations__ = {**{p.name: hints.get(p.name, p.annotation) for p in own},
                           **{p.name: p.annotation for p in generated}}
    return run


__all__ = ["SettingsOptions", "settings_options", "expand", "flagged", "option_help", "given_values"]
