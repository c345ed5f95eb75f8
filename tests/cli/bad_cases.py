"""The bad-input cases of ``tests/cli/test_bad_input.py`` (issue 11): one :class:`Case` per test id.

Each case prepares its inputs in a private folder (``setup(ctx)``), runs one CLI command
(``argv``, with ``{placeholders}`` filled from ``ctx.vars``) and states what must come out:
the exit code, and a regular expression that one *line* of the output must match (``@name@``
in it is replaced by ``re.escape(ctx.rx[name])``).  ``kind`` says which line:

* ``error``   — ``error: <message>`` on stderr (a bad parameter, config or input; exit 2);
* ``failed``  — ``FAILED <file>: <reason>`` (ingest) or ``FAILED <target> / <cost>: <reason>``
  (simulate) — one bad trial or run, the others processed (exit 1);
* ``usage``   — a usage error of typer/click (exit 2; its message is shown in a panel, which is
  matched with the panel's lines joined);
* ``warning`` — ``warning: <message>`` (exit 0);
* ``trial-warning`` — ``WARNING <file>: <message>`` (ingest: a trial processed with a warning, exit 0);
* ``ok``      — a plain line of the summary (exit 0).

``good``: trial files that must still be ok in the trials table; ``bad``: trial files that must be
listed there as not ok; ``absent``: globs (relative to the case folder) that must match no file
afterwards (no partial output); ``check(ctx, result)``: any further assertion.
"""
from __future__ import annotations

import json
import os
import re
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import pytest

from tests.ingest.badfiles import BAD, make_bad

#: the shared real sample files (``../shared/data`` beside the repository)
SHARED_DATA = Path(os.environ.get("REACHLAB_SHARED_DATA", Path(__file__).resolve().parents[3] / "shared" / "data"))
GOOD = "S01_high_1.txt"  # the one trial of the tiny synthetic cohort


@dataclass
class Case:
    id: str
    setup: Callable | None
    argv: list
    exit: int
    regex: str
    kind: str = "error"
    good: tuple = ()
    bad: tuple = ()
    absent: tuple = ()
    check: Callable | None = None


class Ctx:
    """A case's private folder and the shared fixtures, copied on demand."""

    def __init__(self, tmp: Path, request):
        self.tmp = tmp
        self._request = request
        self.vars = {"tmp": str(tmp), "out": str(tmp / "out"), "cfg": str(tmp / "reachlab.toml"),
                     "raw": str(tmp / "raw")}
        self.rx: dict[str, str] = {}

    # --- shared fixtures (module scoped), each copied into the case folder
    def raw(self) -> Path:
        """A copy of the tiny cohort (one good trial + subjects.csv) at ``{raw}``."""
        src, dst = self._request.getfixturevalue("cohort"), self.tmp / "raw"
        if not dst.exists():
            dst.mkdir()
            for name in (GOOD, "subjects.csv"):
                shutil.copy2(src / name, dst / name)
        return dst

    def copy_of(self, fixture: str, name: str) -> Path:
        """A copy of the folder made by ``fixture`` at ``{name}``."""
        dst = self.tmp / name
        shutil.copytree(self._request.getfixturevalue(fixture), dst)
        self.vars[name] = str(dst)
        return dst

    @property
    def good(self) -> Path:
        return self.raw() / GOOD

    def config(self, text: str) -> Path:
        p = self.tmp / "reachlab.toml"
        p.write_text(text, encoding="utf-8")
        return p

    def plugin(self, filename: str, source: str) -> Path:
        d = self.tmp / "plugins"
        d.mkdir(exist_ok=True)
        p = d / filename
        p.write_text(source, encoding="utf-8")
        self.vars[Path(filename).stem] = str(p)
        return p


# --- sensor-trial file helpers ----------------------------------------------------------------
def lines_of(path: Path) -> list[str]:
    return path.read_text(encoding="utf-8").split("\n")[:-1]


def write_lines(path: Path, lines: list[str]) -> None:
    path.write_text("\n".join(lines) + ("\n" if lines else ""), encoding="utf-8")


def header_index(lines) -> int:
    """0-based index of the ``Sample #`` header line (its file row is this + 1)."""
    return next(i for i, ln in enumerate(lines) if ln.startswith("Sample #"))


def second_trial(ctx, name="S01_high_2.txt") -> list[str]:
    """The good trial's lines as trial 2 (so a variant of it is not a duplicate of the good trial)."""
    lines = lines_of(ctx.good)
    return [("# trial: 2" if ln.startswith("# trial:") else ln) for ln in lines]


def set_column(lines, column, value, samples) -> list[str]:
    h = header_index(lines)
    j = lines[h].split("\t").index(column)
    for k in samples:
        f = lines[h + 1 + k].split("\t")
        f[j] = value
        lines[h + 1 + k] = "\t".join(f)
    return lines


def drop_columns(lines, columns) -> list[str]:
    h = header_index(lines)
    idx = sorted((lines[h].split("\t").index(c) for c in columns), reverse=True)
    for i in range(h, len(lines)):
        f = lines[i].split("\t")
        for j in idx:
            del f[j]
        lines[i] = "\t".join(f)
    return lines


