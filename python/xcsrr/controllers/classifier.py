# SPDX-License-Identifier: MIT
"""The classifier-system controllers: XCSRR with the library's defaults, with the paper's
Table 1 configuration (``xcsrr_table1``) or with an adaptive threshold, and XCSR."""

from __future__ import annotations

from typing import Any, Callable, Dict, Optional

import numpy as np

from .. import loop, plants
from ..agent import XCSRR
from ..params import Params
from ._base import Controller, check_options

# The controllers' defaults: single-step credit (multi-step with gamma > 0 within
# episodes of `episode` decisions), one decision per epoch (30 steps), the command
# through a 60-step first-order lag, the observation as the input, the whole action
# range, the measured reward. Each plant's description (xcsrr.plants) sets its
# formulation over these (Description.formulation).
DEFAULTS = {"gamma": 0.0, "episode": 5, "params": None, "action_levels": 7,
            "smooth": 60.0, "decision": 30, "input": "observation", "box": "full", "window": 1,
            "drive": "direct", "reward": "measured", "ahead": 1.0,
            "stride": 1}
# Either side of the cancelling range: of the normalised command (torso), of the range of
# the cancelling forces (rig).
BOX_MARGIN = 0.1


def _axis_model(options: Dict[str, Any], plant: Any, k: int) -> Dict[str, Any]:
    """The identified-model options of the torso's axis k: its observation channels (the
    three values of axis k, REWARD_MODEL's offsets within them), the load's range and the
    control step (a Python-protocol model needs both)."""
    o = dict(options)
    o["load"] = 3 * k + int(options["load"])
    o["actuation"] = 3 * k + int(options["actuation"])
    o["others"] = [3 * k + int(c) for c in options["others"]]
    o["low"] = float(np.asarray(plant.obs_low, float)[o["load"]])
    o["high"] = float(np.asarray(plant.obs_high, float)[o["load"]])
    o["dt"] = float(plant.dt)
    return o


def disturbance_range(plant: Any) -> tuple:
    """The range (N) of a plant's disturbance force along an axis (its description's
    ``disturbance_range``)."""
    return plants.of(plant).disturbance_range(plant)


def cancelling_box(plant: Any, lo: float, hi: float) -> np.ndarray:
    """Per driven axis, the commands that cancel a disturbance in [lo, hi], widened by
    BOX_MARGIN (the plant's ``cancelling_commands``, xcsrr.plants: on the torso the
    normalised commands whose mass weight cancels it steadily, clipped to [-1, 1]; on the
    rig the nut forces whose carriage acceleration cancels it, widened by BOX_MARGIN of
    their range either side)."""
    return plants.of(plant).cancelling_commands(plant, lo, hi, BOX_MARGIN)


