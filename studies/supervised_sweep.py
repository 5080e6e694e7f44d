# SPDX-License-Identifier: MIT
"""Selection runs of the supervised formulation (docs/algorithm.md, "Supervised trials"):
supervised trials on selection seeds of one problem, with parameters over Params().

    python studies/supervised_sweep.py friedman1|friedman1_15|sincos [NAME=VALUE ...]
                                       [--steps 20000] [--seeds 100 101 102]

Prints the mean test R^2, RMSE and fit CPU seconds over the seeds, and the worst R^2.
Unlike XCSRRRegressor, nothing is set under the given values (Params() plus them); the
bounds are the training data's range with 5% room, as the regressor's.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np
import xcsrr
from xcsrr.seeds import selecting

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from learning_suite import _supervised_data, parse_value  # noqa: E402

SELECTION_SEEDS = [100, 101, 102]


def run(name, seed, steps, values):
    Xtr, ytr, Xte, yte = _supervised_data(name, seed)
    lo, hi = ytr.min(), ytr.max()
    ib = np.stack([Xtr.min(0), Xtr.max(0)], 1)
    ib += np.array([-0.05, 0.05]) * (ib[:, 1:] - ib[:, :1])
    agent = xcsrr.XCSRR(ib, [[lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo)]], seed=seed,
                        **values)
    order = np.random.default_rng(seed).integers(0, len(Xtr), steps)
    t = time.process_time()
    agent.fit(Xtr, ytr[:, None], order)
    cpu = time.process_time() - t
    pred = agent.estimate(Xte)[:, 0]
    r2 = 1.0 - np.sum((pred - yte) ** 2) / np.sum((yte - yte.mean()) ** 2)
    return r2, float(np.sqrt(np.mean((pred - yte) ** 2))), cpu


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("problem", choices=["friedman1", "friedman1_15", "sincos"])
    ap.add_argument("values", nargs="*", metavar="NAME=VALUE")
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--seeds", type=int, nargs="+", default=SELECTION_SEEDS)
    a = ap.parse_args(argv)
    values = {k: parse_value(v) for k, v in (kv.split("=", 1) for kv in a.values)}
    res = np.array([run(a.problem, s, a.steps, values) for s in a.seeds])
    m = res.mean(0)
    print(f"{a.problem} {a.values}: R^2 {m[0]:.4f} RMSE {m[1]:.4f} CPU {m[2]:.2f} s, "
          f"worst R^2 {res[:, 0].min():.4f}")
    return 0


if __name__ == "__main__":
    selecting()  # a study chooses: the validation and test sequences are out of reach
    raise SystemExit(main())
