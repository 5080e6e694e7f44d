# SPDX-License-Identifier: MIT
"""Gymnasium environments of the simulated plants: ``xcsrr/Torso-v0`` and
``xcsrr/BallScrew-v0``."""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

try:
    import gymnasium as gym
    from gymnasium import spaces
except ImportError:  # pragma: no cover - gymnasium is the "sim" extra
    gym = None

from . import _check, _core, sim

_ENV_BASE = gym.Env if gym is not None else object


class _PlantEnv(_ENV_BASE):
    """Common part: a C++ plant stepped once per ``step``, actions in [-1, 1]. The plant
    is ``self.plant`` (its ``scene_array()`` is what ``render.snapshot`` draws)."""

    # rgb_array needs the renderer (xcsrr.WITH_RENDER).
    metadata = {"render_modes": ["rgb_array"] if _core.with_render else [], "render_fps": 200}
    _camera = dict(eye=(0.75, 0.65, 0.95), target=(0.0, 0.27, 0.0), up=(0.0, 1.0, 0.0))

    def __init__(self, plant: Any, render_mode: Optional[str], episode_steps: int,
                 width: int, height: int) -> None:
        if render_mode == "rgb_array" and not _core.with_render:
            raise ValueError("render_mode 'rgb_array' needs the renderer, and xcsrr was built "
                             "without it (XCSRR_WITH_RENDER=OFF)")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if int(episode_steps) < 1:
            raise ValueError("episode_steps must be >= 1")
        self.plant = plant
        self.render_mode = render_mode
        self.episode_steps = int(episode_steps)
        self.width, self.height = int(width), int(height)
        self._n = plant.n_obs
        self._ashape = (plant.n_act,)
        self.observation_space = spaces.Box(plant.obs_low, plant.obs_high, dtype=np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, shape=self._ashape, dtype=np.float64)
        self.metadata = dict(self.metadata, render_fps=int(round(1.0 / plant.dt)))
        self._buf = np.zeros(self._n + _core.STEP_INFO_SIZE)
        self._t = 0
        self._renderer = None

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
        self._t = 0
        return self.plant.observe(), self._info(self.plant.hip_force, self.plant.hip_torque,
                                                self.plant.disturbance, ps)

    def _info(self, f, t, d, ps=None):
        info = {"hip_force": f, "hip_torque": t, "disturbance": d}
        if ps is not None:
            info["plant_seed"] = ps
        return info

    def step(self, action: Any):
        """Apply an action in [-1, 1] (clipped) for one control step. Raises TypeError
        for non-numeric actions (strings, objects, bools), ValueError for a wrong shape
        or non-finite values."""
        a = _check.numeric_array(action, "action")
        if a.shape != self._ashape:
            raise ValueError(f"action must have shape {self._ashape}, got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError("action must be finite")
        b = self._buf
        r = self.plant.step_into(np.ascontiguousarray(a), b)
        n = self._n
        self._t += 1
        return (b[:n].copy(), r, False, self._t >= self.episode_steps,
                self._info(b[n:n + 3].copy(), b[n + 3:n + 6].copy(), b[n + 6:n + 9].copy()))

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
        from . import render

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


class TorsoEnv(_PlantEnv):
    """The ROBIAN-like torso (docs/physics.md). ``motors``: "x" (the paper) or "xz";
    other keyword arguments set ``TorsoParams`` fields (``disturbance`` as a dict).
    Observation per driven axis: tipping moment (N m), hip force along the axis (N),
    mass position (m)."""

    def __init__(self, render_mode: Optional[str] = None, *, motors: str = "x",
                 episode_steps: int = 2000, width: int = 320, height: int = 240,
                 **params: Any) -> None:
        super().__init__(sim.Torso(sim.torso_params(motors=motors, **params)), render_mode,
                         episode_steps, width, height)


class BallScrewEnv(_PlantEnv):
    """The ball-screw rig (docs/physics.md); keyword arguments set ``BallScrewParams``
    fields. Observation: sensor force (N), carriage position (m) and speed (m/s)."""

    _camera = dict(eye=(0.25, 0.35, 0.55), target=(0.0, 0.05, 0.0), up=(0.0, 1.0, 0.0))

    def __init__(self, render_mode: Optional[str] = None, *, episode_steps: int = 2000,
                 width: int = 320, height: int = 240, **params: Any) -> None:
        super().__init__(sim.BallScrew(sim.ballscrew_params(**params)), render_mode,
                         episode_steps, width, height)


def register_envs() -> None:
    """Register ``xcsrr/Torso-v0`` and ``xcsrr/BallScrew-v0`` with Gymnasium (no-op
    without Gymnasium or when already registered)."""
    if gym is None:
        return
    for name, entry in (("xcsrr/Torso-v0", "xcsrr.envs:TorsoEnv"),
                        ("xcsrr/BallScrew-v0", "xcsrr.envs:BallScrewEnv")):
        if name not in gym.registry:
            gym.register(id=name, entry_point=entry)
