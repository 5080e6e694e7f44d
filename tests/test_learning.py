# SPDX-License-Identifier: MIT
"""Online learning from a reward, on the problems of the learning suite
(studies/learning_suite.py) at reduced budgets, with the library's defaults. Bounds are
the scores measured with these seeds plus a modest margin; each must also beat the best
constant action (the trivial baseline) by a margin."""
import importlib.util
import pathlib

import pytest
import xcsrr

_path = pathlib.Path(__file__).resolve().parents[1] / "studies" / "learning_suite.py"
_spec = importlib.util.spec_from_file_location("learning_suite", _path)
suite = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(suite)

# name: (seed, steps, measured score, bound, largest fraction of the constant baseline)
CASES = {
    # Linear actions (the default): plane 0.024 against 0.056 with constant actions, which
    # need fewer steps on sine (0.045 at this budget; 0.043 against 0.029 at 20k steps).
    "sine": (1, 10000, 0.054, 0.062, 0.3),
    "plane": (1, 10000, 0.024, 0.030, 0.5),
    "curve": (1, 10000, 0.063, 0.073, 0.4),
    "steps": (1, 20000, 0.065, 0.075, 0.4),
    "bandit": (2, 15000, 0.071, 0.082, 0.5),
    # 3 -> 3: regret of 10; the best constant action 1.80, constant predictions 1.76.
    "bench": (1, 15000, 1.338, 1.5, 0.85),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_learns_the_suite_maps(name):
    seed, steps, measured, bound, frac = CASES[name]
    r = suite.run_map(name, seed, xcsrr.Params(), quick=True, steps=steps)
    assert r["score"] < bound, (name, r["score"], measured)
    assert r["score"] < frac * r["baseline"], (name, r["score"], r["baseline"])


def test_corridor_reaches_the_goal_near_the_optimum():
    # Multi-step credit (gamma 0.71): greedy test rollouts within 25% of the optimal
    # number of steps (measured 1.07 with seed 3, and at most 1.11 at every test during
    # training); a policy that never arrives scores 9.8.
    r = suite.run_corridor(3, xcsrr.Params(), quick=True)
    assert r["score"] < 1.3 and max(r["curve"]) < 1.45, r


def test_mux6_learns_the_real_multiplexer():
    # 30k explore/exploit trial pairs at N 2000: measured 0.9535 on 2000 held-out inputs
    # and 0.961 online with seed 1 (constant actions 0.968 and 0.955; 0.9655 and 0.950
    # without the best-action deletion,
    # 0.962 and 0.957 with epsilon_0 = 0.2 in payoff units;
    # 0.9355 and 0.929 with constant predictions and roulette parents); the majority
    # class scores 0.51.
    r = suite.run_mux6(1, xcsrr.Params(), quick=True)
    assert r["score"] > 0.945 and r["online"] > 0.94, r
