# SPDX-License-Identifier: MIT
"""xcsf driven one single-step trial at a time through its step API, for the benchmarks
and the learning suite that set it beside xcsrr (bench/bench_xcsf.py,
studies/learning_suite.py)."""

import numpy as np


def trial(xc, x, explore, correct=None, reward=1.0):
    """One trial of one step on input x: xcsf's decision (an integer action), explore or
    exploit; with the correct action given, the update crediting reward when the decision
    is it and 0 otherwise. Returns the action."""
    xc.init_trial()
    xc.init_step()
    act = xc.decision(x, explore)
    if correct is not None:
        xc.update(reward if act == correct else 0.0, True)
    xc.end_step()
    xc.end_trial()
    return act


def decisions(xc, X):
    """The exploit decisions on the rows of X, a trial each (xcsf's exploit decision may
    still cover), as an array."""
    return np.array([trial(xc, np.ascontiguousarray(x), False) for x in X])
