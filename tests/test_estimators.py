# SPDX-License-Identifier: MIT
"""The scikit-learn estimator: scikit-learn's own checks, clone/get_params, determinism,
and learning a 1-D map from rewards (R^2 measured over seeds 0-2: 0.995-0.997; 0.955-0.971
with roulette explore steps)."""
import warnings

import numpy as np
import pytest

sklearn = pytest.importorskip("sklearn")
from sklearn.base import clone  # noqa: E402
from sklearn.exceptions import SkipTestWarning  # noqa: E402
from sklearn.utils.estimator_checks import check_estimator  # noqa: E402
from xcsrr.estimators import XCSRRRegressor  # noqa: E402


def _assert_passes_estimator_checks(estimator):
    with warnings.catch_warnings():
        # Checks that need what is not installed (pandas, array-API) say so by a warning.
        warnings.simplefilter("ignore", SkipTestWarning)
        results = check_estimator(estimator, on_fail=None)
    failed = [(r["check_name"], repr(r["exception"])[:200]) for r in results
              if r["status"] == "failed"]
    assert not failed
    assert sum(r["status"] == "passed" for r in results) >= 45


def test_passes_scikit_learns_estimator_checks():
    _assert_passes_estimator_checks(XCSRRRegressor(n_steps=2000, N=200, random_state=0))


def _sine(n, seed):
    rng = np.random.default_rng(seed)
    X = rng.uniform(size=(n, 1))
    return X, 0.5 + 0.4 * np.sin(2 * np.pi * X[:, 0])


@pytest.mark.parametrize("mode", ["supervised", "reward"])
def test_learns_a_sine(mode):
    X, y = _sine(500, 0)
    Xt, yt = _sine(300, 1)
    model = XCSRRRegressor(mode=mode, random_state=0).fit(X, y)
    assert model.score(Xt, yt) > 0.99          # a constant predictor scores <= 0
    assert model.predict(Xt).shape == (300,)


def test_clone_params_and_determinism():
    X, y = _sine(200, 2)
    m = XCSRRRegressor(n_steps=3000, N=300, random_state=5, params={"beta": 0.2})
    assert m.get_params() == {"n_steps": 3000, "N": 300, "mode": "supervised",
                              "validation_fraction": "auto", "params": {"beta": 0.2},
                              "random_state": 5}
    a = m.fit(X, y).predict(X[:20])
    b = clone(m).fit(X, y).predict(X[:20])
    assert np.array_equal(a, b)
    assert m.agent_.params.beta == 0.2 and m.agent_.params.N == 300
    m.set_params(n_steps=0)
    with pytest.raises(ValueError, match="n_steps must be a positive integer"):
        m.fit(X, y)


def test_multi_output_and_partial_fit():
    rng = np.random.default_rng(3)
    X = rng.uniform(size=(300, 2))
    Y = np.stack([X[:, 0], 1.0 - X[:, 1]], axis=1)
    m = XCSRRRegressor(n_steps=2000, N=300, validation_fraction=0.2,
                       random_state=1).fit(X, Y)
    assert m.predict(X).shape == (300, 2)
    before = m.agent_.time
    m.partial_fit(X, Y)
    # n_steps trials, then each held-out row (a fifth of 300, drawn) learnt once.
    assert before + 2000 + 30 <= m.agent_.time <= before + 2000 + 90
    m.set_params(validation_fraction=0.0)
    before = m.agent_.time
    m.partial_fit(X, Y)
    assert m.agent_.time == before + 2000
    with pytest.raises(ValueError, match="outputs"):
        m.partial_fit(X, Y[:, :1])


def test_classifier_passes_scikit_learns_estimator_checks():
    from xcsrr.estimators import XCSRRClassifier

    _assert_passes_estimator_checks(XCSRRClassifier(n_steps=2000, N=200, random_state=0))


def test_classifier_learns_the_real_6_multiplexer():
    # Supervised trials on the class (measured at the defaults, 40k trials with a fifth of
    # the rows held out: test accuracy 0.990-0.995 on seeds 0-2, 0.9925 on seed 0; 20k
    # trials, every trial both, 0.993-0.9945; a constant scores about 0.5).
    from xcsrr import problems
    from xcsrr.estimators import XCSRRClassifier

    rng = np.random.default_rng(0)
    X = rng.uniform(size=(7000, 6))
    y = np.array([problems.mux6(x) for x in X])
    m = XCSRRClassifier(random_state=0).fit(X[:5000], y[:5000])
    assert m.score(X[5000:], y[5000:]) > 0.98
    p = m.predict_proba(X[5000:5010])
    assert p.shape == (10, 2) and np.allclose(p.sum(axis=1), 1.0)
    assert set(m.classes_) == {0, 1}


