# SPDX-License-Identifier: MIT
"""Random search around the torso formulation of the classifier controller (selection
sequences only): is the formulation a local optimum of its command path and learner settings?

Each variant changes, each with probability 1/2, the decision period, the credit window
and the command lag, and, each with probability 0.4, learner parameters (Params
overrides on top of the formulation's); it is trained and tested exactly as in
studies/torso_formulation.py (10 training seeds, 5 selection sequences, never the
experiment's validation or test sequences). Prints one JSON line per variant: the mean and the worst
seed's reduction of the tipping moment against the locked torso, and the variant.

    python studies/torso_search.py [--variants 40] [--seed 1]

``--seed 0`` starts with the formulation itself (the empty variant).
"""
import argparse
import json
import random
from multiprocessing import Pool

import numpy as np
import torso_formulation as tf
from xcsrr import controllers
from xcsrr.experiment.stats import reduction
from xcsrr.seeds import selecting

PATH = {"decision": [10, 15, 20, 30], "window": [2, 4, 6, 8, 12],
        "smooth": [60.0, 100.0, 160.0, 220.0]}
LEARNER = {
    "action_noise": [0.01, 0.02, 0.03, 0.05], "noise_share": [0.5, 1.0],
    "m_action": [0.0, 0.05, 0.1], "beta_action": [0.1, 0.15, 0.3],
    "beta": [0.1, 0.15, 0.2, 0.3], "absorb_radius": [0.0, 0.05],
    "theta_ga": [30.0, 60.0, 120.0, 1e9], "r0": [0.1, 0.2, 0.4],
    "cluster_threshold": [0.05, 0.1, 0.2], "epsilon_0": [0.1, 0.2, 0.4],
    "exploration": ["greedy", "epsilon"], "epsilon": [0.05, 0.1, 0.2],
}


def variants(n: int, seed: int) -> list:
    rng = random.Random(seed)
    out = [{}] if seed == 0 else []
    while len(out) < n:
        v = {k: rng.choice(c) for k, c in PATH.items() if rng.random() < 0.5}
        p = {k: rng.choice(c) for k, c in LEARNER.items() if rng.random() < 0.4}
        if "epsilon_0" in p:
            p["epsilon_units"] = "payoff"  # the formulation's units
        if p:
            v["params"] = p
        out.append(v)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--variants", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    if not 1 <= a.variants <= 10000:
        ap.error("--variants must be in [1, 10000]")
    locked = tf.tested(controllers.make("locked", tf.factory, 0))
    with Pool(2) as pool:
        for v in variants(a.variants, a.seed):
            runs = pool.map(tf.job, [(v, i) for i in tf.SEEDS])
            reds = [reduction(ms, locked) for ms, _, _ in runs]
            print(json.dumps({"mean": round(float(np.mean(reds)), 4),
                              "worst": round(float(min(reds)), 3), "variant": v}), flush=True)


if __name__ == "__main__":
    selecting()  # a study chooses: the validation and test sequences are out of reach
    main()
