# SPDX-License-Identifier: MIT
"""Common machinery of the controllers: the plant description and the base class."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional

import numpy as np

from .. import sim


@dataclass
class PlantSpec:
    """What the controllers need to know of a plant: the driven joints, their limits,
    and which sensor components make the cost."""

    kind: str                 # "torso" or "ballscrew"
    n_act: int
    n_obs: int
    n_joints: int
    dt: float
    joints: List[int]         # driven joints, in action order
    stroke: np.ndarray        # per driven joint (m)
    speed_max: np.ndarray     # per driven joint (m/s)
    accel_max: np.ndarray     # per driven joint (m/s^2); inf when none
    servo_gain: float         # torso: position servo rate gain (1/s); 0 for the rig
    cost: List[tuple]         # cost outputs: ("torque" | "force", axis) per driven axis
    force: List[tuple]        # horizontal force outputs per driven axis
    disturbance_axes: List[int]
    cost_ref: float           # scale of the cost outputs (N m or N)

    @property
    def outputs(self) -> List[tuple]:
        return self.cost + self.force


def describe(plant: Any) -> PlantSpec:
    """The ``PlantSpec`` of a torso or ball-screw plant."""
    if isinstance(plant, sim.Torso):
        p = plant.params
        joints = list(plant.active_joints)
        strokes = {1: p.stroke_x, 3: p.stroke_z}
        masses = {1: p.mass_x, 3: p.mass_z}
        cost = [("torque", 2 if j == 1 else 0) for j in joints]
        force = [("force", 0 if j == 1 else 2) for j in joints]
        dist = [a for a, on in ((0, p.disturb_x), (2, p.disturb_z)) if on] or [0]
        return PlantSpec("torso", plant.n_act, plant.n_obs, plant.n_joints, plant.dt, joints,
                         np.array([strokes[j] for j in joints]),
                         np.full(len(joints), p.motor_vmax),
                         np.array([p.motor_fmax / masses[j] for j in joints]),
                         p.motor_kp, cost, force, dist, float(plant.moment_ref))
    if isinstance(plant, sim.BallScrew):
        p = plant.params
        return PlantSpec("ballscrew", 1, plant.n_obs, plant.n_joints, plant.dt, [0],
                         np.array([p.stroke]), np.array([plant.no_load_speed]),
                         np.array([np.inf]), 0.0, [("force", 0)], [("force", 0)], [0],
                         float(p.force_ref))
    raise ValueError(f"unsupported plant {type(plant).__name__}")


def cancel_command(params: Any, joint: int, force: float) -> float:
    """The normalised command (fraction of the stroke) of torso joint ``joint`` (1: X,
    3: Z) whose mass weight cancels a steady force (N) along its axis, unclipped:
    x = -h F / (m g) (``sim.torso_cancel_offset`` in metres for X) over the stroke."""
    m, stroke = (params.mass_x, params.stroke_x) if joint == 1 else (params.mass_z,
                                                                      params.stroke_z)
    return -params.shoulder_height * force / (m * params.gravity * stroke)


def new_trace(spec: "PlantSpec", steps: int) -> Dict[str, np.ndarray]:
    """Zeroed trace arrays (the keys of ``xcsrr.loop.run_agent``) for ``steps`` steps."""
    tr = {k: np.zeros((steps, w)) for k, w in
          (("obs", spec.n_obs), ("action", spec.n_act), ("hip_force", 3), ("hip_torque", 3),
           ("disturbance", 3), ("q", spec.n_joints), ("qd", spec.n_joints))}
    tr["reward"] = np.zeros(steps)
    return tr


def record(tr: Dict[str, np.ndarray], k: int, plant: Any, u: np.ndarray, r: float,
           buf: np.ndarray) -> None:
    """Row k of a trace after ``plant.step_into(u, buf)`` returned r (buf: observation,
    then hip force, hip torque, disturbance)."""
    n = plant.n_obs
    tr["reward"][k] = r
    tr["action"][k] = u
    tr["hip_force"][k] = buf[n:n + 3]
    tr["hip_torque"][k] = buf[n + 3:n + 6]
    tr["disturbance"][k] = buf[n + 6:]
    tr["q"][k] = plant.joint_positions
    tr["qd"][k] = plant.joint_velocities


def outputs_of(trace: Dict[str, np.ndarray], outs: List[tuple]) -> np.ndarray:
    """Columns of the sensor trace named by (kind, axis) pairs: shape (steps, len(outs))."""
    cols = [trace["hip_torque" if k == "torque" else "hip_force"][:, a] for k, a in outs]
    return np.stack(cols, 1) if cols else np.zeros((len(trace["reward"]), 0))



class Controller:
    """A controller of the experiment: ``train(plant, steps)`` learns online from the
    caller's plant, ``test(plant, steps)`` runs with learning off and leaves the learned
    state unchanged; both return the trace of ``xcsrr.loop.run_agent``."""

    name = "controller"
    learns = True
    causal = True

    def __init__(self, plant_factory: Callable[[], Any], seed: int) -> None:
        if not callable(plant_factory):
            raise ValueError("plant_factory must be a zero-argument callable")
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError("seed must be a non-negative integer")
        self.plant_factory = plant_factory
        self.seed = int(seed)
        self.spec = describe(plant_factory())

    def _check(self, plant: Any, steps: int) -> int:
        if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 0:
            raise ValueError("steps must be a non-negative integer")
        kind = ("torso" if isinstance(plant, sim.Torso) else
                "ballscrew" if isinstance(plant, sim.BallScrew) else type(plant).__name__)
        if kind != self.spec.kind:
            raise ValueError(f"the controller was made for a {self.spec.kind} plant, got a "
                             f"{kind} plant")
        if plant.n_act != self.spec.n_act or plant.n_obs != self.spec.n_obs:
            raise ValueError("plant dimensions differ from the plant factory's")
        return int(steps)

    def train(self, plant: Any, steps: int) -> Dict[str, np.ndarray]:
        """Online learning for ``steps`` control steps on ``plant`` (reset by the caller
        with a training seed); returns the trace ({} for controllers that do not learn)."""
        self._check(plant, steps)
        return {}

    def test(self, plant: Any, steps: int, seed: Optional[int] = None) -> Dict[str, np.ndarray]:
        """A run with learning off from the plant's current state; ``seed`` is the
        disturbance seed the caller reset ``plant`` with (only ``oracle`` needs it)."""
        raise NotImplementedError

    def state_bytes(self) -> bytes:
        """A snapshot of the learned state (for resuming)."""
        raise NotImplementedError(f"{self.name} has no byte snapshot")

    def __repr__(self) -> str:
        return f"<controller {self.name} seed={self.seed}>"


def check_options(name: str, options: Dict[str, Any], allowed: Dict[str, Any]) -> Dict[str, Any]:
    """Options merged over defaults; an unknown option raises ValueError."""
    bad = sorted(set(options) - set(allowed))
    if bad:
        raise ValueError(f"controller {name!r} has no option(s) {bad}; known: {sorted(allowed)}")
    out = dict(allowed)
    out.update(options)
    return out
