# SPDX-License-Identifier: MIT
"""The ball-screw rig (``sim.BallScrew``): one carriage on a screw driven by a DC motor,
commanded by a voltage or, through its force-mode driver, by the nut's force; its cost
and force output are the sensor's force along X (docs/physics.md)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .. import _core
from . import Description, Formulation, PlantSpec, register

# The controllers' settings on the rig, each chosen on validation sequences
# (docs/studies/controllers.md gives the runs; studies/classifier_sweep.py --rig
# ballscrew).
#
# The classifier controllers (xcsrr_table1 too, with Table 1's parameters): the rig's
# disturbance estimate as the input, the nut force as the action through the rig's
# force-mode driver (Plant.force_drive) in the cancelling range, a decision every step
# without lag (the driver has none to hide), counterfactual credit with a one-step
# look-ahead; the error threshold stays the learner's default.
FORMULATION = {"input": "disturbance", "box": "cancel", "drive": "force", "decision": 1,
               "smooth": 1.0, "window": 1, "reward": "counterfactual", "ahead": 1.0}
# XCS's absorption of identical children only, its choice of the best cluster
# (absorb_radius, support_margin, pessimism 0), greedy exploitation, and no support prior
# at test decisions and no step beyond an outermost cluster (test_support_prior and
# edge_step 0, as the formulation was chosen with).
FORMULATION_PARAMS = {"exploration": "greedy", "absorb_radius": 0.0, "support_margin": 0.0,
                      "pessimism": 0.0, "test_support_prior": 0.0, "edge_step": 0.0,
                      "q_window": 1}
# xcsrr_table1: Table 1's parameters in the formulation above, with the covering spread
# Table 1 does not give (XCSR's r0 = 0.5 in Params.table1()) chosen on the rig.
TABLE1_PARAMS = {"r0": 0.15}
# xcsrr_reward: an action box of +-30 N of nut force (the motor's whole range lets large
# commands saturate the drive and bias the command's fit), the model identified through
# a +-2 N dither on the training commands (the sensor force alone cannot tell the
# disturbance from the carriage's inertia in closed loop); the load is the sensor force,
# the actuation the carriage's position, the nut force sets its acceleration.
REWARD_FORMULATION = {"box": 30.0, "model": None}
REWARD_MODEL = {"load": 0, "actuation": 1, "others": [], "acceleration": True, "dither": 2.0}
# nn: the nut force through the force-mode driver, a decision per epoch through a 10-step
# lag (studies/classifier_sweep.py --rig ballscrew --controller nn).
NN_PATH = {"drive": "force", "smooth": 10.0}
# The feed-forwards decide every step through a short lag.
FEEDFORWARD = {"decision": 1, "smooth_grid": [1.0, 2.0, 4.0, 8.0]}


def cancel_force(force: float, params: Any) -> float:
    """Nut force (N) whose carriage acceleration cancels a disturbance force (N) on the
    sensor, F_x = F_d - m_c x'' = 0 with (m_c + m_r) x'' = f: f = (m_c + m_r) F_d / m_c,
    m_r the rotor's inertia reflected to the nut, J (2 pi / lead)^2."""
    mr = params.rotor_inertia * (2 * math.pi / params.lead) ** 2
    return (params.carriage_mass + mr) * force / params.carriage_mass


class BallScrew(Description):
    name = "ballscrew"
    type = _core.BallScrew if _core.with_sim else ()
    force_drive = True
    formulations = {
        "xcsrr": Formulation(FORMULATION, FORMULATION_PARAMS),
        "xcsrr_table1": Formulation(FORMULATION, TABLE1_PARAMS),
        "xcsrr_reward": Formulation(REWARD_FORMULATION, model=REWARD_MODEL),
        "nn": Formulation(NN_PATH),
        "feedforward": Formulation(FEEDFORWARD),
        "feedforward_ls": Formulation(FEEDFORWARD),
    }

    def force_limit(self, plant: Any) -> float:
        from ..sim import ballscrew_stall_force

        return float(ballscrew_stall_force(plant.params))

    def make(self, motors: str = "-", hold: Any = None) -> Any:
        from .. import sim
        return sim.BallScrew(sim.ballscrew_params(), 0)

    def describe(self, plant: Any) -> PlantSpec:
        p = plant.params
        return PlantSpec(self.name, 1, plant.n_obs, plant.n_joints, plant.dt, [0],
                         np.array([p.stroke]), np.array([plant.no_load_speed]),
                         np.array([np.inf]), 0.0, [("force", 0)], [("force", 0)], [0],
                         float(p.force_ref), self.force_drive)

    def cancelling_commands(self, plant: Any, lo: float, hi: float, margin: float) -> np.ndarray:
        # The nut forces (N) whose carriage acceleration cancels the load, widened by
        # margin of their range either side.
        f = sorted(cancel_force(v, plant.params) for v in (lo, hi))
        pad = margin * (f[1] - f[0])
        return np.array([[f[0] - pad, f[1] + pad]])

    def cancelling_command(self, params: Any, joints: Any, load: np.ndarray) -> np.ndarray:
        return np.array([cancel_force(float(d), params) for d in load])

    def cost_observations(self, spec: PlantSpec) -> list:
        return [0]  # the sensor's force

    def track(self, plant: Any, target: np.ndarray, stroke: np.ndarray) -> np.ndarray:
        # A PD law on the carriage's position (the command is a voltage).
        x, v = plant.joint_positions[0], plant.joint_velocities[0]
        return 40.0 * (target * stroke - x) - 2.0 * v


DESCRIPTION = register(BallScrew())