def bad_trial(name, edit):
    """Setup: the good trial beside ``name``, a trial-2 copy of it changed by ``edit(lines, ctx)``."""
    def setup(ctx):
        lines = second_trial(ctx)
        write_lines(ctx.raw() / name, edit(lines, ctx))
    return setup


def _kind_setup(kind):
    def setup(ctx):
        ctx.raw()
        template = ctx.tmp / "template_trial2.txt"  # outside raw: not a trial itself
        write_lines(template, second_trial(ctx))
        make_bad(kind, template, ctx.raw() / f"bad_{kind}.txt")
        template.unlink()
    return setup


def _spike(lines, ctx):
    h = header_index(lines)
    ctx.rx["row"] = str(h + 2 + 200)  # file row of sample 200 (0-based)
    return set_column(lines, "l_forearm_azimuth", "1e300", [200])


def _far_positions(lines, ctx):
    h = header_index(lines)
    ctx.rx["row"] = str(h + 2)  # the first sample
    return set_column(lines, "t1_x", "1e300", range(len(lines) - h - 1))


def _missing_sensor(lines, ctx):
    ctx.rx["row"] = str(header_index(lines) + 1)  # the header row
    return drop_columns(lines, [f"r_thigh_{f}" for f in ("azimuth", "elevation", "roll", "x", "y", "z")])


def _preamble(key, value):
    def edit(lines, ctx):
        i = next(i for i, ln in enumerate(lines) if ln.startswith(f"# {key}:"))
        ctx.rx["row"] = str(i + 1)
        if value is None:
            del lines[i]
        else:
            lines[i] = f"# {key}: {value}"
        return lines
    return edit


def _header_only(lines, ctx):
    return lines[: header_index(lines) + 1]


def _decreasing_time(lines, ctx):
    h = header_index(lines)
    j = lines[h].split("\t").index("time")
    ctx.rx["row"] = str(h + 2 + 301)
    return set_column(lines, "time", lines[h + 1 + 299].split("\t")[j], [301])


def _inf_cell(lines, ctx):
    ctx.rx["row"] = str(header_index(lines) + 2 + 42)
    return set_column(lines, "sacrum_y", "inf", [42])


def _undecodable(ctx):
    ctx.raw()
    (ctx.raw() / "bad_bytes.txt").write_bytes(b"\xff\xfe\x00\x81\x9d garbage \xc3\x28\n" + bytes(range(128, 256)))


def _static_trial(ctx):
    """Quiet standing: every sample equal to the first (sample number and time go on)."""
    lines = second_trial(ctx)
    h = header_index(lines)
    names = lines[h].split("\t")
    t = names.index("time")
    first = lines[h + 1].split("\t")
    for i in range(h + 1, len(lines)):
        f = lines[i].split("\t")
        g = list(first)
        g[0], g[t] = f[0], f[t]
        lines[i] = "\t".join(g)
    write_lines(ctx.raw() / "S01_high_2.txt", lines)


def _static_is_none(ctx, result):
    from reachlab.ingest import load_trials

    rows = load_trials(ctx.tmp / "out").set_index("source")
    assert rows.loc["S01_high_2.txt", "movement"] == "none", rows.loc["S01_high_2.txt"].to_dict()
    assert bool(rows.loc["S01_high_2.txt", "ok"])


def _subjects(text=None, replace=None):
    def setup(ctx):
        p = ctx.raw() / "subjects.csv"
        if text is not None:
            p.write_text(text, encoding="utf-8")
        else:
            old, new = replace
            body = p.read_text(encoding="utf-8")
            assert old in body, body
            p.write_text(body.replace(old, new, 1), encoding="utf-8")
    return setup


def _dup_subject(ctx):
    p = ctx.raw() / "subjects.csv"
    lines = p.read_text(encoding="utf-8").splitlines()
    p.write_text("\n".join(lines + [lines[1]]) + "\n", encoding="utf-8")


def _with_config(text, raw=True):
    def setup(ctx):
        if raw:
            ctx.raw()
        ctx.config(text)
    return setup


def _existing_file(ctx):
    ctx.raw()
    (ctx.tmp / "out.txt").write_text("not a folder\n", encoding="utf-8")
    ctx.vars["file"] = str(ctx.tmp / "out.txt")


def _empty_raw(ctx):
    (ctx.tmp / "raw").mkdir()


def _raw_without_trials(ctx):
    ctx.raw()
    ctx.good.unlink()


# --- simulate ---------------------------------------------------------------------------------
PLUGIN_HEAD = "import numpy as np\n\n\n"
PLUGINS = {
    "ok.py": "class Ok:\n    name = 'ok'\n    kind = 'integral'\n\n    def u(self, ev):\n"
             "        return np.zeros((ev.t.size, 1))\n",
    "raises.py": "class Boom:\n    name = 'boom'\n    kind = 'integral'\n\n    def u(self, ev):\n"
                 "        raise RuntimeError('kaboom [inside] :fire: here')\n",
    "nan.py": "class NaNCost:\n    name = 'nan_cost'\n    kind = 'integral'\n\n    def u(self, ev):\n"
              "        return np.full((ev.t.size, 1), np.nan)\n",
    "shape.py": "class WrongShape:\n    name = 'wrong_shape'\n    kind = 'integral'\n\n    def u(self, ev):\n"
                "        return np.zeros(ev.t.size + 3)\n",
    "noname.py": "class NoName:\n    kind = 'integral'\n\n    def u(self, ev):\n"
                 "        return np.zeros((ev.t.size, 1))\n",
    "syntax.py": "class Broken(:\n    name = 'broken'\n",
    "badkind.py": "class BadKind:\n    name = 'bad_kind'\n    kind = 'sometimes'\n\n    def u(self, ev):\n"
                  "        return np.zeros((ev.t.size, 1))\n",
    "ctor.py": "class Ctor:\n    name = 'ctor'\n    kind = 'integral'\n\n    def __init__(self):\n"
               "        raise ValueError('needs a weight')\n\n    def u(self, ev):\n        return ev.t\n",
}


