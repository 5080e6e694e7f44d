# SPDX-License-Identifier: MIT
"""The control loop's Python face (the C++ part ``cpp/loop``): an agent, a fixed action
sequence or a linear state feedback stepped together with a plant in C++, with the GIL
released. Every function returns the per-step trace: obs, action (as applied), reward,
hip_force, hip_torque, disturbance, q, qd.

Threads: ``run_agent`` holds the agent's lock for the whole run (other calls on that
agent wait; other agents run on). Different plants step in parallel in different
threads, each exactly as alone (with the default exact solver: a Torso with
``iterations > 0`` uses ODE's QuickStep, whose constraint reordering draws from ODE's
process-wide random state, so its runs depend on what stepped before, even in one
thread); one plant is not locked, so step it from one thread at a time."""

from __future__ import annotations

from typing import Any, Dict

import numpy as np

from . import _check, _core


def _core_agent(agent: Any) -> Any:
    return getattr(agent, "_core", agent)


def run_agent(agent: Any, plant: Any, steps: int, *, learn: bool = True,
              explore: bool = True, episode: int = 1, smooth: float = 1.0,
              u0: Any = None, decision: int = 1,
              input: str = "observation", drive: str = "direct",
              reward: str = "measured", ahead: float = 1.0,
              pending: Any = None, stride: int = 1, phase: int = 0,
              model: Any = None) -> Dict[str, np.ndarray]:
    """Run an agent (``XCSRR`` or its core) and a plant together for ``steps`` control
    steps in C++ with the GIL released, from the plant's current state. ``episode``:
    reward(r, done) has done on every episode-th step (1: single-step credit).
    ``smooth``: command lag in steps (the plant gets ``u += (a - u) / smooth`` from
    ``u0``, zeros by default; 1: none). ``decision``: the agent acts every
    ``decision`` steps and is rewarded with the mean reward over them (``episode`` then
    counts decisions). ``input``: what the agent sees, ``"observation"`` (the plant's,
    n_obs values) or ``"disturbance"`` (the plant's ``estimate_disturbance()``, n_act
    values, averaged over the steps since the last decision). ``drive``: the lagged
    command is the plant's action (``"direct"``) or the force (N) of each driven joint,
    turned into the plant's action every step by ``plant.force_drive`` (``"force"``;
    the rig's driver, docs/physics.md). ``reward``: what a decision is credited with,
    ``"measured"`` (the plant's reward over its steps) or ``"hindsight"`` (the mean over
    its steps of ``plant.hindsight_reward`` of the decision's target against the step's
    disturbance estimate: the reward the target would have earned with the driven joints
    at rest there, the lag and their inertia left out; the trace's reward stays the
    plant's) or ``"counterfactual"`` (learning only; decision 1, an agent with gamma 0:
    every step is a learning decision, ``XCSRR.hindsight_act(x, keep=ceil(3 ahead))``,
    whose greedy choice commands the plant; once the ``ceil(3 ahead)`` estimates from its
    step on are known, every cluster of its match set, refreshed
    (``XCSRR.refresh_hindsight``), is credited (``reward_hindsight``) with the hindsight
    reward of its action against their mean weighted ``(1 - 1/ahead)^i``; with
    ``stride`` > 1 only every ``stride``-th step is a learning decision, the others the
    greedy map's test act). Counterfactual runs return ``pending`` (the rows whose
    look-ahead is still open: input, estimate; the agent holds their decisions) and
    ``phase`` (steps to the next learning one); pass both, with the same agent, to the
    next run to continue exactly. Returns per-step arrays obs (the
    observation), action (as applied), reward, hip_force, hip_torque, disturbance, q, qd,
    input (the agent's input of the decision in force) and command (the lagged
    command).

    ``model``: the payoff model behind the estimate input and the hindsight and
    counterfactual credit. None: the plant's own (``plant.estimate_disturbance`` and
    ``plant.hindsight_reward``); an ``IdentifiedModel`` (identified online from the
    measured data, no plant parameter; it keeps what it identified across runs, and learns
    only in runs with ``learn``); or any Python object with
    ``begin(obs, command) -> estimate`` (at the start: the observation and the lagged
    command ``u0``), ``update(obs, command, reward, learn) -> estimate`` (after every step:
    the observation after it, the lagged command the plant got, its reward, and whether
    the run learns) and ``payoff(commands, estimate) -> payoffs`` (commands of shape (K,
    n_act), K payoffs), every estimate n_act values. A Python model's methods run with the
    GIL taken (about 2-4 us per call on top of the method's own time, docs/controllers.md);
    they must not use the agent being run (it is locked for the run). An exception in one
    ends the run as RuntimeError."""
    if not isinstance(input, str):
        raise ValueError("input must be 'observation' or 'disturbance'")
    if not isinstance(drive, str):
        raise ValueError("drive must be 'direct' or 'force'")
    if not isinstance(reward, str):
        raise ValueError("reward must be 'measured', 'hindsight' or 'counterfactual'")
    u = [] if u0 is None else [float(v) for v in np.asarray(u0, dtype=float).ravel()]
    pend = [] if pending is None else [float(v) for v in np.asarray(pending, dtype=float).ravel()]
    return _core.run_agent(_core_agent(agent), plant, int(steps), bool(learn), bool(explore),
                           int(episode), float(smooth), u, int(decision), input, drive,
                           reward, float(ahead), pend, _check.integer(stride, "stride"),
                           _check.integer(phase, "phase"), model)


def run_actions(plant: Any, actions: Any) -> Dict[str, np.ndarray]:
    """Replay an action sequence of shape (steps, n_act) from the plant's current state;
    returns the trace (as ``run_agent``). Raises ValueError for a wrong shape or
    non-finite values."""
    a = np.ascontiguousarray(np.asarray(actions, dtype=np.float64))
    if a.ndim == 1 and plant.n_act == 1:
        a = a.reshape(-1, 1)
    return _core.run_actions(plant, a)


def run_linear(plant: Any, K: Any, steps: int) -> Dict[str, np.ndarray]:
    """Run the state feedback u = clip(-K z, -1, 1), K of shape (n_act, n_features), z
    the features named by ``xcsrr.sim.feature_names(plant)`` (sensor, joints, previous
    action, disturbance, 1); returns the trace."""
    k = np.ascontiguousarray(np.asarray(K, dtype=np.float64))
    return _core.run_linear(plant, k, int(steps))


#: A payoff model identified online from measured data (cpp/loop/payoff.hpp):
#: ``IdentifiedModel(load=0, actuation=-1, bins=256, forgetting=1.0, limit=1.5, warmup=50,
#: prior=1e3)``; docs/controllers.md, "xcsrr_reward".
IdentifiedModel = _core.IdentifiedModel

__all__ = ["run_agent", "run_actions", "run_linear", "IdentifiedModel"]
