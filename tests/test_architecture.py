"""The package's layering (docs/architecture.md), read from the source with ``ast``: allowed imports
between layers, no import cycles, no hidden function-level imports, one definition per shared name."""
from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "reachlab"

#: unit (a top-level module or subpackage of reachlab) → the units it may import (docs/architecture.md)
FOUNDATION = {"errors", "units", "rotations", "vocabulary", "settings", "_version", "processes", "limits"}
ALLOWED = {
    "errors": set(), "_version": set(), "vocabulary": set(), "limits": set(),
    "units": {"errors"}, "rotations": {"errors"}, "processes": {"errors"}, "settings": {"errors", "vocabulary", "limits"},
    "io": FOUNDATION,
    "body": FOUNDATION,
    "signals": FOUNDATION,
    "dynamics": FOUNDATION | {"body"},
    "kinematics": FOUNDATION | {"body"},
    "trajectory": FOUNDATION | {"signals"},
    "ingest": FOUNDATION | {"io", "body", "dynamics", "kinematics", "signals", "trajectory"},
    "simulation": FOUNDATION | {"io", "body", "dynamics", "signals", "trajectory"},
    "synth": FOUNDATION | {"io", "body", "dynamics", "kinematics", "signals", "simulation"},
    "inverse": FOUNDATION | {"io", "body", "dynamics", "signals", "trajectory", "ingest", "simulation"},
    "stats": FOUNDATION | {"io", "signals"},
    "figures": FOUNDATION | {"io", "body", "signals", "trajectory", "stats"},
    "report": FOUNDATION | {"io", "body", "stats", "figures"},
    "viewer": FOUNDATION | {"io", "body", "dynamics", "ingest", "simulation", "figures"},
    "study": FOUNDATION | {"io", "body", "dynamics", "kinematics", "signals", "trajectory", "ingest", "simulation",
                           "synth", "stats", "figures", "report", "inverse", "viewer"},
    "cli": FOUNDATION | {"io", "body", "dynamics", "signals", "trajectory", "ingest", "simulation", "synth", "stats",
                         "figures", "report", "study", "inverse", "viewer"},
    "data": set(),
    "__main__": {"cli"},   # python -m reachlab
}
#: the public API (reachlab/__init__.py) re-exports from these
PUBLIC_API = FOUNDATION | {"body", "dynamics", "signals", "simulation"}
#: modules of the optimisers: pure numerics, never the dynamics engine (bioptim's rule)
PURE_NUMERICS = ("simulation.optimiser", "simulation.constrained", "simulation.kkt")
#: names of the shared vocabulary: assigned in reachlab/vocabulary.py and nowhere else
VOCABULARY = ("TARGETS", "TARGET_PLANES", "END_EFFECTORS", "SEXES", "JOINTS", "AXES", "DOF_NAMES", "N_DOF", "STRATEGY_TERMS", "PAPER_STRATEGIES",
              "MIN_JERK", "REFERENCE_MOTIONS", "EXPERIMENT", "STRATEGY_LABELS", "STRATEGY_ABBREVIATIONS", "METRIC_NAMES",
              "PAPER_METRICS", "TABLE_METRICS", "METRIC_LABELS", "MEASURE_LABELS", "FORCE_PLATE_METRICS",
              "FORCE_PLATE_LABELS")
#: function-level imports outside cli/ (module, imported name): each buys start-up time or guards an extra
LAZY_OK = {("signals.smoothing", "scipy.signal"), ("stats.corrections", "statsmodels.stats.multitest"),
           ("stats.ttest", "statsmodels.stats.weightstats"), ("stats.agreement", "spm1d"),
           ("study.cluster", "distributed"), ("synth.markers", "scipy.signal")}


