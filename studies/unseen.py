# SPDX-License-Identifier: MIT
"""Problems the learning suite does not hold, each run with the library's defaults as a new
user would run them (the README's and docs/usage.md's calls), beside references measured in
the same run on the same data and seeds.

Run: OMP_NUM_THREADS=1 python studies/unseen.py [--seeds 3] [--only a,b] [--quick]
[--out unseen.json] [--no-xcsf] [NAME=VALUE ...] (``xcsrr.Params`` overrides of the agents
that learn from rewards: the bandits and the multi-step problems)

Families (docs/learning_suite.md, "Problems the suite does not hold"):

- ``clf_*``: ``XCSRRClassifier(random_state=seed)`` on stratified 70/30 splits of
  make_moons, make_circles, make_classification (3 classes, 10 inputs), an imbalanced
  two-class set (9:1), iris and breast_cancer; test accuracy beside logistic regression,
  random forest, KNN, gradient boosting, xcsf 1.5 (bench/bench_classification.py's
  settings) and the majority class.
- ``reg_*``: ``XCSRRRegressor(random_state=seed)`` on make_regression (5 inputs, noise 10),
  Friedman #3 with noise, a 1-D step function, a 3-D map with a discontinuity, a target
  offset by 1e6 and a 60-row set; test R^2 beside ridge, KNN, gradient boosting, xcsf
  (bench/bench_regression.py's settings) and the training mean (R^2 <= 0).
- ``bandit_*``: ``XCSRR(bounds, seed=seed, N=1000, gamma=0.0)`` trained by ``act`` and
  ``reward(r, done=True)`` (the README's loop) on the suite's 2-D target with other reward
  shapes and scales: a Gaussian bump exp(-|a-g|^2/0.1), the suite's shape times 1000, the
  suite's shape minus 500, a two-peaked 1-D continuous-armed bandit with a constant input,
  a 3-D action, the suite's reward with Gaussian noise of 1 (a tenth of its range) in
  training (the test reads the clean reward); the score is the mean reward of greedy
  actions (``predict``) on held-out inputs, as a share of the way from uniform random
  actions' (0) to the optimum's (1), beside the best constant action's and the mean
  action's (0.5 in every component) share;
  ``bandit_suite`` is the suite's own reward at the same budget, the calibration.
- ``nav2d`` (a point steered to a goal disc, -1 a step, 40 steps at most),
  ``mountaincar`` (Gymnasium's MountainCarContinuous-v0) and ``cartpole`` (CartPole-v1
  with a continuous action whose sign picks the push): ``XCSRR.from_spaces(...)`` with
  ``xcsrr.rl.train`` and ``evaluate`` (model-free), beside random actions, the zero action,
  on nav2d the straight line to the goal and on cartpole the push the way the pole falls.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from typing import Any, Callable, Dict, List

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
import xcsrr
from xcsrr import problems, seeds

SEEDS = [1, 2, 3]
TEST_SEED = 12345
QUICK_SCALE = 0.05  # --quick: budgets times this (the plumbing test)
OVERRIDES: Dict[str, Any] = {}  # NAME=VALUE: Params overrides of the reward-learning agents


# ---- supervised --------------------------------------------------------------------------


def _clf_data(name: str, seed: int):
    from sklearn import datasets

    if name == "clf_moons":
        return datasets.make_moons(1000, noise=0.25, random_state=seed)
    if name == "clf_circles":
        return datasets.make_circles(1000, noise=0.1, factor=0.5, random_state=seed)
    if name == "clf_classif3":
        return datasets.make_classification(1000, n_features=10, n_informative=5,
                                            n_classes=3, random_state=seed)
    if name == "clf_imbalanced":
        return datasets.make_classification(1000, n_features=6, n_informative=3,
                                            weights=[0.9, 0.1], random_state=seed)
    if name == "clf_iris":
        return datasets.load_iris(return_X_y=True)
    if name == "clf_breast_cancer":
        return datasets.load_breast_cancer(return_X_y=True)
    raise ValueError(f"unknown problem {name!r}")


def _bench(name: str):
    # A driver of bench/ (xcsf fitted as bench/bench_classification.py and
    # bench/bench_regression.py fit it).
    import importlib.util

    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench", name + ".py")
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _scaled(model):
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    return make_pipeline(StandardScaler(), model)


def run_classification(name: str, seed: int, quick: bool, with_xcsf: bool) -> Dict[str, Any]:
    from sklearn.ensemble import GradientBoostingClassifier, RandomForestClassifier
    from sklearn.linear_model import LogisticRegression
    from sklearn.model_selection import train_test_split
    from sklearn.neighbors import KNeighborsClassifier
    from xcsrr.estimators import XCSRRClassifier

    X, y = _clf_data(name, seed)
    Xtr, Xte, ytr, yte = train_test_split(X, y, test_size=0.3, stratify=y, random_state=seed)
    kw = {"n_steps": max(200, int(40000 * QUICK_SCALE))} if quick else {}
    models: Dict[str, Callable] = {
        "xcsrr": lambda: XCSRRClassifier(random_state=seed, **kw),
        "logistic": lambda: _scaled(LogisticRegression(max_iter=2000)),
        "random_forest": lambda: RandomForestClassifier(n_estimators=10 if quick else 100,
                                                        random_state=seed),
        "knn": lambda: _scaled(KNeighborsClassifier()),
        "gradient_boosting": lambda: GradientBoostingClassifier(
            n_estimators=10 if quick else 100, random_state=seed),
    }
    out: Dict[str, Any] = {}
    for k, make in models.items():
        t = time.process_time()
        pred = make().fit(Xtr, ytr).predict(Xte)
        out[k] = float(np.mean(pred == yte))
        out[k + "_cpu"] = time.process_time() - t
    if with_xcsf:
        pred, _ = _bench("bench_classification").fit_xcsf(Xtr, ytr, Xte, seed,
                                                          500 if quick else 20000)
        out["xcsf"] = float(np.mean(pred == yte))
    values, counts = np.unique(ytr, return_counts=True)
    out["majority"] = float(np.mean(yte == values[np.argmax(counts)]))
    out["score"] = out["xcsrr"]
    return out


def _reg_data(name: str, seed: int):
    from sklearn import datasets

    rng = np.random.default_rng(seed)
    if name == "reg_linear_noisy":
        return datasets.make_regression(1000, n_features=5, n_informative=5, noise=10.0,
                                        random_state=seed)
    if name == "reg_friedman3_noisy":
        return datasets.make_friedman3(1000, noise=0.1, random_state=seed)
    if name == "reg_step1d":
        X = rng.uniform(0, 1, (1000, 1))
        return X, np.floor(5 * X[:, 0]) / 4 + 0.02 * rng.normal(size=1000)
    if name == "reg_disc3d":
        X = rng.uniform(-1, 1, (1500, 3))
        y = np.where(X[:, 0] + X[:, 1] > 0, 1.0 + X[:, 2], -X[:, 2] ** 2)
        return X, y
    if name == "reg_offset":
        # sin(3x) cos(2y), the suite's map, read on a large offset (a level of 1e6).
        X = rng.uniform(-1, 1, (1500, 2))
        return X, 1e6 + np.sin(3 * X[:, 0]) * np.cos(2 * X[:, 1])
    if name == "reg_small":
        X = rng.uniform(-1, 1, (60, 2))
        return X, X[:, 0] ** 2 + 0.5 * X[:, 1]
    raise ValueError(f"unknown problem {name!r}")


def run_regression(name: str, seed: int, quick: bool, with_xcsf: bool) -> Dict[str, Any]:
    from sklearn.ensemble import GradientBoostingRegressor
    from sklearn.linear_model import Ridge
    from sklearn.metrics import r2_score
    from sklearn.model_selection import train_test_split
    from sklearn.neighbors import KNeighborsRegressor
    from xcsrr.estimators import XCSRRRegressor

    X, y = _reg_data(name, seed)
    Xtr, Xte, ytr, yte = train_test_split(X, y, test_size=0.3, random_state=seed)
    kw = {"n_steps": max(200, int(40000 * QUICK_SCALE))} if quick else {}
    models: Dict[str, Callable] = {
        "xcsrr": lambda: XCSRRRegressor(random_state=seed, **kw),
        "ridge": lambda: _scaled(Ridge()),
        "knn": lambda: _scaled(KNeighborsRegressor()),
        "gradient_boosting": lambda: GradientBoostingRegressor(
            n_estimators=10 if quick else 100, random_state=seed),
    }
    out: Dict[str, Any] = {}
    for k, make in models.items():
        t = time.process_time()
        out[k] = float(r2_score(yte, make().fit(Xtr, ytr).predict(Xte)))
        out[k + "_cpu"] = time.process_time() - t
    if with_xcsf:
        pred, _ = _bench("bench_regression").fit_xcsf(Xtr, ytr, Xte, seed,
                                                      500 if quick else 20000)
        out["xcsf"] = float(r2_score(yte, pred))
    out["mean"] = float(r2_score(yte, np.full(len(yte), ytr.mean())))
    out["score"] = out["xcsrr"]
    return out


# ---- contextual bandits ------------------------------------------------------------------


def _suite_shape(a, g):
    # The suite's reward: 10 at the best action, falling linearly with the distance.
    return 10.0 * max(0.0, 1.0 - float(np.linalg.norm(a - g)) / math.sqrt(len(g)))


def _two_peaks(a):
    # A 1-D arm on [0, 1]: a broad local peak of 0.6 at 0.2, the best, narrow, 1 at 0.8.
    a = float(a[0])
    return 0.6 * math.exp(-((a - 0.2) ** 2) / 0.02) + math.exp(-((a - 0.8) ** 2) / 0.005)


def _target3(x):
    return np.array([0.5 + 0.3 * math.sin(2 * x[0] + x[1]), 0.5 + 0.3 * math.cos(3 * x[1]),
                     0.3 + 0.4 * x[0] * x[1]])


# name -> inputs, actions, best action g(x), reward r(a, x)
BANDITS: Dict[str, tuple] = {
    "bandit_suite": (2, 2, problems.bandit, lambda a, x: _suite_shape(a, problems.bandit(x))),
    "bandit_bump": (2, 2, problems.bandit,
                    lambda a, x: math.exp(-float(np.sum((a - problems.bandit(x)) ** 2)) / 0.1)),
    "bandit_x1000": (2, 2, problems.bandit,
                     lambda a, x: 1000.0 * _suite_shape(a, problems.bandit(x))),
    "bandit_minus500": (2, 2, problems.bandit,
                        lambda a, x: _suite_shape(a, problems.bandit(x)) - 500.0),
    "bandit_arm1d": (1, 1, lambda x: np.array([0.8]), lambda a, x: _two_peaks(a)),
    "bandit_act3d": (2, 3, _target3, lambda a, x: _suite_shape(a, _target3(x))),
    "bandit_noisy": (2, 2, problems.bandit, lambda a, x: _suite_shape(a, problems.bandit(x))),
}
#: Gaussian noise (its standard deviation) added to the training rewards (a tenth of the
#: suite's 0-10 range); the test reads the clean reward.
REWARD_NOISE = {"bandit_noisy": 1.0}
BANDIT_STEPS = 30000  # the README's loop at 1.5 times its 20000 steps
BANDIT_N = 1000       # the README's N


def _best_constant(reward, d, na, X, rng):
    # The best constant action on the test inputs: a random search then a local refinement.
    def mean_r(a):
        return float(np.mean([reward(a, x) for x in X]))

    cands = rng.uniform(size=(200, na))
    best = max(cands, key=mean_r)
    step = 0.1
    for _ in range(30):
        trial = np.clip(best + step * rng.normal(size=(8, na)), 0, 1)
        b = max(trial, key=mean_r)
        if mean_r(b) > mean_r(best):
            best = b
        else:
            step *= 0.7
    return best, mean_r(best)


def run_bandit(name: str, seed: int, quick: bool, with_xcsf: bool) -> Dict[str, Any]:
    d, na, best, reward = BANDITS[name]
    steps = max(500, int(BANDIT_STEPS * QUICK_SCALE)) if quick else BANDIT_STEPS
    arm = name == "bandit_arm1d"  # a constant input
    agent = xcsrr.XCSRR([[0, 1]] * d, [[0, 1]] * na, seed=seed, N=BANDIT_N, gamma=0.0,
                        **OVERRIDES)
    rng = np.random.default_rng(seed + 1000)
    noise, sd = np.random.default_rng(seed + 3000), REWARD_NOISE.get(name, 0.0)
    t0 = time.process_time()
    for _ in range(steps):
        x = np.full(d, 0.5) if arm else rng.uniform(size=d)
        a = agent.act(x)
        agent.reward(reward(a, x) + (sd * float(noise.normal()) if sd else 0.0), done=True)
    cpu = time.process_time() - t0
    n_test = 20 if quick else 300
    X = np.full((1, d), 0.5) if arm else np.random.default_rng(TEST_SEED).uniform(size=(n_test,
                                                                                        d))
    pred = agent.predict(X)
    r_agent = float(np.mean([reward(p, x) for p, x in zip(pred, X)]))
    r_opt = float(np.mean([reward(best(x), x) for x in X]))
    r_mid = float(np.mean([reward(np.full(na, 0.5), x) for x in X]))
    _, r_const = _best_constant(reward, d, na, X, np.random.default_rng(seed))
    draws = np.random.default_rng(seed + 2000).uniform(size=(len(X), 50, na))
    r_random = float(np.mean([[reward(a, x) for a in A] for A, x in zip(draws, X)]))
    span = r_opt - r_random
    st = agent.stats()

    def share(r):
        return (r - r_random) / span

    return {"score": share(r_agent), "best_constant": share(r_const),
            "mean_action": share(r_mid), "random": 0.0,
            "reward": r_agent, "reward_optimum": r_opt, "reward_constant": r_const,
            "reward_random": r_random,
            "mae": float(np.mean(np.abs(pred - np.array([best(x) for x in X])))),
            "macro": int(st["macro_size"]), "cpu": cpu}


# ---- multi-step --------------------------------------------------------------------------


def nav_env(max_steps: int = 40):
    """A 2-D point on [0, 1]^2 steered by a velocity in [-1, 1]^2 (0.05 a step, clipped to
    the square) to a disc of radius 0.1 around (0.8, 0.8): -1 a step, terminated in the
    disc, truncated after ``max_steps`` steps; starts uniform outside the disc."""
    import gymnasium as gym
    from gymnasium import spaces

    class Nav2D(gym.Env):
        GOAL, RADIUS, SPEED = np.array([0.8, 0.8]), 0.1, 0.05

        def __init__(self):
            self.observation_space = spaces.Box(0.0, 1.0, (2,), np.float64)
            self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float64)

        def reset(self, seed=None, options=None):
            super().reset(seed=seed)
            while True:
                self.p = self.np_random.uniform(0, 1, 2)
                if np.linalg.norm(self.p - self.GOAL) > self.RADIUS:
                    return self.p.copy(), {}

        def step(self, a):
            a = np.clip(np.asarray(a, float), -1, 1)
            self.p = np.clip(self.p + self.SPEED * a, 0, 1)
            done = bool(np.linalg.norm(self.p - self.GOAL) <= self.RADIUS)
            return self.p.copy(), -1.0, done, False, {}

    return gym.wrappers.TimeLimit(Nav2D(), max_steps)


def cartpole_env():
    """Gymnasium's CartPole-v1 with a continuous action: a Box [-1, 1] whose sign picks
    the push (right when positive), and the observation bounded where the pole is still
    up (cart position 2.4, velocity 3, angle 0.21 rad, angular velocity 3.5): +1 a step,
    ended when the pole falls or the cart leaves the track, truncated at 500 steps."""
    import gymnasium as gym
    from gymnasium import spaces

    class ContinuousCartPole(gym.Wrapper):
        HIGH = np.array([2.4, 3.0, 0.21, 3.5], np.float32)

        def __init__(self, env):
            super().__init__(env)
            self.action_space = spaces.Box(-1.0, 1.0, (1,), np.float32)
            self.observation_space = spaces.Box(-self.HIGH, self.HIGH, dtype=np.float32)

        def step(self, a):
            return self.env.step(int(float(np.asarray(a).ravel()[0]) > 0.0))

    return ContinuousCartPole(gym.make("CartPole-v1"))


def _policy_returns(env, policy, episodes, seed):
    from xcsrr.rl import evaluate_policy

    return evaluate_policy(policy, env, episodes, seed, 10 ** 6)


MULTI = {"nav2d": 30000, "mountaincar": 50000, "cartpole": 80000}  # training steps


def run_multistep(name: str, seed: int, quick: bool, with_xcsf: bool) -> Dict[str, Any]:
    import gymnasium as gym
    from xcsrr.rl import evaluate, random_returns, train

    env = {"nav2d": nav_env, "cartpole": cartpole_env}.get(
        name, lambda: gym.make("MountainCarContinuous-v0"))()
    steps = max(300, int(MULTI[name] * QUICK_SCALE)) if quick else MULTI[name]
    episodes = 3 if quick else (30 if name == "nav2d" else 5 if name == "mountaincar" else 10)
    agent = xcsrr.XCSRR.from_spaces(env.observation_space, env.action_space, seed=seed,
                                    **OVERRIDES)
    t0 = time.process_time()
    train_returns = train(agent, env, steps=steps, seed=seed)
    cpu = time.process_time() - t0
    test_seed = TEST_SEED + seed
    out = {"score": float(evaluate(agent, env, episodes=episodes, seed=test_seed).mean()),
           "random": float(random_returns(env, episodes, seed=test_seed).mean()),
           "zero": float(_policy_returns(env, lambda o: np.zeros(env.action_space.shape),
                                         episodes, test_seed).mean()),
           "train_episodes": int(len(train_returns)),
           "train_last": float(np.mean(train_returns[-10:])) if len(train_returns) else None,
           "macro": int(agent.stats()["macro_size"]), "cpu": cpu}
    if name == "nav2d":
        goal = nav_env().unwrapped.GOAL
        out["straight"] = float(_policy_returns(
            env, lambda o: np.clip((goal - o) / 0.05, -1, 1), episodes, test_seed).mean())
    if name == "cartpole":  # push the way the pole falls (its angle plus angular velocity)
        out["heuristic"] = float(_policy_returns(
            env, lambda o: np.array([1.0 if o[2] + o[3] > 0 else -1.0]), episodes,
            test_seed).mean())
    return out


# ---- the battery -------------------------------------------------------------------------

FAMILIES = {
    "classification": (["clf_moons", "clf_circles", "clf_classif3", "clf_imbalanced",
                        "clf_iris", "clf_breast_cancer"], run_classification, "accuracy",
                       ["logistic", "random_forest", "knn", "gradient_boosting", "xcsf",
                        "majority"]),
    "regression": (["reg_linear_noisy", "reg_friedman3_noisy", "reg_step1d", "reg_disc3d",
                    "reg_offset", "reg_small"], run_regression, "R^2",
                   ["ridge", "knn", "gradient_boosting", "xcsf", "mean"]),
    "bandit": (list(BANDITS), run_bandit, "share of optimum",
               ["best_constant", "mean_action", "random"]),
    "multistep": (list(MULTI), run_multistep, "greedy return",
                  ["random", "zero", "straight", "heuristic"]),
}
PROBLEMS = {p: (fam, fn, metric, refs) for fam, (ps, fn, metric, refs) in FAMILIES.items()
            for p in ps}


def summarise(runs: List[Dict[str, Any]], refs: List[str]) -> Dict[str, Any]:
    keys = ["score"] + [r for r in refs if r in runs[0]]
    return {k: float(np.median([r[k] for r in runs])) for k in keys} | {
        "scores": [r["score"] for r in runs]}


def table(summary: Dict[str, Any]) -> str:
    lines = ["| problem | metric | xcsrr (median) | seeds | references (median) |",
             "|---|---|---|---|---|"]
    for name, s in summary.items():
        refs = ", ".join(f"{k} {v:.3f}" for k, v in s.items()
                         if k not in ("score", "scores", "metric"))
        seeds = ", ".join(f"{v:.3f}" for v in s["scores"])
        lines.append(f"| {name} | {s['metric']} | {s['score']:.3f} | {seeds} | {refs} |")
    return "\n".join(lines)


def _parse_value(v: str) -> Any:
    for conv in (int, float):
        try:
            return conv(v)
        except ValueError:
            pass
    if v.lower() in ("true", "false"):
        return v.lower() == "true"
    return v


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=len(SEEDS), help="seeds 1..K")
    ap.add_argument("--only", default="", help="comma-separated problems or families")
    ap.add_argument("--quick", action="store_true", help="tiny budgets (the plumbing test)")
    ap.add_argument("--no-xcsf", action="store_true", help="leave xcsf out")
    ap.add_argument("--out", default="", help="write the results as JSON here")
    ap.add_argument("overrides", nargs="*", metavar="NAME=VALUE",
                    help="Params overrides of the bandits' and multi-step agents")
    a = ap.parse_args(argv)
    if a.seeds < 1:
        ap.error("--seeds must be at least 1")
    OVERRIDES.clear()
    for item in a.overrides:
        name, eq, value = item.partition("=")
        if not eq:
            ap.error(f"an override is NAME=VALUE, got {item!r}")
        OVERRIDES[name] = _parse_value(value)
    xcsrr.Params(**OVERRIDES)  # an unknown name or a bad value raises here
    names = list(PROBLEMS)
    if a.only:
        want = [w for w in a.only.split(",") if w]
        bad = [w for w in want if w not in PROBLEMS and w not in FAMILIES]
        if bad:
            ap.error(f"unknown problems {bad}; choose from {sorted(PROBLEMS)} or "
                     f"{sorted(FAMILIES)}")
        names = [p for p in names if p in want or PROBLEMS[p][0] in want]
    seeds = list(range(1, a.seeds + 1))
    results, summary = {}, {}
    t0 = time.time()
    for name in names:
        fam, fn, metric, refs = PROBLEMS[name]
        results[name] = [fn(name, s, a.quick, not a.no_xcsf) for s in seeds]
        summary[name] = {"metric": metric} | summarise(results[name], refs)
        print(f"{name}: {summary[name]['score']:.3f} ({time.time() - t0:.0f} s)",
              file=sys.stderr, flush=True)
    print(table(summary))
    if a.out:
        with open(a.out, "w") as f:
            json.dump({"seeds": seeds, "quick": a.quick, "params": dict(OVERRIDES),
                       "summary": summary,
                       "runs": results, "xcsrr": xcsrr.__version__}, f, indent=1)
    return 0


if __name__ == "__main__":
    seeds.selecting()  # a chooser: the experiment's validation and test sequences out of reach
    sys.exit(main())
