"""reachlab.cli.options: every setting declared once, and the command-line options, the TOML keys and the
``reachlab init`` file all derived from those declarations and compared with what the program really has.

The program's side is read from the program itself: the Click parameters of every registered command,
the keys :func:`reachlab.settings.load_config` accepts, and the file ``reachlab init`` writes.  A
hand-written option that repeats a declared flag, a setting declared a second time, a declared
setting missing from the reader, the file or a command, or a command with more than 8 Python
parameters fails here.
"""
from __future__ import annotations

import importlib
import inspect
import re
import tomllib

import pytest
import typer.main
from typer.testing import CliRunner

from reachlab.cli.main import COMMANDS, app
from reachlab.cli.options import SettingsOptions, expand, flagged, given_values, option_help, settings_options
from reachlab.errors import ReachlabError
from reachlab.settings import STAGES, Config, default_toml, load_config
from reachlab.settings.config import described

runner = CliRunner()
#: settings of the same name in several sections: one declaration used by both stages …
SHARED = {"target_plane"}
#: … or different settings that happen to share a word (their docs say what each is)
HOMONYMS = {"order", "seed", "terms", "alpha", "correction",
            "hand_load_kg"}   # synth: an object in both hands of the recorded trials; simulate: a weight in the right
MAX_PARAMETERS = 8


def _modules():
    return {name: importlib.import_module(f"reachlab.cli.{mod}") for name, mod in COMMANDS.items()}


def _marker(module) -> SettingsOptions | None:
    return next((p.default for p in inspect.signature(module.command).parameters.values()
                 if isinstance(p.default, SettingsOptions)), None)


def _declared() -> dict[str, dict]:
    """``{TOML section: {key: Setting}}`` straight from the settings classes (not through the reader's own map)."""
    out: dict[str, dict] = {}
    for cls in STAGES.values():
        for name, decl in cls.declarations().items():
            out.setdefault(cls.section, {})[name] = decl
    return out


def _click_params():
    """``{command: [click.Parameter]}`` of the app as Typer registered it."""
    return {name: cmd.params for name, cmd in typer.main.get_command(app).commands.items()}


def _flags(param) -> set[str]:
    return set(param.opts) | set(param.secondary_opts)


def test_every_setting_declared_once():
    where: dict[str, list] = {}
    for stage, cls in STAGES.items():
        for name, decl in cls.declarations().items():
            where.setdefault(name, []).append((stage, decl))
    for name, places in where.items():
        if len(places) == 1:
            continue
        sections_of = [STAGES[stage].section for stage, _ in places]
        assert len(set(sections_of)) == len(sections_of), f"{name} declared twice in one section: {places}"
        docs = {d.doc for _, d in places}
        if name in SHARED:   # one declaration, used by several stages: identical but for the section
            assert len({(d.doc, d.unit, d.choices, d.flag, d.default) for _, d in places}) == 1, name
        else:
            assert name in HOMONYMS and len(docs) == len(places), \
                f"{name} is declared in {sections_of}: share one declaration or say how they differ"
    flags = [(STAGES[stage].section, d.flag) for stage, cls in STAGES.items()
             for d in cls.declarations().values() if d.flag]
    assert all(re.fullmatch(r"--[a-z0-9][a-z0-9-]*", f) for _, f in flags)


def test_command_line_options_are_the_declared_ones():
    params = _click_params()
    for name, module in _modules().items():
        marker = _marker(module)
        expected = {(f"{stage}__{d.name}", d.flag) for stage in (marker.stages if marker else ())
                    for d in STAGES[stage].declarations().values() if d.flag}
        got = {(p.name, p.opts[0]) for p in params[name] if "__" in p.name}
        assert got == expected, name
        declared = {d.flag for s in (marker.stages + marker.also if marker else ()) for d in
                    STAGES[s].declarations().values() if d.flag}
        own = [p for p in params[name] if "__" not in p.name]
        repeated = [sorted(_flags(p) & declared) for p in own if _flags(p) & declared]
        assert not repeated, f"{name}: option(s) {repeated} written by hand beside their declaration"
        assert (marker is not None and marker.file) == any(p.opts == ["--config"] for p in params[name]), name


