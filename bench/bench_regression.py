# SPDX-License-Identifier: MIT
"""Supervised regression: xcsrr's regressor against xcsf 1.5.0 and scikit-learn, side by
side, printed as JSON.

Run: OMP_NUM_THREADS=1 python bench/bench_regression.py [--seeds 0 1 2 3 4] [--quick]
[--held-out] [--noise-share]
(xcsf and scikit-learn: ``pip install '.[bench]'``; ``--no-xcsf`` runs without xcsf)

Problems (5000 train / 2000 test, noise 0): Friedman #1 with 10 inputs (5 irrelevant),
with 15 (10 irrelevant), and sin(3x) cos(2y) on [-1, 1]^2, the learning suite's.
``--held-out`` runs five problems that no choice of a default has seen: Friedman #2 and
#3 (4 inputs on ranges of 0-100 to 0-1700), Ackley's function on [-2, 2]^2, a random
linear map of 8 inputs with noise 0.05, a map of 3 inputs with two steps, and
scikit-learn's diabetes data (442 rows of a noisy target: 300 train, 142 test). Inputs are
min-max scaled to [0, 1] for xcsf (its conditions live there) and the target min-max
scaled on the training data for both classifier systems. xcsf runs its README's
regression settings (pop 500, 20k trials, e0 1e-4 on the squared error, alpha 1,
hyperrectangle_csr conditions, rls_linear predictions, one thread); xcsrr
``XCSRRRegressor()`` with its defaults (40k trials, a fifth of the rows held out for the
rules' errors where the data carry noise, N 1000; ``--trials`` sets both learners'
trials). Every learner's fit is timed
in process CPU seconds, one after the other in the same process, per seed.
"""

import argparse
import json
import os
import platform
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
from sklearn.datasets import load_diabetes, make_friedman1, make_friedman2, make_friedman3
from sklearn.ensemble import GradientBoostingRegressor
from sklearn.metrics import r2_score
from sklearn.neighbors import KNeighborsRegressor
from xcsrr.estimators import XCSRRRegressor, noise_share


def problem(name, seed):
    if name == "friedman1":
        X, y = make_friedman1(7000, n_features=10, noise=0.0, random_state=seed)
    elif name == "friedman1_15":
        X, y = make_friedman1(7000, n_features=15, noise=0.0, random_state=seed)
    else:
        rng = np.random.default_rng(seed)
        X = rng.uniform(-1, 1, (7000, 2))
        y = np.sin(3 * X[:, 0]) * np.cos(2 * X[:, 1])
    return _split(X, y)


HELD_OUT = ["friedman2", "friedman3", "ackley2", "linear8", "steps3", "diabetes"]


def held_out_problem(name, seed):
    rng = np.random.default_rng(seed)
    if name == "friedman2":
        X, y = make_friedman2(7000, noise=0.0, random_state=seed)
    elif name == "friedman3":
        X, y = make_friedman3(7000, noise=0.0, random_state=seed)
    elif name == "ackley2":
        X = rng.uniform(-2, 2, (7000, 2))
        y = (-20 * np.exp(-0.2 * np.sqrt(0.5 * (X ** 2).sum(1)))
             - np.exp(0.5 * np.cos(2 * np.pi * X).sum(1)) + np.e + 20)
    elif name == "linear8":
        X = rng.uniform(0, 1, (7000, 8))
        y = X @ rng.normal(size=8) + 0.05 * rng.normal(size=7000)
    elif name == "steps3":
        X = rng.uniform(0, 1, (7000, 3))
        y = (X[:, 0] > 0.5) + np.floor(3 * X[:, 1]) / 2 + 0.2 * X[:, 2]
    elif name == "diabetes":
        # scikit-learn's bundled diabetes data (442 patients, 10 inputs, a noisy target):
        # the rows permuted by the seed, 300 to train and 142 to test.
        X, y = load_diabetes(return_X_y=True)
        p = rng.permutation(len(y))
        return X[p[:300]], y[p[:300]], X[p[300:]], y[p[300:]]
    else:
        raise ValueError(f"unknown problem {name!r}")
    return _split(X, y)


def _split(X, y):
    return X[:5000], y[:5000], X[5000:], y[5000:]


