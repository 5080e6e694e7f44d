# SPDX-License-Identifier: MIT
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.cluster import hierarchy as sch
from xcsrr import cluster as xc

METHODS = xc.METHODS
# One place for tolerances: merge heights are compared to SciPy's within these.
RTOL, ATOL = 1e-9, 1e-12
# Thresholds are kept this far (relative) from every merge height.
GAP = 1e-6

# The paper's Table 4, transcribed row by row: row i lists d(i, 10), d(i, 9), ... down to
# d(i, i + 1) (1-based classifier numbers, rounded to 2 decimals).
TABLE4 = {
    1: [1.22, 4.01, 3.11, 4.82, 0.21, 5.3, 0.91, 1.72, 7.34],
    2: [8.56, 3.33, 4.23, 2.52, 7.55, 2.04, 8.25, 9.06],
    3: [0.5, 5.73, 4.83, 6.54, 1.51, 7.02, 0.81],
    4: [0.31, 4.92, 4.02, 5.73, 0.7, 6.21],
    5: [6.52, 1.29, 2.19, 0.48, 5.51],
    6: [1.01, 4.22, 3.32, 5.03],
    7: [6.04, 0.81, 1.71],
    8: [4.33, 0.9],
    9: [5.23],
}


def same_partition(a, b):
    a, b = np.asarray(a), np.asarray(b)
    pairs = set(zip(a.tolist(), b.tolist()))
    return len(pairs) == len(set(a.tolist())) == len(set(b.tolist()))


def with_counts(Z):
    # Weighted Z holds summed weights; SciPy's validators want point counts.
    n = Z.shape[0] + 1
    cnt = np.ones(2 * n - 1)
    out = Z.copy()
    for k, (a, b) in enumerate(Z[:, :2].astype(int)):
        cnt[n + k] = out[k, 3] = cnt[a] + cnt[b]
    return out


def cut_thresholds(heights):
    # Midpoints between distinct merge heights, plus one below and one above all.
    h = np.unique(heights)
    ts = [h[0] * 0.5] if h[0] > 0 else []
    for lo, hi in zip(h[:-1], h[1:]):
        if hi - lo > GAP * max(1.0, hi):
            ts.append(0.5 * (lo + hi))
    ts.append(h[-1] * 1.5 + 1.0)
    return ts


