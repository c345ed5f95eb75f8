"""Exceptions raised by reachlab.

Every error caused by bad input is a :class:`ReachlabError`, which is a
:class:`ValueError`, so callers can catch either.  Messages name the file,
row/column or parameter, what was expected and what arrived.
"""
from __future__ import annotations

import numpy as np


class ReachlabError(ValueError):
    """Base class for all reachlab input errors."""


class InputShapeError(ReachlabError):
    """An array argument has the wrong shape or contains non-finite values."""


class ParameterError(ReachlabError):
    """A scalar/option argument is out of range or unknown."""


class FileFormatError(ReachlabError):
    """A data file cannot be read as the declared format."""

    def __init__(self, message: str, *, path=None, row=None, column=None):
        where = []
        if path is not None:
            where.append(f"{path}")
        if row is not None:
            where.append(f"row {row}")
        if column is not None:
            where.append(f"column {column!r}")
        prefix = (": ".join([", ".join(where)]) + ": ") if where else ""
        super().__init__(prefix + message)
        self.path, self.row, self.column = path, row, column


def check_finite_array(name: str, arr, *, shape: tuple | None = None, ndim: int | None = None):
    """Return ``arr`` as a float ndarray, raising :class:`InputShapeError` if it is malformed.

    ``shape`` may contain ``None`` for "any length" in that axis.
    """
    a = np.asarray(arr, dtype=float)
    if ndim is not None and a.ndim != ndim:
        raise InputShapeError(f"{name}: expected a {ndim}-D array, got shape {a.shape}")
    if shape is not None:
        if a.ndim != len(shape) or any(s is not None and s != d for s, d in zip(shape, a.shape)):
            exp = "(" + ", ".join("T" if s is None else str(s) for s in shape) + ")"
            raise InputShapeError(f"{name}: expected shape {exp}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a))[0]
        raise InputShapeError(
            f"{name}: expected finite values, got {a[tuple(bad)]} at index {tuple(int(i) for i in bad)}"
        )
    return a
