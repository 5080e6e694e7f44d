# SPDX-License-Identifier: MIT
"""Simulation step timings: C++ plant step and Gymnasium environment step (JSON)."""

import json
import time

import numpy as np
from xcsrr import envs, sim


def env_step_us(env, steps=20000, warmup=2000):
    env.reset(seed=1)
    acts = 0.8 * np.sin(0.01 * np.arange(steps + warmup))[:, None].repeat(
        env.action_space.shape[0], 1)
    for k in range(warmup):
        env.step(acts[k])
    t0 = time.perf_counter()
    for k in range(warmup, warmup + steps):
        env.step(acts[k])
    return (time.perf_counter() - t0) / steps * 1e6


def main():
    out = {}
    for name, env in (("torso", envs.TorsoEnv()), ("torso_xz", envs.TorsoEnv(motors="xz")),
                      ("ballscrew", envs.BallScrewEnv())):
        out[name] = {
            "cpp_step_us": min(sim.bench_plant_step_us(env.plant, 20000) for _ in range(3)),
            "env_step_us": min(env_step_us(env) for _ in range(3)),
        }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
