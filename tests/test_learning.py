# SPDX-License-Identifier: MIT
"""Online learning from a reward, on the problems of the learning suite
(studies/learning_suite.py) at reduced budgets, with the library's defaults. Bounds are
the scores measured with these seeds plus a modest margin; each must also beat the best
constant action (the trivial baseline) by a margin."""
import importlib.util
import json
import pathlib

import pytest
import xcsrr

_path = pathlib.Path(__file__).resolve().parents[1] / "studies" / "learning_suite.py"
_spec = importlib.util.spec_from_file_location("learning_suite", _path)
suite = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(suite)

# name: (seed, steps, measured score, bound, largest fraction of the constant baseline)
CASES = {
    # The defaults (epsilon-greedy explore steps, epsilon 0.4; noise 0.05 on every one of
    # them; no action mutation; near children absorbed; the best cluster chosen by
    # prediction less error; each rule credited with its payoff model's payoff of its own
    # action, a set's own threshold where the models hold). With noise on half the explore
    # steps, the error learnt on the others, and the best-supported cluster within one error
    # threshold (noise_share=0.5 support_margin=1, the defaults before): sine 0.0161, plane
    # 0.0056, curve 0.0146, steps 0.0348, bandit 0.0235, bench 0.820; the figures below
    # were measured with those. With the shared credit
    # (action_credit="shared", epsilon_niche=0) instead: sine 0.0214, plane 0.0102, curve
    # 0.0089, steps 0.0550, bandit 0.0243, bench 0.7089 at these budgets (at the suite's
    # full budgets over 5 seeds the local credit wins on sine, curve and the bandit). Each
    # rule's own self-adaptive mutation step (m_adapt 0.5, m_adapt_absorb); with the fixed
    # step (m_adapt=0): sine 0.0266, plane 0.0146, curve 0.0109, steps 0.0343, bandit
    # 0.0272, bench 0.6123 at these budgets. Young rules discounted at test
    # (test_experience 400); with the whole fitness voting (test_experience=0): sine 0.0151,
    # plane 0.0066, curve 0.0176, steps 0.0394, bandit 0.0240, bench 0.733. The shifted
    # covering at r0 0.1 (narrower new rules in 1-3 inputs learn slower at these budgets,
    # not at the suite's) and a rule's first credit fitting its payoff model's offset alone
    # (local_first); with the shifted covering alone (local_first=False): sine 0.0290, plane
    # 0.0088, curve 0.0229, steps 0.0394, bandit 0.0254, bench 0.829; with the clipped
    # volume at r0 0.2 (cover_spread=volume r0=0.2) and local_first: sine 0.0171, plane
    # 0.0120, curve 0.0168, steps 0.0350, bandit 0.0244, bench 0.799.
    "sine": (1, 10000, 0.0082, 0.0095, 0.3),
    "plane": (1, 10000, 0.0091, 0.0105, 0.5),
    "curve": (1, 10000, 0.0109, 0.0125, 0.4),
    "steps": (1, 20000, 0.0485, 0.0555, 0.4),
    "bandit": (2, 15000, 0.0168, 0.0195, 0.5),
    # 3 -> 3: regret of 10; the best constant action 1.80, constant predictions 1.76.
    "bench": (1, 15000, 0.531, 0.62, 0.75),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_learns_the_suite_maps(name):
    seed, steps, measured, bound, frac = CASES[name]
    r = suite.run_map(name, seed, xcsrr.Params(), quick=True, steps=steps)
    assert r["score"] < bound, (name, r["score"], measured)
    assert r["score"] < frac * r["baseline"], (name, r["score"], r["baseline"])


def test_learns_the_bandit_under_reward_noise():
    # Gaussian noise of 1 (a tenth of the reward's range) on every training reward: MAE
    # 0.0648 with seed 2 at 15000 steps (the same budget without the noise 0.0168; the best
    # constant action 0.152): the learner still learns, and the row's noise is there.
    r = suite.run_map("bandit_reward_noise", 2, xcsrr.Params(), quick=True, steps=15000)
    clean = suite.run_map("bandit", 2, xcsrr.Params(), quick=True, steps=15000)
    assert r["score"] < 0.075 and r["score"] < 0.5 * r["baseline"], r["score"]
    assert r["score"] > 2.0 * clean["score"], (r["score"], clean["score"])


def test_mate_trust_speeds_the_multiplexer():
    # The real 6-multiplexer at the quick budget (30k trial pairs), seed 2: 0.9555 with
    # mate_trust 0, 0.9905 with Params() (mate_trust 0.1, its gate open on the 0/1 reward;
    # seeds 1 and 3: 0.973 -> 0.986, 0.967 -> 0.9915): a condition found under one action
    # level reaches the others.
    base = suite.run_mux("mux6", 2, xcsrr.Params(mate_trust=0.0), True, peer=False)["score"]
    mates = suite.run_mux("mux6", 2, xcsrr.Params(), True, peer=False)["score"]
    assert mates >= 0.985 and mates - base >= 0.02, (base, mates)


def test_corridor_reaches_the_goal_near_the_optimum():
    # Multi-step credit (gamma 0.95): greedy test rollouts within 15% of the optimal
    # number of steps (measured 1.010 with seed 3, and at most 1.07 at every test from the
    # second tenth of training on; with the clipped volume covering 1.031 and 1.14; the
    # first, after 2,000 steps, 9.8, does not arrive yet: 2.99 with the fixed mutation
    # step, m_adapt=0); a policy that never arrives scores 9.8.
    r = suite.run_corridor(3, xcsrr.Params(), quick=True)
    assert r["score"] < 1.15 and max(r["curve"][1:]) < 1.2, r


def test_long_corridor_needs_a_long_discount_and_e0_for_bootstrapped_payoffs():
    # -1 a step over 18-25 steps: with gamma 0.95, a bootstrapped payoff judged against e0
    # and advantage learning (Params()) the greedy rollouts are within 6% of the optimum
    # (measured 1.026 and 1.058 on seeds 2 and 3); with Table 1's gamma 0.71 4.65 on both,
    # a policy that never arrives (payoffs beyond ~9 steps within e0 of their floor).
    # Without advantage learning, the edge step and the 2-step window (edge_step 0,
    # q_window 1: one-step credit), the set's own threshold
    # for bootstrapped payoffs too (epsilon_niche_bootstrap=True) gives 1.244 and 1.259,
    # and the best-supported cluster within one error threshold (support_margin=1) 1.023
    # and 1.270 (with advantage learning: 4.651 and 1.044; 1.023 and 1.023; with the edge
    # step alone, the first 1.026 and 1.052).
    def score(**kw):
        return [suite.run_long_corridor(s, xcsrr.Params(**kw), quick=False)["score"]
                for s in (2, 3)]

    assert max(score()) < 1.1
    assert min(score(gamma=0.71)) > 2.0
    one_step = dict(advantage=0.0, edge_step=0.0, q_window=1)
    assert min(score(epsilon_niche_bootstrap=True, **one_step)) > 1.15
    assert max(score(support_margin=1.0, **one_step)) > 1.15


def test_advantage_learning_frees_the_long_corridor_on_a_stability_seed():
    # The stability seeds (101-120, selection class, disjoint from both halves): without
    # advantage learning the long corridor fails on 5 of 20 (`--half stability --seeds
    # 20 advantage=0`: 1.594, seed 105 at 4.651, a greedy policy that stands still: its
    # cluster's smooth payoff -1 + gamma max PA there reads more accurate than the
    # forward ones); with it (advantage 0.8) on none (1.026; seed 105 1.047). Measured
    # with one-step credit (q_window 1) and without the edge step (edge_step 0); the edge
    # step alone gives seed 105 1.985.
    halves = suite.HALVES
    assert len(halves["stability"]) == 20
    assert not set(halves["stability"]) & (set(halves["selection"]) | set(halves["report"]))
    base = suite.run_long_corridor(105, xcsrr.Params(), quick=False)["score"]
    off = suite.run_long_corridor(105, xcsrr.Params(advantage=0.0, edge_step=0.0,
                                                    q_window=1), quick=False)["score"]
    assert base < 1.1 and off > 4.0, (base, off)
    edge = suite.run_long_corridor(105, xcsrr.Params(advantage=0.0, q_window=1),
                                  quick=False)["score"]
    assert 1.5 < edge < 2.5, edge


def test_n_step_q_credit_cuts_at_exploration_and_carries_the_pendulum():
    # n-step Q credit (gamma 0.95, credit_window 10). On the long corridor, windows that
    # end at a non-greedy decision (credit_cut 0) keep the greedy rollouts near the
    # optimum (measured 1.058, 1.044 on seeds 2 and 3; one-step credit 1.023); windows
    # that run through exploration (credit_cut 1e6) learn the exploring policy's costs
    # (1.282, 4.651). On Pendulum-v1 at 30k steps those long windows carry the swing's
    # credit: the greedy return -1183, -1143 with one-step credit, -908, -844 with them.
    # Measured without advantage learning (advantage=0 throughout; with it the cut's
    # effect on these two seeds blurs: 1.198, 1.735 cut and 1.302, 1.172 through
    # exploration, and on the 20 stability seeds 1.071 and 1.447).
    def corridor(**kw):
        return [suite.run_long_corridor(s, xcsrr.Params(credit_window=10, advantage=0.0, **kw),
                                        quick=False)["score"] for s in (2, 3)]

    assert max(corridor()) < 1.1
    assert max(corridor(credit_cut=1e6)) > 1.2

    def pendulum(**kw):
        old = suite.PENDULUM_FREE_STEPS[True]
        suite.PENDULUM_FREE_STEPS[True] = 30000
        try:
            return sum(suite.run_pendulum_free(s, xcsrr.Params(advantage=0.0, **kw), True,
                                               peer=False)["score"] for s in (2, 3)) / 2
        finally:
            suite.PENDULUM_FREE_STEPS[True] = old

    one, long = pendulum(), pendulum(credit_window=10, credit_cut=1e6)
    assert long > one + 150 and long > -1000, (one, long)


def test_pendulum_is_learnt_model_free_with_bang_bang_torques_and_3_step_credit():
    # The model-free agent on Pendulum-v1, 100k steps, the suite's 5 test episodes: with
    # two torque levels (the bounds) and 3-step Q credit through exploration, -152.7 and
    # -153.9 on seeds 2 and 3 (the suite's selection half -159.7 [-174.8, -144.6]; random
    # -1008.7); two levels with one-step credit -803.5, -670.9 on the same seeds, and the
    # continuous action with the same credit -555.0, -791.4. Measured without advantage
    # learning (advantage=0; with it -156.7 and -466.2, the selection half -241.4).
    p = xcsrr.Params(action_levels=2, credit_window=3, credit_cut=1e6, advantage=0.0)
    scores = [suite.run_pendulum_free(s, p, False, peer=False)["score"] for s in (2, 3)]
    assert max(scores) < -100 and min(scores) > -300, scores


def test_mux6_learns_the_real_multiplexer():
    # 30k explore/exploit trial pairs at N 2000: measured 0.9725 on 2000 held-out inputs
    # and 0.969 online with seed 1 (local_first=False: 0.964, 0.957; the clipped volume
    # covering at r0 0.2 with local_first: 0.9705, 0.961; with neither 0.971, 0.976;
    # 0.9675 and 0.968 with the whole fitness voting at test,
    # test_experience=0; 0.971 and 0.953 with the fixed mutation step, m_adapt=0;
    # with the shared credit 0.968 and 0.956, seeds 2, 3:
    # 0.9555, 0.977; with XCS's choice of the best cluster 0.955, 0.9595, 0.948); the
    # majority class scores 0.51.
    r = suite.run_mux6(1, xcsrr.Params(), quick=True)
    assert r["score"] > 0.958 and r["online"] > 0.946, r


def test_mux11_escapes_the_covering_deletion_cycle():
    # The real 11-multiplexer, 50k trial pairs at N 2000 (xcsf aside): covering rules
    # that match r0 of the space on average (cover_spread="shifted") leave covering and
    # learn, measured 0.6965 held out, mean experience 14.8 with seed 1 (0.670 and 13.1 with
    # local_first=False; cover_spread="shares", r0 0.1: 0.649, 14.9); by volume (each side
    # U(0, 0.2^(1/11)), clipped: 0.0045 of the space) covering ran at every step and
    # deleted every rule before it was credited again: 0.537 held out, mean experience 0.09.
    r = suite.run_mux("mux11", 1, xcsrr.Params(), quick=True, peer=False)
    assert r["score"] > 0.6 and r["experience"] > 5, r


def test_suite_update_replaces_only_the_rows_run_and_refuses_other_runs(tmp_path):
    path = tmp_path / "suite.json"
    old = {"params": {"beta": 0.15}, "quick": False, "seeds": [6, 7], "half": "report",
           "summary": {"sine": {"score": 1}, "mux6": {"score": 2}},
           "runs": {"sine": [1], "mux6": [2]}}
    path.write_text(json.dumps(old))
    new = dict(old, params={"beta": 0.15, "added": 1}, summary={"mux6": {"score": 3}},
               runs={"mux6": [3]})
    doc = suite._updated(str(path), new)
    assert doc["summary"] == {"sine": {"score": 1}, "mux6": {"score": 3}}
    assert doc["runs"] == {"sine": [1], "mux6": [3]} and list(doc["rerun"]) == ["mux6"]
    for key, value in [("seeds", [6]), ("quick", True), ("params", {"beta": 0.2})]:
        with pytest.raises(SystemExit, match=key if key != "params" else "beta"):
            suite._updated(str(path), dict(new, **{key: value}))


def test_suite_no_xcsf_leaves_the_peer_out_of_its_rows(monkeypatch, capsys):
    # A job without the peer passes peer=False to the rows that run xcsf (and to no other
    # row); --no-xcsf is the flag that sets it.
    seen = {}

    def fake(name):
        def run(seed, params, quick, **kw):
            seen[name] = kw
            return {"score": 0.5, "seconds": 0.0}
        return run

    for name in ("mux6", "sine"):
        monkeypatch.setitem(suite.PROBLEMS, name, fake(name))
    values = xcsrr.Params().to_dict()
    assert suite._job(("mux6", 1, values, True, False))[2]["score"] == 0.5
    assert seen == {"mux6": {"peer": False}}
    suite._job(("sine", 1, values, True, False))
    assert seen["sine"] == {}
    suite._job(("mux6", 1, values, True, True))
    assert seen["mux6"] == {}
    with pytest.raises(SystemExit):
        suite.main(["--help"])
    assert "--no-xcsf" in capsys.readouterr().out
