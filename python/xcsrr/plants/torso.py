# SPDX-License-Identifier: MIT
"""The torso (``sim.Torso``): an R3P mechanism on a 6-axis hip sensor, the X mass (joint
1) and optionally the Z mass (joint 3) driven by position servos. The cost of a driven
axis is the tipping moment about the other horizontal axis, its force output the
horizontal force along its own (docs/physics.md)."""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from .. import _core
from . import Description, Formulation, PlantSpec, register

#: The driven joints' axes: joint -> (cost torque axis, force axis).
AXES = {1: (2, 0), 3: (0, 2)}

# The controllers' settings on the torso, each chosen on validation sequences
# (docs/studies/controllers.md gives the runs; the studies named there rerun them).
#
# The classifier controllers (all but xcsrr_table1, which keeps the paper's: the
# observation, actions in [-1, 1], its own decision's measured reward, one decision per
# epoch through a 60-step lag; studies/torso_formulation.py): the input is the
# disturbance estimated from the sensor, the action box the cancelling range of the
# disturbance range, a decision every step through a 90-step lag, and counterfactual
# credit: the greedy map commands the plant, and every step's input learns once the
# disturbance after it is known, every cluster of its match set credited with the
# reward its action would have earned with the mass at rest there against the
# disturbance estimates of the next 180 steps, weighted like a 60-step lag.
FORMULATION = {"input": "disturbance", "box": "cancel", "window": 1, "smooth": 90.0,
               "decision": 1, "reward": "counterfactual", "ahead": 60.0}
# The learner's settings these formulations were chosen with, Params()' until 2026-12-24:
# among the clusters within one error threshold of the best, the best-supported
# (support_margin 1; at 0 the learning suite's torso row on its selection half gives
# 0.671 against 0.674; its report half, read after, 0.634, seed 9 0.490), and the noise
# on half the explore steps, the error learnt on the others (noise_share 0.5; read by the
# hindsight reward of both motors and of multi-step credit, not by the counterfactual
# credit), and no support prior at test decisions (test_support_prior 0, Params()' until
# 2026-12-25; at 0.003 toward the match set's mean, the default since, the suite's torso
# row on its selection half gives 0.6737 against 0.6736), and the applied action its cluster's
# alone (edge_step 0, as chosen with; the default 1 since 2026-12-25).
FORMULATION_PARAMS = {"support_margin": 1.0, "noise_share": 0.5, "test_support_prior": 0.0,
                      "edge_step": 0.0, "q_window": 1}
# The counterfactual credit learns slowly (its look-ahead payoffs vary from step to step
# with the disturbance to come, and a step's input lasts a hold): learning rates 0.005
# for the predictions and the actions, every step learning; near GA children absorbed
# within 0.3.
COUNTERFACTUAL_PARAMS = {"beta": 0.005, "beta_action": 0.005, "absorb_radius": 0.3}
# With both motors (2-D inputs and actions) a smaller population (2-D match sets of a
# large one cost milliseconds a step), the hindsight reward of each decision's target
# and a 120-step lag (studies/torso_formulation.py --motors xz).
FORMULATION_PARAMS_XZ = {"N": 1000, **FORMULATION_PARAMS}
FORMULATION_XZ = {"reward": "hindsight", "smooth": 120.0}
# xcsrr_reward, the reward-only class: the plant's model gives way to one identified
# online from the measured data; the input is the command the identified model says
# would cancel the load, the action box the whole command range (the cancelling box is
# computed from the plant's parameters), a shorter look-ahead (studies/reward_credit.py).
# Both motors: each axis identifies its own model (loop.AxesModel) and the
# counterfactual credit runs on the 2-D estimate.
REWARD_FORMULATION = {"box": "full", "model": None, "ahead": 30.0}
REWARD_FORMULATION_XZ = {"reward": "counterfactual", "smooth": 120.0}
# The identified model's channels: the load is the observation's first value (the
# tipping moment), the actuation the X mass's observed position, the hip force regressed
# beside it; the estimate clipped to +-1.2 of the stroke.
REWARD_MODEL = {"load": 0, "actuation": 2, "others": [1], "limit": 1.2}
# nn: the best of a random search with the reward-only classifier controller's budget
# (studies/nn_search.py): a target every step through a 160-step lag, 16 neurons of time
# constant 8.6, the step, action penalty and exploration as drawn.
NN_PATH = {"decision": 1, "smooth": 160.0, "hidden": 16, "tau": 8.590995982786515,
           "lr": 0.0010519617647048454, "action_penalty": 0.0004402899598617512,
           "explore": 0.0027518999494925}
