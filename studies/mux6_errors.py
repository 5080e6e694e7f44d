# SPDX-License-Identifier: MIT
"""Where the learning suite's real 6-multiplexer errs: the suite's run (100k explore and
exploit trial pairs, N 2000, the same inputs and test set), then for every misclassified
test input the distance to 0.5 of the inputs that decide its class (the two address bits
and the addressed bit).

Run: python studies/mux6_errors.py [--seeds 4 | --fresh K | --seed S] [--pairs 100000]
                                   [--dump D] [NAME=VALUE ...]

Prints one JSON line per seed (accuracy, macro-classifiers, errors, the errors farther than
0.02 from every deciding boundary, the share within 0.01 and 0.02 of 0.5) and the mean
accuracy. ``--dump D``: for each misclassified input farther than D from every deciding
boundary, the clusters of its match set (each cluster's action, as the greedy choice reads
it, the rules nearest that action with their action and prediction at x, error, fitness,
experience, numerosity) and which cluster the greedy choice took; each cluster's fitness
sum, prediction and choice value also as the test decision reads them (``test_experience``,
``test_experience_optimism``, ``clip_test``, ``pessimism``; the clusters there are the
rules' nearest actions, an approximation of the learner's own).
"""

import argparse
import json

import numpy as np
import xcsrr
from learning_suite import HALVES, TEST_SEED, parse_value
from xcsrr import problems
from xcsrr.seeds import selecting


def dump(agent: xcsrr.XCSRR, x: np.ndarray, truth: int) -> None:
    # The clusters' actions at x from a copy (counterfactual_act learns nothing, but it
    # would cover an empty match set), each matching rule listed under the cluster whose
    # action is nearest its own action at x; the chosen cluster is the test decision's
    # (predict: with clip_test its predictions are clipped, unlike a learning decision's).
    acts, _ = agent.copy().counterfactual_act(x)
    chosen = int(np.argmin(np.abs(acts[:, 0] - agent.predict(x[None, :])[0, 0])))
    pop = agent.population()
    lo, hi = np.maximum(pop["lower"], 0.0), np.minimum(pop["upper"], 1.0)
    idx = np.where(np.all((pop["lower"] <= x) & (x <= pop["upper"]), axis=1))[0]
    c = 0.5 * (lo + hi)
    a = pop["action"][idx, 0] + np.einsum("ni,ni->n", pop["slope"][idx, 0], x - c[idx])
    p = pop["prediction_offset"][idx] + np.einsum("ni,ni->n", pop["prediction_slope"][idx],
                                                   x - c[idx])
    home = np.argmin(np.abs(a[:, None] - acts[None, :, 0]), axis=1)
    # As the test decision reads them: each fitness discounted by test_experience, each
    # prediction clipped into the payoffs credited (0 and 1) by clip_test, the choice's
    # value the prediction less pessimism times the error.
    prm = agent.params
    K = prm.test_experience
    pt = np.clip(p, 0.0, 1.0) if prm.clip_test else p
    dsc = np.minimum(1.0, (pop["experience"][idx] + 1.0) / K) if K > 1.0 else 1.0
    if K > 1.0 and prm.test_experience_optimism:  # the discount scaled by p's place in [0, 1]
        dsc = 1.0 - (1.0 - dsc) * np.clip(pt, 0.0, 1.0)
    ft = pop["fitness"][idx] * dsc
    vt = pt - prm.pessimism * pop["error"][idx]
    print(f"x={np.round(x, 3).tolist()} class={truth} clusters={len(acts)} "
          f"chosen={chosen} action={acts[chosen, 0]:.3f}")
    for k in np.argsort(acts[:, 0]):
        rows = np.where(home == k)[0]
        f, ftk = pop["fitness"][idx[rows]], ft[rows]
        print(f"  cluster {k}{' (chosen)' if k == chosen else ''}: action {acts[k, 0]:.3f}, "
              f"{len(rows)} rules, fitness sum {f.sum():.3f}, fitness-weighted prediction at x "
              f"{(f @ p[rows]) / max(f.sum(), 1e-300):.3f}; at test: fitness sum "
              f"{ftk.sum():.4f}, prediction {(ftk @ pt[rows]) / max(ftk.sum(), 1e-300):.3f}, "
              f"choice {(ftk @ vt[rows]) / max(ftk.sum(), 1e-300):.3f}")
        for j in rows[np.argsort(-f)][:8]:
            s = idx[j]
            cond = " ".join("#" if hi[s, i] - lo[s, i] >= 0.999 else
                            f"[{lo[s, i]:.2f},{hi[s, i]:.2f}]" for i in range(len(x)))
            print(f"    a(x) {a[j]:.3f} p(x) {p[j]:.3f} e {pop['error'][s]:.4f} "
                  f"F {pop['fitness'][s]:.3f} exp {pop['experience'][s]:.0f} "
                  f"n {pop['numerosity'][s]} {cond}")


