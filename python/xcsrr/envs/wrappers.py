# SPDX-License-Identifier: MIT
"""The classifier controllers' command path as Gymnasium wrappers, for standard RL.

One step of ``xcsrr/Torso-v0`` is one 5 ms control step, and every change of the command
shows at once as an inertial moment (1 % of the stroke in one step is about 19 N m). The
classifier controllers (``xcsrr.controllers``, the C++ loop ``xcsrr.loop.run_agent``)
therefore decide every 30 control steps and pass the command through a 60-step
first-order lag. These wrappers give any agent the same path:

- ``CommandLag(env, lag=60)``: each control step the plant gets ``u += (a - u) / lag``
  (``u = a`` for lag 1), from ``u = 0`` at reset; ``a`` is clipped to the action box
  first (the classifier's actions are always inside it).
- ``DecisionPeriod(env, decision=30)``: one agent step holds the action for ``decision``
  control steps and returns the last observation and the mean reward over them; a
  truncation or termination inside ends the step early (the mean then is over the steps
  taken, as the C++ loop's last, partial decision).
- ``ControlPath(env, decision=30, lag=60)``: both, ``DecisionPeriod(CommandLag(env))``,
  exactly the C++ loop's ``run_agent(..., smooth=lag, decision=decision)`` (tested: the
  same agent gives the same trace and learned bytes).

Wrap the ``gym.make`` environment (its ``TimeLimit`` then counts control steps: the
default 2000 are 67 decisions, the last one of 20 steps)::

    env = ControlPath(gym.make("xcsrr/Torso-v0", dtype=np.float32))

``info`` gains ``command`` (the lagged command of the last control step) and
``control_steps`` (the control steps of the agent step).
"""

from __future__ import annotations

from typing import Any, Optional

import gymnasium as gym
import numpy as np

from .. import _check

DECISION = 30
LAG = 60.0


class CommandLag(gym.Wrapper):
    """A first-order command lag of ``lag`` control steps (``run_agent``'s ``smooth``)."""

    def __init__(self, env: gym.Env, lag: float = LAG) -> None:
        super().__init__(env)
        if isinstance(lag, bool) or not isinstance(lag, (int, float, np.number)) \
                or not np.isfinite(lag) or lag < 1:
            raise ValueError("lag must be a finite number >= 1 (control steps)")
        self.lag = float(lag)
        self._g = 1.0 / self.lag
        space = env.action_space
        self._low = np.asarray(space.low, np.float64)
        self._high = np.asarray(space.high, np.float64)
        self.u = np.zeros(space.shape)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Reset the environment and the command to 0."""
        self.u = np.zeros_like(self.u)
        return self.env.reset(seed=seed, options=options)

    def step(self, action: Any):
        a = _check.numeric_array(action, "action").astype(np.float64)
        if a.shape != self.u.shape:
            raise ValueError(f"action must have shape {self.u.shape}, got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError("action must be finite")
        a = np.minimum(self._high, np.maximum(self._low, a))
        # The C++ loop's update, operation for operation.
        self.u = a if self._g == 1.0 else self.u + self._g * (a - self.u)
        obs, r, term, trunc, info = self.env.step(self.u)
        info = dict(info, command=self.u.copy())
        return obs, r, term, trunc, info


class DecisionPeriod(gym.Wrapper):
    """One agent step = ``decision`` control steps with the action held; the reward is
    the mean over them (``run_agent``'s ``decision``)."""

    def __init__(self, env: gym.Env, decision: int = DECISION) -> None:
        super().__init__(env)
        if isinstance(decision, bool) or not isinstance(decision, (int, np.integer)) \
                or decision < 1:
            raise ValueError("decision must be a positive integer (control steps)")
        self.decision = int(decision)

    def step(self, action: Any):
        total, n = 0.0, 0
        for _ in range(self.decision):
            obs, r, term, trunc, info = self.env.step(action)
            total += r
            n += 1
            if term or trunc:
                break
        info = dict(info, control_steps=n)
        return obs, total / n, term, trunc, info


class ControlPath(DecisionPeriod):
    """The classifier controllers' command path: a decision every ``decision`` control
    steps, through a ``lag``-step command lag (``DecisionPeriod(CommandLag(env, lag),
    decision)``)."""

    def __init__(self, env: gym.Env, decision: int = DECISION, lag: float = LAG) -> None:
        super().__init__(CommandLag(env, lag), decision)

    @property
    def lag(self) -> float:
        return self.env.lag

    @property
    def u(self) -> np.ndarray:
        """The lagged command the plant got last."""
        return self.env.u


__all__ = ["CommandLag", "DecisionPeriod", "ControlPath", "DECISION", "LAG"]
