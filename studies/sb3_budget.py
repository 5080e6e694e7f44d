# SPDX-License-Identifier: MIT
"""SAC and PPO (Stable-Baselines3) through the paper's command path at the
paper's budget, measured as ``xcsrr reproduce`` measures its headline setting.

Run: PYTHONPATH=python XCSRR_CORE_DIR=<build dir> python studies/sb3_budget.py \
     [--controllers sac ppo] [--seeds 3] [--train-steps 33000] [--jobs 2]

Each (controller, training seed) is one task of the experiment (``experiment.tasks.
run_task`` on the headline spec of ``protocol.plan``: the torso, X motor, hold 1 s,
33000 control steps = 165 s in chunks of 750, tested on the first 5 selection
sequences ``seeds.SELECTION``, 2000 steps each: a study never reads the experiment's
validation or test sequences; ``xcsrr reproduce --sac`` puts SAC and PPO in the
experiment's table). Prints one JSON line per task: the tipping-moment reduction
1 - RMS(M_z) / RMS(M_z, locked) over those sequences, the task's wall seconds
(``seconds``, as the runner records them) and its CPU seconds; then the mean per
controller (and the median training CPU). The tasks run interleaved by seed, so that
the machine's speed drift falls on every controller alike.
Needs the sac extra.
"""

import argparse
import json
import multiprocessing
import time

import numpy as np
from xcsrr.experiment import protocol
from xcsrr.experiment.stats import reduction
from xcsrr.experiment.tasks import run_task
from xcsrr.seeds import SELECTION, selecting


def timed(spec):
    t0 = time.process_time()
    out = run_task(spec)
    out["cpu_seconds"] = time.process_time() - t0
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--controllers", nargs="+", default=["sac", "ppo"])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--train-steps", type=int, default=33000)
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    cfg = protocol.default_config(seeds=args.seeds)
    cfg["train_steps"] = args.train_steps
    cfg["test_seeds"], cfg["valid_seeds"] = list(SELECTION[:5]), []
    plan = protocol.plan(cfg, ["locked"] + list(args.controllers))["headline"]
    # Interleaved by seed (controller after controller), so that the machine's speed
    # drift falls on every controller alike.
    specs = [dict(s, curve=False, extras=False)
             for runs in zip(*(plan["learn"][n] for n in args.controllers)) for s in runs]
    locked = run_task(dict(plan["fixed"]["locked"], extras=False))
    base = [t["ms"]["moment_x"] for t in locked["test"]]
    with multiprocessing.get_context("spawn").Pool(args.jobs) as pool:
        results = pool.map(timed, specs, chunksize=1)
    per = {}
    for r in results:
        red = reduction([t["ms"]["moment_x"] for t in r["test"]], base)
        name = r["spec"]["controller"]
        per.setdefault(name, []).append((red, r["seconds"], r["cpu_seconds"], r["cpu"]["train"]))
        print(json.dumps({"controller": name, "seed": r["spec"]["seed"],
                          "moment_reduction": round(red, 4), "seconds": round(r["seconds"], 1),
                          "cpu_seconds": round(r["cpu_seconds"], 1),
                          "train_cpu_seconds": round(r["cpu"]["train"], 2)}), flush=True)
    for name, rows in per.items():
        a = np.array(rows)
        print(json.dumps({"controller": name, "seeds": len(rows),
                          "mean_moment_reduction": round(float(a[:, 0].mean()), 4),
                          "min": round(float(a[:, 0].min()), 4),
                          "max": round(float(a[:, 0].max()), 4),
                          "mean_cpu_seconds": round(float(a[:, 2].mean()), 1),
                          "mean_train_cpu_seconds": round(float(a[:, 3].mean()), 2),
                          "median_train_cpu_seconds": round(float(np.median(a[:, 3])), 3)}))


if __name__ == "__main__":
    selecting()  # a study chooses: the validation and test sequences are out of reach
    main()
