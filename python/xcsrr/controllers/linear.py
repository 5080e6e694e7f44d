# SPDX-License-Identifier: MIT
"""Controllers that do not learn: the locked motors and the tuned discrete LQR."""

from __future__ import annotations

import itertools
from typing import Any, Callable, Dict, Optional

import numpy as np

from .. import loop, sim
from ..seeds import IDENT_SEED_BASE, VALID_SEED_BASE
from ._base import Controller, check_options, outputs_of
from .ident import LinearModel, identify


class Locked(Controller):
    """Zero action: the motors hold the centre (the torso) or zero voltage (the rig)."""

    name = "locked"
    learns = False

    def __init__(self, plant_factory: Callable[[], Any], seed: int, **options: Any) -> None:
        super().__init__(plant_factory, seed)
        check_options(self.name, options, {})

    def test(self, plant: Any, steps: int, seed: Optional[int] = None) -> Dict[str, np.ndarray]:
        steps = self._check(plant, steps)
        return loop.run_actions(plant, np.zeros((steps, self.spec.n_act)))


def lqr_gain(model: LinearModel, r: float, rho: float, force_weight: float = 0.0,
             position_weight: float = 0.0) -> np.ndarray:
    """Discrete LQR on the state (s, d), the disturbance modelled as d' = rho d: the cost
    per step is |y_cost / ref|^2 + force_weight |y_force / 10 N|^2 + position_weight
    |q / stroke|^2 + r |u|^2. Returns K (n_act, n_state + n_d) with u = -K (s, d)."""
    from scipy.linalg import solve_discrete_are

    n, na, nd = model.n_state, model.B.shape[1], model.G.shape[1]
    nc = len(model.spec.cost)
    A = np.block([[model.A, model.G], [np.zeros((nd, n)), rho * np.eye(nd)]])
    B = np.vstack([model.B, np.zeros((nd, na))])
    Cy = np.hstack([model.C, model.H])
    w = np.r_[np.full(nc, 1.0 / model.spec.cost_ref ** 2),
              np.full(Cy.shape[0] - nc, force_weight / 100.0)]
    W = np.diag(w)
    Q = Cy.T @ W @ Cy + 1e-9 * np.eye(n + nd)
    na_q = len(model.spec.joints)
    Q[:na_q, :na_q] += position_weight * np.diag(1.0 / model.spec.stroke ** 2)
    N = Cy.T @ W @ model.D
    R = model.D.T @ W @ model.D + r * np.eye(na)
    P = solve_discrete_are(A, B, Q, R, s=N)
    return np.linalg.solve(R + B.T @ P @ B, B.T @ P @ A + N.T)


def feature_gain(model: LinearModel, K: np.ndarray, plant: Any) -> np.ndarray:
    """The gain over ``sim.feature_names(plant)`` of u = -K (s, d): joint positions and
    speeds of the driven joints, and the disturbance measured over the last step."""
    names = list(sim.feature_names(plant))
    spec = model.spec
    cols = ([names.index(f"q{j}") for j in spec.joints] +
            [names.index(f"qd{j}") for j in spec.joints] +
            [names.index("disturbance_" + "xyz"[a]) for a in spec.disturbance_axes])
    Kf = np.zeros((spec.n_act, len(names)))
    Kf[:, cols] = K
    return Kf


# The tuning grid: action penalty r, the disturbance model's pole rho, the weight of the
# mass position (keeps the stroke free for the next disturbance).
GRID_R = (1e-7, 1e-5, 1e-3)
GRID_RHO = (0.9, 0.99, 0.999, 0.9999)
GRID_POS = (0.0, 0.01, 0.1, 1.0)


class LQR(Controller):
    """Discrete LQR on a model identified from a random-excitation run, the gains tuned
    on a validation disturbance seed (neither training nor test) by a grid over the
    action penalty and the disturbance pole, realised by ``loop.run_linear``."""

    name = "lqr"
    learns = False

    def __init__(self, plant_factory: Callable[[], Any], seed: int, **options: Any) -> None:
        super().__init__(plant_factory, seed)
        opt = check_options(self.name, options, {
            "ident_steps": 6000, "valid_steps": 4000, "r": None, "rho": None,
            "position_weight": None, "force_weight": 0.0})
        self.options = opt
        self.model = identify(plant_factory, IDENT_SEED_BASE + self.seed, int(opt["ident_steps"]))
        plant = plant_factory()
        grid_r = GRID_R if opt["r"] is None else (float(opt["r"]),)
        grid_rho = GRID_RHO if opt["rho"] is None else (float(opt["rho"]),)
        grid_pos = GRID_POS if opt["position_weight"] is None else (float(opt["position_weight"]),)
        best = (np.inf, None, None)
        self.tuning = []
        for r, rho, pw in itertools.product(grid_r, grid_rho, grid_pos):
            try:
                Kf = self._gain(plant, r, rho, pw)
            except (np.linalg.LinAlgError, ValueError):
                continue
            plant.reset(VALID_SEED_BASE + self.seed)
            tr = loop.run_linear(plant, Kf, int(opt["valid_steps"]))
            y = outputs_of(tr, self.spec.cost)
            cost = float(np.sqrt(np.mean(y ** 2))) if np.all(np.isfinite(y)) else np.inf
            self.tuning.append({"r": r, "rho": rho, "position_weight": pw, "rms": cost})
            if cost < best[0]:
                best = (cost, (r, rho, pw), Kf)
        if best[2] is None:
            raise RuntimeError("no stabilising LQR gain found")
        self.r, self.rho, self.position_weight = best[1]
        self.K = best[2]

    def _gain(self, plant: Any, r: float, rho: float, pw: float) -> np.ndarray:
        K = lqr_gain(self.model, r, rho, float(self.options["force_weight"]), pw)
        return feature_gain(self.model, K, plant)

    def test(self, plant: Any, steps: int, seed: Optional[int] = None) -> Dict[str, np.ndarray]:
        steps = self._check(plant, steps)
        return loop.run_linear(plant, self.K, steps)
