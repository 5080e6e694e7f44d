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
from .yardstick import Constant, Feedforward, FeedforwardLS

NAMES = ("locked", "xcsrr_reward", "xcsrr_model", "xcsrr_table1", "xcsrr_model_adaptive",
         "xcsr", "nn", "constant", "feedforward", "feedforward_ls", "lqr", "oracle", "sac",
         "ppo")
#: The classifier-system controllers, each with the ``ClassifierController`` variant it
#: builds (the learner's configuration: the library's with a payoff model identified
#: online, the library's with the plant's model, Table 1's, the adaptive threshold's,
#: XCSR's discretised actions).
CLASSIFIERS = {"xcsrr_reward": "xcsrr_reward", "xcsrr_model": "xcsrr",
               "xcsrr_table1": "xcsrr_table1", "xcsrr_model_adaptive": "xcsrr_adaptive",
               "xcsr": "xcsr"}
#: Stable-Baselines3 controllers (the optional "sac" extra; ImportError without it).
SB3 = ("sac", "ppo")
#: What each controller is given (its information class), the table's groups:
#: "reward": the observation and the measured reward only, any model identified online
#: from the same data and its cost counted; "model": it calls the plant's own equations
#: or parameters (the disturbance estimate through the rigid-body model, the cancelling
#: command, the model-computed counterfactual credit; lqr reads the model's disturbance
#: estimate and identifies its linear model with the true disturbance); "future": the
#: disturbance to come. A new controller needs one entry here to appear in its group.
INFORMATION = {"locked": "reward", "xcsrr_reward": "reward", "xcsrr_table1": "reward",
               "nn": "reward",
               "constant": "reward", "sac": "reward", "ppo": "reward",
               "xcsrr_model": "model", "xcsrr_model_adaptive": "model", "xcsr": "model",
               "feedforward": "model", "feedforward_ls": "model", "lqr": "model",
               "oracle": "future"}
#: The information classes in table order, with their labels.
CLASSES = {"reward": "reward only", "model": "given the plant's model",
           "future": "given the future"}


def information(name: str) -> str:
    """The information class of a controller ("reward", "model" or "future")."""
    try:
        return INFORMATION[name]
    except KeyError:
        raise ValueError(f"controller {name!r} has no information class; "
                         f"known: {', '.join(INFORMATION)}") from None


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
        ctl = ClassifierController(CLASSIFIERS[name], plant_factory, seed, **options)
        ctl.name = name
        return ctl
    if name in SB3:
        from .sb3 import SB3Controller

        return SB3Controller(name, plant_factory, seed, **options)
    cls = {"locked": Locked, "nn": CTRNNController, "constant": Constant,
           "feedforward": Feedforward, "feedforward_ls": FeedforwardLS, "lqr": LQR,
           "oracle": Oracle}[name]
    return cls(plant_factory, seed, **options)


__all__ = ["NAMES", "CLASSIFIERS", "SB3", "INFORMATION", "CLASSES", "information", "make",
           "preload", "Controller", "PlantSpec", "describe"]
