# SPDX-License-Identifier: MIT
"""Simulated plants (the ROBIAN-like torso, the ball-screw rig, the spring-damper and any
other of cpp/sim), their parameters, and the torso's and the rig's analytic bounds of
docs/physics.md (the loop that runs them: ``xcsrr.loop``).

Frame convention: Y is vertical (gravity along -Y), X and Z are horizontal. Sensor
readings are the load the mechanism exerts on its support, in N and N m about the
sensor point, world frame.
"""

from __future__ import annotations

import math
from typing import Any, Dict, Optional

import numpy as np

from . import _core
from .plants import ballscrew as _ballscrew
from .plants import torso as _torso
from .seeds import TEST_SEED_BASE  # noqa: F401  (envs draws its training seeds below it)

#: Every plant of the core, its class name -> (the class, its parameters' class): the
#: plants of cpp/sim, each a name of this module too (``sim.SpringDamper``,
#: ``sim.SpringDamperParams``); a new plant's C++ class appears here without an edit.
PLANT_CLASSES: Dict[str, tuple] = {name: (getattr(_core, name), getattr(_core, params))
                                   for name, params in _core.PLANTS}
globals().update({c.__name__: c for pair in PLANT_CLASSES.values() for c in pair})
Torso, TorsoParams = PLANT_CLASSES["Torso"]  # the torso's and the rig's bounds below
BallScrew, BallScrewParams = PLANT_CLASSES["BallScrew"]
Plant = _core.Plant
Disturbance = _core.Disturbance
DisturbanceParams = _core.DisturbanceParams
feature_names = _core.feature_names

#: Disturbance modes of ``DisturbanceParams.mode``.
#: Values ``Plant.step_into`` writes after the observation: sensor force (3), sensor torque (3),
#: disturbance (3).
STEP_INFO_SIZE: int = _core.STEP_INFO_SIZE
STEPS, CYCLES = 0, 1

def _fields(obj: Any) -> list:
    return sorted(k for k in dir(type(obj)) if not k.startswith("_"))


def _fill(p: Any, kw: Dict[str, Any], what: str) -> Any:
    names = set(_fields(p))
    for k, v in kw.items():
        if k not in names:
            raise TypeError(f"unknown {what} parameter {k!r}; known: {sorted(names)}")
        if k == "disturbance":
            v = v if isinstance(v, DisturbanceParams) else disturbance_params(**dict(v))
        setattr(p, k, v)
    p.check()  # ValueError naming the first field out of its range
    return p


def disturbance_params(**kw: Any) -> DisturbanceParams:
    """A ``DisturbanceParams`` with the given fields changed (``mode`` may be "steps"
    or "cycles")."""
    if isinstance(kw.get("mode"), str):
        modes = {"steps": STEPS, "cycles": CYCLES}
        if kw["mode"] not in modes:
            raise ValueError(f"mode must be 'steps' or 'cycles', got {kw['mode']!r}")
        kw["mode"] = modes[kw["mode"]]
    return _fill(DisturbanceParams(), kw, "disturbance")


def torso_params(**kw: Any) -> TorsoParams:
    """A ``TorsoParams`` with the given fields changed; ``motors="x"`` or ``"xz"`` sets
    ``drive_z``; ``disturbance`` may be a dict of disturbance fields."""
    motors = kw.pop("motors", None)
    if motors is not None:
        if motors not in ("x", "xz"):
            raise ValueError(f"motors must be 'x' or 'xz', got {motors!r}")
        kw["drive_z"] = motors == "xz"
    return _fill(TorsoParams(), kw, "torso")


def ballscrew_params(**kw: Any) -> BallScrewParams:
    """A ``BallScrewParams`` with the given fields changed; ``disturbance`` may be a dict
    of disturbance fields."""
    return _fill(BallScrewParams(), kw, "ball-screw")


# Analytic bounds (docs/physics.md, "Analysis").

def torso_cancel_offset(force: float, params: Optional[TorsoParams] = None) -> float:
    """X mass offset (m) whose weight cancels the tipping moment of a steady force
    (N) along X at the shoulder: x = -h F / (m g)."""
    return _torso.cancel_offset(params or TorsoParams(), 1, force)


def torso_max_cancellable_force(params: Optional[TorsoParams] = None) -> float:
    """Largest steady shoulder force (N) whose moment the X mass can cancel within its
    stroke: m g s / h."""
    p = params or TorsoParams()
    return p.mass_x * p.gravity * p.stroke_x / p.shoulder_height


def torso_zero(params: Optional[TorsoParams] = None) -> float:
    """Right-half-plane zero (rad/s) from X mass position to the tipping moment,
    M_z = m (y s^2 - g) x: sqrt(g / y)."""
    p = params or TorsoParams()
    return math.sqrt(p.gravity / p.height_x)


def force_reduction_bound(force: Any) -> float:
    """Upper bound on the RMS reduction of a horizontal force F(t) by any bounded-stroke
    mass over a long record: 1 - |mean F| / RMS F."""
    f = np.asarray(force, dtype=np.float64)
    rms = float(np.sqrt(np.mean(f * f)))
    return 0.0 if rms == 0 else 1.0 - abs(float(np.mean(f))) / rms


def ballscrew_excursion(amplitude: float, frequency: float,
                        params: Optional[BallScrewParams] = None) -> float:
    """Carriage travel (m) that cancels one disturbance cycle of amplitude (N) and
    frequency (Hz) exactly: A / (m w^2)."""
    p = params or BallScrewParams()
    w = 2 * math.pi * frequency
    return amplitude / (p.carriage_mass * w * w)


def ballscrew_cancel_force(force: float, params: Optional[BallScrewParams] = None) -> float:
    """Nut force (N) whose carriage acceleration cancels a disturbance force (N) on the
    sensor, F_x = F_d - m_c x'' = 0 with (m_c + m_r) x'' = f: f = (m_c + m_r) F_d / m_c,
    m_r the rotor's inertia reflected to the nut, J (2 pi / lead)^2."""
    return _ballscrew.cancel_force(force, params or BallScrewParams())


def ballscrew_min_frequency(params: Optional[BallScrewParams] = None) -> float:
    """Lowest cycle frequency (Hz) at which a full-amplitude cycle fits in the half
    stroke: sqrt(max / (m s)) / (2 pi)."""
    p = params or BallScrewParams()
    return math.sqrt(p.disturbance.max / (p.carriage_mass * p.stroke)) / (2 * math.pi)


def ballscrew_stall_force(params: Optional[BallScrewParams] = None) -> float:
    """The motor's largest force on the carriage (N), at stall: eta k Kt V / R with
    k = 2 pi / lead. Larger sensor forces come from the stroke stops, not the motor."""
    p = params or BallScrewParams()
    k = 2 * math.pi / p.lead
    return p.efficiency * k * p.torque_constant * p.voltage / p.resistance


def steady_force_travel(force: float, duration: float,
                        params: Optional[BallScrewParams] = None) -> float:
    """Travel (m) a carriage needs to cancel a constant force for a duration (s) from
    rest: F t^2 / (2 m)."""
    p = params or BallScrewParams()
    return force * duration * duration / (2 * p.carriage_mass)
