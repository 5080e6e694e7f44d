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
    # and with held actions and coloured noise
    env = _limited(Drift())
    twice = [train(_planner(env, seed=3, hold=2, noise_beta=1.0), env, 300, seed=3)
             for _ in range(2)]
    np.testing.assert_array_equal(*twice)


def _count_queries(planner):
    """Wraps the planner's model so that each batch of queries appends its row count to
    the returned list."""
    calls = []
    estimate = planner.model.estimate

    def counting(Z):
        calls.append(len(Z))
        return estimate(Z)

    planner.model.estimate = counting
    return calls


def test_training_plans_with_its_own_candidates_and_horizon():
    # Data collection plans train_candidates x train_horizon model queries a step, the
    # test candidates x horizon.
    env = _limited(Drift())
    planner = _planner(env, horizon=6, candidates=30, train_horizon=3, train_candidates=7)
    train(planner, env, 200, seed=0)  # the random steps: the model is built at the last
    calls = _count_queries(planner)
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
    with pytest.raises(ValueError, match="hold must be >= 1"):
        _planner(env, hold=0)
    with pytest.raises(TypeError, match="hold"):
        _planner(env, hold=2.5)
    # params: a dict ("abc" failed in dict() with "dictionary update sequence element")
    for bad in ("abc", 5, [("mu", 0.1)]):
        with pytest.raises(TypeError, match="params must be a dict of xcsrr.Params values"):
            _planner(env, params=bad)
    with pytest.raises(ValueError, match="unknown parameter 'bogus'"):
        _planner(env, params={"bogus": 1})
    assert _planner(env, params={"mu": 0.1}).params.mu == 0.1
    # N in params was silently replaced by the N argument
    with pytest.raises(ValueError, match="params must not hold N"):
        _planner(env, params={"N": 50})
    # Finite space bounds are the model's input bounds: beyond MAX_BOUND the first fit
    # failed, after the random steps ("input_bounds must lie within").
    big = spaces.Box(-1e200, 1e200, (1,), np.float64)
    with pytest.raises(ValueError, match="observation space's finite bounds must lie within"):
        ModelPlanner(big, env.action_space)
    with pytest.raises(ValueError, match="action space's finite bounds must lie within"):
        ModelPlanner(env.observation_space, big)
    assert ModelPlanner(spaces.Box(-np.inf, np.inf, (1,)), env.action_space).n_inputs == 1
    # A rollout of horizon * hold steps, each a model query per candidate: at most
    # MAX_EPISODE_STEPS (hold 10**9 planned 2e10 queries a decision).
    from xcsrr.rl import MAX_EPISODE_STEPS
    for kw in ({"hold": 10**9}, {"hold": 10**30}, {"horizon": 10**6},
               {"train_horizon": 2, "hold": MAX_EPISODE_STEPS}):
        with pytest.raises(ValueError, match="hold .the steps a planned rollout covers. "
                                             "must be at most MAX_EPISODE_STEPS"):
            _planner(env, **kw)
    assert _planner(env, horizon=1, train_horizon=1, hold=MAX_EPISODE_STEPS).hold == \
        MAX_EPISODE_STEPS
    for bad in (-0.5, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="noise_beta must be finite and >= 0"):
            _planner(env, noise_beta=bad)
    with pytest.raises(TypeError, match="noise_beta"):
        _planner(env, noise_beta="pink")
    # A spectrum that overflows on the noise's lengths (a stretch of NOISE_STRETCH = 1000
    # values: beyond beta 102.8) is refused at construction; before, the random steps
    # were NaN actions sent to the environment (beta 1e300) or a noise of 0 (110).
    for bad in (110.0, 1e300):
        with pytest.raises(ValueError, match="noise_beta .* is too large"):
            _planner(env, noise_beta=bad)
    assert _planner(env, noise_beta=100.0).noise_beta == 100.0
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


def test_docs_quote_the_mountaincar_results_file():
    import json
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[1]
    doc = json.loads((root / "docs" / "bench" / "mountaincar_planner.json").read_text())
    s = doc["summary"]
    assert s["env"] == "MountainCarContinuous-v0" and s["seeds"] == [0, 1, 2]
    assert s["planner_options"] == {"hold": 5, "noise_beta": 1.0} and s["steps"] == 5000
    # Gymnasium's threshold (90) on the mean, and clearly above the zero action on every seed
    assert s["mean_test_return"] >= 90.0
    assert all(r["test_return"] > 50.0 for r in doc["seeds"])
    text = " ".join((root / "docs" / "learning_suite.md").read_text().split())
    assert f"**{s['mean_test_return']}** (per seed " + ", ".join(
        str(r["test_return"]) for r in doc["seeds"]) + ";" in text
    assert f"{s['median_train_cpu_seconds']} CPU s of training a seed" in text
    assert f"{s['median_test_cpu_seconds']} s for the 5 test episodes" in text


