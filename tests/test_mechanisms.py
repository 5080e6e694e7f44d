# SPDX-License-Identifier: MIT
"""Hand-computed checks of the mechanisms the paper leaves open: exploration (greedy,
epsilon, action noise), the action update (CACLA) and the niche of fitness sharing."""
import numpy as np
import pytest
import xcsrr
from conftest import near
from xcsrr import problems


def test_cacla_moves_only_rules_the_payoff_beat(bare_agent):
    ag = bare_agent(action_update="cacla", beta_action=0.5)
    ag.insert([0.0], [1.0], [0.40], prediction=5.0, fitness=0.5)
    ag.insert([0.0], [1.0], [0.42], prediction=8.0, fitness=0.5)
    a = ag.act([0.5], explore=False)  # one cluster; numerosity mean 0.41
    assert near(a, [0.41])
    ag.reward(6.0, done=True)
    acts = sorted(ag.population()["action"][:, 0])
    # 6 > 5: 0.40 + 0.5 (0.41 - 0.40) = 0.405; 6 < 8: 0.42 stays.
    assert near(acts, [0.405, 0.42])


def test_no_action_update_keeps_actions(bare_agent):
    ag = bare_agent(action_update="none")
    ag.insert([0.0], [1.0], [0.40], prediction=5.0, fitness=0.5)
    ag.act([0.5], explore=False)
    ag.reward(9.0, done=True)
    assert near(ag.population()["action"][:, 0], [0.40])


def test_cacla_multistep_credits_the_applied_action_of_its_own_step(bare_agent):
    # The pending set moves toward the action applied at its own step, not the next one.
    ag = bare_agent(action_update="cacla", beta_action=1.0, gamma=0.5, cluster_threshold=0.05)
    ag.insert([0.0], [0.5], [0.2], prediction=0.0, fitness=0.5)
    ag.insert([0.5], [1.0], [0.8], prediction=4.0, fitness=0.5)
    ag.act([0.25], explore=False)
    ag.reward(1.0, done=False)
    ag.act([0.75], explore=False)  # credits the first rule with 1 + 0.5 * 4 = 3 > 0
    pop = ag.population()
    first = pop["action"][np.argmin(pop["lower"][:, 0] + pop["upper"][:, 0]), 0]
    assert near(first, 0.2)  # moved toward its own applied action, 0.2 itself
    assert near(pop["prediction"].min(), 3.0)


def test_noise_share_puts_the_noise_on_that_share_of_the_explore_steps(bare_agent):
    ag = bare_agent(exploration="greedy", action_noise=0.1, noise_share=0.3)
    ag.insert([0.0], [1.0], [0.5], prediction=5.0, fitness=0.5)
    a = np.array([ag.act([0.5], explore=True, learn=False)[0] for _ in range(4000)])
    assert abs(np.mean(a != 0.5) - 0.3) < 0.03
    assert abs(a[a != 0.5].std() - 0.1) < 0.008


def test_action_noise_is_gaussian_around_the_cluster_and_clipped(bare_agent):
    ag = bare_agent(exploration="greedy", action_noise=0.1, noise_share=1.0)
    ag.insert([0.0], [1.0], [0.5], prediction=5.0, fitness=0.5)
    a = np.array([ag.act([0.5], explore=True, learn=False)[0] for _ in range(4000)])
    assert abs(a.mean() - 0.5) < 0.01 and abs(a.std() - 0.1) < 0.006
    assert ag.act([0.5], explore=False, learn=False)[0] == 0.5
    edge = bare_agent(exploration="greedy", action_noise=0.5, noise_share=1.0)
    edge.insert([0.0], [1.0], [0.95], prediction=5.0, fitness=0.5)
    b = np.array([edge.act([0.5], explore=True, learn=False)[0] for _ in range(500)])
    assert b.min() >= 0.0 and b.max() <= 1.0 and np.mean(b == 1.0) > 0.3


def test_greedy_and_epsilon_exploration(bare_agent):
    def share_of_worse(**kw):
        ag = bare_agent(cluster_threshold=0.05, **kw)
        ag.insert([0.0], [1.0], [0.1], prediction=1.0, fitness=0.5)
        ag.insert([0.0], [1.0], [0.9], prediction=3.0, fitness=0.5)
        picks = np.array([ag.act([0.5], explore=True, learn=False)[0] for _ in range(4000)])
        return np.mean(picks < 0.5)
    assert share_of_worse(exploration="greedy") == 0.0
    # epsilon 0.2: a uniformly random cluster 20% of the time, the worse one half of those.
    assert abs(share_of_worse(exploration="epsilon", epsilon=0.2) - 0.1) < 0.015
    assert abs(share_of_worse(exploration="roulette") - 0.25) < 0.03


def test_fitness_shared_over_the_match_set(bare_agent):
    def fitness_after(niche):
        ag = bare_agent(fitness_niche=niche, exploration="greedy", cluster_threshold=0.05)
        ag.insert([0.0], [1.0], [0.1], prediction=5.0, error=0.0, fitness=0.5)
        ag.insert([0.0], [1.0], [0.9], prediction=1.0, error=0.4, fitness=0.5)
        ag.act([0.5], explore=False)  # the first cluster (PA 5 > 1)
        ag.reward(5.0, done=True)
        pop = ag.population()
        return pop["fitness"][np.argmin(pop["action"][:, 0])]
    # Accuracies: 1 for the credited rule (error 0), 0.1 (0.4 / 0.2)^-5 = 0.003125 for the
    # other; shared over [M]: 0.5 + 0.15 (1 / 1.003125 - 0.5).
    assert near(fitness_after("match_set"), 0.5 + 0.15 * (1.0 / 1.003125 - 0.5))
    assert near(fitness_after("action_set"), 0.5 + 0.15 * (1.0 - 0.5))


def test_fitness_stays_finite_when_every_accuracy_underflows(bare_agent):
    ag = bare_agent()
    ag.insert([0.0], [1.0], [0.5], prediction=0.0, fitness=0.5, experience=100)
    ag.act([0.5], explore=False)
    # lr = beta: p = 1.5e99, error ~1.3e99, accuracy 0.1 (6e99)^-5 underflows to 0.
    ag.reward(xcsrr.agent.MAX_REWARD, done=True)
    f = ag.population()["fitness"]
    assert np.all(np.isfinite(f)) and near(f, [0.5 + 0.15 * (1.0 - 0.5)])
    xcsrr.XCSRR.from_bytes(ag.to_bytes())  # the state saves and loads back


@pytest.mark.parametrize("selection", ["roulette", "tournament"])
def test_extreme_rewards_keep_every_state_finite_and_loadable(selection):
    ag = xcsrr.XCSRR([[0.0, 1.0]], [[0.0, 1.0]], seed=3, N=60, selection=selection,
                     ga_trigger="periodic", theta_ga=1)
    rng = np.random.default_rng(3)
    for t in range(400):
        ag.act([rng.uniform()])
        ag.reward(float(rng.choice([-1.0, 1.0])) * xcsrr.agent.MAX_REWARD, done=t % 2 == 0)
        if t % 50 == 0:
            back = xcsrr.XCSRR.from_bytes(ag.to_bytes())
            assert back.to_bytes() == ag.to_bytes()
    pop = ag.population()
    for key in ("prediction", "error", "fitness"):
        assert np.all(np.isfinite(pop[key])), key
    with pytest.raises(ValueError, match="reward must be finite with"):
        ag.act([0.5])
        ag.reward(1e101, done=True)


def test_defaults_and_table1_differ_only_where_documented():
    d, t = xcsrr.Params().to_dict(), xcsrr.Params.table1().to_dict()
    changed = {k for k in d if d[k] != t[k]}
    assert changed == {"ga_trigger", "deletion", "r0", "cover_spread", "action_update",
                       "action_noise", "action_weight", "prediction_model", "selection",
                       "epsilon_0", "epsilon_units", "best_action_deletion", "action_model",
                       "cluster_by", "m_action", "absorb_radius",
                       "exploration", "pessimism", "clip_test",
                       "m_adapt", "m_adapt_absorb", "local_first",
                       "action_credit", "epsilon_niche", "epsilon_niche_trust",
                       "test_experience", "gamma", "epsilon_niche_bootstrap", "advantage",
                       "mate_trust", "mate_binary", "test_support_prior", "support_target",
                       "edge_step", "q_window"}
    # epsilon_0 in units of the payoff range: Table 1's 0.2 on a 0-10 range.
    assert d["epsilon_units"] == "range" and t["epsilon_units"] == "payoff"
    assert d["epsilon_0"] * 10 == pytest.approx(t["epsilon_0"])
    assert t["ga_trigger"] == "periodic" and t["exploration"] == "roulette"
    assert t["action_update"] == "none" and t["action_noise"] == 0.0
    # gamma: XCS's usual 0.95 for long horizons (Table 1's 0.71 in table1()).
    assert d["gamma"] == 0.95 and t["gamma"] == 0.71
    for k in ("N", "beta", "alpha", "nu", "theta_ga", "chi", "mu",
              "theta_del", "p_hash", "p_init", "epsilon_init", "f_init", "theta_mna"):
        assert d[k] == t[k], k


def test_linear_actions_follow_the_width_normalised_nlms_update(bare_agent):
    ag = bare_agent(action_model="linear", action_update="cacla", beta_action=0.5)
    ag.insert([0.0], [1.0], [0.50], prediction=5.0, fitness=0.5)   # centre 0.5
    ag.insert([0.8], [1.0], [0.56], prediction=8.0, fitness=0.5)   # centre 0.9
    assert near(ag.act([0.9], explore=False), [0.53])  # one cluster, numerosity mean
    ag.reward(6.0, done=True)
    # Only the first rule is beaten (6 > 5). Its interval [0, 1] has half-width h = 0.5:
    # z = (1, (0.9 - 0.5) / h) = (1, 0.8), z.z = 1.64, step = 0.5 (0.53 - 0.50) / 1.64;
    # a += step, slope (per range) += step * 0.8 * (R / h) = 1.6 step.
    step = 0.5 * 0.03 / 1.64
    pop = ag.population()
    i = int(np.argmin(pop["lower"][:, 0]))
    assert near(pop["action"][i], [0.5 + step]) and near(pop["slope"][i], [[1.6 * step]])
    assert near(pop["slope"][1 - i], [[0.0]])
    # At x = 0.1 only the first rule matches: a + slope (0.1 - 0.5).
    assert near(ag.predict([[0.1]]), [[0.5 + step - 0.4 * 1.6 * step]])
    back = xcsrr.XCSRR.from_bytes(ag.to_bytes())
    assert near(back.population()["slope"], pop["slope"])


