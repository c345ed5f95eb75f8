"""Compare two ``reachlab demo`` workspaces file by file (CSV, Parquet, JSON; other files by bytes).

    python benchmarks/compare_demo_outputs.py /work/demo_main /tmp/demo_B

Prints one line per file: ``identical``, ``differs`` with the largest absolute difference of
the numeric values and the columns/keys that differ, ``only in A`` / ``only in B``.  Values that
differ between two runs of the same code are reported but marked ``volatile``: CPU times
(``cpu_s``, ``seconds``) and what depends on them (a record's ``digest``); keys or columns only
in B are listed as ``added`` (a deliberate addition is then visible as "volatile + added").  The
workspace's own path is replaced by ``<workspace>`` before comparing text.  Files other than
CSV, Parquet and JSON (PDF, PNG, Markdown, LaTeX) are counted as ``other`` when their bytes
differ, not compared.  Exit code 0 when nothing but volatile values differs (additions allowed).
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

#: values that change between two runs of the same code: CPU and wall times, and what hashes them
VOLATILE = {"cpu_s", "seconds", "digest", "elapsed_s", "stage_s", "created", "generated"}
KINDS = (".csv", ".parquet", ".json")


def _flat(obj, prefix=""):
    """``{dotted key: leaf}`` of a JSON value."""
    if isinstance(obj, dict):
        return {k: v for key, val in obj.items() for k, v in _flat(val, f"{prefix}{key}.").items()}
    if isinstance(obj, list):
        return {k: v for i, val in enumerate(obj) for k, v in _flat(val, f"{prefix}{i}.").items()}
    return {prefix.rstrip("."): obj}


def _number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _load_json(p: Path, root: Path):
    return _flat(json.loads(p.read_text().replace(str(root.resolve()), "<workspace>").replace(str(root), "<workspace>")))


def _diff_json(a: Path, b: Path, roots):
    fa, fb = _load_json(a, roots[0]), _load_json(b, roots[1])
    keys = sorted(set(fa) | set(fb))
    differ = [k for k in keys if k not in fa or k not in fb or fa[k] != fb[k]
              and not (_number(fa[k]) and _number(fb[k]) and math.isnan(fa[k]) and math.isnan(fb[k]))]
    gap = max((abs(fa[k] - fb[k]) for k in differ if k in fa and k in fb and _number(fa[k]) and _number(fb[k])),
              default=0.0)
    added = [k for k in differ if k not in fa]
    removed = [k for k in differ if k not in fb]
    return differ, gap, added, removed


def _read_table(p: Path, root: Path) -> pd.DataFrame:
    df = pd.read_parquet(p) if p.suffix == ".parquet" else pd.read_csv(p, comment="#")
    for c in df.columns[df.dtypes == object]:
        df[c] = df[c].map(lambda v: v.replace(str(root), "<workspace>") if isinstance(v, str) else v)
    return df


def _diff_table(a: Path, b: Path, roots):
    ta, tb = _read_table(a, roots[0]), _read_table(b, roots[1])
    added = [c for c in tb.columns if c not in ta.columns]
    removed = [c for c in ta.columns if c not in tb.columns]
    if len(ta) != len(tb):
        return [f"rows {len(ta)} vs {len(tb)}"], math.inf, added, removed
    differ, gap = list(added + removed), 0.0
    for c in [c for c in ta.columns if c in tb.columns]:
        x, y = ta[c], tb[c]
        if pd.api.types.is_numeric_dtype(x) and pd.api.types.is_numeric_dtype(y) and not pd.api.types.is_bool_dtype(x):
            xv, yv = x.to_numpy(float, na_value=np.nan), y.to_numpy(float, na_value=np.nan)
            both_nan = np.isnan(xv) & np.isnan(yv)
            d = np.where(both_nan, 0.0, np.abs(xv - yv))
            if np.any(np.isnan(d)) or np.any(d > 0):
                differ.append(c)
                gap = max(gap, float(np.nanmax(np.where(np.isnan(d), np.inf, d))))
        elif not x.astype(str).equals(y.astype(str)):
            differ.append(c)
    return differ, gap, added, removed


def _files(root: Path) -> dict[str, Path]:
    return {str(p.relative_to(root)): p for p in sorted(root.rglob("*")) if p.is_file()}


def compare(a, b, /) -> tuple[list[str], int]:
    """Lines of the report and the number of files with non-volatile differences."""
    fa, fb = _files(Path(a)), _files(Path(b))
    roots = (Path(a), Path(b))
    lines, bad = [], 0
    counts = {"identical": 0, "volatile only": 0, "volatile + added": 0, "differs": 0, "only in one": 0, "other": 0}
    for name in sorted(set(fa) | set(fb)):
        if name not in fb or name not in fa:
            lines.append(f"{name:<78} only in {'A' if name in fa else 'B'}")
            bad += 1
            counts["only in one"] += 1
            continue
        pa, pb = fa[name], fb[name]
        if pa.read_bytes() == pb.read_bytes():
            counts["identical"] += 1
            continue  # the identical ones are counted, not listed
        if pa.suffix not in KINDS:
            counts["other"] += 1
            lines.append(f"{name:<78} other: bytes differ (not compared)")
            continue
        differ, gap, added, removed = (_diff_json if pa.suffix == ".json" else _diff_table)(pa, pb, roots)
        if not differ:
            counts["identical"] += 1
            lines.append(f"{name:<78} identical (values; bytes differ)")
            continue
        changed = [k for k in differ if k not in added]
        volatile = all(k.split(".")[-1] in VOLATILE for k in changed)
        kind = "differs" if not volatile else "volatile + added" if added else "volatile only"
        counts[kind] += 1
        bad += not volatile
        extra = (f"; added {sorted({k.split('.')[-1] for k in added})}" if added else "") + \
                (f"; removed {sorted({k.split('.')[-1] for k in removed})}" if removed else "")
        shown = sorted({k.split(".")[-1] for k in differ})[:6]
        lines.append(f"{name:<78} {'volatile' if volatile else 'DIFFERS'}: max |Δ| {gap:.3g} in {shown}{extra}")
    added_keys = sorted({ln.split("added ")[1] for ln in lines if "; added " in ln})
    if added_keys:
        lines.append(f"added in B: {', '.join(added_keys)}")
    lines.append(f"{len(set(fa) | set(fb))} files: " + ", ".join(f"{v} {k}" for k, v in counts.items()))
    return lines, bad


def main(argv=None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2:
        print(__doc__.strip().splitlines()[2].strip())
        return 2
    lines, bad = compare(*args)
    print(f"A = {args[0]}\nB = {args[1]}")
    print("\n".join(lines))
    return 0 if bad == 0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