def make_points(seed, n, dim, dup):
    # Continuous random points (no exact ties except duplicates), some rows repeated.
    rng = np.random.default_rng(seed)
    pool = rng.normal(size=(n, dim)) * rng.uniform(0.1, 10.0)
    idx = np.arange(n)
    if dup and n > 1:
        idx = np.where(rng.random(n) < dup, rng.integers(0, max(1, n // 3), n), idx)
    return np.ascontiguousarray(pool[idx])


def check_against_scipy(X, method):
    Zs = sch.linkage(X, method)
    Zo = xc.linkage(X, method)
    assert Zo.shape == Zs.shape
    np.testing.assert_allclose(Zo[:, 2], Zs[:, 2], rtol=RTOL, atol=ATOL)
    # Sizes depend on the order of exact (zero-height) ties; the tree is compared below.
    assert Zo[-1, 3] == X.shape[0]
    np.testing.assert_allclose(sch.cophenet(Zo), sch.cophenet(Zs), rtol=RTOL, atol=ATOL)
    for t in cut_thresholds(Zs[:, 2]):
        ref = sch.fcluster(Zs, t, criterion="distance")
        got = xc.cluster_actions(X, t, method)
        assert same_partition(ref, got), (method, t)


# Golden data: Table 3 actions give Table 4's 45 distances.
def test_table4_distances():
    d = xc.dendrogram_data()["distances"]
    n = 10
    assert d.shape == (45,)
    full = np.zeros((n + 1, n + 1))
    i, j = np.triu_indices(n, 1)
    full[i + 1, j + 1] = d
    checked = 0
    for row, values in TABLE4.items():
        cols = list(range(10, row, -1))
        assert len(cols) == len(values)
        for col, v in zip(cols, values):
            assert abs(full[row, col] - v) <= 0.005 + 1e-12, (row, col)
            checked += 1
    assert checked == 45


# Golden data: Fig. 1's merge order (1-based): 1-6 at 0.21, 4-10 at 0.31, 5-7 at 0.48.
def test_table3_merge_order():
    Z = xc.linkage(xc.TABLE3_ACTIONS, "median")
    first = [(int(a) + 1, int(b) + 1, round(h, 2)) for a, b, h, _ in Z[:3]]
    assert first == [(1, 6, 0.21), (4, 10, 0.31), (5, 7, 0.48)]
    Zs = sch.linkage(xc.TABLE3_ACTIONS.reshape(-1, 1), "median")
    np.testing.assert_allclose(Z, Zs, rtol=RTOL, atol=ATOL)


@pytest.mark.parametrize("method", METHODS)
def test_table3_all_methods(method):
    check_against_scipy(xc.TABLE3_ACTIONS.reshape(-1, 1), method)


@pytest.mark.parametrize("method", METHODS)
@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(1, 250),
    dim=st.integers(1, 4),
    dup=st.sampled_from([0.0, 0.3, 0.8]),
)
def test_property_vs_scipy(method, seed, n, dim, dup):
    X = make_points(seed, n, dim, dup)
    if n == 1:
        assert xc.linkage(X, method).shape == (0, 4)
        assert xc.cluster_actions(X, 1.0, method).tolist() == [0]
        return
    check_against_scipy(X, method)


@pytest.mark.parametrize("method", ["median", "centroid", "single"])
def test_large_grid_path_vs_scipy(method):
    X = make_points(7, 2000, 3, 0.1)
    Zs = sch.linkage(X, method)
    for t in [0.05, 0.2, 0.6]:
        assert same_partition(sch.fcluster(Zs, t, "distance"), xc.cluster_actions(X, t, method))


@pytest.mark.parametrize("method", ["centroid", "average"])
@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 60), dim=st.integers(1, 3))
def test_weights_equal_repeated_points(method, seed, n, dim):
    rng = np.random.default_rng(seed)
    X = rng.random((n, dim))
    w = rng.integers(1, 5, n)
    R = np.repeat(X, w, axis=0)
    first = np.concatenate([[0], np.cumsum(w)[:-1]])
    Zr = sch.linkage(R, method)
    Zw = xc.linkage(X, method, weights=w)
    # Cophenetic distances between originals equal those between their first copies.
    cr = sch.cophenet(Zr)
    m = R.shape[0]
    i, j = np.triu_indices(n, 1)
    a, b = first[i], first[j]
    ref = cr[m * a - a * (a + 1) // 2 + (b - a - 1)]
    np.testing.assert_allclose(sch.cophenet(with_counts(Zw)), ref, rtol=1e-8, atol=1e-12)
    assert Zw[-1, 3] == w.sum()
    for t in cut_thresholds(Zr[:, 2][Zr[:, 2] > 0]):
        got = xc.cluster_actions(X, t, method, weights=w)
        assert same_partition(sch.fcluster(Zr, t, "distance")[first], got)


@pytest.mark.parametrize("method", ["median", "single", "complete"])
def test_weights_ignored(method):
    rng = np.random.default_rng(3)
    X = rng.random((40, 2))
    w = rng.integers(1, 9, 40)
    np.testing.assert_array_equal(xc.linkage(X, method, weights=w), xc.linkage(X, method))
    for t in [0.05, 0.1, 0.3]:
        np.testing.assert_array_equal(
            xc.cluster_actions(X, t, method, weights=w), xc.cluster_actions(X, t, method)
        )


def test_weights_change_centroid():
    X = np.array([0.0, 1.0, 1.6])
    # Unweighted: 0-1 merge at 1.0 ... with weight 3 on point 2 the (1, 2) pair wins.
    assert xc.cluster_actions(X, 0.7, "centroid").tolist() == [0, 1, 1]
    Z = xc.linkage(X, "centroid", weights=[1, 1, 3])
    np.testing.assert_allclose(Z[1, 2], 1.45, rtol=RTOL)  # centroid of (1, 1.6x3) is 1.45
    np.testing.assert_allclose(xc.linkage(X, "centroid")[1, 2], 1.3, rtol=RTOL)


def reference(X, t, method):
    # Naive agglomeration by the documented rule: nearest pair, ties to the smallest
    # (lowest member index of each cluster) pair; the merged cluster keeps the lower one.
    n, dim = X.shape
    members = {i: [i] for i in range(n)}
    center = {i: X[i].astype(float).copy() for i in range(n)}
    size = {i: 1.0 for i in range(n)}
    D = {}

    def pd(a, b):
        if dim == 1:
            return abs(a[0] - b[0])
        s = 0.0
        for k in range(dim):
            s += (a[k] - b[k]) * (a[k] - b[k])
        return math.sqrt(s)

    for i in range(n):
        for j in range(i + 1, n):
            D[i, j] = pd(X[i], X[j])
    while len(members) > 1:
        keys = sorted(members)
        best = None
        for ai, a in enumerate(keys):
            for b in keys[ai + 1:]:
                if method in ("median", "centroid"):
                    d = pd(center[a], center[b])
                else:
                    d = D[a, b]
                if best is None or d < best[0]:
                    best = (d, a, b)
        d, a, b = best
        if d > t:
            break
        f = 0.5 if method == "median" else size[b] / (size[a] + size[b])
        ca, cb = center[a], center[b]
        center[a] = np.clip(ca + (cb - ca) * f, np.minimum(ca, cb), np.maximum(ca, cb))
        for c in keys:
            if c in (a, b):
                continue
            x, y = D[min(a, c), max(a, c)], D[min(b, c), max(b, c)]
            if method == "single":
                v = min(x, y)
            elif method == "complete":
                v = max(x, y)
            else:
                v = (size[a] * x + size[b] * y) / (size[a] + size[b])
            D[min(a, c), max(a, c)] = v
        size[a] += size[b]
        members[a] += members.pop(b)
    labels = np.empty(n, dtype=int)
    for k, (_, m) in enumerate(sorted(members.items())):
        labels[m] = k
    return labels


# Tie rule: tie-heavy integer grids against the naive reference, also on the fast paths.
@pytest.mark.parametrize("method", METHODS)
@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(2, 25),
    dim=st.integers(1, 3),
    t=st.sampled_from([0.0, 0.75, 1.0, 1.2, 1.5, 2.2]),
)
def test_tie_rule_reference(method, seed, n, dim, t):
    X = np.random.default_rng(seed).integers(0, 4, (n, dim)).astype(float)
    got = xc.cluster_actions(X, t, method)
    assert same_partition(reference(X, t, method), got)
    # The 1-D sorted path and the grid path agree on embedded 1-D data.
    X2 = np.hstack([X[:, :1], np.zeros((n, 1))])
    assert same_partition(
        xc.cluster_actions(X[:, :1], t, method), xc.cluster_actions(X2, t, method)
    )