def test_cover_spread_by_volume():
    def mean_width(mode):
        ag = xcsrr.XCSRR([[0, 1]] * 2, [[0, 1]], seed=5, r0=0.25, p_hash=0.0, theta_mna=60,
                         max_cover=60, cover_spread=mode)
        ag.act([0.5, 0.5])
        pop = ag.population()
        return float(np.mean(pop["upper"] - pop["lower"]))
    # Each side U(0, r) of the range: mean width r; by volume r = 0.25^(1/2) = 0.5.
    assert abs(mean_width("per_input") - 0.25) < 0.04
    assert abs(mean_width("volume") - 0.5) < 0.07


def _covered(d, seed=0, **kw):
    # The rules a fresh agent covers around one input in d inputs of [0, 2] (the defaults
    # otherwise), their matched intervals and the input.
    x = np.random.default_rng(100 * d + seed).uniform(0, 2, size=d)
    ag = xcsrr.XCSRR([[0, 2]] * d, [[0, 1]], seed=5 + seed, theta_mna=200, max_cover=200,
                     **kw)
    ag.act(x)
    pop = ag.population()
    return pop["lower"], pop["upper"], x


@pytest.mark.parametrize("d", [1, 2, 6, 11, 20])
def test_covering_matches_r0_of_the_space_in_any_dimension(d):
    # The default covering (cover_spread="shifted"): the mean volume of new rules is r0
    # of the input space in any dimension, each interval holding the input inside the
    # bounds. By volume (each side U(0, r0^(1/n)), clipped) the mean fell to 0.034 in 6
    # inputs, 0.0045 in 11 and 0.0002 in 20 (r0 0.2): every step covered on the
    # 11-multiplexer.
    r0 = xcsrr.Params().r0
    vols = []
    for k in range(5):
        lo, hi, x = _covered(d, p_hash=0.0, seed=k)
        assert (lo <= x).all() and (x <= hi).all() and (lo >= 0).all() and (hi <= 2).all()
        vols.append(np.prod((hi - lo) / 2.0, axis=1))
    vol = np.concatenate(vols).mean()
    assert 0.8 * r0 < vol < 1.25 * r0, vol
    if d >= 11:
        lo, hi, x = _covered(d, p_hash=0.0, cover_spread="volume", r0=0.2)
        assert np.prod((hi - lo) / 2.0, axis=1).mean() < 0.1 * 0.2


@pytest.mark.parametrize("d", [1, 2, 6, 11, 20])
def test_covering_by_shares_matches_exactly_r0(d):
    # cover_spread="shares": each new rule's widths multiply to r0 exactly, don't-care
    # inputs whole (all of them with probability p_hash^d: the whole space).
    lo, hi, x = _covered(d, cover_spread="shares", r0=0.2)
    vol = np.prod((hi - lo) / 2.0, axis=1)
    assert len(vol) == 200
    whole = np.isclose(vol, 1.0, rtol=1e-12)
    assert np.allclose(vol[~whole], 0.2, rtol=1e-9), (vol.min(), vol.max())
    assert whole.mean() < 0.08 ** d + 0.04
    assert (lo <= x).all() and (x <= hi).all() and (lo >= 0).all() and (hi <= 2).all()


@pytest.mark.parametrize("condition", ["center_spread", "unordered"])
def test_covering_in_every_encoding(condition):
    # The other encodings cover the same intervals (matched bounds from the genes).
    lo, hi, x = _covered(11, condition=condition, cover_spread="shares", r0=0.1, p_hash=0.3)
    assert np.allclose(np.prod((hi - lo) / 2.0, axis=1), 0.1, rtol=1e-9)
    assert (lo <= x).all() and (x <= hi).all()
    lo, hi, x = _covered(11, condition=condition, cover_spread="shifted", p_hash=0.3)
    assert (lo <= x).all() and (x <= hi).all() and (lo >= 0).all() and (hi <= 2).all()


def test_cover_shape_concentrates_the_volume():
    # A small Dirichlet concentration puts the volume on few inputs: more inputs near their
    # whole range, and more narrow ones, than the flat one (cover_shape=1).
    def shares(shape):
        lo, hi, _ = _covered(11, p_hash=0.0, cover_spread="shares", cover_shape=shape)
        w = (hi - lo) / 2.0
        return (w > 0.99).mean(), (w < 0.5).mean()
    wide1, narrow1 = shares(1.0)
    wide, narrow = shares(0.1)
    assert wide > wide1 + 0.3 and narrow > narrow1 + 0.03, (wide, wide1, narrow, narrow1)


@pytest.mark.parametrize("weight, expected", [
    ("numerosity", (3 * 0.20 + 1 * 0.24) / 4),    # Eq. 2 over macro-classifiers
    ("fitness", (0.1 * 0.20 + 0.9 * 0.24) / 1.0),
])
def test_eq2_applied_action_is_the_weighted_mean_of_the_cluster(bare_agent, weight, expected):
    # Two rules in one action cluster (0.04 apart), numerosities 3 and 1, fitnesses 0.1
    # and 0.9: the applied action is their numerosity- (or fitness-) weighted mean.
    a = bare_agent(action_weight=weight, exploration="greedy")
    a.insert([0.0], [1.0], [0.20], prediction=5.0, fitness=0.1, numerosity=3)
    a.insert([0.0], [1.0], [0.24], prediction=5.0, fitness=0.9, numerosity=1)
    out = a.act([0.5], explore=False, learn=False)
    assert a.stats()["clusters"] == 1
    assert out[0] == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("model, error", [
    # exp 3: the error of XCS's average payoff, |6 - 5| = 1, or of the linear model,
    # |6 - 5.1667|; e = 0.25 + (dev - 0.25) / 3.
    ("linear", 0.25 + (1.0 - 0.25) / 3.0),
    ("xcsf", 0.25 + ((6.0 - (4.6 + 0.8 / 3.0 + 0.3)) - 0.25) / 3.0),
])
def test_linear_predictions_follow_the_width_normalised_nlms_update(bare_agent, model, error):
    ag = bare_agent(prediction_model=model, exploration="greedy")
    ag.insert([0.2], [0.6], [0.3], prediction=3.0, fitness=0.5)   # centre 0.4, h = 0.2
    pop = ag.population()
    assert near(pop["prediction_offset"], [3.0]) and near(pop["prediction_slope"], [[0.0]])
    for x, r in ((0.5, 5.0), (0.3, 4.0), (0.55, 6.0)):
        ag.act([x], explore=False)
        ag.reward(r, done=True)
        if x == 0.5:
            # exp 1: p = 5 and the offset alone fits the payoff: q = 5, slope 0, e = 0.
            pop = ag.population()
            assert near(pop["prediction"], [5.0]) and near(pop["prediction_offset"], [5.0])
            assert near(pop["prediction_slope"], [[0.0]]) and near(pop["error"], [0.0])
        if x == 0.3:
            # exp 2, lr 1/2: p = 4.5; z = (1, (0.3 - 0.4) / h) = (1, -0.5), z.z = 1.25,
            # s = 0.5 (4 - 5) / 1.25 = -0.4: q = 4.6, slope (per range) -0.4 (-0.5) R / h = 1.
            pop = ag.population()
            assert near(pop["prediction"], [4.5]) and near(pop["prediction_offset"], [4.6])
            assert near(pop["prediction_slope"], [[1.0]]) and near(pop["error"], [0.25])
    # exp 3, lr 1/3 at 0.55: p = 5; q(x) = 4.6 + 0.15 = 4.75, z = 0.75, z.z = 1.5625,
    # s = (6 - 4.75) / 3 / 1.5625 = 0.8 / 3: q = 4.6 + 0.8 / 3, slope 1 + s 0.75 * 5 = 2.
    pop = ag.population()
    assert near(pop["prediction"], [5.0]) and near(pop["prediction_offset"], [4.6 + 0.8 / 3])
    assert near(pop["prediction_slope"], [[2.0]]) and near(pop["error"], [error])
    back = xcsrr.XCSRR.from_bytes(ag.to_bytes())
    for key in ("prediction", "prediction_offset", "prediction_slope", "error"):
        assert near(back.population()[key], pop[key]), key


def test_linear_predictions_rank_clusters_by_their_value_at_x(bare_agent):
    # Two general rules (c = 0.5, h = 0.5), actions 0.1 and 0.9, p = 5 and 4. The first
    # wins every training step (its prediction at x above 4) and is paid 9 at 0.1, then 1
    # twice at 0.9. Its average payoff is 11/3 < 4; its linear prediction: q = 9; then at
    # z = 0.8, z.z = 1.64: s = (1 - 9) / 2 / 1.64, q(0.9) = 5; s = (1 - 5) / 3 / 1.64,
    # q(0.9) = 11/3 and q(0.1) = 7.83. At 0.1 the linear prediction array picks the rule
    # paid well there; the constant one picks the other rule at both inputs.
    def picks(model):
        ag = bare_agent(prediction_model=model, exploration="greedy")
        ag.insert([0.0], [1.0], [0.1], prediction=5.0, fitness=0.5)
        ag.insert([0.0], [1.0], [0.9], prediction=4.0, fitness=0.5)
        for x, r in ((0.1, 9.0), (0.9, 1.0), (0.9, 1.0)):
            assert ag.act([x], explore=False)[0] == pytest.approx(0.1)
            ag.reward(r, done=True)
        pop = ag.population()
        assert near(pop["prediction"][0], 11.0 / 3.0)
        return [ag.act([x], explore=False, learn=False)[0] for x in (0.1, 0.9)]
    assert picks("linear") == pytest.approx([0.1, 0.9])
    assert picks("constant") == pytest.approx([0.9, 0.9])


