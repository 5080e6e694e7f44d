# SPDX-License-Identifier: MIT
"""Supervised classification: xcsrr's classifier beside xcsf and scikit-learn, side by
side, printed as a table (``--json F`` writes every run).

Run: OMP_NUM_THREADS=1 python bench/bench_classification.py [--seeds 0 1 2] [--held-out]
[--noise-share]
(xcsf and scikit-learn: ``pip install '.[bench]'``; ``--no-xcsf`` runs without xcsf)

The selection set, where the classifier's defaults are chosen: ``make_classification``
(800 rows, 10 inputs, 4 informative, 2 classes) with label noise ``flip_y`` 0, 0.1 and
0.2 (that share of the labels drawn at random), ``make_moons`` (600 rows, noise 0.3) and
the real 6-multiplexer (1000 rows of inputs uniform on [0, 1]^6, the class the boolean
multiplexer of the inputs thresholded at 0.5), clean and with a fifth of the labels drawn
at random (a tenth wrong), and two with few rows: ``make_classification`` with 200 rows, 4
inputs (2 informative, 1 redundant), 3 classes of one cluster each, ``class_sep`` 1.5,
clean (``small``) and with label noise 0.1 (``small_noisy``). ``--held-out`` runs the
problems no default was chosen on:
scikit-learn's breast_cancer (569 rows, 30 inputs), wine (178, 13, 3 classes), iris
(150, 4, 3 classes) and digits (1797, 8x8 images, 10 classes), and
``make_gaussian_quantiles`` (600 rows, 4 inputs, 3 classes) with 0.15 of the labels drawn
at random (a tenth wrong). Each problem
and seed: a stratified split, 30 % to test, by the seed.

Learners: ``XCSRRClassifier()`` with its defaults (``--xcsrr name=value`` sets one of its
parameters, e.g. ``validation_fraction=0.2`` or ``n_steps=40000``; a ``Params`` name goes
into its ``params``); scikit-learn's GradientBoostingClassifier, KNeighborsClassifier and
LogisticRegression (the last two on StandardScaler inputs); xcsf (its README's regression
settings on the one-hot code of the class, inputs min-max scaled to [0, 1], the class the
largest output: pop 500, 20k trials, e0 1e-4, hyperrectangle_csr conditions, rls_linear
predictions, one thread). Test accuracy and fit CPU seconds (process time), means over the
seeds; ``--only`` picks learners.
"""

import argparse
import json
import os
import platform
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
from sklearn.datasets import (
    load_breast_cancer,
    load_digits,
    load_iris,
    load_wine,
    make_classification,
    make_gaussian_quantiles,
    make_moons,
)
from sklearn.ensemble import GradientBoostingClassifier
from sklearn.linear_model import LogisticRegression
from sklearn.model_selection import train_test_split
from sklearn.neighbors import KNeighborsClassifier
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from xcsrr import problems
from xcsrr.estimators import XCSRRClassifier, noise_share

SELECTION = ["noise0", "noise10", "noise20", "moons", "mux6", "mux6_noisy", "small",
             "small_noisy"]
HELD_OUT = ["breast_cancer", "wine", "iris", "digits", "quantiles_noisy"]
LEARNERS = ["xcsrr", "xcsf", "gradient_boosting", "knn", "logistic"]


def _flip(y, share, rng):
    # A share of the labels replaced by a class drawn uniformly (make_classification's
    # flip_y: some draws keep the label).
    y = y.copy()
    k = rng.random_sample(len(y)) < share
    y[k] = rng.randint(0, y.max() + 1, size=int(k.sum()))
    return y


def problem(name, seed):
    """(X, y) of a selection or held-out problem, drawn by the seed."""
    rng = np.random.RandomState(seed)
    if name.startswith("noise"):
        return make_classification(800, 10, n_informative=4, flip_y=int(name[5:]) / 100,
                                   random_state=seed)
    if name in ("small", "small_noisy"):
        return make_classification(200, 4, n_informative=2, n_redundant=1, n_classes=3,
                                   n_clusters_per_class=1, class_sep=1.5,
                                   flip_y=0.1 if name == "small_noisy" else 0.0,
                                   random_state=seed)
    if name == "moons":
        return make_moons(600, noise=0.3, random_state=seed)
    if name in ("mux6", "mux6_noisy"):
        X = rng.uniform(size=(1000, 6))
        y = np.array([problems.mux6(x) for x in X], dtype=int)
        return X, (_flip(y, 0.2, rng) if name == "mux6_noisy" else y)
    if name == "breast_cancer":
        return load_breast_cancer(return_X_y=True)
    if name == "wine":
        return load_wine(return_X_y=True)
    if name == "iris":
        return load_iris(return_X_y=True)
    if name == "digits":
        return load_digits(return_X_y=True)
    if name == "quantiles_noisy":
        X, y = make_gaussian_quantiles(n_samples=600, n_features=4, n_classes=3,
                                       random_state=seed)
        return X, _flip(y, 0.15, rng)
    raise ValueError(f"unknown problem {name!r}")


XCSF_TRIALS = 20000  # its README's regression example


