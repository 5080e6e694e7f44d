# SPDX-License-Identifier: MIT
"""A random search of nn's options with the reward-only classifier controller's budget
(selection data only).

nn (the online CTRNN, ``xcsrr.controllers.nn``) is in the reward-only class: every option
it has (network size, time constant, learning rate and its decay, BPTT window, action
penalty, the identified model's forgetting, exploration, gradient clip, command path) is
within that class. ``xcsrr_reward``'s formulation search spent about 10 configurations x
10 training seeds, the chosen one rechecked on 20 fresh seeds (docs/studies/controllers.md,
"Tuning budgets"); this search spends the same on nn: nn's defaults and ``--configs``
random configurations, each trained on 10 seeds and tested on the 5 selection sequences
by ``studies/reward_credit.py``'s protocol, then the best ``--recheck`` of them and the
defaults on 20 fresh training seeds.

    python studies/nn_search.py [--configs 9] [--recheck 1] [--seed 0] [--jobs 1]

Prints each configuration's line (reward_credit's format: mean reduction of M_z with its
95% t interval, paired difference against the defaults, per-seed values), then the
recheck.
"""
import argparse
import importlib.util
import json
import os

import numpy as np
from xcsrr.controllers import nn
from xcsrr.plants.torso import NN_PATH
from xcsrr.seeds import selecting

#: The search space: option -> values drawn uniformly (log-uniform for the "log" ranges).
SPACE = {
    "hidden": [4, 6, 8, 12, 16],
    "tau": ("log", 1.0, 10.0),
    "lr": ("log", 3e-4, 1e-2),
    "lr_decay": [None, 183.0, 550.0, 1650.0],
    "window": [30, 60, 120],
    "action_penalty": ("log", 1e-4, 1e-2),
    "forgetting": [0.99, 0.995, 0.999, 0.9999],
    "explore": ("log", 1e-3, 2e-2),
    "clip": [0.5, 1.0, 2.0],
    "smooth": [60.0, 90.0, 120.0, 160.0],
    "decision": [1, 30],
}


def _reward_credit():
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reward_credit.py")
    spec = importlib.util.spec_from_file_location("reward_credit", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def draw(rng):
    """One configuration of nn's options."""
    out = {}
    for key, space in SPACE.items():
        if isinstance(space, tuple):
            _, lo, hi = space
            out[key] = float(np.exp(rng.uniform(np.log(lo), np.log(hi))))
        else:
            out[key] = space[int(rng.integers(len(space)))]
    return out


def evaluate(rc, variants, first, seeds, jobs):
    """reward_credit's table of these variants on training seeds first..first+seeds-1;
    returns name -> mean reduction."""
    import subprocess
    import sys
    cmd = [sys.executable, rc.__file__, json.dumps(variants), "--seeds", str(seeds),
           "--first", str(first), "--jobs", str(jobs)]
    print("$", " ".join(cmd[1:2]), "...", f"--seeds {seeds} --first {first}", flush=True)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    means = {}
    for line in out.splitlines():
        print(line, flush=True)
        name, _, rest = line.partition(": ")
        means[name] = float(rest.split()[0])
    return means


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--configs", type=int, default=9, help="random configurations")
    ap.add_argument("--recheck", type=int, default=1, help="best ones rechecked")
    ap.add_argument("--seed", type=int, default=0, help="seed of the draws")
    ap.add_argument("--jobs", type=int, default=1)
    args = ap.parse_args()
    if not 1 <= args.configs <= 100 or not 1 <= args.recheck <= args.configs:
        ap.error("--configs must be in [1, 100] and --recheck in [1, --configs]")
    rc = _reward_credit()
    rng = np.random.default_rng(args.seed)
    variants = {"defaults": {"controller": "nn"}}
    for k in range(args.configs):
        variants[f"nn{k}"] = dict(controller="nn", **draw(rng))
    for name, v in variants.items():
        print(name, json.dumps(v, sort_keys=True), flush=True)
    means = evaluate(rc, variants, 0, 10, args.jobs)
    ranked = sorted((m, n) for n, m in means.items() if n != "defaults")[::-1]
    best = [n for _, n in ranked[:args.recheck]]
    print("recheck on 20 fresh seeds:", best, flush=True)
    evaluate(rc, {"defaults": variants["defaults"], **{n: variants[n] for n in best}},
             10, 20, args.jobs)
    print("nn's torso defaults:", json.dumps(dict(nn.DEFAULTS, **NN_PATH),
                                             sort_keys=True))


if __name__ == "__main__":
    selecting()  # a study chooses: the validation and test sequences are out of reach
    main()
