# SPDX-License-Identifier: MIT
"""XCSRR on Gymnasium's ``Pendulum-v1`` (or another env with Box spaces, ``--env``)
through ``xcsrr.rl``: greedy test returns after a training budget, uniform random actions
and the constant action at the middle of the action space beside them.

Run: python studies/pendulum.py [--planner [--planner-option NAME=VALUE ...] | --sac | --xcsf]
     [--steps N]
     [--seeds 3] [--first-seed 0] [--test-episodes 10] [--jobs 1] [--gamma G]
     [--agent-option NAME=VALUE ...] [--env Pendulum-v1] [--out results.json] [--profile]

Training seed i: ``XCSRR.from_spaces(..., seed=i)`` with ``Params()`` (``--gamma``
overrides its discount, ``--agent-option`` any other parameter, e.g. ``credit_window=8``;
``--steps`` default 100000), or with ``--planner``
``xcsrr.rl.ModelPlanner(..., seed=i)`` with its defaults (model-predictive control on a
model an XCSRR learns; ``--steps`` default 2000; ``--planner-option`` sets one of its
keyword arguments, e.g. ``N=500``), or with ``--sac`` Stable-Baselines3's SAC (its
defaults, ``MlpPolicy``, one torch thread on the CPU; ``--steps`` default 2000; needs the
``sac`` extra), or with ``--xcsf`` xcsf's multi-step XCS (discrete torques, the settings
of its maze example: ``_xcsf_agent``; ``--steps`` default 100000), trained for ``--steps``
environment
steps on ``gym.make("Pendulum-v1")`` reset with seed i (200-step episodes, Gymnasium's
``TimeLimit``). The test: ``--test-episodes`` greedy episodes without learning from
``TEST_EPISODE_SEED`` (a Gymnasium reset seed apart from every training seed), the same
episodes for every agent and for the random policy. Prints one JSON line per seed (mean
test return, CPU seconds of training), then the mean over seeds beside the random
policy's; ``--out`` also writes both, as one JSON object, to a file. ``--profile`` runs
each seed's training under cProfile and prints the functions of the most own time to
stderr (the CPU seconds then include the profiler's overhead).
"""

import argparse
import cProfile
import io
import json
import multiprocessing
import pstats
import sys
import time

import gymnasium as gym
import numpy as np
import xcsrr
from xcsrr.rl import (
    MAX_EPISODE_STEPS,
    ModelPlanner,
    evaluate,
    evaluate_policy,
    random_returns,
    train,
)
from xcsrr.seeds import selecting

#: The reset seed of the test episodes (training episodes reset with seeds 0, 1, ...).
TEST_EPISODE_SEED = 10**6
ENV = "Pendulum-v1"


def centre_returns(env, episodes):
    """The test episodes under the constant action at the middle of the action space."""
    a = (env.action_space.low + env.action_space.high) / 2
    out = np.zeros(episodes)
    for e in range(episodes):
        env.reset(seed=TEST_EPISODE_SEED) if e == 0 else env.reset()
        for _ in range(MAX_EPISODE_STEPS):
            _, r, terminated, truncated, _ = env.step(a)
            out[e] += float(r)
            if terminated or truncated:
                break
    return out


#: xcsf's multi-step reinforcement learning as its maze example sets it (python/
#: example_maze.py: population 1000, e0 0.001 of a payoff of 1, beta 0.2, theta_ea 25,
#: alpha 0.1, nu 5, EA and set subsumption with theta_sub 100, RLS-linear predictions),
#: with hyperrectangle conditions over the observation scaled to [0, 1] (the maze's
#: ternary code is for its discrete sensors) and XCSF_LEVELS torques evenly spaced over
#: the action bounds; the reward divided by XCSF_REWARD_SCALE (Pendulum's largest cost,
#: pi^2 + 0.1 * 8^2 + 0.001 * 2^2), so that a payoff of 1 is the maze's scale.
XCSF_LEVELS = 5
XCSF_GAMMA = 0.95  # xcsf's default discount, and Params()'s
XCSF_REWARD_SCALE = 16.2736044


def _xcsf_agent(seed, x_dim, gamma):
    import xcsf

    return xcsf.XCS(
        x_dim=x_dim, y_dim=1, n_actions=XCSF_LEVELS, omp_num_threads=1, random_state=seed,
        pop_size=1000, e0=0.001, beta=0.2, alpha=0.1, nu=5, gamma=gamma,
        set_subsumption=True, theta_sub=100,
        ea={"theta_ea": 25, "subsumption": True},
        condition={"type": "hyperrectangle_csr", "args": {"min": 0.0, "max": 1.0}},
        prediction={"type": "rls_linear"}, action={"type": "integer"})


