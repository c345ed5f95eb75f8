"""MkDocs hook: the API reference pages are generated from each package's ``__all__``.

A page holding the line ``<!-- reachlab-api: reachlab.stats -->`` gets, in its place, a summary table of
every public name of that package (what it is, its first docstring line) and one mkdocstrings block
(``::: module.qualname``) per function and class, addressed where it is defined — so a name added to
``__all__`` appears in the reference without anyone writing it in, and a lazily imported name is found
too. Constants are listed with their type (their value is the code's, not the docs').
"""
from __future__ import annotations

import importlib
import inspect
import re

MARKER = re.compile(r"^<!-- reachlab-api: ([\w.]+) -->$", re.MULTILINE)


def public_names(package: str) -> list[tuple[str, object]]:
    """The ``(name, object)`` pairs of ``package.__all__``, in its order."""
    module = importlib.import_module(package)
    return [(name, getattr(module, name)) for name in module.__all__]


def _first_line(obj) -> str:
    doc = inspect.getdoc(obj) or ""
    return doc.strip().splitlines()[0].replace("|", "\\|") if doc.strip() else ""


def _documented_path(obj) -> str | None:
    if inspect.isfunction(obj) or inspect.isclass(obj) or inspect.isbuiltin(obj):
        return f"{obj.__module__}.{obj.__qualname__}"
    return None


def api_markdown(package: str) -> str:
    """The Markdown that replaces the marker for ``package``."""
    rows, blocks = [], []
    for name, obj in public_names(package):
        path = _documented_path(obj)
        if path is None:
            rows.append(f"| `{name}` | constant (`{type(obj).__name__}`) | |")
            continue
        kind = "class" if inspect.isclass(obj) else "function"
        rows.append(f"| [`{name}`](#{path}) | {kind} | {_first_line(obj)} |")
        blocks.append(f"::: {path}\n    options:\n      show_root_heading: true\n")
    table = "| name | kind | summary |\n|---|---|---|\n" + "\n".join(rows)
    return table + "\n\n" + "\n".join(blocks)


def on_page_markdown(markdown: str, **_):  # MkDocs hook
    return MARKER.sub(lambda m: api_markdown(m.group(1)), markdown)
