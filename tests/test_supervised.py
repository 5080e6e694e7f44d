# SPDX-License-Identifier: MIT
"""Supervised trials (cpp/xcsrr/supervised.cpp; XCSRR.fit / XCSRR.estimate): the update of
one rule by hand (RLS and NLMS), the estimate as the fitness-weighted mean, saving the gain
matrices, bad input, and learning Friedman #1 and a 2-D map with the regressor's defaults
(bounds from measurements in docs/algorithm.md, "Supervised trials")."""
import numpy as np
import pytest
import xcsrr
from xcsrr.estimators import SUPERVISED_PARAMS, XCSRRRegressor

sklearn = pytest.importorskip("sklearn")
from sklearn.datasets import make_friedman1  # noqa: E402


def _one_rule(update, **kw):
    # One rule over x in [0, 4] (interval [1, 3], so c = 2, h = 1, R = 4), actions in
    # [-10, 10]: action 1 at the centre, slope 0.
    a = xcsrr.XCSRR([[0.0, 4.0]], [[-10.0, 10.0]], seed=1, fit_update=update,
                    theta_mna=1, theta_ga=1e9, **kw)
    a.insert([1.0], [3.0], [1.0], prediction=0.0, error=0.0, fitness=0.5, experience=0.0)
    return a


def test_rls_update_of_one_rule_by_hand():
    a = _one_rule("rls", rls_delta=100.0)
    a.fit([[2.5]], [[3.0]])
    pop = a.population()
    # z = (1, (x - c) / h) = (1, 0.5); P = 100 I; k = P z / (1 + z'P z) = (100, 50) / 126.
    # Prediction before: 1; residual 2; offset += 2 * 100/126; slope += 2 * 50/126 * R / h.
    assert pop["action"][0, 0] == pytest.approx(1.0 + 200.0 / 126.0, rel=1e-12)
    assert pop["slope"][0, 0, 0] == pytest.approx(100.0 / 126.0 * 4.0, rel=1e-12)
    # The error of the action before the update, in action ranges (MAM at exp 1).
    assert pop["error"][0] == pytest.approx(2.0 / 20.0, rel=1e-12)
    assert pop["experience"][0] == 1.0
    # The action at x is now y up to the prior's weight: 1 + 2 * (1 - 1/126).
    assert a.estimate([[2.5]])[0, 0] == pytest.approx(1.0 + 2.0 * 125.0 / 126.0, rel=1e-12)


def test_rls_matches_a_numpy_recursive_least_squares_over_several_trials():
    # The rule's (offset, slope) against theta of RLS on z = (1, (x - c) / h); the rule's
    # slope is theta_1 R / h (R = 4, h = 1).
    a = _one_rule("rls", rls_delta=50.0)
    rng = np.random.default_rng(9)
    xs, ys = rng.uniform(1.0, 3.0, 6), rng.uniform(-3.0, 3.0, 6)
    P, theta = 50.0 * np.eye(2), np.array([1.0, 0.0])
    for x, y in zip(xs, ys):
        a.fit([[x]], [[y]])
        z = np.array([1.0, x - 2.0])
        k = P @ z / (1.0 + z @ P @ z)
        theta = theta + k * (y - z @ theta)
        P = P - np.outer(k, z @ P)
    pop = a.population()
    assert pop["action"][0, 0] == pytest.approx(theta[0], rel=1e-9)
    assert pop["slope"][0, 0, 0] == pytest.approx(theta[1] * 4.0, rel=1e-9)


def test_nlms_update_of_one_rule_by_hand():
    a = _one_rule("nlms", eta=0.5)
    a.fit([[2.5]], [[3.0]])
    pop = a.population()
    # step = eta r / (1 + z.z) = 0.5 * 2 / 1.25; slope += step * z * R / h.
    step = 0.5 * 2.0 / 1.25
    assert pop["action"][0, 0] == pytest.approx(1.0 + step, rel=1e-12)
    assert pop["slope"][0, 0, 0] == pytest.approx(step * 0.5 * 4.0, rel=1e-12)


def test_estimate_is_the_fitness_weighted_mean_of_the_matched_actions():
    a = xcsrr.XCSRR([[0.0, 1.0]], [[0.0, 10.0]], seed=2)
    a.insert([0.0], [1.0], [2.0], fitness=0.3)
    a.insert([0.0], [0.5], [8.0], fitness=0.1)
    assert a.estimate([[0.25]])[0, 0] == pytest.approx((0.3 * 2 + 0.1 * 8) / 0.4)
    assert a.estimate([[0.75]])[0, 0] == pytest.approx(2.0)