def test_classifier_held_out_rows_only_measure_then_learn_once(monkeypatch):
    # The split reaches the agent: one pass of n_steps trials with the drawn rows held out
    # (they only measure the rules, the others only train them: tests/test_supervised.py),
    # then every held-out row learnt once, and nothing else.
    import xcsrr.estimators as est

    calls = []

    class Spy(est.XCSRR):
        def fit(self, X, Y, order=None, held=None):
            calls.append((np.asarray(order).copy(), None if held is None else held.copy()))
            return super().fit(X, Y, order, held=held)

    monkeypatch.setattr(est, "XCSRR", Spy)
    rng = np.random.default_rng(4)
    X = rng.uniform(size=(400, 3))
    y = (X[:, 0] > 0.5).astype(int)
    m = est.XCSRRClassifier(n_steps=3000, N=200, validation_fraction=0.25,
                            random_state=0).fit(X, y)
    assert len(calls) == 2
    (order, held), (final, none) = calls
    assert len(order) == 3000 and held.shape == (400,) and held.dtype == bool
    assert 0.18 < held.mean() < 0.32                        # a quarter drawn
    assert np.array_equal(final, np.flatnonzero(held)) and none is None
    assert m.agent_.time == 3000 + held.sum()
    calls.clear()
    est.XCSRRClassifier(n_steps=3000, N=200, validation_fraction=0.0, random_state=0).fit(X, y)
    assert len(calls) == 1 and calls[0][1] is None and len(calls[0][0]) == 3000


@pytest.mark.parametrize("bad", [-0.1, 1.0, "0.2", "Auto", True, float("nan")])
def test_classifier_validation_fraction_is_checked(bad):
    from xcsrr.estimators import XCSRRClassifier

    X = np.linspace(0, 1, 40)[:, None]
    y = (X[:, 0] > 0.5).astype(int)
    m = XCSRRClassifier(validation_fraction=bad)
    with pytest.raises(ValueError, match="validation_fraction must be 'auto' or a number in"):
        m.fit(X, y)
    assert not hasattr(m, "agent_")



def test_a_fit_that_raises_leaves_the_fitted_estimator_as_it_was():
    # validate_data sets n_features_in_ before the later checks: a refit on 3 inputs that
    # failed on its params (or a classifier's on a continuous target) left n_features_in_
    # 3 beside the old agent of 2 inputs, and predict refused the old data.
    from xcsrr.estimators import XCSRRClassifier

    rng = np.random.default_rng(0)
    X, X3 = rng.uniform(size=(60, 2)), rng.uniform(size=(60, 3))
    y = X[:, 0] + X[:, 1]
    for est, target, bad in [
            (XCSRRRegressor(n_steps=300, N=100, random_state=0), y, [
                ({"params": {"bogus": 1}}, X3, y, "unknown parameter 'bogus'"),
                ({"params": {"explore_thin": 9.0}}, X3, y, "explore_thin"),
                ({"validation_fraction": "Auto"}, X3, y, "validation_fraction")]),
            (XCSRRClassifier(n_steps=300, N=100, random_state=0), y > 1, [
                ({}, X3, y, "Unknown label type"),
                ({"params": {"test_support_prior": -1.0}}, X3, y > 1, "test_support_prior")])]:
        est.fit(X, target)
        before = (dict(vars(est)), est.agent_.to_bytes(), est.predict(X))
        for settings, Xb, yb, message in bad:
            est.set_params(**settings)
            with pytest.raises(ValueError, match=message):
                est.fit(Xb, yb)
            est.set_params(params=None, validation_fraction="auto")
            assert vars(est).keys() == before[0].keys() and est.n_features_in_ == 2
            assert all(vars(est)[k] is v for k, v in before[0].items())
            assert est.agent_.to_bytes() == before[1]
            np.testing.assert_array_equal(est.predict(X), before[2])
    # partial_fit: 3 inputs refused, the agent and its share as they were
    m = XCSRRRegressor(n_steps=300, N=100, validation_fraction=0.2, random_state=0).fit(X, y)
    saved = m.agent_.to_bytes()
    m.set_params(validation_fraction=0.5)
    with pytest.raises(ValueError, match="features"):
        m.partial_fit(X3, y)
    assert m.validation_fraction_ == 0.2 and m.agent_.to_bytes() == saved


