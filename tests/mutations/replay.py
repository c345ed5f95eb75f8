"""Replay the planted single-point bugs of tests/MUTATIONS.md, one at a time (issue 24, the mutation study).

Each mutation replaces one exact text of one module by another (a sign, a boundary, a constant, a
dropped term, a cache-key field, a shared random stream, a count that ignores its condition).  For
each, the working tree is copied once to a temporary folder, the one change is applied there, the
named tests run (``pytest -x -q`` with that copy first on ``PYTHONPATH``), and the file is restored:

* ``caught``   — a test failed (or errored);
* ``survived`` — every named test passed with the bug in place.

Usage (from the repository root; targeted tests only, the machine is shared)::

    python tests/mutations/replay.py                 # all, prints one line each and the kill rate
    python tests/mutations/replay.py M03 M17         # some
    python tests/mutations/replay.py --list          # the table of tests/MUTATIONS.md

The replay never touches the working tree: only the temporary copy is changed.
"""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:   # run as a script from anywhere
    sys.path.insert(0, str(ROOT))

from tests.mutations.catalogue import MUTATIONS, Mutation  # noqa: E402
COPIED = ("reachlab", "tests", "examples", "pyproject.toml", "README.md", "docs")


def _copy(dest: Path) -> None:
    for name in COPIED:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc", ".pytest_cache"))
        elif src.exists():
            shutil.copy2(src, dest / name)


def check(m: Mutation, root: Path = ROOT) -> str:
    """The module's text; raises if the mutation's ``old`` text is not found exactly once."""
    text = (root / m.path).read_text(encoding="utf-8")
    if text.count(m.old) != 1:
        raise SystemExit(f"{m.id}: {m.path}: expected the text once, found it {text.count(m.old)} times: {m.old!r}")
    return text


def run(m: Mutation, copy: Path, *, timeout_s: float = 600.0) -> tuple[str, float, str]:
    """``(outcome, seconds, last line)`` of one mutation applied in ``copy``."""
    target = copy / m.path
    original = check(m, copy)
    target.write_text(original.replace(m.old, m.new), encoding="utf-8")
    env = {**os.environ, "PYTHONPATH": str(copy), "PYTHONDONTWRITEBYTECODE": "1"}
    t0 = time.perf_counter()
    try:
        proc = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
                               "-n", str(m.workers), *m.tests], cwd=copy, env=env, capture_output=True, text=True,
                              timeout=timeout_s)
        outcome = "survived" if proc.returncode == 0 else "caught"
        last = (proc.stdout.strip().splitlines() or [""])[-1]
    except subprocess.TimeoutExpired:
        outcome, last = "timeout", f"no result in {timeout_s:g} s"
    finally:
        target.write_text(original, encoding="utf-8")
    return outcome, time.perf_counter() - t0, last


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("ids", nargs="*", help="mutation ids (default: all)")
    ap.add_argument("--list", action="store_true", help="print the catalogue as a Markdown table and exit")
    args = ap.parse_args(argv)
    chosen = [m for m in MUTATIONS if not args.ids or m.id in args.ids]
    for m in chosen:
        check(m)
    if args.list:
        print("| id | package | module | kind | bug | tests |\n|---|---|---|---|---|---|")
        for m in chosen:
            print(f"| {m.id} | {m.path.split('/')[1]} | `{m.path}` | {m.kind} | {m.what} | "
                  f"{', '.join(f'`{t}`' for t in m.tests)} |")
        return 0
    results = []
    with tempfile.TemporaryDirectory(prefix="reachlab-mutations-") as tmp:
        copy = Path(tmp)
        _copy(copy)
        for m in chosen:
            outcome, seconds, last = run(m, copy)
            results.append((m, outcome))
            print(f"{m.id} {outcome:8s} {seconds:6.1f} s  {m.path}: {m.what}  [{last}]", flush=True)
    caught = sum(o == "caught" for _, o in results)
    print(f"\n{caught} of {len(results)} caught ({100.0 * caught / max(len(results), 1):.1f} %); survived: "
          + (", ".join(m.id for m, o in results if o != "caught") or "none"))
    return 0 if caught == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
