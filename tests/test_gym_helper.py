# SPDX-License-Identifier: MIT
"""xcsrr.rl: training and evaluating an agent on Gymnasium environments."""

import gymnasium as gym
import numpy as np
import pytest
import xcsrr
from gymnasium import spaces
from xcsrr.rl import evaluate, evaluate_policy, random_returns, train


class Target(gym.Env):
    """One step per episode: observe x in [-1, 1], act a in [-1, 1], reward -|a - g(x)|
    with g(x) = 0.8 x (the best action is known)."""

    def __init__(self):
        self.observation_space = spaces.Box(-1.0, 1.0, (1,), np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (1,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x = self.np_random.uniform(-1.0, 1.0, 1).astype(np.float32)
        return self.x, {}

    def step(self, a):
        r = -abs(float(a[0]) - 0.8 * float(self.x[0]))
        return self.x, r, True, False, {}


class Drift(gym.Env):
    """A point on [-1, 1] moved by the action; never terminates (TimeLimit truncates)."""

    def __init__(self):
        self.observation_space = spaces.Box(-1.0, 1.0, (2,), np.float64)
        self.action_space = spaces.Box(-0.5, 0.5, (1,), np.float64)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.p = self.np_random.uniform(-1.0, 1.0)
        return np.array([self.p, 0.0]), {}

    def step(self, a):
        self.p = float(np.clip(self.p + 0.2 * a[0], -1.0, 1.0))
        return np.array([self.p, 0.0]), -abs(self.p), False, False, {}


def _agent(env, seed=0):
    return xcsrr.XCSRR.from_spaces(env.observation_space, env.action_space, seed=seed)


def test_greedy_return_beats_random_on_a_known_target():
    env = Target()
    agent = _agent(env)
    before = agent.to_bytes()
    rand = random_returns(env, 200, seed=1).mean()
    train_returns = train(agent, env, 3000, seed=0)
    assert train_returns.shape == (3000,)  # one episode a step
    test = evaluate(agent, env, 200, seed=1).mean()
    # Measured: uniform random actions -0.602 on these 200 episodes; the greedy policy
    # after 3000 steps -0.018 (agent seed 0; -0.029 the worst of seeds 0-4): a 2x margin.
    assert -0.66 < rand < -0.54
    assert test > -0.06
    assert agent.to_bytes() != before


def test_evaluate_leaves_the_agent_unchanged_and_is_repeatable():
    env = Target()
    agent = _agent(env)
    train(agent, env, 500, seed=0)
    data = agent.to_bytes()
    a, b = evaluate(agent, env, 20, seed=3), evaluate(agent, env, 20, seed=3)
    np.testing.assert_array_equal(a, b)
    assert agent.to_bytes() == data


def test_evaluate_policy_scores_any_callable_on_evaluates_episodes():
    env = Target()
    # The exact policy scores 0; the zero action -0.8 |x| on the episodes' own inputs (the
    # first reset seeded, the rest continuing its stream, as evaluate runs them).
    np.testing.assert_array_equal(
        evaluate_policy(lambda o: np.array([0.8 * float(o[0])]), env, 5, seed=2), np.zeros(5))
    xs = [env.reset(seed=2)[0][0]] + [env.reset()[0][0] for _ in range(4)]
    np.testing.assert_allclose(evaluate_policy(lambda o: np.zeros(1), env, 5, seed=2),
                               [-0.8 * abs(float(x)) for x in xs], rtol=1e-12)
    agent = _agent(env)
    train(agent, env, 300, seed=0)

    def greedy(o):  # as evaluate applies it: in the action space's dtype
        return agent.act(o, explore=False, learn=False).astype(np.float32)

    np.testing.assert_array_equal(evaluate_policy(greedy, env, 20, 4),
                                  evaluate(agent, env, 20, seed=4))
    with pytest.raises(TypeError, match="policy must be a callable"):
        evaluate_policy(np.zeros(1), env, 1)
    with pytest.raises(ValueError, match="episodes must be >= 1"):
        evaluate_policy(lambda o: np.zeros(1), env, 0)


def test_same_seeds_same_agent_and_returns():
    def run(seed):
        env = Target()
        agent = _agent(env)
        return train(agent, env, 400, seed=seed), agent.to_bytes()

    (r0, b0), (r1, b1), (r2, b2) = run(0), run(0), run(1)
    np.testing.assert_array_equal(r0, r1)
    assert b0 == b1
    assert b0 != b2 and not np.array_equal(r0, r2)


def test_time_limit_truncation_and_the_cut_at_the_budget():
    env = gym.wrappers.TimeLimit(Drift(), max_episode_steps=25)
    agent = _agent(env)
    # 110 steps: four truncated episodes, the fifth cut by the budget (not returned)
    returns = train(agent, env, 110, seed=0)
    assert returns.shape == (4,)
    assert np.all(returns < 0) and np.all(returns >= -25)
    # no action set is left waiting for credit: a learning act() does not warn
    agent.act(np.zeros(2))
    agent.reward(0.0, done=True)
    test = evaluate(agent, env, 3, seed=0)
    assert test.shape == (3,)


def test_max_episode_steps_bounds_an_endless_test_episode():
    env = Drift()
    agent = _agent(env)
    train(agent, gym.wrappers.TimeLimit(Drift(), max_episode_steps=10), 50, seed=0)
    ret = evaluate(agent, env, 2, seed=0, max_episode_steps=7)
    assert ret.shape == (2,)
    assert np.all(ret >= -7) and np.all(ret < 0)


def test_bad_pairs_and_arguments_raise_clear_errors():
    env = Target()
    agent = _agent(env)
    data = agent.to_bytes()

    class DiscreteActions(Target):
        def __init__(self):
            super().__init__()
            self.action_space = spaces.Discrete(3)

    with pytest.raises(TypeError, match="action space must be a gymnasium.spaces.Box"):
        train(agent, DiscreteActions(), 10)
    with pytest.raises(TypeError, match="action space must be a gymnasium.spaces.Box"):
        random_returns(DiscreteActions(), 1)
    with pytest.raises(ValueError, match="the agent has 2 inputs .* 1 components"):
        train(_agent(Drift()), env, 10)
    two = xcsrr.XCSRR([[-1, 1]], [[-1, 1], [-1, 1]], seed=0)
    with pytest.raises(ValueError, match="2 action components .* have 1"):
        evaluate(two, env, 1)
    wide = xcsrr.XCSRR([[-1, 1]], [[-2, 2]], seed=0)
    with pytest.raises(ValueError, match="reach outside the environment's action space"):
        train(wide, env, 10)
    with pytest.raises(TypeError, match="agent must be an xcsrr.XCSRR"):
        train(object(), env, 10)
    with pytest.raises(ValueError, match="steps must be >= 1"):
        train(agent, env, 0)
    with pytest.raises(TypeError, match="steps must be an integer"):
        train(agent, env, 10.0)
    with pytest.raises(ValueError, match="episodes must be >= 1"):
        evaluate(agent, env, 0)
    with pytest.raises(ValueError, match="seed must be in"):
        train(agent, env, 10, seed=-1)
    vec = gym.vector.SyncVectorEnv([Target, Target])
    with pytest.raises(TypeError, match="not a vector environment"):
        train(agent, vec, 10)
    assert agent.to_bytes() == data


def test_readme_example_runs(capsys):
    import pathlib
    import re

    text = (pathlib.Path(__file__).resolve().parents[1] / "README.md").read_text()
    block = re.search(r"<!-- rl-helper-example -->\s*```python\n(.*?)```", text, re.S)
    assert block, "README.md has no xcsrr.rl example"
    exec(compile(block.group(1), "README.md", "exec"), {"__name__": "readme"})
    greedy, rand = map(float, capsys.readouterr().out.split())
    # Measured -953.6 (greedy after 20k steps, agent seed 0; -1092.6 with one-step
    # credit, q_window=1; -1331.9 without the edge step too, edge_step=0; -1156.8 when
    # the test was written) and -1224.0 (random) on these 10 episodes: 20k steps are too
    # few to learn the swing, a Pendulum return in range, about 10% either side.
    assert -1050 < greedy < -860 and -1340 < rand < -1100


def test_an_interrupt_leaves_the_agent_usable():
    class Interrupted(Target):
        steps = 0

        def step(self, a):
            self.steps += 1
            if self.steps == 50:
                raise KeyboardInterrupt
            return super().step(a)

    env = Interrupted()
    agent = _agent(env)
    with pytest.raises(KeyboardInterrupt):
        train(agent, env, 100, seed=0)
    assert evaluate(agent, env, 2, seed=0).shape == (2,)
    # only the action set in flight lost its credit, and the next learning act says so
    with pytest.warns(xcsrr.agent.CreditDroppedWarning):
        assert train(agent, env, 10, seed=0).shape == (10,)


def test_from_spaces_names_a_space_it_cannot_bound():
    # A new user's first env is often CartPole: a Discrete action and unbounded velocities.
    box = spaces.Box(-1.0, 1.0, (2,), np.float64)
    with pytest.raises(TypeError, match="action_space must be a gymnasium.spaces.Box"):
        xcsrr.XCSRR.from_spaces(box, spaces.Discrete(2), seed=0)
    with pytest.raises(TypeError, match="observation_space must be a gymnasium.spaces.Box"):
        xcsrr.XCSRR.from_spaces(spaces.Discrete(4), box, seed=0)
    cart = gym.make("CartPole-v1").observation_space  # inf in components 1 and 3
    with pytest.raises(ValueError, match=r"observation_space is unbounded in components "
                                         r"\[1, 3\].*the range you expect"):
        xcsrr.XCSRR.from_spaces(cart, box, seed=0)
    half = spaces.Box(np.array([0.0, -np.inf]), np.array([1.0, 1.0]), dtype=np.float64)
    with pytest.raises(ValueError, match=r"action_space is unbounded in components \[1\]"):
        xcsrr.XCSRR.from_spaces(box, half, seed=0)
    agent = xcsrr.XCSRR.from_spaces(box, spaces.Box(-2.0, 3.0, (1,), np.float32), seed=0)
    assert agent.input_bounds.tolist() == [[-1, 1], [-1, 1]]
    assert agent.action_bounds.tolist() == [[-2, 3]]


def test_from_spaces_names_a_space_whose_bounds_xcsrr_cannot_take():
    # Finite bounds can still be unusable: a component fixed at one value (low == high),
    # no component at all, or beyond MAX_BOUND; the message names the space and the
    # components, not the input_bounds the caller never passed.
    box = spaces.Box(-1.0, 1.0, (2,), np.float64)
    fixed = spaces.Box(np.array([0.0, 0.5, 0.0]), np.array([1.0, 0.5, 1.0]), dtype=np.float64)
    with pytest.raises(ValueError, match=r"observation_space has low == high in components "
                                         r"\[1\]"):
        xcsrr.XCSRR.from_spaces(fixed, box, seed=0)
    with pytest.raises(ValueError, match=r"action_space has low == high in components \[1\]"):
        xcsrr.XCSRR.from_spaces(box, fixed, seed=0)
    with pytest.raises(ValueError, match="observation_space has no components"):
        xcsrr.XCSRR.from_spaces(spaces.Box(0.0, 1.0, (0,), np.float64), box, seed=0)
    huge = spaces.Box(np.array([0.0, -1e200]), np.array([1.0, 1e200]), dtype=np.float64)
    with pytest.raises(ValueError, match=r"action_space's bounds exceed MAX_BOUND .* in "
                                         r"components \[1\]"):
        xcsrr.XCSRR.from_spaces(box, huge, seed=0)
