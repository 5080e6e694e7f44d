# SPDX-License-Identifier: MIT
"""Hand-computed checks of the XCSRR formulas on tiny populations."""
import numpy as np
import pytest
import xcsrr
from conftest import near
from xcsrr.agent import CreditDroppedWarning


def test_mam_prediction_and_error(bare_agent):
    ag = bare_agent(beta=0.2)
    ag.insert([0.0], [1.0], [0.5], prediction=3.0, error=0.02, fitness=0.01)
    p, e = 3.0, 0.02
    for k, r in enumerate([10.0, 4.0, 7.0, 1.0, 9.0, 2.0, 8.0], start=1):
        ag.act([0.3])
        ag.reward(r, done=True)
        lr = 1.0 / k if k < 1.0 / 0.2 else 0.2
        p = p + lr * (r - p)
        e = e + lr * (abs(r - p) - e)
        pop = ag.population()
        assert near(pop["prediction"][0], p) and near(pop["error"][0], e)
        assert pop["experience"][0] == k
    # Exactly 1/beta = 5 experiences switches to beta (5 < 5 is false).
    assert k >= 5


def test_set_size_estimate_uses_numerosity(bare_agent):
    ag = bare_agent()
    ag.insert([0.0], [1.0], [0.5], numerosity=3)
    ag.insert([0.0], [1.0], [0.51], numerosity=2)
    ag.act([0.5])
    ag.reward(5.0, done=True)
    # exp = 1 -> as = as + (5 - as) / 1 = 5 for both.
    assert np.all(ag.population()["set_size"] == 5.0)


def test_accuracy_and_fitness_sharing(bare_agent):
    e0, alpha, nu, beta = 0.2, 0.1, 5.0, 0.15
    # XCS's shared credit and one threshold e0 for every set (the defaults' local credit and
    # set thresholds have tests of their own, tests/test_mechanisms.py).
    ag = bare_agent(epsilon_0=e0, alpha=alpha, nu=nu, beta=beta, action_credit="shared",
                    epsilon_niche=0.0)
    # Two rules in one cluster; experience high so the learning rate is beta.
    ag.insert([0.0], [1.0], [0.50], prediction=5.0, error=0.0, fitness=0.3, experience=100,
              numerosity=2)
    ag.insert([0.0], [1.0], [0.52], prediction=3.0, error=2.0, fitness=0.6, experience=100,
              numerosity=1)
    ag.act([0.5], explore=False)
    R = 5.0
    ag.reward(R, done=True)
    p1 = 5.0 + beta * (R - 5.0)
    e1 = 0.0 + beta * (abs(R - p1) - 0.0)
    p2 = 3.0 + beta * (R - 3.0)
    e2 = 2.0 + beta * (abs(R - p2) - 2.0)
    k1 = 1.0 if e1 < e0 else alpha * (e1 / e0) ** -nu
    k2 = 1.0 if e2 < e0 else alpha * (e2 / e0) ** -nu
    s = k1 * 2 + k2 * 1
    f1 = 0.3 + beta * (k1 * 2 / s - 0.3)
    f2 = 0.6 + beta * (k2 * 1 / s - 0.6)
    pop = ag.population()
    order = np.argsort(pop["action"][:, 0])
    assert near(pop["prediction"][order], [p1, p2])
    assert near(pop["error"][order], [e1, e2])
    assert near(pop["fitness"][order], [f1, f2])


