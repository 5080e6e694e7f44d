# SPDX-License-Identifier: MIT
"""scikit-learn estimators on the learner (needs scikit-learn).

``XCSRRRegressor`` learns a real-valued (vector) output. By default (``mode="supervised"``)
each training step draws a sample (x, y) and runs one supervised trial (``XCSRR.fit``,
XCSF's function approximation): every matching rule learns y with its linear action, and
``predict`` is the fitness-weighted mean of the matching rules' actions
(``XCSRR.estimate``). ``mode="reward"`` learns from rewards instead, as an agent would:
the agent acts ``a = act(x)`` and is rewarded ``10 (1 - mean_k |a_k - y_k| / range_k)``
(single-step credit), ``range_k`` the span of target k in the training data, and
``predict`` is the exploit action. Inputs and targets are scaled from the training data's
range (with 5% room). Supervised trials hold a fifth of the rows out for the rules' errors
where the data carry noise (``validation_fraction="auto"``, ``noise_share``). It follows
scikit-learn's conventions (``get_params``/``set_params``/``clone``, ``fit`` returns self,
``n_features_in_``, ``random_state``) and passes ``check_estimator``.
"""

from __future__ import annotations

from typing import Any, Dict, Optional

import numpy as np

try:
    from sklearn.base import BaseEstimator, ClassifierMixin, RegressorMixin
    from sklearn.utils import check_random_state
    from sklearn.utils.multiclass import check_classification_targets
    from sklearn.utils.validation import check_is_fitted, validate_data
except ImportError as exc:  # pragma: no cover - exercised without scikit-learn
    raise ImportError("xcsrr.estimators needs scikit-learn: pip install scikit-learn") from exc

from . import _check
from .agent import XCSRR
from .params import Params

#: The supervised formulation's parameters under the user's ``params`` (docs/algorithm.md,
#: "Supervised trials"; chosen on selection seeds of Friedman #1 with 10 and 15 inputs and
#: of the 2-D sin-cos map): cover only an empty match set (XCSF), no don't-care intervals,
#: GA children absorbed by identical rules only, and a more frequent GA (every 25 trials of
#: a niche, XCSF's theta_ea) with smaller tournaments and a higher mutation rate, the
#: pressure that narrows the relevant inputs and leaves the irrelevant ones wide; and
#: the fixed mutation step (m_adapt 0: self-adaptive steps cost these maps a little); and
#: the covering by volume, r0 0.2 (covering an empty match set only, it never meets the
#: covering challenge the shifted covering answers, and its narrower rules fit better:
#: the real 11-multiplexer's classifier 0.941 against 0.863 shifted, r0 0.1).
SUPERVISED_PARAMS: Dict[str, Any] = {"theta_mna": 1, "p_hash": 0.0, "absorb_radius": 0.0,
                                     "theta_ga": 25.0, "tau": 0.2, "mu": 0.05, "m_adapt": 0.0,
                                     "cover_spread": "volume", "r0": 0.2}
MODES = ("supervised", "reward")


def _bounds(a: np.ndarray) -> np.ndarray:
    lo, hi = a.min(axis=0), a.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    # A little room beyond the training data, and a unit span for a constant column.
    return np.stack([lo - 0.05 * span, np.where(hi > lo, hi, lo + 1.0) + 0.05 * span], axis=1)


def _span(a: np.ndarray) -> np.ndarray:
    # Each column's range, 1 for a constant column.
    r = np.ptp(a, axis=0)
    return np.where(r > 0, r, 1.0)


def _numeric_target(y: np.ndarray) -> np.ndarray:
    # validate_data converts an object target only: strings and bools reached the bounds.
    if y.dtype.kind not in "iuf":
        raise ValueError(f"y must hold numbers (integers or floats), got dtype {y.dtype}"
                         + (": pass y.astype(float) for 0/1 targets" if y.dtype.kind == "b"
                            else ""))
    return y.astype(np.float64, copy=False)