def test_tie_rule_example():
    # Pairs (1, 2) and (2, 3) tie at 1: the pair with the lower indices merges first.
    X = np.array([10.0, 0.0, 1.0, 2.0])
    assert xc.cluster_actions(X, 1.5, "complete").tolist() == [0, 1, 1, 2]
    assert xc.cluster_actions(X, 1.5, "median").tolist() == [0, 1, 1, 1]


def test_labels_first_appearance_and_extremes():
    rng = np.random.default_rng(5)
    X = rng.random((200, 3))
    for method in METHODS:
        lab = xc.cluster_actions(X, 0.15, method)
        seen = []
        for v in lab.tolist():
            if v not in seen:
                seen.append(v)
        assert seen == list(range(len(seen)))
        assert xc.cluster_actions(X, math.inf, method).tolist() == [0] * 200
    D = np.array([[0.2, 0.3], [0.5, 0.5], [0.2, 0.3], [0.5, 0.5], [0.9, 0.1]])
    for method in METHODS:
        assert xc.cluster_actions(D, 0.0, method).tolist() == [0, 1, 0, 1, 2]


def test_one_dimensional_input_is_a_column():
    x = np.random.default_rng(2).random(30)
    for method in METHODS:
        np.testing.assert_array_equal(xc.linkage(x, method), xc.linkage(x[:, None], method))
        np.testing.assert_array_equal(
            xc.cluster_actions(x, 0.05, method), xc.cluster_actions(x[:, None], 0.05, method)
        )


@pytest.mark.parametrize(
    "points, match",
    [
        (np.array([[0.0, np.nan], [1.0, 1.0]]), "NaN"),
        (np.array([[0.0, np.inf], [1.0, 1.0]]), "inf"),
        (np.zeros((0, 2)), "empty"),
        (np.zeros((3, 0)), "zero columns"),
        (np.zeros((2, 2, 2)), "shape"),
        (np.array([["a"], ["b"]]), "numeric"),
    ],
)
def test_bad_points(points, match):
    with pytest.raises(ValueError, match=match):
        xc.cluster_actions(points, 0.1)
    with pytest.raises(ValueError, match=match):
        xc.linkage(points)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"threshold": -0.1}, "threshold must be >= 0"),
        ({"threshold": float("nan")}, "threshold is NaN"),
        ({"threshold": 0.1, "method": "ward"}, "unknown method"),
        ({"threshold": 0.1, "weights": [1, 2]}, "weights must have shape"),
        ({"threshold": 0.1, "weights": [1, 0, 1]}, "weights must be > 0"),
        ({"threshold": 0.1, "weights": [1, -1, 1]}, "weights must be > 0"),
        ({"threshold": 0.1, "weights": [1, np.nan, 1]}, "NaN or inf"),
        ({"threshold": 0.1, "weights": [[1, 1, 1]]}, "weights must have shape"),
    ],
)
def test_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        xc.cluster_actions(np.zeros((3, 2)), **kwargs)