#: modules that load others by name (importlib / __import__) besides the plug-in loader, each with its reason
IMPORTLIB_OK = {
    "simulation.plugins": "the plug-in loader (cost terms from files, modules and entry points)",
    "": "the public API imports its names on first use (import reachlab stays light)",
    "cli.main": "the command registry: one module per command, registered by name",
    "processes": "worker pools import the named heavy modules once per worker (preload)",
    "report.provenance": "the report's provenance names each dependency's version (imports it by name)",
}
#: modules without a mirrored test file, each with where it is tested instead (docs/architecture.md)
UNMIRRORED_OK = {
    "__main__": "three lines: `python -m reachlab` runs cli.main (tests/cli)",
    "_version": "the version string (tests/trajectory/test_metadata.py, tests/study/test_fit_subjects.py)",
    "rotations": "every joint and sensor rotation goes through it: tests/kinematics/test_angles.py, tests/body",
    "vocabulary": "names only; tests/test_architecture.py checks they are defined once",
    "body.geometry": "measured segment geometry: tests/kinematics/test_markers.py, test_ik.py, test_tracking.py",
    "figures.paths": "hand/COM path panels: tests/figures/test_output.py",
    "figures.timeseries": "time-series panels: tests/figures/test_output.py (every figure drawn)",
    "ingest.manifest": "the ingest manifest: tests/ingest/test_batch.py, tests/report/test_methods.py",
    "ingest.sources": "which files a folder holds: tests/ingest/test_batch.py, tests/io/test_dof_mapping.py",
    "io.sensor_format": "constants of the sensor text format: tests/io/test_sensor_trial.py, test__sensor_checks.py",
    "kinematics.calibration": "sensor-to-segment calibration: tests/kinematics/test_angles.py",
    "kinematics.sensors": "the sensor set: tests/kinematics/test_angles.py, tests/settings/test_ingest.py",
    "report.sections": "report sections: tests/report/test_build.py, tests/cli/test_demo_cmd.py",
    "simulation.evaluate": "Jacobians against finite differences: tests/simulation/test_problem.py",
    "simulation.kkt": "the KKT polish: tests/simulation/test_constrained.py",
    "stats.paper_check": "Table 2's checks against the paper: tests/stats/test_tables.py",
    "study.cluster": "needs the [cluster] extra (Dask): tests/study/test_sweep.py with a fake map",
    "study.fit_tables": "the fit's tables: tests/study/test_fit.py (heldout_table, summary_table)",
    "study.selfcheck": "the demo's self-check: tests/study/test_demo.py, tests/cli/test_demo_cmd.py",
    "synth.posture": "synthetic postures: tests/synth/test_cohort.py, tests/inverse/*",
    "synth.truth": "the ground-truth files: tests/inverse/test_fit.py, tests/inverse/test_reference.py",
    "trajectory.schema": "the table schema: tests/trajectory/test_curves.py, test_metadata.py",
}


def module_trees(root: Path) -> dict[str, ast.Module]:
    """``{module relative to the package ("" the package itself): parsed source}`` of a package folder."""
    out = {}
    for p in sorted(root.rglob("*.py")):
        name = ".".join(p.relative_to(root).with_suffix("").parts)
        out[name.removesuffix(".__init__").removesuffix("__init__")] = ast.parse(p.read_text(encoding="utf-8"))
    return out


def _modules() -> dict[str, ast.Module]:
    return module_trees(ROOT)


MODULES = _modules()


def _imports(tree):
    """``(node, module imported, inside a function)`` for every import statement of a module."""
    found = []

    def visit(node, in_function):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                found.append((child, in_function))
            visit(child, in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)))
    visit(tree, False)
    return found


def _internal_targets(node) -> list[str]:
    """Internal modules named by an import, relative to ``reachlab`` (``study.compare``, ``vocabulary`` …)."""
    assert not (isinstance(node, ast.ImportFrom) and node.level), "internal imports are absolute"
    if isinstance(node, ast.Import):
        return [a.name.removeprefix("reachlab.") for a in node.names if a.name.startswith("reachlab.")]
    module = node.module or ""
    if module != "reachlab" and not module.startswith("reachlab."):
        return []
    base = module.removeprefix("reachlab").removeprefix(".")
    return [f"{base}.{a.name}".lstrip(".") if f"{base}.{a.name}".lstrip(".") in MODULES else base for a in node.names]