def _plugin(filename):
    def setup(ctx):
        ctx.plugin(filename, PLUGIN_HEAD + PLUGINS[filename])
    return setup


def _no_emoji(ctx, result):
    assert "raises.py:Boom" in result.output and "💥" not in result.output and "🔥" not in result.output
    assert ":fire:" in result.output and "[inside]" in result.output


def _corrupt_cache(suffix):
    def setup(ctx):
        sim = ctx.copy_of("sim_out", "sim")
        (f,) = (sim / "runs").glob(f"*{suffix}")
        f.write_bytes(b"{ this is not " + (b"json" if suffix == ".json" else b"parquet PAR1"))
        ctx.rx["file"] = f.name
        ctx.vars["corrupt"] = str(f)
    return setup


def _recomputed(ctx, result):
    f = Path(ctx.vars["corrupt"])
    if f.suffix == ".json":
        rec = json.loads(f.read_text())
        assert rec["error"] == "" and rec["converged"], rec
    else:
        assert len(pd.read_parquet(f)) > 0
    assert "1 new trajectories (0 reused)" in " ".join(result.output.split())


# --- compare / report -------------------------------------------------------------------------
def _reference_missing_trajectory(ctx):
    ref = ctx.copy_of("ingested", "ref")
    (ref / "trajectories" / GOOD.replace(".txt", ".parquet")).unlink()


def _reference_without_tables(ctx):
    (ctx.tmp / "ref").mkdir()
    (ctx.tmp / "ref" / "notes.txt").write_text("no tables here\n")
    ctx.vars["ref"] = str(ctx.tmp / "ref")


def _reports_without_compare(ctx):
    d = ctx.tmp / "reports"
    (d / "tables").mkdir(parents=True)
    ctx.vars["reports"] = str(d)


def _corrupt_report_run(ctx):
    reports = ctx.copy_of("compare_out", "reports")
    # a run of the comparison's own configuration (paper formulation), not a claim variant
    f = min((reports / "simulations" / "runs").glob("high__power__paper__*.parquet"))
    f.write_bytes(b"PAR1 truncated by a full disk")
    ctx.rx["file"] = f.name


# --- real files -------------------------------------------------------------------------------
REAL_FILES = ("opensim-core/gait10dof18musc_subject01_walk_grf.mot", "opensim-core/orientation_quats.sto",
              "opensim-core/std_subject01_walk1_ik.mot", "opensim-core/subject01_synthetic_marker_data.trc",
              "opensim-core/walking2.c3d", "opensim-mot/inverse_kin.mot")


def real_file(rel: str) -> Path:
    p = SHARED_DATA / rel
    if not p.is_file():
        pytest.skip(f"real sample file {p} not present")
    return p


def _real_folder(ctx):
    """The good trial, subjects.csv and every real data file (not *.txt: listed as unusable, not read as trials)."""
    ctx.raw()
    for rel in REAL_FILES:
        shutil.copy2(real_file(rel), ctx.raw() / Path(rel).name)


def _every_real_file_listed(ctx, result):
    """Each real file is named on a FAILED line of its own (unusable files are not trials: no trials row)."""
    failed = [ln for ln in result.output.splitlines() if ln.strip().startswith("FAILED")]
    missing = [Path(rel).name for rel in REAL_FILES if not any(f"FAILED {Path(rel).name}:" in ln for ln in failed)]
    assert not missing, f"not listed as unusable: {missing}"


def _real_as_trial(rel):
    def setup(ctx):
        ctx.raw()
        shutil.copy2(real_file(rel), ctx.raw() / Path(rel).name)
        ctx.config('[ingest]\npattern = "*.*"\n')
    return setup


def _touch(name):
    def setup(ctx):
        (ctx.tmp / name).write_text("already here\n")
    return setup


# --- the table ----------------------------------------------------------------------------------
ING = ["ingest", "{raw}", "--out", "{out}"]
ING_CFG = ING + ["--config", "{cfg}"]
SIM = ["simulate", "--target", "high", "--out", "{out}"]
SIM_ERR = SIM + ["--cost", "error"]
NOTHING = ("out",)  # a command that fails before doing anything writes no file


