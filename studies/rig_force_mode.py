# SPDX-License-Identifier: MIT
"""A force-mode command path on the ball-screw rig (validation only; docs/controllers.md).

A driver turns a nut-force command into a voltage: the back-EMF and viscous terms of the
motor model compensated, Coulomb friction compensated by a smooth sign of the speed, and
a centring spring and damper of `--centring` Hz (so that a biased command cannot carry
the carriage into its stops). Through it the cancelling command is linear in the
disturbance, f = (m_e / m_c) F_d, with F_d the rig's estimate of the last step
(`BallScrew.estimate_disturbance()`). Compared on the same validation sequences (3 s
each, `VALID_SEED_BASE + j`): locked, that feed-forward, and xcsrr deciding every step on
F_d (single-step credit, force box +-`--force-box` N, `--steps` training steps on
`train_seed(STUDY_SEED_BASE + 100 i + chunk)`). Prints the RMS force reductions against
locked.

    python studies/rig_force_mode.py [--seeds 5] [--centring 0.1] [NAME=VALUE ...]
"""
import argparse
import json
import math

import numpy as np
import xcsrr
from learning_suite import parse_value
from xcsrr import sim
from xcsrr.seeds import STUDY_SEED_BASE, VALID_SEED_BASE, train_seed

CHUNK, TEST_STEPS, VALID_RUNS = 750, 600, 3


class Driver:
    """Nut-force command (N) -> normalised voltage, from the rig's motor model."""

    def __init__(self, plant, centring_hz: float, zeta: float = 0.7):
        p = plant.params
        k = plant.ratio
        self.mc = p.carriage_mass
        self.me = p.carriage_mass + plant.reflected_mass
        self.per_volt = sim.ballscrew_stall_force(p)  # N per unit of voltage, at rest
        self.emf = p.efficiency * k * p.torque_constant * p.emf_constant * k / p.resistance
        self.viscous, self.coulomb = p.viscous, p.coulomb
        wn = 2.0 * math.pi * centring_hz
        self.K, self.D = self.me * wn * wn, 2.0 * zeta * self.me * wn

    def voltage(self, force: float, x: float, v: float) -> float:
        f = force - self.K * x - self.D * v + self.coulomb * math.tanh(v / 0.01)
        return float(np.clip((f + (self.emf + self.viscous) * v) / self.per_volt, -1.0, 1.0))


def run(plant_seed, steps, driver, policy, agent=None):
    plant = sim.BallScrew(sim.ballscrew_params(), 0)
    plant.reset(plant_seed)
    d, f2 = 0.0, []
    for _ in range(steps):
        x, v = plant.joint_positions[0], plant.joint_velocities[0]
        if policy == "locked":
            u = 0.0
        else:
            force = (driver.me / driver.mc * d if policy == "feedforward"
                     else agent.act(np.array([d]), explore=policy == "train",
                                    learn=policy == "train")[0])
            u = driver.voltage(force, x, v)
        r = plant.step(np.array([u]))
        if policy == "train":
            agent.reward(r, done=True)
        d = plant.estimate_disturbance()[0]
        f2.append(plant.hip_force[0] ** 2)
    return math.sqrt(float(np.mean(f2)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--steps", type=int, default=33000)
    ap.add_argument("--centring", type=float, default=0.1)
    ap.add_argument("--force-box", type=float, default=15.0)
    ap.add_argument("overrides", nargs="*", help="NAME=VALUE Params overrides")
    a = ap.parse_args()
    over = {k: parse_value(v) for k, v in (kv.split("=", 1) for kv in a.overrides)}
    driver = Driver(sim.BallScrew(sim.ballscrew_params(), 0), a.centring)
    valid = [VALID_SEED_BASE + j for j in range(VALID_RUNS)]
    locked = np.mean([run(s, TEST_STEPS, driver, "locked") for s in valid])
    ff = np.mean([run(s, TEST_STEPS, driver, "feedforward") for s in valid])
    out = {"locked_rms": locked, "feedforward": 1.0 - ff / locked, "xcsrr": []}
    for i in range(a.seeds):
        agent = xcsrr.XCSRR([[-15.0, 15.0]], [[-a.force_box, a.force_box]],
                            params=xcsrr.Params(**over), seed=i)
        for c in range(a.steps // CHUNK):
            run(train_seed(STUDY_SEED_BASE + 100 * i + c), CHUNK, driver, "train", agent)
        rms = np.mean([run(s, TEST_STEPS, driver, "test", agent) for s in valid])
        out["xcsrr"].append(round(1.0 - rms / locked, 3))
    print(json.dumps({k: (round(v, 3) if isinstance(v, float) else v) for k, v in out.items()}))


if __name__ == "__main__":
    main()
