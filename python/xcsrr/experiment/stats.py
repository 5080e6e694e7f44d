# SPDX-License-Identifier: MIT
"""Statistics of ``xcsrr reproduce``: the mean and 95% t interval, the RMS reduction
against the locked baseline, and paired differences."""

from __future__ import annotations

import math
from typing import Any, Dict, Iterable, Sequence

import numpy as np


def ci95(values: Iterable[float]) -> Dict[str, Any]:
    """Mean and two-sided 95% confidence interval of the mean (Student t, n - 1 degrees
    of freedom). With fewer than two values the interval is the mean itself."""
    v = np.asarray(list(values), dtype=np.float64)
    n = v.size
    if n == 0:
        return {"mean": None, "ci95": [None, None], "n": 0}
    m = float(v.mean())
    if n < 2:
        return {"mean": m, "ci95": [m, m], "n": 1}
    from scipy.special import stdtrit
    half = float(stdtrit(n - 1, 0.975)) * float(v.std(ddof=1)) / math.sqrt(n)
    return {"mean": m, "ci95": [m - half, m + half], "n": int(n)}


def reduction(ms_ctl: Sequence[float], ms_locked: Sequence[float]) -> float:
    # 1 - RMS(controlled) / RMS(locked) over equally long test sequences.
    den = math.sqrt(float(np.mean(ms_locked)))
    return 0.0 if den == 0 else 1.0 - math.sqrt(float(np.mean(ms_ctl))) / den


def paired(diffs: Sequence[float]) -> Dict[str, Any]:
    """The mean and 95% interval of paired differences, with the differences; with one
    difference there is no interval (``ci95`` [None, None])."""
    diffs = list(diffs)
    out = ci95(diffs)
    if out["n"] < 2:
        out["ci95"] = [None, None]
    out["per_seed"] = diffs
    return out