@pytest.mark.parametrize("d, na", [(1, 1), (2, 2), (3, 3), (2, 3), (5, 4), (9, 1)])
@pytest.mark.parametrize("cluster_by", ["action", "offset"])
def test_linear_predictions_rank_clusters_in_any_dimension(d, na, cluster_by):
    # The ranking above with d inputs and na actions (the prediction array's and the
    # clustering's loops, unrolled for up to 3 inputs and actions, on every path): the
    # last input varies, the others stay at their rules' centre (their centred input 0),
    # so the same credits give the same predictions and picks.
    ag = xcsrr.XCSRR([[0.0, 1.0]] * d, [[0.0, 1.0]] * na, gamma=0.0, theta_mna=1,
                     theta_ga=1e9, N=50, seed=3, exploration="greedy", action_noise=0.0,
                     action_update="none", action_weight="numerosity",
                     prediction_model="linear", action_model="constant", cluster_by=cluster_by,
                     epsilon_units="payoff", epsilon_0=0.2, best_action_deletion=0.0,
                     absorb_radius=0.0, support_margin=0.0, pessimism=0.0, test_experience=0.0)
    ag.insert([0.0] * d, [1.0] * d, [0.1] * na, prediction=5.0, fitness=0.5)
    ag.insert([0.0] * d, [1.0] * d, [0.9] * na, prediction=4.0, fitness=0.5)
    if na > 1:  # a third cluster, apart from the first in the last action alone, never picked
        ag.insert([0.0] * d, [1.0] * d, [0.1] * (na - 1) + [0.6], prediction=1.0, fitness=0.5)
    clusters = 3 if na > 1 else 2

    def x_at(v):
        return [0.5] * (d - 1) + [v]
    for v, r in ((0.1, 9.0), (0.9, 1.0), (0.9, 1.0)):
        assert ag.act(x_at(v), explore=False) == pytest.approx([0.1] * na)
        assert ag.stats()["clusters"] == clusters
        ag.reward(r, done=True)
    assert near(ag.population()["prediction"][0], 11.0 / 3.0)
    for v, a in ((0.1, 0.1), (0.9, 0.9)):
        assert ag.act(x_at(v), explore=False, learn=False) == pytest.approx([a] * na)
        assert ag.stats()["clusters"] == clusters


def test_ga_children_inherit_the_linear_prediction(bare_agent):
    # One rule; a GA after its credit (periodic, theta_ga 0) without crossover makes two
    # children that differ from it by a tiny condition mutation: each starts from the
    # parent's updated offset and slope (and its average payoff), with experience 0.
    ag = bare_agent(prediction_model="linear", exploration="greedy", ga_trigger="periodic",
                    theta_ga=0.0, chi=0.0, mu=1.0, m=1e-6, m_action=1e-6)
    ag.insert([0.0], [1.0], [0.5], prediction=5.0, fitness=0.5, experience=10)
    ag.act([0.2], explore=False)
    ag.reward(6.0, done=True)  # lr = beta: a slope of its own, 0.15 / 1.36 * -0.6 * 2
    pop = ag.population()
    parent = int(np.argmax(pop["experience"]))
    assert near(pop["prediction_slope"][parent], [0.15 / 1.36 * -0.6 * 2.0])
    kids = [i for i in range(len(pop["slot"])) if i != parent]
    assert kids and all(pop["experience"][i] == 0 for i in kids)
    for i in kids:
        for key in ("prediction", "prediction_offset", "prediction_slope"):
            assert near(pop[key][i], pop[key][parent]), key


@pytest.mark.parametrize("units,expect", [("range", 0.02 * 1.0), ("payoff", 0.02)])
def test_epsilon_threshold_follows_the_payoff_range(units, expect):
    # Rewards 0 / 1 (the multiplexer's): with epsilon_units="range" the threshold is
    # epsilon_0 of the range seen, in payoff units 0.02 of 1; a later payoff of 10 widens
    # it to 0.2 (payoff units: epsilon_0 whatever the payoffs). It survives a save.
    ag = xcsrr.XCSRR([[0, 1]], [[0, 1]], seed=2, N=50, epsilon_units=units, epsilon_0=0.02)
    assert ag.stats()["epsilon_threshold"] == 0.02
    for r in (1.0, 0.0, 1.0):
        ag.act([0.4])
        ag.reward(r, done=True)
    assert ag.stats()["epsilon_threshold"] == pytest.approx(expect)
    ag.act([0.4])
    ag.reward(10.0, done=True)
    wide = 0.2 if units == "range" else 0.02
    assert ag.stats()["epsilon_threshold"] == pytest.approx(wide)
    back = xcsrr.XCSRR.from_bytes(ag.to_bytes())
    assert back.stats()["epsilon_threshold"] == pytest.approx(wide)


def test_epsilon_in_range_units_makes_a_0_1_problem_stricter():
    # The same 0/1 rewards, the same seed: in range units (0.02 of 1) a rule erring
    # 10% of the time is inaccurate, in payoff units (0.2) accurate; fitness differs.
    def run(units, e0):
        ag = xcsrr.XCSRR([[0, 1]], [[0, 1]], seed=5, N=200, epsilon_units=units, epsilon_0=e0)
        rng = np.random.default_rng(0)
        for _ in range(300):
            x = rng.uniform(size=1)
            a = ag.act(x)
            ag.reward(float((a[0] > 0.5) == (x[0] > 0.5) and rng.uniform() > 0.1), done=True)
        return ag.population()["fitness"]
    assert not np.array_equal(run("range", 0.02), run("payoff", 0.2))
    assert np.array_equal(run("range", 0.2), run("payoff", 0.2))


def _plain_bandit_mae(seed, **kw):
    # A 1-D bandit with the plain reward -(a - g(x))^2, 8000 steps at N 400: the MAE of
    # the exploit action over 201 inputs.
    ag = xcsrr.XCSRR([[0, 1]], [[0, 1]], seed=seed, N=400, gamma=0.0, **kw)
    rng = np.random.default_rng(seed)

    def g(x):
        return 0.5 + 0.3 * np.sin(2 * np.pi * x)
    for _ in range(8000):
        x = rng.uniform(size=1)
        a = ag.act(x)
        ag.reward(-float((a[0] - g(x[0])) ** 2), done=True)
    X = np.linspace(0, 1, 201)[:, None]
    return float(np.mean(np.abs(ag.predict(X)[:, 0] - g(X[:, 0]))))


def test_epsilon_niche_lets_the_ga_select_precise_actions_under_a_flat_top():
    # The plain reward is flat at its top: every rule near g errs far below 0.02 of the
    # payoff range, and with the global threshold all are equally accurate. Measured with
    # the shared credit (seeds 1-3): 0.0327 / 0.0443 / 0.0225 (mean 0.0332) with the
    # global threshold, 0.0169 / 0.0176 / 0.0155 (0.0167) with epsilon_niche = 2.
    def mae(k, seed):
        return _plain_bandit_mae(seed, epsilon_niche=k, action_credit="shared")
    off = np.mean([mae(0.0, s) for s in (1, 2, 3)])
    on = np.mean([mae(2.0, s) for s in (1, 2, 3)])
    assert on < 0.021 and on < 0.7 * off, (on, off)


def _frozen_rules(credit, reward=None):
    # Seven rules matching every input, actions 0.3 .. 0.7 held still (no GA, no covering,
    # a CACLA step of 1e-9), one cluster, the plain reward -(a - 0.5)^2 (or reward(a, rng))
    # for 4000 steps; the credit alone (no set's own threshold).
    if reward is None:
        def reward(a, rng):
            return -float((a - 0.5) ** 2)
    acts = [0.3, 0.4, 0.45, 0.5, 0.55, 0.6, 0.7]
    ag = xcsrr.XCSRR([[0, 1]], [[0, 1]], seed=1, N=50, gamma=0.0, action_credit=credit,
                     theta_ga=1e9, theta_mna=1, cluster_threshold=10.0, beta_action=1e-9,
                     epsilon_niche=0.0)
    for a in acts:
        ag.insert([0.0], [1.0], [a], prediction=-0.1, error=0.0, fitness=0.1)
    rng = np.random.default_rng(1)
    for _ in range(4000):
        a = ag.act(rng.uniform(size=1))
        ag.reward(reward(a[0], rng), done=True)
    return ag


def test_local_credit_falls_back_to_the_shared_one_where_the_action_explains_nothing():
    # A payoff of pure noise (standard normal, whatever the action): the payoff model's
    # gradient is noise, and the shift it gives is weighted by the share of the payoff's
    # spread the action explains (about 0 here). Measured: the seven predictions span
    # 0.014 (the shared credit 0); with the shift always counted, 0.93.
    pop = _frozen_rules("local", lambda a, rng: float(rng.normal())).population()
    assert np.ptp(pop["prediction_offset"]) < 0.05, pop["prediction_offset"]


def test_local_credit_predicts_each_rules_own_action():
    # Shared credit: every rule of the set learns the payoff of the applied action, so all
    # seven predict the same (measured -0.0011 each). Local credit: each rule's payoff model
    # around the set's mean action carries the payoff to its own action, and its
    # prediction is -(a_j - 0.5)^2 (the payoff is quadratic, so the model is exact; measured
    # within 1e-5).
    for credit in ("shared", "local"):
        pop = _frozen_rules(credit).population()
        own = -(pop["action"][:, 0] - 0.5) ** 2
        pred = pop["prediction_offset"]
        if credit == "shared":
            assert np.ptp(pred) < 1e-4 and np.ptp(own) > 0.039, pred
        else:
            assert np.max(np.abs(pred - own)) < 1e-4, (pred, own)


def _offset_bandit_mae(offset, **kw):
    # The suite's 2-D bandit (its reward 10 (1 - |a - g| / sqrt 2)) plus a constant offset,
    # 10000 steps at N 1000, seed 1: the MAE of the exploit action on 300 inputs.
    ag = xcsrr.XCSRR([[0, 1]] * 2, [[0, 1]] * 2, seed=1, N=1000, gamma=0.0, **kw)
    rng = np.random.default_rng(1001)
    for _ in range(10000):
        x = rng.uniform(size=2)
        a = ag.act(x)
        d = float(np.linalg.norm(a - problems.bandit(x)))
        ag.reward(offset + 10.0 * max(0.0, 1.0 - d / np.sqrt(2.0)), done=True)
    X = np.random.default_rng(12345).uniform(size=(300, 2))
    return float(np.mean(np.abs(ag.predict(X) - np.array([problems.bandit(x) for x in X]))))