def run(seed: int, pairs: int, params: xcsrr.Params, dump_far: float = -1.0) -> dict:
    # The suite's run_mux6 without xcsf: one explore trial, then one exploit trial.
    agent = xcsrr.XCSRR([[0, 1]] * 6, [[0, 1]], params=params, seed=seed, N=2000, gamma=0.0)
    X = np.random.default_rng(seed + 2000).uniform(size=(2 * pairs, 6))
    for i in range(pairs):
        x = X[2 * i]
        a = agent.act(x)
        agent.reward(1.0 if int(a[0] > 0.5) == problems.mux6(x) else 0.0, done=True)
        agent.act(X[2 * i + 1], explore=False, learn=False)
    test = np.random.default_rng(TEST_SEED).uniform(size=(2000, 6))
    truth = np.array([problems.mux6(x) for x in test])
    wrong = test[(agent.predict(test)[:, 0] > 0.5).astype(int) != truth]
    near = []
    for x in wrong:
        addr = 2 + 2 * (x[0] > 0.5) + (x[1] > 0.5)
        near.append(min(abs(x[0] - 0.5), abs(x[1] - 0.5), abs(x[addr] - 0.5)))
    near = np.array(near)
    if dump_far >= 0.0:
        for x, d in zip(wrong, near):
            if d > dump_far:
                dump(agent, x, problems.mux6(x))
    return {"seed": seed, "accuracy": 1.0 - len(wrong) / len(test),
            "macro": int(agent.stats()["macro_size"]), "errors": len(wrong),
            "far": int(np.sum(near > 0.02)),
            "within_0.01": float(np.mean(near <= 0.01)) if len(near) else None,
            "within_0.02": float(np.mean(near <= 0.02)) if len(near) else None,
            "max_distance": float(near.max()) if len(near) else None}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=4, help="the first n selection seeds")
    ap.add_argument("--pairs", type=int, default=100000)
    ap.add_argument("--dump", type=float, default=-1.0,
                    help="list the match sets of the errors farther than this from a boundary")
    ap.add_argument("--fresh", type=int, default=0, metavar="K",
                    help="K fresh seeds instead (11, 12, ...: in neither half of the suite), "
                         "to recheck a choice made on the selection seeds")
    ap.add_argument("--seed", type=int, default=0, help="this one seed instead")
    ap.add_argument("overrides", nargs="*", help="NAME=VALUE parameter overrides")
    a = ap.parse_args()
    params = xcsrr.Params(**{k: parse_value(v)
                             for k, v in (kv.split("=", 1) for kv in a.overrides)})
    acc = []
    last = max(HALVES["all"])
    seeds = range(last + 1, last + 1 + a.fresh) if a.fresh > 0 else HALVES["selection"][:a.seeds]
    if a.seed > 0:
        seeds = [a.seed]
    for seed in seeds:
        r = run(seed, a.pairs, params, a.dump)
        acc.append(r["accuracy"])
        print(json.dumps(r), flush=True)
    print(json.dumps({"mean_accuracy": float(np.mean(acc))}))


if __name__ == "__main__":
    selecting()
    main()
