# SPDX-License-Identifier: MIT
"""Agglomerative clustering of actions: SciPy-compatible linkage and threshold cuts."""

from __future__ import annotations

import numpy as np

from . import _check, _core

METHODS = ("median", "centroid", "single", "complete", "average")

# The paper's Table 3: then-parts (1-D actions) of ten matched classifiers.
TABLE3_ACTIONS = np.array([2.01, 9.35, 0.29, 1.10, 7.31, 1.80, 6.83, 5.12, 6.02, 0.79])


def _points(points) -> np.ndarray:
    a = np.asarray(points)
    if a.dtype == object or not (
        np.issubdtype(a.dtype, np.floating) or np.issubdtype(a.dtype, np.integer)
        or a.dtype == np.bool_
    ):
        raise ValueError(f"points must be numeric, got dtype {a.dtype}")
    if a.ndim == 1:
        a = a.reshape(-1, 1)
    if a.ndim != 2:
        raise ValueError(f"points must be 1-D (n,) or 2-D (n, dim), got shape {a.shape}")
    if a.shape[0] == 0:
        raise ValueError("points is empty (no rows)")
    if a.shape[1] == 0:
        raise ValueError("points has zero columns (dim must be >= 1)")
    a = np.ascontiguousarray(a, dtype=np.float64)
    if np.isnan(a).any():
        raise ValueError("points contains NaN")
    if not np.isfinite(a).all():
        raise ValueError("points contains inf")
    return a


def _method(method) -> str:
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r} (expected one of {', '.join(METHODS)})")
    return method


def _weights(weights, n: int):
    if weights is None:
        return None
    w = np.asarray(weights)
    if w.dtype == object or not (
        np.issubdtype(w.dtype, np.floating) or np.issubdtype(w.dtype, np.integer)
    ):
        raise ValueError(f"weights must be numeric, got dtype {w.dtype}")
    if w.ndim != 1 or w.shape[0] != n:
        raise ValueError(f"weights must have shape ({n},), got {w.shape}")
    w = np.ascontiguousarray(w, dtype=np.float64)
    if not np.isfinite(w).all():
        raise ValueError("weights contains NaN or inf")
    if (w <= 0).any():
        raise ValueError("weights must be > 0")
    return w


def _threshold(threshold) -> float:
    t = _check.real(threshold, "threshold")
    if np.isnan(t):
        raise ValueError("threshold is NaN")
    if t < 0:
        raise ValueError(f"threshold must be >= 0, got {t}")
    return t


def linkage(points, method: str = "median", weights=None) -> np.ndarray:
    """Hierarchical agglomerative clustering in SciPy's linkage format.

    Parameters
    ----------
    points : array_like, shape (n, dim) or (n,)
        Observations (Euclidean). A 1-D array is read as n one-dimensional points.
    method : {"median", "centroid", "single", "complete", "average"}
        "median" (WPGMC) is the paper's rule: the two nearest points become one point
        at their mean.
    weights : array_like, shape (n,), optional
        Multiplicities (> 0). Centroid and average count a point as that many copies;
        median, single and complete ignore them.

    Returns
    -------
    Z : ndarray, shape (n - 1, 4), float64
        Rows [id_a, id_b, distance, size] as returned by
        ``scipy.cluster.hierarchy.linkage``; ids < n are points, n + k the cluster of
        row k. Size is the summed weight for weighted centroid/average. Rows are in
        merge order (median/centroid may show inversions, as in SciPy).
    """
    a = _points(points)
    try:
        return _core.linkage(a, _method(method), _weights(weights, a.shape[0]))
    except MemoryError:
        n = a.shape[0]
        raise MemoryError(f"{method} linkage of {n} points in {a.shape[1]} dimension"
                          f"{'s' * (a.shape[1] != 1)} ran out of memory (their "
                          f"n(n-1)/2 pairwise distances alone take "
                          f"{4 * n * (n - 1) / 2**30:.3g} GiB)") from None