def test_local_first_makes_the_local_credit_blind_to_a_payoff_offset():
    # A payoff model started at 0 takes a payoff of -500 as a residual of 500, spread over
    # its action terms, and its residuals (which set the trust) remember it for about a
    # hundred credits. Measured (seed 1): 0.0363 without the offset, 0.0366 with -500;
    # without local_first 0.0345 and 0.0821 (seeds 2, 3: 0.030 -> 0.060, 0.043 -> 0.061).
    base, shifted = _offset_bandit_mae(0.0), _offset_bandit_mae(-500.0)
    assert shifted < 1.25 * base and shifted < 0.045, (base, shifted)
    assert _offset_bandit_mae(-500.0, local_first=False) > 1.5 * base


def test_local_credit_survives_a_save_and_leaves_discrete_actions_unchanged():
    # The payoff models are saved: a copy continues byte for byte like the original.
    ag = _frozen_rules("local")
    twin = xcsrr.XCSRR.from_bytes(ag.to_bytes())
    assert twin.to_bytes() == ag.to_bytes()
    rng = np.random.default_rng(5)
    for _ in range(200):
        x = rng.uniform(size=1)
        a, b = ag.act(x), twin.act(x)
        assert np.array_equal(a, b)
        ag.reward(-float((a[0] - 0.5) ** 2), done=True)
        twin.reward(-float((b[0] - 0.5) ** 2), done=True)
    assert twin.to_bytes() == ag.to_bytes()
    # Discrete actions are never moved, so they have no local credit: the same steps.
    def run(credit):
        ag = xcsrr.XCSRR([[0, 1]] * 2, [[0, 1]], seed=3, N=200, gamma=0.0, action_levels=2,
                         action_credit=credit)
        rng = np.random.default_rng(3)
        out = []
        for _ in range(2000):
            x = rng.uniform(size=2)
            a = ag.act(x)
            ag.reward(float(a[0] == (x[0] > 0.5)), done=True)
            out.append(a[0])
        return np.array(out), ag.population()["prediction"]
    (a1, p1), (a2, p2) = run("shared"), run("local")
    assert np.array_equal(a1, a2) and np.array_equal(p1, p2)


def test_epsilon_niche_trust_keeps_the_sets_own_threshold_where_the_payoff_models_hold():
    # Local credit with each set's own threshold, that threshold taken only where the set's
    # payoff models explain the payoff's spread (mean trust >= 0.2). A 0/1 step payoff
    # leaves the models noise: the sets keep e0 and the run is that of epsilon_niche = 0
    # (the set's own threshold alone changes it: 65 macro-classifiers against 58; the
    # clipped volume covering it was measured with: the shifted one at r0 0.1 lets the
    # gate pass once; so do the GA's mates from [M], mate_trust, which this 0/1 payoff opens).
    def step(**kw):
        ag = xcsrr.XCSRR([[0, 1]], [[0, 1]], seed=2, N=200, gamma=0.0, action_credit="local",
                         cover_spread="volume", r0=0.2, mate_trust=0.0, **kw)
        rng = np.random.default_rng(2)
        for _ in range(3000):
            x = rng.uniform(size=1)
            a = ag.act(x)
            ag.reward(float((a[0] > 0.5) == (x[0] > 0.5)), done=True)
        return ag.population()["fitness"]
    off, gated, niche = step(epsilon_niche=0.0), \
        step(epsilon_niche=2.0, epsilon_niche_trust=0.2), \
        step(epsilon_niche=2.0, epsilon_niche_trust=0.0)
    assert np.array_equal(off, gated) and not np.array_equal(off, niche)
    # The plain reward -(a - g(x))^2 of the epsilon_niche test above, where the models hold:
    # the sets' own thresholds act. Measured (seeds 1-3, MAE) with the payoff models
    # started at 0 (local_first off, as the gate was measured): 0.0142 / 0.0155 / 0.0135
    # (0.0144) gated, 0.0296 / 0.0237 / 0.0303 (0.0279) with local credit alone; with
    # local_first (the default) the local credit alone improves: 0.0168 gated, 0.0224 alone.
    def mae(seed, **kw):
        return _plain_bandit_mae(seed, action_credit="local", local_first=False, **kw)
    alone = np.mean([mae(s, epsilon_niche=0.0) for s in (1, 2, 3)])
    on = np.mean([mae(s, epsilon_niche=2.0, epsilon_niche_trust=0.2) for s in (1, 2, 3)])
    assert on < 0.018 and on < 0.7 * alone, (on, alone)


def test_best_action_map_shrinks_the_match_sets_and_survives_a_save():
    # The 3-in/3-out bench map at N 600, 6000 steps (seed 1): with the best-action
    # deletion the match sets are smaller (measured 64.7 against 82.5 matched rules over
    # 200 test inputs; mean share 0.24) and the shares fall below 1; off, every share
    # stays 1.
    def run(k):
        ag = xcsrr.XCSRR([[0, 1]] * 3, [[0, 1]] * 3, seed=1, N=600, best_action_deletion=k)
        rng = np.random.default_rng(0)
        for _ in range(6000):
            x = rng.uniform(size=3)
            a = ag.act(x)
            ag.reward(10.0 * max(0.0, 1.0 - np.linalg.norm(a - problems.bench(x)) / 3 ** 0.5),
                      done=True)
        test = np.random.default_rng(1).uniform(size=(200, 3))
        m = 0
        for x in test:
            ag.act(x, explore=False, learn=False)
            m += ag.stats()["match_size"]
        return ag, m / 200
    on, m_on = run(10.0)
    off, m_off = run(0.0)
    assert np.all(off.population()["best_action"] == 1.0)
    best = on.population()["best_action"]
    assert best.min() >= 0.0 and best.max() <= 1.0 and best.mean() < 0.9
    assert m_on < 0.9 * m_off, (m_on, m_off)
    back = xcsrr.XCSRR.from_bytes(on.to_bytes())
    assert np.array_equal(back.population()["best_action"], best)
    assert back.to_bytes() == on.to_bytes()


def _by_lower(ag):
    pop = ag.population()
    return {round(float(lo), 3): int(n) for lo, n in zip(pop["lower"][:, 0], pop["numerosity"])}


@pytest.mark.parametrize("where", ["set", "ga"])
def test_subsumption_needs_a_condition_containing_the_other(bare_agent, where):
    # An accurate, experienced rule subsumes only rules whose interval it contains:
    # [0, 0.65] absorbs [0.45, 0.55], never the overlapping [0.4, 1] (more_general with
    # an "and" of its two refusals let it).
    if where == "set":
        ag = bare_agent(set_subsumption=True, theta_sub=5)
    else:  # the GA's children: copies of [0.4, 1] (the fitter; no crossover or mutation)
        ag = bare_agent(ga_subsumption=True, theta_sub=5, theta_ga=0, chi=0.0, mu=0.0,
                        selection="tournament", tau=1.0, N=100)
    ag.insert([0.0], [0.65], [0.5], prediction=5.0, error=0.0, fitness=0.01, experience=100)
    ag.insert([0.4], [1.0], [0.5], prediction=5.0, error=0.0, fitness=1.0, experience=1)
    if where == "set":
        ag.insert([0.45], [0.55], [0.5], prediction=5.0, error=0.0, fitness=0.01,
                  experience=1)
    ag.act([0.5], explore=False)
    ag.reward(5.0, done=True)
    got = _by_lower(ag)
    if where == "set":
        assert got == {0.0: 2, 0.4: 1}
    else:  # the children are absorbed by their identical parent, not subsumed
        assert got == {0.0: 1, 0.4: 3}


def test_tournament_picks_the_fittest_per_micro_classifier(bare_agent):
    # With tau = 1 every rule enters; the fittest per micro-classifier is both parents, and
    # its copies (no crossover, no mutation) are absorbed into it.
    for fits, winner in (((0.9, 0.1), 0.0), ((0.1, 0.9), 0.2)):
        ag = bare_agent(theta_ga=0, chi=0.0, mu=0.0, selection="tournament", tau=1.0, N=100)
        ag.insert([0.0], [1.0], [0.5], prediction=5.0, error=0.0, fitness=fits[0])
        ag.insert([0.2], [0.8], [0.5], prediction=5.0, error=0.0, fitness=fits[1])
        ag.act([0.5], explore=False)
        ag.reward(5.0, done=True)
        got = _by_lower(ag)
        assert got[winner] == 3 and sum(got.values()) == 4, got


def one_ga_event(ag, lo, hi, error=0.0):
    """An experienced rule [lo, hi] (action 0.5, prediction 5) and one exploit step on it
    whose credit runs the GA (theta_ga 0): the population after, and the mask of every
    rule but the parent."""
    ag.insert([lo], [hi], [0.5], prediction=5.0, error=error, fitness=1.0, experience=100)
    ag.act([0.5], explore=False)
    ag.reward(5.0, done=True)
    pop = ag.population()
    return pop, ~((pop["lower"][:, 0] == lo) & (pop["upper"][:, 0] == hi))


@pytest.mark.parametrize("error,absorbed", [(0.0, True), (5.0, False)])
def test_absorb_accurate_spares_the_near_children_of_an_inaccurate_rule(bare_agent, error,
                                                                        absorbed):
    # One experienced rule [0.2, 0.8]; the GA copies it twice and moves every bound by at
    # most 0.01 (width 0.6: within absorb_radius 0.1 of it). Without absorb_accurate both
    # near children are absorbed whatever its error; with it only an accurate rule (error
    # below e0 = 0.2) absorbs them, and the children of an inaccurate one (error 5) enter.
    def run(on):
        ag = bare_agent(theta_ga=0, chi=0.0, mu=1.0, m=0.01, absorb_radius=0.1,
                        absorb_accurate=on, N=100)
        pop, _ = one_ga_event(ag, 0.2, 0.8, error=error)
        return len(pop["numerosity"]), int(pop["numerosity"].sum())
    assert run(False) == (1, 3)
    assert run(True) == ((1, 3) if absorbed else (3, 3))


