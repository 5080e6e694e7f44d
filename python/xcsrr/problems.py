# SPDX-License-Identifier: MIT
"""Toy learning problems with a known best action, on inputs and actions in [0, 1]: the
demo's sine and the maps of the learning suite (studies/learning_suite.py), the threshold
study and the tests. Each takes one input vector and returns the best action vector."""

from __future__ import annotations

import math

import numpy as np


def sine(x):
    """1 -> 1: 0.5 + 0.4 sin(2 pi x) (elementwise, so also for an array of inputs)."""
    return 0.5 + 0.4 * np.sin(2 * np.pi * np.asarray(x, dtype=np.float64))


def plane(x):
    """2 -> 1: 0.5 + 0.35 (x0 - x1)."""
    return np.array([0.5 + 0.35 * (x[0] - x[1])])


def curve(x):
    """1 -> 2: (x, 1 - x^2)."""
    return np.array([x[0], 1.0 - x[0] ** 2])


def bandit(x):
    """2 -> 2: a smooth two-dimensional best action."""
    return np.array([0.5 + 0.3 * math.sin(2.0 * x[0] + 3.0 * x[1]),
                     0.5 + 0.3 * math.cos(3.0 * x[0] - x[1])])


def bench(x):
    """3 -> 3: the target of xcsrr_bench."""
    return np.array([0.5 + 0.4 * math.sin(3.0 * x[0] + x[1]), x[1] * x[2],
                     1.0 - 0.5 * (x[0] + x[2])])


_LEVELS = np.array([[0.1, 0.9, 0.3, 0.7], [0.6, 0.2, 0.8, 0.4],
                    [0.9, 0.5, 0.1, 0.3], [0.2, 0.7, 0.6, 0.95]])


def steps(x):
    """2 -> 1: piecewise constant on 4 x 4 cells."""
    i, j = min(3, int(4 * x[0])), min(3, int(4 * x[1]))
    return np.array([_LEVELS[i, j]])


def mux6(x) -> int:
    """The real 6-multiplexer: the addressed bit of x[2:] (inputs thresholded at 0.5)."""
    return int(x[2 + 2 * (x[0] > 0.5) + (x[1] > 0.5)] > 0.5)


def mux11(x) -> int:
    """The real 11-multiplexer: the addressed bit of x[3:] (inputs thresholded at 0.5)."""
    return int(x[3 + 4 * (x[0] > 0.5) + 2 * (x[1] > 0.5) + (x[2] > 0.5)] > 0.5)


__all__ = ["sine", "plane", "curve", "bandit", "bench", "steps", "mux6", "mux11"]