# The feed-forwards decide every step, as the classifier controllers, through a lag
# fitted (feedforward) or chosen (feedforward_ls) among these.
FEEDFORWARD = {"decision": 1, "smooth_grid": [30.0, 60.0, 120.0, 240.0]}
FEEDFORWARD_LS = {"decision": 1, "smooth_grid": [30.0, 60.0, 90.0, 120.0, 180.0]}


def cancel_offset(params: Any, joint: int, force: float, stroke: float = 1.0) -> float:
    """The offset of joint ``joint``'s mass (1: X, 3: Z) whose weight cancels the tipping
    moment of a steady force (N) along its axis at the shoulder, x = -h F / (m g), in
    units of ``stroke`` (metres for 1.0), unclipped."""
    m = params.mass_x if joint == 1 else params.mass_z
    return -params.shoulder_height * force / (m * params.gravity * stroke)


def cancel_command(params: Any, joint: int, force: float) -> float:
    """The normalised command (fraction of the stroke) of joint ``joint`` (1: X, 3: Z)
    whose mass weight cancels a steady force (N) along its axis, unclipped."""
    return cancel_offset(params, joint, force,
                         params.stroke_x if joint == 1 else params.stroke_z)


class Torso(Description):
    name = "torso"
    type = _core.Torso if _core.with_sim else ()
    formulations = {
        "xcsrr": Formulation(FORMULATION, FORMULATION_PARAMS),
        "xcsrr_reward": Formulation(REWARD_FORMULATION, model=REWARD_MODEL),
        "counterfactual": Formulation(params=COUNTERFACTUAL_PARAMS),
        "nn": Formulation(NN_PATH),
        "feedforward": Formulation(FEEDFORWARD),
        "feedforward_ls": Formulation(FEEDFORWARD_LS),
    }

    def formulation(self, controller: str, n_act: int = 1) -> Any:
        f = self.formulations.get(controller)
        if n_act == 2 and controller == "xcsrr":  # both motors
            return Formulation(dict(FORMULATION, **FORMULATION_XZ), FORMULATION_PARAMS_XZ)
        if n_act == 2 and controller == "xcsrr_reward":
            return Formulation(dict(REWARD_FORMULATION, **REWARD_FORMULATION_XZ),
                               model=REWARD_MODEL)
        return f

    def make(self, motors: str = "x", hold: Optional[float] = 1.0) -> Any:
        from .. import sim
        return sim.Torso(sim.torso_params(motors=motors, disturbance={"hold": float(hold)}), 0)

    def setting(self, motors: str, hold: Any) -> tuple:
        return motors, float(hold)

    def describe(self, plant: Any) -> PlantSpec:
        p = plant.params
        joints = list(plant.active_joints)
        strokes = {1: p.stroke_x, 3: p.stroke_z}
        masses = {1: p.mass_x, 3: p.mass_z}
        cost = [("torque", AXES[j][0]) for j in joints]
        force = [("force", AXES[j][1]) for j in joints]
        dist = [a for a, on in ((0, p.disturb_x), (2, p.disturb_z)) if on] or [0]
        return PlantSpec(self.name, plant.n_act, plant.n_obs, plant.n_joints, plant.dt, joints,
                         np.array([strokes[j] for j in joints]),
                         np.full(len(joints), p.motor_vmax),
                         np.array([p.motor_fmax / masses[j] for j in joints]),
                         p.motor_kp, cost, force, dist, float(plant.moment_ref),
                         self.force_drive)

    def cancelling_commands(self, plant: Any, lo: float, hi: float, margin: float) -> np.ndarray:
        # The normalised commands whose mass weight cancels the load steadily, widened
        # by margin and clipped to [-1, 1].
        rows = []
        for j in plant.active_joints:
            ends = [cancel_command(plant.params, j, f) for f in (lo, hi)]
            rows.append([max(-1.0, min(ends) - margin), min(1.0, max(ends) + margin)])
        return np.array(rows)

    def cancelling_command(self, params: Any, joints: Any, load: np.ndarray) -> np.ndarray:
        # The normalised mass commands of a steady load, clipped to the stroke.
        u = [cancel_command(params, j, d) for j, d in zip(joints, load)]
        return np.clip(np.array(u), -1.0, 1.0)

    def cost_observations(self, spec: PlantSpec) -> list:
        # The tipping moment of each driven axis: the first of its three values.
        return [3 * a for a in range(spec.n_act)]

    def track(self, plant: Any, target: np.ndarray, stroke: np.ndarray) -> np.ndarray:
        return target.copy()  # the servo takes the position command itself

    def inertial_height(self, plant: Any) -> Any:
        return plant.params.height_x


DESCRIPTION = register(Torso())
