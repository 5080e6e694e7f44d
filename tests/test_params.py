# SPDX-License-Identifier: MIT
import math
import pathlib
import pickle

import numpy as np
import pytest
import xcsrr

TABLE1 = dict(N=7000, beta=0.15, alpha=0.1, nu=5.0, epsilon_0=0.2, gamma=0.71, theta_ga=60.0,
              chi=1.0, mu=0.03, theta_del=20.0, p_hash=0.08, p_init=3.0, epsilon_init=0.02,
              f_init=0.01, theta_mna=25)


def test_defaults_are_table1():
    # Table 1's values; epsilon_0 in units of the payoff range (0.02 of a 0-10 range is
    # Table 1's 0.2 in payoff units).
    p = xcsrr.Params()
    for k, v in TABLE1.items():
        assert getattr(p, k) == {"epsilon_0": 0.02, "gamma": 0.95}.get(k, v), k
    assert p.epsilon_units == "range"
    t = xcsrr.Params.table1()
    assert t.epsilon_0 == 0.2 and t.epsilon_units == "payoff"
    assert p.linkage == "median" and p.condition == "lower_upper"
    assert p.mna_mode == "numerosity" and p.deletion == "xcs"
    assert not p.ga_subsumption and not p.set_subsumption


def test_table1_is_the_papers_configuration_from_the_parameter_table():
    # Written out by hand from the paper (Table 1, its text's readings, XCSR's covering);
    # every other parameter at its default. Params.table1() reads the table1 column of
    # cpp/xcsrr/params.hpp.
    paper = dict(TABLE1, epsilon_units="payoff", ga_trigger="periodic", selection="roulette",
                 deletion="paper", table2="standard", mna_mode="numerosity",
                 action_weight="numerosity", threshold_mode="fixed", linkage="median",
                 condition="lower_upper", ga_subsumption=False, set_subsumption=False,
                 action_levels=0, exploration="roulette", action_noise=0.0, noise_share=1.0,
                 action_update="none", m_action=0.1, ga_recentre=False, absorb_radius=0.0,
                 fitness_niche="action_set", action_model="constant", cluster_by="action",
                 prediction_model="constant", best_action_deletion=0.0, clip_test=False,
                 clip_prediction=False, pessimism=0.0, support_margin=0.0, support_prior=0.0,
                 epsilon_niche=0.0, epsilon_niche_floor=0.1, epsilon_niche_trust=0.0,
                 action_credit="shared", r0=0.5, cover_spread="per_input", m_adapt=0.0,
                 m_adapt_absorb=False, test_experience=0.0, local_first=False,
                 epsilon_niche_bootstrap=True, advantage=0.0, mate_trust=0.0,
                 mate_binary=False, test_support_prior=0.0, support_target="lowest",
                 noise_steps="all", edge_step=0.0, q_window=1)
    t, d = xcsrr.Params.table1().to_dict(), xcsrr.Params().to_dict()
    assert {k: t[k] for k in paper} == paper
    assert {k: t[k] for k in t if k not in paper} == {k: d[k] for k in d if k not in paper}
    assert xcsrr.params.TABLE1 == t
    assert xcsrr.Params.table1(N=50).N == 50 and xcsrr.Params.table1().N == 7000


def test_every_param_documented():
    for name in xcsrr.Params.names():
        assert len(xcsrr.Params.doc(name)) > 10


@pytest.mark.parametrize("name,value", [
    ("N", 0), ("N", -5), ("beta", 0.0), ("beta", 1.5), ("alpha", 2.0), ("nu", -1.0),
    ("epsilon_0", 0.0), ("gamma", 1.2), ("chi", -0.1), ("mu", 1.1), ("p_hash", 2.0),
    ("f_init", 1.5), ("theta_mna", 0), ("r0", 0.0), ("cluster_threshold", -0.1),
    ("beta", math.nan), ("p_init", math.inf), ("tau", 0.0), ("max_cover", 0),
    ("epsilon_0", 1.5),  # a fraction of the payoff range with the default epsilon_units
    ("best_action_deletion", -1.0), ("best_action_deletion", math.inf),
    ("best_action_margin", -0.5), ("best_action_rate", 0.0), ("best_action_rate", 1.5),
    ("epsilon_niche", -1.0), ("epsilon_niche", math.nan), ("epsilon_niche_floor", 0.0),
    ("epsilon_niche_floor", 1.5), ("epsilon_niche_trust", -0.1), ("epsilon_niche_trust", 1.5),
    ("epsilon_niche_trust", math.nan), ("beta_action_min", -0.1), ("beta_action_min", 0.2),
    ("cluster_merge", -0.5), ("cluster_merge", math.nan),
])
def test_out_of_range_raises_and_leaves_unchanged(name, value):
    p = xcsrr.Params()
    before = p.to_dict()
    with pytest.raises(ValueError, match=name):
        setattr(p, name, value)
    assert p.to_dict() == before
    with pytest.raises(ValueError, match=name):
        xcsrr.XCSRR([[0, 1]], [[0, 1]], **{name: value})