def test_table2_as_printed_uses_beta_gamma_and_signed_error(bare_agent):
    ag = bare_agent(table2="paper", beta=0.5, gamma=0.0, epsilon_0=0.2)
    ag.insert([0.0], [1.0], [0.5], prediction=5.0, error=1.0, fitness=0.5, experience=100)
    ag.insert([0.0], [1.0], [0.51], prediction=5.0, error=0.0, fitness=0.5, experience=100)
    ag.act([0.5], explore=False)
    ag.reward(2.0, done=True)
    p = 5.0 + 0.5 * (2.0 - 5.0)
    e_signed = 1.0 + 0.5 * ((2.0 - p) - 1.0)     # no absolute value, as printed
    pop = ag.population()
    i = int(np.argmin(np.abs(pop["action"][:, 0] - 0.5)))
    assert near(pop["error"][i], e_signed)
    # k = beta (e/e0)^-gamma with gamma = 0 -> k = beta for an inaccurate rule.
    e_other = 0.0 + 0.5 * ((2.0 - p) - 0.0)      # -0.75 < e0 -> k = 1
    k1 = 0.5 if e_signed >= 0.2 else 1.0
    k2 = 0.5 if e_other >= 0.2 else 1.0
    assert near(pop["fitness"][i], 0.5 + 0.5 * (k1 / (k1 + k2) - 0.5))


def test_prediction_array_and_mean_action(bare_agent):
    ag = bare_agent(cluster_threshold=0.1)
    # Cluster A: actions 0.10 (n=1) and 0.12 (n=3), PA = (6*0.2 + 4*0.6)/0.8 = 4.5.
    ag.insert([0.0], [1.0], [0.10], prediction=6.0, fitness=0.2, numerosity=1)
    ag.insert([0.0], [1.0], [0.12], prediction=4.0, fitness=0.6, numerosity=3)
    # Cluster B: action 0.9, PA = 4.4.
    ag.insert([0.0], [1.0], [0.90], prediction=4.4, fitness=0.5)
    a = ag.act([0.5], explore=False, learn=False)
    assert near(a, [(0.10 * 1 + 0.12 * 3) / 4])
    st = ag.stats()
    assert st["clusters"] == 2 and st["action_set_size"] == 2 and st["match_size"] == 3


def test_explore_roulette_follows_prediction_array(bare_agent):
    ag = bare_agent(cluster_threshold=0.05)
    ag.insert([0.0], [1.0], [0.1], prediction=1.0, fitness=0.5)
    ag.insert([0.0], [1.0], [0.9], prediction=3.0, fitness=0.5)
    picks = np.array([ag.act([0.5], explore=True, learn=False)[0] for _ in range(4000)])
    share = np.mean(picks > 0.5)
    assert abs(share - 0.75) < 0.03  # roulette: 3 / (1 + 3)


def test_deletion_vote(bare_agent):
    ag = bare_agent(N=100, theta_del=20, delta=0.1)
    ag.insert([0.0], [1.0], [0.1], fitness=0.5, experience=30, set_size=4.0, numerosity=2)
    ag.insert([0.0], [1.0], [0.2], fitness=0.001, experience=30, set_size=3.0, numerosity=1)
    ag.insert([0.0], [1.0], [0.3], fitness=0.001, experience=10, set_size=5.0, numerosity=1)
    fbar = (0.5 + 0.001 + 0.001) / 4
    votes = ag.deletion_votes()
    assert near(votes, [4.0 * 2, 3.0 * 1 * fbar / 0.001, 5.0 * 1], 1e-12)


def test_population_never_exceeds_n():
    ag = xcsrr.XCSRR([[0, 1]], [[0, 1]], N=40, theta_mna=30, gamma=0.0, seed=5, theta_ga=5)
    rng = np.random.default_rng(1)
    for _ in range(300):
        ag.act([rng.uniform()])
        ag.reward(rng.uniform(0, 10), done=True)
        assert ag.stats()["micro_size"] <= 40
        assert int(ag.population()["numerosity"].sum()) == ag.stats()["micro_size"]


def test_ga_trigger_timestamps():
    ag = xcsrr.XCSRR([[0, 1]], [[0, 1]], N=200, theta_mna=2, theta_ga=3, gamma=0.0, seed=2,
                     p_hash=1.0, cluster_threshold=1.5)
    # p_hash = 1 and one all-embracing cluster: every rule is in [A] at every step.
    # Covering at t = 1 stamps ts = 1; the GA runs once t - mean(ts) > 3, at t = 5.
    for _ in range(1, 5):
        ag.act([0.5])
        ag.reward(5.0, done=True)
        assert ag.stats()["micro_size"] == 2
    ag.act([0.5])
    ag.reward(5.0, done=True)
    pop = ag.population()
    assert int(pop["numerosity"].sum()) == 4
    assert np.all(pop["time_stamp"] == 5)


