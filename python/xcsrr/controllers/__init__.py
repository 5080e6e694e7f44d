# SPDX-License-Identifier: MIT
"""The controllers of the experiment, all behind one interface (docs/controllers.md).

``make(name, plant_factory, seed, **options)`` builds one; ``train(plant, steps)`` learns
online on the caller's plant, ``test(plant, steps, seed=None)`` runs with learning off.
"""

from __future__ import annotations

from typing import Any, Callable

from ._base import Controller, PlantSpec, describe
from .classifier import ClassifierController
from .linear import LQR, Locked
from .nn import CTRNNController
from .oracle import Oracle
from .yardstick import Constant, Feedforward

NAMES = ("locked", "xcsrr", "xcsrr_reward", "xcsrr_table1", "xcsrr_adaptive", "xcsr", "nn",
         "constant", "feedforward", "lqr", "oracle", "sac", "ppo")
CLASSIFIERS = ("xcsrr", "xcsrr_reward", "xcsrr_table1", "xcsrr_adaptive", "xcsr")
#: Stable-Baselines3 controllers (the optional "sac" extra; ImportError without it).
SB3 = ("sac", "ppo")


def preload(name: str) -> None:
    """Imports what ``make(name, ...)`` imports on first use (the SB3 controllers: SB3 and
    torch), so that a caller timing a controller's build can leave the process's one-time
    imports out. ImportError as ``make`` raises it."""
    if name in SB3:
        from .sb3 import _import_sb3

        _import_sb3()


def make(name: str, plant_factory: Callable[[], Any], seed: int, **options: Any) -> Controller:
    """A controller by name (one of ``NAMES``) for plants from ``plant_factory``; every
    random choice flows from ``seed``. Unknown names or options raise ValueError."""
    if name not in NAMES:
        raise ValueError(f"unknown controller {name!r}; known: {', '.join(NAMES)}")
    if name in CLASSIFIERS:
        return ClassifierController(name, plant_factory, seed, **options)
    if name in SB3:
        from .sb3 import SB3Controller

        return SB3Controller(name, plant_factory, seed, **options)
    cls = {"locked": Locked, "nn": CTRNNController, "constant": Constant,
           "feedforward": Feedforward, "lqr": LQR, "oracle": Oracle}[name]
    return cls(plant_factory, seed, **options)


__all__ = ["NAMES", "make", "preload", "Controller", "PlantSpec", "describe"]