class ClassifierController(Controller):
    """An ``XCSRR`` agent trained and tested in the C++ loop: on the torso it sees the
    disturbance estimated from the sensor and acts in the cancelling range; on the rig
    it sees the rig's estimate of the disturbance and commands the nut's force through the
    rig's force-mode driver; on both it decides every step and credits each decision with
    its hindsight reward (options ``input``, ``box``, ``drive``, ``reward``, ...;
    ``xcsrr_table1`` keeps the paper's observation and measured reward on the torso, and
    takes the rig's formulation with Table 1's parameters there)."""

    learns = True
    causal = True

    def __init__(self, name: str, plant_factory: Callable[[], Any], seed: int,
                 **options: Any) -> None:
        super().__init__(plant_factory, seed)
        self.name = name
        self.reward_only = name == "xcsrr_reward"
        opt, form, reward_form = self._formulated_options(options)
        overrides = self._credit(opt, options, form)
        self._command_path(opt, options, overrides["gamma"])
        params = self._params(overrides)
        plant = plant_factory()
        box, width = self._box(opt)
        self.model = self._payoff_model(opt, plant, reward_form, width)
        inputs, act = self._bounds(plant, box, width)
        self.box = box if width is None else width
        self.agent = XCSRR(inputs, act, params=params, seed=self.seed)
        self.options = opt
        self._u = np.zeros(plant.n_act)  # lagged command, carried across training chunks
        # The counterfactual credit's look-ahead, carried likewise.
        self.credit = (loop.CounterfactualCredit(self.ahead, self.stride)
                       if self.reward == "counterfactual" else None)

    def _formulated_options(self, options: Dict[str, Any]) -> tuple:
        """The options over the defaults and the plant's formulation (xcsrr_table1: its
        own, if the plant has one; xcsrr_reward: the reward-only one besides)."""
        name, desc, n_act = self.name, self.plant_desc, self.spec.n_act
        allowed = {k: v for k, v in DEFAULTS.items() if k != "action_levels" or name == "xcsr"}
        self.formulated = name != "xcsrr_table1"
        form = desc.formulation("xcsrr" if self.formulated else "xcsrr_table1", n_act)
        if form is not None:
            allowed.update(form.options)
        reward_form = desc.formulation("xcsrr_reward", n_act) if self.reward_only else None
        if reward_form is not None:
            allowed.update(reward_form.options)
        return check_options(name, options, allowed), form, reward_form

    def _credit(self, opt: Dict[str, Any], options: Dict[str, Any], form: Any) -> dict:
        """The credit (gamma, the window, the episode) and the learner's overrides so far:
        the caller's, then the formulation's."""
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
        for k, v in (form.params if form is not None else {}).items():
            overrides.setdefault(k, v)
        # Multi-step credit (gamma > 0) replaces the formulation's credit window.
        window = opt["window"] if gamma == 0.0 or "window" in options else 1
        if isinstance(window, bool) or not isinstance(window, (int, np.integer)) or window < 1:
            raise ValueError("window must be a positive integer (decisions)")
        if window > 1 and gamma != 0.0:
            raise ValueError("window > 1 needs gamma = 0")
        self.window = int(window)
        overrides["credit_window"] = self.window
        if self.name == "xcsrr_adaptive":
            overrides.setdefault("threshold_mode", "adaptive")
        if self.name == "xcsr":
            k = opt["action_levels"]
            if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 2:
                raise ValueError("action_levels must be an integer >= 2")
            overrides["action_levels"] = int(k)
        # Single-step credit when gamma is 0: every step ends an episode; with a credit
        # window only the end of a training chunk does.
        if self.window > 1:
            self.episode = 2 ** 31 - 1
        else:
            self.episode = 1 if gamma == 0.0 else int(episode)
        return overrides

    def _command_path(self, opt: Dict[str, Any], options: Dict[str, Any], gamma: float) -> None:
        """The loop's options and the credit's look-ahead, checked by the loop; a
        counterfactual credit this controller cannot run falls back to the hindsight
        reward unless asked for."""
        try:
            loop.options(smooth=opt["smooth"], decision=opt["decision"], input=opt["input"],
                         drive=opt["drive"])
            loop.options(reward=opt["reward"])
            credit = loop.counterfactual_credit(opt["ahead"], opt["stride"])
        except TypeError as exc:
            raise ValueError(str(exc)) from None
        self.smooth, self.decision = float(opt["smooth"]), int(opt["decision"])
        self.reward, self.input, self.drive = opt["reward"], opt["input"], opt["drive"]
        self.ahead, self.stride = credit.ahead, credit.stride
        if self.reward == "counterfactual" and (self.decision != 1 or gamma != 0.0
                                                or self.window != 1):
            # The counterfactual credit learns every step: a slower decision, multi-step
            # or windowed credit takes the formulation's hindsight reward instead.
            if "reward" in options:
                raise ValueError("reward='counterfactual' needs decision 1, gamma 0 and "
                                 "window 1")
            self.reward = "hindsight"

    def _params(self, overrides: Dict[str, Any]) -> Params:
        """The learner's parameters: Table 1's (xcsrr_table1) or the library's defaults
        under the overrides, the counterfactual credit's of the plant's formulation."""
        cf = self.plant_desc.formulation("counterfactual", self.spec.n_act)
        if self.formulated and cf is not None and self.reward == "counterfactual":
            for k, v in cf.params.items():
                overrides.setdefault(k, v)
        # theta_GA is given in control steps (Table 1: 60, "every two epochs"). The agent's
        # clock counts decisions, so the threshold is converted: 60 / 30 = 2 decisions.
        base = Params.table1() if self.name == "xcsrr_table1" else Params()
        overrides.setdefault("theta_ga", base.theta_ga / self.decision)
        try:
            return base.update(**overrides)
        except (TypeError, KeyError) as exc:
            raise ValueError(str(exc)) from None

    def _box(self, opt: Dict[str, Any]) -> tuple:
        """The action box ("full" or "cancel") and, for xcsrr_reward, the half-width of a
        symmetric one in command units (the rig's nut force, N), or None."""
        box = opt["box"]
        width = None
        if self.reward_only and isinstance(box, (int, float, np.number)) \
                and not isinstance(box, bool):
            if not (np.isfinite(box) and box > 0):
                raise ValueError("box must be 'full', 'cancel' or a positive half-width")
            width, box = float(box), "full"
        if box not in ("full", "cancel"):
            raise ValueError("box must be 'full' or 'cancel'")
        if self.drive == "force" and not self.spec.force_drive:
            raise ValueError("drive='force' needs the rig's force-mode driver")
        if box == "cancel" and self.spec.force_drive and self.drive != "force":
            raise ValueError(f"box='cancel' on the {self.plant_desc.name} is a range of "
                             "forces: it needs drive='force'")
        if self.reward_only and box == "cancel":
            raise ValueError("box='cancel' is computed from the plant's parameters: "
                             "xcsrr_reward takes box='full'")
        return box, width

    def _payoff_model(self, opt: Dict[str, Any], plant: Any, reward_form: Any,
                      width: Optional[float]) -> Any:
        """The reward-only controller's payoff model, identified online (None: the
        plant's)."""
        if not (self.reward_only and (self.input == "disturbance" or self.reward != "measured")):
            return None
        mopt = dict(reward_form.model if reward_form is not None else {})
        if self.drive == "force":  # the estimate is a force: up to the drive's largest
            mopt["limit"] = self.plant_desc.force_limit(plant)
        if width is not None:  # the estimate within the box
            mopt["limit"] = width
        mopt["seed"] = self.seed  # of the dither, if any
        given = opt["model"] or {}
        if not isinstance(given, dict):
            raise ValueError("model must be a dict of loop.IdentifiedModel options")
        mopt.update(given)
        try:
            if plant.n_act == 1:
                return loop.IdentifiedModel(**mopt)
            # The torso's axes, each on its own channels.
            return loop.AxesModel([loop.IdentifiedModel(**_axis_model(mopt, plant, k))
                                   for k in range(plant.n_act)])
        except (TypeError, ValueError) as exc:
            raise ValueError(f"model: {exc}") from None

    def _bounds(self, plant: Any, box: str, width: Optional[float]) -> tuple:
        """The agent's input bounds (the observation's, the disturbance range padded by a
        fifth, or the identified model's clip) and action bounds."""
        lo, hi = disturbance_range(plant)
        if self.model is not None and self.input == "disturbance":
            # The estimate: the cancelling command, clipped to the model's limit.
            lim = float(self.model.limit)
            inputs = np.tile([-lim, lim], (plant.n_act, 1))
        elif self.input == "disturbance":
            pad = 0.2 * (hi - lo)
            inputs = np.tile([lo - pad, hi + pad], (plant.n_act, 1))
        else:
            inputs = np.stack([np.asarray(plant.obs_low, float),
                               np.asarray(plant.obs_high, float)], 1)
        act = np.tile([-1.0, 1.0], (plant.n_act, 1))
        if self.drive == "force":  # the drive's largest force
            act = act * self.plant_desc.force_limit(plant)
        if box == "cancel":
            act = cancelling_box(plant, lo, hi)
        if width is not None:
            act = np.tile([-width, width], (plant.n_act, 1))
        return inputs, act

    def train(self, plant: Any, steps: int) -> Dict[str, np.ndarray]:
        steps = self._check(plant, steps)
        # (Ctrl-C: the loop clears the credit and the agent's waiting decisions, so that
        # the next chunk starts afresh; the rows in flight go without credit.)
        tr = loop.run_agent(self.agent, plant, steps, learn=True, explore=True,
                            episode=self.episode, smooth=self.smooth, u0=self._u,
                            decision=self.decision, input=self.input, drive=self.drive,
                            reward=self.reward, credit=self.credit, model=self.model)
        if steps:
            self._u = tr["command"][-1].copy()
        return tr

    def test(self, plant: Any, steps: int, seed: Optional[int] = None) -> Dict[str, np.ndarray]:
        steps = self._check(plant, steps)
        return loop.run_agent(self.agent, plant, steps, learn=False, explore=False,
                             episode=self.episode, smooth=self.smooth,
                             decision=self.decision, input=self.input, drive=self.drive,
                             model=self.model)

    def state_bytes(self) -> bytes:
        # The agent's bytes (with the counterfactual credit: the credit's image, which
        # holds the agent, its look-ahead and its open rows), then the identified model's.
        out = self.agent.to_bytes() if self.credit is None else self.credit.save(self.agent)
        if self.model is not None:
            out += self.model.state().tobytes()
        return out
