"""Compare two ``reachlab demo`` workspaces file by file: ``python benchmarks/compare_demo_outputs.py A B``.

Every CSV, Parquet and JSON file (and the text tables: Markdown, LaTeX, .mot, .txt, .toml) under A
is matched with the same relative path under B and printed side by side as ``identical`` or
``differs`` with the largest numeric difference and the first differing cell.  PDFs and PNGs
(timestamps) are not compared.

``--rename OLD=NEW`` (repeatable) states a name deliberately changed between A and B: A's
values equal to OLD (a table cell, a JSON string, a ``__`` part of a run's file name) read as NEW.  Run files carry a content hash in their name
(``runs/<target>__<cost>__<formulation>__<key12>``); a run is matched by the spec its record
states (renamed), so that a deliberately renamed run still meets its counterpart, and hashes
inside files are compared as ``<key>`` (the contents are compared in full).
``--ignore FIELD`` (repeatable) skips a JSON field or table column, e.g. ``cpu_s`` (CPU times
differ between any two runs); the Markdown and LaTeX renderings of a CSV table are then not
compared (their CSV is).

Exit status 0 when every file is identical (after the stated renames), 1 otherwise.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import math
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd

TABLES = (".csv", ".parquet")
TEXTS = (".md", ".tex", ".mot", ".txt", ".toml", ".sto")
KEY = re.compile(r"\b[0-9a-f]{64}\b|(?<=__)[0-9a-f]{12}(?=(__s\d+)?(\.|$|\b))")


def canonical(text: str, renames) -> str:
    """``text`` with the stated renames applied and content hashes replaced by ``<key>``."""
    text = str(text)
    for old, new in renames:   # a whole value or a '__' part of a run stem: not 'error+jerk', 'min jerk', 'hand_jerk'
        text = re.sub(rf"(?:(?<=__)|^){re.escape(old)}(?:(?=__)|$)", new, text)
    return KEY.sub("<key>", text)


def _frame(path: Path) -> pd.DataFrame:
    if path.suffix == ".parquet":
        return pd.read_parquet(path)
    lines = path.read_text().splitlines()
    comments = next((i for i, line in enumerate(lines) if not line.startswith("#")), len(lines))
    df = pd.read_csv(path, skiprows=comments)
    df.attrs["comments"] = lines[:comments]
    return df


def compare_tables(a: pd.DataFrame, b: pd.DataFrame, renames, ignore) -> tuple[bool, str]:
    a = a.rename(columns=lambda c: canonical(str(c), renames)).drop(columns=list(ignore), errors="ignore")
    b = b.rename(columns=lambda c: canonical(str(c), ())).drop(columns=list(ignore), errors="ignore")
    if [canonical(c, renames) for c in a.attrs.get("comments", [])] != b.attrs.get("comments", []):
        return False, "comment lines differ"
    if list(a.columns) != list(b.columns):
        return False, f"columns differ: {sorted(set(a.columns) ^ set(b.columns))}"
    if len(a) != len(b):
        return False, f"rows {len(a)} vs {len(b)}"
    worst, first = 0.0, ""
    for col in a.columns:
        x, y = a[col], b[col]
        num = pd.api.types.is_numeric_dtype(x) and pd.api.types.is_numeric_dtype(y) and not (
            pd.api.types.is_bool_dtype(x) or pd.api.types.is_bool_dtype(y))
        if num:
            xv, yv = x.to_numpy(float), y.to_numpy(float)
            same_nan = np.isnan(xv) == np.isnan(yv)
            d = np.where(np.isnan(xv) & np.isnan(yv), 0.0, np.abs(xv - yv))
            d = np.where(same_nan, d, np.inf)
            if d.size and np.nanmax(d) > 0:
                worst = max(worst, float(np.nanmax(d)))
                first = first or f"{col}[{int(np.nanargmax(d))}]"
        else:
            xs = x.astype(str).map(lambda s: canonical(s, renames))
            ys = y.astype(str).map(lambda s: canonical(s, ()))
            bad = np.flatnonzero(xs.to_numpy() != ys.to_numpy())
            if bad.size:
                return False, f"text cell {col}[{bad[0]}]: {xs.iloc[bad[0]]!r} vs {ys.iloc[bad[0]]!r}"
    return (worst == 0.0), (f"max |Δ| = {worst:.3g} (first at {first})" if worst else "")


def _walk(x, y, where, renames, ignore, out):
    if isinstance(x, dict) and isinstance(y, dict):
        xk = {canonical(k, renames): v for k, v in x.items() if k not in ignore}
        yk = {canonical(k, ()): v for k, v in y.items() if k not in ignore}
        if set(xk) != set(yk):
            out["text"] = out["text"] or f"{where}: keys {sorted(set(xk) ^ set(yk))}"
        for k in set(xk) & set(yk):
            _walk(xk[k], yk[k], f"{where}.{k}", renames, ignore, out)
    elif isinstance(x, list) and isinstance(y, list):
        if len(x) != len(y):
            out["text"] = out["text"] or f"{where}: length {len(x)} vs {len(y)}"
        for i, (u, v) in enumerate(zip(x, y)):
            _walk(u, v, f"{where}[{i}]", renames, ignore, out)
    elif isinstance(x, (int, float)) and isinstance(y, (int, float)) and not isinstance(x, bool):
        d = 0.0 if x == y or (isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y)) \
            else abs(float(x) - float(y))
        if d > out["num"]:
            out["num"], out["where"] = d, where
    elif canonical(str(x), renames) != canonical(str(y), ()):
        out["text"] = out["text"] or f"{where}: {str(x)[:60]!r} vs {str(y)[:60]!r}"


def compare_json(a: Path, b: Path, renames, ignore) -> tuple[bool, str]:
    out = {"num": 0.0, "where": "", "text": ""}
    _walk(json.loads(a.read_text()), json.loads(b.read_text()), "$", renames, set(ignore), out)
    if out["text"]:
        return False, out["text"]
    return out["num"] == 0.0, (f"max |Δ| = {out['num']:.3g} at {out['where']}" if out["num"] else "")


def compare_text(a: Path, b: Path, renames) -> tuple[bool, str]:
    xa = canonical(a.read_text(errors="replace"), renames).splitlines()
    xb = canonical(b.read_text(errors="replace"), ()).splitlines()
    for i, (u, v) in enumerate(zip(xa, xb)):
        if u != v:
            return False, f"line {i + 1}: {u[:70]!r} vs {v[:70]!r}"
    return len(xa) == len(xb), "" if len(xa) == len(xb) else f"{len(xa)} vs {len(xb)} lines"


def compare_file(a: Path, b: Path, renames, ignore) -> tuple[bool | None, str]:
    if a.suffix in (".md", ".tex") and a.with_suffix(".csv").is_file() and ignore:
        return None, f"rendering of {a.with_suffix('.csv').name} (compared there, without {', '.join(ignore)})"
    if a.suffix in TABLES:
        return compare_tables(_frame(a), _frame(b), renames, ignore)
    if a.suffix == ".json":
        return compare_json(a, b, renames, ignore)
    return compare_text(a, b, renames)


def _renamed(obj, renames):
    if isinstance(obj, dict):
        return {canonical(k, renames): _renamed(v, renames) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_renamed(v, renames) for v in obj]
    return canonical(obj, renames) if isinstance(obj, str) else obj


def _name(root: Path, p: Path, renames) -> str:
    """The compared name: the relative path, renamed, its hash replaced by a digest of the run's spec (if any)."""
    name = canonical(str(p.relative_to(root)), renames)
    record = p.with_suffix(".json")
    if "<key>" in name and record.is_file():   # several runs may share a stem but for the hash
        try:
            spec = json.loads(record.read_text()).get("spec")
        except (ValueError, AttributeError):
            spec = None
        if spec is not None:
            digest = hashlib.sha256(json.dumps(_renamed(spec, renames), sort_keys=True).encode()).hexdigest()
            name = name.replace("<key>", f"<spec {digest[:8]}>")
    return name


