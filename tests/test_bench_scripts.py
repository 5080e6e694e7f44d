# SPDX-License-Identifier: MIT
"""The Python benchmarks' timed bodies run on the library's public names (a renamed or
moved function breaks them here, not at the next measurement): bench/bench_sim.py's two
loops on a few steps of each plant."""

import importlib.util
import pathlib

import pytest
from xcsrr import envs

BENCH = pathlib.Path(__file__).resolve().parents[1] / "bench"


def _script(name):
    spec = importlib.util.spec_from_file_location(name, BENCH / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("make", [envs.TorsoEnv, envs.BallScrewEnv])
def test_bench_sim_loops_run(make):
    sim = _script("bench_sim")
    env = make()
    assert 0.0 < sim.run_actions_step_us(env.plant, steps=200, warmup=20) < 1e5
    assert 0.0 < sim.env_step_us(env, steps=200, warmup=20) < 1e5
