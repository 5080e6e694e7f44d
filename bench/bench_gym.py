# SPDX-License-Identifier: MIT
"""The torso from Python (JSON): the paper's 33,000 training steps through
``gym.make("xcsrr/Torso-v0")`` and ``XCSRR.act`` / ``XCSRR.reward``, one decision a
control step, the defaults with ``N`` = 7000 (``XCSRR.from_spaces``); an episode ends at
the environment's time limit (the reward then bootstraps on the observation it was cut
at). Process time of the whole loop, median over the seeds, each seed one run; with
``--split`` also the agent's calls and the environment's ``step`` apart, which reads the
process clock four times a step (system calls: some 0.3 s of the 33,000 steps under
load, so the total of a run without ``--split`` is the figure).

    python bench/bench_gym.py [--N 7000] [--steps 33000] [--seeds 0 1 2] [--split]
                              [--dump-match STEP FILE]

``--dump-match STEP FILE`` (untimed) writes, at step STEP of the first seed, what the
step's cut clusters: the actions of the rules that match the observation (one action,
in units of its range; float64, for ``xcsrr_bench --cut FILE 1 0.1 median R``), and
prints that step's match set size and clusters.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

import gymnasium as gym
import numpy as np
import xcsrr


def dump_match(agent, obs, path: str) -> int:
    """Writes the scaled actions of the rules matching obs (the points the next act's
    cut clusters, its actions being the genes at the conditions' centres); their count."""
    pop = agent.population()
    ib, ab = agent.input_bounds, agent.action_bounds
    x = np.clip(obs, ib[:, 0], ib[:, 1])
    m = np.all((pop["lower"] <= x) & (x <= pop["upper"]), axis=1)
    pts = (pop["action"][m] - ab[:, 0]) / (ab[:, 1] - ab[:, 0])
    np.ascontiguousarray(pts, dtype=np.float64).tofile(path)
    return int(m.sum())


def credit(agent, r, term: bool, trunc: bool, obs) -> None:
    """The step's reward: a cut episode bootstraps on the state it was cut at."""
    if trunc and not term:
        agent.reward(float(r), truncated=True, next_x=obs)
    else:
        agent.reward(float(r), done=bool(term))


def one(seed: int, n: int, steps: int, split: bool = False, dump=None) -> dict:
    env = gym.make("xcsrr/Torso-v0")
    agent = xcsrr.XCSRR.from_spaces(env.observation_space, env.action_space, N=n, seed=seed)
    obs, _ = env.reset(seed=seed)
    clock = time.process_time
    in_agent = in_env = 0.0
    start = clock()
    if split:
        for _ in range(steps):
            t0 = clock()
            a = agent.act(obs)
            t1 = clock()
            obs, r, term, trunc, _ = env.step(a)
            t2 = clock()
            credit(agent, r, term, trunc, obs)
            t3 = clock()
            in_agent += (t1 - t0) + (t3 - t2)
            in_env += t2 - t1
            if term or trunc:
                obs, _ = env.reset()
    elif dump is not None:
        for i in range(steps):
            if i == dump[0]:
                n_m = dump_match(agent, obs, dump[1])
            a = agent.act(obs)
            if i == dump[0]:
                st = agent.stats()
                print(json.dumps({"dump_match": dump[1], "step": i, "points": n_m,
                                  "match_size": st["match_size"], "clusters": st["clusters"]}),
                      file=sys.stderr)
            obs, r, term, trunc, _ = env.step(a)
            credit(agent, r, term, trunc, obs)
            if term or trunc:
                obs, _ = env.reset()
    else:
        for _ in range(steps):
            obs, r, term, trunc, _ = env.step(agent.act(obs))
            credit(agent, r, term, trunc, obs)
            if term or trunc:
                obs, _ = env.reset()
    total = clock() - start
    out = {"seconds": total, "macro_size": agent.stats()["macro_size"]}
    if split:
        out.update(agent_seconds=in_agent, env_seconds=in_env)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, default=7000)
    ap.add_argument("--steps", type=int, default=33000)
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--split", action="store_true",
                    help="time the agent's calls and the environment's step apart")
    ap.add_argument("--dump-match", nargs=2, metavar=("STEP", "FILE"),
                    help="write the points of step STEP's cut (first seed) to FILE")
    args = ap.parse_args()
    dump = None
    if args.dump_match:
        dump = (int(args.dump_match[0]), args.dump_match[1])
    runs = [one(s, args.N, args.steps, args.split, dump if k == 0 else None)
            for k, s in enumerate(args.seeds)]

    def med(key):
        return statistics.median(r[key] for r in runs)

    out = {"benchmark": "bench_gym", "N": args.N, "steps": args.steps, "seeds": args.seeds,
           "seconds": round(med("seconds"), 3),
           "us_per_step": round(1e6 * med("seconds") / args.steps, 2)}
    if args.split:
        out.update(agent_us_per_step=round(1e6 * med("agent_seconds") / args.steps, 2),
                   env_us_per_step=round(1e6 * med("env_seconds") / args.steps, 2))
    out.update(macro_size=int(med("macro_size")),
               runs=[{k: round(v, 3) if isinstance(v, float) else v for k, v in r.items()}
                     for r in runs])
    print(json.dumps(out))


if __name__ == "__main__":
    main()
