# SPDX-License-Identifier: MIT
"""A tabular Q-learning baseline on ``Pendulum-v1`` in the loop of ``studies/pendulum.py``:
what a given number of environment steps buys a plain value learner.

Run: python studies/pendulum_tabular.py [--steps 100000] [--seeds 3] [--bins 16]
     [--levels 5] [--gamma 0.98] [--alpha 0.1] [--epsilon 0.1] [--n 1]

The angle (from cos, sin) and the angular velocity are cut into ``--bins`` equal cells
each, the torque into ``--levels`` evenly spaced values; one-step Q-learning (``--n``
> 1: n-step Q-learning, each pair updated n steps on with the discounted rewards of the
steps between, exploratory or not, and gamma^n max Q there) with epsilon-greedy
exploration, Q starting at 0 (above every return: optimistic), a
truncated episode bootstrapping on the state it was cut at. Training seed i resets the
environment with seed i; the test is ``studies/pendulum.py``'s: 10 greedy episodes from
its ``TEST_EPISODE_SEED``. Prints one JSON line per seed, then the mean.
"""

import argparse
import json
import time

import gymnasium as gym
import numpy as np
from pendulum import ENV, TEST_EPISODE_SEED
from xcsrr.rl import evaluate_policy
from xcsrr.seeds import selecting


def cell(obs, bins):
    th = np.arctan2(obs[1], obs[0])
    i = min(bins - 1, int((th + np.pi) / (2 * np.pi) * bins))
    j = min(bins - 1, max(0, int((obs[2] + 8.0) / 16.0 * bins)))
    return i * bins + j


def run(seed, a):
    env = gym.make(ENV)
    torques = np.linspace(-2.0, 2.0, a.levels)
    Q = np.zeros((a.bins * a.bins, a.levels))
    rng = np.random.default_rng(seed)
    t0 = time.process_time()
    obs, _ = env.reset(seed=seed)
    s = cell(obs, a.bins)
    window = []  # (cell, torque index, reward) of the pairs awaiting their update
    for _ in range(a.steps):
        k = int(rng.integers(a.levels)) if rng.random() < a.epsilon else int(np.argmax(Q[s]))
        obs, r, terminated, truncated, _ = env.step(np.array([torques[k]], np.float32))
        s2 = cell(obs, a.bins)
        window.append((s, k, float(r)))
        # The oldest pair once it has n rewards; every pair when the episode ends or is cut.
        while window and (len(window) >= a.n or terminated or truncated):
            g = 0.0 if terminated else Q[s2].max()
            for _, _, rr in reversed(window):
                g = rr + a.gamma * g
            s0, k0, _ = window.pop(0)
            Q[s0, k0] += a.alpha * (g - Q[s0, k0])
        s = s2
        if terminated or truncated:
            obs, _ = env.reset()
            s = cell(obs, a.bins)
    cpu = time.process_time() - t0

    def greedy(o):
        return np.array([torques[int(np.argmax(Q[cell(o, a.bins)]))]], np.float32)

    test = evaluate_policy(greedy, env, 10, TEST_EPISODE_SEED, 1000)
    return {"seed": seed, "steps": a.steps, "test_return": round(float(test.mean()), 1),
            "train_cpu_seconds": round(cpu, 1)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=100_000)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--bins", type=int, default=16)
    ap.add_argument("--levels", type=int, default=5)
    ap.add_argument("--gamma", type=float, default=0.98)
    ap.add_argument("--alpha", type=float, default=0.1)
    ap.add_argument("--epsilon", type=float, default=0.1)
    ap.add_argument("--n", type=int, default=1, help="steps of the return (1: one-step)")
    a = ap.parse_args()
    rows = []
    for seed in range(a.seeds):
        rows.append(run(seed, a))
        print(json.dumps(rows[-1]), flush=True)
    print(json.dumps({"mean_test_return": round(float(np.mean(
        [r["test_return"] for r in rows])), 1), **{k: getattr(a, k) for k in
        ("steps", "bins", "levels", "gamma", "alpha", "epsilon", "n")}}))


if __name__ == "__main__":
    selecting()
    main()