def files(root: Path, renames) -> dict[str, Path]:
    keep = (*TABLES, ".json", *TEXTS)
    return {_name(root, p, renames): p for p in sorted(root.rglob("*")) if p.is_file() and p.suffix in keep}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--rename", action="append", default=[], help="OLD=NEW: a name deliberately changed")
    ap.add_argument("--ignore", action="append", default=[], help="a JSON field or column not compared")
    ap.add_argument("--quiet", action="store_true", help="print only the files that differ")
    args = ap.parse_args(argv)
    renames = [tuple(r.split("=", 1)) for r in args.rename]
    fa, fb = files(args.a, renames), files(args.b, [])
    counts = {"identical": 0, "differs": 0, "only in A": 0, "only in B": 0, "not compared": 0}
    print(f"{'file':70s}  {'A vs B':10s}  detail")
    for name in sorted(set(fa) | set(fb)):
        if name not in fb or name not in fa:
            status, detail = ("only in A" if name in fa else "only in B"), ""
        else:
            same, detail = compare_file(fa[name], fb[name], renames, args.ignore)
            status = "not compared" if same is None else "identical" if same else "differs"
        counts[status] += 1
        if status != "identical" or not args.quiet:
            print(f"{name[:70]:70s}  {status:10s}  {detail}")
    print(f"\n{len(set(fa) | set(fb))} files: " + ", ".join(f"{n} {k}" for k, n in counts.items()))
    return 0 if counts["differs"] + counts["only in A"] + counts["only in B"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
