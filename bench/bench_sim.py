# SPDX-License-Identifier: MIT
"""Simulation step timings (JSON): the bare C++ plant step, the C++ replay loop and the
Gymnasium environment step.

``cpp_step_us`` comes from the standalone bench binary's JSON (``xcsrr_bench``, its
``sim`` object; found as ``$XCSRR_BENCH``, in ``$XCSRR_CORE_DIR`` or in the installed
package's ``bin``; left out when there is none). ``run_actions_step_us`` is the time per
step of ``loop.run_actions`` (C++ with the GIL released: observe, step, record the
trace) and ``env_step_us`` that of ``env.step``, both on a slow sine command.
"""

import json
import os
import pathlib
import subprocess
import time

import numpy as np
import xcsrr
from xcsrr import envs, loop

PLANTS = ("torso", "torso_xz", "ballscrew")


def bench_binary():
    for path in (os.environ.get("XCSRR_BENCH"),
                 os.environ.get("XCSRR_CORE_DIR") and
                 os.path.join(os.environ["XCSRR_CORE_DIR"], "xcsrr_bench"),
                 pathlib.Path(xcsrr.__file__).with_name("bin") / "xcsrr_bench"):
        if path and os.access(path, os.X_OK):
            return str(path)
    return None


def cpp_step_us(binary, steps=20000, repeat=3):
    # The bench binary times each plant's step over max(2000, --measure) steps; its agent
    # part is kept small here.
    best = {}
    for _ in range(repeat):
        out = subprocess.run([binary, "--train", "100", "--N", "100", "--measure", str(steps)],
                             check=True, capture_output=True, text=True).stdout
        for name in PLANTS:
            t = json.loads(out)["sim"][f"{name}_step_us"]
            best[name] = min(best.get(name, t), t)
    return best


def commands(n_act, steps, warmup):
    return 0.8 * np.sin(0.01 * np.arange(steps + warmup))[:, None].repeat(n_act, 1)


def run_actions_step_us(plant, steps=20000, warmup=2000):
    acts = commands(plant.n_act, steps, warmup)
    plant.reset(1)
    loop.run_actions(plant, acts[:warmup])
    t0 = time.perf_counter()
    loop.run_actions(plant, acts[warmup:])
    return (time.perf_counter() - t0) / steps * 1e6


def env_step_us(env, steps=20000, warmup=2000):
    env.reset(seed=1)
    acts = commands(env.action_space.shape[0], steps, warmup)
    for k in range(warmup):
        env.step(acts[k])
    t0 = time.perf_counter()
    for k in range(warmup, warmup + steps):
        env.step(acts[k])
    return (time.perf_counter() - t0) / steps * 1e6


def main():
    binary = bench_binary()
    cpp = cpp_step_us(binary) if binary else {}
    out = {}
    for name, env in zip(PLANTS, (envs.TorsoEnv(), envs.TorsoEnv(motors="xz"),
                                  envs.BallScrewEnv())):
        out[name] = {
            **({"cpp_step_us": cpp[name]} if name in cpp else {}),
            "run_actions_step_us": min(run_actions_step_us(env.plant) for _ in range(3)),
            "env_step_us": min(env_step_us(env) for _ in range(3)),
        }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