def _ingest_cases():
    c = [
        Case("ingest-missing-raw-dir", None, ["ingest", "{tmp}/no_such_dir", "--out", "{out}"], 2,
             r"^error: .*no_such_dir.*input directory|^error: .*input directory.*no_such_dir", absent=NOTHING),
        Case("ingest-raw-dir-is-a-file", _touch("raw.txt"), ["ingest", "{tmp}/raw.txt", "--out", "{out}"], 2,
             r"^error: .*raw\.txt", absent=NOTHING),
        Case("ingest-empty-raw-dir", _empty_raw, ING, 2, r"^error: .*raw\b", absent=NOTHING),
        Case("ingest-no-trial-files", _raw_without_trials, ING, 2, r"^error: .*raw.*(\*\.txt|trial)",
             absent=NOTHING),
        Case("ingest-missing-subjects-csv", lambda ctx: (ctx.raw() / "subjects.csv").unlink(), ING, 2,
             r"^error: .*subjects\.csv", absent=NOTHING),
        Case("ingest-subjects-delimiters-only", _subjects(",,,\n,,,\n"), ING, 2,
             r"^error: .*subjects\.csv, row 1: no header row", absent=NOTHING),
        Case("ingest-subjects-mass-5000", _subjects(replace=(",72.8,", ",5000,")), ING, 2,
             r"^error: .*subjects\.csv, row 2, column 'mass_kg': .*'5000'", absent=NOTHING),
        Case("ingest-subjects-height-cm", _subjects(replace=(",1.661,", ",170,")), ING, 2,
             r"^error: .*subjects\.csv, row 2, column 'height_m': .*centimetres", absent=NOTHING),
        Case("ingest-subjects-unknown-sex", _subjects(replace=(",female,", ",x,")), ING, 2,
             r"^error: .*subjects\.csv, row 2, column 'sex'", absent=NOTHING),
        Case("ingest-subjects-non-numeric-age", _subjects(replace=(",21.8,", ",twenty,")), ING, 2,
             r"^error: .*subjects\.csv, row 2, column 'age_yr'.*'twenty'", absent=NOTHING),
        Case("ingest-subjects-missing-column", _subjects(
            "subject,sex,age_yr,height_m\nS01,female,21.8,1.661\n"), ING, 2,
             r"^error: .*subjects\.csv, row 1, column 'mass_kg': missing required column", absent=NOTHING),
        Case("ingest-subjects-duplicate-id", _dup_subject, ING, 2,
             r"^error: .*subjects\.csv, row 3, column 'subject': duplicate subject id 'S01'", absent=NOTHING),
    ]
    for kind, (_, reason) in BAD.items():
        name = f"bad_{kind}.txt"
        c.append(Case(f"ingest-badfile-{kind}", _kind_setup(kind), ING, 1,
                      rf"FAILED {re.escape(name)}: .*{re.escape(name)}.*{re.escape(reason)}", kind="failed",
                      good=(GOOD,), bad=(name,)))
    t = "bad_{}.txt"
    c += [
        Case("ingest-missing-sensor", bad_trial(t.format("sensor"), _missing_sensor), ING, 1,
             r"FAILED bad_sensor\.txt: .*bad_sensor\.txt, row @row@, column 'r_thigh_azimuth': "
             r"missing required sensor", kind="failed", good=(GOOD,), bad=("bad_sensor.txt",)),
        Case("ingest-angle-spike-1e300", bad_trial(t.format("spike"), _spike), ING, 1,
             r"FAILED bad_spike\.txt: .*bad_spike\.txt, row @row@, column 'l_forearm_azimuth': impossible angle",
             kind="failed", good=(GOOD,), bad=("bad_spike.txt",)),
        Case("ingest-positions-1e300-mm", bad_trial(t.format("far"), _far_positions), ING, 1,
             r"FAILED bad_far\.txt: .*bad_far\.txt, row @row@, column 't1_x': impossible position",
             kind="failed", good=(GOOD,), bad=("bad_far.txt",)),
        Case("ingest-undecodable-bytes", _undecodable, ING, 1,
             r"FAILED bad_bytes\.txt: .*bad_bytes\.txt.*(UTF-8|utf-8|decod|encoding|text)", kind="failed",
             good=(GOOD,), bad=("bad_bytes.txt",)),
        Case("ingest-unknown-target", bad_trial(t.format("target"), _preamble("target", "top")), ING, 1,
             r"FAILED bad_target\.txt: .*bad_target\.txt, row @row@.*'top'", kind="failed", good=(GOOD,),
             bad=("bad_target.txt",)),
        Case("ingest-unknown-position-unit", bad_trial(t.format("unit"), _preamble("position_unit", "inch")),
             ING, 1, r"FAILED bad_unit\.txt: .*bad_unit\.txt, row @row@.*'inch'", kind="failed", good=(GOOD,),
             bad=("bad_unit.txt",)),
        Case("ingest-transmitter-not-a-rotation", bad_trial(t.format("rot"), _preamble(
            "transmitter_to_world", "1,0,0,0,1,0,0,0,2")), ING, 1,
             r"FAILED bad_rot\.txt: .*bad_rot\.txt, row @row@", kind="failed", good=(GOOD,), bad=("bad_rot.txt",)),
        Case("ingest-missing-preamble-key", bad_trial(t.format("norate"), _preamble("rate_hz", None)), ING, 1,
             r"FAILED bad_norate\.txt: .*bad_norate\.txt, row \d+.*rate_hz", kind="failed", good=(GOOD,),
             bad=("bad_norate.txt",)),
        Case("ingest-header-only", bad_trial(t.format("nosamples"), _header_only), ING, 1,
             r"FAILED bad_nosamples\.txt: .*bad_nosamples\.txt", kind="failed", good=(GOOD,),
             bad=("bad_nosamples.txt",)),
        Case("ingest-decreasing-time", bad_trial(t.format("time"), _decreasing_time), ING, 1,
             r"FAILED bad_time\.txt: .*bad_time\.txt, row @row@, column 'time'", kind="failed", good=(GOOD,),
             bad=("bad_time.txt",)),
        Case("ingest-infinite-cell", bad_trial(t.format("inf"), _inf_cell), ING, 1,
             r"FAILED bad_inf\.txt: .*bad_inf\.txt, row @row@, column 'sacrum_y'", kind="failed", good=(GOOD,),
             bad=("bad_inf.txt",)),
        Case("ingest-out-is-a-file", _existing_file, ["ingest", "{raw}", "--out", "{file}"], 2,
             r"^error: .*out\.txt", check=lambda ctx, r: _unchanged_file(ctx)),
        Case("ingest-jobs-0", lambda ctx: ctx.raw(), ING + ["--jobs", "0"], 2, r"Invalid value for '--jobs'.*greater than or equal to 1",
             kind="usage", absent=NOTHING),
        Case("ingest-config-missing-file", lambda ctx: ctx.raw(), ING_CFG, 2, r"^error: .*reachlab\.toml",
             absent=NOTHING),
        Case("ingest-config-wrong-type", _with_config('[ingest]\nwindow = "x"\n'), ING_CFG, 2,
             r"^error: .*reachlab\.toml: ingest\.window: .*'x'", absent=NOTHING),
        Case("ingest-config-strict-not-a-boolean", _with_config('[ingest]\nstrict = "yes"\n'), ING_CFG, 2,
             r"^error: .*reachlab\.toml: ingest\.strict: expected true or false, got 'yes'", absent=NOTHING),
        Case("ingest-config-unknown-key", _with_config("[ingest]\nthreshold = 0.1\n"), ING_CFG, 2,
             r"^error: .*reachlab\.toml: unknown key 'threshold' in \[ingest\]", absent=NOTHING),
        Case("ingest-config-unknown-section", _with_config("[ingestion]\nwindow = 61\n"), ING_CFG, 2,
             r"^error: .*reachlab\.toml: unknown section \[ingestion\]", absent=NOTHING),
        Case("ingest-config-invalid-toml", _with_config("[ingest\nwindow = = 3\n"), ING_CFG, 2,
             r"^error: .*reachlab\.toml: expected valid TOML", absent=NOTHING),
        Case("ingest-config-end-effector-nose", _with_config('[ingest]\nend_effector = "nose"\n'), ING_CFG, 2,
             r"^error: .*reachlab\.toml: ingest\.end_effector: .*'nose'", absent=NOTHING),
        Case("ingest-config-static-s-100", _with_config("[ingest]\nstatic_s = 100\n"), ING_CFG, 2,
             r"^error: .*reachlab\.toml: ingest\.static_s: .*100", absent=NOTHING),
        Case("ingest-config-even-window", _with_config("[ingest]\nwindow = 60\n"), ING_CFG, 2,
             r"^error: .*reachlab\.toml: ingest\.window: expected an odd", absent=NOTHING),
        Case("ingest-config-static-file-missing", _with_config('[ingest]\nstatic_file = "{subject}_static.txt"\n'),
             ING_CFG, 1, r"FAILED S01_high_1\.txt: .*S01_static\.txt", kind="failed", bad=(GOOD,)),
        Case("ingest-quiet-standing-trial-is-ok", _static_trial, ING, 0, r"^ingest: .*2 ok.*0 failed", kind="ok",
             good=(GOOD, "S01_high_2.txt"), check=_static_is_none),
    ]
    return c