@pytest.mark.parametrize("decades", [0.0, 2.0])
def test_m_decades_draws_the_mutation_step_on_a_log_scale(bare_agent, decades):
    # One GA run per seed on an experienced rule [0.3, 0.7]; mu = 1 moves both bounds of
    # both children (no crossover), m = 0.1, so no bound reaches the input bounds. Uniform
    # steps (m_decades 0): |step| ~ U(0, 0.1), a tenth of them below 0.01. Two decades:
    # |step| = 0.1 10^(-2u), every one in [0.001, 0.1] and half of them below 0.01.
    steps = []
    for seed in range(60):
        ag = bare_agent(theta_ga=0, chi=0.0, mu=1.0, m=0.1, m_decades=decades, N=100,
                        seed=seed, m_adapt=0.0)
        pop, kids = one_ga_event(ag, 0.3, 0.7)
        assert int(pop["numerosity"][kids].sum()) == 2
        steps += list(np.abs(pop["lower"][kids, 0] - 0.3)) + list(np.abs(pop["upper"][kids, 0]
                                                                          - 0.7))
    steps = np.array(steps)
    assert len(steps) == 240 and steps.max() <= 0.1 + 1e-12
    small = float(np.mean(steps < 0.01))
    if decades:
        assert steps.min() >= 0.001 - 1e-12
        assert 0.38 < small < 0.62, small
    else:
        assert small < 0.2, small


@pytest.mark.parametrize("tau", [0.0, 1.0])
def test_m_adapt_mutates_each_child_by_its_own_step(bare_agent, tau):
    # One GA run per seed on an experienced rule [0.3, 0.7], mu = 1, no crossover, m = 0.1.
    # Off (m_adapt 0) every child's step is m and a bound moves by U(-0.1, 0.1). tau 1:
    # a child's step is its parent's (covering's m) times exp(N(0, 1)) clipped to
    # [0.001, 0.1], so about half the children take a finer step than m, and each of its
    # bounds moves by at most its own step (about half of it on average).
    ratios, fine = [], 0
    for seed in range(60):
        ag = bare_agent(theta_ga=0, chi=0.0, mu=1.0, m=0.1, m_adapt=tau, N=100, seed=seed)
        pop, kids = one_ga_event(ag, 0.3, 0.7)
        assert np.all(pop["mutation_step"][~kids] == 0.1)  # the parent's: covering's m
        assert int(pop["numerosity"][kids].sum()) == 2
        step = pop["mutation_step"][kids]
        assert np.all((step >= 0.001) & (step <= 0.1))
        fine += int(np.sum(step < 0.099))
        for lo, hi, s in zip(pop["lower"][kids, 0], pop["upper"][kids, 0], step):
            ratios += [abs(lo - 0.3) / s, abs(hi - 0.7) / s]
    ratios = np.array(ratios)
    assert ratios.max() <= 1.0 + 1e-9
    assert 0.4 < ratios.mean() < 0.6, ratios.mean()
    if tau:
        assert 40 < fine < 80, fine
    else:
        assert fine == 0


def test_m_adapt_steps_are_inherited_over_generations():
    # A GA run every step on a 1-D problem: children's steps descend from their parents',
    # so after many generations some lie several log-normal draws below m. From covering's
    # m a single draw (tau 0.5) would put about 0.1% of them below m exp(-3 tau) = 0.022
    # (N(0, 1) < -3); inherited, 9% of the micro-classifiers are there after 6000 steps.
    def run(tau):
        ag = xcsrr.XCSRR([[0.0, 1.0]], [[0.0, 1.0]], seed=4, N=200, theta_ga=0, m=0.1,
                         m_adapt=tau, absorb_radius=0.0)
        rng = np.random.default_rng(4)
        for _ in range(6000):
            x = rng.uniform(size=1)
            a = ag.act(x)
            ag.reward(1.0 if (a[0] > 0.5) == (x[0] > 0.5) else 0.0, done=True)
        return ag.population()
    off, on = run(0.0), run(0.5)
    assert np.all(off["mutation_step"] == 0.1)
    step = np.repeat(on["mutation_step"], on["numerosity"])
    assert step.min() >= 0.001 and step.max() <= 0.1
    assert np.mean(step < 0.1 * np.exp(-3 * 0.5)) > 0.04, np.percentile(step, [10, 50, 90])


@pytest.mark.parametrize("on", [False, True])
def test_m_adapt_absorb_lets_the_refinements_of_fine_steps_enter(bare_agent, on):
    # An experienced rule [0.2, 0.8] (width 0.6), absorb_radius 0.1: a child within 0.06
    # of each bound is absorbed. m 0.1, tau 1: half the children step finer than 0.06,
    # so they move their bounds by less and are always absorbed, unless m_adapt_absorb
    # shrinks their radius to 0.1 s / m widths (0.6 s of the range: a child whose larger
    # bound move exceeds 0.6 of its step, about 64% of them, enters).
    fine_in = 0
    for seed in range(40):
        ag = bare_agent(theta_ga=0, chi=0.0, mu=1.0, m=0.1, m_adapt=1.0, absorb_radius=0.1,
                        m_adapt_absorb=on, N=100, seed=seed)
        pop, kids = one_ga_event(ag, 0.2, 0.8)
        fine_in += int(np.sum(kids & (pop["mutation_step"] < 0.06)))
    if on:
        assert fine_in > 10, fine_in
    else:
        assert fine_in == 0


@pytest.mark.parametrize("exp,floor,rate", [(99, 0.0, 0.15), (99, 0.02, 0.02),
                                            (29, 0.02, 1 / 30), (1, 0.02, 0.15)])
def test_beta_action_min_falls_with_the_rule_experience(bare_agent, exp, floor, rate):
    # CACLA moves a constant action toward the applied (noisy) one by the rate: beta_action
    # (0.15) when beta_action_min is 0, else max(beta_action_min, min(0.15, 1 / exp)), exp
    # counted with this credit (99 + 1, 29 + 1, 1 + 1).
    ag = bare_agent(action_update="cacla", action_noise=0.1, noise_share=1.0,
                    beta_action_min=floor)
    ag.insert([0.0], [1.0], [0.5], prediction=0.0, error=0.0, fitness=1.0, experience=exp)
    applied = ag.act([0.5], explore=True)[0]
    ag.reward(1.0, done=True)
    moved = ag.population()["action"][0, 0]
    assert abs(applied - 0.5) > 1e-3
    assert near((moved - 0.5) / (applied - 0.5), rate, 1e-9), (moved, applied)


def test_test_experience_discounts_young_rules_at_test_decisions_only(bare_agent):
    # Two clusters at x: A (action 0.2) holds an experienced rule predicting 8 and a new
    # one predicting 2, B (action 0.8) an experienced rule predicting 6, all of fitness
    # 0.5. Eq. 1 gives A (8 + 2) / 2 = 5 < 6: B. With K = 100 the new rule votes with
    # (0 + 1) / 100 of its fitness: A (8 * 0.5 + 2 * 0.005) / 0.505 = 7.94 > 6: A; the
    # experienced rules (exp + 1 >= K) keep their whole vote. A learning decision
    # (learn=True) reads Eq. 1 unchanged.
    def agent(**kw):
        ag = bare_agent(**kw)
        ag.insert([0.0], [1.0], [0.2], prediction=8.0, fitness=0.5, experience=99)
        ag.insert([0.0], [1.0], [0.2], prediction=2.0, fitness=0.5, experience=0)
        ag.insert([0.0], [1.0], [0.8], prediction=6.0, fitness=0.5, experience=99)
        return ag
    assert near(agent().predict([[0.5]]), [[0.8]])
    assert near(agent(test_experience=1.0).predict([[0.5]]), [[0.8]])  # K <= 1: off
    ag = agent(test_experience=100.0)
    assert near(ag.predict([[0.5]]), [[0.2]])
    assert near(ag.act([0.5], explore=False, learn=False), [0.2])
    # K = 12: the new rule votes 1/12, A (4 + 2 / 24) / (0.5 + 0.5 / 12) = 7.54 > 6.
    assert near(agent(test_experience=12.0).predict([[0.5]]), [[0.2]])
    # K = 1.5: the new rule votes 2/3, A (4 + 2/3) / (5/6) = 5.6 < 6: B.
    assert near(agent(test_experience=1.5).predict([[0.5]]), [[0.8]])
    assert near(ag.act([0.5], explore=False), [0.8])  # a learning decision: Eq. 1
    with pytest.raises(ValueError, match="test_experience"):
        xcsrr.Params(test_experience=-1.0)


def test_explore_thin_draws_the_thin_clusters_on_random_explore_steps(bare_agent):
    # Three clusters at x of fitness 0.6, 0.3 and 0.1 (actions 0.1, 0.5, 0.9), every
    # explore step random (epsilon 1): uniform, a third each; with explore_thin q the
    # weights (share + 0.01)^-q, at q = 1 1/0.61, 1/0.31, 1/0.11: 0.118, 0.232, 0.651.
    def shares(q):
        ag = bare_agent(exploration="epsilon", epsilon=1.0, explore_thin=q)
        for a, f in ((0.1, 0.6), (0.5, 0.3), (0.9, 0.1)):
            ag.insert([0.0], [1.0], [a], prediction=5.0, fitness=f)
        acts = np.array([ag.act([0.5], learn=False)[0] for _ in range(6000)])
        return [float(np.mean(np.isclose(acts, a))) for a in (0.1, 0.5, 0.9)]
    assert np.allclose(shares(0.0), [1 / 3] * 3, atol=0.03)
    assert np.allclose(shares(1.0), [0.118, 0.232, 0.651], atol=0.03)
    with pytest.raises(ValueError, match="explore_thin"):
        xcsrr.Params(explore_thin=-1.0)


