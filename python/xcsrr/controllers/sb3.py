# SPDX-License-Identifier: MIT
"""Stable-Baselines3 controllers: ``sac`` and ``ppo`` through the classifier controllers'
command path (a decision every ``decision`` control steps, rewarded with the mean reward
over them; the command through a ``lag``-step first-order lag: ``xcsrr.envs.wrappers``).

They learn online on the caller's plant with the same budget of control steps as the
other learners: ``train(plant, steps)`` makes ``steps // decision`` agent steps (and one
shorter last decision for the rest), continuing the learned state, the replay buffer
(SAC) or the partial rollout (PPO) across calls. Observations are divided by the
plant's observation bounds; the reward is the plant's (as the classifiers'). CPU torch,
one thread (``torch.set_num_threads(1)``, process-wide), deterministic from the seed.
Needs the optional extra: ``pip install 'xcsrr[sac]'``.
"""

from __future__ import annotations

import io
from typing import Any, Callable, Dict, Optional

import numpy as np

from .. import sim
from ._base import Controller, check_options, new_trace, record

NAMES = ("sac", "ppo")
# SAC: Stable-Baselines3's defaults but for the discount (decisions of 150 ms: the
# moment answers the command within a few). PPO: rollouts short enough to update
# within the paper's budget (1100 decisions).
ALGO_DEFAULTS = {
    "sac": {"gamma": 0.9},
    "ppo": {"gamma": 0.9, "n_steps": 50, "batch_size": 25, "n_epochs": 10},
}
DEFAULTS = {"decision": 30, "lag": 60.0, "algo": None}


def _import_sb3():
    try:
        import stable_baselines3
        import torch
    except ImportError:
        raise ImportError("the sac and ppo controllers need stable-baselines3 and torch: "
                          "pip install 'xcsrr[sac]'") from None
    return stable_baselines3, torch


def _attached_env(spec: Any, scale: np.ndarray):
    import gymnasium as gym
    from gymnasium import spaces

    class Attached(gym.Env):
        """The caller's plant as an environment: ``reset`` does not reset it (training
        continues the plant's sequence), ``step`` records the trace of the train call."""

        def __init__(self) -> None:
            one = np.ones(spec.n_obs, np.float32)
            self.observation_space = spaces.Box(-one, one, dtype=np.float32)
            self.action_space = spaces.Box(-1.0, 1.0, shape=(spec.n_act,), dtype=np.float32)
            self.plant: Any = None
            self.trace: Optional[Dict[str, np.ndarray]] = None
            self.k = 0
            self._buf = np.zeros(spec.n_obs + sim.STEP_INFO_SIZE)

        def observation(self) -> np.ndarray:
            return (np.asarray(self.plant.observe()) / scale).astype(np.float32)

        def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
            super().reset(seed=seed)
            return self.observation(), {}

        def step(self, u: Any):
            tr, k, b = self.trace, self.k, self._buf
            if tr is None or k >= len(tr["reward"]):
                raise RuntimeError("the training plant was stepped beyond its budget")
            u = np.ascontiguousarray(u, dtype=np.float64)
            o = self.plant.observe()
            r = self.plant.step_into(u, b)
            record(tr, k, self.plant, u, r, b)
            tr["obs"][k] = o
            self.k = k + 1
            return (b[:spec.n_obs] / scale).astype(np.float32), r, False, False, {}

    return Attached()