def cluster_actions(points, threshold: float, method: str = "median", weights=None) -> np.ndarray:
    """Flat clusters: the partition of ``fcluster(Z, threshold, criterion="distance")``.

    Agglomerates until the nearest pair of clusters is farther than ``threshold``; two
    points share a cluster iff they are joined at a height <= threshold. Exact ties are
    merged lowest member indices first (see docs/clustering.md).

    Parameters
    ----------
    points : array_like, shape (n, dim) or (n,)
        Actions (a 1-D array is n one-dimensional actions).
    threshold : float
        Cut height, >= 0 (``inf`` gives one cluster).
    method : str
        As in :func:`linkage`.
    weights : array_like, shape (n,), optional
        Numerosities, as in :func:`linkage`.

    Returns
    -------
    labels : ndarray of int, shape (n,)
        Cluster labels 0..k-1, numbered by first appearance.
    """
    a = _points(points)
    t = _threshold(threshold)
    return _core.cluster_actions(a, t, _method(method), _weights(weights, a.shape[0]))


def adaptive_threshold(points, base: float, k: float = 1.0, weights=None) -> float:
    """The adaptive clustering threshold for one match set.

    ``k * sigma * N ** (-1 / (dim + 4))`` clamped to ``[base / 4, 4 * base]``, where
    sigma is the (weighted) RMS over dimensions of the actions' standard deviation and N
    the summed weight (number of micro-classifiers): Scott's bandwidth rule. Returns
    ``base`` for fewer than two actions.
    """
    a = _points(points)
    b = _threshold(base)
    kk = _threshold(k)
    if not np.isfinite(kk):
        raise ValueError(f"k must be finite, got {kk}")
    return float(_core.adaptive_threshold(a, b, kk, _weights(weights, a.shape[0])))


def _spread(a: np.ndarray, labels: np.ndarray, w: np.ndarray, k: int):
    # Weighted RMS distance of each cluster's points to its weighted mean.
    tot = np.bincount(labels, weights=w, minlength=k)
    means = np.stack([np.bincount(labels, weights=w * a[:, j], minlength=k)
                      for j in range(a.shape[1])], axis=1) / tot[:, None]
    sq = ((a - means[labels]) ** 2).sum(axis=1)
    return np.sqrt(np.bincount(labels, weights=w * sq, minlength=k) / tot), tot


def threshold_profile(points, thresholds, method: str = "median", weights=None) -> dict:
    """Action-set structure versus threshold (data for the paper's Fig. 2).

    For each threshold: the number of action sets, the mean and largest size of a set
    (summed weight), and the within-set spread (weighted RMS distance of the actions to
    their set's mean), averaged over sets weighted by size and at its maximum.

    Returns
    -------
    dict of ndarrays, each of len(thresholds): "threshold", "n_sets", "mean_size",
    "max_size", "mean_spread", "max_spread".
    """
    a = _points(points)
    n = a.shape[0]
    w = _weights(weights, n)
    ww = np.ones(n) if w is None else w
    ts = np.asarray(thresholds, dtype=np.float64).reshape(-1)
    out = {key: np.empty(ts.shape[0]) for key in
           ("n_sets", "mean_size", "max_size", "mean_spread", "max_spread")}
    for i, t in enumerate(ts):
        labels = _core.cluster_actions(a, _threshold(t), _method(method), w)
        k = int(labels.max()) + 1
        spread, tot = _spread(a, labels, ww, k)
        out["n_sets"][i] = k
        out["mean_size"][i] = tot.mean()
        out["max_size"][i] = tot.max()
        out["mean_spread"][i] = float((spread * tot).sum() / tot.sum())
        out["max_spread"][i] = spread.max()
    out["n_sets"] = out["n_sets"].astype(np.int64)
    out["threshold"] = ts
    return out


def dendrogram_data(points=None, method: str = "median") -> dict:
    """Data for the paper's Fig. 1: the dendrogram of Table 3's actions (by default).

    Returns a dict with "Z" (SciPy linkage matrix, usable with
    ``scipy.cluster.hierarchy.dendrogram``), "labels" (classifier numbers 1..n),
    "points" and "distances" (the condensed pairwise distances, Table 4's 45 values
    for Table 3).
    """
    a = _points(TABLE3_ACTIONS if points is None else points)
    n = a.shape[0]
    i, j = np.triu_indices(n, 1)
    dist = np.sqrt(((a[i] - a[j]) ** 2).sum(axis=1))
    return {"Z": linkage(a, method), "labels": np.arange(1, n + 1), "points": a,
            "distances": dist}