def test_test_support_prior_shrinks_thin_clusters_at_test_decisions_only(bare_agent):
    # At x = 0.6 cluster A (action 0.1) is one rule predicting 12 of fitness 0.01, B
    # (action 0.9) two rules predicting 9.6 of fitness 0.5; payoffs 10 and 0 credited
    # first to a rule elsewhere (the prior's payoff, the lowest credited, is 0). Eq. 1: A.
    # With test_support_prior s a test decision reads a cluster of fitness sum F and
    # prediction p as F p / (F + s 1.01): s = 0.01, A 0.12 / 0.0201 = 5.97 against B 9.6 /
    # 1.0101 = 9.50: B; s = 1e-4, A 0.12 / 0.010101 = 11.88: A still. A learning decision
    # reads no prior (support_prior 0).
    def agent(**kw):
        ag = bare_agent(**kw)
        ag.insert([0.0], [0.05], [0.5], prediction=5.0, fitness=0.5)
        ag.insert([0.2], [1.0], [0.1], prediction=12.0, fitness=0.01)
        for _ in range(2):
            ag.insert([0.2], [1.0], [0.9], prediction=9.6, fitness=0.5)
        for r in (10.0, 0.0):
            ag.act([0.01])
            ag.reward(r, done=True)
        return ag
    assert near(agent().predict([[0.6]]), [[0.1]])
    ag = agent(test_support_prior=0.01)
    assert near(ag.predict([[0.6]]), [[0.9]])
    assert near(ag.act([0.6], explore=False, learn=False), [0.9])
    assert near(agent(test_support_prior=1e-4).predict([[0.6]]), [[0.1]])
    assert near(ag.act([0.6], explore=False), [0.1])  # a learning decision: no prior
    # Added to support_prior at test: each of 0.002 alone leaves A (0.12 / 0.01202 = 9.98
    # against 9.58), the two together read 0.004 (0.12 / 0.01404 = 8.55 against 9.56: B);
    # the learning decision reads support_prior's 0.002 alone (A).
    assert near(agent(support_prior=0.002).predict([[0.6]]), [[0.1]])
    assert near(agent(test_support_prior=0.002).predict([[0.6]]), [[0.1]])
    both = agent(support_prior=0.002, test_support_prior=0.002)
    assert near(both.predict([[0.6]]), [[0.9]])
    assert near(both.act([0.6], explore=False), [0.1])
    with pytest.raises(ValueError, match="test_support_prior"):
        xcsrr.Params(test_support_prior=-1.0)


def test_noise_steps_greedy_leaves_a_random_draws_action_as_it_is(bare_agent):
    # Two rules over the whole input: A (action 0.2, prediction 8), the best cluster, and B
    # (0.8, prediction 2). Every explore step draws a cluster at random (epsilon 1), noise
    # 0.05 of the range; test steps (learn=False) leave the population as it is. With
    # noise_steps "greedy" (an option) a draw of B applies 0.8 exactly and a draw of A
    # its action with noise; with "all" both carry noise (none exactly 0.2 or 0.8).
    def applied(mode):
        ag = bare_agent(exploration="epsilon", epsilon=1.0, action_noise=0.05,
                        noise_steps=mode)
        ag.insert([0.0], [1.0], [0.2], prediction=8.0, fitness=0.5)
        ag.insert([0.0], [1.0], [0.8], prediction=2.0, fitness=0.5)
        return np.array([ag.act([0.5], explore=True, learn=False)[0] for _ in range(400)])
    greedy, every = applied("greedy"), applied("all")
    exact_b = np.isclose(greedy, 0.8, rtol=0, atol=1e-12)
    assert 150 < exact_b.sum() < 250  # half the draws
    assert np.all(np.abs(greedy[~exact_b] - 0.2) < 0.25)
    assert not np.any(np.isclose(greedy[~exact_b], 0.2, rtol=0, atol=1e-12))
    assert not np.any(np.isclose(every, 0.8, rtol=0, atol=1e-12) |
                      np.isclose(every, 0.2, rtol=0, atol=1e-12))


def test_support_target_mean_shrinks_toward_the_match_sets_mean_value(bare_agent):
    # Three clusters at x = 0.6: A (action 0.1) one rule predicting 12 of fitness 0.01, B
    # (0.9) one of 9.6 at 0.5, C (0.5) one of 2 at 0.5; payoffs 10 and 0 credited first
    # elsewhere. [M]'s mean value m = (0.12 + 4.8 + 1) / 1.01 = 5.861. With
    # test_support_prior s and support_target "mean" a cluster of fitness sum F and
    # prediction p reads (F p + s 1.01 m) / (F + s 1.01): s = 0.01, A (0.12 + 0.0592) /
    # 0.0201 = 8.92 against B (4.8 + 0.0592) / 0.5101 = 9.53: B; s = 1e-4, A 11.94: A.
    # Toward the lowest payoff (0, "lowest") at s = 0.01: A 5.97, B 9.41: B; at s = 1e-4
    # A 11.88: A. With only A and B, m = 4.92 / 0.51 = 9.647 lies near B's value and A,
    # above it, keeps the choice under "mean" at any s (s = 1: A (0.12 + 0.51 m) / 0.52 =
    # 9.69 > B (4.8 + 0.51 m) / 1.01 = 9.62), where "lowest" gives B (A 0.12 / 0.52 = 0.23).
    def agent(clusters=3, **kw):
        ag = bare_agent(**kw)
        ag.insert([0.0], [0.05], [0.5], prediction=5.0, fitness=0.5)
        ag.insert([0.2], [1.0], [0.1], prediction=12.0, fitness=0.01)
        ag.insert([0.2], [1.0], [0.9], prediction=9.6, fitness=0.5)
        if clusters == 3:
            ag.insert([0.2], [1.0], [0.5], prediction=2.0, fitness=0.5)
        for r in (10.0, 0.0):
            ag.act([0.01])
            ag.reward(r, done=True)
        return ag
    for target in ("mean", "lowest"):
        assert near(agent(test_support_prior=0.01, support_target=target).predict([[0.6]]),
                    [[0.9]])
        assert near(agent(test_support_prior=1e-4, support_target=target).predict([[0.6]]),
                    [[0.1]])
    assert near(agent(2, test_support_prior=1.0, support_target="mean").predict([[0.6]]),
                [[0.1]])
    assert near(agent(2, test_support_prior=1.0, support_target="lowest").predict([[0.6]]),
                [[0.9]])
    with pytest.raises(ValueError, match="support_target"):
        xcsrr.Params(support_target="median")


def test_clip_test_clips_the_test_decisions_and_leaves_learning_alone():
    # The real 6-multiplexer, 20k explore trials: the same population with clip_test on
    # and off (learning reads unclipped predictions either way), and the clipped test
    # decisions more accurate on 2000 held-out inputs: a child's linear prediction, fitted
    # at a few inputs, extrapolates above the payoff 1 and outbids an established cluster
    # at 1 (measured 0.9515 against 0.944, with the shared credit, the fixed mutation
    # step, the whole fitness voting at test, the clipped volume covering, noise on half the
    # explore steps and the best-supported cluster within one error threshold it was chosen
    # under; with the shifted covering at r0 0.1: 0.9275 against 0.926).
    def run(clip):
        ag = xcsrr.XCSRR([[0, 1]] * 6, [[0, 1]], seed=1, N=2000, gamma=0.0, clip_test=clip,
                         action_credit="shared", epsilon_niche=0.0, m_adapt=0.0,
                         test_experience=0.0, cover_spread="volume", r0=0.2,
                         noise_share=0.5, support_margin=1.0)
        for x in np.random.default_rng(2001).uniform(size=(20000, 6)):
            a = ag.act(x)
            ag.reward(1.0 if int(a[0] > 0.5) == problems.mux6(x) else 0.0, done=True)
        return ag
    on, off = run(True), run(False)
    pop_on, pop_off = on.population(), off.population()
    assert all(np.array_equal(pop_on[k], pop_off[k]) for k in pop_on)
    test = np.random.default_rng(99).uniform(size=(2000, 6))
    truth = np.array([problems.mux6(x) for x in test])
    acc = [np.mean((ag.predict(test)[:, 0] > 0.5) == truth) for ag in (on, off)]
    assert acc[0] - acc[1] >= 0.004, acc


def test_explore_ipw_weighs_each_credited_error_by_its_choice_probability(bare_agent):
    # Cluster A (action 0.2, prediction 8) is the greedy choice over B (action 0.8,
    # prediction 2); epsilon 0.5 over two clusters: a random draw takes each with
    # probability pr = 0.25, so A is chosen with pc = 0.75 and B with 0.25. Payoff 10, rate
    # beta 0.15 (experience 99): A's prediction 8.3, its error 0.15 w 1.7 with w = (0.25 /
    # 0.75)^q; B's prediction 3.2, its error 0.15 * 6.8 (w = 1) whatever q.
    seen = set()
    for seed in range(1, 9):
        for q in (0.0, 0.5, 1.0):
            ag = bare_agent(exploration="epsilon", epsilon=0.5, explore_ipw=q, seed=seed)
            ag.insert([0.0], [1.0], [0.2], prediction=8.0, error=0.0, fitness=0.5,
                      experience=99)
            ag.insert([0.0], [1.0], [0.8], prediction=2.0, error=0.0, fitness=0.5,
                      experience=99)
            a = ag.act([0.5])[0]
            ag.reward(10.0, done=True)
            pop = ag.population()
            j = int(np.argmin(np.abs(pop["action"][:, 0] - a)))
            w = (1.0 / 3.0) ** q if a < 0.5 else 1.0
            dev = 1.7 if a < 0.5 else 6.8
            assert near(pop["error"][j], 0.15 * w * dev)
            assert near(pop["error"][1 - j], 0.0)
            seen.add(a < 0.5)
    assert seen == {True, False}
    # A learning step that does not explore weighs nothing.
    ag = bare_agent(exploration="epsilon", epsilon=0.5, explore_ipw=1.0)
    ag.insert([0.0], [1.0], [0.2], prediction=8.0, error=0.0, fitness=0.5, experience=99)
    ag.insert([0.0], [1.0], [0.8], prediction=2.0, error=0.0, fitness=0.5, experience=99)
    ag.act([0.5], explore=False)
    ag.reward(10.0, done=True)
    assert near(ag.population()["error"][0], 0.15 * 1.7)
    with pytest.raises(ValueError, match="explore_ipw"):
        xcsrr.Params(explore_ipw=2.0)