def fit_xcsf(Xtr, ytr, Xte, seed, trials=XCSF_TRIALS):
    import xcsf

    classes, code = np.unique(ytr, return_inverse=True)
    Y = np.zeros((len(ytr), len(classes)))
    Y[np.arange(len(ytr)), code] = 1.0
    lo, hi = Xtr.min(0), Xtr.max(0)
    span = np.where(hi > lo, hi - lo, 1.0)
    m = xcsf.XCS(x_dim=Xtr.shape[1], y_dim=len(classes), n_actions=1, pop_size=500,
                 max_trials=trials, e0=1e-4, alpha=1, omp_num_threads=1,
                 random_state=seed, loss_func="mse", condition={"type": "hyperrectangle_csr"},
                 prediction={"type": "rls_linear"})
    t = time.process_time()
    m.fit((Xtr - lo) / span, Y, verbose=False)
    cpu = time.process_time() - t
    return classes[np.argmax(m.predict((Xte - lo) / span), axis=1)], cpu


def fit_sklearn(model, Xtr, ytr, Xte):
    t = time.process_time()
    model.fit(Xtr, ytr)
    return model.predict(Xte), time.process_time() - t


def xcsrr_settings(pairs):
    """``name=value`` pairs: the classifier's own parameters, or Params names."""
    own = set(XCSRRClassifier().get_params()) - {"params", "random_state"}
    kw, params = {}, {}
    for p in pairs:
        k, sep, v = p.partition("=")
        if not sep or not k:
            raise SystemExit(f"--xcsrr takes name=value, got {p!r}")
        try:
            val = json.loads(v)
        except ValueError:
            val = v
        (kw if k in own else params)[k] = val
    if params:
        kw["params"] = params
    return kw


def _split(name, seed):
    X, y = problem(name, seed)
    return train_test_split(X, y, test_size=0.3, stratify=y, random_state=seed)


def noise_share_of(name, seed):
    """The noise share of a problem's training rows (their one-hot code), as the
    classifier's ``validation_fraction='auto'`` measures it."""
    Xtr, _, ytr, _ = _split(name, seed)
    classes, code = np.unique(ytr, return_inverse=True)
    return noise_share(Xtr, np.eye(len(classes))[code])


def run(name, seed, settings, learners):
    Xtr, Xte, ytr, yte = _split(name, seed)
    make = {
        "xcsrr": lambda: fit_sklearn(XCSRRClassifier(random_state=seed, **settings),
                                     Xtr, ytr, Xte),
        "xcsf": lambda: fit_xcsf(Xtr, ytr, Xte, seed),
        "gradient_boosting": lambda: fit_sklearn(GradientBoostingClassifier(random_state=seed),
                                                 Xtr, ytr, Xte),
        "knn": lambda: fit_sklearn(make_pipeline(StandardScaler(), KNeighborsClassifier()),
                                   Xtr, ytr, Xte),
        "logistic": lambda: fit_sklearn(
            make_pipeline(StandardScaler(), LogisticRegression(max_iter=2000)), Xtr, ytr, Xte),
    }
    out = {}
    for k in learners:
        pred, cpu = make[k]()
        out[k] = {"accuracy": float(np.mean(pred == yte)), "cpu_s": cpu}
    return out


def table(summary, learners):
    lines = ["| problem | " + " | ".join(learners) + " |",
             "|---|" + "---|" * len(learners)]
    for p, s in summary.items():
        cells = [f"{s[k]['accuracy']:.3f} ({s[k]['cpu_s']:.2f} s)" for k in learners]
        lines.append(f"| {p} | " + " | ".join(cells) + " |")
    mean = {k: statistics.mean(s[k]["accuracy"] for s in summary.values()) for k in learners}
    lines.append("| mean | " + " | ".join(f"{mean[k]:.3f}" for k in learners) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--problems", nargs="+", default=None,
                    help="default: the selection set, " + ", ".join(SELECTION))
    ap.add_argument("--held-out", action="store_true",
                    help="the problems no default was chosen on: " + ", ".join(HELD_OUT))
    ap.add_argument("--xcsrr", action="append", default=[], metavar="NAME=VALUE",
                    help="a setting of XCSRRClassifier (or a Params name); repeatable")
    ap.add_argument("--only", nargs="+", choices=LEARNERS, default=None,
                    help="these learners only")
    ap.add_argument("--no-xcsf", action="store_true", help="leave xcsf out (not installed)")
    ap.add_argument("--json", metavar="F", help="write the summary and every run to F")
    ap.add_argument("--noise-share", action="store_true",
                    help="print each problem's noise share (the training rows', by seed; "
                         "the classifier's validation_fraction='auto' reads it) and exit")
    a = ap.parse_args()
    names = a.problems or (HELD_OUT if a.held_out else SELECTION)
    for n in names:
        if n not in SELECTION + HELD_OUT:
            ap.error(f"unknown problem {n!r}")
    if a.noise_share:
        for p in names:
            shares = [noise_share_of(p, s) for s in a.seeds]
            print(f"{p}: noise share " + " ".join(f"{v:.3f}" for v in shares))
        return
    learners = [k for k in (a.only or LEARNERS) if not (a.no_xcsf and k == "xcsf")]
    settings = xcsrr_settings(a.xcsrr)
    runs = {p: [run(p, s, settings, learners) for s in a.seeds] for p in names}
    summary = {p: {k: {m: statistics.mean(r[k][m] for r in rs) for m in rs[0][k]}
                   for k in learners} for p, rs in runs.items()}
    for p, rs in runs.items():
        if "xcsrr" in learners:
            summary[p]["xcsrr"]["min_accuracy"] = min(r["xcsrr"]["accuracy"] for r in rs)
    print(f"seeds {a.seeds}; xcsrr {settings or 'defaults'}; mean test accuracy (fit CPU s)")
    print(table(summary, learners))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"machine": platform.processor() or platform.machine(), "seeds": a.seeds,
                       "xcsrr": settings, "mean": summary, "runs": runs}, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
