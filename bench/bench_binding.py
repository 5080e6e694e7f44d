# SPDX-License-Identifier: MIT
"""The learning step from Python (JSON): ``XCSRR.act`` + ``XCSRR.reward`` on the problem
of ``xcsrr_bench`` (3 inputs, 3 actions, the same target and reward), the defaults, a
full population; per step, median over the measured steps, three ways side by side in
one run: on the full population, and on a population of one rule (the cost of the
Python class, its checks and the crossing into C++ and back, with next to no learning).

    python bench/bench_binding.py [--N 2000] [--train 30000] [--measure 20000]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import xcsrr


def target(x):
    return np.array([0.5 + 0.4 * np.sin(3.0 * x[0] + x[1]), x[1] * x[2],
                     1.0 - 0.5 * (x[0] + x[2])])


def reward_of(x, a):
    d = a - target(x)
    return 10.0 * max(0.0, 1.0 - float(np.sqrt(d @ d / 3.0)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, default=2000)
    ap.add_argument("--train", type=int, default=30000)
    ap.add_argument("--fill", type=int, default=1000000)
    ap.add_argument("--measure", type=int, default=20000)
    args = ap.parse_args()
    b = [[0.0, 1.0]] * 3
    agent = xcsrr.XCSRR(b, b, seed=42, N=args.N, params=xcsrr.Params(gamma=0.0))
    rng = np.random.default_rng(7)
    t = 0
    while t < args.train or (t < args.fill and agent.stats()["micro_size"] < args.N):
        x = rng.uniform(size=3)
        agent.reward(reward_of(x, agent.act(x)), done=True)
        t += 1
    X = rng.uniform(size=(args.measure, 3))
    tiny = xcsrr.XCSRR(b, b, seed=1, N=1, params=xcsrr.Params(gamma=0.0))
    clock = time.perf_counter

    def timed(act, reward):
        # act and reward timed apart: the reward of the action is computed in between.
        lat = np.empty(args.measure)
        for i in range(args.measure):
            x = X[i]
            s = clock()
            a = act(x)
            e = clock()
            r = reward_of(x, a)
            s2 = clock()
            reward(r)
            lat[i] = (e - s) + (clock() - s2)
        return round(1e6 * float(np.median(lat)), 2)

    out = {"benchmark": "bench_binding", "N": args.N, "train_steps": t,
           "micro": agent.stats()["micro_size"], "measure_steps": args.measure}
    out["step_median_us"] = timed(agent.act, lambda r: agent.reward(r, done=True))
    out["one_rule_step_median_us"] = timed(tiny.act, lambda r: tiny.reward(r, done=True))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
