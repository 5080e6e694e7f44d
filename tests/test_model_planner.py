# SPDX-License-Identifier: MIT
"""xcsrr.rl.ModelPlanner: model-predictive control on a model an XCSRR learns."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces
from xcsrr.rl import ModelPlanner, evaluate, random_returns, train


class Drift(gym.Env):
    """A point on [-1, 1] moved by the action, reward -|p|; TimeLimit truncates."""

    def __init__(self):
        self.observation_space = spaces.Box(-1.0, 1.0, (1,), np.float64)
        self.action_space = spaces.Box(-0.5, 0.5, (1,), np.float64)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.p = self.np_random.uniform(-1.0, 1.0)
        return np.array([self.p]), {}

    def step(self, a):
        self.p = float(np.clip(self.p + 0.4 * a[0], -1.0, 1.0))
        return np.array([self.p]), -abs(self.p), False, False, {}


class Goal(gym.Env):
    """Reward -1 a step until the point, moved by the action, reaches p >= 0, which
    terminates the episode: the sooner the better."""

    def __init__(self):
        self.observation_space = spaces.Box(-1.0, 1.0, (1,), np.float64)
        self.action_space = spaces.Box(-0.5, 0.5, (1,), np.float64)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.p = self.np_random.uniform(-0.6, -0.3)
        return np.array([self.p]), {}

    def step(self, a):
        self.p = float(np.clip(self.p + 0.4 * a[0], -1.0, 1.0))
        return np.array([self.p]), -1.0, self.p >= 0.0, False, {}


def _planner(env, seed=0, **kw):
    # Training plans as the test does, with the earlier noise 0.1 (the measured values
    # below are of these settings).
    kw = {"horizon": 8, "candidates": 40, "train_horizon": 8, "train_candidates": 40,
          "noise": 0.1, "random_steps": 200, "fit_every": 100, "fit_trials": 3000,
          "N": 300, **kw}
    return ModelPlanner(env.observation_space, env.action_space, seed=seed, **kw)


def _limited(env, n=25):
    return gym.wrappers.TimeLimit(env, max_episode_steps=n)


def test_planner_learns_to_hold_the_point_at_zero():
    env = _limited(Drift())
    planner = _planner(env)
    train_returns = train(planner, env, 400, seed=0)
    assert train_returns.shape == (16,)
    assert planner.transitions == 400 and planner.model is not None
    rand = random_returns(env, 20, seed=1).mean()
    test = evaluate(planner, env, 20, seed=1).mean()
    # Measured on these 20 episodes: random -12.6, the planner -2.71 (seed 0; -2.74 the
    # worst of seeds 0-4; the best possible about -0.7).
    assert rand < -10.0
    assert test > -4.0


def test_predicted_termination_ends_a_planned_return():
    env = _limited(Goal())
    planner = _planner(env)
    train(planner, env, 600, seed=0)
    test = evaluate(planner, env, 20, seed=1).mean()
    # Measured -3.2 (seed 0; -3.3 the worst of seeds 0-4; the best possible about -2.5).
    # Rollouts that ignore the predicted end see about -horizon for every sequence and
    # choose at random: -18.3 on every seed of 0-4, as random actions (-18.4).
    assert test > -6.0


def test_evaluate_leaves_the_planner_unchanged_and_is_repeatable():
    env = _limited(Drift())
    planner = _planner(env)
    train(planner, env, 300, seed=0)
    data = planner.model.to_bytes()
    a, b = evaluate(planner, env, 3, seed=3), evaluate(planner, env, 3, seed=3)
    np.testing.assert_array_equal(a, b)
    assert planner.model.to_bytes() == data and planner.transitions == 300


def test_same_seeds_same_planner():
    def run(seed):
        env = _limited(Drift())
        planner = _planner(env, seed=seed)
        return train(planner, env, 300, seed=seed), planner.model.to_bytes()

    (r0, b0), (r1, b1), (r2, b2) = run(0), run(0), run(1)
    np.testing.assert_array_equal(r0, r1)
    assert b0 == b1 and b0 != b2 and not np.array_equal(r0, r2)


def test_training_plans_with_its_own_candidates_and_horizon():
    # Data collection plans train_candidates x train_horizon model queries a step, the
    # test candidates x horizon.
    env = _limited(Drift())
    planner = _planner(env, horizon=6, candidates=30, train_horizon=3, train_candidates=7)
    train(planner, env, 200, seed=0)  # the random steps: the model is built at the last
    calls = []
    estimate = planner.model.estimate

    def counting(Z):
        calls.append(len(Z))
        return estimate(Z)

    planner.model.estimate = counting
    train(planner, env, 10, seed=1)
    assert calls == [7] * (10 * 3)
    calls.clear()
    evaluate(planner, env, 1, seed=2)
    assert calls == [30] * (25 * 6)


def test_refits_run_the_new_transitions_and_a_replay_sample(monkeypatch):
    import xcsrr

    orders = []
    fit = xcsrr.XCSRR.fit

    def recording(self, X, Y, order=None):
        orders.append((len(X), np.array(order)))
        return fit(self, X, Y, order)

    monkeypatch.setattr(xcsrr.XCSRR, "fit", recording)
    env = _limited(Drift())
    planner = _planner(env, random_steps=200, fit_every=100, fit_trials=3000,
                       refit_trials=500)
    train(planner, env, 400, seed=0)
    # the first fit fit_trials uniform trials; then refit_trials, every new transition
    # among them
    assert [(n, o.size) for n, o in orders] == [(200, 3000), (300, 500), (400, 500)]
    for (n, o), start in zip(orders[1:], (200, 300)):
        assert set(range(start, n)) <= set(o.tolist())
        assert o.min() >= 0 and o.max() < n and o[:start].size and np.any(o < start)
    # without refit_trials every fit is fit_trials uniform trials (the earlier schedule)
    orders.clear()
    train(_planner(env, random_steps=200, fit_every=100, fit_trials=3000), env, 300, seed=0)
    assert [(n, o.size) for n, o in orders] == [(200, 3000), (300, 3000)]


def test_bad_arguments_raise_clear_errors():
    env = _limited(Drift())
    with pytest.raises(TypeError, match="action space must be a gymnasium.spaces.Box"):
        ModelPlanner(env.observation_space, spaces.Discrete(3))
    with pytest.raises(ValueError, match="horizon must be >= 1"):
        _planner(env, horizon=0)
    with pytest.raises(ValueError, match="train_candidates must be >= 1"):
        _planner(env, train_candidates=0)
    with pytest.raises(ValueError, match="train_horizon must be >= 1"):
        _planner(env, train_horizon=0)
    with pytest.raises(ValueError, match="refit_trials must be >= 1"):
        _planner(env, refit_trials=0)
    with pytest.raises(ValueError, match="noise must be finite and >= 0"):
        _planner(env, noise=-0.1)
    unbounded = spaces.Box(-np.inf, np.inf, (1,), np.float64)
    with pytest.raises(ValueError, match="action space must have finite bounds"):
        ModelPlanner(env.observation_space, unbounded)
    planner = _planner(env)
    with pytest.raises(RuntimeError, match="no model yet"):
        evaluate(planner, env, 1)
    with pytest.raises(RuntimeError, match="no transitions seen yet"):
        planner.fit()
    with pytest.raises(ValueError, match="the agent has 1 inputs .* 2 components"):
        train(planner, _limited(TwoInputs()), 10)
    assert planner.transitions == 0


class TwoInputs(Drift):
    def __init__(self):
        super().__init__()
        self.observation_space = spaces.Box(-1.0, 1.0, (2,), np.float64)


def test_readme_quotes_the_pendulum_results_file():
    import json
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[1]
    doc = json.loads((root / "docs" / "bench" / "pendulum.json").read_text())
    s = doc["summary"]
    assert s["learner"] == "ModelPlanner" and s["seeds"] == [0, 1, 2, 3, 4]
    # the goal of the results file's figure: -400 or better, every seed above random
    assert s["mean_test_return"] >= -400.0
    assert all(r["test_return"] > s["random_test_return"] for r in doc["seeds"])
    readme = " ".join((root / "README.md").read_text().split())
    assert f"mean greedy return {s['mean_test_return']} " in readme
    assert f"random {s['random_test_return']})" in readme


def test_docs_quote_the_pendulum_moonshot_results_file():
    import json
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[1]
    s = json.loads((root / "docs" / "bench" / "pendulum_3000.json").read_text())["summary"]
    sac = json.loads((root / "docs" / "bench" / "pendulum_sac_5000.json").read_text())["summary"]
    assert s["learner"] == "ModelPlanner" and s["seeds"] == [0, 1, 2, 3, 4]
    assert s["planner_options"] == {} and s["steps"] == 3000
    # the moonshot: SAC's level (-200) at less than a tenth of SAC's training CPU
    assert s["mean_test_return"] >= -200.0
    assert s["median_train_cpu_seconds"] < sac["median_train_cpu_seconds"] / 10
    readme = " ".join((root / "README.md").read_text().split())
    doc = " ".join((root / "docs" / "algorithm.md").read_text().split())
    for text in (readme, doc):
        assert f"{s['mean_test_return']} at {s['median_train_cpu_seconds']} CPU s" in text \
            or f"**{s['mean_test_return']}**" in text
    assert f"**{s['median_train_cpu_seconds']} CPU s of training a seed**" in doc


def test_a_transition_outside_the_models_bounds_rebuilds_it():
    class Late(Drift):
        # the reward jumps to about 10 after 250 steps overall
        n = 0

        def step(self, a):
            obs, r, term, trunc, info = super().step(a)
            Late.n += 1
            return obs, r + 10.0 * (Late.n > 250), term, trunc, info

    env = _limited(Late())
    planner = _planner(env, random_steps=200, fit_every=100)
    train(planner, env, 200, seed=0)
    first = planner.model
    assert first.action_bounds[1, 1] < 1.0  # the reward's bound from -|p| alone
    train(planner, env, 100, seed=1)
    # the fit at 300 transitions built a new model that can predict the new reward
    assert planner.model is not first and planner.model.action_bounds[1, 1] > 10.0
    again = planner.model
    train(planner, env, 100, seed=2)  # nothing new outside: the model is refitted
    assert planner.model is again
