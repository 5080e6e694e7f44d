# SPDX-License-Identifier: MIT
"""The learning suite: every problem class XCSRR must learn, with fixed seeds, a table
and a JSON file. Mean and 95% CI over the seeds; trivial baselines beside each score.

    python studies/learning_suite.py [--half selection|report|all|stability] [--seeds 5]
                                     [--quick] [--only a,b] [--jobs 2] [--no-xcsf]
                                     [--json out.json [--update]] [--table1]
                                     [--regressor NAME=VALUE ...] [NAME=VALUE ...]

NAME=VALUE overrides a parameter of ``xcsrr.Params()`` on every problem (``--table1``
starts from ``xcsrr.Params.table1()`` instead); ``--regressor`` sets an option of the
supervised rows' ``XCSRRRegressor`` (``n_steps``, ``validation_fraction``). Problems
(inputs and actions in [0, 1]):

- sine    1 -> 1, best action 0.5 + 0.4 sin(2 pi x)                 RMS of the exploit action
- plane   2 -> 1, best action 0.5 + 0.35 (x0 - x1)                  RMS
- curve   1 -> 2, best action (x, 1 - x^2)                          RMS
- bandit  2 -> 2, smooth best action, reward 10 (1 - |a - y| / sqrt 2)   MAE
- bandit_plain  the same problem with the plain reward -|a - y|^2         MAE
- bandit_noise  the bandit with 5 more inputs of uniform noise (7 -> 2)   MAE
- bandit_reward_noise  the bandit, Gaussian noise of 1 (a tenth of the reward's range) on
          every training reward; the test reads the clean best action     MAE
- bench   3 -> 3, the problem of xcsrr_bench                        regret of 10
- steps   2 -> 1, piecewise-constant best action (4 x 4 cells)      MAE
- mux6    the real 6-multiplexer, action read as a bit, reward 1/0  accuracy (and xcsf)
- mux11   the real 11-multiplexer, the same protocol (200k pairs, quick 50k)  accuracy (and xcsf)
- corridor  multi-step (gamma > 0): reach x >= 1 by steps of 0.15 (2a - 1)  steps / optimum
- long_corridor  multi-step, a long horizon: reach x >= 1 by steps of 0.04 (2a - 1) from
          x0 in [0, 0.3] (18-25 steps), -1 a step, 100 steps at most   steps / optimum
- friedman1     supervised: make_friedman1 (10 inputs, 5 irrelevant), 5000 train /
                2000 test, XCSRRRegressor's defaults                   test R^2
- friedman1_15  the same with 15 inputs (10 irrelevant)                test R^2
- friedman1_noisy  make_friedman1 with noise 1 (10 inputs), 500 train /
                2000 test (noisy targets): few samples, noise to not fit   test R^2
- sincos        supervised: sin(3x) cos(2y) on [-1, 1]^2               test RMSE
- pendulum      Gymnasium's Pendulum-v1, xcsrr.rl.ModelPlanner's defaults (a model an
                XCSRR learns, overrides on top of its supervised parameters), 3000
                steps (quick 1000), 5 greedy test episodes        mean test return
- pendulum_free  Pendulum-v1 model-free: XCSRR.from_spaces with the Params() under test,
                xcsrr.rl.train for 100k steps (quick 20k), 5 greedy test episodes
                                                                  mean test return
- torso   the experiment's classifier controller at the paper's budget   moment reduction
          (overrides reach it except those the torso's formulation sets)
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import multiprocessing as mp
import os
import sys
import time
from typing import Any, Callable, Dict, List

import numpy as np
import xcsrr
from xcsrr import problems
from xcsrr.seeds import SELECTION, selecting

SEEDS = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
# Params() is chosen on the first half of the seeds and reported on the second
# (``--half report``), which no choice reads; ``--half stability``, 20 further seeds of
# the selection class, measures how often a cheap row fails (the corridors; mux6 with
# --no-xcsf).
HALVES = {"selection": SEEDS[:5], "report": SEEDS[5:], "all": SEEDS,
          "stability": list(range(101, 121))}
TEST_SEED = 12345  # held-out inputs, the same for every training seed
TORSO = "xcsrr_model"  # the torso row's controller


# ---- problems ------------------------------------------------------------------------


def _bandit_noise(x):
    # The bandit's best action of its first two inputs; the other five are noise.
    return problems.bandit(x[:2])


# name -> inputs, actions, best action, steps, N, metric
MAPS: Dict[str, tuple] = {
    "sine": (1, 1, problems.sine, 20000, 1000, "rms"),
    "plane": (2, 1, problems.plane, 20000, 1000, "rms"),
    "curve": (1, 2, problems.curve, 20000, 1000, "rms"),
    "bandit": (2, 2, problems.bandit, 100000, 2000, "mae"),
    "bandit_plain": (2, 2, problems.bandit, 100000, 2000, "mae"),
    "bandit_noise": (7, 2, _bandit_noise, 100000, 2000, "mae"),
    "bandit_reward_noise": (2, 2, problems.bandit, 100000, 2000, "mae"),
    "bench": (3, 3, problems.bench, 100000, 2000, "regret"),
    "steps": (2, 1, problems.steps, 50000, 2000, "mae"),
}
QUICK_STEPS = {"sine": 10000, "plane": 10000, "curve": 10000, "bandit": 30000,
               "bandit_plain": 30000, "bandit_noise": 30000, "bandit_reward_noise": 30000,
               "bench": 30000, "steps": 20000,
               "mux6": 30000, "mux11": 50000, "corridor": 20000,
               "long_corridor": 20000}
# The multiplexers: name -> address bits, function, trial pairs of the full budget.
MUX = {"mux6": (2, problems.mux6, 100000), "mux11": (3, problems.mux11, 200000)}


def _reward_map(a, y):
    # 10 at the best action, falling linearly with the Euclidean distance (scaled).
    return 10.0 * max(0.0, 1.0 - float(np.linalg.norm(a - y)) / math.sqrt(len(y)))


def _reward_plain(a, y):
    # The plain reward of a new user: minus the squared distance to the best action.
    return -float(np.sum((a - y) ** 2))


# The reward of each map (the suite's shape unless named here).
REWARDS: Dict[str, Callable] = {"bandit_plain": _reward_plain}
# The standard deviation of the Gaussian noise on each training reward (0 unless named).
REWARD_NOISE: Dict[str, float] = {"bandit_reward_noise": 1.0}


def _pop_summary(agent):
    pop = agent.population()
    n = pop["numerosity"].astype(float)
    width = float((n @ (pop["upper"] - pop["lower"]).clip(0, 1).mean(axis=1)) / n.sum())
    st = agent.stats()
    return {"macro": int(st["macro_size"]), "micro": int(st["micro_size"]), "width": width}


def _match_summary(agent, X):
    m = c = 0.0
    for x in X:
        agent.act(x, explore=False, learn=False)
        st = agent.step_stats()
        m += st["match_size"]
        c += st["clusters"]
    return m / len(X), c / len(X)


class _GACount:
    """GA runs of the last steps, from the public ``step_stats()``."""

    def __init__(self):
        self.runs, self.seconds = 0, 0.0

    def add(self, agent):
        self.runs += agent.step_stats()["ga_runs"]


def run_map(name: str, seed: int, params: xcsrr.Params, quick: bool,
            steps: int = 0) -> Dict[str, Any]:
    d, na, best, full, N, metric = MAPS[name]
    steps = steps or (QUICK_STEPS[name] if quick else full)
    agent = xcsrr.XCSRR([[0, 1]] * d, [[0, 1]] * na, params=params, seed=seed, N=N, gamma=0.0)
    rng = np.random.default_rng(seed + 1000)
    test = np.random.default_rng(TEST_SEED).uniform(size=(1000, d))
    target = np.array([best(x) for x in test])
    ga = _GACount()
    widths = []
    reward = REWARDS.get(name, _reward_map)
    noise, sd = np.random.default_rng(seed + 3000), REWARD_NOISE.get(name, 0.0)
    t0 = time.perf_counter()
    for t in range(steps):
        x = rng.uniform(size=d)
        a = agent.act(x)
        agent.reward(reward(a, best(x)) + (sd * float(noise.normal()) if sd else 0.0), done=True)
        ga.add(agent)
        if (t + 1) % (steps // 10) == 0:
            widths.append(_pop_summary(agent)["width"])
    wall = time.perf_counter() - t0 - ga.seconds
    pred = agent.predict(test)
    out = {"steps": steps, "seconds": wall, "us_per_step": 1e6 * wall / steps,
           "ga_per_step": ga.runs / steps, "width_curve": widths}
    out.update(_pop_summary(agent))
    out["match"], out["clusters"] = _match_summary(agent, test[:200])
    err = pred - target
    const = np.median(target, axis=0) if metric == "mae" else target.mean(axis=0)
    if metric == "rms":
        out["score"] = float(np.sqrt(np.mean(err ** 2)))
        out["baseline"] = float(np.sqrt(np.mean((target - const) ** 2)))
    elif metric == "mae":
        out["score"] = float(np.mean(np.abs(err)))
        out["baseline"] = float(np.mean(np.abs(target - const)))
    else:
        out["score"] = float(np.mean([10.0 - _reward_map(p, y) for p, y in zip(pred, target)]))
        out["baseline"] = float(np.mean([10.0 - _reward_map(const, y) for y in target]))
    return out


def _supervised_data(name: str, seed: int):
    from sklearn.datasets import make_friedman1

    if name == "sincos":
        rng = np.random.default_rng(seed)
        X = rng.uniform(-1, 1, (7000, 2))
        y = np.sin(3 * X[:, 0]) * np.cos(2 * X[:, 1])
    elif name == "friedman1_noisy":
        X, y = make_friedman1(2500, n_features=10, noise=1.0, random_state=seed)
        return X[:500], y[:500], X[500:], y[500:]
    else:
        X, y = make_friedman1(7000, n_features=15 if name == "friedman1_15" else 10,
                              noise=0.0, random_state=seed)
    return X[:5000], y[:5000], X[5000:], y[5000:]


REGRESSOR: Dict[str, Any] = {}  # --regressor: options of the supervised rows' regressor


def run_supervised(name: str, seed: int, params: xcsrr.Params, quick: bool) -> Dict[str, Any]:
    # The regressor with its defaults; the suite's overrides (parameters that differ from
    # Params()) on top of its supervised formulation.
    from xcsrr.estimators import XCSRRRegressor

    base = xcsrr.Params()
    over = {k: getattr(params, k) for k in base.names() if getattr(params, k) != getattr(base, k)}
    m = XCSRRRegressor(random_state=seed, params=over or None, **REGRESSOR)
    steps = m.n_steps // 2 if quick else m.n_steps  # the regressor's default budget
    m.set_params(n_steps=steps)
    Xtr, ytr, Xte, yte = _supervised_data(name, seed)
    t0 = time.perf_counter()
    m.fit(Xtr, ytr)
    wall = time.perf_counter() - t0
    pred = m.predict(Xte)
    out = {"steps": steps, "seconds": wall, "us_per_step": 1e6 * wall / steps}
    out.update(_pop_summary(m.agent_))
    if name == "sincos":
        out["score"] = float(np.sqrt(np.mean((pred - yte) ** 2)))
        out["baseline"] = float(np.sqrt(np.mean((yte - ytr.mean()) ** 2)))
    else:
        out["score"] = float(1.0 - np.sum((pred - yte) ** 2) / np.sum((yte - yte.mean()) ** 2))
        out["baseline"] = 0.0
    return out


PENDULUM_STEPS = {False: 3000, True: 1000}  # by quick; 3000: the budget of its defaults


def run_pendulum(seed: int, params: xcsrr.Params, quick: bool) -> Dict[str, Any]:
    # xcsrr.rl.ModelPlanner with its defaults on Pendulum-v1; the suite's overrides on top
    # of its model's supervised parameters. Test: 5 greedy episodes reset from TEST_SEED;
    # baseline: uniform random actions on the same episodes.
    import gymnasium as gym
    from xcsrr.rl import ModelPlanner

    base = xcsrr.Params()
    over = {k: getattr(params, k) for k in base.names() if getattr(params, k) != getattr(base, k)}
    env = gym.make("Pendulum-v1")
    planner = ModelPlanner(env.observation_space, env.action_space, seed=seed,
                           params=over or None)
    out = _pendulum_run(planner, env, PENDULUM_STEPS[quick], seed)
    out.update(_pop_summary(planner.model))
    return out


def _pendulum_run(agent, env, steps: int, seed: int) -> Dict[str, Any]:
    # Training on env for steps, then the pendulum rows' test: 5 greedy episodes reset from
    # TEST_SEED; baseline: uniform random actions on the same episodes.
    from xcsrr.rl import evaluate, random_returns, train

    t0 = time.perf_counter()
    train(agent, env, steps, seed=seed)
    wall = time.perf_counter() - t0
    test = evaluate(agent, env, 5, seed=TEST_SEED)
    return {"steps": steps, "seconds": wall, "us_per_step": 1e6 * wall / steps,
            "score": float(test.mean()), "worst_episode": float(test.min()),
            "baseline": float(random_returns(env, 5, seed=TEST_SEED).mean())}


PENDULUM_FREE_STEPS = {False: 100_000, True: 20_000}  # by quick


def run_pendulum_free(seed: int, params: xcsrr.Params, quick: bool,
                      peer: bool = True) -> Dict[str, Any]:
    # An XCSRR agent with the Params() under test on Pendulum-v1 through xcsrr.rl (multi-
    # step credit, bounds from the spaces); the pendulum row's test episodes and baseline;
    # xcsf on the same (peer).
    import gymnasium as gym

    env = gym.make("Pendulum-v1")
    agent = xcsrr.XCSRR.from_spaces(env.observation_space, env.action_space, params=params,
                                    seed=seed)
    steps = PENDULUM_FREE_STEPS[quick]
    out = _pendulum_run(agent, env, steps, seed)
    out.update(_pop_summary(agent))
    if peer:
        out.update(_xcsf_pendulum(seed, steps))
    return out


def _xcsf_pendulum(seed, steps) -> Dict[str, Any]:
    # xcsf's multi-step XCS on the same episodes (studies/pendulum.py's run_xcsf: discrete
    # torques, its maze example's settings). Absent xcsf: no figures.
    try:
        import xcsf  # noqa: F401
    except ImportError:
        return {}
    from pendulum import XCSF_GAMMA, run_xcsf
    t0 = time.perf_counter()
    r = run_xcsf(seed, steps, 5, "Pendulum-v1", XCSF_GAMMA, test_seed=TEST_SEED)
    wall = time.perf_counter() - t0
    return {"xcsf_score": r["test_return"], "xcsf_seconds": wall,
            "xcsf_us_per_step": 1e6 * wall / steps}


def run_mux(name: str, seed: int, params: xcsrr.Params, quick: bool,
            peer: bool = True) -> Dict[str, Any]:
    # One explore trial, then one exploit trial on a fresh input; accuracy over the last
    # 5% of exploit trials and on 2000 held-out inputs; xcsf on the same trials (peer).
    k, mux, full = MUX[name]
    n = k + 2 ** k
    pairs = QUICK_STEPS[name] if quick else full
    agent = xcsrr.XCSRR([[0, 1]] * n, [[0, 1]], params=params, seed=seed, N=2000, gamma=0.0)
    rng = np.random.default_rng(seed + 2000)
    X = rng.uniform(size=(2 * pairs, n))
    hits = []
    ga = _GACount()
    t0 = time.perf_counter()
    for i in range(pairs):
        x = X[2 * i]
        a = agent.act(x)
        agent.reward(1.0 if int(a[0] > 0.5) == mux(x) else 0.0, done=True)
        ga.add(agent)
        y = X[2 * i + 1]
        hits.append(int(agent.act(y, explore=False, learn=False)[0] > 0.5) == mux(y))
    wall = time.perf_counter() - t0 - ga.seconds
    test = np.random.default_rng(TEST_SEED).uniform(size=(2000, n))
    truth = np.array([mux(x) for x in test])
    acc = float(np.mean((agent.predict(test)[:, 0] > 0.5).astype(int) == truth))
    out = {"steps": pairs, "seconds": wall, "us_per_step": 1e6 * wall / pairs,
           "ga_per_step": ga.runs / pairs, "score": acc, "baseline": float(max(truth.mean(),
                                                                          1 - truth.mean())),
           "online": float(np.mean(hits[-max(1, pairs // 20):]))}
    out.update(_pop_summary(agent))
    out["match"], out["clusters"] = _match_summary(agent, test[:200])
    out["experience"] = float(agent.stats()["mean_experience"])
    if peer:
        out.update(_xcsf_mux(mux, seed, pairs, X, test, truth))
    if "xcsf_seconds" in out:
        out["xcsf_time_ratio"] = wall / out["xcsf_seconds"]
    return out


run_mux6 = functools.partial(run_mux, "mux6")


def _bench_module(name: str):
    # A module of bench/ (the peers' drivers the benchmarks share with this suite).
    import importlib.util
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench", name + ".py")
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _xcsf_mux(mux, seed, pairs, X, test, truth) -> Dict[str, Any]:
    # xcsf 1.5 on the same inputs and trials, single-threaded (its settings mirror Table 1
    # where both have a parameter; docs/xcsf.md). Absent xcsf: no figures.
    try:
        import xcsf
    except ImportError:
        return {}
    xc = xcsf.XCS(
        x_dim=X.shape[1], y_dim=1, n_actions=2, omp_num_threads=1, random_state=seed,
        pop_init=False, pop_size=2000, loss_func="mae", gamma=0.0, p_explore=1.0,
        e0=0.01, alpha=0.1, nu=5, beta=0.2, delta=0.1, theta_del=20, init_fitness=0.01,
        init_error=0.0, set_subsumption=False, theta_sub=20,
        ea={"select_type": "tournament", "theta_ea": 25, "lambda": 2, "p_crossover": 0.8,
            "err_reduc": 1.0, "fit_reduc": 0.1, "subsumption": True, "pred_reset": False},
        condition={"type": "hyperrectangle_csr",
                   "args": {"min": 0.0, "max": 1.0, "spread_min": 0.1, "eta": 0.0,
                            "sam": False, "p_mu": 0.04, "mu": 0.1}},
        prediction={"type": "constant"}, action={"type": "integer"})
    xcsf_trials = _bench_module("xcsf_trials")
    t0 = time.perf_counter()
    for i in range(pairs):
        x = np.ascontiguousarray(X[2 * i])
        xcsf_trials.trial(xc, x, True, mux(x), 1.0)
        xcsf_trials.trial(xc, np.ascontiguousarray(X[2 * i + 1]), False)
    wall = time.perf_counter() - t0
    acts = xcsf_trials.decisions(xc, test)
    return {"xcsf_score": float(np.mean(acts == truth)), "xcsf_seconds": wall,
            "xcsf_us_per_step": 1e6 * wall / pairs}


STEP = 0.15      # corridor: x += STEP (2a - 1), goal at x >= 1
MAX_STEPS = 60   # per episode
GOAL_REWARD = 10.0


def _corridor_optimum(x0):
    return math.ceil((1.0 - x0) / STEP - 1e-12)


def _corridor_test(agent, starts):
    total = 0
    for x0 in starts:
        x, n = x0, 0
        while x < 1.0 and n < MAX_STEPS:
            a = agent.act([x], explore=False, learn=False)[0]
            x = min(1.0, max(0.0, x + STEP * (2 * a - 1)))
            n += 1
        total += n
    return total / len(starts)


def _corridor_setup(seed: int, params: xcsrr.Params, stream: int) -> tuple:
    # The corridor rows' agent (N 1000; gamma 0.71 where params has none), the training
    # episodes' generator (seed + stream) and the 16 test starts in [0, 0.3].
    g = params.gamma if params.gamma > 0 else 0.71
    agent = xcsrr.XCSRR([[0, 1]], [[0, 1]], params=params, seed=seed, N=1000, gamma=g)
    return agent, np.random.default_rng(seed + stream), np.linspace(0.0, 0.3, 16)


def _corridor_result(agent, steps: int, wall: float, ga, score: float, baseline: float,
                     curve: List[float]) -> Dict[str, Any]:
    # A corridor row's output: the score, the curve of tests and its worst late point.
    out = {"steps": steps, "seconds": wall, "us_per_step": 1e6 * wall / steps,
           "ga_per_step": ga.runs / steps, "score": score, "baseline": baseline,
           "curve": curve, "worst_late": float(max(curve[len(curve) // 2:]))}
    out.update(_pop_summary(agent))
    out["match"], out["clusters"] = _match_summary(agent, np.linspace(0, 1, 50)[:, None])
    return out


def run_corridor(seed: int, params: xcsrr.Params, quick: bool) -> Dict[str, Any]:
    # Episodes from x0 ~ U[0, 0.3]; reward 10 at the goal, 0 elsewhere; gamma > 0.
    steps = QUICK_STEPS["corridor"] if quick else 50000
    agent, rng, starts = _corridor_setup(seed, params, 3000)
    opt = float(np.mean([_corridor_optimum(s) for s in starts]))
    curve = []
    t, ga = 0, _GACount()
    t0 = time.perf_counter()
    while t < steps:
        x, n = rng.uniform(0, 0.3), 0
        while True:
            a = agent.act([x])[0]
            x = min(1.0, max(0.0, x + STEP * (2 * a - 1)))
            n += 1
            t += 1
            done = x >= 1.0
            agent.reward(GOAL_REWARD if done else 0.0, done=done or n >= MAX_STEPS)
            ga.add(agent)
            if t % (steps // 10) == 0:
                curve.append(_corridor_test(agent, starts) / opt)
            if done or n >= MAX_STEPS or t >= steps:
                break
    wall = time.perf_counter() - t0 - ga.seconds
    return _corridor_result(agent, steps, wall, ga, _corridor_test(agent, starts) / opt,
                            MAX_STEPS / opt, curve)


LONG_STEP = 0.04   # long_corridor: x += LONG_STEP (2a - 1), -1 a step, goal at x >= 1
LONG_MAX = 100     # per episode


def _long_optimum(x0):
    return math.ceil((1.0 - x0) / LONG_STEP - 1e-12)


def _long_episode(policy, x0):
    x, n = x0, 0
    while x < 1.0 and n < LONG_MAX:
        x = min(1.0, max(0.0, x + LONG_STEP * (2 * policy(x) - 1)))
        n += 1
    return n


def run_long_corridor(seed: int, params: xcsrr.Params, quick: bool) -> Dict[str, Any]:
    # A multi-step row whose horizon is longer than gamma 0.71 resolves: episodes from
    # x0 ~ U[0, 0.3], 18-25 steps at best, a reward of -1 a step and nothing at the goal
    # (the cost alone tells the paths apart). Baseline: uniform random actions (capped at
    # LONG_MAX); the optimum is 1.
    steps = QUICK_STEPS["long_corridor"] if quick else 60000
    agent, rng, starts = _corridor_setup(seed, params, 4000)
    opt = float(np.mean([_long_optimum(s) for s in starts]))

    def test():
        act = lambda x: agent.act([x], explore=False, learn=False)[0]  # noqa: E731
        return float(np.mean([_long_episode(act, s) for s in starts])) / opt

    rand = np.random.default_rng(TEST_SEED)
    baseline = float(np.mean([_long_episode(lambda x: rand.uniform(), s)
                              for s in starts for _ in range(10)])) / opt
    curve = []
    t, ga = 0, _GACount()
    t0 = time.perf_counter()
    while t < steps:
        x, n = rng.uniform(0, 0.3), 0
        while True:
            a = agent.act([x])[0]
            x = min(1.0, max(0.0, x + LONG_STEP * (2 * a - 1)))
            n += 1
            t += 1
            done = x >= 1.0
            # A time limit cuts the episode: bootstrapped on the cut state, not ended.
            agent.reward(-1.0, done=done, truncated=not done and n >= LONG_MAX, next_x=[x])
            ga.add(agent)
            if t % (steps // 10) == 0:
                curve.append(test())
            if done or n >= LONG_MAX or t >= steps:
                break
    wall = time.perf_counter() - t0 - ga.seconds
    return _corridor_result(agent, steps, wall, ga, test(), baseline, curve)


def torso_specs(seed: int, params: xcsrr.Params) -> tuple:
    """The task specs of the torso row: the experiment's xcsrr_model controller in the
    headline setting at the paper's budget (165 s online), tested on the first 5
    selection sequences (never the experiment's validation or test sequences), and the
    locked torso's on the same."""
    from xcsrr import experiment as ex
    from xcsrr.plants import named
    formulated = named("torso").formulation("xcsrr").params
    cfg = ex.default_config()  # the full protocol even in --quick: a run takes ~1 s
    cfg["test_seeds"], cfg["valid_seeds"] = list(SELECTION[:5]), []
    defaults = xcsrr.Params().to_dict()
    # The parameters the torso formulation sets stay the formulation's (chosen on its
    # validation runs), whether a screen overrides them or they are the defaults.
    overrides = {k: v for k, v in params.to_dict().items()
                 if v != defaults[k] and k not in formulated}
    cfg["controller_options"] = {TORSO: {"params": overrides}} if overrides else {}
    p = ex.plan(cfg, ["locked", TORSO])["headline"]
    spec = dict(p["learn"][TORSO][0], seed=int(seed), extras=False, curve=False)
    return spec, dict(p["fixed"]["locked"], extras=False)


def run_torso(seed: int, params: xcsrr.Params, quick: bool) -> Dict[str, Any]:
    # The torso row (torso_specs); baseline: the locked torso.
    from xcsrr import experiment as ex
    spec, locked_spec = torso_specs(seed, params)
    t0 = time.perf_counter()
    r = ex.run_task(spec)
    locked = ex.run_task(locked_spec)
    ms = [t["ms"]["moment_x"] for t in r["test"]]
    ms_l = [t["ms"]["moment_x"] for t in locked["test"]]
    return {"steps": spec["train_steps"], "seconds": time.perf_counter() - t0,
            "score": ex.reduction(ms, ms_l), "baseline": 0.0}


PROBLEMS: Dict[str, Callable] = {n: functools.partial(run_map, n) for n in MAPS}
PROBLEMS.update(mux6=run_mux6, mux11=functools.partial(run_mux, "mux11"), corridor=run_corridor,
                long_corridor=run_long_corridor, torso=run_torso, pendulum=run_pendulum,
                pendulum_free=run_pendulum_free)
PROBLEMS.update({n: functools.partial(run_supervised, n)
                 for n in ("friedman1", "friedman1_15", "friedman1_noisy", "sincos")})
# What a score means and which way is better.
METRIC = {"sine": ("RMS", -1), "plane": ("RMS", -1), "curve": ("RMS", -1),
          "bandit": ("MAE", -1), "bandit_plain": ("MAE", -1),
          "bandit_noise": ("MAE", -1), "bandit_reward_noise": ("MAE", -1), "bench": ("regret", -1),
          "steps": ("MAE", -1),
          "mux6": ("accuracy", 1), "mux11": ("accuracy", 1), "corridor": ("steps/optimum", -1),
          "long_corridor": ("steps/optimum", -1),
          "torso": ("moment reduction", 1), "friedman1": ("R^2", 1),
          "friedman1_15": ("R^2", 1), "friedman1_noisy": ("R^2", 1), "sincos": ("RMSE", -1),
          "pendulum": ("test return", 1), "pendulum_free": ("test return", 1)}
# The supervised goals: issue-level targets (R^2 0.9) and xcsf's RMSE on the same data
# (bench/bench_regression.py, 0.061); on the noisy rows above xcsf (about 0.6), ridge
# (0.72) and KNN (0.65), gradient boosting at 0.88; Pendulum's -400 (random about -1150).
GOALS = {"sine": 0.02, "bandit": 0.03, "bandit_plain": 0.02, "bandit_noise": 0.03,
         "pendulum": -400.0,
         "bench": 0.5, "mux6": 0.99, "mux11": 0.99, "corridor": 1.10, "long_corridor": 1.20,
         "torso": 0.60,
         "friedman1": 0.9, "friedman1_15": 0.9, "friedman1_noisy": 0.8, "sincos": 0.061}


# ---- running and summarising ---------------------------------------------------------

# The rows that run xcsf beside the learner (``--no-xcsf`` leaves it out).
PEERED = ("mux6", "mux11", "pendulum_free")


def _job(args):
    name, seed, values, quick, peer = args
    params = xcsrr.Params(**values)
    extra = {} if peer or name not in PEERED else {"peer": False}
    return name, seed, PROBLEMS[name](seed, params, quick, **extra)


def ci95(v: List[float]) -> Dict[str, Any]:
    a = np.asarray(v, float)
    if a.size < 2:
        return {"mean": float(a.mean()), "ci95": None, "n": int(a.size)}
    from scipy.special import stdtrit
    h = float(stdtrit(a.size - 1, 0.975)) * float(a.std(ddof=1)) / math.sqrt(a.size)
    return {"mean": float(a.mean()), "ci95": [float(a.mean() - h), float(a.mean() + h)],
            "n": int(a.size)}


def summarise(results: Dict[str, List[Dict[str, Any]]]) -> Dict[str, Any]:
    out = {}
    for name, runs in results.items():
        s = {k: ci95([r[k] for r in runs]) for k in runs[0]
             if isinstance(runs[0][k], (int, float)) and not isinstance(runs[0][k], bool)}
        s["metric"], s["better"] = METRIC[name]
        s["goal"] = GOALS.get(name)
        s["per_seed"] = [r["score"] for r in runs]
        out[name] = s
    return out


def table(summary: Dict[str, Any]) -> str:
    def f(s, k, fmt="{:.3f}"):
        if k not in s:
            return ""
        m = fmt.format(s[k]["mean"])
        ci = s[k]["ci95"]
        if ci is None or k != "score":
            return m
        return f"{m} [{fmt.format(ci[0])}, {fmt.format(ci[1])}]"

    rows = ["| problem | metric | score [95% CI] | goal | trivial baseline | xcsf | steps | "
            "s/run | us/step | xcsf us/step | [M] | clusters | macro | width | GA/step |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, s in summary.items():
        rows.append(" | ".join([
            f"| {name}", s["metric"], f(s, "score"),
            "" if s["goal"] is None else f"{'<=' if s['better'] < 0 else '>='} {s['goal']}",
            f(s, "baseline"), f(s, "xcsf_score"), f(s, "steps", "{:.0f}"),
            f(s, "seconds", "{:.1f}"), f(s, "us_per_step", "{:.0f}"),
            f(s, "xcsf_us_per_step", "{:.0f}"), f(s, "match", "{:.0f}"),
            f(s, "clusters", "{:.1f}"), f(s, "macro", "{:.0f}"), f(s, "width", "{:.2f}"),
            f(s, "ga_per_step", "{:.3f}")]) + " |")
    return "\n".join(rows)


def parse_value(v: str) -> Any:
    for conv in (int, float):
        try:
            return conv(v)
        except ValueError:
            pass
    if v in ("true", "false", "True", "False"):
        return v.lower() == "true"
    return v


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=5, help="the first n seeds of the half")
    ap.add_argument("--half", choices=sorted(HALVES), default="selection",
                    help="selection seeds (1-5, where Params() is chosen), report seeds "
                         "(6-10), all, or stability (101-120, selection seeds too)")
    ap.add_argument("--quick", action="store_true", help="reduced budgets")
    ap.add_argument("--only", default="", help="comma-separated problems")
    ap.add_argument("--skip", default="", help="comma-separated problems to leave out")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--json", default="", help="write the results here")
    ap.add_argument("--update", action="store_true",
                    help="with --json: replace the rows run in that file (the same half, seeds, "
                    "budgets and parameters), keep its other rows")
    ap.add_argument("--table1", action="store_true", help="start from Params.table1()")
    ap.add_argument("--no-xcsf", action="store_true",
                    help="leave xcsf out of the rows that run it beside the learner "
                         f"({', '.join(PEERED)})")
    ap.add_argument("--regressor", action="append", default=[], metavar="NAME=VALUE",
                    help="an XCSRRRegressor option of the supervised rows (n_steps, "
                         "validation_fraction), repeatable")
    ap.add_argument("overrides", nargs="*", help="NAME=VALUE parameter overrides")
    a = ap.parse_args(argv)
    seeds = HALVES[a.half]
    if not 1 <= a.seeds <= len(seeds):
        ap.error(f"--seeds must be in [1, {len(seeds)}] with --half {a.half}")
    names = [n for n in (a.only.split(",") if a.only else PROBLEMS) if n]
    bad = [n for n in names if n not in PROBLEMS]
    if bad:
        ap.error(f"unknown problems: {', '.join(bad)}")
    names = [n for n in names if n not in a.skip.split(",")]
    base = xcsrr.Params.table1() if a.table1 else xcsrr.Params()
    if any("=" not in kv for kv in a.overrides):
        ap.error("overrides are NAME=VALUE")
    try:
        base.update(**{k: parse_value(v) for k, v in (kv.split("=", 1) for kv in a.overrides)})
    except (ValueError, TypeError) as exc:
        ap.error(str(exc))
    values = base.to_dict()
    if any("=" not in kv for kv in a.regressor):
        ap.error("--regressor takes NAME=VALUE")
    REGRESSOR.update({k: parse_value(v) for k, v in (kv.split("=", 1) for kv in a.regressor)})
    bad = sorted(set(REGRESSOR) - {"n_steps", "validation_fraction"})
    if bad:
        ap.error(f"--regressor: unknown options {', '.join(bad)}")
    jobs = [(n, s, values, a.quick, not a.no_xcsf) for n in names for s in seeds[:a.seeds]]
    results: Dict[str, List[Dict[str, Any]]] = {n: [] for n in names}
    t0 = time.perf_counter()
    ctx = mp.get_context("fork")
    with ctx.Pool(max(1, a.jobs)) as pool:
        for name, seed, r in pool.imap_unordered(_job, jobs):
            results[name].append(dict(r, seed=seed))
            print(f"{name} seed {seed}: {METRIC[name][0]} {r['score']:.4f} "
                  f"({r['seconds']:.1f} s)", file=sys.stderr, flush=True)
    for n in names:
        results[n].sort(key=lambda r: r["seed"])
    summary = summarise(results)
    print(table(summary))
    print(f"\n{a.seeds} seeds, {'quick' if a.quick else 'full'} budgets, "
          f"{time.perf_counter() - t0:.0f} s wall on {a.jobs} processes", file=sys.stderr)
    if a.json:
        doc = {"params": values, "quick": a.quick, "seeds": seeds[:a.seeds], "half": a.half,
               "xcsf": not a.no_xcsf, "summary": summary, "runs": results}
        if a.update:
            doc = _updated(a.json, doc)
        with open(a.json, "w") as fh:
            json.dump(doc, fh, indent=1)
    return 0


def _updated(path: str, new: Dict[str, Any]) -> Dict[str, Any]:
    # The file's rows with the new ones in their place; the runs must be comparable: the
    # same half, seeds and budgets, and every parameter of the file at the same value
    # (parameters added since, at their defaults, are allowed).
    with open(path) as fh:
        old = json.load(fh)
    for key in ("quick", "seeds", "half"):
        if old.get(key) != new[key]:
            raise SystemExit(f"--update: {path} has {key} {old.get(key)!r}, this run "
                             f"{new[key]!r}")
    differ = sorted(k for k, v in old["params"].items() if new["params"].get(k) != v)
    if differ:
        raise SystemExit(f"--update: {path} was run with other parameters: {', '.join(differ)}")
    old["params"] = new["params"]
    old["summary"].update(new["summary"])
    old["runs"].update(new["runs"])
    rerun = old.setdefault("rerun", {})
    for name in new["summary"]:
        rerun[name] = time.strftime("%Y-%m-%d")
    return old


if __name__ == "__main__":
    selecting()  # a study chooses: the validation and test sequences are out of reach
    sys.exit(main())