def test_covering_gives_the_target_and_only_an_empty_match_set_covers():
    a = xcsrr.XCSRR([[0.0, 1.0]] * 2, [[-5.0, 5.0]], seed=3, **SUPERVISED_PARAMS)
    a.fit([[0.3, 0.7]], [[1.25]])
    pop = a.population()
    assert len(pop["action"]) == 1 and pop["action"][0, 0] == pytest.approx(1.25)
    assert a.estimate([[0.3, 0.7]])[0, 0] == pytest.approx(1.25)


def test_save_and_load_keep_the_gain_matrices():
    rng = np.random.default_rng(4)
    X = rng.uniform(size=(300, 3))
    Y = (X @ [1.0, -2.0, 0.5])[:, None]
    a = xcsrr.XCSRR([[0.0, 1.0]] * 3, [[-2.5, 1.5]], seed=5, N=200, **SUPERVISED_PARAMS)
    a.fit(X, Y)
    b = xcsrr.XCSRR.from_bytes(a.to_bytes())
    assert b.to_bytes() == a.to_bytes()
    a.fit(X, Y)
    b.fit(X, Y)
    assert a.to_bytes() == b.to_bytes()
    np.testing.assert_array_equal(a.estimate(X), b.estimate(X))


def test_a_damaged_gain_section_is_refused():
    a = xcsrr.XCSRR([[0.0, 1.0]], [[0.0, 1.0]], seed=6, N=20, **SUPERVISED_PARAMS)
    a.fit(np.linspace(0, 1, 50)[:, None], np.linspace(0, 1, 50)[:, None])
    raw = a.to_bytes()
    with pytest.raises(ValueError, match="damaged|truncated"):
        xcsrr.XCSRR.from_bytes(raw[:-12])


def test_bad_input_is_refused_and_leaves_the_agent_unchanged():
    a = xcsrr.XCSRR([[0.0, 1.0]] * 2, [[0.0, 1.0]], seed=7)
    a.fit([[0.1, 0.2]], [[0.5]])
    before = a.to_bytes()
    X = np.full((3, 2), 0.5)
    with pytest.raises(ValueError, match="finite"):
        a.fit(X, [[0.1], [np.nan], [0.2]])
    with pytest.raises(ValueError, match="finite"):
        a.fit([[np.inf, 0.0]], [[0.1]])
    with pytest.raises(ValueError, match="shape"):
        a.fit(X, np.zeros((2, 1)))
    with pytest.raises(ValueError, match="shape"):
        a.fit(np.zeros((3, 3)), np.zeros((3, 1)))
    with pytest.raises(ValueError, match="row index"):
        a.fit(X, np.zeros((3, 1)), order=[0, 3])
    with pytest.raises(ValueError, match="row indices"):
        a.fit(X, np.zeros((3, 1)), order=[0.5])
    with pytest.raises(TypeError, match="numeric"):
        a.fit(X, [["a"], ["b"], ["c"]])
    with pytest.raises(ValueError, match="1e100"):
        a.fit(X[:1], [[1e200]])
    with pytest.raises(ValueError, match="finite"):
        a.estimate([[np.nan, 0.0]])
    assert a.to_bytes() == before


def test_rls_gain_matrices_too_large_are_refused_with_the_way_out():
    a = xcsrr.XCSRR([[0.0, 1.0]] * 2000, [[0.0, 1.0]], seed=8, N=1000)
    before = a.to_bytes()
    with pytest.raises(ValueError, match="fit_update = nlms"):
        a.fit(np.zeros((1, 2000)), [[0.5]])
    assert a.to_bytes() == before
    xcsrr.XCSRR([[0.0, 1.0]] * 2000, [[0.0, 1.0]], seed=8, N=10,
                fit_update="nlms").fit(np.zeros((1, 2000)), [[0.5]])


def _friedman(n_features, seed):
    X, y = make_friedman1(7000, n_features=n_features, noise=0.0, random_state=seed)
    return X[:5000], y[:5000], X[5000:], y[5000:]


@pytest.mark.parametrize("n_features, bound", [(10, 0.975), (15, 0.965)])
def test_regressor_defaults_learn_friedman1_with_irrelevant_inputs(n_features, bound):
    # Measured on seed 0: 0.989 with 10 inputs (5 irrelevant), 0.986 with 15 (10
    # irrelevant); xcsf 0.967 and 0.968 (docs/bench/regression.json); a constant scores 0,
    # the reward mode -2.
    Xtr, ytr, Xte, yte = _friedman(n_features, 0)
    m = XCSRRRegressor(random_state=0).fit(Xtr, ytr)
    assert m.score(Xte, yte) > bound


def test_regressor_defaults_learn_a_2d_sine_cosine_map():
    rng = np.random.default_rng(0)
    X = rng.uniform(-1, 1, (7000, 2))
    y = np.sin(3 * X[:, 0]) * np.cos(2 * X[:, 1])
    m = XCSRRRegressor(random_state=0).fit(X[:5000], y[:5000])
    rmse = float(np.sqrt(np.mean((m.predict(X[5000:]) - y[5000:]) ** 2)))
    assert rmse < 0.04  # measured 0.032; xcsf (rls_linear, 20k trials) about 0.06


def _bench_regression():
    # bench/bench_regression.py's xcsf setup (its README's regression example), so the
    # test and the benchmark run the peer the same way.
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "bench" / "bench_regression.py"
    spec = importlib.util.spec_from_file_location("bench_regression", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_regressor_beats_xcsf_on_the_same_data():
    # The peer on the same 2-D sin-cos data (xcsf 1.5, RLS-linear predictions, pop 500,
    # 20k trials): xcsrr's defaults reach under its RMSE by a margin. Measured on seed 0:
    # xcsrr 0.032, xcsf 0.057 (a constant 0.46). xcsf is in the test extra.
    rng = np.random.default_rng(0)
    X = rng.uniform(-1, 1, (7000, 2))
    y = np.sin(3 * X[:, 0]) * np.cos(2 * X[:, 1])
    peer, _ = _bench_regression().fit_xcsf(X[:5000], y[:5000], X[5000:], 0, 20000)
    own = XCSRRRegressor(random_state=0).fit(X[:5000], y[:5000]).predict(X[5000:])
    rmse = lambda p: float(np.sqrt(np.mean((p - y[5000:]) ** 2)))  # noqa: E731
    assert rmse(peer) < 0.1  # the peer learns
    assert rmse(own) < 0.75 * rmse(peer)


def test_a_held_out_row_measures_and_a_training_row_learns_by_hand():
    a = _one_rule("rls", rls_delta=100.0)
    # Held out: the error of the action 1 at the target 3 (2 of the range 20, rate 1 at
    # experience 1), the action untouched.
    a.fit([[2.5]], [[3.0]], held=np.array([True]))
    pop = a.population()
    assert pop["action"][0, 0] == 1.0 and pop["slope"][0, 0, 0] == 0.0
    assert pop["error"][0] == pytest.approx(0.1, rel=1e-12) and pop["experience"][0] == 1.0
    # A training row of the split: the RLS step of the one-rule test, the error and the
    # experience untouched.
    a.fit([[2.5]], [[3.0]], held=np.array([False]))
    pop = a.population()
    assert pop["action"][0, 0] == pytest.approx(1.0 + 200.0 / 126.0, rel=1e-12)
    assert pop["error"][0] == pytest.approx(0.1, rel=1e-12) and pop["experience"][0] == 1.0
    # A held-out row no rule matches covers nothing; a training row covers.
    a.fit([[0.2]], [[3.0]], held=np.array([True]))
    assert a.stats()["macro_size"] == 1
    a.fit([[0.2]], [[3.0]], held=np.array([False]))
    assert a.stats()["macro_size"] == 2


def test_held_must_be_one_bool_per_row():
    a = _one_rule("rls", rls_delta=100.0)
    t = a.time
    for bad in (np.array([True, False]), np.array([1]), [1.0], np.array([[True]])):
        with pytest.raises(ValueError, match="held must be a bool array of shape"):
            a.fit([[2.5]], [[3.0]], held=bad)
    assert a.time == t and a.population()["action"][0, 0] == 1.0


def test_held_out_errors_keep_the_regressor_from_fitting_noise():
    # Friedman #1 with noise 1 on 500 rows: every error measured on rows its rule never
    # learnt, against XCSF's in-sample errors (validation_fraction=0), whose most
    # accurate rules memorise the noise. Measured on seed 0: 0.852 against 0.222 (the
    # noise's ceiling about 0.96; gradient boosting about 0.88, xcsf about 0.6).
    X, y = make_friedman1(2500, n_features=10, noise=1.0, random_state=0)
    held = XCSRRRegressor(random_state=0).fit(X[:500], y[:500]).score(X[500:], y[500:])
    plain = XCSRRRegressor(random_state=0, validation_fraction=0.0).fit(X[:500], y[:500])
    assert held > 0.8
    assert plain.score(X[500:], y[500:]) < 0.4


@pytest.mark.parametrize("bad", [-0.1, 1.0, "0.2", "Auto", True, float("nan")])
def test_validation_fraction_is_checked(bad):
    X, y = make_friedman1(50, n_features=5, random_state=0)
    with pytest.raises(ValueError, match="validation_fraction must be 'auto' or a number in"):
        XCSRRRegressor(validation_fraction=bad).fit(X, y)