@pytest.mark.parametrize("threshold", ["x", "0.1", True, None])
def test_threshold_must_be_a_real_number(threshold):
    with pytest.raises(TypeError, match="threshold must be a real number"):
        xc.cluster_actions(np.zeros((3, 2)), threshold)


def test_adaptive_threshold_rule():
    rng = np.random.default_rng(11)
    X = rng.normal(0.5, 0.2, (60, 3))
    w = rng.integers(1, 4, 60).astype(float)
    mean = (w[:, None] * X).sum(0) / w.sum()
    sigma = math.sqrt(((w[:, None] * (X - mean) ** 2).sum(0) / w.sum()).mean())
    expect = 1.3 * sigma * w.sum() ** (-1 / 7)
    got = xc.adaptive_threshold(X, base=0.1, k=1.3, weights=w)
    assert got == pytest.approx(expect, rel=1e-12)
    # Repeating points equals weighting them.
    R = np.repeat(X, w.astype(int), axis=0)
    assert xc.adaptive_threshold(R, 0.1, 1.3) == pytest.approx(got, rel=1e-12)
    # Clamped to [base / 4, 4 base]; base itself for a single action.
    assert xc.adaptive_threshold(np.full((10, 2), 0.3), 0.1) == pytest.approx(0.025)
    assert xc.adaptive_threshold(X * 100, 0.1) == pytest.approx(0.4)
    assert xc.adaptive_threshold(X[:1], 0.1) == 0.1


def test_threshold_profile_table3():
    ts = np.array([0.0, 0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 100.0])
    prof = xc.threshold_profile(xc.TABLE3_ACTIONS, ts)
    assert prof["n_sets"][0] == 10 and prof["n_sets"][-1] == 1
    assert np.all(np.diff(prof["n_sets"]) <= 0)
    assert prof["mean_spread"][0] == 0.0
    # At 0.25 only 1-6 (0.21) is merged: one set of two at spread 0.105.
    assert prof["n_sets"][2] == 9
    assert prof["max_spread"][2] == pytest.approx(0.105)
    np.testing.assert_allclose(prof["mean_size"] * prof["n_sets"], 10.0)
    assert prof["max_spread"][-1] == pytest.approx(xc.TABLE3_ACTIONS.std())
    for t, k in zip(ts, prof["n_sets"]):
        Zs = sch.linkage(xc.TABLE3_ACTIONS.reshape(-1, 1), "median")
        assert k == len(set(sch.fcluster(Zs, t, "distance")))


def test_duplicates_collapse_exactly():
    # Many exact duplicates (as GA children copy actions): same partition as SciPy.
    from scipy.cluster.hierarchy import fcluster
    from scipy.cluster.hierarchy import linkage as sp_linkage
    rng = np.random.default_rng(12)
    base = rng.uniform(size=(30, 3))
    pts = base[rng.integers(0, 30, size=200)]
    for method in ("median", "centroid", "complete", "average", "single"):
        labels = xc.cluster_actions(pts, 0.23, method=method)
        ref = fcluster(sp_linkage(pts, method=method), 0.23, criterion="distance")
        pairs = labels[:, None] == labels[None, :]
        ref_pairs = ref[:, None] == ref[None, :]
        assert np.array_equal(pairs, ref_pairs), method


