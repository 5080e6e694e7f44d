# SPDX-License-Identifier: MIT
"""Online learning from a reward, on the problems of the learning suite
(studies/learning_suite.py) at reduced budgets, with the continuous-action mechanisms
(greedy exploration, action noise 0.02, CACLA, fitness-weighted Eq. 2). Bounds are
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

CONTINUOUS = dict(exploration="greedy", action_noise=0.02, action_update="cacla",
                  action_weight="fitness")

# name: (seed, steps, measured score, bound, largest fraction of the constant baseline)
CASES = {
    "sine": (1, 10000, 0.138, 0.165, 0.6),
    "plane": (1, 10000, 0.088, 0.105, 0.75),
    "curve": (1, 10000, 0.198, 0.235, 0.85),
    "steps": (1, 10000, 0.182, 0.215, 0.9),
    "bandit": (2, 15000, 0.090, 0.108, 0.72),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_learns_the_suite_maps(name):
    seed, steps, measured, bound, frac = CASES[name]
    r = suite.run_map(name, seed, xcsrr.Params(**CONTINUOUS), quick=True, steps=steps)
    assert r["score"] < bound, (name, r["score"], measured)
    assert r["score"] < frac * r["baseline"], (name, r["score"], r["baseline"])


def test_corridor_reaches_the_goal_near_the_optimum():
    # Multi-step credit (gamma 0.71): greedy test rollouts within 25% of the optimal
    # number of steps (measured 1.05 with seed 1); a policy that never arrives scores 9.8.
    r = suite.run_corridor(1, xcsrr.Params(**CONTINUOUS), quick=True)
    assert r["score"] < 1.25, r
