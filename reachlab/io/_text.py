"""Small helpers shared by the text-file readers in :mod:`reachlab.io` (private)."""
from __future__ import annotations

import math
import warnings as _warnings
from pathlib import Path

import numpy as np
import pyarrow as pa
from pyarrow import csv

from reachlab.errors import FileFormatError

#: Cell spellings read as "missing" (NaN) by the readers that allow gaps.
MISSING_CELLS = frozenset({"", "nan", "-nan", "+nan", "na", "n/a"})
#: Bytes a table may contain (besides its delimiter) to be read by :func:`parse_table_bulk`:
#: plain decimal numbers only — no whitespace, quotes, ``\r``, letters other than the exponent.
BULK_CHARS = b"0123456789+-.eE\n"


class FileFormatWarning(UserWarning):
    """A data file was readable but something in it was repaired or is suspicious."""


def read_lines(path: Path, *, expected: str) -> list[str]:
    """Return the lines of a UTF-8 text file (line ``i`` is file line ``i + 1``).

    Raises :class:`FileFormatError` for undecodable bytes or an empty file; the
    message says what the file should have contained (``expected``).
    """
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise FileFormatError(
            f"expected UTF-8 text ({expected}), got undecodable bytes at offset {exc.start}", path=path
        ) from None
    except FileNotFoundError:
        raise FileFormatError(f"file not found: expected {expected}", path=path) from None
    except IsADirectoryError:
        raise FileFormatError(f"is a directory: expected a file with {expected}", path=path) from None
    if not text.strip():
        what = "0 bytes" if not text else "only whitespace"
        raise FileFormatError(f"empty file: expected {expected}, got {what}", path=path)
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return [line.rstrip("\r") for line in lines]


def detect_delimiter(line: str, *, whitespace_ok: bool = False) -> str | None:
    """Tab if the line contains one, else comma, else ``None`` (whitespace) or ``""`` (unknown)."""
    if "\t" in line:
        return "\t"
    if "," in line:
        return ","
    return None if whitespace_ok else ""


def split_fields(line: str, delimiter: str | None) -> list[str]:
    """Split ``line`` on ``delimiter`` (``None``: any run of whitespace); fields are stripped."""
    if delimiter is None:
        return line.split()
    return [f.strip() for f in line.split(delimiter)]


def table_rows(path, lines: list[str], start: int, delimiter: str | None, n: int, *, header: str):
    """Yield ``(file row, fields)`` of the non-blank lines after ``start``, each with ``n`` fields.

    A trailing empty field (a trailing delimiter) is ignored.  A wrong field count raises
    :class:`FileFormatError` naming the row: "truncated last line", "truncated row" or "too many
    fields", expected as in the ``header`` row.
    """
    last = max((i for i in range(start + 1, len(lines)) if lines[i].strip()), default=-1)
    for i in range(start + 1, len(lines)):
        if not lines[i].strip():
            continue
        fields = split_fields(lines[i], delimiter)
        if len(fields) > n and not any(fields[n:]):
            fields = fields[:n]
        if len(fields) != n:
            kind = "too many fields" if len(fields) > n else ("truncated last line" if i == last else "truncated row")
            raise FileFormatError(f"{kind}: expected {n} fields (as in the {header}), got {len(fields)}",
                                  path=path, row=i + 1)
        yield i + 1, fields


def parse_number(cell: str, *, allow_missing: bool) -> float | None:
    """Parse one cell: a finite float, NaN for a missing cell (if allowed), or ``None`` if invalid."""
    s = cell.strip()
    if s.lower() in MISSING_CELLS:
        return math.nan if allow_missing else None
    try:
        v = float(s)
    except ValueError:
        return None
    return v if math.isfinite(v) else None


def parse_table(path, lines: list[str], start: int, delimiter: str, columns: list[str], *,
                header: str) -> tuple[list[int], np.ndarray]:
    """Parse the numeric rows after line ``start`` → (file rows, ``(T, len(columns))`` floats).

    A well-formed table is read in bulk (:func:`parse_table_bulk`); anything else goes
    through :func:`parse_table_rowwise`, which defines the accepted input, the missing-cell
    NaNs and the errors.  Both give bit-identical results wherever the bulk path applies.

    Parameters
    ----------
    path : Path
        File named in error messages.
    lines : list of str
        The file's lines (see :func:`read_lines`).
    start : int
        Index of the header line; the rows follow it.
    delimiter : str
        Field delimiter (``"\\t"`` or ``","``).
    columns : list of str
        Column names (from the header row), used in error messages.
    header : str
        What the header row is called in error messages.

    Returns
    -------
    rows : list of int
        1-based file line of each row (blank lines are skipped).
    data : ndarray (T, len(columns))
        The values; NaN where a cell is missing (see :data:`MISSING_CELLS`).

    Raises
    ------
    FileFormatError
        As :func:`table_rows` for a wrong field count, or "non-numeric cell" naming the
        row and column of the first cell that is neither a finite number nor missing.
    """
    bulk = parse_table_bulk(lines, start, delimiter, len(columns))
    if bulk is not None:
        return bulk
    return parse_table_rowwise(path, lines, start, delimiter, columns, header=header)


