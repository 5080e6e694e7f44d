# SPDX-License-Identifier: MIT
"""What reaches the flag of ``MountainCarContinuous-v0``: exploration noises, and random
shooting with a perfect model of the car, before any learning.

Run: python studies/mountaincar_reach.py [--episodes 200] [--planned-episodes 3]

1. Exploration: ``--episodes`` 999-step episodes of Gymnasium's env (reset seeds 0, 1, ...)
   under each noise of ``NOISES`` (uniform random actions, uniform actions held 5 or 10
   steps, and ``xcsrr.rl.coloured_noise`` of exponent 1 (pink) or 2 (red), clipped into
   [-1, 1]): the share of episodes that reach the flag and their median length.
2. Planning: ``ModelPlanner``'s random shooting (50 candidates, warm started from the
   previous best sequence, the perturbations half the action range) on the car's own
   equations (Gymnasium's, vectorised; checked against the env first), for each setting of
   ``PLANS`` (horizon in decisions, hold, noise exponent): the returns and lengths of
   ``--planned-episodes`` episodes.

Prints one JSON line per row.
"""

import argparse
import json

import gymnasium as gym
import numpy as np
from xcsrr.rl import coloured_noise
from xcsrr.seeds import selecting

NOISES = {"uniform": (0, 1), "uniform held 5": (0, 5), "uniform held 10": (0, 10),
          "pink": (1, 1), "red": (2, 1)}
#: (horizon in decisions, hold, noise exponent): 20 to 100 steps.
PLANS = [(20, 1, 0), (50, 1, 0), (100, 1, 0), (100, 1, 1), (10, 5, 0), (20, 5, 0),
         (20, 5, 1)]
CANDIDATES = 50


def car_step(p, v, a):
    """Gymnasium's Continuous_MountainCarEnv.step on arrays (power 0.0015, max speed
    0.07, positions [-1.2, 0.6], goal 0.45 at a velocity >= 0)."""
    a = np.clip(a, -1.0, 1.0)
    v = np.clip(v + a * 0.0015 - 0.0025 * np.cos(3 * p), -0.07, 0.07)
    p = np.clip(p + v, -1.2, 0.6)
    v = np.where((p == -1.2) & (v < 0), 0.0, v)
    done = (p >= 0.45) & (v >= 0)
    return p, v, 100.0 * done - 0.1 * a ** 2, done


def check_car_step(env):
    # the vectorised equations against the env, 300 steps of random actions
    rng = np.random.default_rng(0)
    (p, v), _ = env.reset(seed=0)
    for _ in range(300):
        a = rng.uniform(-1, 1)
        obs, r, term, _, _ = env.step(np.array([a], np.float32))
        p, v, r2, d = car_step(np.float64(p), np.float64(v), np.float64(np.float32(a)))
        assert abs(obs[0] - p) < 1e-5 and abs(obs[1] - v) < 1e-6 and abs(r - r2) < 1e-4
        p, v = np.float64(obs[0]), np.float64(obs[1])
        if term:
            break


def exploration(env, episodes):
    rng = np.random.default_rng(1)
    for name, (beta, hold) in NOISES.items():
        lengths = []
        for e in range(episodes):
            n = -(-999 // hold)
            a = rng.uniform(-1, 1, n) if beta == 0 else coloured_noise(rng, beta, n)[:, 0]
            a = np.clip(np.repeat(a, hold)[:999], -1, 1)
            env.reset(seed=e)
            for t in range(999):
                _, _, term, trunc, _ = env.step(np.array([a[t]], np.float32))
                if term:
                    lengths.append(t + 1)
                if term or trunc:
                    break
        print(json.dumps({"noise": name, "episodes": episodes,
                          "reach_share": round(len(lengths) / episodes, 3),
                          "median_steps": float(np.median(lengths)) if lengths else None}),
              flush=True)


def plan(p, v, rng, warm, horizon, hold, beta):
    K = CANDIDATES
    if warm is None:
        A = rng.uniform(-1, 1, (K, horizon))
    else:
        E = rng.standard_normal((K, horizon)) if beta == 0 else \
            coloured_noise(rng, beta, horizon, K).T
        A = np.clip(warm + E, -1, 1)
        A[0] = warm
    P, V = np.full(K, p), np.full(K, v)
    ret, alive = np.zeros(K), np.ones(K)
    for t in range(horizon * hold):
        P, V, r, d = car_step(P, V, A[:, t // hold])
        ret += alive * r
        alive = alive * (1 - d)
    best = A[int(np.argmax(ret))]
    return np.concatenate([best[1:], best[-1:]]), best[0]


def planning(episodes):
    for horizon, hold, beta in PLANS:
        returns, lengths = [], []
        for e in range(episodes):
            rng = np.random.default_rng(e)
            p, v, warm, total, a = rng.uniform(-0.6, -0.4), 0.0, None, 0.0, 0.0
            for t in range(999):
                if t % hold == 0:
                    warm, a = plan(p, v, rng, warm, horizon, hold, beta)
                p, v, r, d = car_step(p, v, a)
                total += float(r)
                if d:
                    break
            returns.append(round(total, 1))
            lengths.append(t + 1)
        print(json.dumps({"horizon": horizon, "hold": hold, "steps": horizon * hold,
                          "noise_beta": beta, "returns": returns, "lengths": lengths}),
              flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=200)
    ap.add_argument("--planned-episodes", type=int, default=3)
    a = ap.parse_args()
    env = gym.make("MountainCarContinuous-v0")
    check_car_step(env)
    exploration(env, a.episodes)
    planning(a.planned_episodes)


if __name__ == "__main__":
    selecting()  # a study chooses: the validation and test sequences are out of reach
    main()
