# SPDX-License-Identifier: MIT
"""Fixed against adaptive clustering thresholds on the learning problems of
tests/test_learning.py: exploit RMS error of the action, |[M]|, clusters, time per step.
Prints JSON. Usage: python studies/thresholds.py [--steps N] [--seeds K]"""
import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import xcsrr
from xcsrr.problems import curve, plane, sine
from xcsrr.seeds import selecting

PROBLEMS = {"sine": (1, 1, sine), "plane": (2, 1, plane), "curve": (1, 2, curve)}
SETTINGS = {
    "fixed 0.05": dict(cluster_threshold=0.05),
    "fixed 0.1": dict(cluster_threshold=0.1),
    "fixed 0.2": dict(cluster_threshold=0.2),
    "adaptive k=0.5": dict(cluster_threshold=0.1, threshold_mode="adaptive", adaptive_k=0.5),
    "adaptive k=1": dict(cluster_threshold=0.1, threshold_mode="adaptive", adaptive_k=1.0),
    "adaptive k=2": dict(cluster_threshold=0.1, threshold_mode="adaptive", adaptive_k=2.0),
}


def run(task):
    problem, setting, seed, steps = task
    d, na, best = PROBLEMS[problem]
    agent = xcsrr.XCSRR([[0, 1]] * d, [[0, 1]] * na, seed=seed, gamma=0.0, N=1000,
                        **SETTINGS[setting])
    rng = np.random.default_rng(seed)
    msize = clusters = 0.0
    t0 = time.perf_counter()
    for _ in range(steps):
        x = rng.uniform(size=d)
        a = agent.act(x)
        agent.reward(10.0 * (1.0 - np.sqrt(np.mean((a - best(x)) ** 2))), done=True)
        s = agent.stats() if _ % 100 == 0 else None
        if s:
            msize += s["match_size"]
            clusters += s["clusters"]
    elapsed = time.perf_counter() - t0
    X = rng.uniform(size=(500, d))
    target = np.array([best(x) for x in X])
    err = float(np.sqrt(np.mean((agent.predict(X) - target) ** 2)))
    n = steps // 100
    return problem, setting, err, msize / n, clusters / n, 1e6 * elapsed / steps


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=15000)
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    tasks = [(p, s, seed, args.steps) for p in PROBLEMS for s in SETTINGS
             for seed in range(1, args.seeds + 1)]
    out = {}
    with ProcessPoolExecutor(args.jobs) as ex:
        for p, s, err, m, c, us in ex.map(run, tasks):
            out.setdefault(p, {}).setdefault(s, []).append(
                {"rms_error": err, "match_size": m, "clusters": c, "us_per_step": us})
    summary = {p: {s: {k: float(np.mean([r[k] for r in rows])) for k in rows[0]}
                   for s, rows in v.items()} for p, v in out.items()}
    print(json.dumps({"benchmark": "threshold", "steps": args.steps, "seeds": args.seeds,
                      "summary": summary}, indent=1))


if __name__ == "__main__":
    selecting()  # a study chooses: the validation and test sequences are out of reach
    main()