def _unchanged(path, text):
    assert path.read_text() == text, f"{path} was changed"


def _unchanged_file(ctx):
    _unchanged(ctx.tmp / "out.txt", "not a folder\n")


def _simulate_cases():
    one_run = ("out/runs",)  # a failed run stores nothing under runs/
    cost = lambda spec: SIM + ["--cost", spec]
    return [
        # a cost is parsed once, before any run (reachlab.simulation.costspec): a cost that cannot be resolved is
        # one error naming it, and nothing is written; a plug-in that fails while running is a failed run
        Case("simulate-unknown-cost", None, cost("teleport"), 2, r"^error: cost: unknown term 'teleport'",
             absent=NOTHING),
        Case("simulate-old-jerk-spelling", None, cost("jerk"), 2,
             r"^error: cost 'jerk': .*--reference-motion min-jerk.*'error\+jerk'", absent=NOTHING),
        Case("simulate-power-plus-power", None, cost("power+power"), 2,
             r"^error: cost 'power\+power': term 'power' appears twice", absent=NOTHING),
        Case("simulate-plugin-file-missing", None, cost("error+{tmp}/plugins/nope.py:Thing"), 2,
             r"^error: cost '\S*nope\.py:Thing': .*nope\.py does not exist", absent=NOTHING),
        Case("simulate-plugin-class-missing", _plugin("ok.py"), cost("error+{ok}:Nope"), 2,
             r"^error: cost '\S*ok\.py:Nope': .*has no attribute 'Nope'", absent=NOTHING),
        Case("simulate-plugin-module-missing", None, cost("nosuch.mod:Thing"), 2,
             r"^error: cost 'nosuch\.mod:Thing': .*cannot import module 'nosuch\.mod'", absent=NOTHING),
        Case("simulate-plugin-u-raises", _plugin("raises.py"), cost("error+{raises}:Boom"), 1,
             r"FAILED high / error\+\S*raises\.py:Boom: .*u\(\) raised RuntimeError: kaboom \[inside\] :fire: here",
             kind="failed", absent=one_run, check=lambda ctx, r: _no_emoji(ctx, r)),
        Case("simulate-plugin-returns-nan", _plugin("nan.py"), cost("error+{nan}:NaNCost"), 1,
             r"FAILED high / error\+\S*nan\.py:NaNCost: .*'nan_cost'.*non-finite", kind="failed", absent=one_run),
        Case("simulate-plugin-wrong-shape", _plugin("shape.py"), cost("error+{shape}:WrongShape"), 1,
             r"FAILED high / error\+\S*shape\.py:WrongShape: .*'wrong_shape'.*shape", kind="failed",
             absent=one_run),
        Case("simulate-plugin-no-name", _plugin("noname.py"), cost("error+{noname}:NoName"), 2,
             r"^error: cost '\S*noname\.py:NoName': .*missing attribute 'name'", absent=NOTHING),
        Case("simulate-plugin-syntax-error", _plugin("syntax.py"), cost("error+{syntax}:Broken"), 2,
             r"^error: cost '\S*syntax\.py:Broken': .*syntax\.py.*SyntaxError", absent=NOTHING),
        Case("simulate-plugin-bad-kind", _plugin("badkind.py"), cost("error+{badkind}:BadKind"), 2,
             r"^error: cost '\S*badkind\.py:BadKind': .*kind must be 'integral' or 'final'.*'sometimes'",
             absent=NOTHING),
        Case("simulate-plugin-constructor-raises", _plugin("ctor.py"), cost("error+{ctor}:Ctor"), 2,
             r"^error: cost '\S*ctor\.py:Ctor': .*Ctor\(\) raised ValueError: needs a weight", absent=NOTHING),
        Case("simulate-target-bogus", None, ["simulate", "--target", "bogus", "--cost", "error", "--out", "{out}"],
             2, r"--target: .*'bogus'", kind="usage", absent=NOTHING),
        Case("simulate-mass-5000", None, SIM_ERR + ["--mass", "5000"], 2, r"^error: .*mass.*5000", absent=NOTHING),
        Case("simulate-height-170", None, SIM_ERR + ["--height", "170"], 2, r"^error: .*height.*170.*centimetres",
             absent=NOTHING),
        Case("simulate-sex-other", None, SIM_ERR + ["--sex", "other"], 2, r"^error: .*sex.*'other'", absent=NOTHING),
        Case("simulate-lambda0-bogus", None, SIM_ERR + ["--lambda0", "bogus"], 2, r"^error: .*lambda0.*'bogus'",
             absent=NOTHING),
        Case("simulate-starts-0", None, SIM_ERR + ["--starts", "0"], 2, r"^error: .*starts.*0", absent=NOTHING),
        Case("simulate-formulation-bogus", None, SIM_ERR + ["--formulation", "bogus"], 2,
             r"^error: .*formulation.*'bogus'", absent=NOTHING),
        Case("simulate-initial-posture-missing-dir", None, SIM_ERR + ["--initial-posture", "{tmp}/no_such_ingest"],
             2, r"^error: .*no_such_ingest", absent=NOTHING),
        Case("simulate-config-dt-fast", _with_config('[simulate]\ndt_s = "fast"\n', raw=False),
             SIM_ERR + ["--config", "{cfg}"], 2, r"^error: .*reachlab\.toml: simulate\.dt_s: .*'fast'",
             absent=NOTHING),
        Case("simulate-config-dt-zero", _with_config("[simulate]\ndt_s = 0.0\n", raw=False),
             SIM_ERR + ["--config", "{cfg}"], 2, r"^error: .*reachlab\.toml: simulate\.dt_s: .*0\.0", absent=NOTHING),
        Case("simulate-config-error-tol-x", _with_config('[simulate]\nerror_tol_m = "x"\n', raw=False),
             SIM_ERR + ["--config", "{cfg}"], 2, r"^error: .*reachlab\.toml: simulate\.error_tol_m: .*'x'",
             absent=NOTHING),
        Case("simulate-config-unknown-key-brackets", _with_config("[simulate]\nspeed = 3\n", raw=False),
             SIM_ERR + ["--config", "{cfg}"], 2, r"^error: .*reachlab\.toml: unknown key 'speed' in \[simulate\]",
             absent=NOTHING),
        Case("simulate-corrupt-cached-json", _corrupt_cache(".json"), ["simulate", "--target", "high", "--cost",
             "error", "--out", "{sim}"], 0, r"^warning: .*@file@: cached run unreadable", kind="warning",
             check=_recomputed),
        Case("simulate-corrupt-cached-parquet", _corrupt_cache(".parquet"), ["simulate", "--target", "high",
             "--cost", "error", "--out", "{sim}"], 0, r"^warning: .*@file@: cached run unreadable", kind="warning",
             check=_recomputed),
    ]