def test_ga_periodic_trigger():
    ag = xcsrr.XCSRR([[0, 1]], [[0, 1]], N=200, theta_mna=2, theta_ga=2, gamma=0.0, seed=2,
                     p_hash=1.0, cluster_threshold=1.5, ga_trigger="periodic")
    sizes = []
    for _ in range(6):
        ag.act([0.5])
        ag.reward(5.0, done=True)
        sizes.append(ag.stats()["micro_size"])
    assert sizes == [2, 4, 4, 6, 6, 8]


def test_step_counts_ga_runs_and_deletions():
    # Periodic GA every 2 steps; N = 4 binds from the third GA on (2 covered + 2 + 2 + 2).
    ag = xcsrr.XCSRR([[0, 1]], [[0, 1]], N=6, theta_mna=2, theta_ga=2, gamma=0.0, seed=2,
                     p_hash=1.0, cluster_threshold=1.5, ga_trigger="periodic")
    runs, deleted = [], []
    for _ in range(8):
        ag.act([0.5])
        ag.reward(5.0, done=True)
        runs.append(ag.stats()["ga_runs"])
        deleted.append(ag.stats()["deleted"])
    assert runs == [0, 1, 0, 1, 0, 1, 0, 1]
    # 2 + 2 + 2 = 6 fit; every later GA adds 2 and deletes 2.
    assert deleted == [0, 0, 0, 0, 0, 2, 0, 2]
    assert ag.stats()["micro_size"] == 6
    # A test step counts nothing.
    ag.act([0.5], explore=False, learn=False)
    assert ag.stats()["ga_runs"] == 0 and ag.stats()["deleted"] == 0


def test_covering_numerosity_mode():
    ag = xcsrr.XCSRR([[0, 1], [-2, 2]], [[-1, 1]], theta_mna=7, seed=0, p_hash=0.0, r0=0.3,
                     cover_spread="per_input")
    x = np.array([0.2, -1.0])
    ag.act(x)
    pop = ag.population()
    assert int(pop["numerosity"].sum()) == 7 and ag.stats()["covered"] == 7
    assert np.all(pop["lower"] <= x) and np.all(x <= pop["upper"])
    width = (pop["upper"] - pop["lower"]) / np.array([1.0, 4.0])
    assert np.all(width <= 2 * 0.3 + 1e-12)
    assert np.all(pop["prediction"] == 3.0) and np.all(pop["error"] == 0.02)
    assert np.all(pop["fitness"] == 0.01) and np.all(pop["experience"] == 0)
    assert np.all(np.abs(pop["action"]) <= 1)


def test_covering_dont_care():
    ag = xcsrr.XCSRR([[0, 1], [-2, 2]], [[-1, 1]], theta_mna=5, seed=0, p_hash=1.0)
    ag.act([0.5, 0.5])
    pop = ag.population()
    assert np.all(pop["lower"] == [0, -2]) and np.all(pop["upper"] == [1, 2])


def test_covering_cluster_mode_terminates_and_spreads():
    ag = xcsrr.XCSRR([[0, 1]], [[0, 1]], theta_mna=25, mna_mode="clusters", action_update="none",
                     exploration="roulette", action_noise=0.0,
                     cluster_threshold=0.05, max_cover=8, seed=4)
    ag.act([0.5])
    assert ag.stats()["covered"] <= 8
    ag.reward(1.0, done=True)
    for _ in range(20):
        ag.act([0.5])
        ag.reward(1.0, done=True)
    st = ag.stats()
    # At most floor(1/0.05) + 1 = 21 clusters can coexist; covering stops there.
    assert 15 <= st["clusters"] <= 21
    ag.act([0.5])
    assert ag.stats()["covered"] == 0 or st["clusters"] < 21