def _unit(module: str) -> str:
    return module.split(".")[0]


def _edges(include_functions: bool = True) -> set[tuple[str, str]]:
    return {(m, t) for m, tree in MODULES.items() for node, in_fn in _imports(tree)
            if include_functions or not in_fn for t in _internal_targets(node) if t and t != m}


def test_layers_import_only_what_they_may():
    bad = sorted((m, t) for m, t in _edges() if m and _unit(t) != _unit(m)
                 and _unit(t) not in ALLOWED[_unit(m)] and not (_unit(t) == "" and m == ""))
    assert not bad, f"imports across layers not allowed by docs/architecture.md: {bad}"
    assert {_unit(t) for m, t in _edges() if m == ""} <= PUBLIC_API


def test_every_unit_has_a_layer():
    assert {_unit(m) for m in MODULES if m} <= set(ALLOWED)


def test_no_import_cycles():
    graph: dict[str, set[str]] = {}
    for m, t in _edges():
        if not m.startswith(t + ".") and t in MODULES:  # a package's own __init__ re-exports are not a cycle
            graph.setdefault(m, set()).add(t)
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(v):
        state[v] = 1
        stack.append(v)
        for w in sorted(graph.get(v, ())):
            if state.get(w) == 1:
                pytest.fail(f"import cycle: {' -> '.join(stack[stack.index(w):] + [w])}")
            if w not in state:
                visit(w)
        stack.pop()
        state[v] = 2
    for v in sorted(graph):
        if v not in state:
            visit(v)


def test_function_level_imports_only_in_cli_or_justified():
    lazy = set()
    for m, tree in MODULES.items():
        if _unit(m) == "cli":
            continue
        for node, in_fn in _imports(tree):
            if in_fn:
                names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module]
                lazy.update((m, n) for n in names)
    assert lazy <= LAZY_OK, f"function-level imports outside cli/ without a stated reason: {sorted(lazy - LAZY_OK)}"


def test_cli_commands_never_import_each_other():
    bad = [(m, t) for m, t in _edges() if m.startswith("cli.") and m.endswith("_cmd") and t.endswith("_cmd")]
    assert not bad


def test_optimisers_never_import_the_dynamics_engine():
    bad = [(m, t) for m, t in _edges() if m in PURE_NUMERICS and _unit(t) in ("body", "dynamics")]
    assert not bad


def test_vocabulary_defined_once():
    where: dict[str, list[str]] = {}
    for m, tree in MODULES.items():
        for node in tree.body:
            targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(
                node, ast.AnnAssign) else []
            for t in targets:
                if isinstance(t, ast.Name) and t.id in VOCABULARY:
                    where.setdefault(t.id, []).append(m)
    assert where == {name: ["vocabulary"] for name in VOCABULARY}


def test_target_and_strategy_literals_only_in_the_vocabulary():
    literals = {("high", "middle", "low"), ("error", "power", "com", "power+com")}
    seen = [(m, node.lineno) for m, tree in MODULES.items() if m != "vocabulary" for node in ast.walk(tree)
            if isinstance(node, ast.Tuple) and all(isinstance(e, ast.Constant) for e in node.elts)
            and tuple(e.value for e in node.elts) in literals]
    assert not seen


# --- checks that run on any package tree (the real one below, synthetic ones in the planted-violation tests)
def root_imports(modules: dict[str, ast.Module], package: str = "reachlab") -> list[tuple[str, int, str]]:
    """``(module, line, statement)`` of imports of the package root's re-exports inside the package:
    ``import reachlab`` or ``from reachlab import X`` where X is not a subpackage or module."""
    found = []
    for m, tree in modules.items():
        if m == "":
            continue
        for node, _ in _imports(tree):
            if isinstance(node, ast.Import) and any(a.name == package for a in node.names):
                found.append((m, node.lineno, f"import {package}"))
            elif isinstance(node, ast.ImportFrom) and node.module == package and not node.level:
                names = [a.name for a in node.names if a.name not in modules]
                if names:
                    found.append((m, node.lineno, f"from {package} import {', '.join(names)}"))
    return sorted(found)


