# SPDX-License-Identifier: MIT
"""One description per plant, registered once: what the controllers and the experiment
need to know of a plant (its name, its C++ type, how to build it for a setting, its
driven joints, bounds and cost outputs, the commands that cancel a load, each
controller's settings on it) lives in the plant's own module (``torso``, ``ballscrew``,
``spring_damper``). A new plant is a C++ ``Plant`` subclass and one module here that
calls ``register``, found without an edit here (``MODULES``; docs/usage.md, "A new plant").

``of(plant)`` gives the description of a plant object, ``named(name)`` the one of a
name (the experiment's ``rig``); ``PLANTS`` maps every name to its description."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

import numpy as np


@dataclass
class PlantSpec:
    """What the controllers need to know of a plant object: the driven joints, their
    limits, and which sensor components make the cost."""

    kind: str                 # the plant's registered name ("torso", "ballscrew", ...)
    n_act: int
    n_obs: int
    n_joints: int
    dt: float
    joints: List[int]         # driven joints, in action order
    stroke: np.ndarray        # per driven joint (m)
    speed_max: np.ndarray     # per driven joint (m/s)
    accel_max: np.ndarray     # per driven joint (m/s^2); inf when none
    servo_gain: float         # position servo rate gain (1/s); 0 for a force-driven plant
    cost: List[tuple]         # cost outputs: ("torque" | "force", axis) per driven axis
    force: List[tuple]        # horizontal force outputs per driven axis
    disturbance_axes: List[int]
    cost_ref: float           # scale of the cost outputs (N m or N)
    force_drive: bool = False  # commanded by a force (the rig's nut) rather than a position

    @property
    def outputs(self) -> List[tuple]:
        return self.cost + self.force


@dataclass
class Formulation:
    """A controller's settings on a plant: options over the controller's defaults,
    learner parameters over the learner's (``Params``), and the options of its identified
    payoff model (``loop.IdentifiedModel``)."""

    options: Dict[str, Any] = field(default_factory=dict)
    params: Dict[str, Any] = field(default_factory=dict)
    model: Dict[str, Any] = field(default_factory=dict)


class Description:
    """A plant's description. Subclasses (one per plant module) set ``name``, ``type``
    and ``formulations`` and implement ``make``, ``describe``, ``cancelling_commands``,
    ``cancelling_command``, ``cost_observations`` and ``track``; ``inertial_height`` is
    None unless the plant splits its moment, ``force_limit`` unless it has a force
    drive."""

    name: str = ""
    type: Any = None
    #: Commanded by a force through a force-mode driver (else by a position servo).
    force_drive: bool = False
    #: The controllers' settings on this plant, by controller: "xcsrr" (the library's
    #: classifier controllers), "xcsrr_table1", "xcsrr_reward" (over "xcsrr"'s),
    #: "counterfactual" (the learner's parameters under the counterfactual credit), "nn",
    #: "feedforward", "feedforward_ls". A controller absent here keeps its own defaults.
    formulations: Dict[str, Formulation] = {}

    def formulation(self, controller: str, n_act: int = 1) -> Optional[Formulation]:
        """The settings of ``controller`` on this plant with ``n_act`` driven axes (None:
        the controller's own defaults)."""
        return self.formulations.get(controller)

    def force_limit(self, plant: Any) -> Optional[float]:
        """The largest force (N) of the force drive, or None without one."""
        return None

    def disturbance_range(self, plant: Any) -> tuple:
        """The range (N) of the disturbance force along an axis: steps in [0, max] (or
        [-max, max] when symmetric), zero-impulse cycles, which swing both ways, in
        [-max, max]."""
        from ..sim import CYCLES

        d = plant.params.disturbance
        m = float(d.max)
        return (-m if d.symmetric or d.mode == CYCLES else 0.0), m

    def make(self, motors: str = "-", hold: Any = None) -> Any:
        """A fresh plant of an experiment setting (disturbance seed 0)."""
        raise NotImplementedError

    def setting(self, motors: str, hold: Any) -> tuple:
        """The (motors, hold) of an experiment setting on this plant: ("-", None) for a
        plant with one configuration and no disturbance hold to choose."""
        return "-", None

    def describe(self, plant: Any) -> PlantSpec:
        raise NotImplementedError

    def cancelling_commands(self, plant: Any, lo: float, hi: float, margin: float) -> np.ndarray:
        """Per driven axis, [low, high] of the commands that cancel a load in [lo, hi]
        (N), widened by ``margin``."""
        raise NotImplementedError

    def cancelling_command(self, params: Any, joints: List[int], load: np.ndarray) -> np.ndarray:
        """The command that cancels a load (N, per driven axis) by the plant's equations."""
        raise NotImplementedError

    def cost_observations(self, spec: PlantSpec) -> List[int]:
        """The indices of the observation that hold the cost outputs."""
        raise NotImplementedError

    def track(self, plant: Any, target: np.ndarray, stroke: np.ndarray) -> np.ndarray:
        """The command that moves the driven joints toward ``target`` (fractions of the
        stroke), before clipping to [-1, 1]."""
        raise NotImplementedError

    def inertial_height(self, plant: Any) -> Any:
        """The height (m) of the driven mass whose inertia makes part of the cost
        moment, or None."""
        return None

    def __repr__(self) -> str:
        return f"<plant {self.name}>"


PLANTS: Dict[str, Description] = {}


def register(desc: Description) -> Description:
    """Add a plant's description (once per name)."""
    if desc.name in PLANTS:
        raise ValueError(f"a plant named {desc.name!r} is registered already")
    PLANTS[desc.name] = desc
    return desc


def named(name: str) -> Description:
    """The description of a registered plant name; ValueError for another."""
    try:
        return PLANTS[name]
    except (KeyError, TypeError):
        raise ValueError(f"unknown rig {name!r}; known: {sorted(PLANTS)}") from None


def name_of(plant: Any) -> str:
    """The registered name of a plant object, or its type's name when unregistered."""
    for desc in PLANTS.values():
        if isinstance(plant, desc.type):
            return desc.name
    return type(plant).__name__


def of(plant: Any) -> Description:
    """The description of a plant object; ValueError for an unregistered type."""
    for desc in PLANTS.values():
        if isinstance(plant, desc.type):
            return desc
    raise ValueError(f"unsupported plant {type(plant).__name__}")


def describe(plant: Any) -> PlantSpec:
    """The ``PlantSpec`` of a registered plant object."""
    return of(plant).describe(plant)


def _load_modules() -> List[str]:
    """Imports every module of this package (each registers its plant): the torso and the
    rig first (the experiment's order), then the others by name; a new plant's module is
    found without an edit here."""
    import importlib
    import pkgutil

    found = sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_"))
    order = [n for n in ("torso", "ballscrew") if n in found]
    order += [n for n in found if n not in order]
    for n in order:
        importlib.import_module(f"{__name__}.{n}")
    return order


MODULES: List[str] = _load_modules()
from . import torso, ballscrew, spring_damper  # noqa: E402,F401,I001  (loaded above)

__all__ = ["PlantSpec", "Formulation", "Description", "PLANTS", "MODULES", "register", "named",
           "name_of", "of", "describe", "torso", "ballscrew", "spring_damper"]
