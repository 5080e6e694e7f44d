# SPDX-License-Identifier: MIT
"""Statistics of ``xcsrr reproduce``: the mean and 95% t interval, the RMS reduction
against the locked baseline, paired differences, and the two-level bootstrap (training
seeds x sequences) of the reductions and their paired differences."""

from __future__ import annotations

import math
from typing import Any, Dict, Iterable, Optional, Sequence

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


from .protocol import BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED  # noqa: E402


def _pooled_reduction(ms: np.ndarray, locked: np.ndarray, v: np.ndarray,
                      w: np.ndarray) -> np.ndarray:
    # Per resample b: the seed-weighted mean (v: (B, S)) of each seed's reduction pooled
    # over the sequence-weighted test (w: (B, Q)); ms (S, Q), locked (Q,).
    num = w @ ms.T                               # (B, S): weighted mean squares
    den = (w @ locked)[:, None]                  # (B, 1)
    red = 1.0 - np.sqrt(num / np.where(den > 0, den, np.nan))
    red = np.where(den > 0, red, 0.0)
    return (v * red).sum(1) / v.sum(1)


def _resamples(n_seeds: int, n_seq: int, resamples: int, seed: int):
    rng = np.random.default_rng(seed)
    v = rng.multinomial(n_seeds, np.full(n_seeds, 1.0 / n_seeds), size=resamples)
    w = rng.multinomial(n_seq, np.full(n_seq, 1.0 / n_seq), size=resamples)
    return v.astype(np.float64), w.astype(np.float64)


def _percentile(x: np.ndarray) -> list:
    lo, hi = np.percentile(x, [2.5, 97.5])
    return [float(lo), float(hi)]


def reduction_stats(ms: Any, locked: Sequence[float], resamples: int = BOOTSTRAP_RESAMPLES,
                    seed: int = BOOTSTRAP_SEED) -> Dict[str, Any]:
    """The reduction of a controller on a set of equally long sequences with an interval
    over both sources of noise: ms (S, Q), the mean squares of S training seeds (1 for a
    controller that does not learn) on Q sequences; locked (Q,), the locked baseline's.

    ``mean``: the mean over seeds of each seed's reduction pooled over the sequences;
    ``ci95``: the 2.5 and 97.5 percentiles of that statistic under a two-level bootstrap
    (seeds and sequences resampled with replacement, independently; ``resamples``
    draws); ``per_seed``: each seed's pooled reduction; ``per_sequence``: each sequence's
    reduction (mean over seeds). With S Q < 2 the interval is the mean itself."""
    ms = np.atleast_2d(np.asarray(ms, dtype=np.float64))
    lk = np.asarray(locked, dtype=np.float64)
    s, q = ms.shape
    if q != lk.size or s == 0 or q == 0:
        raise ValueError("ms must be (seeds, sequences) with one locked value per sequence")
    per_seed = [reduction(row, lk) for row in ms]
    per_seq = [float(np.mean([reduction([ms[i, j]], [lk[j]]) for i in range(s)]))
               for j in range(q)]
    m = float(np.mean(per_seed))
    ci = [m, m]
    if s * q >= 2:
        v, w = _resamples(s, q, resamples, seed)
        ci = _percentile(_pooled_reduction(ms, lk, v, w))
    return {"mean": m, "ci95": ci, "n": int(s), "sequences": int(q), "per_seed": per_seed,
            "per_sequence": per_seq,
            "over": "training seeds x sequences" if s > 1 else "sequences",
            "interval": "two-level bootstrap" if s > 1 else "bootstrap over sequences"}


def paired_reduction(ms_a: Any, ms_b: Any, locked: Sequence[float],
                     resamples: int = BOOTSTRAP_RESAMPLES, seed: int = BOOTSTRAP_SEED
                     ) -> Dict[str, Any]:
    """The paired difference of two controllers' reductions (``reduction_stats``' mean
    of a less that of b) with its interval over seed x sequence pairs: the same
    resamples of the sequences for both, and of the training seeds for both when both
    learn (seed i of each trained on the same training sequence; a controller that does
    not learn has one row). ``verdict`` as ``verdict_of``."""
    a = np.atleast_2d(np.asarray(ms_a, dtype=np.float64))
    b = np.atleast_2d(np.asarray(ms_b, dtype=np.float64))
    lk = np.asarray(locked, dtype=np.float64)
    if a.shape[0] > 1 and b.shape[0] > 1:
        k = min(a.shape[0], b.shape[0])   # the seeds both finished
        a, b = a[:k], b[:k]
    s, q = max(a.shape[0], b.shape[0]), lk.size
    ra = float(np.mean([reduction(row, lk) for row in a]))
    rb = float(np.mean([reduction(row, lk) for row in b]))
    d = ra - rb
    per_seq = [float(np.mean([reduction([x[j]], [lk[j]]) for x in a])
                     - np.mean([reduction([x[j]], [lk[j]]) for x in b])) for j in range(q)]
    out: Dict[str, Any] = {"mean": d, "ci95": [None, None], "n": int(s * q), "seeds": int(s),
                           "sequences": int(q), "per_sequence": per_seq,
                           "over": "seed x sequence pairs" if s > 1 else "sequences"}
    if s * q >= 2:
        v, w = _resamples(s, q, resamples, seed)
        va = v[:, :a.shape[0]] if a.shape[0] > 1 else np.ones((len(v), 1))
        vb = v[:, :b.shape[0]] if b.shape[0] > 1 else np.ones((len(v), 1))
        out["ci95"] = _percentile(_pooled_reduction(a, lk, va, w)
                                  - _pooled_reduction(b, lk, vb, w))
    out["verdict"] = verdict_of(out)
    return out


def verdict_of(d: Optional[Dict[str, Any]]) -> Optional[str]:
    """"better" (the 95% interval of a - b above 0), "worse" (below 0), "tie" (it
    includes 0), or None (no difference, or no interval)."""
    if not d or d.get("n", 0) < 2 or d["ci95"][0] is None:
        return None
    lo, hi = d["ci95"]
    return "better" if lo > 0 else "worse" if hi < 0 else "tie"