class Ledge(gym.Env):
    """A point moved by 0.05 a step, a cost 0.05 a^2 on the action, +5 and the end of
    the episode at p >= 0.9: doing nothing costs least until the ledge has been seen,
    which white noise around a standing point does not reach in 60 steps."""

    def __init__(self):
        self.observation_space = spaces.Box(-1.0, 1.0, (1,), np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, (1,), np.float64)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.p = self.np_random.uniform(-0.2, 0.2)
        return np.array([self.p]), {}

    def step(self, a):
        a = float(a[0])
        self.p = float(np.clip(self.p + 0.05 * a, -1.0, 1.0))
        done = self.p >= 0.9
        return np.array([self.p]), -0.05 * a * a + 5.0 * done, done, False, {}


def _ledge_return(seed, **kw):
    env = _limited(Ledge(), 60)
    kw = {"horizon": 8, "candidates": 40, "train_horizon": 8, "train_candidates": 20,
          "noise": 0.3, "random_steps": 300, "fit_every": 150, "fit_trials": 3000,
          "N": 300, **kw}
    planner = ModelPlanner(env.observation_space, env.action_space, seed=seed, **kw)
    train(planner, env, 900, seed=seed)
    return evaluate(planner, env, 10, seed=99).mean()


def test_held_actions_and_pink_noise_reach_a_sparse_goal():
    # Measured (10 test episodes; random actions -0.96): hold 5 and pink noise 4.16 to
    # 4.28 on seeds 0-4; on seed 0 white noise -0.17 (4 of seeds 0-4 never reach the
    # ledge), hold 5 alone -0.39, pink noise alone -0.58: both are needed here.
    for seed in (0, 1):
        assert _ledge_return(seed, hold=5, noise_beta=1.0) > 4.0
    assert _ledge_return(0) < 0.0
    assert _ledge_return(0, hold=5) < 0.0
    assert _ledge_return(0, noise_beta=1.0) < 0.0


def test_coloured_noise_has_unit_variance_and_its_spectrum():
    from xcsrr.rl import coloured_noise

    # beta 0 is the generator's white noise itself
    a = coloured_noise(np.random.default_rng(4), 0.0, 7, 3)
    np.testing.assert_array_equal(a, np.random.default_rng(4).standard_normal((7, 3)))

    def lag1(x):
        return float(np.mean([np.corrcoef(c[:-1], c[1:])[0, 1] for c in x.T]))

    rng = np.random.default_rng(0)
    white, pink, red = (coloured_noise(rng, b, 1000, 200) for b in (0.0, 1.0, 2.0))
    # Measured: the variance within a sequence 1.00, 1.02, 0.96 (all values, with the
    # sequences' means: 1.00, 1.10, 1.27); lag-1 autocorrelations 0.00, 0.75, 0.99.
    for x in (white, pink, red):
        assert x.shape == (1000, 200) and abs(x.var(0).mean() - 1.0) < 0.1
    assert abs(lag1(white)) < 0.02
    assert 0.65 < lag1(pink) < 0.85
    assert lag1(red) > 0.95
    # the spectrum: pink's power per octave is about flat, white's doubles
    def octave_power(x, lo):
        p = np.abs(np.fft.rfft(x, axis=0)) ** 2
        return p[lo:2 * lo].sum(0).mean()
    assert 0.7 < octave_power(pink, 128) / octave_power(pink, 16) < 1.4
    assert 6.0 < octave_power(white, 128) / octave_power(white, 16) < 10.0
    assert coloured_noise(rng, 1.0, 1, 2).shape == (1, 2)
    with pytest.raises(ValueError, match="beta must be finite and >= 0"):
        coloured_noise(rng, -1.0, 10)
    with pytest.raises(ValueError, match="n must be >= 1"):
        coloured_noise(rng, 1.0, 0)



