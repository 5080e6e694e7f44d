# SPDX-License-Identifier: MIT
"""The torso from Python (JSON): the paper's 33,000 training steps through
``gym.make("xcsrr/Torso-v0")`` and ``XCSRR.act`` / ``XCSRR.reward``, one decision a
control step, the defaults with ``N`` = 7000 (``XCSRR.from_spaces``); an episode ends at
the environment's time limit (the reward then bootstraps on the observation it was cut
at). Process time of the whole loop, median over the seeds, each seed one run; with
``--split`` also the agent's calls and the environment's ``step`` apart, which reads the
process clock four times a step (a system call, about 1.3 us each: some 0.17 s of the
33,000 steps, so the total of a run without ``--split`` is the figure).

    python bench/bench_gym.py [--N 7000] [--steps 33000] [--seeds 0 1 2] [--split]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import gymnasium as gym
import xcsrr


def one(seed: int, n: int, steps: int, split: bool = False) -> dict:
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
            if trunc and not term:
                agent.reward(float(r), truncated=True, next_x=obs)
            else:
                agent.reward(float(r), done=bool(term))
            t3 = clock()
            in_agent += (t1 - t0) + (t3 - t2)
            in_env += t2 - t1
            if term or trunc:
                obs, _ = env.reset()
    else:
        for _ in range(steps):
            obs, r, term, trunc, _ = env.step(agent.act(obs))
            if trunc and not term:
                agent.reward(float(r), truncated=True, next_x=obs)
            else:
                agent.reward(float(r), done=bool(term))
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
    args = ap.parse_args()
    runs = [one(s, args.N, args.steps, args.split) for s in args.seeds]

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