def test_regressor_refuses_a_target_that_is_not_numbers():
    # Strings and bools passed scikit-learn's validation (it converts object targets only)
    # and failed in the bounds: "ufunc 'minimum' did not contain a loop", "numpy boolean
    # subtract ... is not supported".
    X = np.linspace(0, 1, 30)[:, None]
    m = XCSRRRegressor(n_steps=100, N=50, random_state=0).fit(X, X[:, 0])
    saved = m.agent_.to_bytes()
    for y, message in [(np.array(["1.5"] * 30), "got dtype <U3"),
                       (X[:, 0] > 0.5, "got dtype bool: pass y.astype.float. for 0/1")]:
        with pytest.raises(ValueError, match="y must hold numbers"):
            XCSRRRegressor(n_steps=100).fit(X, y)
        with pytest.raises(ValueError, match=message):
            m.partial_fit(X, y)
    assert m.agent_.to_bytes() == saved
    ints = XCSRRRegressor(n_steps=100, N=50, random_state=0).fit(X, np.arange(30) % 3)
    floats = XCSRRRegressor(n_steps=100, N=50, random_state=0).fit(X, np.arange(30.0) % 3)
    np.testing.assert_array_equal(ints.predict(X), floats.predict(X))


def test_validation_fraction_is_the_share_of_the_last_fit_in_either_mode():
    # A refit from rewards kept the supervised fit's share (0.5) though it held none out.
    X = np.linspace(0, 1, 30)[:, None]
    m = XCSRRRegressor(n_steps=100, N=50, validation_fraction=0.5, random_state=0)
    assert m.fit(X, X[:, 0]).validation_fraction_ == 0.5
    assert m.set_params(mode="reward").fit(X, X[:, 0]).validation_fraction_ == 0.0
    assert m.partial_fit(X, X[:, 0]).validation_fraction_ == 0.0
    assert m.set_params(mode="supervised").fit(X, X[:, 0]).validation_fraction_ == 0.5

def test_held_out_errors_keep_the_classifier_from_fitting_noisy_labels():
    # make_classification with a fifth of the labels drawn at random, 560 rows to train:
    # XCSF's in-sample errors (validation_fraction=0) let narrow rules memorise the wrong
    # labels. Measured (random_state 0): test 0.8125 against 0.675, training 0.834
    # against 0.964 (random_state 1-2: 0.767-0.800 against 0.713-0.721; gradient boosting
    # about 0.80 on such data, bench/bench_classification.py).
    from sklearn.datasets import make_classification
    from sklearn.model_selection import train_test_split
    from xcsrr.estimators import XCSRRClassifier

    X, y = make_classification(800, 10, n_informative=4, flip_y=0.2, random_state=1)
    Xtr, Xte, ytr, yte = train_test_split(X, y, test_size=0.3, stratify=y, random_state=1)
    held = XCSRRClassifier(random_state=0).fit(Xtr, ytr)
    plain = XCSRRClassifier(random_state=0, validation_fraction=0.0).fit(Xtr, ytr)
    assert held.score(Xte, yte) > 0.78
    assert plain.score(Xte, yte) < 0.72
    assert plain.score(Xtr, ytr) > 0.93 and held.score(Xtr, ytr) < 0.9