def test_center_spread_and_unordered_match():
    for cond in ("center_spread", "unordered", "lower_upper"):
        ag = xcsrr.XCSRR([[0, 1]] * 3, [[0, 1]], condition=cond, seed=9, theta_mna=10)
        rng = np.random.default_rng(0)
        for _ in range(200):
            x = rng.uniform(size=3)
            ag.act(x)
            ag.reward(float(x.sum()), done=True)
        pop = ag.population()
        x = rng.uniform(size=3)
        ag.act(x, learn=False)
        matched = np.all((pop["lower"] <= x) & (x <= pop["upper"]), axis=1).sum()
        assert ag.stats()["match_size"] == matched or ag.stats()["fallback"]
        if cond == "center_spread":
            assert near(pop["lower"], pop["gene1"] - pop["gene2"])
        if cond == "lower_upper":
            assert np.all(pop["gene1"] <= pop["gene2"])


def test_multistep_credit(bare_agent):
    ag = bare_agent(gamma=0.5, cluster_threshold=0.05)
    ag.insert([0.0], [0.5], [0.1], prediction=0.0, fitness=0.5, experience=100)
    ag.insert([0.5], [1.0], [0.9], prediction=8.0, fitness=0.5, experience=100)
    ag.act([0.2])                 # [A] = rule on [0, 0.5]
    ag.reward(1.0, done=False)    # pending: credited when the next PA is known
    assert ag.population()["experience"][0] == 100
    ag.act([0.8])                 # PA max = 8 -> P = 1 + 0.5 * 8 = 5
    pop = ag.population()
    i = int(np.argmin(pop["upper"]))
    assert pop["experience"][i] == 101
    assert near(pop["prediction"][i], 0.0 + 0.15 * (5.0 - 0.0))
    ag.reward(2.0, done=True)     # the episode ends: single-step credit with r
    j = 1 - i
    assert near(ag.population()["prediction"][j], 8.0 + 0.15 * (2.0 - 8.0))


def test_test_steps_change_nothing():
    ag = xcsrr.XCSRR([[0, 1], [0, 1]], [[-1, 1], [-1, 1]], seed=11, theta_mna=5, gamma=0.71)
    rng = np.random.default_rng(0)
    for _ in range(300):
        ag.act(rng.uniform(size=2))
        ag.reward(rng.uniform(0, 10))
    twin = ag.copy()
    for _ in range(50):
        ag.act(rng.uniform(size=2), explore=True, learn=False)
        ag.act(rng.uniform(size=2), explore=False, learn=False)
    ag.predict(rng.uniform(size=(20, 2)))
    # The test stream is separate; everything the training stream decides is the same.
    x = rng.uniform(size=2)
    assert np.array_equal(ag.act(x), twin.act(x))
    pop_a, pop_b = ag.population(), twin.population()
    for k in pop_a:
        assert np.array_equal(pop_a[k], pop_b[k]), k


def test_test_step_fallback_on_empty_match(bare_agent):
    ag = bare_agent()
    ag.insert([0.0], [0.2], [0.3], prediction=5.0)
    ag.insert([0.7], [0.8], [0.9], prediction=5.0)
    a = ag.act([0.6], explore=False, learn=False)   # nearest condition: [0.7, 0.8]
    assert near(a, [0.9]) and ag.stats()["fallback"]
    empty = bare_agent()
    assert near(empty.act([0.5], learn=False), [0.5])


def test_reward_without_act_raises(bare_agent):
    ag = bare_agent()
    with pytest.raises(RuntimeError, match="act"):
        ag.reward(1.0)
    ag.insert([0.0], [1.0], [0.5])
    ag.act([0.5])
    with pytest.raises(ValueError, match="finite"):
        ag.reward(float("nan"))
    ag.reward(1.0, done=True)


def test_inputs_outside_bounds_are_clipped(bare_agent):
    ag = bare_agent()
    ag.insert([0.9], [1.0], [0.7])
    assert near(ag.act([5.0], learn=False), [0.7])


