# SPDX-License-Identifier: MIT
"""Files of ``xcsrr reproduce``: results written atomically, the per-task cache.

A cache file is one task's result (``tasks.run_task``) with two more fields: ``code``,
the identity of the code that computed it (``code_identity``: the package's Python
sources and its compiled core), and ``sha256``, the SHA-256 of the rest's canonical JSON
(sorted keys, no spaces). An entry is used only when it parses, has the result's shape
(``check_result``), holds the spec asked for, matches its digest and was computed by
this code; any other file is recomputed, with a warning. An entry is read only when it is
a regular file of at most ``CACHE_LIMIT`` bytes (a FIFO, a device or a symbolic link to
one is recomputed without being read); a folder in an entry's place is an error
(CacheBlocked: it cannot be replaced by the recomputed entry)."""

from __future__ import annotations

import functools
import hashlib
import json
import math
import numbers
import os
import pathlib
import warnings
from typing import Any, Dict, Sequence

from .._atomic import atomic_write, read_regular
from .protocol import task_key

DIGEST = "sha256"
CODE = "code"
#: The largest cache entry read (bytes); a task's result is a few hundred kB.
CACHE_LIMIT = 64 << 20


class CacheBlocked(ValueError):
    """A folder stands where a cache entry is to be written."""


@functools.lru_cache(maxsize=None)
def code_identity() -> str:
    """SHA-256 (hex) of the code a result depends on: every Python source of the xcsrr
    package (by relative path and content) and the loaded compiled core's file."""
    from .. import CORE_FILE
    root = pathlib.Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        h.update(str(path.relative_to(root)).encode() + b"\0" + path.read_bytes() + b"\0")
    h.update(pathlib.Path(CORE_FILE).read_bytes())
    return h.hexdigest()


def write_json(path: str, obj: Any) -> None:
    """Write JSON atomically (a temporary file in the same folder, then a rename)."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    atomic_write(path, json.dumps(obj, indent=1, allow_nan=False).encode(), prefix=".tmp-",
                 suffix=".json")


def digest(result: Dict[str, Any]) -> str:
    """SHA-256 (hex) of the canonical JSON of a result (without its digest field)."""
    body = {k: v for k, v in result.items() if k != DIGEST}
    blob = json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(blob.encode()).hexdigest()


def write_cache_entry(cache_dir: str, result: Dict[str, Any]) -> str:
    """Write one task's result, the code's identity and the digest to
    ``cache_dir/<key>.json``; returns the path. ``result`` itself is not changed."""
    path = os.path.join(cache_dir, result["key"] + ".json")
    entry = dict(result, **{CODE: code_identity()})
    write_json(path, dict(entry, **{DIGEST: digest(entry)}))
    return path


def _finite(x: Any) -> bool:
    if isinstance(x, bool) or x is None or isinstance(x, str):
        return True
    if isinstance(x, numbers.Real):
        return math.isfinite(x)
    if isinstance(x, dict):
        return all(isinstance(k, str) and _finite(v) for k, v in x.items())
    if isinstance(x, list):
        return all(_finite(v) for v in x)
    return False


def _metrics(m: Any) -> bool:
    return (isinstance(m, dict) and all(
        isinstance(m.get(f), dict) and all(isinstance(v, numbers.Real) and not isinstance(v, bool)
                                           for v in m[f].values())
        for f in ("ms", "peak")))


def check_result(r: Any, spec: Dict[str, Any]) -> str:
    """Why ``r`` is not a valid result of ``spec`` (an empty string when it is)."""
    if not isinstance(r, dict):
        return f"not an object but {type(r).__name__}"
    for k, t in (("key", str), ("spec", dict), ("curve", list), ("train_reward", list),
                 ("test", list), ("seconds", numbers.Real)):
        if not isinstance(r.get(k), t) or isinstance(r.get(k), bool):
            return f"missing or mistyped field {k!r}"
    if r["key"] != task_key(spec) or r["spec"] != spec:
        return "it holds another task"
    if not _finite(r):
        return "it holds a non-finite or non-JSON value"
    if len(r["test"]) != len(spec.get("test_seeds", r["test"])) or not r["test"]:
        return "wrong number of test results"
    if not all(_metrics(t) for t in r["test"] + r["curve"]):
        return "malformed test or curve metrics"
    if not all(isinstance(v, numbers.Real) and not isinstance(v, bool)
               for v in r["train_reward"]):
        return "malformed train_reward"
    return ""


def load_cache(cache_dir: str, specs: Sequence[Dict[str, Any]]) -> Dict[str, Dict[str, Any]]:
    """The cached results of the given specs. Missing files are silently absent; a file
    that does not parse, has the wrong shape, holds another spec, fails its digest or was
    computed by other code (another build or version of xcsrr) is left out with a
    RuntimeWarning (its task is recomputed and the file rewritten)."""
    out = {}
    for s in specs:
        k = task_key(s)
        path = os.path.join(cache_dir, k + ".json")
        if os.path.isdir(path) and not os.path.islink(path):
            raise CacheBlocked(f"cache entry {path} is a folder: remove it (its task is then "
                               "recomputed)")
        try:
            raw = read_regular(path, "cache entry", CACHE_LIMIT)
        except FileNotFoundError:
            continue
        except ValueError as exc:  # NotRegularFile, too large
            warnings.warn(f"{exc}; recomputing", RuntimeWarning, stacklevel=2)
            continue
        except OSError as exc:
            warnings.warn(f"cache entry {path} unreadable ({exc}); recomputing", RuntimeWarning,
                          stacklevel=2)
            continue
        try:
            r = json.loads(raw)
        except (ValueError, RecursionError) as exc:  # RecursionError: nested too deeply
            warnings.warn(f"cache entry {path} is not JSON ({type(exc).__name__}: "
                          f"{str(exc)[:200]}); recomputing", RuntimeWarning, stacklevel=2)
            continue
        try:
            why = check_result(r, s)
        except RecursionError:
            why = "it is nested too deeply"
        if not why:
            stored = r.pop(DIGEST, None)
            if stored is None:
                why = "it has no digest"
            elif stored != digest(r):
                why = "its content does not match its digest"
            elif r.pop(CODE, None) != code_identity():
                why = "it was computed by other code (another build or version of xcsrr)"
        if why:
            warnings.warn(f"cache entry {path} rejected: {why}; recomputing", RuntimeWarning,
                          stacklevel=2)
            continue
        out[k] = r
    return out
