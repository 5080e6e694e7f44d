# SPDX-License-Identifier: MIT
"""The experiment's training loop per control step (JSON): the torso's xcsrr controller
trained at the paper's budget (33,000 steps in chunks of 750) with its formulation's
credit (counterfactual), the same with the learner's absorption radius (0.05 instead of
the formulation's 0.3), with the hindsight reward of each decision's target (the
previous formulation: lag 120, the learner's rates) and with the plant's measured reward,
and the test loop (learning off). Process time per step, median over seeds 0-2, each
variant run side by side with the others in one process; the population size at the end.

    python bench/bench_loop.py
"""

import json
import statistics
import time

import xcsrr  # noqa: F401  (the extension, before the controllers)
from xcsrr import controllers
from xcsrr.experiment import tasks
from xcsrr.seeds import eval_seed, train_seed

STEPS, CHUNK = 33000, 750
VARIANTS = {
    "counterfactual": {},
    "counterfactual_absorb_0.05": {"params": {"absorb_radius": 0.05}},
    "hindsight": {"reward": "hindsight", "smooth": 120.0,
                  "params": {"beta": 0.15, "beta_action": 0.15}},
    "measured": {"reward": "measured", "smooth": 120.0,
                 "params": {"beta": 0.15, "beta_action": 0.15}},
}


def plant():
    return tasks.make_plant("torso", "x", 1.0)


def one(options, seed):
    c = controllers.make("xcsrr_model", plant, seed, **options)
    p = plant()
    p.reset(train_seed(seed))
    t = time.process_time()
    for _ in range(STEPS // CHUNK):
        c.train(p, CHUNK)
    train = (time.process_time() - t) / (STEPS // CHUNK * CHUNK)
    p.reset(eval_seed(0))
    t = time.process_time()
    c.test(p, STEPS)
    test = (time.process_time() - t) / STEPS
    return train * 1e6, test * 1e6, c.agent.stats()["macro_size"]


def main():
    runs = {name: [] for name in VARIANTS}
    for seed in range(3):
        for name, options in VARIANTS.items():
            runs[name].append(one(options, seed))
    out = {name: {"train_us_per_step": round(statistics.median(r[0] for r in rs), 2),
                  "test_us_per_step": round(statistics.median(r[1] for r in rs), 2),
                  "train_s_per_run": round(statistics.median(r[0] for r in rs) * STEPS / 1e6, 3),
                  "macro_size": int(statistics.median(r[2] for r in rs))}
           for name, rs in runs.items()}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
