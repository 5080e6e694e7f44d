# SPDX-License-Identifier: MIT
"""The classifier-system controllers: XCSRR with the library's defaults, with the paper's
Table 1 configuration (``xcsrr_table1``) or with an adaptive threshold, and XCSR."""

from __future__ import annotations

from typing import Any, Callable, Dict, Optional

import numpy as np

from .. import loop
from ..agent import XCSRR
from ..params import Params
from ._base import Controller, check_options

# Credit: single-step by default (validation sweep in docs/controllers.md: single-step
# 0.38 against at most 0.12 for gamma = 0.71 at the chosen decision period and lag);
# multi-step with gamma > 0 within episodes of `episode` decisions.
# One decision per epoch (30 steps), the command through a 60-step first-order lag:
# faster command changes excite the torso's inertial moment (docs/controllers.md).
DEFAULTS = {"gamma": 0.0, "episode": 5, "params": None, "action_levels": 7,
            "smooth": 60.0, "decision": 30}


class ClassifierController(Controller):
    """An ``XCSRR`` agent on the plant's observation bounds and the action box
    [-1, 1]^n_act, trained and tested in the C++ loop."""

    learns = True
    causal = True

    def __init__(self, name: str, plant_factory: Callable[[], Any], seed: int,
                 **options: Any) -> None:
        super().__init__(plant_factory, seed)
        self.name = name
        allowed = {k: v for k, v in DEFAULTS.items() if k != "action_levels" or name == "xcsr"}
        opt = check_options(name, options, allowed)
        overrides = dict(opt["params"] or {})
        if not isinstance(overrides, dict):
            raise ValueError("params must be a dict of Params overrides")
        gamma = float(opt["gamma"])
        if not 0.0 <= gamma < 1.0:
            raise ValueError("gamma must be in [0, 1)")
        episode = opt["episode"]
        if isinstance(episode, bool) or not isinstance(episode, (int, np.integer)) or episode < 1:
            raise ValueError("episode must be a positive integer")
        overrides["gamma"] = gamma
        if name == "xcsrr_adaptive":
            overrides.setdefault("threshold_mode", "adaptive")
        if name == "xcsr":
            k = opt["action_levels"]
            if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 2:
                raise ValueError("action_levels must be an integer >= 2")
            overrides["action_levels"] = int(k)
        # Single-step credit when gamma is 0: every step ends an episode.
        self.episode = 1 if gamma == 0.0 else int(episode)
        smooth = opt["smooth"]
        if isinstance(smooth, bool) or not isinstance(smooth, (int, float, np.number)) \
                or not np.isfinite(smooth) or smooth < 1:
            raise ValueError("smooth must be a number >= 1 (steps)")
        self.smooth = float(smooth)
        decision = opt["decision"]
        if isinstance(decision, bool) or not isinstance(decision, (int, np.integer)) \
                or decision < 1:
            raise ValueError("decision must be a positive integer (steps)")
        self.decision = int(decision)
        # theta_GA is given in control steps (Table 1: 60, "every two epochs"). The agent's
        # clock counts decisions, so the threshold is converted: 60 / 30 = 2 decisions.
        base = Params.table1() if name == "xcsrr_table1" else Params()
        overrides.setdefault("theta_ga", base.theta_ga / self.decision)
        try:
            params = base.update(**overrides)
        except (TypeError, KeyError) as exc:
            raise ValueError(str(exc)) from None
        plant = plant_factory()
        obs = np.stack([np.asarray(plant.obs_low, float), np.asarray(plant.obs_high, float)], 1)
        act = np.tile([-1.0, 1.0], (plant.n_act, 1))
        self.agent = XCSRR(obs, act, params=params, seed=self.seed)
        self.options = opt
        self._u = np.zeros(plant.n_act)  # lagged command, carried across training chunks

    def train(self, plant: Any, steps: int) -> Dict[str, np.ndarray]:
        steps = self._check(plant, steps)
        tr = loop.run_agent(self.agent, plant, steps, learn=True, explore=True,
                           episode=self.episode, smooth=self.smooth, u0=self._u,
                           decision=self.decision)
        if steps:
            self._u = tr["action"][-1].copy()
        return tr

    def test(self, plant: Any, steps: int, seed: Optional[int] = None) -> Dict[str, np.ndarray]:
        steps = self._check(plant, steps)
        return loop.run_agent(self.agent, plant, steps, learn=False, explore=False,
                             episode=self.episode, smooth=self.smooth,
                             decision=self.decision)

    def state_bytes(self) -> bytes:
        return self.agent.to_bytes()
