# SPDX-License-Identifier: MIT
"""Training and evaluating an ``XCSRR`` agent on a Gymnasium environment.

Any single (not vector) environment with a ``Box`` observation space and a ``Box``
action space works; build the agent from its spaces::

    import gymnasium as gym, xcsrr
    from xcsrr.rl import train, evaluate
    env = gym.make("Pendulum-v1")
    agent = xcsrr.XCSRR.from_spaces(env.observation_space, env.action_space, seed=0)
    train_returns = train(agent, env, steps=20_000, seed=0)
    test_returns = evaluate(agent, env, episodes=10, seed=1)

Credit is multi-step: every step is ``agent.act(obs)`` then ``agent.reward(r, ...)``;
``terminated`` ends the episode (``done=True``: the last action set gets ``r`` alone),
``truncated`` (Gymnasium's ``TimeLimit``) bootstraps on the observation the episode was
cut at (``truncated=True, next_x=obs``), and any other step is credited with
``r + gamma * max(PA)`` of the next step. Evaluation episodes are pure test steps
(``act(obs, explore=False, learn=False)``): they leave the agent unchanged.

The environment's randomness comes from ``seed`` (``env.reset(seed=seed)`` at the first
episode, the environment's own stream after); the agent's comes from its own seed. So an
agent of a given seed, trained with a given ``seed``, is the same agent every time.
Every loop is bounded (``steps`` in training, ``max_episode_steps`` per test episode).

``ModelPlanner`` is the model-based alternative, for the same ``train`` and
``evaluate``: an ``XCSRR`` learns a model of the environment by supervised trials
(``XCSRR.fit``: per rule an action linear in the input, by recursive least squares) from
the transitions seen, and every step plans on that model (model-predictive control by
random shooting)::

    planner = ModelPlanner(env.observation_space, env.action_space, seed=0)
    train(planner, env, steps=3_000, seed=0)
    test_returns = evaluate(planner, env, episodes=10, seed=1)

Where the reward lies far away behind a cost on every action (``MountainCarContinuous-v0``),
``ModelPlanner(..., hold=5, noise_beta=1.0)`` holds every decision 5 steps (plans reach 5
times further at the same cost a step) and explores with pink noise.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Callable, Tuple

import numpy as np

from . import _check
from .agent import MAX_BOUND, XCSRR

__all__ = ["train", "evaluate", "evaluate_policy", "random_returns", "ModelPlanner",
           "coloured_noise"]

#: The longest test episode when the environment never ends one by itself.
MAX_EPISODE_STEPS = 100_000


def _spaces(env: Any) -> Tuple[Any, Any]:
    """The Box observation and action spaces of a single environment, or a clear error."""
    from gymnasium import spaces
    from gymnasium.vector import VectorEnv

    if isinstance(env, VectorEnv):
        raise TypeError("a single Gymnasium environment is needed, not a vector environment")
    obs, act = getattr(env, "observation_space", None), getattr(env, "action_space", None)
    if not isinstance(act, spaces.Box):
        raise TypeError(f"the environment's action space must be a gymnasium.spaces.Box, "
                        f"got {act!r}")
    if not isinstance(obs, spaces.Box):
        raise TypeError(f"the environment's observation space must be a "
                        f"gymnasium.spaces.Box, got {obs!r}")
    return obs, act


def _check_pair(agent: Any, env: Any) -> Any:
    """The action space, once the agent is checked to fit the environment."""
    if not isinstance(agent, (XCSRR, ModelPlanner)):
        raise TypeError(f"agent must be an xcsrr.XCSRR or an xcsrr.rl.ModelPlanner, "
                        f"got {type(agent).__name__}")
    obs, act = _spaces(env)
    n_obs, n_act = int(np.prod(obs.shape)), int(np.prod(act.shape))
    if agent.n_inputs != n_obs:
        raise ValueError(f"the agent has {agent.n_inputs} inputs but the environment's "
                         f"observations have {n_obs} components (shape {obs.shape})")
    if agent.n_actions != n_act:
        raise ValueError(f"the agent has {agent.n_actions} action components but the "
                         f"environment's actions have {n_act} (shape {act.shape})")
    lo, hi = np.asarray(act.low, float).ravel(), np.asarray(act.high, float).ravel()
    ab = agent.action_bounds
    if np.any(ab[:, 0] < lo) or np.any(ab[:, 1] > hi):
        raise ValueError(f"the agent's action bounds {ab.tolist()} reach outside the "
                         f"environment's action space [{lo.tolist()}, {hi.tolist()}]")
    return act


def _count(value: Any, name: str) -> int:
    n = _check.integer(value, name)
    if n < 1:
        raise ValueError(f"{name} must be >= 1, got {n}")
    return n


def _obs(o: Any) -> np.ndarray:
    return np.asarray(o, dtype=np.float64).ravel()


def _action(a: np.ndarray, act: Any) -> np.ndarray:
    return np.asarray(a, dtype=act.dtype).reshape(act.shape)


def train(agent: XCSRR, env: Any, steps: int, seed: int = 0) -> np.ndarray:
    """Train ``agent`` on ``env`` for ``steps`` environment steps.

    Returns the undiscounted return of every episode that ended (terminated or
    truncated) within the budget, in order, as float64. An episode still running when
    the budget ends is cut there: its last action set bootstraps on the observation
    reached (as a truncation), and its partial return is not in the result. An
    interrupt (Ctrl-C) leaves the agent usable: only the action set in flight goes
    without credit (the next learning ``act`` warns ``CreditDroppedWarning``).
    """
    act = _check_pair(agent, env)
    steps = _count(steps, "steps")
    seed = _check.seed(seed)
    if isinstance(agent, ModelPlanner):
        return _train_planner(agent, env, act, steps, seed)
    returns = []
    obs, _ = env.reset(seed=seed)
    ret = 0.0
    for t in range(steps):
        a = agent.act(_obs(obs))
        obs, r, terminated, truncated, _ = env.step(_action(a, act))
        r = float(r)
        ret += r
        if terminated:
            agent.reward(r, done=True)
        elif truncated or t == steps - 1:
            agent.reward(r, truncated=True, next_x=_obs(obs))
        else:
            agent.reward(r)
        if terminated or truncated:
            returns.append(ret)
            ret = 0.0
            if t < steps - 1:
                obs, _ = env.reset()
    return np.asarray(returns, dtype=np.float64)


def evaluate(agent: XCSRR, env: Any, episodes: int, seed: int = 0,
             max_episode_steps: int = MAX_EPISODE_STEPS) -> np.ndarray:
    """The greedy returns of ``episodes`` test episodes, without learning.

    Every step is ``agent.act(obs, explore=False, learn=False)``: no exploration, no
    covering, no update; the agent is left as it was. An episode ends when the
    environment terminates or truncates it, or after ``max_episode_steps`` steps.
    """
    act = _check_pair(agent, env)
    if isinstance(agent, ModelPlanner):
        return agent._test_episodes(env, act, episodes, seed, max_episode_steps)
    return _episodes(env, episodes, seed, max_episode_steps,
                     lambda o: _action(agent.act(_obs(o), explore=False, learn=False), act))


def evaluate_policy(policy: Callable[[np.ndarray], Any], env: Any, episodes: int, seed: int = 0,
                    max_episode_steps: int = MAX_EPISODE_STEPS) -> np.ndarray:
    """The returns of any policy, a callable from an observation to an action, on the
    episodes ``evaluate`` runs with the same ``seed``: a peer's or a hand-written
    controller scored beside an agent.

    An episode ends when the environment terminates or truncates it, or after
    ``max_episode_steps`` steps; the policy's actions go to ``env.step`` as it returns them.
    """
    if not callable(policy):
        raise TypeError(f"policy must be a callable (observation -> action), "
                        f"not {type(policy).__name__}")
    return _episodes(env, episodes, seed, max_episode_steps, policy)


def random_returns(env: Any, episodes: int, seed: int = 0,
                   max_episode_steps: int = MAX_EPISODE_STEPS) -> np.ndarray:
    """The returns of uniform random actions (``env.action_space.sample()``), the baseline.

    With the same ``seed`` the episodes start where ``evaluate``'s do; the actions are
    drawn from a stream derived from ``seed`` (not the environment's own, which
    ``reset(seed=seed)`` seeds the same way as the action space's).
    """
    _, act = _spaces(env)
    stream = np.random.SeedSequence(_check.seed(seed), spawn_key=(1,))
    act.seed(int(stream.generate_state(1, np.uint64)[0]))
    return _episodes(env, episodes, seed, max_episode_steps, lambda o: act.sample())


def _episodes(env: Any, episodes: int, seed: int, max_episode_steps: int,
              policy: Any, start: Any = None) -> np.ndarray:
    episodes = _count(episodes, "episodes")
    max_episode_steps = _count(max_episode_steps, "max_episode_steps")
    seed = _check.seed(seed)
    returns = np.zeros(episodes)
    for e in range(episodes):
        obs, _ = env.reset(seed=seed) if e == 0 else env.reset()
        if start is not None:
            start()
        for _ in range(max_episode_steps):
            obs, r, terminated, truncated, _ = env.step(policy(obs))
            returns[e] += float(r)
            if terminated or truncated:
                break
    return returns


# ---- model-based control ---------------------------------------------------------------


def _train_planner(planner: "ModelPlanner", env: Any, act: Any, steps: int,
                   seed: int) -> np.ndarray:
    returns = []
    obs, _ = env.reset(seed=seed)
    planner._episode = planner._new_training_episode()
    ret = 0.0
    for t in range(steps):
        x = _obs(obs)
        a = planner._act(x, planner._rng, planner._episode, explore=True)
        obs, r, terminated, truncated, _ = env.step(_action(a, act))
        r = float(r)
        ret += r
        planner._observe(x, a, r, _obs(obs), bool(terminated))
        if terminated or truncated:
            returns.append(ret)
            ret = 0.0
            if t < steps - 1:
                # (Not after the budget's last step: an episode not begun would take a
                # turn of the mixture's alternation from the next call's first.)
                planner._episode = planner._new_training_episode()
                obs, _ = env.reset()
    return np.asarray(returns, dtype=np.float64)


#: Decisions of coloured noise drawn at once (a new stretch when one is used up).
NOISE_STRETCH = 1000


def _spectrum(beta: float, n: int) -> Tuple[np.ndarray, float]:
    # The amplitudes f**(-beta / 2) of the rfft frequencies of n values, and the standard
    # deviation they give; ValueError where they overflow (a large beta on a long n).
    f = np.fft.rfftfreq(n)
    f[0] = 1.0 / n
    with np.errstate(over="ignore"):
        s = f ** (-beta / 2)
        w = s[1:].copy()
        w[-1] *= (1 + n % 2) / 2
        sigma = 2 * np.sqrt(np.sum(w ** 2)) / n
    if not (np.all(np.isfinite(s)) and np.isfinite(sigma)):
        raise ValueError(f"beta {beta!r} is too large for {n} values: the spectrum "
                         f"1 / f**beta overflows (a float64 reaches f**-beta up to "
                         f"n**beta only below 1e308)")
    return s, float(sigma)


def coloured_noise(rng: np.random.Generator, beta: float, n: int,
                   size: int = 1) -> np.ndarray:
    """``size`` independent sequences of ``n`` Gaussian values of unit variance whose
    power spectrum falls as ``1 / f**beta`` (0 white, 1 pink, 2 red), as an (n, size)
    array: the method of Timmer and Koenig (1995), scaled by the spectrum's theoretical
    variance as in the ``colorednoise`` package. ``beta = 0`` is
    ``rng.standard_normal((n, size))`` itself. ``rng`` is a ``numpy.random.Generator``
    (or a ``RandomState``); a ``beta`` whose spectrum overflows float64 at this ``n``
    (``n**beta`` beyond about 1e308) raises ValueError."""
    if not isinstance(rng, (np.random.Generator, np.random.RandomState)):
        raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
    beta = _check.real(beta, "beta")
    if not np.isfinite(beta) or beta < 0:
        raise ValueError(f"beta must be finite and >= 0, got {beta!r}")
    n, size = _count(n, "n"), _count(size, "size")
    if beta == 0 or n == 1:
        return rng.standard_normal((n, size))
    s, sigma = _spectrum(beta, n)
    f_size = s.size
    re = s[:, None] * rng.standard_normal((f_size, size))
    im = s[:, None] * rng.standard_normal((f_size, size))
    if n % 2 == 0:
        im[-1] = 0.0
        re[-1] *= np.sqrt(2)
    im[0] = 0.0
    re[0] *= np.sqrt(2)
    return np.fft.irfft(re + 1j * im, n, axis=0) / sigma


class _Episode:
    """What planning carries from one step of an episode to the next: the previous best
    sequence, the action held and its steps left, the exploration noise's stretch and
    its colour (the exponent of its spectrum)."""

    def __init__(self, beta: float = 0.0, repeat: int = 1):
        self.repeat = repeat  # the decisions each value of the noise lasts
        self.warm = None
        self.held = None
        self.left = 0
        self.noise = None
        self.at = 0
        self.beta = beta
        self.decisions = 1  # the planner's decisions the action held covers


class ModelPlanner:
    """Model-predictive control on a model of the environment that an ``XCSRR`` learns.

    The model is an ``XCSRR`` trained by supervised trials (``XCSRR.fit``, with the
    regressor's ``SUPERVISED_PARAMS``: rules with actions linear in the input, updated by
    recursive least squares, XCSF's function approximation) to map an observation and an
    action to the change of the observation, the reward and whether the episode
    terminated. Training (``train(planner, env, steps)``) takes ``random_steps`` uniform
    random actions, then planned ones with Gaussian noise (``noise`` times half of each
    action range); after ``random_steps`` transitions and every ``fit_every`` more, the
    model runs supervised trials: the first fit ``fit_trials`` on transitions drawn
    uniformly from all seen so far, every later one the same unless ``refit_trials`` is
    given, then ``refit_trials`` trials: every transition since the last fit once (the
    newest ``refit_trials`` of them) and the rest drawn uniformly from all seen, in a
    random order (the first fit builds the model, its input bounds from the spaces where
    finite and from the data where not, its output bounds from the data with half their span of
    room; queries are clipped into the input bounds). A fit that finds a transition the
    model's bounds do not hold (an output, or an input bounded from the data, beyond
    them: the first reward at a goal, say) builds the model anew as the first fit does,
    on all transitions seen. A transition that is not finite, or beyond
    ``MAX_BOUND / 2``, raises ValueError in ``train`` and is not kept.

    Planning (every step): ``candidates`` action sequences of ``horizon`` steps are
    rolled out on the model from the current observation, all at once; the first action
    of the sequence of the highest predicted return is applied: the predicted rewards
    summed, each weighted by the predicted chance that the episode still runs (the product
    of one minus the predicted termination, clipped into [0, 1], of the steps before).
    The candidates are uniform at an episode's first step, and after it Gaussian around
    the previous best sequence shifted by one step (standard deviation half of each
    action range), that sequence among them. ``evaluate`` plans
    the same way, without noise and without learning, from a random stream of its own
    ``seed``: it leaves the planner unchanged. Training steps plan with
    ``train_candidates`` sequences of ``train_horizon`` steps (``None``: ``candidates``
    and ``horizon``), so that collecting data costs less than acting at test.

    Two options make exploration and planning reach further, for tasks where a reward
    is only found by a long, consistent push (``MountainCarContinuous-v0``: the flag is
    about 100 steps of swinging away, and every action costs until then):

    - ``hold``: every decision (a random action, a planned one with its noise) is held
      for ``hold`` environment steps, and the planned sequences are sequences of held
      actions: a rollout covers ``horizon * hold`` steps at the same cost per
      environment step (a plan every ``hold`` steps, ``hold`` model queries per action
      of the sequence);
    - ``noise_beta``: the exponent of the exploration noise's power spectrum, 1 / f**beta
      (``coloured_noise``; 0, the default, white; 1 pink, as in Eberhard et al., "Pink
      noise is all you need", ICLR 2023; 2 red): the random steps are then the middle of
      each action range plus half the range times such noise (clipped), not uniform;
      the training noise on planned actions is the same noise, one sequence along each
      episode; the candidates' perturbations around the previous best sequence are
      coloured along the horizon (iCEM's coloured candidates).

    Both default to the behaviour before (1, 0.0: the same actions for the same seeds).

    ``mix`` (a share in [0, 1]) makes both a choice of the model's, made at every
    decision and in every other training episode, rather than of the task's:

    - a share ``mix`` of the candidates (rounded, at least one) are long: sequences of
      the horizon's decisions each held ``mix_hold`` decisions (``horizon * mix_hold``
      decisions in all), perturbed around the warm sequence by noise of spectrum
      1 / f**``mix_beta`` along their decisions (pink by default); the rest are the
      short candidates as above, perturbing the warm sequence's first ``horizon``
      decisions. All are rolled out at once, the long ones further, and the highest
      predicted return is chosen among all: where every step costs (a negative reward),
      a longer rollout sums more cost, so a long candidate wins only by a reward it
      reaches beyond the short ones' horizon or by costing less on the way. A long
      winner's first decision is held ``mix_hold`` decisions, as its rollout held it; a
      short winner's one, and its sequence replaces the warm sequence's first
      ``horizon`` decisions (the rest kept);
    - the training episodes alternate, from the first: the random steps and the
      training noise of one are noise of ``mix_beta``'s colour whose every value lasts
      ``mix_hold`` decisions (exploration that travels), of the next the noise of
      ``noise_beta`` as without the mixture.

    ``mix = 0`` (no long candidates) is the behaviour without the mixture.

    The randomness comes from ``seed`` (the planner's stream and the model's seed).

    Parameters: ``horizon`` (steps of a planned sequence), ``candidates`` (sequences per
    step), ``random_steps`` (uniform random actions before the first fit),
    ``fit_every`` (transitions between fits), ``fit_trials`` (supervised trials per
    fit), ``noise`` (training steps: Gaussian noise on the planned action, a fraction of
    half of each action range), ``N`` (the model's population bound), ``params`` (a
    dict of further ``xcsrr.Params`` values for the model, over ``SUPERVISED_PARAMS``; not ``N``),
    ``train_candidates`` and ``train_horizon`` (the planning of training steps),
    ``refit_trials`` (supervised trials of every fit after the first), ``hold``,
    ``noise_beta``, ``mix``, ``mix_hold`` and ``mix_beta`` (above). Each test step
    plans ``candidates * horizon`` model queries (``XCSRR.estimate``), each training
    step ``train_candidates * train_horizon`` (on average over the ``hold`` steps of a
    decision; a long candidate of the mixture costs ``mix_hold`` times a short one's),
    so the cost of a step grows with both and with the model's match sets; a rollout
    covers at most ``MAX_EPISODE_STEPS`` steps (``horizon * hold`` and ``train_horizon *
    hold``, with a mixture times ``mix_hold``, else ValueError). The
    defaults were chosen on ``Pendulum-v1`` (training seeds 1-2 for the model and the
    test planning's first settings, 20-25 for the training steps' planning, noise and
    fits; docs/algorithm.md: "Control on Gymnasium"). Terminations are learnt as a 0/1
    output; a reward or termination that no transition seen has shown is not planned for.
    """

    def __init__(self, observation_space: Any, action_space: Any, horizon: int = 20,
                 candidates: int = 50, random_steps: int = 1000, fit_every: int = 500,
                 fit_trials: int = 20000, noise: float = 0.3, N: int = 1000,
                 params: Any = None, seed: int = 0, train_candidates: Any = 25,
                 train_horizon: Any = 10, refit_trials: Any = None, hold: int = 1,
                 noise_beta: float = 0.0, mix: float = 0.0, mix_hold: int = 5,
                 mix_beta: float = 1.0):
        from gymnasium import spaces

        from .estimators import SUPERVISED_PARAMS
        from .params import Params

        for sp, what in ((observation_space, "observation"), (action_space, "action")):
            if not isinstance(sp, spaces.Box):
                raise TypeError(f"the {what} space must be a gymnasium.spaces.Box, got {sp!r}")
        self.horizon = _count(horizon, "horizon")
        self.candidates = _count(candidates, "candidates")
        self.random_steps = _count(random_steps, "random_steps")
        self.fit_every = _count(fit_every, "fit_every")
        self.fit_trials = _count(fit_trials, "fit_trials")
        self.refit_trials = None if refit_trials is None else \
            _count(refit_trials, "refit_trials")
        self.train_candidates = self.candidates if train_candidates is None else \
            _count(train_candidates, "train_candidates")
        self.train_horizon = self.horizon if train_horizon is None else \
            _count(train_horizon, "train_horizon")
        self.noise = _check.real(noise, "noise")
        if not np.isfinite(self.noise) or self.noise < 0:
            raise ValueError(f"noise must be finite and >= 0, got {noise!r}")
        self.hold = _count(hold, "hold")
        for h, name in ((self.horizon, "horizon"), (self.train_horizon, "train_horizon")):
            # A rollout's steps, every one a model query per candidate: bounded.
            if h * self.hold > MAX_EPISODE_STEPS:
                raise ValueError(f"{name} * hold (the steps a planned rollout covers) must "
                                 f"be at most MAX_EPISODE_STEPS = {MAX_EPISODE_STEPS}, got "
                                 f"{h} * {self.hold}")
        self._check_mix(noise_beta, mix, mix_hold, mix_beta)
        if params is not None and not isinstance(params, Mapping):
            raise TypeError(f"params must be a dict of xcsrr.Params values, got "
                            f"{type(params).__name__}")
        extra = {} if params is None else dict(params)
        if "N" in extra:
            raise ValueError("params must not hold N: the model's population bound is "
                             "ModelPlanner's own N argument")
        self.params = Params(**{**SUPERVISED_PARAMS, **extra}).update(N=_count(N, "N"))
        self.seed = _check.seed(seed)
        self._obs_low = np.asarray(observation_space.low, float).ravel()
        self._obs_high = np.asarray(observation_space.high, float).ravel()
        self._alo = np.asarray(action_space.low, float).ravel()
        self._ahi = np.asarray(action_space.high, float).ravel()
        if not (np.all(np.isfinite(self._alo)) and np.all(np.isfinite(self._ahi))):
            raise ValueError("the action space must have finite bounds")
        for b, what in ((np.r_[self._obs_low, self._obs_high], "observation"),
                        (np.r_[self._alo, self._ahi], "action")):
            # The model's input bounds where finite: within the agent's MAX_BOUND.
            if np.any(np.isfinite(b) & (np.abs(b) > MAX_BOUND)):
                raise ValueError(f"the {what} space's finite bounds must lie within "
                                 f"+-MAX_BOUND = {MAX_BOUND:g}")
        self.n_inputs, self.n_actions = self._obs_low.size, self._alo.size
        self.action_bounds = np.stack([self._alo, self._ahi], 1)
        self._rng = np.random.default_rng(np.random.SeedSequence(self.seed))
        self._X: list = []  # [obs, action] per transition
        self._Y: list = []  # [next_obs - obs, reward, terminated]
        self.model: Any = None  # the XCSRR, from the first fit on
        self._fitted = 0  # transitions seen at the last fit
        self._lo = self._hi = self._ybounds = None
        self._episode = _Episode()
        self._train_episodes = 0  # training episodes begun

    def _new_training_episode(self) -> _Episode:
        # With a mixture, every other training episode (the first among them) explores
        # with noise of mix_beta's colour, the others with noise_beta's.
        mixed = self.mix > 0 and self._train_episodes % 2 == 0
        self._train_episodes += 1
        return _Episode(self.mix_beta, self.mix_hold) if mixed else _Episode(self.noise_beta)

    def _long_candidates(self, k: int) -> int:
        # The long candidates among k: the share mix, rounded, at least one if mix > 0.
        return 0 if self.mix == 0 else min(k, max(1, int(round(self.mix * k))))

    def _check_mix(self, noise_beta: Any, mix: Any, mix_hold: Any, mix_beta: Any) -> None:
        # noise_beta and the mixture's options, checked and set (after hold and the
        # horizons).
        self.mix = _check.real(mix, "mix")
        if not 0.0 <= self.mix <= 1.0:
            raise ValueError(f"mix (the share of long candidates) must be in [0, 1], got "
                             f"{mix!r}")
        self.mix_hold = _count(mix_hold, "mix_hold")
        if self.mix > 0:
            for h, name in ((self.horizon, "horizon"), (self.train_horizon, "train_horizon")):
                if h * self.hold * self.mix_hold > MAX_EPISODE_STEPS:
                    raise ValueError(f"{name} * hold * mix_hold (the steps a long candidate's "
                                     f"rollout covers) must be at most MAX_EPISODE_STEPS = "
                                     f"{MAX_EPISODE_STEPS}, got {h} * {self.hold} * "
                                     f"{self.mix_hold}")
        for value, name in ((noise_beta, "noise_beta"), (mix_beta, "mix_beta")):
            beta = _check.real(value, name)
            if not np.isfinite(beta) or beta < 0:
                raise ValueError(f"{name} must be finite and >= 0, got {value!r}")
            if beta > 0 and (name == "noise_beta" or self.mix > 0):
                # The lengths of the noise drawn: a stretch of the exploration noise, the
                # candidates' perturbations along a horizon.
                for n in sorted({NOISE_STRETCH, self.horizon, self.train_horizon} - {1}):
                    try:
                        _spectrum(beta, n)
                    except ValueError:
                        raise ValueError(f"{name} {value!r} is too large: its spectrum "
                                         f"1 / f**{name} overflows float64 on {n} values "
                                         f"(n**{name} beyond 1e308)") from None
            setattr(self, name, beta)

    @property
    def transitions(self) -> int:
        """The number of transitions seen in training."""
        return len(self._X)

    def _observe(self, x: np.ndarray, a: np.ndarray, r: float, x2: np.ndarray,
                 terminated: bool) -> None:
        row_x, row_y = np.concatenate([x, a]), np.concatenate([x2 - x, [r, float(terminated)]])
        # A transition the model cannot bound is refused before it is kept (kept, every
        # later fit would fail on it): the bounds reach half a span beyond the data.
        bound = MAX_BOUND / 2
        if not (np.all(np.abs(row_x) <= bound) and np.all(np.abs(row_y) <= bound)):
            raise ValueError(f"the environment gave a transition that is not finite or beyond "
                             f"+-MAX_BOUND / 2 = {bound:g} (observation {x.tolist()} "
                             f"-> {x2.tolist()}, reward {r!r}); the planner keeps none of it")
        self._X.append(row_x)
        self._Y.append(row_y)
        n = len(self._X)
        if n >= self.random_steps and (n - self.random_steps) % self.fit_every == 0:
            self.fit()

    def fit(self) -> None:
        """Run supervised trials of the model on the transitions seen: ``fit_trials``
        (building the model at the first call), or ``refit_trials`` on the new ones and a
        replay sample after the first where it is given."""
        if not self._X:
            raise RuntimeError("no transitions seen yet: train the planner first")
        X, Y = np.asarray(self._X), np.asarray(self._Y)
        first = self.model is None or self._outgrown(X, Y)
        if first:
            dlo, dhi = X.min(0), X.max(0)
            span = np.where(dhi > dlo, dhi - dlo, 1.0)
            slo = np.concatenate([self._obs_low, self._alo])
            shi = np.concatenate([self._obs_high, self._ahi])
            self._lo = np.where(np.isfinite(slo), slo, dlo - 0.5 * span)
            self._hi = np.where(np.isfinite(shi), shi, dhi + 0.5 * span)
            ylo, yhi = Y.min(0), Y.max(0)
            yspan = np.where(yhi > ylo, yhi - ylo, 1.0)
            ybounds = np.stack([ylo - 0.5 * yspan, yhi + 0.5 * yspan], 1)
            self._ybounds = ybounds
            self.model = XCSRR(np.stack([self._lo, self._hi], 1), ybounds,
                               params=self.params, seed=self.seed)
        if first or self.refit_trials is None:
            order = self._rng.integers(0, len(X), self.fit_trials)
        else:
            # The transitions since the last fit once each (the newest refit_trials of
            # them), the rest a replay sample drawn uniformly from all seen.
            new = np.arange(max(self._fitted, len(X) - self.refit_trials), len(X))
            order = np.concatenate([new, self._rng.integers(
                0, len(X), self.refit_trials - new.size)])
            order = order[self._rng.permutation(order.size)]
        self._fitted = len(X)
        self.model.fit(np.clip(X, self._lo, self._hi), Y, order)

    def _outgrown(self, X: np.ndarray, Y: np.ndarray) -> bool:
        # Whether a transition lies outside the model's output bounds, or outside input
        # bounds taken from the data: the model cannot represent it and is built anew.
        slo = np.isfinite(np.concatenate([self._obs_low, self._alo]))
        shi = np.isfinite(np.concatenate([self._obs_high, self._ahi]))
        xout = ((X < self._lo) & ~slo) | ((X > self._hi) & ~shi)
        yout = (Y < self._ybounds[:, 0]) | (Y > self._ybounds[:, 1])
        return bool(np.any(xout) or np.any(yout))

    def _plan(self, x: np.ndarray, rng: np.random.Generator, warm: Any,
              train: bool = False) -> np.ndarray:
        K, H = (self.train_candidates, self.train_horizon) if train else \
            (self.candidates, self.horizon)
        if self.mix > 0:
            return self._plan_mixed(x, rng, warm, K, H)
        na, hold = self.n_actions, self.hold
        if warm is None:
            A = rng.uniform(self._alo, self._ahi, (K, H, na))
        else:
            sd = (self._ahi - self._alo) / 2
            if self.noise_beta == 0:
                E = rng.standard_normal((K, H, na))
            else:
                E = coloured_noise(rng, self.noise_beta, H, K * na).reshape(H, K, na)
                E = E.transpose(1, 0, 2)
            A = np.clip(warm + sd * E, self._alo, self._ahi)
            A[0] = warm
        ret = self._returns(x, A, H * hold)
        best = A[int(np.argmax(ret))]
        return np.concatenate([best[1:], best[-1:]]), best[0], 1

    def _returns(self, x: np.ndarray, A: np.ndarray, steps: int,
                 short: int = 0, short_steps: int = 0) -> np.ndarray:
        # The predicted returns of the decision sequences A (candidates, decisions,
        # actions), each decision held hold steps, rolled out over steps environment
        # steps; the first short candidates stop after short_steps.
        K, hold, n = len(A), self.hold, self.n_inputs
        S = np.repeat(x[None], K, 0)
        ret, alive = np.zeros(K), np.ones(K)
        rows = slice(0, K)
        for t in range(steps):
            if t == short_steps and short:
                rows = slice(short, K)
            Z = np.clip(np.concatenate([S[rows], A[rows, t // hold]], 1), self._lo, self._hi)
            Y = self.model.estimate(Z)
            S[rows] = S[rows] + Y[:, :n]
            ret[rows] += alive[rows] * Y[:, n]
            alive[rows] = alive[rows] * (1.0 - np.clip(Y[:, n + 1], 0.0, 1.0))
        return ret

    def _plan_mixed(self, x: np.ndarray, rng: np.random.Generator, warm: Any, K: int,
                    H: int) -> np.ndarray:
        # The mixture: K - L short candidates of H decisions, perturbed along them by
        # noise_beta's noise (white by default) as without it, and L long ones of H
        # decisions each held mix_hold of the planner's decisions (H * mix_hold of them),
        # perturbed by mix_beta's noise along their H decisions. The warm sequence is
        # kept H * mix_hold decisions long: the short candidates perturb its first H.
        # All are rolled out from x at once, the long ones further, and the one of the
        # highest predicted return is chosen: where every step costs, a longer rollout
        # sums more cost, so a long candidate wins only by a reward it reaches beyond
        # the short ones' horizon or by costing less on the way.
        na, hold, m = self.n_actions, self.hold, self.mix_hold
        L = self._long_candidates(K)
        W, HL = K - L, H * m
        if warm is None:
            short = rng.uniform(self._alo, self._ahi, (W, H, na))
            long = np.repeat(rng.uniform(self._alo, self._ahi, (L, H, na)), m, 1)
        else:
            sd = (self._ahi - self._alo) / 2
            if self.noise_beta == 0:
                E = rng.standard_normal((W, H, na))
            else:
                E = coloured_noise(rng, self.noise_beta, H, W * na).reshape(H, W, na)
                E = E.transpose(1, 0, 2)
            short = np.clip(warm[:H] + sd * E, self._alo, self._ahi)
            if W:
                short[0] = warm[:H]
            if self.mix_beta == 0:
                E = rng.standard_normal((L, H, na))
            else:
                E = coloured_noise(rng, self.mix_beta, H, L * na).reshape(H, L, na)
                E = E.transpose(1, 0, 2)
            long = np.clip(warm + sd * np.repeat(E, m, 1), self._alo, self._ahi)
            long[0] = warm
        # The short candidates padded to the long ones' length (their padding unread).
        pad = np.repeat(short[:, -1:], HL - H, 1)
        A = np.concatenate([np.concatenate([short, pad], 1), long], 0)
        ret = self._returns(x, A, HL * hold, short=W, short_steps=H * hold)
        i = int(np.argmax(ret))
        if i < W and warm is not None:
            # A short winner refines the near part of the warm sequence, its far part kept.
            best = np.concatenate([A[i, :H], warm[H:]])
        else:
            best = A[i]
        # A long winner's first decision is held as its rollout held it (mix_hold of the
        # planner's decisions), a short one's for one decision.
        d = m if i >= W else 1
        return np.concatenate([best[d:], np.repeat(best[-1:], d, 0)]), best[0], d

    def _noise(self, rng: np.random.Generator, ep: _Episode) -> np.ndarray:
        # The next value of the episode's coloured exploration noise (unit variance).
        if ep.noise is None or ep.at == len(ep.noise) * ep.repeat:
            ep.noise = coloured_noise(rng, ep.beta, NOISE_STRETCH, self.n_actions)
            ep.at = 0
        ep.at += 1
        return ep.noise[(ep.at - 1) // ep.repeat]

    def _decide(self, x: np.ndarray, rng: np.random.Generator, ep: _Episode,
                explore: bool) -> np.ndarray:
        half = (self._ahi - self._alo) / 2
        if self.model is None:
            if ep.beta == 0 and ep.repeat == 1:
                return rng.uniform(self._alo, self._ahi)
            return np.clip(self._alo + half + half * self._noise(rng, ep),
                           self._alo, self._ahi)
        ep.warm, a, ep.decisions = self._plan(x, rng, ep.warm, train=explore)
        if explore and self.noise > 0:
            e = rng.standard_normal(a.shape) if ep.beta == 0 and ep.repeat == 1 else \
                self._noise(rng, ep)
            a = a + self.noise * half * e
        return np.clip(a, self._alo, self._ahi)

    def _act(self, x: np.ndarray, rng: np.random.Generator, ep: _Episode,
             explore: bool) -> np.ndarray:
        # A decision every hold steps of the episode, its action held in between.
        if ep.left == 0:
            ep.decisions = 1
            ep.held = self._decide(x, rng, ep, explore)
            ep.left = self.hold * ep.decisions
        ep.left -= 1
        return ep.held

    def _test_episodes(self, env: Any, act: Any, episodes: int, seed: int,
                       max_episode_steps: int) -> np.ndarray:
        if self.model is None:
            raise RuntimeError("the planner has no model yet: train it for at least "
                               f"random_steps = {self.random_steps} steps first")
        rng = np.random.default_rng(np.random.SeedSequence(_check.seed(seed),
                                                           spawn_key=(2,)))
        state = {"episode": _Episode()}

        def policy(o):
            a = self._act(_obs(o), rng, state["episode"], explore=False)
            return _action(a, act)

        def start():
            state["episode"] = _Episode()

        return _episodes(env, episodes, seed, max_episode_steps, policy, start)