def test_unknown_and_wrong_types():
    p = xcsrr.Params()
    with pytest.raises(ValueError, match="unknown parameter 'betta'"):
        p.betta = 0.1
    with pytest.raises(ValueError, match="unknown parameter"):
        xcsrr.XCSRR([[0, 1]], [[0, 1]], betta=0.1)
    with pytest.raises(TypeError, match="N"):
        p.N = 2.5
    with pytest.raises(TypeError, match="beta"):
        p.beta = "fast"
    # An integer beyond int's range is named as such, not as a non-integer.
    with pytest.raises(ValueError, match="N is out of the integer range"):
        xcsrr.XCSRR([[0, 1]], [[0, 1]], N=10**12)
    assert p.N == 7000
    with pytest.raises(ValueError, match="linkage"):
        p.linkage = "ward"
    with pytest.raises(TypeError, match="params"):
        xcsrr.XCSRR([[0, 1]], [[0, 1]], params={"N": 3})


def test_update_is_atomic():
    p = xcsrr.Params()
    with pytest.raises(ValueError):
        p.update(N=100, beta=7.0)
    assert p.N == 7000


def test_params_roundtrip_through_agent_and_pickle():
    p = xcsrr.Params(N=123, linkage="centroid", ga_subsumption=True)
    ag = xcsrr.XCSRR([[0, 1]], [[0, 1]], params=p, seed=1, beta=0.3)
    q = ag.params
    assert q.N == 123 and q.linkage == "centroid" and q.ga_subsumption and q.beta == 0.3
    assert pickle.loads(pickle.dumps(p)) == p
    assert p.beta == 0.15  # the agent's override did not touch the caller's Params


@pytest.mark.parametrize("bounds", [[[0, 0]], [[1, 0]], [[0, np.nan]], [[0, np.inf]], [0, 1, 2],
                                    np.zeros((0, 2))])
def test_bad_bounds(bounds):
    with pytest.raises(ValueError, match="bounds"):
        xcsrr.XCSRR(bounds, [[0, 1]])
    with pytest.raises(ValueError, match="bounds"):
        xcsrr.XCSRR([[0, 1]], bounds)


def test_bad_inputs_raise_and_leave_agent_unchanged():
    ag = xcsrr.XCSRR([[0, 1], [0, 1]], [[0, 1]], seed=2, theta_mna=3)
    ag.act([0.5, 0.5])
    ag.reward(1.0)
    before = ag.to_bytes()
    for bad in ([0.5], [0.1, 0.2, 0.3], [[0.5, 0.5]], [np.nan, 0.1], [np.inf, 0.1]):
        with pytest.raises(ValueError, match="x"):
            ag.act(bad)
    with pytest.raises(TypeError):
        ag.act(["a", "b"])
    with pytest.raises(ValueError, match="X"):
        ag.predict(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="X"):
        ag.predict([[np.nan, 0.0]])
    with pytest.raises(ValueError, match="seed"):
        xcsrr.XCSRR([[0, 1]], [[0, 1]], seed=-1)
    assert ag.to_bytes() == before


def test_the_parameter_table_of_the_docs_names_every_parameter():
    text = (pathlib.Path(__file__).resolve().parents[1] / "docs" / "algorithm.md").read_text()
    start = text.index("## Parameters: paper symbol")
    table = text[start:text.index("\n## ", start + 1)]
    missing = [n for n in xcsrr.Params().to_dict() if f"`{n}`" not in table]
    assert not missing, f"docs/algorithm.md's parameter table lacks {missing}"


def test_every_parameter_shows_its_range_and_the_range_is_what_validation_checks():
    from xcsrr import params

    assert set(params.RANGES) == set(params.SPECS)
    # Hand-read from the table (cpp/xcsrr/params.hpp).
    assert params.RANGES["beta"] == ("open_closed", 0.0, 1.0)
    assert params.range_text("beta") == "(0, 1]"
    assert params.range_text("N") == "[1, 1e+07]"
    assert params.range_text("gamma") == "[0, 1]"
    assert params.range_text("nu") == "> 0" and params.range_text("theta_ga") == ">= 0"
    assert params.range_text("action_levels") == "0 or [2, 1e+06]"
    assert params.range_text("p_init") == "|v| <= 1e+100"
    assert params.range_text("ga_subsumption") == "0 or 1"
    assert params.range_text("exploration") == "roulette, greedy, epsilon"
    with pytest.raises(ValueError, match="unknown parameter"):
        params.range_text("no_such")
    # Each bounded range: a value past either end (and an open end) refused by the
    # validation's range check, which names the parameter.
    n = 0
    for name, (kind, lo, hi) in params.RANGES.items():
        if kind not in ("closed", "open_closed", "ints"):
            continue
        step = 1.0 if kind == "ints" else 1e-3 * max(1.0, hi - lo)
        bads = [lo - step, hi + step] + ([lo] if kind == "open_closed" else [])
        for bad in bads:
            with pytest.raises(ValueError, match=rf"parameter {name} must be in"):
                xcsrr.Params(**{name: int(bad) if kind == "ints" else bad})
        n += 1
    assert n >= 30
