"""Benchmark: start-up of ``reachlab --help``, ``import reachlab`` and the t-test tables, two trees side by side.

    python benchmarks/bench_startup.py [BEFORE_TREE] [--repeat N]

BEFORE_TREE (default ``/work/wt/mainref``, a checkout of main) against this tree; each command
runs in a fresh interpreter, the two trees interleaved, ``N`` times (default 7); prints the
median wall seconds of each, their ratio, and whether ``stats.tables`` loads Pinocchio.
"""
from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]
COMMANDS = {
    "reachlab --help": "import sys; sys.argv = ['reachlab', '--help']\n"
                       "from reachlab.cli.main import app\ntry:\n    app()\nexcept SystemExit:\n    pass",
    "import reachlab": "import reachlab",
    "import reachlab.stats.tables": "import reachlab.stats.tables",
}
PINOCCHIO = "import sys, reachlab.stats.tables; print('pinocchio' in sys.modules)"


def _run(tree: Path, code: str) -> tuple[float, str]:
    env = {**os.environ, "PYTHONPATH": str(tree)}
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=tree, capture_output=True, text=True, check=True)
    return time.perf_counter() - t0, out.stdout.strip()


def main(argv=None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    repeat = 7
    if "--repeat" in args:
        i = args.index("--repeat")
        repeat = int(args[i + 1])
        del args[i:i + 2]
    before = Path(args[0]) if args else Path("/work/wt/mainref")
    trees = {"before": before, "after": HERE}
    print(f"before = {before}\nafter  = {HERE}\n{repeat} runs each, interleaved; median wall s\n")
    print(f"{'command':<32}{'before':>9}{'after':>9}{'after/before':>14}")
    for name, code in COMMANDS.items():
        times = {k: [] for k in trees}
        for _ in range(repeat):
            for k, tree in trees.items():
                times[k].append(_run(tree, code)[0])
        b, a = statistics.median(times["before"]), statistics.median(times["after"])
        print(f"{name:<32}{b:>9.3f}{a:>9.3f}{a / b:>14.2f}")
    print(f"\n{'stats.tables loads Pinocchio':<32}{_run(before, PINOCCHIO)[1]:>9}{_run(HERE, PINOCCHIO)[1]:>9}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