def test_discrete_action_levels_is_xcsr():
    ag = xcsrr.XCSRR([[0, 1]], [[-1, 1]], action_levels=5, theta_mna=12, seed=3, mu=0.5,
                     theta_ga=2, gamma=0.0)
    levels = np.linspace(-1, 1, 5)
    rng = np.random.default_rng(0)
    for _ in range(300):
        x = rng.uniform()
        a = ag.act([x])
        ag.reward(10 - 5 * abs(a[0] - (2 * x - 1)), done=True)
        # Action sets hold identical actions only: the applied action is a level.
        assert np.min(np.abs(levels - a[0])) < 1e-12
    # A test step: clusters are exactly the distinct matched actions.
    x = 0.37
    ag.act([x], learn=False)
    pop = ag.population()
    m = np.all((pop["lower"] <= x) & (x <= pop["upper"]), 1)
    assert ag.stats()["clusters"] == len(np.unique(pop["action"][m, 0]))
    acts = pop["action"][:, 0]
    assert np.all(np.min(np.abs(acts[:, None] - levels[None, :]), axis=1) < 1e-12)
    with pytest.raises(ValueError, match="action_levels"):
        xcsrr.XCSRR([[0, 1]], [[0, 1]], action_levels=1)


def test_fitness_weighted_mean_action(bare_agent):
    ag = bare_agent(cluster_threshold=0.1, action_weight="fitness")
    ag.insert([0.0], [1.0], [0.10], prediction=6.0, fitness=0.2, numerosity=1)
    ag.insert([0.0], [1.0], [0.12], prediction=4.0, fitness=0.6, numerosity=3)
    a = ag.act([0.5], explore=False, learn=False)
    assert near(a, [(0.10 * 0.2 + 0.12 * 0.6) / 0.8])


def test_counterfactual_credit_through_the_python_api():
    # Payoffs computable for any action: -|a - x|. Every cluster learns its own, so the
    # greedy map approaches the identity (measured: 0.315 at 0.2 and 0.819 at 0.8 after 200
    # decisions, seed 1; 0.27 and 0.78 with the shared credit; the bounds leave 0.03).
    a = xcsrr.XCSRR([[0, 1]], [[-1, 1]], seed=1, gamma=0.0)
    rng = np.random.default_rng(0)
    for _ in range(200):
        x = rng.uniform(size=1)
        acts, probes = a.counterfactual_act(x)
        assert acts.shape == probes.shape == (len(acts), 1)
        a.reward_counterfactual(-np.abs(acts[:, 0] - x[0]), -np.abs(probes[:, 0] - x[0]))
    lo, hi = a.predict(np.array([[0.2], [0.8]]))[:, 0]
    assert abs(lo - 0.2) < 0.145 and abs(hi - 0.8) < 0.05, (lo, hi)
    # Out of order, wrong shapes and non-finite payoffs raise and change nothing.
    with pytest.raises(RuntimeError, match="counterfactual_act"):
        a.reward_counterfactual([1.0], [1.0])
    acts, _ = a.counterfactual_act([0.5])
    before = a.to_bytes()
    k = len(acts)
    with pytest.raises(ValueError, match="shape"):
        a.reward_counterfactual(np.ones(k + 1), np.ones(k + 1))
    with pytest.raises(ValueError, match="finite"):
        a.reward_counterfactual(np.full(k, np.nan), np.ones(k))
    assert a.to_bytes() == before
    a.reward_counterfactual(np.ones(k), np.ones(k))  # still pending after the refusals
    a.counterfactual_act([0.5])
    with pytest.warns(CreditDroppedWarning):
        a.act([0.5])  # a learning act in between cancels the credit
    with pytest.raises(RuntimeError, match="counterfactual_act"):
        a.reward_counterfactual(np.ones(k), np.ones(k))
    a.reward(1.0, done=True)
    a.counterfactual_act([0.5])
    with pytest.warns(CreditDroppedWarning):
        acts, _ = a.counterfactual_act([0.5])  # the first one's credit is dropped, and said so
    a.reward_counterfactual(np.ones(len(acts)), np.ones(len(acts)))
    # Test steps in between (the loop's greedy control) leave the credit as it was: the GA
    # runs in the cluster counterfactual_act chose, not in the last test step's.
    twins = [xcsrr.XCSRR([[0, 1]], [[-1, 1]], seed=2, gamma=0.0, theta_ga=0.0)
             for _ in range(2)]
    for t in range(60):
        x = (t % 10) / 10.0
        for agent, probe_at in zip(twins, (None, [1.0 - x])):
            acts, probes = agent.counterfactual_act([x])
            if probe_at is not None:
                agent.act(probe_at, explore=False, learn=False)
            agent.reward_counterfactual(-np.abs(acts[:, 0] - x), -np.abs(probes[:, 0] - x))
    assert twins[0].to_bytes() == twins[1].to_bytes()
    with pytest.raises(ValueError, match="gamma = 0"):
        xcsrr.XCSRR([[0, 1]], [[-1, 1]], seed=1).counterfactual_act([0.5])


