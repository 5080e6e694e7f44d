# SPDX-License-Identifier: MIT
"""Gymnasium environments of the simulated plants: ``xcsrr/Torso-v0`` and
``xcsrr/BallScrew-v0`` (registered with ``max_episode_steps=2000``: the episode limit is
Gymnasium's ``TimeLimit``, the environments themselves never end an episode).

One ``step`` is one 5 ms control step. ``xcsrr.envs.wrappers`` has the classifier
controllers' command path (a decision every 30 steps, a 60-step command lag), without
which standard RL makes the inertial moment worse than no control.

Vector environments: ``gym.make_vec("xcsrr/Torso-v0", num_envs=n,
vectorization_mode="sync")`` (or ``"async"``) builds n copies through ``gym.make``;
there is no native vectorised implementation (``vector_entry_point``).

Copies: ``copy.deepcopy(env)`` and ``pickle`` work by reconstruction: the constructor
arguments, the plant seed of the last reset and the actions applied since are pickled,
and unpickling rebuilds the plant and replays them (the plants have no state snapshot).
With the default exact solver the copy continues bit for bit; a Torso with
``iterations > 0`` (ODE's QuickStep, process-wide random state) does not.
"""

from __future__ import annotations

import math
from typing import Any, Optional

import numpy as np

try:
    import gymnasium as gym
    from gymnasium import spaces
except ImportError:  # pragma: no cover - gymnasium is the "sim" extra
    gym = None

from .. import _check, _core, sim

_ENV_BASE = gym.Env if gym is not None else object
_F64 = np.dtype(np.float64)

#: Reward shapes of the ``reward`` option.
REWARDS = ("clipped", "linear", "quadratic")
#: Episode length (control steps) of the registered environments' ``TimeLimit``.
MAX_EPISODE_STEPS = 2000


def _plain(v: Any) -> Any:
    # Constructor arguments in picklable form (parameter objects as dicts of fields).
    if isinstance(v, sim.DisturbanceParams):
        return {k: getattr(v, k) for k in sim._fields(v) if k != "check"}
    return v