def test_noise_share_is_the_delta_tests_share_of_the_variance():
    # Half the mean squared difference between the targets of each row and of its nearest
    # neighbour, over the targets' variance: hand-computed on four rows; about 0 for a
    # smooth map sampled densely, about 1 for targets independent of the inputs.
    from xcsrr.estimators import noise_share

    X = np.array([[0.0], [0.1], [0.5], [1.0]])          # neighbours: 1, 0, 1, 2
    y = np.array([0.0, 1.0, 0.0, 1.0])
    diffs = np.array([1.0, 1.0, 1.0, 1.0])               # (y_i - y_nn(i))^2
    assert noise_share(X, y) == pytest.approx(diffs.mean() / (2 * y.var()))   # 2.0
    rng = np.random.default_rng(0)
    X = rng.uniform(size=(3000, 2))
    smooth = np.sin(3 * X[:, 0]) * np.cos(2 * X[:, 1])
    assert noise_share(X, smooth) < 0.005                 # measured 0.0009
    assert 0.9 < noise_share(X, rng.normal(size=3000)) < 1.1
    # A duplicated row is its copy's nearest neighbour, not its own; scale-free in X and y;
    # 0 for a constant target or a single row.
    Xd = np.repeat(np.array([[0.0], [1.0]]), 2, axis=0)
    assert noise_share(Xd, np.array([0.0, 1.0, 0.0, 1.0])) == pytest.approx(2.0)  # not 0
    noisy = smooth + 0.3 * rng.normal(size=3000)
    assert noise_share(1e3 * X - 5, 7 * noisy) == pytest.approx(noise_share(X, noisy))
    assert noise_share(X, np.ones(3000)) == 0.0 and noise_share(X[:1], smooth[:1]) == 0.0



def test_noise_share_refuses_what_is_not_its_data():
    # Y of another length was silently reshaped (10 targets on 5 rows: a share of 1.55),
    # NaN or inf gave nan, a range beyond float64 a share of 0, no rows a reshape error.
    from xcsrr.estimators import noise_share

    X, y = np.linspace(0, 1, 5)[:, None], np.arange(5.0)
    for Xb, yb, error, message in [
            (X, np.arange(10.0), ValueError, r"Y must be \(n,\) or \(n, k >= 1\) for the 5 rows"),
            (X, np.arange(4.0), ValueError, "for the 5 rows of X, got shape"),
            (X, np.zeros((5, 2, 2)), ValueError, "Y must be"),
            (X, np.zeros((5, 0)), ValueError, "Y must be"),
            (np.arange(5.0), y, ValueError, "X must be a 2-D array"),
            (np.zeros((5, 0)), y, ValueError, "X must be a 2-D array"),
            (X, np.where(y > 2, np.nan, y), ValueError, "Y must hold finite values"),
            (np.where(X > 0.5, np.inf, X), y, ValueError, "X must hold finite values"),
            (np.array([[-1e308], [0.0], [1e308]]), y[:3], ValueError, "range of X's values"),
            (X, np.array([-1e308, 0, 1e308, 0, 0]), ValueError, "range of Y's values"),
            ([["a"]] * 5, y, TypeError, "X must be a numeric array"),
            (X, X[:, 0] > 0.5, TypeError, "Y must be a numeric array")]:
        with pytest.raises(error, match=message):
            noise_share(Xb, yb)
    assert noise_share(np.zeros((0, 2)), np.zeros(0)) == 0.0   # fewer than 2 rows
    assert noise_share(X, y) == noise_share(X.tolist(), y[:, None])


def test_noise_share_of_tied_neighbours_does_not_depend_on_blas():
    # iris (bench/bench_classification.py's split, seed 0): rows at equal distances.
    # scikit-learn searches by brute force through BLAS beyond 15 inputs, and its
    # rounding chose other neighbours among the tied ones once 20 constant columns were
    # added (0.0857 for 0.1000, and so no row held out); constant columns add exact zeros
    # to a k-d tree's sums.
    from sklearn.datasets import load_iris
    from sklearn.model_selection import train_test_split
    from xcsrr.estimators import noise_share

    X, y = load_iris(return_X_y=True)
    Xtr, _, ytr, _ = train_test_split(X, y, test_size=0.3, stratify=y, random_state=0)
    Y = np.eye(3)[ytr]
    share = noise_share(Xtr, Y)
    assert share == pytest.approx(0.1, abs=1e-12)  # 7 of the 105 rows' neighbours differ
    for pad in (12, 20, 60):
        for Xp in (np.hstack([Xtr, np.zeros((len(Xtr), pad))]),
                   np.hstack([np.full((len(Xtr), pad), 3.0), Xtr])):
            assert noise_share(Xp, Y) == share