def test_deferred_counterfactual_credit_through_the_python_api():
    # keep > 1: decisions wait, oldest first, for payoffs known later (a look-ahead).
    a = xcsrr.XCSRR([[0, 1]], [[-1, 1]], seed=3, gamma=0.0)
    ks = []
    for x in (0.1, 0.5, 0.9):
        acts, probes = a.counterfactual_act([x], keep=3)
        ks.append(len(acts))
        assert 0 <= a.counterfactual_choice < len(acts)
    assert a.counterfactual_waiting == 3
    with pytest.warns(CreditDroppedWarning):  # a fourth drops the oldest, and says so
        acts, _ = a.counterfactual_act([0.3], keep=3)
    ks = ks[1:] + [len(acts)]
    assert a.counterfactual_waiting == 3
    # Saved and loaded, the waiting decisions go on as they were.
    b = xcsrr.XCSRR.from_bytes(a.to_bytes())
    assert b.counterfactual_waiting == 3 and b.to_bytes() == a.to_bytes()
    for k, x in zip(ks, (0.5, 0.9, 0.3)):
        for agent in (a, b):
            acts, probes = agent.refresh_counterfactual()
            assert len(acts) == k  # the oldest is credited first
            agent.reward_counterfactual(-np.abs(acts[:, 0] - x), -np.abs(probes[:, 0] - x))
    assert a.counterfactual_waiting == 0 and a.to_bytes() == b.to_bytes()
    with pytest.raises(RuntimeError, match="counterfactual_act"):
        a.refresh_counterfactual()
    with pytest.raises(RuntimeError, match="counterfactual_act"):
        _ = a.counterfactual_choice
    for bad in (0, -1, 1 << 21):
        with pytest.raises(ValueError, match="keep"):
            a.counterfactual_act([0.5], keep=bad)
    with pytest.raises(TypeError):
        a.counterfactual_act([0.5], keep=2.5)
    assert a.counterfactual_waiting == 0
    # refresh: a waiting decision's clusters as they are when it is credited. Without
    # action noise the probes are the actions; crediting the first decision (the action
    # update with probes that beat the actions... here equal, so the update leaves them)
    # leaves the second's actions where they were; a learning act cancels both.
    c = xcsrr.XCSRR([[0, 1]], [[-1, 1]], seed=4, gamma=0.0, action_noise=0.0)
    first, _ = c.counterfactual_act([0.4], keep=2)
    second, _ = c.counterfactual_act([0.4], keep=2)
    np.testing.assert_array_equal(first, second)
    c.reward_counterfactual(np.zeros(len(first)), np.zeros(len(first)))
    again, probes = c.refresh_counterfactual()
    np.testing.assert_array_equal(again, probes)
    with pytest.warns(CreditDroppedWarning):
        c.act([0.4])
    assert c.counterfactual_waiting == 0


