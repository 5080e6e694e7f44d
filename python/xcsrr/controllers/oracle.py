# SPDX-License-Identifier: MIT
"""The oracle: optimal control of the test with the disturbance known in advance.

A convex QP on the identified linear model over the test horizon, in overlapping
windows: each window is solved from the simulation's true state, its first part is
replayed in the simulation with ``loop.run_actions``, and the next window starts from
where the simulation got to. Stroke, speed and force limits are constraints.
"""

from __future__ import annotations

from typing import Any, Callable, Dict, Optional

import numpy as np
import scipy.sparse as sp

from .. import loop
from ..seeds import IDENT_SEED_BASE
from ._base import Controller, check_options, outputs_of
from .ident import LinearModel, identify, plant_state

# Margins on the limits, for the model's error.
STROKE_MARGIN, SPEED_MARGIN, ACCEL_MARGIN = 0.95, 0.95, 0.9


def disturbance_of(plant_factory: Callable[[], Any], seed: int, steps: int,
                   axes: list) -> np.ndarray:
    """The disturbance sequence (steps, len(axes)) of disturbance seed ``seed``; it does
    not depend on the actions, so a locked run on a fresh plant reads it."""
    probe = plant_factory()
    probe.reset(int(seed))
    tr = loop.run_actions(probe, np.zeros((steps, probe.n_act)))
    return tr["disturbance"][:, axes]


def solve_window(model: LinearModel, s0: np.ndarray, d: np.ndarray, r: float = 1e-7,
                 position_weight: float = 1e-4) -> Dict[str, np.ndarray]:
    """Minimise sum_k |y_cost,k / ref|^2 + r |u_k|^2 + position_weight |q_k / stroke|^2
    over u_0..u_{T-1} subject to the model and the limits; returns u (T, n_act), the
    predicted states s (T+1, n) and outputs y (T, n_y)."""
    import clarabel

    spec = model.spec
    T, n, na = len(d), model.n_state, model.B.shape[1]
    nc, nq = len(spec.cost), len(spec.joints)
    I_T = sp.identity(T, format="csc")
    shift = sp.diags([np.ones(T - 1)], [-1], shape=(T, T), format="csc")
    e0 = np.zeros(T)
    e0[0] = 1.0
    Sh = sp.kron(shift, sp.identity(n))           # s_0..s_{T-1} from S = s_1..s_T
    s0_term = np.kron(e0, s0)
    # Outputs y = My z + my, z = (U, S).
    Cc, Dc, Hc, ec = model.C[:nc], model.D[:nc], model.H[:nc], model.e[:nc]
    My = sp.hstack([sp.kron(I_T, Dc), sp.kron(I_T, Cc) @ Sh]).tocsc()
    my = np.kron(I_T.diagonal(), ec) + (d @ Hc.T).ravel() + sp.kron(I_T, Cc) @ s0_term
    w = np.full(T * nc, 1.0 / spec.cost_ref ** 2)
    # Position weight on q of s_1..s_T.
    pos = np.zeros(T * n)
    pos.reshape(T, n)[:, :nq] = position_weight / spec.stroke ** 2
    P = (My.T @ sp.diags(w) @ My + sp.diags(np.r_[np.full(T * na, r), pos])).tocsc()
    q = My.T @ (w * my)
    # Dynamics S - (I kron A) Sh S - (I kron B) U = (I kron G) d + c + A s0 (first step).
    Aeq = sp.hstack([-sp.kron(I_T, model.B), sp.identity(T * n) - sp.kron(I_T, model.A) @ Sh])
    beq = (d @ model.G.T).ravel() + np.kron(np.ones(T), model.c) + sp.kron(I_T, model.A) @ s0_term
    rows, lo, hi = [], [], []

    def box(M: Any, b_lo: np.ndarray, b_hi: np.ndarray) -> None:
        rows.append(M)
        lo.append(b_lo)
        hi.append(b_hi)

    sel_u = sp.hstack([sp.identity(T * na), sp.csc_matrix((T * na, T * n))])
    box(sel_u, -np.ones(T * na), np.ones(T * na))
    pick_q = sp.kron(I_T, sp.hstack([sp.identity(nq), sp.csc_matrix((nq, n - nq))]))
    pick_v = sp.kron(I_T, sp.hstack([sp.csc_matrix((nq, nq)), sp.identity(nq)]))
    sel_S = sp.hstack([sp.csc_matrix((T * n, T * na)), sp.identity(T * n)])
    smax = np.tile(STROKE_MARGIN * spec.stroke, T)
    vmax = np.tile(SPEED_MARGIN * spec.speed_max, T)
    box(pick_q @ sel_S, -smax, smax)
    box(pick_v @ sel_S, -vmax, vmax)
    if spec.servo_gain > 0:
        # A position servo (the torso): its speed command kp (stroke u - q) within vmax,
        # the linear range.
        k_u = sp.kron(I_T, sp.diags(spec.servo_gain * spec.stroke))
        cmd = (sp.hstack([k_u, sp.csc_matrix((T * nq, T * n))])
               - spec.servo_gain * pick_q @ Sh @ sel_S)
        off = spec.servo_gain * (pick_q @ s0_term)
        box(cmd, -vmax + off, vmax + off)
        # Acceleration within the motor force: |v_{k+1} - v_k| <= a dt.
        dv = pick_v @ (sel_S - Sh @ sel_S)
        amax = np.tile(ACCEL_MARGIN * spec.accel_max * spec.dt, T)
        v0 = pick_v @ s0_term
        box(dv, -amax + v0, amax + v0)
    G = sp.vstack(rows).tocsc()
    h_lo, h_hi = np.concatenate(lo), np.concatenate(hi)
    Acon = sp.vstack([Aeq, G, -G]).tocsc()
    bcon = np.concatenate([beq, h_hi, -h_lo])
    cones = [clarabel.ZeroConeT(Aeq.shape[0]), clarabel.NonnegativeConeT(2 * G.shape[0])]
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    solver = clarabel.DefaultSolver(sp.triu(P).tocsc(), np.asarray(q).ravel(), Acon, bcon,
                                    cones, settings)
    sol = solver.solve()
    if str(sol.status) not in ("Solved", "AlmostSolved", "SolverStatus.Solved",
                               "SolverStatus.AlmostSolved"):
        raise RuntimeError(f"oracle QP failed: {sol.status}")
    z = np.asarray(sol.x)
    u = np.clip(z[:T * na].reshape(T, na), -1.0, 1.0)
    s, y = model.simulate(s0, u, d)
    return {"u": u, "s": s, "y": y}