def run_xcsf(seed, steps, episodes, env_id, gamma, test_seed=TEST_EPISODE_SEED):
    """xcsf (discrete torques, _xcsf_agent) on the same environment, steps and test
    episodes (reset from test_seed): explore decisions while training, a greedy decision
    at each test step."""
    env = gym.make(env_id)
    lo, hi = env.observation_space.low, env.observation_space.high
    torques = np.linspace(env.action_space.low, env.action_space.high, XCSF_LEVELS)
    xc = _xcsf_agent(seed, lo.size, gamma)

    def scaled(obs):
        return np.ascontiguousarray(np.clip((obs - lo) / (hi - lo), 0.0, 1.0), np.float64)

    t0 = time.process_time()
    obs, _ = env.reset(seed=seed)
    xc.init_trial()
    for _ in range(steps):
        xc.init_step()
        k = xc.decision(scaled(obs), True)
        obs, r, terminated, truncated, _ = env.step(torques[k].astype(np.float32))
        xc.update(float(r) / XCSF_REWARD_SCALE, bool(terminated))
        xc.end_step()
        if terminated or truncated:
            xc.end_trial()
            obs, _ = env.reset()
            xc.init_trial()
    xc.end_trial()
    cpu = time.process_time() - t0

    def greedy(o):
        xc.init_trial()
        xc.init_step()
        k = xc.decision(scaled(o), False)
        xc.end_step()
        xc.end_trial()
        return torques[k].astype(np.float32)

    t0 = time.process_time()
    test = evaluate_policy(greedy, env, episodes, test_seed, MAX_EPISODE_STEPS)
    return {"seed": seed, "steps": steps, "test_return": round(float(test.mean()), 1),
            "worst_test_episode": round(float(test.min()), 1),
            "train_cpu_seconds": round(cpu, 1),
            "test_cpu_seconds": round(time.process_time() - t0, 1),
            "rules": int(xc.pset_size())}


def run_sac(seed, steps, episodes, env_id):
    """SB3's SAC on the same environment, steps and test episodes."""
    import torch
    from stable_baselines3 import SAC

    torch.set_num_threads(1)
    env = gym.make(env_id)
    t0 = time.process_time()
    model = SAC("MlpPolicy", env, seed=seed, device="cpu", verbose=0)
    model.learn(total_timesteps=steps)
    cpu = time.process_time() - t0
    t0 = time.process_time()
    test = np.zeros(episodes)
    for e in range(episodes):
        obs, _ = env.reset(seed=TEST_EPISODE_SEED) if e == 0 else env.reset()
        for _ in range(MAX_EPISODE_STEPS):
            a, _ = model.predict(obs, deterministic=True)
            obs, r, terminated, truncated, _ = env.step(a)
            test[e] += float(r)
            if terminated or truncated:
                break
    return {"seed": seed, "steps": steps, "test_return": round(float(test.mean()), 1),
            "worst_test_episode": round(float(test.min()), 1),
            "train_cpu_seconds": round(cpu, 1),
            "test_cpu_seconds": round(time.process_time() - t0, 1)}


def run(task):
    seed, steps, episodes, agent_kw, planner, env_id, profile = task
    if planner == "sac":
        return run_sac(seed, steps, episodes, env_id)
    if planner == "xcsf":
        return run_xcsf(seed, steps, episodes, env_id, agent_kw.get("gamma", XCSF_GAMMA))
    env = gym.make(env_id)
    if planner is not None:
        agent = ModelPlanner(env.observation_space, env.action_space, seed=seed, **planner)
    else:
        agent = xcsrr.XCSRR.from_spaces(env.observation_space, env.action_space, seed=seed,
                                        **agent_kw)
    prof = cProfile.Profile() if profile else None
    t0 = time.process_time()
    if prof:
        prof.enable()
    train_returns = train(agent, env, steps, seed=seed)
    if prof:
        prof.disable()
    cpu = time.process_time() - t0
    if prof:
        out = io.StringIO()
        pstats.Stats(prof, stream=out).sort_stats("tottime").print_stats(8)
        print(f"seed {seed}, training:\n{out.getvalue()}", file=sys.stderr, flush=True)
    t0 = time.process_time()
    test = evaluate(agent, env, episodes, seed=TEST_EPISODE_SEED)
    test_cpu = time.process_time() - t0
    rules = (agent if planner is None else agent.model).stats()["macro_size"]
    return {"seed": seed, "steps": steps, "test_return": round(float(test.mean()), 1),
            "worst_test_episode": round(float(test.min()), 1),
            "last_train_returns": round(float(train_returns[-10:].mean()), 1),
            "train_cpu_seconds": round(cpu, 1), "test_cpu_seconds": round(test_cpu, 1),
            "rules": rules}