def test_refresh_recomputes_the_clusters_from_the_rules_as_they_are_now():
    # One rule (a constant action 0.2) matched by two waiting decisions with probes p1, p2.
    # The first's credit (its probe earned more) moves the rule halfway to p1
    # (beta_action 0.5); the second, refreshed, holds the moved action a' and its own
    # probe noise around it: a' + (p2 - 0.2).
    a = xcsrr.XCSRR([[0, 1]], [[-1, 1]], seed=5, gamma=0.0, N=10, action_model="constant",
                    beta_action=0.5, action_noise=0.05, theta_ga=1e9, theta_mna=1)
    a.insert([0.0], [1.0], [0.2], prediction=0.0)  # matches everything: no covering
    (first, p1), (second, p2) = (a.counterfactual_act([0.5], keep=2) for _ in range(2))
    assert first.tolist() == second.tolist() == [[0.2]] and p1[0, 0] != p2[0, 0]
    a.reward_counterfactual([0.0], [1.0])
    moved = 0.2 + 0.5 * (p1[0, 0] - 0.2)
    acts, probes = a.refresh_counterfactual()
    assert acts[0, 0] == pytest.approx(moved, abs=1e-12)
    assert probes[0, 0] == pytest.approx(moved + (p2[0, 0] - 0.2), abs=1e-12)


def test_act_and_reward_refuse_bad_input_on_the_direct_path():
    # A float64 vector goes straight to the extension, which checks it: the same errors
    # as for any other input, and the agent untouched (its saved bytes the same).
    b = [[0.0, 1.0]] * 3
    agent = xcsrr.XCSRR(b, b, seed=5, N=50)
    for _ in range(20):
        agent.act(np.array([0.2, 0.5, 0.7]))
        agent.reward(5.0, done=True)
    before = agent.to_bytes()
    shape = r"x must have shape \(3,\), got "
    for bad, kind, msg in ((np.array([0.1, np.nan, 0.3]), ValueError, "x must be finite"),
                           (np.array([0.1, 0.2, np.inf]), ValueError, "x must be finite"),
                           (np.array([0.1, 0.2]), ValueError, shape + r"\(2,\)"),
                           (np.zeros((1, 3)), ValueError, shape + r"\(1, 3\)"),
                           (np.array(["a", "b", "c"]), TypeError, "x must be a numeric array")):
        with pytest.raises(kind, match=msg):
            agent.act(bad)
    for bad, kind, msg in ((float("nan"), ValueError, "reward must be finite"),
                           (2e100, ValueError, "reward must be finite"),
                           ("1", TypeError, "reward must be a real number"),
                           (True, TypeError, "reward must be a real number")):
        with pytest.raises(kind, match=msg):
            agent.reward(bad, done=True)
    with pytest.raises(TypeError, match="explore must be a bool"):
        agent.act(np.array([0.1, 0.2, 0.3]), explore="yes")
    with pytest.raises(TypeError, match="done must be a bool"):
        agent.reward(1.0, done=1)
    assert agent.to_bytes() == before
    # A strided view, a list, a float32 array and a 0-d reward give what the float64
    # vector gives (values a float32 holds exactly: the float32 array is the same input).
    X = np.array([[0.25, 9.0], [0.5, 9.0], [0.75, 9.0]])
    outs = []
    for x in (np.array([0.25, 0.5, 0.75]), X[:, 0], [0.25, 0.5, 0.75],
              np.array([0.25, 0.5, 0.75], dtype=np.float32).astype(np.float64)):
        a = xcsrr.XCSRR.from_bytes(before)
        outs.append(a.act(x, explore=False, learn=False).tobytes())
    assert len(set(outs)) == 1
    a1, a2 = xcsrr.XCSRR.from_bytes(before), xcsrr.XCSRR.from_bytes(before)
    for a, r in ((a1, 4.0), (a2, np.float64(4.0))):
        a.act(np.array([0.3, 0.6, 0.9]))
        a.reward(r, done=np.bool_(True))
    assert a1.to_bytes() == a2.to_bytes()
