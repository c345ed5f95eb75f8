"""The examples in reachlab's docstrings run and give what they show (kineticstoolkit style).

Every module under ``reachlab/`` whose source holds a ``>>>`` example is collected (found by
reading the files, so collection imports nothing); each runs with ``ELLIPSIS`` and
``NORMALIZE_WHITESPACE``, NumPy scalars printed plainly (``0.5``, not ``np.float64(0.5)``).
"""
from __future__ import annotations

import doctest
import importlib
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1] / "reachlab"
#: the public API functions whose docstrings must carry a runnable example
MUST_HAVE = ("reachlab.body.anthropometry.Subject", "reachlab.body.model.build_body",
             "reachlab.body.targets.target_position", "reachlab.body.targets.movement_duration_s",
             "reachlab.dynamics.inverse.inverse_dynamics", "reachlab.signals.smoothing.differentiate",
             "reachlab.simulation.simulate.simulate", "reachlab.stats.ttest.one_sample_ttest",
             "reachlab.simulation.conformance.check_cost", "reachlab.io.resumable.read_record")


def _modules_with_examples() -> list[str]:
    out = []
    for p in sorted(ROOT.rglob("*.py")):
        if ">>>" in p.read_text(encoding="utf-8"):
            parts = p.relative_to(ROOT.parent).with_suffix("").parts
            out.append(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
    return out


def run_examples(module) -> doctest.TestResults:
    """Run every docstring example of ``module``; the failures are reported by pytest's output."""
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    with np.printoptions(legacy="1.25"):  # scalars shown as 0.5, not np.float64(0.5)
        for test in finder.find(module, module.__name__):
            runner.run(test)
    return runner.summarize(verbose=False)


@pytest.mark.parametrize("name", _modules_with_examples())
def test_docstring_examples_run(name):
    result = run_examples(importlib.import_module(name))
    assert result.attempted > 0 and result.failed == 0, f"{name}: {result.failed} of {result.attempted} failed"


@pytest.mark.parametrize("qualified", MUST_HAVE)
def test_public_api_functions_have_examples(qualified):
    module, _, name = qualified.rpartition(".")
    doc = getattr(importlib.import_module(module), name).__doc__ or ""
    assert ">>>" in doc, f"{qualified}: no example in its docstring"


def test_a_wrong_example_fails(tmp_path, monkeypatch):
    (tmp_path / "wrong_example.py").write_text('def f():\n    """\n    >>> 1 + 1\n    3\n    """\n')
    monkeypatch.syspath_prepend(str(tmp_path))
    assert run_examples(importlib.import_module("wrong_example")).failed == 1