def test_coloured_noise_refuses_a_spectrum_that_overflows():
    from xcsrr.rl import coloured_noise

    # n**beta is the largest power of the spectrum: below 1e308 the noise is drawn (beta 100
    # on 1000 values: 1e300, a sequence of unit variance, measured 1.2 over 2 sequences),
    # beyond it the sums overflowed to a noise of 0 (beta 110) or NaN (beta 210, 1e300).
    rng = np.random.default_rng(0)
    x = coloured_noise(rng, 100.0, 1000, 2)
    assert np.all(np.isfinite(x)) and 0.3 < x.std() < 3.0
    before = rng.bit_generator.state
    for beta in (110.0, 210.0, 1e300):
        with pytest.raises(ValueError, match="too large for 1000 values"):
            coloured_noise(rng, beta, 1000, 2)
    assert rng.bit_generator.state == before  # nothing drawn
    assert np.all(np.isfinite(coloured_noise(rng, 110.0, 10)))  # 10**110: fine
    for bad in (None, 0, np.random.SeedSequence(0)):
        with pytest.raises(TypeError, match="rng must be a numpy.random.Generator"):
            coloured_noise(bad, 1.0, 10)

class Recording(gym.Wrapper):
    def __init__(self, env):
        super().__init__(env)
        self.actions = []

    def step(self, a):
        self.actions.append(float(a[0]))
        return self.env.step(a)


def test_held_actions_plan_every_hold_steps_over_hold_times_the_horizon():
    env = Recording(_limited(Drift(), 12))
    planner = _planner(env, horizon=4, candidates=6, train_horizon=2, train_candidates=5,
                       random_steps=204, hold=3)
    train(planner, env, 204, seed=0)  # random decisions, held 3 steps in each episode
    acts = np.array(env.actions).reshape(-1, 12)
    assert np.all(acts[:, 0::3] == acts[:, 1::3]) and np.all(acts[:, 0::3] == acts[:, 2::3])
    assert np.all(acts[:, 0::3][:, 1:] != acts[:, 0::3][:, :-1])
    calls = _count_queries(planner)
    env.actions.clear()
    train(planner, env, 12, seed=1)
    # 4 decisions (with the noise held too) of train_horizon 2 held 3 steps each
    assert calls == [5] * (4 * 2 * 3)
    acts = np.array(env.actions).reshape(4, 3)
    assert np.all(acts == acts[:, :1])
    calls.clear()
    evaluate(planner, env, 1, seed=2)
    assert calls == [6] * (4 * 4 * 3)


def test_coloured_random_steps_and_training_noise():
    env = Recording(_limited(Drift(), 1000))
    planner = _planner(env, random_steps=1000, noise_beta=1.0)
    train(planner, env, 1000, seed=0)
    a = np.array(env.actions)
    # centred on the middle of the action range, clipped into it, correlated in time
    # (measured lag-1 autocorrelation 0.70; uniform random steps about 0)
    assert np.all(np.abs(a) <= 0.5) and abs(a.mean()) < 0.15
    assert np.corrcoef(a[:-1], a[1:])[0, 1] > 0.5
    # the noise on planned actions: with a plan of 0 every step, the actions are the noise
    lag1 = {}
    for beta in (0.0, 1.0):
        planner = _planner(env, random_steps=200, noise_beta=beta, noise=0.3)
        train(planner, env, 200, seed=0)
        planner._plan = lambda x, rng, warm, train=False: (None, np.zeros(1), 1)
        env.actions.clear()
        train(planner, env, 1000, seed=1)
        a = np.array(env.actions)
        lag1[beta] = np.corrcoef(a[:-1], a[1:])[0, 1]
        assert 0.1 < a.std() < 0.2  # 0.3 of half the range (0.5): 0.15, a little clipped
    # measured 0.01 and 0.70
    assert abs(lag1[0.0]) < 0.1 and lag1[1.0] > 0.5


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


def test_a_transition_that_is_not_finite_is_refused_and_the_planner_kept():
    # A NaN or inf reward, or an observation beyond the model's bounds, was kept: every
    # later fit failed on it ("X and Y must be finite"), the first one with "action_bounds
    # must be finite" after the planner's bounds had been overwritten.
    class Bad(Drift):
        at, value, where = 0, 0.0, "reward"

        def step(self, a):
            obs, r, term, trunc, info = super().step(a)
            Bad.at -= 1
            if Bad.at == 0:
                if Bad.where == "reward":
                    r = Bad.value
                else:
                    obs = np.array([Bad.value])
            return obs, r, term, trunc, info

    env = _limited(Bad())
    for where, value in (("reward", np.inf), ("reward", np.nan), ("obs", np.nan),
                         ("obs", 1e300)):
        planner = _planner(env, random_steps=100, fit_every=50, fit_trials=500)
        train(planner, env, 100, seed=0)
        saved = (planner.model.to_bytes(), planner._lo.copy(), planner._ybounds.copy())
        Bad.at, Bad.value, Bad.where = 30, value, where
        with pytest.raises(ValueError, match="the environment gave a transition that is not "
                                             "finite or beyond"):
            train(planner, env, 100, seed=1)
        assert planner.transitions == 129 and planner.model.to_bytes() == saved[0]
        assert np.array_equal(planner._lo, saved[1])
        assert np.array_equal(planner._ybounds, saved[2])
        train(planner, env, 50, seed=2)  # the planner still trains
        assert planner.transitions == 179