def _value(text):
    # A parameter's value from the command line: an int, a float, a flag or a choice name.
    if text in ("true", "false"):
        return text == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def _options(ap, args):
    # The checked combinations of learner flags; the agent's parameters and the planner's
    # keyword arguments from the command line.
    if args.planner and args.gamma is not None:
        ap.error("--gamma is the XCSRR agent's discount: not with --planner")
    if args.sac and (args.planner or args.gamma is not None):
        ap.error("--sac is SB3's SAC: not with --planner or --gamma")
    if args.planner_option and not args.planner:
        ap.error("--planner-option needs --planner")
    if args.xcsf and (args.planner or args.sac or args.agent_option):
        ap.error("--xcsf is xcsf's XCS: not with --planner, --sac or --agent-option")
    if args.agent_option and (args.planner or args.sac):
        ap.error("--agent-option is for the XCSRR agent: not with --planner or --sac")
    agent_kw = {} if args.gamma is None else {"gamma": args.gamma}
    for kv in args.agent_option:
        name, _, value = kv.partition("=")
        agent_kw[name] = _value(value)
    options = {}
    for kv in args.planner_option:
        name, _, value = kv.partition("=")
        try:
            options[name] = float(value) if "." in value or "e" in value else int(value)
        except ValueError:
            ap.error(f"--planner-option {kv!r}: NAME=VALUE with a number")
    return agent_kw, options


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--planner", action="store_true",
                    help="xcsrr.rl.ModelPlanner instead of an XCSRR agent")
    ap.add_argument("--planner-option", action="append", default=[], metavar="NAME=VALUE",
                    help="a keyword argument of ModelPlanner (int or float)")
    ap.add_argument("--sac", action="store_true",
                    help="Stable-Baselines3's SAC instead (needs the sac extra)")
    ap.add_argument("--xcsf", action="store_true",
                    help="xcsf's multi-step XCS instead (discrete torques; its maze settings)")
    ap.add_argument("--steps", type=int, default=None,
                    help="training steps (default 100000, or 2000 with --planner or --sac)")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--test-episodes", type=int, default=10)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--gamma", type=float, default=None)
    ap.add_argument("--agent-option", action="append", default=[], metavar="NAME=VALUE",
                    help="a parameter of the XCSRR agent (a number, true/false or a choice)")
    ap.add_argument("--env", default=ENV,
                    help="a Gymnasium id with Box spaces (default %(default)s)")
    ap.add_argument("--out", default=None, help="also write the rows and summary here")
    ap.add_argument("--profile", action="store_true",
                    help="profile each seed's training (cProfile, printed to stderr)")
    args = ap.parse_args()
    agent_kw, options = _options(ap, args)
    if args.steps is None:
        args.steps = 2000 if args.planner or args.sac else 100_000  # xcsf: 100000
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    planner = options if args.planner else "sac" if args.sac else "xcsf" if args.xcsf else None
    env_id = args.env
    if args.profile and args.sac:
        ap.error("--profile is for --planner or the XCSRR agent")
    tasks = [(s, args.steps, args.test_episodes, agent_kw, planner, env_id, args.profile)
             for s in seeds]
    with multiprocessing.get_context("spawn").Pool(args.jobs) as pool:
        rows = []
        for row in pool.imap(run, tasks):
            print(json.dumps(row), flush=True)
            rows.append(row)
    rand = random_returns(gym.make(env_id), args.test_episodes, seed=TEST_EPISODE_SEED)
    tests = np.array([r["test_return"] for r in rows])
    learner = ("ModelPlanner" if args.planner else "SAC" if args.sac else
               "xcsf" if args.xcsf else "XCSRR")
    summary = {"env": env_id, "learner": learner,
               "planner_options": options, "agent_options": agent_kw,
               "steps": args.steps, "seeds": list(seeds),
               "gamma": None if args.planner or args.sac else
               (XCSF_GAMMA if args.xcsf else xcsrr.Params().gamma) if args.gamma is None
               else args.gamma,
               "mean_test_return": round(float(tests.mean()), 1),
               "min": round(float(tests.min()), 1), "max": round(float(tests.max()), 1),
               "random_test_return": round(float(rand.mean()), 1),
               "centre_action_test_return":
                   round(float(centre_returns(gym.make(env_id), args.test_episodes).mean()), 1),
               "median_train_cpu_seconds":
                   round(float(np.median([r["train_cpu_seconds"] for r in rows])), 1),
               "median_test_cpu_seconds":
                   round(float(np.median([r["test_cpu_seconds"] for r in rows])), 1)}
    print(json.dumps(summary))
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"summary": summary, "seeds": rows}, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    selecting()  # a study chooses: the validation and test sequences are out of reach
    main()
