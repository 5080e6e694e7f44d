# SPDX-License-Identifier: MIT
"""The XCSRR learner: the public Python face of the C++ classifier system."""

from __future__ import annotations

import json
import os
import secrets
import warnings
from typing import Any, Dict, Optional, Tuple, Union

import numpy as np

from . import _check, _core
from ._atomic import atomic_write, open_regular
from .params import Params

PathLike = Union[str, "os.PathLike[str]"]

class CreditDroppedWarning(UserWarning):
    """A learning act() replaced an action set that was never rewarded."""


# Rewards are bounded so that predictions, errors and fitness stay finite (C++ kMaxReward).
MAX_REWARD: float = _core.MAX_REWARD
# Input and action bounds lie within +-MAX_BOUND, so widths and sums stay finite.
MAX_BOUND: float = _core.MAX_BOUND
# The saved image's magic and header length (magic, u32 version, u64 payload size;
# cpp/xcsrr/serialize.cpp).
_MAGIC = b"XCSRRAG\0"
_HEADER = 20


def _bounds(b: Any, what: str) -> np.ndarray:
    try:
        arr = np.array(b, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{what} must be an array of [low, high] rows") from exc
    if arr.ndim == 1 and arr.shape == (2,):
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 1:
        raise ValueError(f"{what} must have shape (n, 2) with n >= 1, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} must be finite")
    if not np.all(np.abs(arr) <= MAX_BOUND):
        raise ValueError(f"{what} must lie within [-{MAX_BOUND:g}, {MAX_BOUND:g}]")
    if not np.all(arr[:, 0] < arr[:, 1]):
        raise ValueError(f"{what} need low < high in every row")
    return np.ascontiguousarray(arr)


_F64 = np.dtype(np.float64)


def _vector(x: Any, n: int, what: str) -> np.ndarray:
    arr = _check.numeric_array(x, what)
    if arr.ndim == 0 and n == 1:
        arr = arr.reshape(1)
    if arr.shape != (n,):
        raise ValueError(f"{what} must have shape ({n},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} must be finite (got NaN or inf)")
    return np.ascontiguousarray(arr)


class XCSRR:
    """XCS with interval conditions and real-valued action vectors (XCSRR).

    Parameters
    ----------
    input_bounds : array (n_inputs, 2)
        ``[low, high]`` of every input; inputs are clipped to them.
    action_bounds : array (n_actions, 2)
        ``[low, high]`` of every action component.
    params : Params, optional
        Defaults are ``Params()``; keyword ``overrides`` are applied on top.
    seed : int, optional
        Every random choice flows from it; ``None`` draws one (kept in ``self.seed``).

    One step: ``a = agent.act(x)`` then ``agent.reward(r, done)``. ``act`` forms the match
    set, covers, clusters the matched actions, builds the prediction array (Eq. 1),
    selects a cluster (when exploring, as ``params.exploration`` says: by default a random
    one with probability ``epsilon``, else the best; argmax otherwise) and returns the
    weighted mean action of that cluster (Eq. 2; weights as ``params.action_weight``).

    Threads: ``predict`` and ``xcsrr.loop.run_agent`` release the GIL while they work.
    Each agent has a lock that every method (``act``, ``reward``, ``predict``,
    ``insert``, ``population``, ``to_bytes``, ``copy``, ...) holds while it reads or
    writes the agent, so calls on one agent from several threads are serialised: each
    call is atomic and the outcome is that of some serial order of the calls (an
    ``act``/``reward`` pair is two calls; keep a pair in one thread). Different agents
    run in parallel.
    """

    # A learning act() waits for its reward (set per agent; False until the first act).
    _awaiting_reward = False

    def __init__(self, input_bounds: Any, action_bounds: Any,
                 params: Optional[Params] = None, seed: Optional[int] = None,
                 **overrides: Any) -> None:
        if params is not None and not isinstance(params, Params):
            raise TypeError("params must be an xcsrr.Params")
        p = (params.copy() if params is not None else Params()).update(**overrides)
        ib = _bounds(input_bounds, "input_bounds")
        ab = _bounds(action_bounds, "action_bounds")
        if seed is None:
            seed = secrets.randbits(63)
        seed = _check.seed(seed)
        _check_memory(p.N, len(ib), len(ab))
        try:
            self._core = _core.Agent(p._core_dict(), ib, ab, seed)
        except MemoryError:
            raise MemoryError(_memory_message(p.N, len(ib), len(ab))) from None
        self._params = p

    @classmethod
    def from_spaces(cls, observation_space: Any, action_space: Any, **kwargs: Any) -> "XCSRR":
        """An agent whose bounds come from two Gymnasium ``Box`` spaces. Both need finite
        bounds: a space that is not a ``Box`` (a ``Discrete`` action, say) raises
        TypeError, one with an unbounded component (CartPole's velocities) ValueError
        naming the components; give ``XCSRR`` the bounds you expect there instead (inputs
        beyond them are clipped). A component with low == high, an empty space or bounds
        beyond ``MAX_BOUND`` raise ValueError naming the space and the components."""
        rows = []
        for space, what in ((observation_space, "observation_space"),
                            (action_space, "action_space")):
            low, high = getattr(space, "low", None), getattr(space, "high", None)
            if low is None or high is None:
                raise TypeError(f"{what} must be a gymnasium.spaces.Box (real vectors with "
                                f"low and high bounds), got {space!r}")
            lo, hi = np.asarray(low, float).ravel(), np.asarray(high, float).ravel()
            bad = np.flatnonzero(~(np.isfinite(lo) & np.isfinite(hi)))
            if bad.size:
                raise ValueError(
                    f"{what} is unbounded in components {bad.tolist()} (low {lo[bad].tolist()}, "
                    f"high {hi[bad].tolist()}): XCSRR needs finite bounds; pass "
                    f"XCSRR(input_bounds, action_bounds, ...) the range you expect there "
                    f"(inputs beyond it are clipped)")
            # What XCSRR would refuse, named by space and component, not as input_bounds.
            if lo.size == 0:
                raise ValueError(f"{what} has no components (shape {np.shape(low)})")
            flat = np.flatnonzero(~(lo < hi))
            if flat.size:
                raise ValueError(f"{what} has low == high in components {flat.tolist()} "
                                 f"(at {lo[flat].tolist()}): XCSRR needs low < high; pass "
                                 f"XCSRR(input_bounds, action_bounds, ...) a range there")
            far = np.flatnonzero(~((np.abs(lo) <= MAX_BOUND) & (np.abs(hi) <= MAX_BOUND)))
            if far.size:
                raise ValueError(f"{what}'s bounds exceed MAX_BOUND ({MAX_BOUND:g}) in "
                                 f"components {far.tolist()}")
            rows.append(np.stack([lo, hi], 1))
        return cls(rows[0], rows[1], **kwargs)

    @classmethod
    def _wrap(cls, core: "_core.Agent") -> "XCSRR":
        self = cls.__new__(cls)
        self._core = core
        self._params = Params()
        self._params.__setstate__({k: v for k, v in _params_from_core(core).items()})
        return self

    # ---- the step ----------------------------------------------------------------

    def act(self, x: Any, explore: bool = True, learn: bool = True) -> np.ndarray:
        """The action for input ``x``: shape (n_actions,), float64.

        ``explore=True`` selects a cluster as ``params.exploration`` says (epsilon-greedy
        by default; ``"roulette"`` on the prediction array, the paper's) and adds the
        action noise, ``explore=False`` takes the best. ``learn=False`` is a pure test
        step: no covering, no update, no GA, and no draw from the training random stream
        (exploration at a test step draws from a separate stream). If no rule matches at a
        test step, the rules whose conditions lie nearest to ``x`` (distances scaled by the
        input ranges) stand in for the match set.
        """
        core = self._core
        # The common call (a float64 vector, Python bools) goes straight to the extension,
        # which checks its length and that it is finite (and copies a strided view into a
        # contiguous one); anything else is converted and checked here first.
        if not (type(x) is np.ndarray and x.dtype == _F64 and x.ndim == 1):
            x = _vector(x, core.n_inputs, "x")
        if explore is not True and explore is not False:
            explore = _check.flag(explore, "explore")
        if learn is not True and learn is not False:
            learn = _check.flag(learn, "learn")
        if learn and (self._awaiting_reward or core.counterfactual_waiting()):
            warnings.warn("act(learn=True) again before reward(): the previous action set "
                          "gets no credit", CreditDroppedWarning, stacklevel=2)
        out = core.act(x, explore, learn)
        if learn:
            self._awaiting_reward = True
        return out

    def reward(self, r: float, done: bool = False, truncated: bool = False,
               next_x: Any = None) -> None:
        """Reward for the last learning ``act()``.

        ``done`` (Gymnasium's ``terminated``): the episode ended; the action set is
        credited with ``r``. Otherwise, with ``gamma > 0``, it is credited with
        ``r + gamma * max(PA)`` when the next learning step's prediction array is known.
        ``truncated`` (a time limit cut the episode, which did not end): the credit
        bootstraps on ``next_x``, the observation it was cut at:
        ``r + gamma * max(PA(next_x))``, PA there as learning reads it (no covering: the
        nearest rules if none match; every fitness whole, no ``clip_test``). ``done`` wins
        when both are set. With ``gamma == 0`` every reward is credited at once; with
        ``credit_window = W > 1`` each action set is credited with the mean of the rewards
        of the W decisions starting with its own (``done`` or ``truncated``: every
        pending set with the mean of the rewards it has), or with ``gamma > 0`` (n-step
        Q credit) with ``r_t + gamma r_t+1 + ... + gamma^(W-1) r_t+W-1 + gamma^W max(PA)``
        at the learning step W decisions on; a decision whose cluster predicts more than
        ``credit_cut`` error thresholds below the best ends the pending windows there;
        ``done`` credits every pending set with its discounted rewards alone,
        ``truncated`` with them plus ``gamma^k max(PA(next_x))`` (k: its rewards).
        """
        # A Python float within the bounds and bool flags (the common call) need no
        # conversion.
        if not (type(r) is float and -MAX_REWARD <= r <= MAX_REWARD):
            r = _check.real(r, "reward")
            if not abs(r) <= MAX_REWARD:
                raise ValueError(f"reward must be finite with |r| <= {MAX_REWARD:g} (got {r})")
        if done is not True and done is not False:
            done = _check.flag(done, "done")
        if truncated is not True and truncated is not False:
            truncated = _check.flag(truncated, "truncated")
        if truncated and not done and next_x is None:
            raise ValueError("reward(truncated=True) needs next_x, the observation the "
                             "episode was cut at")
        try:
            if truncated and not done:
                self._core.reward_truncated(r, _vector(next_x, self.n_inputs, "next_x"))
            else:
                self._core.reward(r, done)
        except RuntimeError as exc:
            raise RuntimeError(str(exc)) from None
        self._awaiting_reward = False

    def counterfactual_act(self, x: Any, keep: int = 1, actions: bool = True
                      ) -> Tuple[Optional[np.ndarray], Optional[np.ndarray]]:
        """A learning decision for ``x`` whose credit is counterfactual: for payoffs that
        can be computed for any action (a model's, in hindsight). Covers, clusters [M] and
        keeps every cluster: returns ``(actions, probes)``, both of shape (K, n_actions):
        each cluster's action (Eq. 2; row ``k`` for cluster ``k``) and that action with the
        exploration noise (``action_noise``; the action itself when 0). The decision
        waits for ``reward_counterfactual``; at most ``keep`` decisions wait, so that a payoff
        known only later (a look-ahead) can credit a decision taken earlier: when ``keep``
        already wait, the oldest is dropped (CreditDroppedWarning). The greedy choice's
        action is ``actions[counterfactual_choice]`` (what ``act(x, explore=False,
        learn=False)`` right before would give, but for covering). ``actions=False``
        leaves the clusters' actions and probes to ``refresh_counterfactual`` (the same random
        draws, less work, for a caller that credits later and refreshes then) and returns
        ``(None, None)``; ``reward_counterfactual`` refuses such a decision until it is
        refreshed. Needs ``gamma == 0`` and ``credit_window == 1``.
        """
        x = _vector(x, self.n_inputs, "x")
        keep = _check.integer(keep, "keep")
        if not 1 <= keep <= 1 << 20:
            raise ValueError(f"keep must be in [1, {1 << 20}] (got {keep})")
        if self._awaiting_reward or self._core.counterfactual_waiting() >= keep:
            warnings.warn("counterfactual_act() before the previous credit: its action sets get "
                          "no credit", CreditDroppedWarning, stacklevel=2)
        actions = _check.flag(actions, "actions")
        try:
            acts, probes = self._core.counterfactual_act(x, keep, actions)
        except ValueError as exc:
            raise ValueError(str(exc)) from None
        self._awaiting_reward = False
        return (acts, probes) if actions else (None, None)

    @property
    def last_action(self) -> np.ndarray:
        """The action of the last ``act`` or ``counterfactual_act`` (for ``counterfactual_act``, the
        greedy choice's: what the decision commands), shape (n_actions,)."""
        return self._core.last_action()

    @property
    def counterfactual_waiting(self) -> int:
        """The decisions of ``counterfactual_act`` awaiting ``reward_counterfactual``."""
        return int(self._core.counterfactual_waiting())

    @property
    def counterfactual_choice(self) -> int:
        """The cluster the greedy choice picked in the newest waiting decision (its row of
        ``counterfactual_act``'s arrays; where the GA runs when it is credited)."""
        n = int(self._core.counterfactual_waiting())
        if not n:
            raise RuntimeError("counterfactual_choice needs a waiting counterfactual_act()")
        return int(self._core.waiting_choice(n - 1))

    def refresh_counterfactual(self) -> Tuple[np.ndarray, np.ndarray]:
        """The oldest waiting decision's clusters as they are now: ``(actions, probes)``
        as ``counterfactual_act`` returned them, recomputed from the rules of each cluster that
        are still alive, their actions at the decision's input (which the updates since
        may have moved) and the probe noise drawn at the decision. What its payoffs should
        be computed for when other decisions were credited since."""
        if not self._core.counterfactual_waiting():
            raise RuntimeError("refresh_counterfactual() needs a waiting counterfactual_act()")
        return self._core.refresh_counterfactual()

    def reward_counterfactual(self, payoffs: Any, probe_payoffs: Any) -> None:
        """Credit for the oldest waiting ``counterfactual_act``: ``payoffs[k]``, what cluster
        ``k``'s action earned, and ``probe_payoffs[k]``, what its probe earned on the same
        sample. Every cluster's prediction, error and fitness learn from its own payoff
        (shared within the cluster); a cluster's rules move toward its probe when the
        probe's payoff beats its action's (the action update, compared on common noise);
        subsumption and the GA run in the cluster the greedy choice picked (its rules still
        alive). A learning ``act`` cancels every waiting decision (RuntimeError)."""
        if not self._core.counterfactual_waiting():
            raise RuntimeError("reward_counterfactual() needs a preceding counterfactual_act()")
        k = int(self._core.waiting_clusters(0))
        p = _vector(payoffs, k, "payoffs")
        q = _vector(probe_payoffs, k, "probe_payoffs")
        for name, v in (("payoffs", p), ("probe_payoffs", q)):
            if not np.all(np.abs(v) <= MAX_REWARD):
                raise ValueError(f"{name} must be finite with |r| <= {MAX_REWARD:g}")
        try:
            self._core.reward_counterfactual(p, q)
        except RuntimeError as exc:
            raise RuntimeError(str(exc)) from None

    def predict(self, X: Any) -> np.ndarray:
        """Exploit actions for a batch of inputs: (n, n_inputs) -> (n, n_actions).

        Runs with the GIL released and the agent locked (see the class notes)."""
        return self._core.predict(self._inputs(X))

    def fit(self, X: Any, Y: Any, order: Any = None, held: Any = None) -> "XCSRR":
        """Supervised trials (XCSF's function approximation): one per index of ``order``
        (default: every row once, in order) on input ``X[i]`` and target ``Y[i]``.

        ``X`` has shape (n, n_inputs), ``Y`` (n, n_actions): the targets are actions.
        Covering gives a new rule the target as its action; every rule of the match set
        then learns the target as the action set (its error of its action at x before
        the update, in units of the action ranges; its linear action by
        ``params.fit_update``, recursive least squares by default; its fitness shared
        over the match set); subsumption and the GA run in the match set. ``estimate``
        reads what was learnt. Pending reinforcement credit is dropped. Runs with the
        GIL released and the agent locked. Returns self.

        ``held`` (optional, one bool per row) splits the rows: a held-out row only
        measures the rules that match it (their error and fitness; no covering, no
        learning of actions), and the other rows only train the actions, so that every
        error is measured on rows its rule never learnt (the ``validation_fraction`` of
        ``XCSRRRegressor`` and ``XCSRRClassifier``)."""
        Xa = _check.numeric_array(X, "X")
        Ya = _check.numeric_array(Y, "Y")
        if Xa.ndim == 1 and self.n_inputs == 1:
            Xa = Xa[:, None]
        if Ya.ndim == 1 and self.n_actions == 1:
            Ya = Ya[:, None]
        if Xa.ndim != 2 or Xa.shape[1] != self.n_inputs:
            raise ValueError(f"X must have shape (n, {self.n_inputs}), got {Xa.shape}")
        if Ya.ndim != 2 or Ya.shape != (Xa.shape[0], self.n_actions):
            raise ValueError(f"Y must have shape ({Xa.shape[0]}, {self.n_actions}), "
                             f"got {Ya.shape}")
        if not (np.all(np.isfinite(Xa)) and np.all(np.isfinite(Ya))):
            raise ValueError("X and Y must be finite (got NaN or inf)")
        if np.any(np.abs(Ya) > 1e100):
            raise ValueError("Y must have |y| <= 1e100")
        if order is None:
            idx = np.arange(Xa.shape[0], dtype=np.int64)
        else:
            idx = _check.numeric_array(order, "order")
            if idx.ndim != 1 or (idx.size and not np.all(np.isfinite(idx))) or \
                    (idx.size and np.any(idx != np.round(idx))):
                raise ValueError("order must be a 1-D array of row indices")
            idx = idx.astype(np.int64)
            if idx.size and (idx.min() < 0 or idx.max() >= Xa.shape[0]):
                raise ValueError(f"order holds a row index outside [0, {Xa.shape[0]})")
        if held is None:
            flags = np.zeros(0, dtype=np.uint8)
        else:
            h = np.asarray(held)
            if h.shape != (Xa.shape[0],) or h.dtype != np.bool_:
                raise ValueError(f"held must be a bool array of shape ({Xa.shape[0]},), got "
                                 f"{h.dtype} {h.shape}")
            flags = np.ascontiguousarray(h, dtype=np.uint8)
        self._awaiting_reward = False
        Xc, Yc = np.ascontiguousarray(Xa), np.ascontiguousarray(Ya)
        # Bounded chunks, so that Ctrl-C is seen between them.
        for i in range(0, idx.size, 20000):
            self._core.fit(Xc, Yc, np.ascontiguousarray(idx[i:i + 20000]), flags)
        return self

    def estimate(self, X: Any) -> np.ndarray:
        """What supervised trials learnt, for a batch of inputs: (n, n_inputs) -> (n,
        n_actions), per input the fitness-weighted mean of the matched rules' actions at x
        (XCSF's system prediction; the nearest rules when none matches). No learning;
        runs with the GIL released and the agent locked."""
        return self._core.estimate(self._inputs(X))

    def _inputs(self, X: Any) -> np.ndarray:
        # A batch of inputs as the core reads it: (n, n_inputs), finite, contiguous.
        arr = _check.numeric_array(X, "X")
        if arr.ndim == 1 and self.n_inputs == 1:
            arr = arr[:, None]
        if arr.ndim != 2 or arr.shape[1] != self.n_inputs:
            raise ValueError(f"X must have shape (n, {self.n_inputs}), got {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise ValueError("X must be finite (got NaN or inf)")
        return np.ascontiguousarray(arr)

    # ---- inspection --------------------------------------------------------------

    @property
    def params(self) -> Params:
        """A copy of the parameters."""
        return self._params.copy()

    @property
    def seed(self) -> int:
        return int(self._core.seed)

    @property
    def n_inputs(self) -> int:
        return int(self._core.n_inputs)

    @property
    def n_actions(self) -> int:
        return int(self._core.n_actions)

    @property
    def input_bounds(self) -> np.ndarray:
        return np.array(self._core.input_bounds)

    @property
    def action_bounds(self) -> np.ndarray:
        return np.array(self._core.action_bounds)

    @property
    def time(self) -> int:
        """Learning steps taken."""
        return int(self._core.time)

    def population(self, flat: bool = False) -> Dict[str, np.ndarray]:
        """One row per macro-classifier, in slot order: ``lower``, ``upper`` (matched
        interval per input), ``gene1``, ``gene2`` (raw condition genes), ``action`` (at the
        condition's centre), ``slope`` (n, n_actions, n_inputs: d action / d input scaled
        to [0, 1], zero unless ``action_model="linear"``), ``prediction`` (XCS's average
        payoff), ``prediction_offset`` and ``prediction_slope`` (n, n_inputs) (the linear
        prediction ``offset + slope (x - c)``, inputs scaled to [0, 1], ``c`` the centre;
        unused with ``prediction_model="constant"``), ``error``,
        ``fitness``, ``experience``, ``time_stamp``, ``set_size``, ``best_action`` (the share of
        steps its cluster was a best one of [M]; 1 unless ``best_action_deletion > 0``),
        ``mutation_step`` (the condition mutation step of its GA children, a fraction of
        each input range; ``m`` unless ``m_adapt > 0``), ``numerosity``, ``slot``.

        ``flat=True``: every column 1-D (``lower_0``, ..., ``action_0``, ...,
        ``slope_0_0``, ... for action k along input i as ``slope_k_i``), ready for
        ``pandas.DataFrame(agent.population(flat=True))``.
        """
        pop = self._core.population()
        if not _check.flag(flat, "flat"):
            return pop
        out: Dict[str, np.ndarray] = {}
        for key, arr in pop.items():
            if arr.ndim == 1:
                out[key] = arr
            elif arr.ndim == 2:
                out.update({f"{key}_{j}": arr[:, j] for j in range(arr.shape[1])})
            else:
                out.update({f"{key}_{k}_{i}": arr[:, k, i] for k in range(arr.shape[1])
                            for i in range(arr.shape[2])})
        return out

    def insert(self, gene1: Any, gene2: Any, action: Any, prediction: Optional[float] = None,
               error: Optional[float] = None, fitness: Optional[float] = None,
               experience: float = 0.0, numerosity: int = 1, set_size: float = 1.0) -> None:
        """Add a classifier by hand (seeding, tests). ``gene1, gene2`` are the condition
        genes in the agent's encoding (lower/upper, or center/spread); unset parameters take
        the initial values p_I, epsilon_I, F_I; the linear prediction starts flat at the
        prediction (offset = prediction, slopes 0). Deletes to stay within N."""
        g1 = _vector(gene1, self.n_inputs, "gene1")
        g2 = _vector(gene2, self.n_inputs, "gene2")
        a = _vector(action, self.n_actions, "action")
        p = self._params
        vals = [p.p_init if prediction is None else prediction,
                p.epsilon_init if error is None else error,
                p.f_init if fitness is None else fitness, experience, set_size]
        vals = [_check.real(v, name) for name, v in
                zip(("prediction", "error", "fitness", "experience", "set_size"), vals)]
        for name, v in zip(("prediction", "error", "fitness", "experience", "set_size"), vals):
            if not np.isfinite(v):
                raise ValueError(f"{name} must be finite")
        if not abs(vals[0]) <= MAX_REWARD:
            raise ValueError(f"prediction must be within +-{MAX_REWARD:g} (as rewards)")
        if not 0.0 <= vals[2] <= 1.0:
            raise ValueError("fitness must be in [0, 1]")
        if vals[1] < 0 or vals[3] < 0 or vals[4] <= 0:
            raise ValueError("error and experience must be >= 0, set_size > 0")
        if (isinstance(numerosity, (bool, np.bool_))
                or not isinstance(numerosity, (int, np.integer)) or not 1 <= numerosity <= p.N):
            raise ValueError(f"numerosity must be an integer in [1, N={p.N}]")
        self._core.insert(g1, g2, a, float(vals[0]), float(vals[1]), float(vals[2]),
                          float(vals[3]), float(self.time), float(vals[4]), int(numerosity))

    def deletion_votes(self) -> np.ndarray:
        """The deletion vote of every macro-classifier, in ``population()`` order."""
        return np.array([self._core.deletion_vote(int(s)) for s in self.population()["slot"]])

    def step_stats(self) -> Dict[str, Any]:
        """The last step alone, cheaply: ``match_size``, ``match_numerosity``,
        ``clusters``, ``action_set_size``, ``covered``, ``ga_runs`` and ``deleted`` (since
        the last act), ``fallback``, ``threshold``."""
        return dict(self._core.last_stats())

    def stats(self) -> Dict[str, Any]:
        """Last step (|[M]|, clusters, |[A]|, covering), population summaries and the error
        threshold in payoff units (``epsilon_threshold``: epsilon_0, or with
        ``epsilon_units="range"`` epsilon_0 times the range of the payoffs credited so far)."""
        s = dict(self._core.last_stats())
        pop = self.population()
        n = pop["numerosity"].astype(float)
        s.update(time=self.time, macro_size=int(self._core.macro_size),
                 micro_size=int(self._core.micro_size),
                 epsilon_threshold=float(self._core.epsilon_threshold))
        if n.sum() > 0:
            w = n / n.sum()
            width = (pop["upper"] - pop["lower"]) / np.diff(self.input_bounds, axis=1).T
            s.update(mean_error=float(w @ pop["error"]),
                     mean_prediction=float(w @ pop["prediction"]),
                     mean_fitness_per_micro=float(pop["fitness"].sum() / n.sum()),
                     mean_experience=float(w @ pop["experience"]),
                     mean_generality=float(w @ width.mean(axis=1)))
        return s

    def rules(self, format: str = "text", top: Optional[int] = None,
              order: str = "strength") -> Any:
        """The population as rules. ``order="strength"``: strongest first, by fitness x
        numerosity (how accurate and how widespread a rule is; it says nothing of the
        payoff: XCS keeps accurate rules of low payoffs too, so a strong rule can
        predict a low payoff and hold a poor action); ``"prediction"``: the highest
        predicted payoff first (the rules whose actions earn most). Ties by slot.
        ``format="text"``: a table with a header line; ``"records"``: a list of dicts
        (JSON-ready data: condition as [low, high] per input, action, prediction, error,
        fitness, experience, numerosity); ``"json"``: those records as a JSON string.
        ``top``: the first ``top`` rules only."""
        if format not in ("text", "json", "records"):
            raise ValueError("format must be 'text', 'records' or 'json'")
        if not isinstance(order, str) or order not in _RULE_ORDERS:
            raise ValueError("order must be 'strength' or 'prediction'")
        if top is not None and (isinstance(top, bool) or not isinstance(top, (int, np.integer))
                                or top < 0):
            raise ValueError("top must be a non-negative integer or None")
        pop = self.population()
        key = pop["fitness"] * pop["numerosity"] if order == "strength" else pop["prediction"]
        idx = np.argsort(-key, kind="stable")
        if top is not None:
            idx = idx[:top]
        rows = [{
            "condition": [[float(a), float(b)] for a, b in zip(pop["lower"][i], pop["upper"][i])],
            "action": [float(v) for v in pop["action"][i]],
            "prediction": float(pop["prediction"][i]), "error": float(pop["error"][i]),
            "fitness": float(pop["fitness"][i]), "experience": float(pop["experience"][i]),
            "numerosity": int(pop["numerosity"][i]),
        } for i in idx]
        if format == "records":
            return rows
        if format == "json":
            return json.dumps(rows, indent=1)
        lines = [f"# {len(rows)} of {len(pop['slot'])} macro-classifiers "
                 f"({int(pop['numerosity'].sum())} micro), {_RULE_ORDERS[order]}"]
        for r in rows:
            cond = " AND ".join(f"x{j} in [{a:.4g}, {b:.4g}]"
                                for j, (a, b) in enumerate(r["condition"]))
            act = ", ".join(f"{v:.4g}" for v in r["action"])
            lines.append(f"IF {cond} THEN ({act})  p={r['prediction']:.4g} e={r['error']:.3g} "
                         f"F={r['fitness']:.3g} exp={r['experience']:.0f} n={r['numerosity']}")
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (f"XCSRR(n_inputs={self.n_inputs}, n_actions={self.n_actions}, "
                f"macro={self._core.macro_size}, micro={self._core.micro_size}, t={self.time})")

    # ---- copies and files --------------------------------------------------------

    def copy(self) -> "XCSRR":
        """An independent copy that continues exactly as this agent would."""
        return XCSRR._wrap(self._core.copy())

    __copy__ = copy

    def __deepcopy__(self, memo: Any) -> "XCSRR":
        return self.copy()

    def to_bytes(self) -> bytes:
        """The versioned, checksummed, portable saved image."""
        return self._core.serialize()

    @classmethod
    def from_bytes(cls, data: bytes) -> "XCSRR":
        if not isinstance(data, (bytes, bytearray, memoryview)):
            raise TypeError("data must be bytes")
        return cls._wrap(_core.Agent.deserialize(bytes(data)))

    def save(self, path: PathLike) -> None:
        """Write the agent to ``path`` atomically."""
        atomic_write(path, self.to_bytes(), prefix=".xcsrr-")

    @classmethod
    def load(cls, path: PathLike) -> "XCSRR":
        """Read an agent written by ``save``; a damaged or foreign file raises ValueError
        (a folder, FIFO or device too, before reading from it)."""
        path = os.fspath(path)
        f, size = open_regular(path, "saved agent")  # NotRegularFile is a ValueError
        with f:
            # The header first: a file whose length is not the one its header gives is
            # refused without reading the rest.
            head = f.read(_HEADER)
            if len(head) == _HEADER and head[:8] == _MAGIC and \
                    int.from_bytes(head[12:20], "little") != size - _HEADER - 4:
                raise ValueError(f"{path}: saved agent is damaged: payload size does not "
                                 "match the file size")
            try:
                data = head + f.read()
            except MemoryError:
                raise MemoryError(f"{path}: {size} bytes do not fit in memory") from None
        return cls.from_bytes(data)

    def __getstate__(self) -> bytes:
        return self.to_bytes()

    def __setstate__(self, state: bytes) -> None:
        other = XCSRR.from_bytes(state)
        self._core = other._core
        self._params = other._params


_RULE_ORDERS = {"strength": "strongest first (fitness x numerosity)",
                "prediction": "highest predicted payoff first"}


def _memory_need(N: int, d: int, na: int) -> int:
    # The slot arrays alone: genes, intervals, prediction slopes (4 + 1 per input),
    # actions and their slopes (na (1 + d)), a dozen scalars; the capacity is N + 2.
    return 8 * (N + 2) * (5 * d + na * (1 + d) + 12)


def _physical_memory() -> Optional[int]:
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        return None


def _check_memory(N: int, d: int, na: int) -> None:
    # Linux overcommits: an allocation larger than the machine succeeds and the process
    # is killed when the pages are touched, so refuse before allocating.
    total = _physical_memory()
    if total is not None and _memory_need(N, d, na) > total:
        raise MemoryError(_memory_message(N, d, na) +
                          f"; this machine has {total / 2**30:.3g} GiB")


def _memory_message(N: int, d: int, na: int) -> str:
    need = _memory_need(N, d, na)
    return (f"an agent of N={N} with {d} input{'s' * (d != 1)} and {na} "
            f"action{'s' * (na != 1)} needs at least {need / 2**30:.3g} GiB for its "
            "population, more than can be allocated "
            "(fewer inputs or actions, or a smaller N)")


def _params_from_core(core: "_core.Agent") -> Dict[str, Any]:
    from .params import _to_python
    return {k: _to_python(k, v) for k, v in core.params().items()}