def test_a_mixture_of_long_and_short_candidates_reaches_a_sparse_goal():
    # Without hold or pink noise set, the mixture's long candidates (held mix_hold
    # steps, pink along their decisions) and its coloured exploration episodes reach the
    # ledge that white short candidates alone do not (seed 0: -0.17 above); measured on
    # seeds 0-2: 4.18, 4.21, -0.28.
    for seed in (0, 1):
        assert _ledge_return(seed, mix=0.2) > 4.0
    # The mixture broken: long candidates that are no longer than the short ones and
    # white (mix_hold 1, mix_beta 0), and exploration all white: measured -0.19
    # on seed 0.
    assert _ledge_return(0, mix=0.2, mix_hold=1, mix_beta=0.0) < 0.0


def test_the_mixtures_rollouts_and_its_exploration():
    env = Recording(_limited(Drift(), 100))
    planner = _planner(env, horizon=4, candidates=10, train_horizon=3, train_candidates=5,
                       random_steps=200, mix=0.4, mix_hold=3)
    train(planner, env, 200, seed=0)  # random steps: episode 0 pink, episode 1 white
    a = np.array(env.actions).reshape(2, 100)

    def lag1(x):
        return np.corrcoef(x[:-1], x[1:])[0, 1]
    assert lag1(a[0]) > 0.5 and abs(lag1(a[1])) < 0.3
    calls = _count_queries(planner)
    train(planner, env, 1, seed=1)
    # 5 candidates, 2 of them long: all for 3 steps, the long ones for 3 * 3
    assert calls == [5] * 3 + [2] * 6
    calls.clear()
    evaluate(planner, env, 1, seed=2)
    assert calls == ([10] * 4 + [4] * 8) * 100
    # the same seed, the same actions
    twice = []
    for _ in range(2):
        env.actions.clear()
        p = _planner(env, seed=5, random_steps=100, mix=0.3)
        train(p, env, 300, seed=5)
        twice.append(list(env.actions) + list(evaluate(p, env, 2, seed=3)))
    assert twice[0] == twice[1]


def test_the_mixtures_exploration_alternates_across_calls_of_train():
    # Two calls of train of two episodes each explore as one call of four: pink, white,
    # pink, white (the episode that would follow the budget's last step is not begun, so
    # it does not take a turn of the alternation).
    def lag1(x):
        return np.corrcoef(x[:-1], x[1:])[0, 1]
    env = Recording(_limited(Drift(), 100))
    planner = _planner(env, random_steps=1000, mix=0.4, mix_hold=3)
    train(planner, env, 200, seed=0)
    train(planner, env, 200, seed=1)
    a = np.array(env.actions).reshape(4, 100)
    assert [lag1(e) > 0.5 for e in a] == [True, False, True, False]
    assert all(abs(lag1(e)) < 0.3 for e in a[1::2])


def test_the_mixtures_bad_input():
    env = _limited(Drift())
    for bad in (-0.1, 1.5, float("nan")):
        with pytest.raises(ValueError, match="mix .the share of long candidates. must be in"):
            _planner(env, mix=bad)
    with pytest.raises(TypeError, match="mix"):
        _planner(env, mix="half")
    with pytest.raises(ValueError, match="mix_hold must be >= 1"):
        _planner(env, mix=0.2, mix_hold=0)
    for bad in (-1.0, float("inf")):
        with pytest.raises(ValueError, match="mix_beta must be finite and >= 0"):
            _planner(env, mix=0.2, mix_beta=bad)
    with pytest.raises(ValueError, match="mix_beta .* is too large"):
        _planner(env, mix=0.2, mix_beta=1e300)
    from xcsrr.rl import MAX_EPISODE_STEPS
    with pytest.raises(ValueError, match="hold \\* mix_hold .the steps a long candidate's "
                                         "rollout covers. must be at most"):
        _planner(env, mix=0.2, horizon=10, mix_hold=MAX_EPISODE_STEPS)
    # the long candidates among k: the share rounded, at least one
    p = _planner(env, mix=0.01)
    assert p._long_candidates(40) == 1 and p._long_candidates(1) == 1
    assert _planner(env, mix=1.0)._long_candidates(40) == 40
    assert _planner(env)._long_candidates(40) == 0