def _ipw_error_weights(bare_agent, fitness, low_weight, **options):
    # Two rules, A (action 0.2, prediction 8) and B (0.8, prediction 2), of the given
    # fitnesses; the episode ends with payoff 10 after the first act: the chosen rule's
    # error is 0.15 times its weight times |10 - prediction| (1.7 for A, 6.8 for B), A's
    # weight low_weight and B's 1. Both choices must be seen over the seeds.
    seen = set()
    for seed in range(1, 9):
        ag = bare_agent(exploration="epsilon", epsilon=0.5, explore_ipw=1.0, seed=seed,
                        **options)
        ag.insert([0.0], [1.0], [0.2], prediction=8.0, error=0.0, fitness=fitness[0],
                  experience=99)
        ag.insert([0.0], [1.0], [0.8], prediction=2.0, error=0.0, fitness=fitness[1],
                  experience=99)
        a = ag.act([0.5])[0]
        ag.reward(10.0, done=True)
        pop = ag.population()
        j = int(np.argmin(np.abs(pop["action"][:, 0] - a)))
        w, dev = (low_weight, 1.7) if a < 0.5 else (1.0, 6.8)
        assert near(pop["error"][j], 0.15 * w * dev)
        seen.add(a < 0.5)
    assert seen == {True, False}


def test_explore_ipw_weighs_the_sets_of_n_step_credit(bare_agent):
    # The same choice as above under credit_window 3: the set waits in the window with
    # its weight and is credited with it when the episode ends (payoff 10).
    _ipw_error_weights(bare_agent, (0.5, 0.5), 1.0 / 3.0, credit_window=3)


def test_explore_ipw_reads_explore_thins_draw(bare_agent):
    # With explore_thin the random draw is not uniform: pr is the chosen cluster's own
    # chance in it. A (action 0.2, prediction 8, fitness 0.8) is the greedy choice over B
    # (0.8, 2, fitness 0.2); explore_thin 1 weighs A 1 / 0.81 and B 1 / 0.21, so the draw
    # takes A with 0.21 / 1.02 of it: pr = 0.5 * 0.2059, pc = pr + 0.5, A's error weight
    # pr / pc = 0.1707 (0.25 / 0.75 = 1/3 read as uniform); B's weight 1.
    pr = 0.5 * 0.21 / 1.02
    _ipw_error_weights(bare_agent, (0.8, 0.2), pr / (pr + 0.5), explore_thin=1.0)


def test_test_experience_optimism_discounts_only_what_a_young_rule_promises(bare_agent):
    # The payoffs credited span 0-10 (two trials at x = 0.05, whose covering rule does not
    # reach x = 0.6). At x = 0.6 cluster A (action 0.2) holds a rule of experience 99
    # predicting 8 and a new one predicting 2, B (action 0.8) one of experience 99
    # predicting 6, fitness 0.5 each; K = 100. The plain discount weighs the new rule
    # 1/100: A (4 + 0.01) / 0.505 = 7.94 > 6, A. Scaled by the place of its prediction in
    # the range (u = 0.2), 1 - 0.99 * 0.2 = 0.802: A (4 + 0.802) / 0.901 = 5.33 < 6, B.
    def agent(**kw):
        ag = bare_agent(test_experience=100.0, **kw)
        for r in (0.0, 10.0):
            ag.act([0.05])
            ag.reward(r, done=True)
        assert ag.population()["upper"].max() < 0.6
        ag.insert([0.3], [1.0], [0.2], prediction=8.0, fitness=0.5, experience=99)
        ag.insert([0.3], [1.0], [0.2], prediction=2.0, fitness=0.5, experience=0)
        ag.insert([0.3], [1.0], [0.8], prediction=6.0, fitness=0.5, experience=99)
        return ag
    assert near(agent().predict([[0.6]]), [[0.2]])
    assert near(agent(test_experience_optimism=True).predict([[0.6]]), [[0.8]])
    # Learning decisions read the whole fitness either way: A (8 + 2) / 2 = 5 < 6, B.
    assert near(agent(test_experience_optimism=True).act([0.6], explore=False), [0.8])


@pytest.mark.parametrize("merge", [0.0, 1.0])
def test_cluster_merge_joins_neighbouring_clusters_of_equal_payoff(bare_agent, merge):
    # Four accurate rules at x: actions 0.1 (prediction 0), 0.5, 0.7 and 0.9 (prediction 1
    # each), four clusters at cluster_threshold 0.1. With cluster_merge the three of
    # payoff 1, neighbours, become one action set (their Eq. 2 mean applied, 0.7); the
    # one of payoff 0 stays apart. An inaccurate rule vouches for nothing (its cluster
    # stays apart, and splits its neighbours), and a cluster of payoff 0 between two of
    # payoff 1 keeps them apart.
    def run(actions, preds, errors, experience=100):
        ag = bare_agent(cluster_merge=merge)
        for a, p, e in zip(actions, preds, errors):
            ag.insert([0.0], [1.0], [a], prediction=p, error=e, fitness=1.0,
                      experience=experience)
        a = ag.act([0.5], explore=False, learn=False)
        return ag.step_stats()["clusters"], float(a[0])
    acc = [0.0] * 4
    clusters, a = run([0.1, 0.5, 0.7, 0.9], [0.0, 1.0, 1.0, 1.0], acc)
    assert clusters == (2 if merge else 4)
    assert a == pytest.approx(0.7 if merge else 0.5)
    clusters, _ = run([0.1, 0.5, 0.7, 0.9], [0.0, 1.0, 1.0, 1.0], [0.0, 0.0, 0.0, 5.0])
    assert clusters == (3 if merge else 4)
    clusters, _ = run([0.1, 0.5, 0.7, 0.9], [0.0, 1.0, 1.0, 1.0], [0.0, 0.0, 5.0, 0.0])
    assert clusters == 4
    clusters, _ = run([0.1, 0.5, 0.7, 0.9], [1.0, 1.0, 0.0, 1.0], acc)
    assert clusters == (3 if merge else 4)
    # Within the tolerance (cluster_merge e0 = 0.2): 1.0 and 1.15 join, 1.0 and 1.5 do not.
    clusters, _ = run([0.3, 0.6], [1.0, 1.15], [0.0, 0.0])
    assert clusters == (1 if merge else 2)
    clusters, _ = run([0.3, 0.6], [1.0, 1.5], [0.0, 0.0])
    assert clusters == 2
    # No chain along a slope: 1.0, 1.15, 1.3 join two by two at most (a group spans K e0).
    clusters, _ = run([0.2, 0.5, 0.8], [1.0, 1.15, 1.3], [0.0, 0.0, 0.0])
    assert clusters == (2 if merge else 3)
    # Young rules (experience up to theta_sub 20) vouch for nothing.
    clusters, _ = run([0.3, 0.6], [1.0, 1.0], [0.0, 0.0], experience=10)
    assert clusters == 2


def test_cluster_merge_keeps_discrete_actions_on_their_levels(bare_agent):
    # Three levels 0, 0.5, 1; the two upper ones pay 1 (accurate, experienced), 0 pays 0.
    # With action_levels each level is its own action set (XCS): cluster_merge joins none,
    # so the applied action is a level (joined, it would be their mean 0.75).
    for merge in (0.0, 1.0):
        ag = bare_agent(action_levels=3, cluster_merge=merge)
        for a, p in ((0.0, 0.0), (0.5, 1.0), (1.0, 1.0)):
            ag.insert([0.0], [1.0], [a], prediction=p, error=0.0, fitness=1.0, experience=100)
        a = ag.act([0.5], explore=False, learn=False)
        assert ag.step_stats()["clusters"] == 3
        assert float(a[0]) in (0.0, 0.5, 1.0)


def test_cluster_merge_truncated_credit_bootstraps_on_the_joined_sets(bare_agent):
    # A rule alone at x = 0.1 (prediction 0, new) is credited r + gamma max PA of x = 0.5,
    # where two accurate clusters predict 1.0 and 1.15 (joined by cluster_merge 1, e0 0.2:
    # one action set of PA 1.075). The truncated episode bootstraps on the same array as
    # the next learning step does: 0.5 * 1.075 with the merge, 0.5 * 1.15 without.
    def credited(merge, truncated):
        ag = bare_agent(gamma=0.5, cluster_merge=merge)
        ag.insert([0.0], [0.2], [0.5], prediction=0.0, error=0.0, fitness=1.0)
        for a, p in ((0.3, 1.0), (0.6, 1.15)):
            ag.insert([0.4], [1.0], [a], prediction=p, error=0.0, fitness=1.0, experience=100)
        ag.act([0.1], explore=False)
        if truncated:
            ag.reward(0.0, truncated=True, next_x=[0.5])
        else:
            ag.reward(0.0)
            ag.act([0.5], explore=False)
        return float(ag.population()["prediction"][0])
    for merge, pa in ((0.0, 1.15), (1.0, 1.075)):
        assert credited(merge, False) == pytest.approx(0.5 * pa)
        assert credited(merge, True) == pytest.approx(0.5 * pa)


@pytest.mark.parametrize("keep_own", [False, True])
def test_bootstrapped_credit_takes_e0_on_every_bootstrapping_path(bare_agent, keep_own):
    # The set S at x = 0.1: A (error 0.01) and B (error 0.05), experienced, predicting the
    # payoff 1 exactly, fitness 0.5 each; e0 0.2. Its own threshold (epsilon_niche 2 times
    # A's error, 0.017 after the update) leaves B inaccurate, and A's fitness rises; e0
    # keeps both accurate and their fitness equal. A terminal credit takes the set's own
    # threshold (also right after a bootstrapped credit of another set: the mark is
    # reset); r + gamma max PA, at the next learning step or at a truncation, takes e0
    # (epsilon_niche_bootstrap: its own threshold too).
    def fitness_gap(path):
        ag = bare_agent(gamma=0.5, epsilon_niche=2.0, epsilon_niche_trust=0.0,
                        epsilon_niche_bootstrap=keep_own)
        for e in (0.01, 0.05):
            ag.insert([0.0], [0.2], [0.5], prediction=1.0, error=e, fitness=0.5,
                      experience=100)
        ag.insert([0.4], [1.0], [0.5], prediction=2.0, error=0.0, fitness=0.5,
                  experience=100)
        if path == "after bootstrap":
            ag.act([0.5], explore=False)
            ag.reward(0.0)
        ag.act([0.1], explore=False)
        if path == "next step":
            ag.reward(0.0)
            ag.act([0.5], explore=False)
        elif path == "truncated":
            ag.reward(0.0, truncated=True, next_x=[0.5])
        else:
            ag.reward(1.0, done=True)
        f = ag.population()["fitness"]
        return float(f[0] - f[1])
    own = pytest.approx(0.15, abs=0.01)   # 0.575 - 0.425
    assert fitness_gap("terminal") == own
    assert fitness_gap("after bootstrap") == own
    for path in ("next step", "truncated"):
        assert fitness_gap(path) == (own if keep_own else pytest.approx(0.0, abs=1e-12))


