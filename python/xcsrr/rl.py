# SPDX-License-Identifier: MIT
"""Training and evaluating an ``XCSRR`` agent on a Gymnasium environment.

Any single (not vector) environment with a ``Box`` observation space and a ``Box``
action space works; build the agent from its spaces::

    import gymnasium as gym, xcsrr
    from xcsrr.rl import train, evaluate
    env = gym.make("Pendulum-v1")
    agent = xcsrr.XCSRR.from_spaces(env.observation_space, env.action_space, seed=0)
    train_returns = train(agent, env, steps=20_000, seed=0)
    test_returns = evaluate(agent, env, episodes=10, seed=1)

Credit is multi-step: every step is ``agent.act(obs)`` then ``agent.reward(r, ...)``;
``terminated`` ends the episode (``done=True``: the last action set gets ``r`` alone),
``truncated`` (Gymnasium's ``TimeLimit``) bootstraps on the observation the episode was
cut at (``truncated=True, next_x=obs``), and any other step is credited with
``r + gamma * max(PA)`` of the next step. Evaluation episodes are pure test steps
(``act(obs, explore=False, learn=False)``): they leave the agent unchanged.

The environment's randomness comes from ``seed`` (``env.reset(seed=seed)`` at the first
episode, the environment's own stream after); the agent's comes from its own seed. So an
agent of a given seed, trained with a given ``seed``, is the same agent every time.
Every loop is bounded (``steps`` in training, ``max_episode_steps`` per test episode).
"""

from __future__ import annotations

from typing import Any, Tuple

import numpy as np

from . import _check
from .agent import XCSRR

__all__ = ["train", "evaluate", "random_returns"]

#: The longest test episode when the environment never ends one by itself.
MAX_EPISODE_STEPS = 100_000


def _spaces(env: Any) -> Tuple[Any, Any]:
    """The Box observation and action spaces of a single environment, or a clear error."""
    from gymnasium import spaces
    from gymnasium.vector import VectorEnv

    if isinstance(env, VectorEnv):
        raise TypeError("a single Gymnasium environment is needed, not a vector environment")
    obs, act = getattr(env, "observation_space", None), getattr(env, "action_space", None)
    if not isinstance(act, spaces.Box):
        raise TypeError(f"the environment's action space must be a gymnasium.spaces.Box, "
                        f"got {act!r}")
    if not isinstance(obs, spaces.Box):
        raise TypeError(f"the environment's observation space must be a "
                        f"gymnasium.spaces.Box, got {obs!r}")
    return obs, act


def _check_pair(agent: Any, env: Any) -> Any:
    """The action space, once the agent is checked to fit the environment."""
    if not isinstance(agent, XCSRR):
        raise TypeError(f"agent must be an xcsrr.XCSRR, got {type(agent).__name__}")
    obs, act = _spaces(env)
    n_obs, n_act = int(np.prod(obs.shape)), int(np.prod(act.shape))
    if agent.n_inputs != n_obs:
        raise ValueError(f"the agent has {agent.n_inputs} inputs but the environment's "
                         f"observations have {n_obs} components (shape {obs.shape})")
    if agent.n_actions != n_act:
        raise ValueError(f"the agent has {agent.n_actions} action components but the "
                         f"environment's actions have {n_act} (shape {act.shape})")
    lo, hi = np.asarray(act.low, float).ravel(), np.asarray(act.high, float).ravel()
    ab = agent.action_bounds
    if np.any(ab[:, 0] < lo) or np.any(ab[:, 1] > hi):
        raise ValueError(f"the agent's action bounds {ab.tolist()} reach outside the "
                         f"environment's action space [{lo.tolist()}, {hi.tolist()}]")
    return act


def _count(value: Any, name: str) -> int:
    n = _check.integer(value, name)
    if n < 1:
        raise ValueError(f"{name} must be >= 1, got {n}")
    return n


def _obs(o: Any) -> np.ndarray:
    return np.asarray(o, dtype=np.float64).ravel()


def _action(a: np.ndarray, act: Any) -> np.ndarray:
    return np.asarray(a, dtype=act.dtype).reshape(act.shape)


def train(agent: XCSRR, env: Any, steps: int, seed: int = 0) -> np.ndarray:
    """Train ``agent`` on ``env`` for ``steps`` environment steps.

    Returns the undiscounted return of every episode that ended (terminated or
    truncated) within the budget, in order, as float64. An episode still running when
    the budget ends is cut there: its last action set bootstraps on the observation
    reached (as a truncation), and its partial return is not in the result. An
    interrupt (Ctrl-C) leaves the agent usable: only the action set in flight goes
    without credit (the next learning ``act`` warns ``CreditDroppedWarning``).
    """
    act = _check_pair(agent, env)
    steps = _count(steps, "steps")
    seed = _check.seed(seed)
    returns = []
    obs, _ = env.reset(seed=seed)
    ret = 0.0
    for t in range(steps):
        a = agent.act(_obs(obs))
        obs, r, terminated, truncated, _ = env.step(_action(a, act))
        r = float(r)
        ret += r
        if terminated:
            agent.reward(r, done=True)
        elif truncated or t == steps - 1:
            agent.reward(r, truncated=True, next_x=_obs(obs))
        else:
            agent.reward(r)
        if terminated or truncated:
            returns.append(ret)
            ret = 0.0
            if t < steps - 1:
                obs, _ = env.reset()
    return np.asarray(returns, dtype=np.float64)


def evaluate(agent: XCSRR, env: Any, episodes: int, seed: int = 0,
             max_episode_steps: int = MAX_EPISODE_STEPS) -> np.ndarray:
    """The greedy returns of ``episodes`` test episodes, without learning.

    Every step is ``agent.act(obs, explore=False, learn=False)``: no exploration, no
    covering, no update; the agent is left as it was. An episode ends when the
    environment terminates or truncates it, or after ``max_episode_steps`` steps.
    """
    act = _check_pair(agent, env)
    return _episodes(env, episodes, seed, max_episode_steps,
                     lambda o: _action(agent.act(_obs(o), explore=False, learn=False), act))


def random_returns(env: Any, episodes: int, seed: int = 0,
                   max_episode_steps: int = MAX_EPISODE_STEPS) -> np.ndarray:
    """The returns of uniform random actions (``env.action_space.sample()``), the baseline.

    With the same ``seed`` the episodes start where ``evaluate``'s do; the actions are
    drawn from a stream derived from ``seed`` (not the environment's own, which
    ``reset(seed=seed)`` seeds the same way as the action space's).
    """
    _, act = _spaces(env)
    stream = np.random.SeedSequence(_check.seed(seed), spawn_key=(1,))
    act.seed(int(stream.generate_state(1, np.uint64)[0]))
    return _episodes(env, episodes, seed, max_episode_steps, lambda o: act.sample())


def _episodes(env: Any, episodes: int, seed: int, max_episode_steps: int,
              policy: Any) -> np.ndarray:
    episodes = _count(episodes, "episodes")
    max_episode_steps = _count(max_episode_steps, "max_episode_steps")
    seed = _check.seed(seed)
    returns = np.zeros(episodes)
    for e in range(episodes):
        obs, _ = env.reset(seed=seed) if e == 0 else env.reset()
        for _ in range(max_episode_steps):
            obs, r, terminated, truncated, _ = env.step(policy(obs))
            returns[e] += float(r)
            if terminated or truncated:
                break
    return returns