def test_merged_center_reaching_another_component():
    # A and B (0.95 t apart) merge; their midpoint lies 0.9 t from C, which is farther
    # than t from both: the single-linkage components at t are not closed under median
    # merges, and the component-wise path must notice it and fall back.
    from scipy.cluster.hierarchy import fcluster
    from scipy.cluster.hierarchy import linkage as sp_linkage
    t = 0.1
    pts = np.array([[-0.475 * t, 0.0, 0.0], [0.475 * t, 0.0, 0.0], [0.0, 0.9 * t, 0.0],
                    [0.8, 0.8, 0.8], [0.8, 0.8 + 0.5 * t, 0.8], [0.3, 0.9, 0.1]]) + 0.5
    labels = xc.cluster_actions(pts, t, method="median")
    ref = fcluster(sp_linkage(pts, method="median"), t, criterion="distance")
    assert np.array_equal(labels[:, None] == labels[None, :], ref[:, None] == ref[None, :])
    assert labels[0] == labels[1] == labels[2] and labels[3] == labels[4] != labels[0]
    # Clumps of similar actions (the agent's match sets), against SciPy.
    rng = np.random.default_rng(4)
    for method in ("median", "centroid"):
        for _ in range(20):
            c = rng.uniform(size=(6, 3))
            p = c[rng.integers(0, 6, 80)] + rng.normal(0, 0.03, (80, 3))
            lab = xc.cluster_actions(p, t, method=method)
            ref = fcluster(sp_linkage(p, method=method), t, criterion="distance")
            assert np.array_equal(lab[:, None] == lab[None, :], ref[:, None] == ref[None, :])