def test_auto_holds_rows_out_only_where_the_data_carry_noise():
    # validation_fraction="auto" (the default): a fifth held out where noise_share >= 0.1,
    # none on a smooth map sampled densely (its trials both learn and measure: n_steps
    # trials, no final pass); the same bytes as the explicit share.
    from sklearn.datasets import make_friedman1
    from xcsrr.estimators import XCSRRClassifier

    rng = np.random.default_rng(1)
    X = rng.uniform(-1, 1, size=(2000, 2))
    y = np.sin(3 * X[:, 0]) * np.cos(2 * X[:, 1])
    m = XCSRRRegressor(n_steps=1500, N=300, random_state=0).fit(X, y)      # share 0.0024
    assert m.validation_fraction_ == 0.0 and m.agent_.time == 1500
    Xn, yn = make_friedman1(500, n_features=10, noise=1.0, random_state=0)   # share 0.30
    m = XCSRRRegressor(n_steps=1500, N=300, random_state=0).fit(Xn, yn)
    assert m.validation_fraction_ == 0.2 and 1500 + 70 <= m.agent_.time <= 1500 + 130
    fixed = XCSRRRegressor(n_steps=1500, N=300, validation_fraction=0.2, random_state=0)
    assert np.array_equal(fixed.fit(Xn, yn).predict(Xn[:50]), m.predict(Xn[:50]))
    # The classifier's one-hot code: labels of a clean threshold (share 0.016) against
    # labels drawn at random (about 1).
    c = XCSRRClassifier(n_steps=1500, N=300, random_state=0)
    assert c.fit(X, X[:, 0] > 0).validation_fraction_ == 0.0
    assert c.fit(X, rng.integers(0, 2, size=2000)).validation_fraction_ == 0.2



def test_auto_decides_a_share_of_exactly_the_threshold_the_same_in_any_rounding():
    # 36 rows whose neighbour is the row before (the first row's the second), 6 labels 1
    # then 30 labels 0: one neighbour of another label, a share of 36 / (2 * 6 * 30) = 0.1
    # exactly. float64 gave 0.09999999999999999 for the 1-D target and its complement and
    # 0.10000000000000005 for the one-hot code of the same rows: the regressor held no
    # row out, the classifier a fifth. A tie counts as at the threshold in every form.
    from xcsrr.estimators import XCSRRClassifier, noise_share

    X = (np.arange(36.0) ** 2)[:, None]
    y = np.r_[np.ones(6), np.zeros(30)]
    for target in (y, 1 - y, np.stack([y, 1 - y], 1)):
        assert noise_share(X, target) == pytest.approx(0.1, abs=1e-15)
        m = XCSRRRegressor(n_steps=50, N=50, random_state=0).fit(X, target)
        assert m.validation_fraction_ == 0.2
    c = XCSRRClassifier(n_steps=50, N=50, random_state=0).fit(X, y.astype(int))
    assert c.validation_fraction_ == 0.2
    # 7 labels 1: 36 / (2 * 7 * 29) = 0.0887, below by far more than a rounding
    y2 = np.r_[np.ones(7), np.zeros(29)]
    assert XCSRRRegressor(n_steps=50, N=50, random_state=0).fit(
        X, y2).validation_fraction_ == 0.0

def test_bench_classification_runs_and_reads_its_settings():
    # bench/bench_classification.py on the library's public names: its settings parser
    # splits the classifier's own parameters from Params names, and one small run scores.
    import importlib.util
    import pathlib

    path = pathlib.Path(__file__).resolve().parents[1] / "bench" / "bench_classification.py"
    spec = importlib.util.spec_from_file_location("bench_classification", path)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    assert bench.xcsrr_settings(["n_steps=500", "validation_fraction=0.3", "beta=0.2"]) == \
        {"n_steps": 500, "validation_fraction": 0.3, "params": {"beta": 0.2}}
    with pytest.raises(SystemExit, match="name=value"):
        bench.xcsrr_settings(["n_steps"])
    # The noise shares 'auto' reads (measured: 0.636 with a tenth of the labels wrong, 0.000
    # on the few clean rows of seed 3).
    assert bench.noise_share_of("mux6_noisy", 0) > 0.5 > 0.05 > bench.noise_share_of("small", 3)
    out = bench.run("moons", 0, {"n_steps": 2000, "N": 200}, ["xcsrr", "logistic"])
    # Measured: xcsrr 0.844 (2000 trials), logistic regression 0.850 (a constant 0.5).
    assert out["xcsrr"]["accuracy"] > 0.8 and out["logistic"]["accuracy"] > 0.8
    assert out["xcsrr"]["cpu_s"] > 0.0
