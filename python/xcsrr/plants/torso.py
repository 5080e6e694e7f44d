# SPDX-License-Identifier: MIT
"""The torso (``sim.Torso``): an R3P mechanism on a 6-axis hip sensor, the X mass (joint
1) and optionally the Z mass (joint 3) driven by position servos. The cost of a driven
axis is the tipping moment about the other horizontal axis, its force output the
horizontal force along its own (docs/physics.md)."""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from .. import _core
from . import Description, PlantSpec, register

#: The driven joints' axes: joint -> (cost torque axis, force axis).
AXES = {1: (2, 0), 3: (0, 2)}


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