@pytest.mark.parametrize("n", [12, 40, 150, 380, 600])
@pytest.mark.parametrize("method", ["median", "centroid"])
def test_clumped_sets_every_path_vs_scipy(method, n):
    # Match-set-like clumps with exact duplicates, at sizes that take the direct dense
    # path, the sorted sweep with its pair and component runs, and the hash grid.
    from scipy.cluster.hierarchy import fcluster
    from scipy.cluster.hierarchy import linkage as sp_linkage
    rng = np.random.default_rng(n)
    for trial in range(6):
        c = rng.uniform(size=(max(2, n // 12), 3))
        p = c[rng.integers(0, len(c), n)] + rng.normal(0, 0.02 + 0.01 * trial, (n, 3))
        p[rng.random(n) < 0.3] = p[0]
        w = rng.integers(1, 4, n).astype(float)
        for t in (0.05, 0.1, 0.2):
            lab = xc.cluster_actions(p, t, method=method, weights=w)
            if method == "centroid":
                # SciPy has no weights: repeat each point by its weight.
                rep = np.repeat(np.arange(n), w.astype(int))
                ref = fcluster(sp_linkage(p[rep], method=method), t, criterion="distance")
                first = np.searchsorted(rep, np.arange(n))
                ref = ref[first]
            else:
                ref = fcluster(sp_linkage(p, method=method), t, criterion="distance")
            assert same_partition(lab, ref), (method, n, trial, t)


def test_clash_chains_regroup():
    # A and B merge (0.95 t); their midpoint reaches C (0.9 t); the midpoint of that
    # reaches D (0.97 t): two rounds of regrouping, each joining a component that lies
    # farther than t from everything the previous group held. Far clumps ride along.
    from scipy.cluster.hierarchy import fcluster
    from scipy.cluster.hierarchy import linkage as sp_linkage
    t = 0.1
    chain = np.array([[-0.475, 0.0, 0.0], [0.475, 0.0, 0.0], [0.0, 0.9, 0.0],
                      [0.0, 0.45, 0.97]]) * t + 0.3
    rng = np.random.default_rng(5)
    far = rng.uniform(0.6, 1.0, size=(40, 3))
    for pts in (np.vstack([chain, far]), np.vstack([far, chain])):
        labels = xc.cluster_actions(pts, t, method="median")
        ref = fcluster(sp_linkage(pts, method="median"), t, criterion="distance")
        assert same_partition(labels, ref)
        at = [i for i in range(len(pts)) if np.allclose(pts[i], chain[0])][0]
        assert len(set(labels[at:at + 4])) == 1
        # Below 0.95 t, A and B never merge, so nothing of the chain does.
        labels3 = xc.cluster_actions(pts, 0.93 * t, method="median")
        ref3 = fcluster(sp_linkage(pts, method="median"), 0.93 * t, criterion="distance")
        assert same_partition(labels3, ref3)
        assert len(set(labels3[at:at + 4])) == 4



@pytest.mark.parametrize("method", ["median", "centroid"])
@pytest.mark.parametrize("dim", [2, 3, 4])
def test_large_component_beside_small_ones_vs_scipy(method, dim):
    # One chained clump of ~150 points (more than the dense path takes, less than 3/4 of
    # the set: it runs on the grid by itself) among a few hundred points in small clumps;
    # array cells of the grid, and spreads so wide against t that cells are hashed and the
    # sweep order falls back to a full sort.
    from scipy.cluster.hierarchy import fcluster
    from scipy.cluster.hierarchy import linkage as sp_linkage
    rng = np.random.default_rng(dim)
    for scale, n_small in ((1.0, 300), (1.0, 120), (500.0, 60), (500.0, 300)):
        big = 0.3 + np.cumsum(rng.normal(0.0, 0.02, (150, dim)), axis=0) * 0.5
        centres = rng.uniform(0.0, scale, (n_small // 3, dim))
        small = centres[rng.integers(0, len(centres), n_small)] + rng.normal(
            0.0, 0.01, (n_small, dim))
        p = np.vstack([small[: n_small // 2], big, small[n_small // 2:]])
        p[rng.random(len(p)) < 0.1] = p[3]
        n = len(p)
        w = rng.integers(1, 4, n).astype(float)
        for t in (0.05, 0.1):
            lab = xc.cluster_actions(p, t, method=method, weights=w)
            if method == "centroid":
                rep = np.repeat(np.arange(n), w.astype(int))
                ref = fcluster(sp_linkage(p[rep], method=method), t, criterion="distance")
                ref = ref[np.searchsorted(rep, np.arange(n))]
            else:
                ref = fcluster(sp_linkage(p, method=method), t, criterion="distance")
            assert same_partition(lab, ref), (method, dim, scale, n_small, t)


# ---- extreme magnitudes ----------------------------------------------------------------

@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("mag", [1e150, 1e151, 1e152])
@pytest.mark.parametrize("n, dim", [(12, 2), (60, 3), (450, 2)])
def test_huge_points_vs_scipy(method, mag, n, dim):
    # Squared distances up to ~1e308: SciPy's pdist stays finite, so SciPy is well-defined.
    X = make_points(int(math.log10(mag)) + n + dim, n, dim, 0.2) * mag
    assert np.isfinite(sch.distance.pdist(X)).all()
    try:
        Zs = sch.linkage(X, method)
    except ValueError:  # SciPy's update of squared distances overflowed: not well-defined
        assert method in ("median", "centroid") and mag > 1e150
        return
    check_against_scipy(X, method)
    for t in (float(np.finfo(float).max), math.inf):
        assert same_partition(sch.fcluster(Zs, t, criterion="distance"),
                              xc.cluster_actions(X, t, method))


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("mag", [1e200, 1e300, 1e308])
@pytest.mark.parametrize("n", [12, 60, 200])
def test_huge_points_on_a_line_scale_exactly(method, mag, n):
    # On a line distances are differences, exact up to DBL_MAX: a power-of-two scale of the
    # points and the threshold gives SciPy's partition and heights of the unscaled set.
    X = make_points(n, n, 1, 0.2)
    X = X / 2.0 ** math.ceil(math.log2(np.abs(X).max()))  # exact, |X| <= 1
    scale = 2.0 ** (math.floor(math.log2(mag)) - 1)  # differences stay <= DBL_MAX
    Y = X * scale
    Zs = sch.linkage(X, method)
    np.testing.assert_allclose(xc.linkage(Y, method)[:, 2], Zs[:, 2] * scale, rtol=RTOL)
    ts = cut_thresholds(Zs[:, 2])
    for t in ts[:: max(1, len(ts) // 20)] + [ts[-1], math.inf]:
        ref = sch.fcluster(Zs, t, criterion="distance")
        with np.errstate(over="ignore"):  # a threshold above DBL_MAX is inf
            ts = np.float64(t) * scale
        assert same_partition(ref, xc.cluster_actions(Y, float(ts), method)), (method, t)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("n", [6, 40, 450])
def test_points_at_infinite_distance_merge_only_under_an_infinite_threshold(method, n):
    # Near +-DBL_MAX in 2-D every squared distance between distinct points overflows (SciPy's
    # pdist says inf): only duplicates join under a finite threshold, all under inf.
    rng = np.random.default_rng(n)
    big = np.finfo(float).max
    X = rng.choice([-big, -1e308, 1e308, big], size=(n, 2))
    X[1::3] = X[::3][: len(X[1::3])]  # duplicates
    d = sch.distance.pdist(X)
    assert set(np.unique(d).tolist()) <= {0.0, math.inf}
    for t in (1e300, big):
        got = xc.cluster_actions(X, t, method)
        _, first = np.unique(X, axis=0, return_inverse=True)
        assert same_partition(got, first.ravel())
    assert (xc.cluster_actions(X, math.inf, method) == 0).all()
    Z = xc.linkage(X, method)
    assert Z[-1, 3] == n and np.isfinite(Z[:, 2]).sum() == n - len(np.unique(X, axis=0))
