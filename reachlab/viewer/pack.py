"""Clips → the viewer's inlined data: JSON metadata and one compressed binary block.

Every channel of a clip (each point coordinate, each curve) is quantised to int16 with its own step
(:data:`POINT_STEP_M` for positions, ``max|v| / 32000`` for a curve), differenced along time (the first
sample kept; differences modulo 2¹⁶, the running sum wrapped back into int16) and all channels concatenated, gzip-compressed and base64-encoded.  The page decodes it
with the browser's ``DecompressionStream`` and a running sum; :func:`unpack` is the same decoding in
Python (the tests compare both with the source tables).

Units
-----
Positions m (step 0.1 mm), curves in the units of :data:`reachlab.viewer.clips.CURVES`.
"""
from __future__ import annotations

import base64
import gzip

import numpy as np

from reachlab.errors import ParameterError
from reachlab.viewer.clips import POINTS, Clip

#: quantisation step of positions, m (0.1 mm: far below a screen pixel, ±3.2 m range)
POINT_STEP_M = 1e-4
_INT16_MAX = 32000


def _quantise(v: np.ndarray, step: float) -> np.ndarray:
    q = np.round(np.nan_to_num(v, nan=0.0) / step)
    if np.any(np.abs(q) > 32767):
        raise ParameterError(f"viewer data: a value of {float(np.nanmax(np.abs(v)))!r} exceeds the int16 range "
                             f"at a step of {step!r}")
    d = np.diff(q.astype(np.int64), prepend=0)
    return ((d + 32768) % 65536 - 32768).astype("<i2")  # modulo 2^16: the running sum wraps back into int16


def _channels(clip: Clip):
    pts = clip.points.reshape(clip.n_frames, -1)
    for j in range(pts.shape[1]):
        yield pts[:, j], POINT_STEP_M
    for key, v in clip.curves.items():
        peak = float(np.nanmax(np.abs(v))) if np.isfinite(v).any() else 0.0
        yield v, (peak / _INT16_MAX if peak > 0 else 1.0)


def pack(clips) -> tuple[list[dict], str]:
    """``(clip metadata, base64 gzip data)``; each metadata dict is the clip's ``info`` plus ``n``, ``dt_s``,
    ``offset`` (in int16 values), ``curves`` (keys) and ``steps`` (per curve)."""
    meta, chunks, offset = [], [], 0
    for clip in clips:
        steps = []
        for v, step in _channels(clip):
            chunks.append(_quantise(np.asarray(v, float), step))
            steps.append(step)
        meta.append({**_jsonable(clip.info), "n": clip.n_frames, "dt_s": clip.dt_s, "t0_s": clip.t0_s,
                     "offset": offset, "curves": list(clip.curves), "steps": steps[len(POINTS) * 3:]})
        offset += clip.n_frames * len(steps)
    raw = np.concatenate(chunks).tobytes() if chunks else b""
    return meta, base64.b64encode(gzip.compress(raw, compresslevel=6, mtime=0)).decode("ascii")


def unpack(meta: list[dict], data: str) -> list[tuple[np.ndarray, dict]]:
    """The inverse of :func:`pack`: per clip ``(points (T, P, 3) m, curves)``, as the page decodes them."""
    values = np.frombuffer(gzip.decompress(base64.b64decode(data)), dtype="<i2").astype(np.int64)
    out = []
    n_pt = len(POINTS) * 3
    for m in meta:
        n, k = m["n"], n_pt + len(m["curves"])
        block = (values[m["offset"]:m["offset"] + n * k].reshape(k, n).cumsum(axis=1) + 32768) % 65536 - 32768
        pts = (block[:n_pt] * POINT_STEP_M).T.reshape(n, len(POINTS), 3)
        curves = {key: block[n_pt + i] * m["steps"][i] for i, key in enumerate(m["curves"])}
        out.append((pts, curves))
    return out


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        return float(obj) if np.isfinite(obj) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj
