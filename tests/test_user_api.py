# SPDX-License-Identifier: MIT
"""What an LCS user reaches for: flat populations for pandas, rules as data, a warning when
an action set goes uncredited, and Gymnasium's terminated/truncated distinction."""
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import xcsrr
from xcsrr.agent import CreditDroppedWarning


def _trained(**kw):
    a = xcsrr.XCSRR([[0.0, 1.0], [0.0, 1.0]], [[0.0, 1.0], [-1.0, 1.0]], seed=2, N=80, **kw)
    rng = np.random.default_rng(2)
    for _ in range(300):
        a.act(rng.uniform(size=2))
        a.reward(float(rng.uniform(0, 10)), done=True)
    return a


def test_flat_population_has_one_dimensional_columns():
    a = _trained(action_model="linear")
    pop, flat = a.population(), a.population(flat=True)
    n = len(pop["slot"])
    assert all(v.shape == (n,) for v in flat.values())
    assert {"lower_0", "lower_1", "action_0", "action_1", "slope_1_0", "numerosity"} <= set(flat)
    assert np.array_equal(flat["slope_1_0"], pop["slope"][:, 1, 0])
    assert np.array_equal(flat["upper_1"], pop["upper"][:, 1])
    pd = pytest.importorskip("pandas")
    assert pd.DataFrame(flat).shape == (n, len(flat))


def test_rules_have_a_header_an_order_and_a_data_form():
    a = _trained()
    records = a.rules("records")
    strength = [r["fitness"] * r["numerosity"] for r in records]
    assert strength == sorted(strength, reverse=True)
    assert json.loads(a.rules("json")) == records
    text = a.rules(top=3).splitlines()
    assert text[0].startswith(f"# 3 of {len(records)} macro-classifiers")
    assert "strongest first" in text[0] and len(text) == 4
    with pytest.raises(ValueError, match="top must be"):
        a.rules(top=-1)
    # order="prediction": the highest predicted payoff first (a strong rule can predict
    # a low one).
    by_pred = a.rules("records", order="prediction")
    preds = [r["prediction"] for r in by_pred]
    assert preds == sorted(preds, reverse=True) and len(by_pred) == len(records)
    assert "highest predicted payoff first" in a.rules(top=1, order="prediction")
    with pytest.raises(ValueError, match="order must be"):
        a.rules(order="fitness")


def test_a_second_learning_act_before_reward_warns():
    a = _trained()
    a.act([0.2, 0.2])
    with pytest.warns(CreditDroppedWarning, match="no credit"):
        a.act([0.3, 0.3])
    a.reward(1.0)
    a.act([0.2, 0.2], learn=False)  # test steps never warn
    a.act([0.2, 0.2])


def test_truncation_bootstraps_on_the_cut_state():
    # One rule at x < 0.5 (prediction 0), one at x > 0.5 (prediction 8); gamma 0.5.
    def agent():
        a = xcsrr.XCSRR([[0.0, 1.0]], [[0.0, 1.0]], seed=1, N=10, gamma=0.5, theta_ga=1e9,
                        action_noise=0.0, action_update="none", p_hash=0.0, theta_mna=1,
                        prediction_model="constant")
        a.insert([0.0], [0.5], [0.2], prediction=0.0, fitness=0.5, experience=10)
        a.insert([0.5001], [1.0], [0.8], prediction=8.0, fitness=0.5, experience=10)
        return a
    a = agent()
    a.act([0.2], explore=False)
    a.reward(2.0, truncated=True, next_x=[0.9])
    low = a.population()["prediction"][0]
    assert low == pytest.approx(0.15 * (2.0 + 0.5 * 8.0))
    b = agent()
    b.act([0.2], explore=False)
    b.reward(2.0, done=True, truncated=True, next_x=[0.9])   # terminated wins
    assert b.population()["prediction"][0] == pytest.approx(0.15 * 2.0)
    c = agent()
    c.act([0.2], explore=False)
    with pytest.raises(ValueError, match="needs next_x"):
        c.reward(2.0, truncated=True)
    with pytest.raises(ValueError, match="next_x must have shape"):
        c.reward(2.0, truncated=True, next_x=[0.1, 0.2])
    c.reward(2.0, truncated=True, next_x=[0.9])
    assert c.to_bytes() == a.to_bytes() or c.population()["prediction"][0] == low


def test_core_dir_without_the_extension_refuses_to_import(tmp_path):
    # XCSRR_CORE_DIR names a build: a folder without the compiled core must not fall back
    # on the installed copy (whose code is not the build's).
    env = dict(os.environ, XCSRR_CORE_DIR=str(tmp_path))
    run = subprocess.run([sys.executable, "-c", "import xcsrr"], env=env, capture_output=True,
                         text=True, timeout=120)
    assert run.returncode != 0
    assert "holds no compiled xcsrr._core" in run.stderr and str(tmp_path) in run.stderr
    core = pathlib.Path(xcsrr.CORE_FILE).resolve()
    env["XCSRR_CORE_DIR"] = str(core.parent)
    run = subprocess.run([sys.executable, "-c", "import xcsrr; print(xcsrr.CORE_FILE)"],
                         env=env, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert pathlib.Path(run.stdout.strip()).resolve().parent == core.parent

