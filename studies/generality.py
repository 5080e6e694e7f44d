# SPDX-License-Identifier: MIT
"""How general the population grows while it learns: mean interval width, |[M]| and regret.

Run: PYTHONPATH=python XCSRR_CORE_DIR=<build dir> python studies/generality.py \
     [--task smooth|octant|linear] [--N 2000] [--steps 60000] [--scale 10] [NAME=VALUE ...]

The task is xcsrr_bench's (3 inputs in [0, 1], 3 actions in [0, 1], single-step reward
scale * (1 - |a - a*(x)| / sqrt 3)) with a choice of target a*(x); agent seed 42, input
seed 7. Every 5000 training steps it prints one JSON line: the mean interval width per
input (fraction of the range) over the macro-classifiers, the mean |[M]| (macro) of the
last block, the number of macro-classifiers, the median experience, the GA runs per step,
and the exploit RMS action error on 300 fresh inputs. NAME=VALUE are parameter overrides
(e.g. ga_trigger=periodic mu=0 theta_ga=1e9). See docs/algorithm.md.
"""

import argparse
import json

import numpy as np
import xcsrr
from xcsrr.problems import bench
from xcsrr.seeds import selecting


def target(task, x):
    if task == "smooth":
        return bench(x)
    if task == "octant":
        b = (x > 0.5).astype(float)
        return np.array([0.2 + 0.6 * b[0], 0.2 + 0.3 * b[1] + 0.3 * b[2], 0.8 - 0.6 * b[0] * b[2]])
    return np.array([0.2 + 0.6 * x[0], 0.5 + 0.3 * (x[1] - x[2]), 0.8 - 0.3 * x[0] - 0.3 * x[2]])


def rms_error(task, x, a):
    return min(1.0, float(np.sqrt(np.mean((a - target(task, x)) ** 2))))


def parse_override(text):
    name, sep, value = text.partition("=")
    if not sep:
        raise argparse.ArgumentTypeError(f"override {text!r} is not NAME=VALUE")
    try:
        return name, float(value)
    except ValueError:
        return name, value


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", choices=["smooth", "octant", "linear"], default="smooth")
    ap.add_argument("--N", type=int, default=2000)
    ap.add_argument("--steps", type=int, default=60000)
    ap.add_argument("--scale", type=float, default=10.0, help="reward of a perfect action")
    ap.add_argument("overrides", nargs="*", type=parse_override, metavar="NAME=VALUE")
    args = ap.parse_args()
    if args.steps < 5000 or args.N < 1 or not args.scale > 0:
        ap.error("need --steps >= 5000, --N >= 1 and --scale > 0")
    bounds = [[0.0, 1.0]] * 3
    agent = xcsrr.XCSRR(bounds, bounds, seed=42, N=args.N, gamma=0.0, **dict(args.overrides))
    rng = np.random.default_rng(7)
    for block in range(args.steps // 5000):
        match, ga = [], 0
        for t in range(5000):
            x = rng.random(3)
            a = agent.act(x)
            agent.reward(args.scale * (1.0 - rms_error(args.task, x, a)), done=True)
            st = agent.stats()
            ga += st["ga_runs"]
            if t % 25 == 0:
                match.append(st["match_size"])
        errors = []
        for _ in range(300):
            x = rng.random(3)
            errors.append(rms_error(args.task, x, agent.act(x, explore=False, learn=False)))
        pop = agent.population()
        width = (pop["upper"] - pop["lower"]).mean()
        print(json.dumps({
            "task": args.task, "steps": (block + 1) * 5000, "mean_width": round(float(width), 4),
            "mean_match_size": round(float(np.mean(match)), 1),
            "macro_size": int(len(pop["numerosity"])),
            "median_experience": float(np.median(pop["experience"])),
            "ga_per_step": round(ga / 5000, 4),
            "exploit_rms_error": round(float(np.mean(errors)), 4),
            "overrides": dict(args.overrides)}), flush=True)


if __name__ == "__main__":
    selecting()  # a study chooses: the validation and test sequences are out of reach
    main()