def _check_budget(est: Any) -> None:
    # The settings both estimators share: n_steps and params.
    if not isinstance(est.n_steps, (int, np.integer)) or isinstance(est.n_steps, bool) \
            or est.n_steps < 1:
        raise ValueError(f"n_steps must be a positive integer, got {est.n_steps!r}")
    if est.params is not None and not isinstance(est.params, dict):
        raise TypeError("params must be a dict of xcsrr.Params values")


def _unchanged_on_error(est: Any, fit: Any) -> Any:
    # A fit that raises leaves the estimator's attributes as they were (validate_data
    # sets n_features_in_ before the checks after it, a new agent_ replaces the old).
    saved = dict(vars(est))
    try:
        return fit()
    except BaseException:
        vars(est).clear()
        vars(est).update(saved)
        raise


def _check_validation_fraction(vf: Any) -> None:
    if isinstance(vf, str) and vf == "auto":
        return
    if isinstance(vf, bool) or not isinstance(vf, (int, float, np.integer, np.floating)) \
            or not 0.0 <= float(vf) < 1.0:
        raise ValueError(
            f"validation_fraction must be 'auto' or a number in [0, 1), got {vf!r}")


#: ``validation_fraction="auto"``: ``AUTO_SHARE`` of the rows held out where the data's
#: noise share (``noise_share``) is at least ``AUTO_NOISE``, none below it (every trial
#: both: a few held-out rows would be the only ones to measure the rules' errors;
#: docs/algorithm.md, "Held-out errors"; chosen on the selection sets).
AUTO_SHARE = 0.2
AUTO_NOISE = 0.1
#: A share within ``AUTO_TIE`` of ``AUTO_NOISE`` counts as at it: shares are ratios of
#: counts (iris': 7 / 70 exactly, 0.10000000000000016 in float64), and the order of a sum
#: rounds such a tie to either side.
AUTO_TIE = 1e-9
_NOISE_QUERIES = 2000  # rows whose nearest neighbour is looked up, at most


def noise_share(X: np.ndarray, Y: np.ndarray) -> float:
    """The share of the targets' variance that the inputs do not explain at the data's own
    resolution: the delta test's noise estimate (half the mean squared difference between
    the targets of each row and of its nearest neighbour, inputs scaled to their range)
    over the targets' variance, targets scaled to their range. About 0 for a smooth map
    sampled densely, about 1 for targets independent of the inputs; the leave-one-out
    error of a nearest-neighbour memoriser, so a measure of how much fitting the rows
    themselves would be fitting noise. At most ``_NOISE_QUERIES`` rows (evenly spaced)
    are looked up; 0 for fewer than 2 rows or a constant target. ``X`` is (n, d), ``Y``
    (n,) or (n, k), both finite numbers; anything else raises ValueError or TypeError."""
    from sklearn.neighbors import NearestNeighbors

    X, Y = _check.numeric_array(X, "X"), _check.numeric_array(Y, "Y")
    if X.ndim != 2 or X.shape[1] < 1:
        raise ValueError(f"X must be a 2-D array (n rows, d >= 1 inputs), got shape {X.shape}")
    if Y.ndim not in (1, 2) or len(Y) != len(X) or (Y.ndim == 2 and Y.shape[1] < 1):
        raise ValueError(f"Y must be (n,) or (n, k >= 1) for the {len(X)} rows of X, got "
                         f"shape {Y.shape}")
    for a, name in ((X, "X"), (Y, "Y")):
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name} must hold finite values (no NaN or inf)")
        with np.errstate(over="ignore"):
            if len(a) and not np.all(np.isfinite(np.ptp(a, axis=0))):
                raise ValueError(f"the range of {name}'s values overflows float64")
    if len(X) < 2:
        return 0.0
    Y = Y.reshape(len(X), -1)
    Y = Y / _span(Y)
    var = float(np.sum(Y.var(axis=0)))
    if var <= 0.0:
        return 0.0
    Z = (X - X.min(axis=0)) / _span(X)
    q = np.unique(np.linspace(0, len(X) - 1, min(len(X), _NOISE_QUERIES)).astype(int))
    # A k-d tree at any dimension: its sums of squares run in a fixed order, where the
    # brute-force search scikit-learn picks beyond 15 inputs goes through BLAS, whose
    # rounding decides between neighbours at equal distances (iris, with 20 constant
    # columns added: 0.086 for 0.100).
    nbrs = NearestNeighbors(n_neighbors=2, algorithm="kd_tree").fit(Z)
    idx = nbrs.kneighbors(Z[q], return_distance=False)
    nn = np.where(idx[:, 0] == q, idx[:, 1], idx[:, 0])  # a duplicate row may come first
    return float(np.mean(np.sum((Y[q] - Y[nn]) ** 2, axis=1)) / (2.0 * var))