def _compare_cases():
    cmp = ["compare", "--out", "{out}"]
    return [
        Case("compare-reference-missing-dir", None, cmp + ["--reference", "{tmp}/no_such_ingest"], 2,
             r"^error: .*no_such_ingest", absent=NOTHING),
        Case("compare-reference-without-tables", _reference_without_tables, cmp + ["--reference", "{ref}"], 2,
             r"^error: .*ref.*trials\.parquet", absent=NOTHING),
        Case("compare-reference-trajectory-deleted", _reference_missing_trajectory, cmp + ["--reference", "{ref}"],
             2, r"^error: .*S01_high_1\.parquet.*missing", absent=("out/simulations/runs/*.json", "out/tables")),
        Case("compare-config-costs-5", _with_config("[compare]\ncosts = 5\n", raw=False), cmp + ["--config", "{cfg}"],
             2, r"^error: .*reachlab\.toml: compare\.costs: .*5", absent=NOTHING),
        Case("compare-config-correction-bogus", _with_config('[compare]\ncorrection = "bonferroni"\n', raw=False),
             cmp + ["--config", "{cfg}"], 2, r"^error: .*reachlab\.toml: compare\.correction: .*'bonferroni'",
             absent=NOTHING),
        Case("compare-correction-bogus", None, cmp + ["--correction", "bogus"], 2,
             r"^error: --correction \(compare\.correction\): .*'bogus'", absent=NOTHING),
        Case("compare-tost-bad", None, cmp + ["--tost", "com_ap_mm=-3"], 2,
             r"^error: --tost \(compare\.equivalence_margins\): .*'com_ap_mm=-3'", absent=NOTHING),
        Case("compare-personalised-without-subjects", None, cmp + ["--personalised"], 2,
             r"--personalised needs .*--subjects", kind="usage", absent=NOTHING),
        Case("report-without-compare-json", _reports_without_compare, ["report", "--reports", "{reports}"], 2,
             r"^error: .*reports.*compare\.json", absent=("reports/figures", "reports/*.pdf")),
        Case("report-corrupt-run-trajectory", _corrupt_report_run, ["report", "--reports", "{reports}"], 2,
             r"^error: .*@file@", absent=("reports/figures", "reports/*.pdf")),
    ]


