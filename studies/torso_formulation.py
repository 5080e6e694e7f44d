# SPDX-License-Identifier: MIT
"""How the classifier controller's formulation moves it on the torso (validation only).

xcsrr through a Python copy of the command path (a decision every 30 control steps,
rewarded with their mean reward; the command through a first-order lag), trained at the
paper's budget (44 chunks of 750 steps) on ``train_seed(STUDY_SEED_BASE + i)`` for
i = 0..9 and tested on 5 validation sequences of 10 s (``VALID_SEED_BASE + j``), never
on the experiment's test sequences. Variants (JSON, name -> options):

- ``input``: ``"obs"`` the plant's observation (M, F, x), or ``"fd"`` (default) the
  disturbance estimated from the raw sensor over the last decision,
  (M + m g x + y F) / (y - h), as the feedforward yardstick computes it;
- ``box``: ``"full"`` actions in [-1, 1], or ``"cancel"`` the cancelling range of a
  0-10 N disturbance (plus 0.1 either side);
- ``smooth``: the command lag in steps (60 in the experiment);
- ``params``: ``xcsrr.Params`` overrides.

    python studies/torso_formulation.py '{"obs": {"input": "obs"}, "fd": {}}'

Prints the mean reduction of the tipping moment against the locked torso with a 95%
t interval over the 10 training seeds, and the per-seed values.
"""
import json
import sys
from multiprocessing import Pool

import numpy as np
import xcsrr
from xcsrr import controllers, sim
from xcsrr.experiment import tasks
from xcsrr.experiment.stats import reduction
from xcsrr.seeds import STUDY_SEED_BASE, VALID_SEED_BASE, train_seed

VALIDATION = [VALID_SEED_BASE + j for j in range(5)]
SEEDS = range(10)
DECISION = 30
P = sim.TorsoParams()


def factory():
    return tasks.make_plant("torso", "x", 1.0)


def moment(values):
    return float(np.sqrt(np.mean(np.square(values))))


class Formulation:
    """One xcsrr agent and its command path, trained and tested in Python."""

    def __init__(self, variant, seed):
        lo = sim.torso_cancel_offset(10.0) / P.stroke_x
        box = [[max(-1.0, lo - 0.1), 0.1]] if variant.get("box") == "cancel" else [[-1.0, 1.0]]
        self.input = variant.get("input", "fd")
        bounds = [[-2.0, 12.0]] if self.input == "fd" else [[-20.0, 20.0]] * 3
        self.agent = xcsrr.XCSRR(bounds, box, seed=seed, gamma=0.0,
                                 theta_ga=60.0 / DECISION, **variant.get("params", {}))
        self.smooth = float(variant.get("smooth", 60.0))
        self.u = 0.0  # the lagged command, carried across training chunks

    def run(self, plant, steps, learn):
        n = plant.n_obs
        buf = np.zeros(n + sim.STEP_INFO_SIZE)
        obs = np.asarray(plant.observe(), float)
        u = self.u if learn else 0.0
        fd, rewards, moments = 5.0, [], []
        m, y, h, g = P.mass_x, P.height_x, P.shoulder_height, P.gravity
        for k in range(steps):
            if k % DECISION == 0:
                if k > 0 and learn:
                    self.agent.reward(float(np.mean(rewards)), done=True)
                a = self.agent.act([fd] if self.input == "fd" else obs, explore=learn,
                                   learn=learn)[0]
                rewards, estimates = [], []
            u += (a - u) / self.smooth
            rewards.append(plant.step_into(np.array([u]), buf))
            F, M, x = buf[n], buf[n + 5], plant.joint_positions[1]
            estimates.append((M + m * g * x + y * F) / (y - h))
            fd = float(np.mean(estimates))
            obs = buf[:n].copy()
            moments.append(M)
        if learn:
            self.agent.reward(float(np.mean(rewards)), done=True)
            self.u = u
        return moment(moments)


def locked_moments():
    ctl = controllers.make("locked", factory, 0)
    out = []
    for s in VALIDATION:
        plant = factory()
        plant.reset(s)
        out.append(moment(ctl.test(plant, 2000)["hip_torque"][:, 2]))
    return out


def job(args):
    variant, i = args
    f = Formulation(variant, i)
    plant = factory()
    plant.reset(train_seed(STUDY_SEED_BASE + i))
    for _ in range(44):
        f.run(plant, 750, True)
    out = []
    for s in VALIDATION:
        test = factory()
        test.reset(s)
        out.append(f.run(test, 2000, False))
    return out


def main():
    variants = json.loads(sys.argv[1]) if len(sys.argv) > 1 else {"fd": {}}
    locked = locked_moments()
    with Pool(2) as pool:
        for name, v in variants.items():
            reds = [reduction(ms, locked) for ms in pool.map(job, [(v, i) for i in SEEDS])]
            half = 2.262 * float(np.std(reds, ddof=1)) / np.sqrt(len(reds))
            print(f"{name}: {np.mean(reds):.3f} +- {half:.3f}",
                  [round(r, 2) for r in reds], flush=True)


if __name__ == "__main__":
    main()
