# SPDX-License-Identifier: MIT
"""What limits the learning suite's bandit_plain (the 2-D -> 2-D bandit with the reward
-|a - g|^2): the suite's run, then at each of 300 held-out inputs the rules of the
exploit cluster (the matching rules whose action at x lies within 0.1 of the exploit
action), how far each one's own action is from g, and which of the rules' quantities
tell the precise ones apart.

Run: python studies/bandit_plain_rules.py [--seeds 2] [--quick] [NAME=VALUE ...]

Prints one JSON line per seed: the exploit MAE over the suite's 1000 test inputs; over the
300 inputs, the exploit action's error, the numerosity-weighted mean of the cluster's
rules' own errors, the error of its best rule and of its lowest-error rule, the rules'
mean width (numerosity-weighted) and count; and the Spearman correlation, within each
cluster, of a rule's own action error with its volume, error, fitness per
micro-classifier and prediction at x (averaged over the inputs; negative: a larger value
marks a more precise rule).
"""

import argparse
import json

import numpy as np
import xcsrr
from learning_suite import HALVES, MAPS, QUICK_STEPS, REWARDS, TEST_SEED, parse_value
from scipy.stats import spearmanr
from xcsrr.seeds import selecting


def run(seed: int, quick: bool, params: xcsrr.Params) -> dict:
    # The suite's run_map for bandit_plain: the same agent, inputs, rewards and test set.
    d, na, best, full, N, _ = MAPS["bandit_plain"]
    steps = QUICK_STEPS["bandit_plain"] if quick else full
    reward = REWARDS["bandit_plain"]
    agent = xcsrr.XCSRR([[0, 1]] * d, [[0, 1]] * na, params=params, seed=seed, N=N, gamma=0.0)
    rng = np.random.default_rng(seed + 1000)
    for _ in range(steps):
        x = rng.uniform(size=d)
        a = agent.act(x)
        agent.reward(reward(a, best(x)), done=True)
    test = np.random.default_rng(TEST_SEED).uniform(size=(1000, d))
    target = np.array([best(x) for x in test])
    pred = agent.predict(test)
    pop = agent.population()
    lo, hi = pop["lower"], pop["upper"]
    centre = 0.5 * (lo + hi)
    rows, corr = [], []
    for x, y, pa in zip(test[:300], target[:300], pred[:300]):
        m = np.all((lo <= x) & (x <= hi), axis=1)
        act = pop["action"][m] + np.einsum("rki,ri->rk", pop["slope"][m], x - centre[m])
        own = np.abs(act - y).mean(axis=1)
        c = np.linalg.norm(act - pa, axis=1) <= 0.1
        if not c.any():
            continue
        n = pop["numerosity"][m][c]
        width = (hi[m][c] - lo[m][c]).clip(0, 1)
        rows.append((np.abs(pa - y).mean(), np.average(own[c], weights=n), own[c].min(),
                     own[c][np.argmin(pop["error"][m][c])],
                     np.average(width.mean(axis=1), weights=n), c.sum()))
        if c.sum() >= 5:
            q = pop["prediction_offset"][m] + np.einsum(
                "ri,ri->r", pop["prediction_slope"][m], x - centre[m])
            feats = {"volume": width.prod(axis=1), "error": pop["error"][m][c],
                     "fitness": (pop["fitness"] / pop["numerosity"])[m][c], "prediction": q[c]}
            corr.append({k: spearmanr(v, own[c])[0] for k, v in feats.items()})
    if not rows or not corr:
        raise SystemExit(f"seed {seed}: no held-out input has a cluster of 5 rules or more "
                         "near its exploit action (too short a run?)")
    r = np.mean(rows, axis=0)
    return {"seed": seed, "mae": float(np.mean(np.abs(pred - target))),
            "exploit": float(r[0]), "cluster_mean": float(r[1]), "cluster_best": float(r[2]),
            "lowest_error_rule": float(r[3]), "width": float(r[4]), "rules": float(r[5]),
            "spearman": {k: round(float(np.nanmean([c[k] for c in corr])), 3)
                         for k in corr[0]}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=2, help="the first n selection seeds")
    ap.add_argument("--quick", action="store_true", help="the suite's quick budget")
    ap.add_argument("overrides", nargs="*", help="NAME=VALUE parameter overrides")
    a = ap.parse_args()
    params = xcsrr.Params(**{k: parse_value(v)
                             for k, v in (kv.split("=", 1) for kv in a.overrides)})
    for seed in HALVES["selection"][:a.seeds]:
        print(json.dumps(run(seed, a.quick, params)), flush=True)


if __name__ == "__main__":
    selecting()
    main()
