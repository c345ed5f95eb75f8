"""Provenance of a report: package versions, configuration, input hashes, date, data flags.

Units
-----
None (text, hashes, ISO 8601 dates).
"""
from __future__ import annotations

import datetime as _dt
import hashlib
import platform
from importlib import metadata
from pathlib import Path

from reachlab.errors import ParameterError

#: distribution name -> label of the packages whose versions are recorded.
DEPENDENCIES = {"reachlab": "reachlab", "numpy": "numpy", "scipy": "scipy", "pandas": "pandas",
                "pin": "pinocchio", "statsmodels": "statsmodels", "matplotlib": "matplotlib",
                "typst": "typst"}
REQUIRED_KEYS = ("versions", "config", "date", "input_hashes", "synthetic_data", "reference_is_paper_summary")


def package_versions() -> dict[str, str]:
    """Installed versions of reachlab and its scientific dependencies (+ Python)."""
    out = {}
    for dist, label in DEPENDENCIES.items():
        try:
            out[label] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[label] = _module_version(label)
    out["python"] = platform.python_version()
    return out


def _module_version(name: str) -> str:
    try:
        module = __import__(name)
    except ImportError:
        return "not installed"
    return str(getattr(module, "__version__", "unknown"))


def file_sha256(path, /) -> str:
    """SHA-256 of a file, or of a directory (every file, sorted by relative path, with its path)."""
    path = Path(path)
    h = hashlib.sha256()
    if path.is_file():
        files = [path]
    elif path.is_dir():
        files = sorted(p for p in path.rglob("*") if p.is_file())
    else:
        raise ParameterError(f"input: expected an existing file or directory, got {str(path)!r}")
    for f in files:
        if path.is_dir():
            h.update(str(f.relative_to(path)).encode("utf-8") + b"\0")
        with f.open("rb") as fh:
            for chunk in iter(lambda: fh.read(1 << 20), b""):
                h.update(chunk)
    return h.hexdigest()


def _hashes(inputs) -> dict[str, str]:
    if inputs is None:
        return {}
    if isinstance(inputs, dict):
        return {str(k): file_sha256(v) for k, v in inputs.items()}
    if isinstance(inputs, (str, Path)):
        inputs = [inputs]
    return {str(p): file_sha256(p) for p in inputs}


def make_provenance(config: dict, /, *, inputs=None, synthetic_data: bool = False,
                    reference_is_paper_summary: bool = False, date=None, extra: dict | None = None) -> dict:
    """Collect the provenance dict of :class:`reachlab.report.ReportInputs`.

    Parameters
    ----------
    config : dict
        The configuration actually used (rendered verbatim in Provenance and Methods).
    inputs : dict label -> path, or sequence of paths, optional
        Input files/directories to hash (SHA-256).
    synthetic_data : bool
        The experimental data are synthetic (prominent notice in the report).
    reference_is_paper_summary : bool
        The experimental reference is the paper's published mean ± SEM, not raw data.
    date : datetime, date or str, optional
        Report date (default: now, UTC, ISO 8601).
    extra : dict, optional
        More ``key -> value`` entries shown under Provenance.

    Returns
    -------
    dict
        Keys ``versions, config, date, input_hashes, synthetic_data,
        reference_is_paper_summary, platform`` (+ ``extra``).

    Notes
    -----
    Units: none.
    """
    if not isinstance(config, dict):
        raise ParameterError(f"config: expected a dict, got {type(config).__name__}")
    for name, flag in (("synthetic_data", synthetic_data), ("reference_is_paper_summary", reference_is_paper_summary)):
        if not isinstance(flag, bool):
            raise ParameterError(f"{name}: expected a bool, got {flag!r}")
    if date is None:
        date = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0)
    date = date.isoformat() if hasattr(date, "isoformat") else str(date)
    out = dict(versions=package_versions(), config=config, date=date, input_hashes=_hashes(inputs),
               synthetic_data=synthetic_data, reference_is_paper_summary=reference_is_paper_summary,
               platform=f"{platform.system()} {platform.machine()}")
    if extra:
        out["extra"] = dict(extra)
    return out


def check_provenance(provenance) -> dict:
    """Validate a provenance dict (see :func:`make_provenance`); returns it."""
    if not isinstance(provenance, dict):
        raise ParameterError(f"provenance: expected a dict (see make_provenance), got {type(provenance).__name__}")
    missing = [k for k in REQUIRED_KEYS if k not in provenance]
    if missing:
        raise ParameterError(f"provenance: expected keys {list(REQUIRED_KEYS)}, missing {missing} "
                             "(build it with reachlab.report.make_provenance)")
    for k in ("synthetic_data", "reference_is_paper_summary"):
        if not isinstance(provenance[k], bool):
            raise ParameterError(f"provenance[{k!r}]: expected a bool, got {provenance[k]!r}")
    for k in ("versions", "config", "input_hashes"):
        if not isinstance(provenance[k], dict):
            raise ParameterError(f"provenance[{k!r}]: expected a dict, got {type(provenance[k]).__name__}")
    return provenance


def flatten(mapping, /, *, prefix: str = "") -> list[tuple[str, str]]:
    """Nested dict → ``[("a.b.c", "value"), ...]`` (lists/tuples joined with ", ")."""
    rows = []
    for k, v in mapping.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and v:
            rows += flatten(v, prefix=key + ".")
        elif isinstance(v, (list, tuple)):
            rows.append((key, ", ".join(str(x) for x in v)))
        else:
            rows.append((key, str(v)))
    return rows
