# SPDX-License-Identifier: MIT
"""The ball-screw rig (``sim.BallScrew``): one carriage on a screw driven by a DC motor,
commanded by a voltage or, through its force-mode driver, by the nut's force; its cost
and force output are the sensor's force along X (docs/physics.md)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .. import _core
from . import Description, PlantSpec, register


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