def test_each_generated_option_says_its_doc_unit_and_default():
    params = _click_params()
    for name, module in _modules().items():
        marker = _marker(module)
        for stage, decl in flagged(marker.stages if marker else ()):
            p = next(p for p in params[name] if p.name == f"{stage}__{decl.name}")
            assert p.help == option_help(decl) and p.default is None
            assert (decl.kind is bool) == bool(p.secondary_opts) == (p.secondary_opts == [f"--no-{decl.flag[2:]}"])
            if decl.default is not None:
                assert "[default: " in p.help, (name, decl.name)


def test_toml_keys_and_the_init_file_are_the_declared_ones(tmp_path):
    text = default_toml()
    parsed = tomllib.loads(text)
    lines = text.splitlines()
    declared = {sec: set(decls) for sec, decls in _declared().items()}
    assert set(parsed) == set(declared)
    written = {}
    for i, line in enumerate(lines):
        m = re.fullmatch(r"#? ?([a-z0-9_]+) = .*", line)
        if m and not line.startswith("# reachlab"):
            section = next(ln[1:-1] for ln in reversed(lines[:i]) if ln.startswith("["))
            written.setdefault(section, []).append(m.group(1))
            assert lines[i - 1] == f"# {described(_declared()[section][m.group(1)])}", line
    assert {s: set(k) for s, k in written.items()} == declared
    assert all(len(k) == len(set(k)) for k in written.values())
    for section, decls in _declared().items():   # the reader accepts exactly these keys
        for key, decl in decls.items():
            value = decl.default if decl.default is not None else decl.example
            assert value is not None, f"{section}.{key}: unset by default, so reachlab init shows an example"
            p = tmp_path / "one.toml"
            needs = decls[decl.needs] if decl.needs else None     # a setting it needs is written with it
            need = f"{decl.needs} = {_toml(needs.default if needs.default is not None else needs.example)}\n" \
                if needs else ""
            p.write_text(f"[{section}]\n{need}{key} = {_toml(value)}\n")
            load_config(p)
        keys = set(decls)
        p = tmp_path / "bad.toml"
        p.write_text(f"[{section}]\nnot_a_setting = 1\n")
        with pytest.raises(ReachlabError, match=rf"unknown key 'not_a_setting' in \[{section}\]: expected one of "
                                                rf"{re.escape(str(sorted(keys)))}"):
            load_config(p)


def _toml(v):
    from reachlab.settings.config import toml_value

    return toml_value(v)


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_no_command_takes_more_than_eight_parameters(name):
    module = importlib.import_module(f"reachlab.cli.{COMMANDS[name]}")
    assert len(inspect.signature(module.command).parameters) <= MAX_PARAMETERS


def test_given_values_parse_as_declared():
    marker = settings_options("simulate", "compare", "fit")
    got = given_values(marker, {"simulate__lambda0": "1e-3", "simulate__seed": 4, "compare__costs": ["a,b", "c"],
                                "compare__equivalence_margins": "com_ap_mm=20", "fit__cross_validation": False,
                                "fit__terms": [], "simulate__damping": None})
    assert got == {"simulate": {"lambda0": 1e-3, "seed": 4}, "fit": {"cross_validation": False},
                   "compare": {"costs": ("a", "b", "c"), "equivalence_margins": {"com_ap_mm": 20.0}}}
    with pytest.raises(ReachlabError, match=r"^--tost \(compare\.equivalence_margins\): expected METRIC=MARGIN"):
        given_values(marker, {"compare__equivalence_margins": "x"})
    with pytest.raises(ValueError, match="unknown stages"):
        settings_options("simulation")


def test_expand_hands_the_command_one_config(tmp_path):
    seen = {}

    def command(n: int = typer.Option(1, "--n"), config: Config = settings_options("sweep", also=("simulate",))):
        seen.update(n=n, config=config)

    one = typer.Typer(rich_markup_mode=None)   # as reachlab's app: plain help text, no markup
    one.command()(expand(command))
    p = tmp_path / "r.toml"
    p.write_text('[simulate]\nseed = 5\n[sweep]\ntrajectories = false\n')
    r = runner.invoke(one, ["--n", "2", "--trajectories", "--config", str(p)])
    assert r.exit_code == 0, r.output
    assert seen["n"] == 2 and seen["config"].sweep.trajectories is True and seen["config"].simulate.seed == 5
    help_text = runner.invoke(one, ["--help"], env={"COLUMNS": "200"}).output
    flat = " ".join(help_text.split())
    assert "[sweep] and [simulate] settings" in flat and "--lambda0-grid" in flat
    assert expand(len) is len
