"""Dataclass fields that document themselves: one line of ``doc`` per setting.

The settings dataclasses (:class:`reachlab.ingest.settings.IngestConfig`,
:class:`reachlab.simulation.settings.SimulationSettings`, the ``[compare]`` section) declare each
field with :func:`doc_field`; ``reachlab init`` renders the docs as comments of ``reachlab.toml``.
"""
from __future__ import annotations

import dataclasses
from dataclasses import field


def doc_field(default, doc: str, **meta):
    """A dataclass field with a one-line ``doc`` (and optional ``example`` for unset values)."""
    return field(default=default, metadata={"doc": doc, **meta})


def field_docs(cls) -> dict[str, str]:
    """``{field name: one-line doc}`` of a settings dataclass."""
    return {f.name: f.metadata.get("doc", "") for f in dataclasses.fields(cls)}
