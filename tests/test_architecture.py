"""The package's layering (docs/architecture.md), read from the source with ``ast``: allowed imports
between layers, no import cycles, no hidden function-level imports, one definition per shared name."""
from __future__ import annotations

import ast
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
    "stats": FOUNDATION | {"io", "signals", "ingest"},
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
              "PAPER_COSTS", "JERK", "EXPERIMENT", "STRATEGY_LABELS", "STRATEGY_ABBREVIATIONS", "METRIC_NAMES",
              "PAPER_METRICS", "TABLE_METRICS", "METRIC_LABELS", "MEASURE_LABELS", "FORCE_PLATE_METRICS",
              "FORCE_PLATE_LABELS")
#: function-level imports outside cli/ (module, imported name): each buys start-up time or guards an extra
LAZY_OK = {("signals.smoothing", "scipy.signal"), ("stats.corrections", "statsmodels.stats.multitest"),
           ("stats.ttest", "statsmodels.stats.weightstats"), ("stats.agreement", "spm1d"),
           ("study.cluster", "distributed"), ("synth.markers", "scipy.signal")}


def _modules() -> dict[str, ast.Module]:
    out = {}
    for p in sorted(ROOT.rglob("*.py")):
        name = ".".join(p.relative_to(ROOT).with_suffix("").parts)
        out[name.removesuffix(".__init__").removesuffix("__init__")] = ast.parse(p.read_text(encoding="utf-8"))
    return out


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