def _resolve_validation_fraction(vf: Any, X: np.ndarray, Y: np.ndarray) -> float:
    if isinstance(vf, str):  # "auto"
        return AUTO_SHARE if noise_share(X, Y) >= AUTO_NOISE - AUTO_TIE else 0.0
    return float(vf)


def _supervised_trials(agent: XCSRR, X: np.ndarray, Y: np.ndarray, n_steps: int,
                       validation_fraction: float, rng: np.random.RandomState) -> None:
    # n_steps trials on rows drawn uniformly. A share of the rows held out: the rules'
    # errors (and so fitness, the GA and deletion) are measured on rows they never learnt,
    # then the held-out rows are learnt once each at the end (docs/algorithm.md,
    # "Held-out errors"). No row held out (or every row): every trial both learns and
    # measures, XCSF's.
    order = rng.randint(0, X.shape[0], size=int(n_steps))
    held = rng.random_sample(X.shape[0]) < validation_fraction
    if not held.any() or held.all():
        agent.fit(X, Y, order)
        return
    agent.fit(X, Y, order, held=held)
    agent.fit(X, Y, np.flatnonzero(held))


class XCSRRRegressor(RegressorMixin, BaseEstimator):
    """An XCSRR agent trained by supervised trials (default) or by rewards.

    Parameters
    ----------
    n_steps : int
        Training steps of ``fit`` (each one draw of a training sample and one supervised
        trial, or one act and one reward); ``partial_fit`` runs ``n_steps`` more on the
        data it is given.
    N : int
        Population bound (micro-classifiers).
    mode : {"supervised", "reward"}
        ``"supervised"``: ``XCSRR.fit`` on the targets, with ``SUPERVISED_PARAMS`` under
        ``params``; ``"reward"``: rewards ``10 (1 - mean |a - y| / range)`` with
        ``Params()`` under ``params``.
    validation_fraction : "auto" or float in [0, 1)
        Supervised mode: the share of the rows (drawn at random) held out while training:
        the rules' errors, and so their fitness, are measured on the held-out rows only
        and their actions learnt on the others, so that a rule that memorises noise is
        not judged accurate; the held-out rows are learnt once each at the end. 0: every
        trial both learns and measures (XCSF's). ``"auto"``: a fifth (``AUTO_SHARE``)
        where the data's ``noise_share`` (the delta test's share of the targets' variance
        that nearest neighbours do not explain) is at least ``AUTO_NOISE`` (0.1, within
        ``AUTO_TIE``), else 0;
        ``validation_fraction_`` holds the share used (0.0 in reward mode).
    params : dict, optional
        Further ``xcsrr.Params`` values (names as in ``Params.names()``).
    random_state : int, RandomState or None
        Seeds the agent and the order of the samples.
    """

    def __init__(self, n_steps: int = 40000, N: int = 1000, mode: str = "supervised",
                 validation_fraction: Any = "auto",
                 params: Optional[Dict[str, Any]] = None, random_state: Any = None):
        self.n_steps = n_steps
        self.N = N
        self.mode = mode
        self.validation_fraction = validation_fraction
        self.params = params
        self.random_state = random_state

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        # Learning from rewards on a small budget: no promise of R^2 > 0.5 on the generic
        # checks' data (supervised trials keep it).
        tags.regressor_tags.poor_score = self.mode != "supervised"
        tags.target_tags.multi_output = True
        return tags

    def _train(self, X: np.ndarray, Y: np.ndarray, rng: np.random.RandomState) -> None:
        if self.mode_ == "supervised":
            self.validation_fraction_ = _resolve_validation_fraction(
                self.validation_fraction, X, Y)
            _supervised_trials(self.agent_, X, Y, self.n_steps, self.validation_fraction_, rng)
            return
        self.validation_fraction_ = 0.0  # rewards: no row held out
        scale = 10.0 / (self.agent_.action_bounds[:, 1] - self.agent_.action_bounds[:, 0])
        act, reward = self.agent_.act, self.agent_.reward
        for i in rng.randint(0, X.shape[0], size=int(self.n_steps)):
            a = act(X[i])
            reward(10.0 - float(np.mean(np.abs(a - Y[i]) * scale)), done=True)

    def _check_setup(self) -> None:
        _check_budget(self)
        _check_validation_fraction(self.validation_fraction)
        if not isinstance(self.mode, str) or self.mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {self.mode!r}")

    def fit(self, X: Any, y: Any) -> "XCSRRRegressor":
        """Train a fresh agent for ``n_steps`` steps on (X, y); returns self. Bad input
        raises and leaves a fitted estimator as it was."""
        return _unchanged_on_error(self, lambda: self._fit(X, y))

    def _fit(self, X: Any, y: Any) -> "XCSRRRegressor":
        self._check_setup()
        X, y = validate_data(self, X, y, multi_output=True, y_numeric=True, dtype=np.float64)
        y = _numeric_target(y)
        Y = y.reshape(len(y), -1)
        rng = check_random_state(self.random_state)
        base = dict(SUPERVISED_PARAMS) if self.mode == "supervised" else {}
        params = Params(**{**base, **(self.params or {})}).update(N=self.N)
        self.agent_ = XCSRR(_bounds(X), _bounds(Y), params=params,
                            seed=int(rng.randint(0, 2**31 - 1)))
        self.n_outputs_ = Y.shape[1]
        self.mode_ = self.mode
        self._y_1d = y.ndim == 1
        self._train(X, Y, rng)
        return self

    def partial_fit(self, X: Any, y: Any) -> "XCSRRRegressor":
        """``n_steps`` more training steps on (X, y) (a first call fits a new agent); with
        ``validation_fraction="auto"`` the share held out is measured on this (X, y)."""
        if not hasattr(self, "agent_"):
            return self.fit(X, y)
        return _unchanged_on_error(self, lambda: self._partial_fit(X, y))

    def _partial_fit(self, X: Any, y: Any) -> "XCSRRRegressor":
        self._check_setup()
        X, y = validate_data(self, X, y, multi_output=True, y_numeric=True, dtype=np.float64,
                             reset=False)
        y = _numeric_target(y)
        Y = y.reshape(len(y), -1)
        if Y.shape[1] != self.n_outputs_:
            raise ValueError(f"y has {Y.shape[1]} outputs, the fitted agent {self.n_outputs_}")
        self._train(X, Y, check_random_state(self.random_state))
        return self

    def predict(self, X: Any) -> np.ndarray:
        """Exploit actions: (n,) for a 1-D target, (n, n_outputs) otherwise."""
        check_is_fitted(self, "agent_")
        X = validate_data(self, X, reset=False, dtype=np.float64)
        out = self.agent_.estimate(X) if self.mode_ == "supervised" else self.agent_.predict(X)
        return out[:, 0] if self._y_1d else out