def parse_table_rowwise(path, lines: list[str], start: int, delimiter: str, columns: list[str], *,
                        header: str) -> tuple[list[int], np.ndarray]:
    """Row-by-row reference parser behind :func:`parse_table` (same parameters, returns, errors)."""
    n = len(columns)
    rows, values = [], []
    for row_no, fields in table_rows(path, lines, start, delimiter, n, header=header):
        row = [parse_number(c, allow_missing=True) for c in fields]
        if None in row:
            j = row.index(None)
            raise FileFormatError(f"non-numeric cell: expected a finite number, got {fields[j]!r}",
                                  path=path, row=row_no, column=columns[j])
        rows.append(row_no)
        values.append(row)
    return rows, np.array(values, dtype=float).reshape(len(rows), n)


def parse_table_bulk(lines: list[str], start: int, delimiter: str,
                     n: int) -> tuple[list[int], np.ndarray] | None:
    """Parse the rows after line ``start`` in one go if the table is plainly well formed.

    Applies only when every non-blank row has exactly ``n`` fields (no trailing delimiter)
    and the rows hold nothing but :data:`BULK_CHARS` and ``delimiter``; the numbers are
    then converted by Arrow's CSV reader (``fast_float``: correctly rounded, like Python's
    :func:`float`) and must all be finite.  Returns ``None`` on any anomaly (empty or
    missing cells, ``nan``/``inf``, malformed numbers, whitespace, wrong field counts, ...),
    leaving the exact errors and gap handling to :func:`parse_table_rowwise`.

    Parameters
    ----------
    lines : list of str
        The file's lines.
    start : int
        Index of the header line.
    delimiter : str
        Field delimiter; only ``"\\t"`` and ``","`` take the bulk path.
    n : int
        Expected number of fields per row.

    Returns
    -------
    tuple of (list of int, ndarray (T, n)) or None
        As :func:`parse_table`, or ``None`` if the row parser must decide.
    """
    rows = [i + 1 for i in range(start + 1, len(lines)) if lines[i].strip()]
    body = [lines[r - 1] for r in rows]
    if not body or delimiter not in ("\t", ",") or any(line.count(delimiter) != n - 1 for line in body):
        return None
    text = "\n".join(body)
    if not text.isascii():
        return None
    raw = text.encode("ascii")
    if raw.translate(None, BULK_CHARS + delimiter.encode("ascii")):
        return None
    data = _arrow_floats(raw, delimiter, n)
    if data is None or data.shape != (len(body), n) or not np.isfinite(data).all():
        return None
    return rows, data


def _arrow_floats(raw: bytes, delimiter: str, n: int) -> np.ndarray | None:
    """Read ``raw`` (un-quoted CSV, no header) as ``n`` float64 columns; ``None`` if Arrow refuses."""
    names = [f"c{j}" for j in range(n)]
    try:
        table = csv.read_csv(
            pa.BufferReader(raw),
            read_options=csv.ReadOptions(column_names=names, use_threads=False),
            parse_options=csv.ParseOptions(delimiter=delimiter, quote_char=False, double_quote=False,
                                           escape_char=False, newlines_in_values=False,
                                           ignore_empty_lines=False),
            convert_options=csv.ConvertOptions(column_types=dict.fromkeys(names, pa.float64()),
                                               null_values=[], strings_can_be_null=False,
                                               quoted_strings_can_be_null=False))
    except pa.ArrowException:
        return None
    if table.num_columns != n or any(col.null_count for col in table.columns):
        return None
    data = np.empty((table.num_rows, n))
    for j, col in enumerate(table.columns):
        data[:, j] = col.to_numpy()
    return data


def emit(messages, *, stacklevel: int = 3) -> None:
    """Issue every message with :func:`warnings.warn` as a :class:`FileFormatWarning`."""
    for msg in messages:
        _warnings.warn(msg, FileFormatWarning, stacklevel=stacklevel)


def rows_text(rows) -> str:
    """Describe a run of file rows compactly: ``row 5`` or ``rows 5-9``."""
    rows = list(rows)
    return f"row {rows[0]}" if len(rows) == 1 else f"rows {rows[0]}-{rows[-1]}"
