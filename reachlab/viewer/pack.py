"""Clips → the viewer's inlined data: JSON metadata and one compressed binary block.

Every channel of a clip (each point coordinate, each curve) is quantised to int16 with its own step
(:data:`POINT_STEP_M` for positions, ``max|v| / 32000`` for a curve), differenced along time (the first
sample kept; differences modulo 2¹⁶, the running sum wrapped back into int16), each clip's channels
concatenated (a marker trial's measured then model markers last, at :data:`POINT_STEP_M`, an occluded
one as :data:`MISSING`) and gzip-compressed as one member, the members concatenated and base64-encoded.  The page
inflates a clip when it first draws it (the browser's ``DecompressionStream``) and sums it up;
:func:`unpack` is the same decoding in Python (the tests compare both with the source tables).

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
#: the quantised value of a missing (NaN) marker coordinate
MISSING = -32768


def _quantise(v: np.ndarray, step: float, missing: float = 0.0) -> np.ndarray:
    q = np.round(np.nan_to_num(v, nan=0.0) / step)
    if np.any(np.abs(q) > 32767):
        raise ParameterError(f"viewer data: a value of {float(np.nanmax(np.abs(v)))!r} exceeds the int16 range "
                             f"at a step of {step!r}")
    q[np.isnan(v)] = missing
    d = np.diff(q.astype(np.int64), prepend=0)
    return ((d + 32768) % 65536 - 32768).astype("<i2")  # modulo 2^16: the running sum wraps back into int16


def _channels(clip: Clip):
    pts = clip.points.reshape(clip.n_frames, -1)
    for j in range(pts.shape[1]):
        yield pts[:, j], POINT_STEP_M
    for key, v in clip.curves.items():
        peak = float(np.nanmax(np.abs(v))) if np.isfinite(v).any() else 0.0
        yield v, (peak / _INT16_MAX if peak > 0 else 1.0)


def _marker_channels(clip: Clip):
    for kind in ("measured", "model"):
        xyz = np.asarray(clip.markers[kind], float)
        yield from xyz.reshape(clip.n_frames, -1).T


def pack(clips) -> tuple[list[dict], str]:
    """``(clip metadata, base64 data)``; each clip is its own gzip member (the page inflates only the clips it
    draws); each metadata dict is the clip's ``info`` plus ``n``, ``dt_s``, ``byte_offset``/``byte_length`` (of
    its member in the decoded data), ``curves`` (keys) and ``steps`` (per curve)."""
    meta, members, offset = [], [], 0
    for clip in clips:
        chunks, steps = [], []
        for v, step in _channels(clip):
            chunks.append(_quantise(np.asarray(v, float), step))
            steps.append(step)
        chunks += [_quantise(v, POINT_STEP_M, MISSING) for v in (_marker_channels(clip) if clip.markers else ())]
        member = gzip.compress(np.concatenate(chunks).tobytes(), compresslevel=6, mtime=0)
        meta.append({**_jsonable(clip.info), "n": clip.n_frames, "dt_s": clip.dt_s, "t0_s": clip.t0_s,
                     "byte_offset": offset, "byte_length": len(member), "curves": list(clip.curves),
                     "steps": steps[len(POINTS) * 3:], "markers": list(clip.markers.get("labels", []))})
        members.append(member)
        offset += len(member)
    return meta, base64.b64encode(b"".join(members)).decode("ascii")


def _blocks(meta: list[dict], data: str):
    """Per clip its channels ``(k, T)`` int64, summed back (the page's decoding)."""
    blob = base64.b64decode(data)
    for m in meta:
        member = blob[m["byte_offset"]:m["byte_offset"] + m["byte_length"]]
        values = np.frombuffer(gzip.decompress(member), dtype="<i2").astype(np.int64)
        yield (values.reshape(-1, m["n"]).cumsum(axis=1) + 32768) % 65536 - 32768


def unpack(meta: list[dict], data: str) -> list[tuple[np.ndarray, dict]]:
    """The inverse of :func:`pack`: per clip ``(points (T, P, 3) m, curves)``, as the page decodes them."""
    out = []
    n_pt = len(POINTS) * 3
    for m, block in zip(meta, _blocks(meta, data)):
        pts = (block[:n_pt] * POINT_STEP_M).T.reshape(m["n"], len(POINTS), 3)
        curves = {key: block[n_pt + i] * m["steps"][i] for i, key in enumerate(m["curves"])}
        out.append((pts, curves))
    return out


def unpack_markers(meta: list[dict], data: str) -> list[dict]:
    """Per clip ``{"measured", "model"}`` ``(T, M, 3)`` m as the page decodes them (NaN: missing; ``{}``: none)."""
    out = []
    for m, block in zip(meta, _blocks(meta, data)):
        k, n_mk = len(POINTS) * 3 + len(m["curves"]), 3 * len(m.get("markers") or [])
        if not n_mk:
            out.append({})
            continue
        mk = np.where(block[k:] == MISSING, np.nan, block[k:] * POINT_STEP_M)
        out.append({kind: mk[j * n_mk:(j + 1) * n_mk].T.reshape(m["n"], -1, 3)
                    for j, kind in enumerate(("measured", "model"))})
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