_LOADERS = {("importlib", "import_module"), ("importlib", "reload"), ("importlib.util", "spec_from_file_location"),
            ("importlib.util", "module_from_spec"), ("util", "spec_from_file_location"), ("util", "module_from_spec"),
            ("runpy", "run_path"), ("runpy", "run_module")}


def _dotted(node) -> str:
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        return f"{_dotted(node.value)}.{node.attr}"
    return ""


def importlib_loads(modules: dict[str, ast.Module]) -> dict[str, list[int]]:
    """``{module: lines}`` of calls that load a module by name or path (importlib, __import__, runpy)."""
    found: dict[str, list[int]] = {}
    for m, tree in modules.items():
        aliases = {a.asname or a.name: f"{n.module}.{a.name}" for n in ast.walk(tree)
                   if isinstance(n, ast.ImportFrom) and n.module in ("importlib", "importlib.util", "runpy")
                   for a in n.names}
        for node in ast.walk(tree):
            if not isinstance(node, ast.Call):
                continue
            name = _dotted(node.func)
            name = aliases.get(name, name)
            head, _, attr = name.rpartition(".")
            if name == "__import__" or (head, attr) in _LOADERS:
                found.setdefault(m, []).append(node.lineno)
    return found


def packages(root: Path) -> set[str]:
    """The subpackages of a package folder (their ``__init__`` is not a module to mirror)."""
    return {".".join(p.parent.relative_to(root).parts) for p in root.rglob("__init__.py")} - {""}


def unmirrored(modules, tests_root: Path, *, skip=frozenset()) -> list[str]:
    """Modules (``skip``: the packages) without ``tests/<package>/test_<module>.py``."""
    missing = []
    for m in modules:
        if not m or m in skip:
            continue
        parts = m.split(".")
        if not (tests_root / Path(*parts[:-1], f"test_{parts[-1]}.py")).is_file():
            missing.append(m)
    return missing


def test_no_module_imports_the_package_root():
    assert not root_imports(MODULES), "import the defining module, not the package root (it re-exports upward)"


def test_importlib_loads_only_in_the_plug_in_loader_or_stated():
    loads = importlib_loads(MODULES)
    assert set(loads) <= set(IMPORTLIB_OK), f"modules loaded by name without a stated reason: {loads}"
    assert all(IMPORTLIB_OK[m] for m in loads)


def test_every_module_has_a_mirrored_test_file_or_a_stated_exemption():
    tests = Path(__file__).resolve().parent
    missing = unmirrored(MODULES, tests, skip=packages(ROOT))
    assert not [m for m in missing if m not in UNMIRRORED_OK], "modules without tests/<pkg>/test_<module>.py"
    stale = [m for m in UNMIRRORED_OK if m not in missing]
    assert not stale, f"exemptions for modules that are gone or now mirrored: {stale}"


# --- each new check fails on a planted violation (a synthetic package tree)
def _tree(tmp_path, files: dict[str, str]) -> Path:
    root = tmp_path / "pkg"
    for rel, text in {"__init__.py": "", **files}.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    return root


def test_planted_root_import_is_caught(tmp_path):
    root = _tree(tmp_path, {"body/__init__.py": "", "body/model.py": "from reachlab import Subject\n",
                            "io/x.py": "import reachlab\n", "study/ok.py": "from reachlab import body\n"})
    got = root_imports(module_trees(root))
    assert got == [("body.model", 1, "from reachlab import Subject"), ("io.x", 1, "import reachlab")]