def _other_cases():
    sweep = ["sweep", "--out", "{out}"]
    return [
        Case("sweep-subjects-missing", None, sweep + ["--subjects", "{tmp}/nope.csv", "--target", "high"], 2,
             r"^error: .*nope\.csv", absent=NOTHING),
        Case("sweep-unknown-cost", lambda ctx: ctx.raw(), sweep + ["--subjects", "{raw}/subjects.csv", "--target",
             "high", "--cost", "teleport"], 2, r"^error: .*unknown term 'teleport'", absent=NOTHING),
        Case("sweep-target-bogus", lambda ctx: ctx.raw(), sweep + ["--subjects", "{raw}/subjects.csv", "--target",
             "bogus", "--cost", "error"], 2, r"--target: .*'bogus'", kind="usage", absent=NOTHING),
        Case("sweep-lambda0-grid-bad", lambda ctx: ctx.raw(), sweep + ["--subjects", "{raw}/subjects.csv",
             "--target", "high", "--cost", "power", "--lambda0-grid", "power=1:0:3"], 2,
             r"^error: --lambda0-grid \(sweep\.lambda0_grid\): .*'power=1:0:3'", absent=NOTHING),
        Case("sweep-subjects-mass-5000", _subjects(replace=(",72.8,", ",5000,")), sweep + [
             "--subjects", "{raw}/subjects.csv", "--target", "high", "--cost", "error"], 2,
             r"^error: .*subjects\.csv, row 2, column 'mass_kg'", absent=NOTHING),
        Case("synth-subjects-0", None, ["synth", "--subjects", "0", "--out", "{out}"], 2, r"^error: .*--subjects.*0",
             absent=NOTHING),
        Case("synth-out-is-a-file", _touch("cohort.txt"), ["synth", "--subjects", "1", "--trials", "1", "--out",
             "{tmp}/cohort.txt"], 2, r"^error: .*cohort\.txt",
             check=lambda ctx, r: _unchanged(ctx.tmp / "cohort.txt", "already here\n")),
        Case("model-mass-negative", None, ["model", "--mass", "-1"], 2, r"^error: .*mass.*-1"),
        Case("model-sex-other", None, ["model", "--sex", "other"], 2, r"^error: .*sex.*'other'"),
        Case("model-height-cm", None, ["model", "--height", "175"], 2, r"^error: .*height.*175"),
    ]


def _real_cases():
    # the good trial is processed; each real file beside it is listed as unusable, with what to do (exit 1)
    c = [Case("real-files-beside-a-trial", _real_folder, ING, 1,
              r"FAILED walking2\.c3d: .*cannot ingest a C3D.*set kind = 'markers'", kind="failed",
              good=(GOOD,), check=_every_real_file_listed)]
    for rel in REAL_FILES:
        name = Path(rel).name
        c.append(Case(f"real-{name}-as-trial", _real_as_trial(rel), ING_CFG, 1,
                      rf"FAILED {re.escape(name)}: .*{re.escape(name)}", kind="failed", good=(GOOD,), bad=(name,)))
    return c


