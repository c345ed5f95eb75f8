"""reachlab.io.resumable: records keyed and digested, verified on load; the shared run-the-missing loop."""
from __future__ import annotations

import json
import threading
import warnings

import numpy as np
import pytest

from reachlab.errors import FileFormatError
from reachlab.io.resumable import (
    DIGEST_FIELD,
    CacheWarning,
    jsonable,
    read_record,
    record_digest,
    run_missing,
    write_record,
)
from reachlab.processes import LOCK_FILE


def test_jsonable_maps_numpy_nan_tuples_and_keys():
    got = jsonable({1: (np.float32(0.5), np.int64(2), np.bool_(True)), "x": [float("-inf"), np.nan]})
    assert got == {"1": [0.5, 2, True], "x": [None, None]}
    assert type(got["1"][0]) is float and type(got["1"][1]) is int and type(got["1"][2]) is bool


def test_record_round_trip_and_edited_content_is_reported(tmp_path):
    path = tmp_path / "a.json"
    write_record(path, {"key": "k", "value": np.float64(1.25), "nested": {"n": [1, 2]}})
    stored = json.loads(path.read_text())
    assert stored[DIGEST_FIELD] == record_digest(stored)
    assert read_record(path, "k") == {"key": "k", "value": 1.25, "nested": {"n": [1, 2]}}
    assert read_record(path, "other") is None and read_record(tmp_path / "missing.json", "k") is None
    stored["nested"]["n"][1] = 3  # valid JSON, edited content
    path.write_text(json.dumps(stored))
    with pytest.warns(CacheWarning, match=r"a\.json: cached record does not match its content digest .*recomputed"):
        assert read_record(path, "k") is None
    with pytest.raises(FileFormatError, match=r"a\.json: cached record does not match .*delete it and re-run"):
        read_record(path, "k", strict=True)
    del stored[DIGEST_FIELD]  # a record without digest (hand-written, or digest removed) is not trusted either
    path.write_text(json.dumps(stored))
    with pytest.warns(CacheWarning, match="has no content digest"):
        assert read_record(path, "k") is None


def test_failed_records_are_retried_silently(tmp_path):
    path = tmp_path / "f.json"
    write_record(path, {"key": "k", "error": "ValueError: bad"})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert read_record(path, "k") is None


def _compute(item):
    return {"key": item, "value": len(item), "error": "" if item != "bad" else "ValueError: bad"}, None


def _store_in(folder):
    return lambda item, rec, _: write_record(folder / f"{item}.json", rec)


def _load_from(folder):
    return lambda item: read_record(folder / f"{item}.json", item)


def test_run_missing_dedups_stores_successes_and_reuses_them(tmp_path):
    items = ["ab", "abc", "ab", "bad"]
    calls = []

    def mapper(fn, todo):
        calls.extend(todo)
        return map(fn, todo)
    kw = dict(key=str, load=_load_from(tmp_path), compute=_compute, store=_store_in(tmp_path), mapper=mapper)
    first = run_missing(items, tmp_path, **kw)
    assert calls == ["ab", "abc", "bad"] and not any(r["cached"] for r in first.values())
    assert first["abc"]["value"] == 3 and first["bad"]["error"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ab.json", "abc.json"]  # failures not stored, no lock left
    calls.clear()
    second = run_missing(items, tmp_path, **kw)
    assert calls == ["bad"] and second["ab"]["cached"] and not second["bad"]["cached"]
    assert {k: v for k, v in second["abc"].items() if k != "cached"} == {k: v for k, v in first["abc"].items()
                                                                         if k != "cached"}


def test_an_edited_record_is_recomputed_with_a_warning_and_rewritten(tmp_path):
    kw = dict(key=str, load=_load_from(tmp_path), compute=_compute, store=_store_in(tmp_path))
    run_missing(["abcd"], tmp_path, **kw)
    path = tmp_path / "abcd.json"
    path.write_text(path.read_text().replace('"value": 4', '"value": 40'))
    with pytest.warns(CacheWarning, match="abcd.json: cached record does not match its content digest"):
        got = run_missing(["abcd"], tmp_path, **kw)
    assert not got["abcd"]["cached"] and got["abcd"]["value"] == 4
    assert read_record(path, "abcd")["value"] == 4


def test_a_second_run_into_the_folder_waits_and_computes_nothing_twice(tmp_path):
    """Two runs at once into one folder: the second waits for the first's lock, then reuses everything."""
    inside, go = threading.Event(), threading.Event()
    computed = []

    def compute(item):
        computed.append(item)
        inside.set()
        go.wait(30)
        return _compute(item)
    kw = dict(key=str, load=_load_from(tmp_path), compute=compute, store=_store_in(tmp_path))
    results = {}
    first = threading.Thread(target=lambda: results.setdefault(1, run_missing(["x", "yy"], tmp_path, **kw)))
    second = threading.Thread(target=lambda: results.setdefault(2, run_missing(["x", "yy"], tmp_path, **kw)))
    first.start()
    assert inside.wait(30)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # FolderBusyWarning from the waiting thread
        second.start()
        assert (tmp_path / LOCK_FILE).exists()
        second.join(1.0)  # give it time to (wrongly) start computing
        go.set()
        first.join(30)
        second.join(30)
    assert computed == ["x", "yy"]
    assert all(r["cached"] for r in results[2].values()) and not any(r["cached"] for r in results[1].values())
    assert not (tmp_path / LOCK_FILE).exists()