def test_planted_importlib_load_is_caught(tmp_path):
    root = _tree(tmp_path, {"io/a.py": "import importlib\nm = importlib.import_module('x')\n",
                            "io/b.py": "from importlib import import_module as im\n\ndef f():\n    return im('y')\n",
                            "io/c.py": "import importlib.util\ns = importlib.util.spec_from_file_location('m', 'p')\n",
                            "io/d.py": "x = __import__('os')\n", "io/e.py": "from importlib import resources\n"})
    assert importlib_loads(module_trees(root)) == {"io.a": [2], "io.b": [4], "io.c": [2], "io.d": [1]}


def test_planted_unmirrored_module_is_caught(tmp_path):
    root = _tree(tmp_path, {"io/__init__.py": "", "io/reader.py": "", "io/writer.py": "", "tool.py": ""})
    tests = tmp_path / "tests"
    (tests / "io").mkdir(parents=True)
    (tests / "io" / "test_reader.py").write_text("")
    (tests / "test_tool.py").write_text("")
    assert unmirrored(module_trees(root), tests, skip=packages(root)) == ["io.writer"]
    assert packages(root) == {"io"}


#: the study workspace's folder names (reachlab/study/workspace.py) as they would be written out
WORKSPACE_PATHS = {"reports", "data", "data/raw", "data/processed", "reports/simulations", "reports/tables",
                   "reports/figures", "reports/fit"}
WORKSPACE_PARTS = {"simulations", "tables", "figures", "fit", "raw", "processed", "reports"}
#: the layers that may import study/workspace.py (lower layers keep their own defaults: they cannot import study)
WORKSPACE_USERS = ("cli", "study")


def workspace_literals(modules) -> list[tuple[str, int, str]]:
    """``(module, line, literal)`` of workspace folder names written out in ``cli/`` and ``study/``
    (``"reports"``, ``Path("data/processed")``, ``out / "tables"`` …) instead of taken from workspace.py."""
    found = []
    for m, tree in modules.items():
        if _unit(m) not in WORKSPACE_USERS or m == "study.workspace":
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and _dotted(node.func) == "Path" or isinstance(node, ast.arguments):
                values = node.args if isinstance(node, ast.Call) else node.defaults + node.kw_defaults
                found += [(m, v.lineno, v.value) for v in values
                          if isinstance(v, ast.Constant) and v.value in WORKSPACE_PATHS]
            elif isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div):
                found += [(m, v.lineno, v.value) for v in (node.left, node.right)
                          if isinstance(v, ast.Constant) and v.value in WORKSPACE_PARTS | WORKSPACE_PATHS]
    return sorted(found)


def test_workspace_folder_names_come_from_workspace_py():
    assert not workspace_literals(MODULES), "use the names of reachlab/study/workspace.py"


def test_planted_workspace_literal_is_caught(tmp_path):
    root = _tree(tmp_path, {"cli/a.py": "from pathlib import Path\nOUT = Path('reports')\n",
                            "study/b.py": "def f(out='data/processed'):\n    return out / 'tables'\n",
                            "study/workspace.py": "REPORTS = 'reports'\n", "io/c.py": "X = Path('reports')\n"})
    assert workspace_literals(module_trees(root)) == [("cli.a", 2, "reports"), ("study.b", 1, "data/processed"),
                                                      ("study.b", 2, "tables")]


def test_names_say_one_thing():
    """Issue 25: one ``fit.py`` (the ``[fit]`` settings section, named like its siblings), no ``style.py`` meaning two
    things, claims named by what they state (their ids C1…C8 live in the outputs only)."""
    fits = sorted(m for m in MODULES if m.rpartition(".")[2] == "fit")
    assert fits == ["settings.fit"], fits
    assert not [m for m in MODULES if m.rpartition(".")[2] == "style"]
    numbered = [node.name for node in ast.walk(MODULES["stats.claims"])
                if isinstance(node, ast.FunctionDef) and re.fullmatch(r"_?c\d+(_\w+)?", node.name)]
    assert not numbered, numbered
