# SPDX-License-Identifier: MIT
"""Identification of a linear discrete-time model of a plant from a random-excitation run.

State s_k = (positions, speeds) of the driven joints before step k; input u_k (the
action of step k); exogenous input d_k (the disturbance force of step k, along the
plant's disturbed axes). Least squares on the trace gives
    s_{k+1} = A s_k + B u_k + G d_k + c,
    y_k     = C s_k + D u_k + H d_k + e,
with y the cost outputs (tipping moments, or the rig's force) followed by the horizontal
forces, all as measured over step k.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Optional, Tuple

import numpy as np

from .. import plants, sim
from ._base import PlantSpec, describe, new_trace, outputs_of, record


@dataclass
class LinearModel:
    """s' = A s + B u + G d + c; y = C s + D u + H d + e (see the module docstring)."""

    A: np.ndarray
    B: np.ndarray
    G: np.ndarray
    c: np.ndarray
    C: np.ndarray
    D: np.ndarray
    H: np.ndarray
    e: np.ndarray
    spec: PlantSpec
    fit_error: float = float("nan")   # relative RMS one-step output error on the data

    @property
    def n_state(self) -> int:
        return self.A.shape[0]

    def simulate(self, s0: np.ndarray, u: np.ndarray,
                 d: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """States (T+1, n) and outputs (T, n_y) from s0 under u (T, n_act), d (T, n_d)."""
        T = len(u)
        s = np.zeros((T + 1, self.n_state))
        s[0] = s0
        for k in range(T):
            s[k + 1] = self.A @ s[k] + self.B @ u[k] + self.G @ d[k] + self.c
        y = s[:-1] @ self.C.T + u @ self.D.T + d @ self.H.T + self.e
        return s, y


def states(trace: Dict[str, np.ndarray], spec: PlantSpec,
           s0: Optional[np.ndarray] = None) -> np.ndarray:
    """Driven-joint states before each step, (T+1, 2 n_act): s_0 (rest unless given), then
    the state after every step."""
    q = trace["q"][:, spec.joints]
    qd = trace["qd"][:, spec.joints]
    after = np.concatenate([q, qd], 1)
    first = np.zeros((1, after.shape[1])) if s0 is None else np.asarray(s0, float)[None]
    return np.concatenate([first, after], 0)


def plant_state(plant: Any, spec: PlantSpec) -> np.ndarray:
    """Driven-joint state of a plant now."""
    q = np.asarray(plant.joint_positions)[spec.joints]
    qd = np.asarray(plant.joint_velocities)[spec.joints]
    return np.concatenate([q, qd])


def smooth_noise(steps: int, n: int, rng: np.random.Generator, amp: float,
                 tau: tuple, hold: tuple) -> np.ndarray:
    """Random levels in [-amp, amp] held for random times, through a first-order lag of a
    random time constant per level (steps): a smooth excitation."""
    out = np.zeros((steps, n))
    for a in range(n):
        k, y = 0, 0.0
        while k < steps:
            m = int(rng.integers(hold[0], hold[1]))
            level, t = rng.uniform(-amp, amp), rng.uniform(*tau)
            for i in range(k, min(k + m, steps)):
                y += (level - y) / t
                out[i, a] = y
            k += m
    return out


def excite(plant: Any, spec: PlantSpec, steps: int,
           rng: np.random.Generator) -> Dict[str, np.ndarray]:
    """Run a random excitation from the plant's current state, stepping from Python; the
    trace has the keys of ``loop.run_actions``. The torso's servos take smooth position
    targets plus a small white dither (within the servo's linear range); the rig's
    voltage holds the carriage near a smooth random reference by a PD law, plus dither."""
    ref = smooth_noise(steps, spec.n_act, rng, 0.6, (20.0, 60.0), (20, 200))
    dither = 0.004 * rng.standard_normal((steps, spec.n_act))
    n_obs = plant.n_obs
    buf = np.zeros(n_obs + sim.STEP_INFO_SIZE)
    tr = new_trace(spec, steps)
    track = plants.of(plant).track
    for k in range(steps):
        tr["obs"][k] = plant.observe()
        u = track(plant, ref[k], spec.stroke)
        u = np.clip(u + dither[k], -1.0, 1.0)
        record(tr, k, plant, u, plant.step_into(u, buf), buf)
    return tr


def identify(plant_factory: Any, seed: int, steps: int = 6000) -> LinearModel:
    """Identify a ``LinearModel`` from a random-excitation run of ``steps`` steps on a
    fresh plant reset with disturbance seed ``seed`` (deterministic in seed)."""
    plant = plant_factory()
    spec = describe(plant)
    plant.reset(int(seed))
    rng = np.random.default_rng(int(seed) % (1 << 63))
    return fit(excite(plant, spec, steps, rng), spec)


def fit(tr: Dict[str, np.ndarray], spec: PlantSpec) -> LinearModel:
    """Least-squares fit of the model to a trace started from rest."""
    s = states(tr, spec)
    u = tr["action"]
    d = tr["disturbance"][:, spec.disturbance_axes]
    y = outputs_of(tr, spec.outputs)
    T, n, na, nd = len(u), s.shape[1], u.shape[1], d.shape[1]
    X = np.concatenate([s[:-1], u, d, np.ones((T, 1))], 1)
    # Columns scaled for conditioning; a light ridge keeps unexcited directions at 0.
    scale = np.maximum(np.abs(X).max(0), 1e-12)
    Xs = X / scale
    reg = 1e-8 * T * np.eye(X.shape[1])
    sol = np.linalg.solve(Xs.T @ Xs + reg, Xs.T @ np.concatenate([s[1:], y], 1)) / scale[:, None]
    th_s, th_y = sol[:, :n].T, sol[:, n:].T
    pred = X @ sol[:, n:]
    err = float(np.sqrt(np.mean((pred - y) ** 2)) / max(np.sqrt(np.mean(y ** 2)), 1e-12))
    cut = np.cumsum([n, na, nd])
    return LinearModel(th_s[:, :cut[0]], th_s[:, cut[0]:cut[1]], th_s[:, cut[1]:cut[2]],
                       th_s[:, -1], th_y[:, :cut[0]], th_y[:, cut[0]:cut[1]],
                       th_y[:, cut[1]:cut[2]], th_y[:, -1], spec, err)