class XCSRRClassifier(ClassifierMixin, BaseEstimator):
    """A classifier on supervised trials: the agent learns the one-hot code of each
    sample's class (``XCSRR.fit``, one action per class, ``SUPERVISED_PARAMS`` under
    ``params``), the rules' errors measured on a held-out share of the rows as the
    regressor's; ``predict_proba`` is the estimate clipped to [0, 1] and normalised,
    ``predict`` its most probable class. The defaults (the regressor's: 40k trials, a
    fifth held out where the labels carry noise, N 1000) were chosen on
    bench/bench_classification.py's selection set.

    Parameters
    ----------
    n_steps : int
        Supervised trials of ``fit``, each on a training sample drawn uniformly (then
        each held-out row once).
    N : int
        Population bound (micro-classifiers).
    validation_fraction : "auto" or float in [0, 1)
        The share of the rows (drawn at random) held out while training, as the
        regressor's: the rules' errors, and so their fitness, are measured on the held-out
        rows only and their actions learnt on the others, so that a rule that memorises
        noisy labels is not judged accurate; the held-out rows are learnt once each at the
        end. 0: every trial both learns and measures (XCSF's). ``"auto"``: the regressor's
        rule on the one-hot code (a fifth where ``noise_share`` >= 0.1, else 0);
        ``validation_fraction_`` holds the share used.
    params : dict, optional
        Further ``xcsrr.Params`` values (names as in ``Params.names()``).
    random_state : int, RandomState or None
        Seeds the agent and the order of the samples.
    """

    def __init__(self, n_steps: int = 40000, N: int = 1000, validation_fraction: Any = "auto",
                 params: Optional[Dict[str, Any]] = None, random_state: Any = None):
        self.n_steps = n_steps
        self.N = N
        self.validation_fraction = validation_fraction
        self.params = params
        self.random_state = random_state

    def fit(self, X: Any, y: Any) -> "XCSRRClassifier":
        """Train a fresh agent for ``n_steps`` supervised trials on (X, y); returns self.
        Bad input raises and leaves a fitted estimator as it was."""
        return _unchanged_on_error(self, lambda: self._fit(X, y))

    def _fit(self, X: Any, y: Any) -> "XCSRRClassifier":
        _check_budget(self)
        _check_validation_fraction(self.validation_fraction)
        X, y = validate_data(self, X, y, dtype=np.float64)
        check_classification_targets(y)
        self.classes_, code = np.unique(y, return_inverse=True)
        Y = np.zeros((len(y), len(self.classes_)))
        Y[np.arange(len(y)), code] = 1.0
        rng = check_random_state(self.random_state)
        params = Params(**{**SUPERVISED_PARAMS, **(self.params or {})}).update(N=self.N)
        self.agent_ = XCSRR(_bounds(X), _bounds(Y), params=params,
                            seed=int(rng.randint(0, 2**31 - 1)))
        self.validation_fraction_ = _resolve_validation_fraction(self.validation_fraction, X, Y)
        _supervised_trials(self.agent_, X, Y, self.n_steps, self.validation_fraction_, rng)
        return self

    def predict_proba(self, X: Any) -> np.ndarray:
        """Class probabilities (n, n_classes): the estimate of the one-hot code, clipped
        to [0, 1] and normalised (uniform where every component is 0)."""
        check_is_fitted(self, "agent_")
        X = validate_data(self, X, reset=False, dtype=np.float64)
        p = np.clip(self.agent_.estimate(X), 0.0, 1.0)
        s = p.sum(axis=1, keepdims=True)
        return np.where(s > 0, p / np.where(s > 0, s, 1.0), 1.0 / p.shape[1])

    def predict(self, X: Any) -> np.ndarray:
        """The most probable class of each input."""
        check_is_fitted(self, "agent_")
        return self.classes_[np.argmax(self.predict_proba(X), axis=1)]