# --- joint-angle files: mappings, translations, the knee of two OpenSim model families ------------
TEST_DATA = Path(__file__).resolve().parents[1] / "data"
JOINT_ANGLES = ('[ingest]\nkind = "joint_angles"\npattern = "*.{suffix}"\nmapping = "{mapping}"\nwindow = 11\n'
                'min_samples = 11\n[ingest.format]\nfile_name = "{{subject}}_{{target}}_{{trial}}.{suffix}"\n')


def _joint_angle_raw(src: str, mapping: str = "opensim-gait", mapping_csv: str = "", body: str = ""):
    """``{raw}``: subjects.csv and one joint-angle file (a tests/data file, or ``body``) as S01_middle_1.<suffix>."""
    suffix = Path(src).suffix.lstrip(".")

    def setup(ctx):
        ctx.raw()
        ctx.good.unlink()
        dst = ctx.raw() / f"S01_middle_1.{suffix}"
        if body:
            dst.write_text(body, encoding="utf-8")
        else:
            shutil.copy2(TEST_DATA / src, dst)
        if mapping_csv:
            (ctx.raw() / mapping).write_text(mapping_csv, encoding="utf-8")
        ctx.config(JOINT_ANGLES.format(suffix=suffix, mapping=mapping))
    return setup


#: a standing trial of a bare-named OpenSim file: knees within 0..5 deg fit both model families' ranges
STANDING_MOT = ("standing\nversion=1\ninDegrees=yes\nendheader\ntime\tknee_angle_r\thip_flexion_r\tbox_transX\n"
                + "".join(f"{i / 60!r}\t{2 + i / 20}\t1.0\t0.{i}\n" for i in range(30)))


def _joint_angle_cases():
    mot = "S01_middle_1\\.mot"
    return [
        Case("ingest-mapping-translation-row", _joint_angle_raw("std_subject01_walk1_ik_excerpt.mot", "map.csv",
             "column,dof,side,sign,offset,unit\npelvis_tx,lumbar_flex,,1,0,deg\n"), ING_CFG, 2,
             r"^error: .*map\.csv, column 'column': DoF mapping row 1: expected a rotational coordinate for DoF "
             r"'lumbar_flex'.*not a translation", absent=NOTHING),
        Case("ingest-mapped-mot-column-is-a-translation", _joint_angle_raw("x.mot", "map.csv",
             "column,dof,side,sign,offset,unit\nbox_transX,lumbar_flex,,1,0,deg\n", body=STANDING_MOT), ING_CFG, 1,
             rf"FAILED {mot}: .*{mot}, column 'box_transX': column is a translation.*mapping 'map\.csv' row 1",
             kind="failed", bad=("S01_middle_1.mot",)),
        Case("ingest-bare-knee-of-either-family", _joint_angle_raw("x.mot", body=STANDING_MOT), ING_CFG, 1,
             rf"FAILED {mot}: .*column 'knee_angle_r': values 2\.\.3\.45 deg fit the ranges of several rows.*"
             r"opensim-gait2392.*opensim-rajagopal", kind="failed", bad=("S01_middle_1.mot",)),
        Case("ingest-gait2392-knee-through-the-rajagopal-mapping", _joint_angle_raw(
             "subject02_running_arms_ik_excerpt.mot", "opensim-rajagopal"), ING_CFG, 1,
             rf"FAILED {mot}: .*column 'knee_angle_r': values -103\.2\.\.-7\.6 deg lie outside the range of the row "
             r"of mapping 'opensim-rajagopal'", kind="failed", bad=("S01_middle_1.mot",)),
        Case("ingest-walker-knee-path-through-the-gait2392-mapping", _joint_angle_raw(
             "moco_example3DWalking_coordinates_excerpt.sto", "opensim-gait2392"), ING_CFG, 1,
             r"FAILED S01_middle_1\.sto: .*column '/jointset/walker_knee_r/knee_angle_r/value': joint 'walker_knee_r' "
             r"is not one of mapping 'opensim-gait2392'", kind="failed", bad=("S01_middle_1.sto",)),
        Case("ingest-mapping-bad-range", _joint_angle_raw("std_subject01_walk1_ik_excerpt.mot", "map.csv",
             "column,dof,side,sign,offset,unit,range\nknee_angle_r,knee_flex,r,-1,0,deg,10..-120\n"), ING_CFG, 2,
             r"^error: .*map\.csv, column 'range': DoF mapping row 1: expected 'lo\.\.hi'", absent=NOTHING),
    ]


def _marker_cases():
    from tests.cli.bad_cases_markers import marker_cases   # its own module: the marker-ingest keys (issue 22)
    return marker_cases()


CASES = (_ingest_cases() + _simulate_cases() + _compare_cases() + _other_cases() + _real_cases() + _joint_angle_cases()
         + _marker_cases())
assert len({c.id for c in CASES}) == len(CASES), "case ids must be unique"
