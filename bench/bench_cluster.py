# SPDX-License-Identifier: MIT
"""Clustering benchmark: xcsrr threshold cuts against SciPy, printed as JSON.

Run: PYTHONPATH=python XCSRR_CORE_DIR=<build dir> python bench/bench_cluster.py [--quick]
     [--bench PATH]

The per-call figures time the C++ cut alone in the standalone binary (``xcsrr_bench --cut``,
one reused workspace, as in the agent's step); ``--bench`` names it, else it is looked up in
XCSRR_CORE_DIR, next to the installed package (xcsrr/bin) and on PATH.
"""

import argparse
import json
import os
import pathlib
import platform
import shutil
import subprocess
import tempfile
import time

import numpy as np
import scipy
import xcsrr
from scipy.cluster import hierarchy as sch
from xcsrr import cluster as xc


def timeit(f, min_time=0.2, max_reps=10000):
    # Warm up once, then repeat until min_time has passed; seconds per call (best of 3).
    f()
    best = float("inf")
    for _ in range(3):
        reps, t0 = 0, time.perf_counter()
        while True:
            f()
            reps += 1
            dt = time.perf_counter() - t0
            if dt >= min_time / 3 or reps >= max_reps:
                break
        best = min(best, dt / reps)
    return best


def headline(rng):
    # A 500 x 3 threshold cut: public function vs scipy linkage + fcluster.
    X = rng.random((500, 3))
    out = {}
    for method in xc.METHODS:
        t_x = timeit(lambda m=method: xc.cluster_actions(X, 0.1, m))
        t_s = timeit(lambda m=method: sch.fcluster(sch.linkage(X, m), 0.1, "distance"))
        out[method] = {"xcsrr_us": t_x * 1e6, "scipy_us": t_s * 1e6, "speedup": t_s / t_x}
    return out


def find_bench(path=None):
    # The standalone benchmark binary: --bench, the build directory, the package, PATH.
    if path:
        return path
    places = [pathlib.Path(os.environ["XCSRR_CORE_DIR"]) / "xcsrr_bench"] \
        if os.environ.get("XCSRR_CORE_DIR") else []
    places.append(pathlib.Path(xcsrr.__file__).parent / "bin" / "xcsrr_bench")
    for p in places:
        if p.is_file() and os.access(p, os.X_OK):
            return str(p)
    found = shutil.which("xcsrr_bench")
    if not found:
        raise SystemExit("xcsrr_bench not found: build it (XCSRR_BENCH=ON) or pass --bench")
    return found


def cut_in_binary(bench, X, threshold, method, repeats):
    # Microseconds per cut and the number of clusters, timed inside xcsrr_bench --cut.
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "points.f64")
        np.ascontiguousarray(X, dtype="<f8").tofile(path)
        out = subprocess.run([bench, "--cut", path, str(X.shape[1]), repr(float(threshold)),
                              method, str(repeats)], check=True, capture_output=True,
                             text=True).stdout
    res = json.loads(out)
    return res["cut_us"], res["clusters"]


def per_call(rng, sizes, dims, threshold, bench):
    # The agent's path: one Clusterer reused (no allocation), median linkage; the public
    # call's overhead (array checks and conversion, a fresh workspace) is given apart.
    rows = []
    for dim in dims:
        for n in sizes:
            X = rng.random((n, dim))
            reps = max(1, int(2e5 / (n * max(1.0, np.log2(n)))))
            t_x, k = cut_in_binary(bench, X, threshold, "median", reps)
            t_p = timeit(lambda X=X: xc.cluster_actions(X, threshold, "median"),
                         min_time=0.1, max_reps=reps)
            t_s = timeit(lambda X=X: sch.fcluster(sch.linkage(X, "median"), threshold, "distance"),
                         min_time=0.1, max_reps=50 if n <= 1000 else 2)
            rows.append({"n": n, "dim": dim, "clusters": int(k), "xcsrr_us": t_x,
                         "public_call_us": t_p * 1e6, "overhead_us": t_p * 1e6 - t_x,
                         "scipy_us": t_s * 1e6, "speedup": t_s * 1e6 / t_x})
    return rows


def ari(a, b):
    # Adjusted Rand index of two labelings.
    a = np.unique(a, return_inverse=True)[1]
    b = np.unique(b, return_inverse=True)[1]
    c = np.zeros((a.max() + 1, b.max() + 1))
    np.add.at(c, (a, b), 1)
    comb = lambda x: (x * (x - 1) / 2).sum()
    n = len(a)
    s, sa, sb = comb(c), comb(c.sum(1)), comb(c.sum(0))
    e = sa * sb / (n * (n - 1) / 2)
    m = 0.5 * (sa + sb)
    return 1.0 if m == e else (s - e) / (m - e)


def adaptive_study(rng, trials):
    # Synthetic match sets: K advocated actions in [0, 1]^dim, each a Gaussian cloud of
    # spread s; how well does a cut recover the K groups (ARI) and how many sets?
    rules = {"fixed_0.05": ("f", 0.05), "fixed_0.1": ("f", 0.1), "fixed_0.2": ("f", 0.2),
             "adaptive_k0.5": ("a", 0.5), "adaptive_k1": ("a", 1.0), "adaptive_k2": ("a", 2.0)}
    out = {}
    for scen, (dim, n, s) in {"1d_tight": (1, 60, 0.01), "1d_loose": (1, 60, 0.04),
                              "3d_tight": (3, 60, 0.01), "3d_loose": (3, 60, 0.04),
                              "3d_large": (3, 400, 0.03)}.items():
        res = {r: {"ari": [], "sets_over_K": []} for r in rules}
        for _ in range(trials):
            # K well-separated centres (8 s apart), drawn by rejection.
            K = int(rng.integers(2, 7 if dim > 1 else 4))
            centres = rng.random((K, dim))
            while np.min([np.linalg.norm(a - b) for i, a in enumerate(centres)
                          for b in centres[i + 1:]]) < 8 * s:
                centres = rng.random((K, dim))
            truth = rng.integers(0, K, n)
            X = np.clip(centres[truth] + rng.normal(0, s, (n, dim)), 0, 1)
            for r, (kind, v) in rules.items():
                t = v if kind == "f" else xc.adaptive_threshold(X, 0.1, v)
                lab = xc.cluster_actions(X, t, "median")
                res[r]["ari"].append(ari(truth, lab))
                res[r]["sets_over_K"].append((lab.max() + 1) / K)
        out[scen] = {r: {k: float(np.mean(v)) for k, v in d.items()} for r, d in res.items()}
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--bench", default=None, help="path of the xcsrr_bench binary")
    args = ap.parse_args()
    bench = find_bench(args.bench)
    rng = np.random.default_rng(12345)
    sizes = [10, 30, 100, 300, 1000] if args.quick else [10, 30, 100, 300, 1000, 3000, 5000]
    result = {
        "machine": platform.processor() or platform.machine(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "threshold_cut_500x3_t0.1": headline(rng),
        "per_call_median_t0.1": per_call(rng, sizes, [1, 3], 0.1, bench),
        "adaptive_vs_fixed": adaptive_study(rng, 20 if args.quick else 100),
    }
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