class Oracle(Controller):
    """The physical bound of a test: the QP of ``solve_window`` with the test's
    disturbance known in advance, solved in overlapping windows and replayed in the
    simulation. Not causal; needs the test's disturbance seed."""

    name = "oracle"
    learns = False
    causal = False

    def __init__(self, plant_factory: Callable[[], Any], seed: int, **options: Any) -> None:
        super().__init__(plant_factory, seed)
        self.options = check_options(self.name, options, {
            "window": 600, "overlap": 200, "ident_steps": 6000, "r": 1e-7,
            "position_weight": 1e-4})
        if not 0 <= self.options["overlap"] < self.options["window"]:
            raise ValueError("need 0 <= overlap < window")
        self.model = identify(plant_factory, IDENT_SEED_BASE + self.seed,
                              int(self.options["ident_steps"]))
        self.replay_error = float("nan")

    def test(self, plant: Any, steps: int, seed: Optional[int] = None) -> Dict[str, np.ndarray]:
        steps = self._check(plant, steps)
        if seed is None:
            raise ValueError("oracle.test needs the disturbance seed the plant was reset "
                             "with: test(plant, steps, seed=s)")
        spec = self.spec
        d = disturbance_of(self.plant_factory, seed, steps, spec.disturbance_axes)
        W, overlap = int(self.options["window"]), int(self.options["overlap"])
        parts, pred = [], []
        k = 0
        while k < steps:
            end = min(k + W, steps)
            plan = solve_window(self.model, plant_state(plant, spec), d[k:end],
                                float(self.options["r"]), float(self.options["position_weight"]))
            n = end - k if end == steps else W - overlap
            parts.append(loop.run_actions(plant, plan["u"][:n]))
            pred.append(plan["y"][:n])
            k += n
        tr = {key: np.concatenate([p[key] for p in parts], 0) for key in parts[0]}
        # Replay error: model prediction against the simulation, cost outputs, relative
        # to the RMS of the locked plant's outputs (the model's zero-action response).
        y_sim = outputs_of(tr, spec.cost)
        y_mod = np.concatenate(pred, 0)[:, :len(spec.cost)]
        _, y_free = self.model.simulate(np.zeros(self.model.n_state),
                                        np.zeros((steps, spec.n_act)), d)
        denom = max(float(np.sqrt(np.mean(y_free[:, :len(spec.cost)] ** 2))), 1e-12)
        self.replay_error = float(np.sqrt(np.mean((y_mod - y_sim) ** 2)) / denom)
        return tr
