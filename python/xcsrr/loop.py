# SPDX-License-Identifier: MIT
"""The control loop's Python face (the C++ part ``cpp/loop``): an agent, a fixed action
sequence or a linear state feedback stepped together with a plant in C++, with the GIL
released. Every function returns the per-step trace: obs, action (as applied), reward,
sensor_force, sensor_torque, disturbance, q, qd.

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
from .agent import XCSRR


def _core_agent(agent: Any) -> Any:
    return getattr(agent, "_core", agent)


#: The counterfactual credit's state, carried from run to run with one agent
#: (cpp/loop/credit.hpp): ``CounterfactualCredit(ahead=1.0, stride=1)``, its look-ahead
#: (``horizon`` = ceil(3 ahead) steps, ``weights`` (1 - 1/ahead)^i normalised), the rows
#: of the steps whose look-ahead is still open (``rows``: input, estimate; oldest first;
#: ``open`` of them, ``waiting`` of them learned and wait for credit, the agent holding
#: their decisions) and ``phase`` (steps to the next learning one; every ``stride``-th
#: step learns). ``restore(rows, phase)`` sets the state, ``clear()`` drops it; it pickles.
#: ``push(input, estimate)`` adds a step's row and returns the weighted mean of the
#: estimates of the oldest row's look-ahead when that row, complete, waits for credit
#: (None otherwise); ``start(agent)`` checks that the agent holds one decision per
#: waiting row (``run_credit``'s use). The waiting decisions are the agent's rules, so the
#: credit and its agent are saved as one image, ``credit.save(agent) -> bytes``, and
#: resumed as one, ``resume_credit(data) -> (agent, credit)``: a run cut in two and
#: resumed from the image gives the bytes of one run.
CounterfactualCredit = getattr(_core, "CounterfactualCredit", None)


def resume_credit(data: Any) -> Any:
    """The agent (an ``XCSRR``) and its ``CounterfactualCredit`` from
    ``credit.save(agent)``'s image, checked to be in step (``credit.start(agent)``):
    TypeError for data that is not bytes, ValueError for an image that is not one or is
    damaged."""
    if not isinstance(data, (bytes, bytearray, memoryview)):
        raise TypeError("data must be bytes (CounterfactualCredit.save(agent)'s image)")
    credit, agent_bytes = CounterfactualCredit._resume(bytes(data))
    agent = XCSRR.from_bytes(agent_bytes)
    credit.start(agent._core)
    return agent, credit

def counterfactual_credit(ahead: Any = 1.0, stride: Any = 1) -> Any:
    """A ``CounterfactualCredit`` with its arguments checked: TypeError for a value of the
    wrong type, ValueError (the credit's message) for one out of its range."""
    return CounterfactualCredit(_check.real(ahead, "ahead"), _check.integer(stride, "stride"))


_OPTION_TYPES = {"learn": _check.flag, "explore": _check.flag, "episode": _check.integer,
                 "smooth": _check.real, "decision": _check.integer}
_MODES = {"input": ("observation", "disturbance"), "drive": ("direct", "force"),
          "reward": ("measured", "hindsight", "counterfactual")}


def options(**keywords: Any) -> Any:
    """The loop's options (``run_agent``'s keywords but ``credit`` and ``model``) as one
    ``LoopOptions``, checked once: TypeError for an unknown option or a value of the
    wrong type, ValueError (the loop's message) for one out of its range."""
    o = _core.LoopOptions()
    for name, value in keywords.items():
        if name in _OPTION_TYPES:
            value = _OPTION_TYPES[name](value, name)
        elif name in _MODES:
            if not isinstance(value, str):
                raise ValueError(f"{name} must be " + _one_of(_MODES[name]))
        elif name == "u0":
            value = [] if value is None else [float(v) for v in
                                              np.asarray(value, dtype=float).ravel()]
        else:
            raise TypeError(f"unknown loop option {name!r}; known: "
                            f"{sorted([*_OPTION_TYPES, *_MODES, 'u0'])}")
        setattr(o, name, value)
    o.check()
    return o


def _one_of(names: Any) -> str:
    quoted = [f"'{n}'" for n in names]
    return " or ".join(quoted) if len(quoted) < 3 else ", ".join(quoted[:-1]) + " or " + quoted[-1]


def run_agent(agent: Any, plant: Any, steps: int, *, learn: bool = True,
              explore: bool = True, episode: int = 1, smooth: float = 1.0,
              u0: Any = None, decision: int = 1,
              input: str = "observation", drive: str = "direct",
              reward: str = "measured", credit: Any = None,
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
    plant's) or ``"counterfactual"`` (learning only; decision 1, an agent with gamma 0,
    and ``credit``, a ``CounterfactualCredit`` that carries the look-ahead from run to
    run with this agent: every ``credit.stride``-th step is a learning decision,
    ``XCSRR.counterfactual_act(x, keep=credit.horizon)``, whose greedy choice commands
    the plant, the other steps the greedy map's test act; once the ``credit.horizon``
    estimates from a learning step on are known, every cluster of its match set,
    refreshed (``XCSRR.refresh_counterfactual``), is credited
    (``reward_counterfactual``) with the hindsight reward of its action against their
    mean weighted ``credit.weights``; pass the same credit object to the next run to
    continue exactly; a run stopped by Ctrl-C clears it). The options are checked by
    ``options()``. Returns per-step arrays obs (the observation), action (as applied),
    reward, sensor_force, sensor_torque, disturbance, q, qd, input (the agent's input of the
    decision in force) and command (the lagged command).

    ``model``: the payoff model behind the estimate input and the hindsight and
    counterfactual credit. None: the plant's own (``plant.estimate_disturbance`` and
    ``plant.hindsight_reward``); an ``IdentifiedModel`` (identified online from the
    measured data, no plant parameter; it keeps what it identified across runs, and learns
    only in runs with ``learn``); or any Python object with
    ``begin(obs, command, learn) -> estimate`` (at the start: the observation, the lagged
    command ``u0`` and whether the run learns), ``update(obs, command, reward, learn) ->
    estimate`` (after every step: the observation after it, the lagged command the plant
    got, its reward, and whether the run learns) and ``payoff(commands, estimate) ->
    payoffs`` (commands of shape (K, n_act), K payoffs), every estimate n_act values. A
    Python model's methods run with the GIL taken (its cost per step:
    docs/studies/controllers.md, "xcsrr_reward: cost per training step"); they must not use
    the agent being run (it is locked for the run). An exception in one ends the run as
    RuntimeError."""
    opts = options(learn=learn, explore=explore, episode=episode, smooth=smooth, u0=u0,
                   decision=decision, input=input, drive=drive, reward=reward)
    if credit is not None and not isinstance(credit, CounterfactualCredit):
        raise TypeError("credit must be a loop.CounterfactualCredit")
    n = _steps(steps)
    with _trace_memory(plant, n):
        return _core.run_agent(_core_agent(agent), plant, n, opts, credit, model)


def _steps(steps: Any) -> int:
    """A step count: an integer in [0, 2**31) (1.5 steps ran one)."""
    n = _check.integer(steps, "steps")
    if not 0 <= n < 2**31:
        raise ValueError(f"steps must be in [0, 2**31), got {n}")
    return n


class _trace_memory:
    """Turns a MemoryError of a run into one that says how large its trace is."""

    def __init__(self, plant: Any, steps: int) -> None:
        self.plant, self.steps = plant, steps

    def __enter__(self) -> None:
        return None

    def __exit__(self, kind, exc, tb) -> bool:
        if kind is not None and issubclass(kind, MemoryError):
            p = self.plant
            per_step = 8 * (2 * p.n_obs + 3 * p.n_act + 10 + 2 * p.n_joints)
            raise MemoryError(f"a trace of {self.steps} steps needs about "
                              f"{per_step * self.steps / 2**30:.3g} GiB, more than can be "
                              "allocated: run fewer steps per call (the plant and the "
                              "agent continue from where a run ends)") from None
        return False


def run_actions(plant: Any, actions: Any) -> Dict[str, np.ndarray]:
    """Replay an action sequence of shape (steps, n_act) from the plant's current state;
    returns the trace (as ``run_agent``). Raises ValueError for a wrong shape or
    non-finite values."""
    a = np.ascontiguousarray(np.asarray(actions, dtype=np.float64))
    if a.ndim == 1 and plant.n_act == 1:
        a = a.reshape(-1, 1)
    with _trace_memory(plant, len(a)):
        return _core.run_actions(plant, a)


def run_linear(plant: Any, K: Any, steps: int) -> Dict[str, np.ndarray]:
    """Run the state feedback u = clip(-K z, -1, 1), K of shape (n_act, n_features), z
    the features named by ``xcsrr.sim.feature_names(plant)`` (sensor, joints, previous
    action, disturbance, 1); returns the trace."""
    k = np.ascontiguousarray(np.asarray(K, dtype=np.float64))
    n = _steps(steps)
    with _trace_memory(plant, n):
        return _core.run_linear(plant, k, n)


def run_credit(agent: Any, plant: Any, steps: int, model: Any, credit: Any = None, *,
               learn: bool = True, smooth: float = 1.0, u0: Any = None
               ) -> Dict[str, np.ndarray]:
    """The counterfactual credit of ``run_agent(..., input="disturbance",
    reward="counterfactual", credit=credit, model=model)`` for any plant, stepped from
    Python: ``plant`` needs ``observe() -> observation`` and ``step(command) -> reward`` (a
    Gymnasium environment through a two-line adapter, docs/controllers.md), ``model`` the
    payoff-model protocol of ``run_agent`` (``begin``, ``update``, ``payoff``; an
    ``IdentifiedModel`` made with ``low``, ``high`` and ``dt`` has it; a model's optional
    ``excite(command) -> command`` perturbs the plant's command in learning runs, as in
    ``run_agent``). The agent sees the model's estimate of the last step and decides every
    step; the command follows its target through a ``smooth``-step lag from ``u0``. With
    ``learn`` (``credit``, a ``CounterfactualCredit``, needed) every ``credit.stride``-th
    step is a learning decision (``counterfactual_act``) whose clusters are credited once
    the look-ahead's estimates from its step on are known, with the model's payoffs of
    their actions and probes against the estimates' weighted mean (``credit.push``);
    without, the greedy map acts and neither the agent nor the model learns. The same
    agent, plant, model and credit give the bytes of ``run_agent`` on a C++ plant (tested
    on the torso). Returns obs, command (the lagged command the plant got), reward and
    input (the agent's input). Cost per step: the agent's as in ``run_agent`` plus the
    plant's, the model's and the Python loop's (docs/studies/controllers.md, "xcsrr_reward:
    cost per training step")."""
    steps = _check.integer(steps, "steps")
    if steps < 0:
        raise ValueError("steps must be >= 0")
    options(smooth=smooth)  # the loop's check
    smooth = float(smooth)
    for m in ("begin", "update", "payoff"):
        if not callable(getattr(model, m, None)):
            raise TypeError(f"model must have begin(), update() and payoff(); it has no {m}()")
    na, ni = int(agent.n_actions), int(agent.n_inputs)
    if ni != na:
        raise ValueError("the agent's inputs must be the model's n_act estimate values")
    if learn:
        if agent.params.gamma != 0.0 or agent.params.credit_window > 1:
            raise ValueError("counterfactual credit needs an agent with gamma = 0 and "
                             "credit_window 1")
        if not isinstance(credit, CounterfactualCredit):
            raise ValueError("counterfactual credit needs a credit object "
                             "(loop.CounterfactualCredit), which carries its look-ahead "
                             "from run to run")
        credit.start(_core_agent(agent))
    u = np.zeros(na) if u0 is None else np.array(u0, dtype=float).reshape(na)
    if not np.all(np.isfinite(u)):
        raise ValueError("u0 must be finite")
    g = 1.0 / smooth
    excite = getattr(model, "excite", None)
    est = np.asarray(model.begin(np.asarray(plant.observe(), float), u.copy(), bool(learn)),
                     float)
    est = est.reshape(na)
    obs0 = np.asarray(plant.observe(), float)
    out = {"obs": np.zeros((steps, obs0.size)), "command": np.zeros((steps, na)),
           "reward": np.zeros(steps), "input": np.zeros((steps, na))}
    for k in range(steps):
        o = np.asarray(plant.observe(), float)
        seen = est.copy()
        if learn and credit.learns_next:
            agent.counterfactual_act(seen, keep=credit.horizon, actions=False)
            a = agent.last_action
        else:
            a = agent.act(seen, False, False)
        u = a.copy() if g == 1.0 else u + g * (a - u)
        cmd = u.copy()
        if learn and excite is not None:  # the model's identification dither
            cmd = np.asarray(excite(cmd), float).reshape(na)
        r = float(plant.step(cmd.copy()))
        after = np.asarray(plant.observe(), float)
        est = np.asarray(model.update(after, cmd, r, bool(learn)), float).reshape(na)
        out["obs"][k], out["command"][k], out["reward"][k], out["input"][k] = o, u, r, seen
        if not learn:
            continue
        d = credit.push(seen, est)
        if d is not None:  # the oldest learning step's look-ahead is complete
            acts, probes = agent.refresh_counterfactual()
            agent.reward_counterfactual(np.asarray(model.payoff(acts, d), float),
                                        np.asarray(model.payoff(probes, d), float))
    return out


#: A payoff model identified online from measured data (cpp/loop/payoff.hpp):
#: ``IdentifiedModel(load=0, actuation=2, others=[], acceleration=False, bins=256,
#: forgetting=1.0, limit=1.5, warmup=50, prior=1e3, dt=nan, low=nan, high=nan)``; its
#: ``begin``, ``update`` and ``payoff`` are the payoff-model protocol on the observation
#: (``low``, ``high``: the load's range; ``dt``: the control step; NaN: the plant's, on a
#: C++ plant only); docs/controllers.md, "xcsrr_reward".
if hasattr(_core, "IdentifiedModel"):
    IdentifiedModel = _core.IdentifiedModel
else:  # a core built without the plants and the loop (XCSRR_WITH_SIM=OFF)

    def __getattr__(name: str) -> Any:
        if name == "IdentifiedModel":
            raise AttributeError("IdentifiedModel needs the core built with the plants and "
                                 "the loop (-DXCSRR_WITH_SIM=ON)")
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")



class AxesModel:
    """One payoff model per driven axis, as one model of the payoff-model protocol.

    ``models[k]`` serves command component k: its ``begin`` and ``update`` get the whole
    observation and command k (an ``IdentifiedModel`` reads its own load and actuation
    channels, so each axis identifies its own response), and the estimate is theirs side
    by side. The payoff of a command vector is the mean of the axes' payoffs of its
    components: each axis's reward map is learnt from the same measured reward (a map of
    its own load, the other axes' loads averaged in), so the mean ranks the commands as
    the axes' loads do when the reward falls with every load. The torso with both motors
    uses it for ``xcsrr_reward`` (docs/controllers.md, "xcsrr_reward"); any plant whose
    axes load the sensor apart can. Its methods run in Python: the cost per step is in
    the controller's CPU column.
    """

    def __init__(self, models: Any) -> None:
        models = list(models)
        if not models:
            raise ValueError("AxesModel needs at least one model")
        for i, m in enumerate(models):
            for name in ("begin", "update", "payoff"):
                if not callable(getattr(m, name, None)):
                    raise TypeError(f"models[{i}] has no {name}() method")
        self.models = models

    @property
    def limit(self) -> float:
        """The smallest of the axes' estimate limits."""
        return float(min(float(m.limit) for m in self.models))

    def _command(self, command: Any) -> np.ndarray:
        c = np.asarray(command, dtype=np.float64).ravel()
        if c.shape != (len(self.models),):
            raise ValueError(f"command must have {len(self.models)} values (one per axis), "
                             f"got {c.size}")
        return c

    def begin(self, obs: Any, command: Any, learn: bool = True) -> np.ndarray:
        c = self._command(command)
        return np.array([float(np.asarray(m.begin(obs, c[k:k + 1], learn)).ravel()[0])
                         for k, m in enumerate(self.models)])

    def update(self, obs: Any, command: Any, reward: float, learn: bool = True) -> np.ndarray:
        c = self._command(command)
        return np.array([float(np.asarray(m.update(obs, c[k:k + 1], reward, learn)).ravel()[0])
                         for k, m in enumerate(self.models)])

    def payoff(self, commands: Any, estimate: Any) -> np.ndarray:
        na = len(self.models)
        c = np.asarray(commands, dtype=np.float64).reshape(-1, na)
        e = np.asarray(estimate, dtype=np.float64).ravel()
        if e.shape != (na,):
            raise ValueError(f"estimate must have {na} values, got {e.size}")
        total = np.zeros(c.shape[0])
        for k, m in enumerate(self.models):
            total += np.asarray(m.payoff(np.ascontiguousarray(c[:, k:k + 1]), e[k:k + 1]),
                                dtype=np.float64)
        return total / na

    def state(self) -> np.ndarray:
        """The axes' states, concatenated."""
        return np.concatenate([np.asarray(m.state(), dtype=np.float64).ravel()
                               for m in self.models])


__all__ = ["run_agent", "run_actions", "run_linear", "run_credit", "options",
           "CounterfactualCredit", "counterfactual_credit", "resume_credit", "IdentifiedModel",
           "AxesModel"]
