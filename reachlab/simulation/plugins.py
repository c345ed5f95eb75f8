"""Resolving the tokens of a cost specification: built-ins, entry points, files and modules.

A cost specification is a ``+``-joined list of tokens, e.g. ``"power+com"``,
``"error+power+mine"`` or ``"examples/costs/torque_change.py:MinTorqueChange"``:

- ``error``: the task-error term alone (always present; contributes no physiological term);
- a built-in term name (:data:`reachlab.simulation.costs.REGISTRY`);
- a name registered in the entry-point group ``reachlab.costs``;
- ``path/to/file.py:Name`` or ``package.module:Name`` — a class (instantiated without
  arguments) or an already-built term object.

:class:`reachlab.simulation.costspec.CostSpec` parses a whole specification (once) with these.
"""
from __future__ import annotations

import importlib
import importlib.util
import sys
from importlib.metadata import entry_points
from pathlib import Path

from reachlab.errors import ParameterError
from reachlab.simulation.costs import REGISTRY, check_term
from reachlab.vocabulary import STRATEGY_TERMS

ENTRY_POINT_GROUP = "reachlab.costs"


def _instantiate(obj, spec):
    try:
        term = obj() if isinstance(obj, type) else obj
    except Exception as exc:  # the plug-in's own constructor failed: name it and the reason
        raise ParameterError(f"cost {spec!r}: {obj.__qualname__}() raised {type(exc).__name__}: {exc}") from exc
    try:
        check_term(term)
    except ParameterError as exc:
        raise ParameterError(f"cost {spec!r}: {exc}") from None
    return term


def _load_object(spec: str):
    where, _, name = spec.rpartition(":")
    if where.endswith(".py") or "/" in where or "\\" in where:
        path = Path(where)
        if not path.is_file():
            raise ParameterError(f"cost {spec!r}: file {path} does not exist")
        mod_name = f"reachlab_plugin_{path.stem}_{abs(hash(str(path.resolve())))}"
        if mod_name not in sys.modules:
            loader_spec = importlib.util.spec_from_file_location(mod_name, path)
            module = importlib.util.module_from_spec(loader_spec)
            try:
                loader_spec.loader.exec_module(module)
            except Exception as exc:  # syntax error or failure at import: one line naming the file
                raise ParameterError(f"cost {spec!r}: cannot load plug-in file {path}: "
                                     f"{type(exc).__name__}: {exc}") from None
            sys.modules[mod_name] = module
        module = sys.modules[mod_name]
    else:
        try:
            module = importlib.import_module(where)
        except Exception as exc:  # missing module, or one that fails while importing
            raise ParameterError(f"cost {spec!r}: cannot import module {where!r} ({type(exc).__name__}: {exc})") from None
    if not hasattr(module, name):
        raise ParameterError(f"cost {spec!r}: {where} has no attribute {name!r}")
    return getattr(module, name)


def _entry_point(name: str):
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        if ep.name == name:
            return ep.load()
    return None


def resolve_token(token: str) -> list:
    """Term objects for one token of a cost specification."""
    if token == "error":
        return []
    if token in STRATEGY_TERMS:
        return [REGISTRY[n]() for n in STRATEGY_TERMS[token]]
    if token in REGISTRY:
        return [REGISTRY[token]()]
    if ":" in token:
        return [_instantiate(_load_object(token), token)]
    obj = _entry_point(token)
    if obj is not None:
        return [_instantiate(obj, token)]
    known = sorted(set(REGISTRY) | set(STRATEGY_TERMS) | {ep.name for ep in entry_points(group=ENTRY_POINT_GROUP)})
    raise ParameterError(f"cost: unknown term {token!r}; expected one of {known}, "
                         "or 'path/file.py:Name' / 'package.module:Name'")


def plugin_file(token: str) -> Path | None:
    """The file a ``path/file.py:Name`` token names (None for ``package.module:Name`` and the other tokens)."""
    where = token.rpartition(":")[0]
    return Path(where) if where and Path(where).is_file() else None
