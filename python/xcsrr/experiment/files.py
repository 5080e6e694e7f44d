# SPDX-License-Identifier: MIT
"""Files of ``xcsrr reproduce``: results written atomically, the per-task cache."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Sequence

from .._atomic import atomic_write
from .protocol import task_key


def write_json(path: str, obj: Any) -> None:
    """Write JSON atomically (a temporary file in the same folder, then a rename)."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    atomic_write(path, json.dumps(obj, indent=1, allow_nan=False).encode(), prefix=".tmp-",
                 suffix=".json")


def load_cache(cache_dir: str, specs: Sequence[Dict[str, Any]]) -> Dict[str, Dict[str, Any]]:
    """The cached results of the given specs (unreadable or stale files are ignored)."""
    out = {}
    for s in specs:
        k = task_key(s)
        path = os.path.join(cache_dir, k + ".json")
        try:
            with open(path) as f:
                r = json.load(f)
        except (OSError, ValueError):
            continue
        if r.get("spec") == s:
            out[k] = r
    return out