def test_mate_trust_takes_the_second_parent_from_the_match_set(bare_agent):
    # Two rules over the whole input, one cluster each: A (action 0.2, prediction 8), which
    # every exploit step picks, and B (action 0.8, fitness 0.9), never credited. The GA runs
    # in A's set at every credit. Without mates both parents are A and every child copies
    # its action 0.2: B's action keeps numerosity 1. With mate_trust 1 (the payoff models'
    # trust is 0 < 1 here: a constant payoff) the second parent is drawn from [M], B nine
    # times in ten by roulette, and children carry B's action: numerosity 12 of 42 at
    # action > 0.5 with seed 3 (9-15 with seeds 1-5). mate_binary (the default): the gate
    # opens only while the payoffs are of two values at most; a third (8, 7, 9 in turn)
    # shuts it for good, and mate_binary=False opens it again.
    def high_actions(mate_trust, payoffs=(8.0,), **kw):
        ag = bare_agent(action_update="cacla", action_credit="local", theta_ga=0.0,
                        mate_trust=mate_trust, N=400, **kw)
        ag.insert([0.0], [1.0], [0.2], prediction=8.0, fitness=0.1)
        ag.insert([0.0], [1.0], [0.8], prediction=2.0, fitness=0.9)
        for t in range(20):
            ag.act([0.5], explore=False)
            ag.reward(payoffs[t % len(payoffs)], done=True)
        pop = ag.population()
        return int(pop["numerosity"][pop["action"][:, 0] > 0.5].sum())

    assert high_actions(0.0) == 1
    assert high_actions(1.0) >= 8
    assert high_actions(1.0, (8.0, 0.0)) >= 8
    assert high_actions(1.0, (8.0, 7.0, 9.0)) <= 2
    assert high_actions(1.0, (8.0, 7.0, 9.0), mate_binary=False) >= 8


def test_edge_step_applies_beyond_the_outermost_best_cluster_once_payoffs_bootstrap(bare_agent):
    # At x = 0.5 cluster A (action 0.6, prediction 10) and B (action 0.4, prediction 1),
    # both experienced (no MAM step): the greedy explore step takes A. Before any payoff
    # has bootstrapped the applied action is A's, 0.6; the second act credits the first
    # (r 0 + gamma 0.5 max PA 10: A's prediction 10 -> 9.25, still the best), and from the
    # third on A, the outermost cluster above B, applies 0.6 + k (0.6 - 0.4): k 1 -> 0.8,
    # 0.5 -> 0.7. Test decisions apply A's own action.
    def agent(a=0.6, b=0.4, pa=10.0, pb=1.0, **kw):
        opts = dict(gamma=0.5, exploration="greedy", edge_step=1.0)
        opts.update(kw)
        ag = bare_agent(**opts)
        ag.insert([0.0], [1.0], [a], prediction=pa, fitness=0.5, experience=100.0)
        ag.insert([0.0], [1.0], [b], prediction=pb, fitness=0.5, experience=100.0)
        return ag

    def steps(ag, n=3):
        out = []
        for _ in range(n):
            out.append(float(ag.act([0.5])[0]))
            ag.reward(0.0, done=False)
        return out
    assert near(steps(agent()), [0.6, 0.6, 0.8])
    assert near(steps(agent(edge_step=0.5)), [0.6, 0.6, 0.7])
    assert near(steps(agent(edge_step=0.0)), [0.6, 0.6, 0.6])
    ag = agent()
    steps(ag)
    assert near(ag.act([0.5], explore=False, learn=False), [0.6])
    # Saved and loaded, the bootstrap mark is kept.
    copy = xcsrr.XCSRR.from_bytes(ag.to_bytes())
    assert near(copy.act([0.5]), [0.8]) and near(ag.act([0.5]), [0.8])
    # B the best: below A, the step goes down, 0.4 - (0.6 - 0.4) = 0.2; A at 0.9 clips to
    # the bound 1.0; single-step credit (done) never bootstraps.
    assert near(steps(agent(pa=1.0, pb=10.0)), [0.4, 0.4, 0.2])
    assert near(steps(agent(a=0.9)), [0.9, 0.9, 1.0])
    ag = agent()
    for _ in range(3):
        ag.act([0.5])
        ag.reward(0.0, done=True)
    assert near(ag.act([0.5]), [0.6])
    # Discrete levels (action_levels 3: 0, 0.5, 1) stay on them: A at 0.5 above B at 0
    # would step to 1.
    assert near(steps(agent(a=0.5, b=0.0, action_levels=3)), [0.5, 0.5, 0.5])
    assert near(steps(agent(a=0.5, b=0.0)), [0.5, 0.5, 1.0])
    # A third cluster above A (action 0.8, prediction 2): A is not outermost, no step.
    ag = agent()
    ag.insert([0.0], [1.0], [0.8], prediction=2.0, fitness=0.5, experience=100.0)
    assert near(steps(ag), [0.6, 0.6, 0.6])
    with pytest.raises(ValueError, match="edge_step"):
        xcsrr.Params(edge_step=-1.0)


def test_edge_step_moves_each_action_dimension_where_the_best_is_outermost(bare_agent):
    # Two actions: A (0.6, 0.5) best, B (0.4, 0.7): along the first A is above B, so it
    # steps to 0.6 + 0.2 = 0.8; along the second A is below B, so it steps to 0.5 - 0.2
    # = 0.3.
    ag = xcsrr.XCSRR([[0.0, 1.0]], [[0.0, 1.0], [0.0, 1.0]], gamma=0.5, theta_mna=1,
                     theta_ga=1e9, N=50, seed=3, exploration="greedy", action_noise=0.0,
                     action_update="none", prediction_model="constant",
                     action_model="constant", cluster_by="action", edge_step=1.0,
                     epsilon_units="payoff", epsilon_0=0.2, q_window=1)
    ag.insert([0.0], [1.0], [0.6, 0.5], prediction=10.0, fitness=0.5, experience=100.0)
    ag.insert([0.0], [1.0], [0.4, 0.7], prediction=1.0, fitness=0.5, experience=100.0)
    out = []
    for _ in range(3):
        out.append(ag.act([0.5]))
        ag.reward(0.0, done=False)
    assert near(out[0], [0.6, 0.5]) and near(out[1], [0.6, 0.5])
    assert near(out[2], [0.8, 0.3])


def test_q_window_credits_the_discounted_rewards_of_its_window_where_gamma_is_above_0(
        bare_agent):
    # One rule (prediction 10, experience 100: beta 0.15) and gamma 0.5. With q_window 2
    # the first set waits for its second reward: after act, r 1, act, r 2, act it is
    # credited with 1 + 0.5 * 2 + 0.25 * max PA 10 = 4.5 (prediction 10 + 0.15 (4.5 - 10)
    # = 9.175); one-step credit (q_window 1) credits 1 + 0.5 * 10 = 6 at the second act
    # (9.4) and 2 + 0.5 * 9.4 = 6.7 at the third (8.995).
    def run(**kw):
        ag = bare_agent(gamma=0.5, **kw)
        ag.insert([0.0], [1.0], [0.6], prediction=10.0, fitness=0.5, experience=100.0)
        out = []
        for r in (1.0, 2.0, None):
            ag.act([0.5])
            out.append(float(ag.population()["prediction"][0]))
            if r is not None:
                ag.reward(r, done=False)
        return out
    assert near(run(q_window=2), [10.0, 10.0, 9.175])
    assert near(run(q_window=1), [10.0, 9.4, 8.995])
    # credit_window 3 is read instead: no set has its three rewards yet.
    assert near(run(q_window=2, credit_window=3), [10.0, 10.0, 10.0])
    # gamma 0 reads credit_window alone: each reward credited at once (10 + 0.15 (1 - 10)).
    ag = bare_agent(gamma=0.0, q_window=2)
    ag.insert([0.0], [1.0], [0.6], prediction=10.0, fitness=0.5, experience=100.0)
    ag.act([0.5])
    ag.reward(1.0, done=False)
    assert near(ag.population()["prediction"], [8.65])
    # An episode's end credits what the set has: r 1 alone.
    ag = bare_agent(gamma=0.5, q_window=2)
    ag.insert([0.0], [1.0], [0.6], prediction=10.0, fitness=0.5, experience=100.0)
    ag.act([0.5])
    ag.reward(1.0, done=True)
    assert near(ag.population()["prediction"], [8.65])
    with pytest.raises(ValueError, match="q_window"):
        xcsrr.Params(q_window=0)


def test_q_window_runs_through_exploration(bare_agent):
    # Two clusters, A (action 0.6, prediction 10) the greedy one and B (0.2, prediction
    # 1), every explore choice a random one (epsilon 1). Where the second decision takes
    # B (a non-greedy one), the first set still waits for its second reward: no
    # prediction moves (Watkins's cut, as credit_window's windows take at credit_cut 0,
    # would credit it there).
    seen = 0
    for seed in range(40):
        ag = bare_agent(gamma=0.5, q_window=2, exploration="epsilon", epsilon=1.0, seed=seed)
        ag.insert([0.0], [1.0], [0.6], prediction=10.0, fitness=0.5, experience=100.0)
        ag.insert([0.0], [1.0], [0.2], prediction=1.0, fitness=0.5, experience=100.0)
        ag.act([0.5])
        ag.reward(1.0, done=False)
        before = ag.population()["prediction"].copy()
        if near(ag.act([0.5]), [0.2]):
            seen += 1
            assert near(ag.population()["prediction"], before)
    assert seen >= 5