class SB3Controller(Controller):
    """SAC or PPO (Stable-Baselines3, ``MlpPolicy``) on the plant through the command
    path. Options: ``decision`` (30 control steps), ``lag`` (60 control steps), ``algo``
    (a dict of keyword arguments of the algorithm, over ``ALGO_DEFAULTS``)."""

    learns = True
    causal = True

    def __init__(self, name: str, plant_factory: Callable[[], Any], seed: int,
                 **options: Any) -> None:
        if name not in NAMES:
            raise ValueError(f"unknown SB3 controller {name!r}")
        super().__init__(plant_factory, seed)
        self.name = name
        opt = check_options(name, options, DEFAULTS)
        algo = dict(ALGO_DEFAULTS[name])
        if opt["algo"] is not None:
            if not isinstance(opt["algo"], dict):
                raise ValueError("algo must be a dict of algorithm keyword arguments")
            algo.update(opt["algo"])
        self.options = dict(opt, algo=algo)
        sb3, torch = _import_sb3()
        from ..envs.wrappers import ControlPath

        torch.set_num_threads(1)
        torch.manual_seed(self.seed)
        plant = plant_factory()
        self.scale = np.maximum(np.abs(np.asarray(plant.obs_high, float)), 1e-9)
        self._env = _attached_env(self.spec, self.scale)
        self._env.plant = plant
        self.path = ControlPath(self._env, decision=opt["decision"], lag=opt["lag"])
        self.decision, self.lag = self.path.decision, self.path.lag
        if name == "sac":
            cls = sb3.SAC
        else:
            cls = sb3.PPO
            algo.setdefault("rollout_buffer_class", _chunked_buffer(sb3))
        try:
            self.model = cls("MlpPolicy", self.path, seed=self.seed, device="cpu", verbose=0,
                             **algo)
        except TypeError as exc:
            raise ValueError(f"{name}: {exc}") from None
        # A logger with no output: SB3's default makes a folder in the temporary
        # directory at every learn() call (44 a training run).
        from stable_baselines3.common.logger import Logger
        self.model.set_logger(Logger(folder=None, output_formats=[]))

    def _learn(self, n: int) -> None:
        # n agent steps of learning, continuing the previous calls.
        m = self.model
        if self.name == "sac":
            m.learn(n, reset_num_timesteps=False)
            return
        total, callback = m._setup_learn(n, None, reset_num_timesteps=False)
        callback.on_training_start(locals(), globals())
        buf, left = m.rollout_buffer, n
        while left > 0:
            k = min(left, m.n_steps if buf.full else m.n_steps - buf.pos)
            m.collect_rollouts(m.env, callback, buf, k)
            left -= k
            if buf.full:
                m._update_current_progress_remaining(m.num_timesteps, total)
                m.train()
        callback.on_training_end()

    def train(self, plant: Any, steps: int) -> Dict[str, np.ndarray]:
        steps = self._check(plant, steps)
        env = self._env
        env.plant, env.trace, env.k = plant, new_trace(self.spec, steps), 0
        if self.model._last_obs is not None:
            # Continue from the caller's plant (the same as the last call's, normally).
            self.model._last_obs = env.observation()[None]
        n, rest = divmod(steps, self.decision)
        if n:
            self._learn(n)
        if rest:
            self.path.decision = rest
            try:
                self._learn(1)
            finally:
                self.path.decision = self.decision
        tr, env.trace = env.trace, None
        return tr

    def test(self, plant: Any, steps: int, seed: Optional[int] = None) -> Dict[str, np.ndarray]:
        steps = self._check(plant, steps)
        spec = self.spec
        tr = new_trace(spec, steps)
        buf = np.zeros(spec.n_obs + sim.STEP_INFO_SIZE)
        g = 1.0 / self.lag
        u = np.zeros(spec.n_act)
        a = u
        policy = self.model.policy
        for k in range(steps):
            o = plant.observe()
            if k % self.decision == 0:
                x = (np.asarray(o) / self.scale).astype(np.float32)
                a = np.clip(np.asarray(policy.predict(x, deterministic=True)[0], np.float64),
                            -1.0, 1.0)
            u = a if g == 1.0 else u + g * (a - u)
            r = plant.step_into(np.ascontiguousarray(u), buf)
            record(tr, k, plant, u, r, buf)
            tr["obs"][k] = o
        return tr

    def state_bytes(self) -> bytes:
        _, torch = _import_sb3()
        out = io.BytesIO()
        torch.save(self.model.get_parameters(), out)
        return out.getvalue()


def _chunked_buffer(sb3: Any) -> type:
    from stable_baselines3.common.buffers import RolloutBuffer

    class ChunkedRolloutBuffer(RolloutBuffer):
        """A rollout buffer filled across train calls: ``reset`` (at the start of each
        collection) empties it only when it is full (used) or empty."""

        def reset(self) -> None:
            if self.full or self.pos == 0:
                super().reset()

    return ChunkedRolloutBuffer


__all__ = ["SB3Controller", "NAMES", "DEFAULTS", "ALGO_DEFAULTS"]