class _PlantEnv(_ENV_BASE):
    """Common part: a C++ plant stepped once per ``step``, actions in [-1, 1]. The plant
    is ``self.plant`` (its ``scene_array()`` is what ``render.snapshot`` draws).

    ``reward``: "clipped" (the plant's reward, ``scale max(0, 1 - e)``, flat at 0 beyond
    e = 1), "linear" (``scale (1 - e)``, unclipped: negative beyond e = 1) or
    "quadratic" (``scale (1 - e^2)``), e the plant's normalised error (docs/physics.md).
    ``dtype``: of the spaces, observations and actions (np.float64 or np.float32; the
    plant computes in double either way)."""

    # rgb_array needs the renderer (xcsrr.WITH_RENDER).
    metadata = {"render_modes": ["rgb_array"] if _core.with_render else [], "render_fps": 200}
    _camera = dict(eye=(0.75, 0.65, 0.95), target=(0.0, 0.27, 0.0), up=(0.0, 1.0, 0.0))

    def __init__(self, plant: Any, render_mode: Optional[str], width: int, height: int,
                 reward: str = "clipped", dtype: Any = np.float64,
                 kwargs: Optional[dict] = None) -> None:
        if gym is None:
            raise ImportError("the xcsrr environments need gymnasium: "
                              "pip install 'xcsrr[sim]'")
        if render_mode == "rgb_array" and not _core.with_render:
            raise ValueError("render_mode 'rgb_array' needs the renderer, and xcsrr was built "
                             "without it (XCSRR_WITH_RENDER=OFF)")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if reward not in REWARDS:
            raise ValueError(f"reward must be one of {REWARDS}, got {reward!r}")
        dt = np.dtype(dtype)
        if dt not in (np.float64, np.float32):
            raise ValueError(f"dtype must be np.float64 or np.float32, got {dtype!r}")
        self.plant = plant
        self.render_mode = render_mode
        self.reward_mode = reward
        self._reward_scale = float(plant.params.reward_scale)
        self.dtype = dt.type
        self.width, self.height = int(width), int(height)
        self._n = plant.n_obs
        self._ashape = (plant.n_act,)
        self.observation_space = spaces.Box(np.asarray(plant.obs_low, dt),
                                            np.asarray(plant.obs_high, dt), dtype=dt.type)
        self.action_space = spaces.Box(-1.0, 1.0, shape=self._ashape, dtype=dt.type)
        self.metadata = dict(self.metadata, render_fps=int(round(1.0 / plant.dt)))
        self._buf = np.zeros(self._n + _core.STEP_INFO_SIZE)
        self._renderer = None
        # What pickling needs: the constructor arguments, the last reset, the actions since.
        self._kwargs = {k: _plain(v) for k, v in (kwargs or {}).items()}
        self._plant_seed: Optional[int] = None
        self._actions: list = []

    def _obs(self, o: np.ndarray) -> np.ndarray:
        return o if self.dtype is np.float64 else o.astype(self.dtype)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Reset to rest. The disturbance seed is ``options["plant_seed"]`` when given,
        else drawn from the environment's generator (seeded by ``seed``). Seeds are
        integers in [0, 2**64): TypeError for another type, ValueError out of range."""
        if seed is not None:
            seed = _check.seed(seed)
        if options is not None and not isinstance(options, dict):
            raise TypeError(f"options must be a dict or None, got {type(options).__name__}")
        super().reset(seed=seed)
        if options and "plant_seed" in options:
            ps = _check.seed(options["plant_seed"])
        else:
            ps = int(self.np_random.integers(0, sim.TEST_SEED_BASE))
        self.plant.reset(ps)
        self._plant_seed = ps
        self._actions = []
        return self._obs(self.plant.observe()), self._info(
            self.plant.sensor_force, self.plant.sensor_torque, self.plant.disturbance, ps)

    def _info(self, f, t, d, ps=None):
        info = {"sensor_force": f, "sensor_torque": t, "disturbance": d}
        if ps is not None:
            info["plant_seed"] = ps
        return info

    def _error(self, f: np.ndarray, t: np.ndarray) -> float:
        raise NotImplementedError

    def step(self, action: Any):
        """Apply an action in [-1, 1] (clipped) for one control step. Never terminates
        or truncates (the episode limit is the ``TimeLimit`` of ``gym.make``). Raises
        TypeError for non-numeric actions (strings, objects, bools), ValueError for a
        wrong shape or non-finite values."""
        # A float64 array (the common call) needs no conversion.
        a = action if type(action) is np.ndarray and action.dtype == _F64 else \
            _check.numeric_array(action, "action")
        if a.shape != self._ashape:
            raise ValueError(f"action must have shape {self._ashape}, got {a.shape}")
        # The values as Python floats: their finiteness element by element (an action has
        # one or two; ten times np.isfinite's speed) and the record the replay of a copy
        # reads (the caller may change its array after the call).
        v = a.tolist()
        if not all(map(math.isfinite, v)):
            raise ValueError("action must be finite")
        b = self._buf
        # The binding copies a strided view into a contiguous array itself.
        r = self.plant.step_into(a, b)
        self._actions.append(v)
        # One copy of the buffer; the observation and the info's arrays are its parts.
        c = b.copy()
        n = self._n
        if self.reward_mode != "clipped":
            e = self._error(c[n:n + 3], c[n + 3:n + 6])
            r = self._reward_scale * (1.0 - (e if self.reward_mode == "linear" else e * e))
        o = c[:n]
        return (o if self.dtype is np.float64 else o.astype(self.dtype), r, False, False,
                {"sensor_force": c[n:n + 3], "sensor_torque": c[n + 3:n + 6],
                 "disturbance": c[n + 6:n + 9]})

    # Pickling by reconstruction: rebuild from the constructor arguments, reset with the
    # last plant seed and replay the actions since (the plants have no state snapshot).
    def __getstate__(self) -> dict:
        state = {k: v for k, v in self.__dict__.items()
                 if k not in ("plant", "_renderer", "_buf")}
        state["_actions"] = np.array(self._actions, dtype=np.float64).reshape(
            -1, self._ashape[0])
        return state

    def __setstate__(self, state: dict) -> None:
        actions = state.pop("_actions")
        other = type(self)(render_mode=state["render_mode"], **state["_kwargs"])
        self.__dict__.update(other.__dict__)
        self.__dict__.update(state)
        self._actions = []
        if self._plant_seed is not None:
            self.plant.reset(self._plant_seed)
            for a in actions:
                self.plant.step_into(a, self._buf)
                self._actions.append(a.tolist())

    def render(self):
        """An RGB snapshot (height, width, 3) of the current state in ``rgb_array``
        mode; None otherwise."""
        if self.render_mode != "rgb_array":
            return None
        return self.snapshot()

    def snapshot(self, path: Any = None) -> np.ndarray:
        """Render the current state (any render mode); also write a PNG when ``path``
        is given. Raises RuntimeError when the core is built without the renderer."""
        if not _core.with_render:
            raise RuntimeError("xcsrr was built without the renderer (XCSRR_WITH_RENDER=OFF)")
        from .. import render

        if self._renderer is None:
            r = render.Renderer(self.width, self.height)
            g = r.ground
            g.up_axis, g.height, g.half_extent, g.spacing = 1, 0.0, 1.0, 0.1
            r.ground = g
            self._renderer = r
        img = render.render_scene(self.plant.scene_array(), render.Camera(**self._camera),
                                  renderer=self._renderer)
        if path is not None:
            render.save_png(path, img)
        return img

    def close(self) -> None:
        self._renderer = None


_REMOVED = ("episode_steps was removed: the episode limit is Gymnasium's TimeLimit; pass "
            "max_episode_steps to gym.make (default 2000) or wrap with "
            "gymnasium.wrappers.TimeLimit")


class TorsoEnv(_PlantEnv):
    """The ROBIAN-like torso (docs/physics.md). ``motors``: "x" (the paper) or "xz";
    ``reward``: "clipped" (default, the plant's ``10 max(0, 1 - e)``), "linear"
    (``10 (1 - e)``) or "quadratic" (``10 (1 - e^2)``), with ``e = sqrt(sum over driven
    axes (M / moment_ref)^2 + force_weight (F / force_ref)^2)`` (moment_ref 4.5 N m: the
    clipped reward is flat at 0 beyond 4.5 N m, the other two keep a gradient);
    ``dtype``: np.float64 (default) or np.float32 spaces; other keyword arguments set
    ``TorsoParams`` fields (``disturbance`` as a dict). Observation per driven axis:
    tipping moment (N m), hip force along the axis (N), mass position (m)."""

    def __init__(self, render_mode: Optional[str] = None, *, motors: str = "x",
                 width: int = 320, height: int = 240, reward: str = "clipped",
                 dtype: Any = np.float64, **params: Any) -> None:
        if "episode_steps" in params:
            raise TypeError(_REMOVED)
        kwargs = dict(motors=motors, width=width, height=height, reward=reward, dtype=dtype,
                      **params)
        super().__init__(sim.Torso(sim.torso_params(motors=motors, **params)), render_mode,
                         width, height, reward, dtype, kwargs)
        p = self.plant.params
        self._refs = (float(self.plant.moment_ref), float(p.force_weight), float(p.force_ref))

    def _error(self, f: np.ndarray, t: np.ndarray) -> float:
        mref, w, fref = self._refs
        e2 = (t[2] / mref) ** 2 + w * (f[0] / fref) ** 2
        if self._ashape[0] == 2:
            e2 += (t[0] / mref) ** 2 + w * (f[2] / fref) ** 2
        return float(np.sqrt(e2))


class BallScrewEnv(_PlantEnv):
    """The ball-screw rig (docs/physics.md); ``reward`` and ``dtype`` as ``TorsoEnv``'s
    with ``e = |F_x| / force_ref``; other keyword arguments set ``BallScrewParams``
    fields. Observation: sensor force (N), carriage position (m) and speed (m/s)."""

    _camera = dict(eye=(0.25, 0.35, 0.55), target=(0.0, 0.05, 0.0), up=(0.0, 1.0, 0.0))

    def __init__(self, render_mode: Optional[str] = None, *, width: int = 320,
                 height: int = 240, reward: str = "clipped", dtype: Any = np.float64,
                 **params: Any) -> None:
        if "episode_steps" in params:
            raise TypeError(_REMOVED)
        kwargs = dict(width=width, height=height, reward=reward, dtype=dtype, **params)
        super().__init__(sim.BallScrew(sim.ballscrew_params(**params)), render_mode,
                         width, height, reward, dtype, kwargs)
        self._force_ref = float(self.plant.params.force_ref)

    def _error(self, f: np.ndarray, t: np.ndarray) -> float:
        return float(abs(f[0]) / self._force_ref)


def register_envs() -> None:
    """Register ``xcsrr/Torso-v0`` and ``xcsrr/BallScrew-v0`` with Gymnasium, with a
    ``TimeLimit`` of ``MAX_EPISODE_STEPS`` control steps (no-op without Gymnasium or
    when already registered). ``import xcsrr`` calls it (at once when Gymnasium is
    already imported, else when it is), and it is the package's ``gymnasium.envs``
    entry point."""
    if gym is None:
        return
    for name, entry in (("xcsrr/Torso-v0", "xcsrr.envs:TorsoEnv"),
                        ("xcsrr/BallScrew-v0", "xcsrr.envs:BallScrewEnv")):
        if name not in gym.registry:
            gym.register(id=name, entry_point=entry, max_episode_steps=MAX_EPISODE_STEPS)


__all__ = ["TorsoEnv", "BallScrewEnv", "register_envs", "REWARDS", "MAX_EPISODE_STEPS"]

# Importing this module first (before Gymnasium) registers the environments too.
register_envs()