XCSF_TRIALS = 20000  # its README's regression example


def fit_xcsf(Xtr, ytr, Xte, seed, trials):
    import xcsf

    lo, hi = Xtr.min(0), Xtr.max(0)
    span = np.where(hi > lo, hi - lo, 1.0)  # a constant column: a unit span
    ylo, yhi = ytr.min(), ytr.max()
    sx = lambda X: (X - lo) / span
    m = xcsf.XCS(x_dim=Xtr.shape[1], y_dim=1, n_actions=1, pop_size=500, max_trials=trials,
                 e0=1e-4, alpha=1, omp_num_threads=1, random_state=seed, loss_func="mse",
                 condition={"type": "hyperrectangle_csr"},
                 prediction={"type": "rls_linear"})
    t = time.process_time()
    m.fit(sx(Xtr), ((ytr - ylo) / (yhi - ylo))[:, None], verbose=False)
    cpu = time.process_time() - t
    return m.predict(sx(Xte))[:, 0] * (yhi - ylo) + ylo, cpu


def fit_sklearn(model, Xtr, ytr, Xte):
    t = time.process_time()
    model.fit(Xtr, ytr)
    return model.predict(Xte), time.process_time() - t


def run(name, seed, trials, with_xcsf):
    Xtr, ytr, Xte, yte = (held_out_problem if name in HELD_OUT else problem)(name, seed)
    out = {}
    learners = {
        "xcsrr": lambda: fit_sklearn(
            XCSRRRegressor(random_state=seed, **({} if trials is None else {"n_steps": trials})),
            Xtr, ytr, Xte),
        "gradient_boosting": lambda: fit_sklearn(GradientBoostingRegressor(random_state=seed),
                                                 Xtr, ytr, Xte),
        "knn": lambda: fit_sklearn(KNeighborsRegressor(), Xtr, ytr, Xte),
    }
    if with_xcsf:
        learners["xcsf"] = lambda: fit_xcsf(Xtr, ytr, Xte, seed, trials or XCSF_TRIALS)
    for k, f in learners.items():
        pred, cpu = f()
        out[k] = {"r2": float(r2_score(yte, pred)),
                  "rmse": float(np.sqrt(np.mean((pred - yte) ** 2))), "cpu_s": cpu}
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    ap.add_argument("--problems", nargs="+", default=["friedman1", "friedman1_15", "sincos"])
    ap.add_argument("--trials", type=int, default=None,
                    help="trials of both learners (default: xcsrr's n_steps, xcsf's 20000)")
    ap.add_argument("--quick", action="store_true", help="one seed, Friedman #1 only")
    ap.add_argument("--held-out", action="store_true",
                    help="the problems no default was chosen on: " + ", ".join(HELD_OUT))
    ap.add_argument("--no-xcsf", action="store_true", help="leave xcsf out (not installed)")
    ap.add_argument("--noise-share", action="store_true",
                    help="print each problem's noise share (the training rows', by seed; "
                         "the regressor's validation_fraction='auto' reads it) and exit")
    a = ap.parse_args()
    if a.held_out:
        a.problems = HELD_OUT
    if a.quick:
        a.seeds, a.problems = a.seeds[:1], a.problems[:1]
    if a.noise_share:
        for p in a.problems:
            shares = [noise_share(*(held_out_problem if p in HELD_OUT else problem)(p, s)[:2])
                      for s in a.seeds]
            print(f"{p}: noise share " + " ".join(f"{v:.3f}" for v in shares))
        return
    with_xcsf = not a.no_xcsf
    runs = {p: [run(p, s, a.trials, with_xcsf) for s in a.seeds] for p in a.problems}
    summary = {}
    for p, rs in runs.items():
        summary[p] = {k: {m: statistics.median(r[k][m] for r in rs) for m in rs[0][k]}
                      for k in rs[0]}
        summary[p]["xcsrr_min_r2"] = min(r["xcsrr"]["r2"] for r in rs)
    print(json.dumps({"machine": platform.processor() or platform.machine(),
                      "seeds": a.seeds, "trials": a.trials, "median": summary, "runs": runs},
                     indent=1))


if __name__ == "__main__":
    main()
