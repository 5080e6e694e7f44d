# SPDX-License-Identifier: MIT
"""The torso formulation of the classifier controllers: the disturbance estimate, the
loop's estimate input, the cancelling box, the hindsight reward, and that together they
learn (bounds from measured values, studies/torso_formulation.py)."""
import pickle

import numpy as np
import pytest
import xcsrr
from xcsrr import controllers, loop, sim
from xcsrr.experiment import tasks
from xcsrr.experiment.stats import reduction
from xcsrr.seeds import SELECTION_SEED_BASE, STUDY_SEED_BASE, train_seed


def torso():
    return tasks.make_plant("torso", "x", 1.0)


def test_estimate_is_the_disturbance_when_the_masses_hold():
    # The sensor balance of the rigid model: with the masses held (here after 1 s at a
    # constant command) the estimate equals the applied disturbance force; while a mass
    # moves, the servo's and column's dynamics the model omits make it err (measured
    # up to 2.9 N with a 0.6-stroke sine command).
    for motors, u in (("x", [-0.3]), ("xz", [-0.3, 0.2])):
        p = tasks.make_plant("torso", motors, 1.0)
        p.reset(train_seed(3))
        buf = np.zeros(p.n_obs + sim.STEP_INFO_SIZE)
        held, moving = [], []
        for k in range(1200):
            cmd = np.array(u) if k < 600 else np.array(u) * np.cos(k / 40.0)
            p.step_into(cmd, buf)
            d = buf[p.n_obs + 6:]
            err = np.abs(p.estimate_disturbance() - np.array([d[0], d[2]][:p.n_act]))
            (held if 200 <= k < 600 else moving if k >= 600 else []).append(err.max())
        assert max(held) < 1e-6, motors
        assert 0.05 < max(moving) < 5.0, motors


def test_rig_estimate_is_the_disturbance():
    # The rig's balance F_x = F_d - m_c x'' with the carriage's mean acceleration over the
    # step is exact while the frame holds still, the carriage moving or not, with one or
    # several sub-steps, and at the stroke stops (a full voltage drives it into one).
    for substeps in (1, 3):
        p = sim.BallScrew(sim.ballscrew_params(substeps=substeps), 0)
        p.reset(train_seed(4))
        rng = np.random.default_rng(0)
        err, moved, stopped = [], 0.0, False
        for k in range(2000):
            x = p.joint_positions[0]
            u = 1.0 if 1500 <= k < 1700 else float(np.clip(rng.normal(0, 0.2) - 5 * x, -1, 1))
            p.step(np.array([u]))
            err.append(abs(p.estimate_disturbance()[0] - p.disturbance[0]))
            moved = max(moved, abs(p.joint_velocities[0]))
            stopped |= p.joint_positions[0] > 0.099
        assert max(err) < 1e-4 and moved > 0.05 and stopped, (substeps, max(err), moved)


def test_hindsight_reward_is_the_reward_of_the_held_command():
    # By hand: the torso's mass at rest at command a leaves M = -(m g s a + h F) and the
    # reward 10 max(0, 1 - |M| / (h F_max)) (force weight 0); commands clip to [-1, 1].
    p = torso()
    q = p.params
    k, ref = q.mass_x * q.gravity * q.stroke_x, q.shoulder_height * 10.0
    for a, f in ((-0.3, 4.0), (0.0, 0.0), (0.1, 9.0), (-0.8, 2.0), (-1.5, 10.0), (-0.5, 6.5)):
        want = 10.0 * max(0.0, 1.0 - abs(k * np.clip(a, -1, 1) + q.shoulder_height * f) / ref)
        got = p.hindsight_reward(np.array([a]), np.array([f]))
        assert got == pytest.approx(want, abs=1e-12), (a, f)
    # Physics: with the masses held at a constant command (after 1 s) the plant's own
    # reward is the hindsight reward of that command against the step's disturbance.
    for motors, u in (("x", [-0.3]), ("xz", [-0.3, 0.2])):
        p = tasks.make_plant("torso", motors, 1.0)
        p.reset(train_seed(3))
        buf = np.zeros(p.n_obs + sim.STEP_INFO_SIZE)
        gap = []
        for step in range(600):
            r = p.step_into(np.array(u), buf)
            d = buf[p.n_obs + 6:]
            if step >= 200:
                dist = np.array([d[0], d[2]][:p.n_act])
                gap.append(abs(r - p.hindsight_reward(np.array(u), dist)))
        assert max(gap) < 1e-5, (motors, max(gap))
    # The rig: the nut force f accelerates carriage and rotor, F_x = F_d - m_c f / (m_c + m_r).
    rig = sim.BallScrew(sim.ballscrew_params(), 0)
    b = rig.params
    mc, mt = b.carriage_mass, sim.ballscrew_cancel_force(1.0, b) * b.carriage_mass
    for f, d in ((0.0, 1.0), (5.0, 2.0), (-3.0, 4.0), (20.0, -1.0)):
        want = b.reward_scale * max(0.0, 1.0 - abs(d - mc * f / mt) / b.force_ref)
        assert rig.hindsight_reward(np.array([f]), np.array([d])) == pytest.approx(want, abs=1e-12)
    assert rig.hindsight_reward(np.array([sim.ballscrew_cancel_force(3.0, b)]),
                                np.array([3.0])) == \
        pytest.approx(b.reward_scale)
    for bad in (np.nan, np.inf):
        with pytest.raises(ValueError, match="command"):
            p.hindsight_reward(np.full(p.n_act, bad), np.ones(p.n_act))
        with pytest.raises(ValueError, match="disturbance"):
            rig.hindsight_reward(np.ones(1), np.array([bad]))
    with pytest.raises(ValueError, match="shape"):
        rig.hindsight_reward(np.ones(2), np.ones(1))


def test_loop_credits_the_hindsight_reward_of_the_decision():
    # The C++ loop against the same loop in Python: decisions every 3 steps on the mean
    # estimate, a 5-step lag, each decision credited with the mean hindsight reward of
    # its target over its steps: the agents end byte for byte the same.
    def agent():
        return xcsrr.XCSRR([[-2.0, 12.0]], [[-0.9, 0.1]], seed=4)

    p = torso()
    p.reset(train_seed(5))
    a = agent()
    tr = loop.run_agent(a, p, 300, decision=3, smooth=5.0, input="disturbance",
                        reward="hindsight")
    twin, b = torso(), agent()
    twin.reset(train_seed(5))
    buf = np.zeros(twin.n_obs + sim.STEP_INFO_SIZE)
    est = twin.estimate_disturbance()
    u = np.zeros(1)
    total, seen, rewards = 0.0, [], []
    for k in range(300):
        if k % 3 == 0:
            if seen:
                est = np.array([sum(seen) / len(seen)])
            target = b.act(est, True, True).copy()
            total, seen = 0.0, []
        u = u + (1.0 / 5.0) * (target - u)
        rewards.append(twin.step_into(u, buf))
        seen.append(twin.estimate_disturbance()[0])
        total += twin.hindsight_reward(target, twin.estimate_disturbance())
        if (k + 1) % 3 == 0:
            b.reward(total / 3, True)
    assert a.to_bytes() == b.to_bytes()
    # The trace keeps the plant's own reward; the measured credit gives another agent.
    np.testing.assert_array_equal(tr["command"][-1], u)
    np.testing.assert_array_equal(tr["reward"], rewards)
    twin.reset(train_seed(5))
    c = agent()
    loop.run_agent(c, twin, 300, decision=3, smooth=5.0, input="disturbance")
    assert c.to_bytes() != a.to_bytes()
    with pytest.raises(ValueError, match="reward must be"):
        loop.run_agent(agent(), p, 10, input="disturbance", reward="static")
    with pytest.raises(ValueError, match="reward must be"):
        loop.run_agent(agent(), p, 10, input="disturbance", reward=1)
    rig = sim.BallScrew(sim.ballscrew_params(), 0)
    before = (r := xcsrr.XCSRR([[-14.0, 14.0]], [[-1.0, 1.0]], seed=1)).to_bytes()
    with pytest.raises(ValueError, match="force drive"):
        loop.run_agent(r, rig, 10, input="disturbance", reward="hindsight")
    assert r.to_bytes() == before


def _counterfactual_twin(steps, ahead, smooth, seed, stride=1):
    """The counterfactual loop in Python: every stride-th step is a learning decision
    whose greedy choice commands the plant (the others the greedy map's test act); each
    learning decision is credited once the ceil(3 ahead) estimates from its step on are
    known, every cluster (as it is then) with its action's (and its probe's) hindsight
    reward against their mean weighted by (1 - 1/ahead)^i."""
    twin, b = torso(), xcsrr.XCSRR([[-2.0, 12.0]], [[-0.9, 0.1]], seed=4, gamma=0.0)
    twin.reset(train_seed(seed))
    H = int(np.ceil(3 * ahead - 1e-9))
    w = [(1.0 - 1.0 / ahead) ** i for i in range(H)]
    total = 0.0
    for v in w:
        total += v
    w = [v / total for v in w]
    buf = np.zeros(twin.n_obs + sim.STEP_INFO_SIZE)
    est, u, ring = twin.estimate_disturbance(), np.zeros(1), []
    for k in range(steps):
        learns = k % stride == 0
        if learns:
            b.counterfactual_act(est, keep=H, actions=False)  # its actions: refreshed at its credit
            target = b.last_action
        else:
            target = b.act(est, False, False)
        u = u + (1.0 / smooth) * (target - u)
        twin.step_into(u, buf)
        e = twin.estimate_disturbance().copy()
        ring.append((est.copy(), e, learns))
        if len(ring) == H:
            if ring[0][2]:
                d = np.zeros(1)
                for i in range(H):
                    d = d + w[i] * ring[i][1]
                acts, probes = b.refresh_counterfactual()
                b.reward_counterfactual([twin.hindsight_reward(a, d) for a in acts],
                                   [twin.hindsight_reward(a, d) for a in probes])
            ring.pop(0)
        est = e
    return b, u, [r[:2] for r in ring]


def test_loop_counterfactual_credit_matches_the_same_loop_in_python():
    # ahead 4: a look-ahead of 12 steps; 300 steps of a 5-step lag.
    def agent():
        return xcsrr.XCSRR([[-2.0, 12.0]], [[-0.9, 0.1]], seed=4, gamma=0.0)

    cf = dict(smooth=5.0, input="disturbance", reward="counterfactual")
    p = torso()
    p.reset(train_seed(5))
    a, credit = agent(), loop.CounterfactualCredit(4.0)
    assert credit.horizon == 12 and credit.weights.sum() == pytest.approx(1.0)
    tr = loop.run_agent(a, p, 300, credit=credit, **cf)
    b, u, ring = _counterfactual_twin(300, 4.0, 5.0, 5)
    assert a.to_bytes() == b.to_bytes()
    np.testing.assert_array_equal(tr["command"][-1], u)
    # The 11 steps whose look-ahead is still open, (input, estimate) rows oldest first,
    # every one waiting for credit (stride 1), as many as the agent's waiting decisions.
    assert credit.rows.shape == (11, 2) and credit.open == 11 and credit.phase == 0
    np.testing.assert_array_equal(credit.rows, [np.concatenate(r) for r in ring])
    assert credit.waiting == a.counterfactual_waiting == 11
    assert "pending" not in tr and "phase" not in tr
    # Chunks carrying the command and the credit learn the same bytes.
    p.reset(train_seed(5))
    c, u0, cc = agent(), None, loop.CounterfactualCredit(4.0)
    for n in (100, 7, 193):
        u0 = loop.run_agent(c, p, n, u0=u0, credit=cc, **cf)["command"][-1]
    assert c.to_bytes() == a.to_bytes()
    # The credit's state pickles with its look-ahead, rows and phase.
    back = pickle.loads(pickle.dumps(cc))
    assert (back.ahead, back.stride, back.phase) == (4.0, 1, 0)
    np.testing.assert_array_equal(back.rows, cc.rows)
    # Every third step learns (stride 3), the count carried across chunks (phase).
    p.reset(train_seed(5))
    d3 = agent()
    loop.run_agent(d3, p, 300, credit=loop.CounterfactualCredit(4.0, 3), **cf)
    b3, _, _ = _counterfactual_twin(300, 4.0, 5.0, 5, stride=3)
    assert d3.to_bytes() == b3.to_bytes() != a.to_bytes()
    p.reset(train_seed(5))
    e3, u0, c3 = agent(), None, loop.CounterfactualCredit(4.0, 3)
    for n in (100, 7, 193):
        u0 = loop.run_agent(e3, p, n, u0=u0, credit=c3, **cf)["command"][-1]
        # 300 steps so far or fewer: the phase counts them modulo the stride.
        assert 0 <= c3.phase < 3 and c3.waiting == e3.counterfactual_waiting
    assert c3.phase == 300 % 3 and e3.to_bytes() == d3.to_bytes()
    # The plant is commanded by the greedy map: the hindsight formulation's agent differs.
    p.reset(train_seed(5))
    h = agent()
    loop.run_agent(h, p, 300, smooth=5.0, input="disturbance", reward="hindsight")
    assert h.to_bytes() != a.to_bytes()
    # A test run neither learns nor touches the credit.
    p.reset(train_seed(5))
    before, rows = a.to_bytes(), credit.rows.copy()
    loop.run_agent(a, p, 50, learn=False, explore=False, credit=credit, **cf)
    assert a.to_bytes() == before
    np.testing.assert_array_equal(credit.rows, rows)


def test_the_credit_and_its_agent_save_and_resume_as_one():
    # A run of 300 steps cut after 107 (stride 3: mid-count; 11 rows open, some waiting),
    # the credit and its agent saved as one image and resumed: the bytes of one run.
    cf = dict(smooth=5.0, input="disturbance", reward="counterfactual")

    def agent():
        return xcsrr.XCSRR([[-2.0, 12.0]], [[-0.9, 0.1]], seed=4, gamma=0.0)

    p = torso()
    p.reset(train_seed(5))
    whole, credit = agent(), loop.CounterfactualCredit(4.0, 3)
    tr = loop.run_agent(whole, p, 300, credit=credit, **cf)
    p.reset(train_seed(5))
    cut, c = agent(), loop.CounterfactualCredit(4.0, 3)
    u0 = loop.run_agent(cut, p, 107, credit=c, **cf)["command"][-1]
    assert c.open == 11 and c.phase == 107 % 3 and 0 < c.waiting == cut.counterfactual_waiting
    image = c.save(cut)
    del cut, c
    agent2, c2 = loop.resume_credit(image)
    assert (c2.ahead, c2.stride, c2.phase, c2.open) == (4.0, 3, 107 % 3, 11)
    assert agent2.counterfactual_waiting == c2.waiting
    rest = loop.run_agent(agent2, p, 193, u0=u0, credit=c2, **cf)
    assert agent2.to_bytes() == whole.to_bytes()
    np.testing.assert_array_equal(rest["command"], tr["command"][107:])
    np.testing.assert_array_equal(c2.rows, credit.rows)
    assert c2.save(agent2) == credit.save(whole)
    # An image that is not one, a damaged one, an agent out of step with the credit.
    for bad, kind, msg in ((b"XCSRRAG1" + image[8:], ValueError, "bad magic"),
                           (image[:40], ValueError, "damaged"),
                           (image[:-1], ValueError, "damaged|checksum|size"),
                           ("text", TypeError, "bytes")):
        with pytest.raises(kind, match=msg):
            loop.resume_credit(bad)
    with pytest.raises(ValueError, match="awaiting credit differ"):
        c2.save(agent())
    for not_agent in (3, "agent", p):
        with pytest.raises(TypeError, match="agent must be an XCSRR"):
            c2.save(not_agent)
    assert c2.open == 11 and agent2.to_bytes() == whole.to_bytes()  # unchanged


def test_loop_counterfactual_refuses_what_it_cannot_credit():
    p = torso()
    p.reset(train_seed(5))
    a = xcsrr.XCSRR([[-2.0, 12.0]], [[-0.9, 0.1]], seed=4, gamma=0.0)
    before, state = a.to_bytes(), (p.time, p.observe().tolist())
    cf = dict(input="disturbance", reward="counterfactual")
    for kw, msg in (({"ahead": 0.5}, "ahead must be"), ({"ahead": float("nan")}, "ahead must be"),
                    ({"ahead": 2e4}, "ahead must be"), ({"stride": 0}, "stride must be"),
                    ({"stride": 1001}, "stride must be")):
        with pytest.raises(ValueError, match=msg):
            loop.CounterfactualCredit(**kw)
    c2 = loop.CounterfactualCredit(2.0, 3)  # a look-ahead of 6 steps
    for rows, phase, msg in ((np.zeros((6, 2)), 0, "fewer than"), ([[np.nan, 0.0]], 0, "finite"),
                             (np.zeros((1, 2)), 3, "phase"), (np.zeros((1, 2)), -1, "phase")):
        with pytest.raises(ValueError, match=msg):
            c2.restore(np.asarray(rows, float).reshape(len(rows), -1), phase)
        assert c2.open == 0 and c2.phase == 0  # unchanged
    with pytest.raises(ValueError, match="decision 1"):
        loop.run_agent(a, p, 10, decision=2, credit=loop.CounterfactualCredit(), **cf)
    with pytest.raises(ValueError, match="needs a credit object"):
        loop.run_agent(a, p, 10, **cf)
    with pytest.raises(ValueError, match="needs counterfactual credit"):
        loop.run_agent(a, p, 10, input="disturbance", credit=loop.CounterfactualCredit())
    with pytest.raises(TypeError, match="CounterfactualCredit"):
        loop.run_agent(a, p, 10, credit=[0.0, 0.0], **cf)
    # Open rows whose decisions the agent does not hold (a fresh agent), or the reverse.
    c1 = loop.CounterfactualCredit(2.0)
    c1.restore(np.array([[1.0, 0.5]]), 0)
    with pytest.raises(ValueError, match="awaiting credit differ"):
        loop.run_agent(a, p, 10, credit=c1, **cf)
    w = xcsrr.XCSRR([[-2.0, 12.0]], [[-0.9, 0.1]], seed=4, gamma=0.0)
    w.counterfactual_act([1.0], keep=5)
    waiting = w.to_bytes()
    with pytest.raises(ValueError, match="awaiting credit differ"):
        loop.run_agent(w, p, 10, credit=loop.CounterfactualCredit(2.0), **cf)
    assert w.to_bytes() == waiting
    with pytest.raises(ValueError, match="gamma = 0"):
        loop.run_agent(xcsrr.XCSRR([[-2.0, 12.0]], [[-0.9, 0.1]], seed=4), p, 10,
                       credit=loop.CounterfactualCredit(), **cf)
    assert a.to_bytes() == before and (p.time, p.observe().tolist()) == state
    np.testing.assert_array_equal(c1.rows, [[1.0, 0.5]])


def test_loop_options_are_one_struct_checked_once():
    o = loop.options(smooth=5.0, decision=2, input="disturbance", reward="hindsight")
    assert (o.smooth, o.decision, o.input, o.reward, o.drive, o.learn) == (
        5.0, 2, "disturbance", "hindsight", "direct", True)
    for kw, kind, msg in (({"smooth": 0.5}, ValueError, "smooth must be"),
                          ({"smooth": float("inf")}, ValueError, "smooth must be"),
                          ({"episode": 0}, ValueError, "episode must be"),
                          ({"decision": 0}, ValueError, "decision must be"),
                          ({"decision": 1.5}, TypeError, "decision must be an integer"),
                          ({"u0": [np.nan]}, ValueError, "u0"),
                          ({"drive": "torque"}, ValueError, "drive must be"),
                          ({"reward": 3}, ValueError, "reward must be"),
                          ({"ahead": 2.0}, TypeError, "unknown loop option 'ahead'")):
        with pytest.raises(kind, match=msg):
            loop.options(**kw)


def test_loop_decides_on_the_mean_estimate_of_the_last_decision():
    p = torso()
    p.reset(train_seed(2))
    a = xcsrr.XCSRR([[-2.0, 12.0]], [[-0.9, 0.1]], seed=1, gamma=0.0)
    tr = loop.run_agent(a, p, 300, decision=30, smooth=160.0, input="disturbance")
    # The same steps replayed on a twin plant give the per-step estimates.
    twin = torso()
    twin.reset(train_seed(2))
    first = twin.estimate_disturbance()[0]
    est = []
    for u in tr["action"]:
        twin.step_into(u, np.zeros(twin.n_obs + sim.STEP_INFO_SIZE))
        est.append(twin.estimate_disturbance()[0])
    est = np.array(est)
    assert np.all(tr["input"][:30, 0] == first)
    for k in range(30, 300, 30):
        # The input in force from step k on is the mean estimate over steps k-30..k-1.
        assert tr["input"][k, 0] == pytest.approx(est[k - 30:k].mean(), abs=1e-9)
        assert np.all(tr["input"][k:k + 30, 0] == tr["input"][k, 0])
    assert tr["obs"].shape == (300, p.n_obs)
    with pytest.raises(ValueError, match="dimensions"):
        loop.run_agent(xcsrr.XCSRR([[-1.0, 1.0]] * 3, [[-1.0, 1.0]], seed=1), p, 10,
                       input="disturbance")
    with pytest.raises(ValueError, match="input must be"):
        loop.run_agent(a, p, 10, input="estimate")
    # The rig has an estimate too: the loop decides on it there as well.
    rig = sim.BallScrew(sim.ballscrew_params(), 0)
    rig.reset(train_seed(2))
    tr = loop.run_agent(xcsrr.XCSRR([[-14.0, 14.0]], [[-1.0, 1.0]], seed=1), rig, 60,
                        decision=30, input="disturbance")
    assert tr["input"].shape == (60, 1) and np.all(tr["input"][:30, 0] == 0.0)


def test_controllers_take_the_formulation_and_table1_the_papers():
    c = controllers.make("xcsrr_model", torso, 0)
    assert c.input == "disturbance" and c.window == 1 and c.smooth == 90.0
    assert c.decision == 1 and c.reward == "counterfactual" and c.ahead == 60.0
    assert c.stride == 1
    # The learner's defaults for all the formulation does not set (theta_GA in decisions:
    # Table 1's 60 steps at one decision per step), but the counterfactual credit's slow
    # learning rates and the choice, noise and test decisions the formulation was chosen
    # with.
    assert c.agent.params == xcsrr.Params(gamma=0.0, credit_window=1, beta=0.005,
                                          beta_action=0.005, absorb_radius=0.3,
                                          support_margin=1.0, noise_share=0.5,
                                          test_support_prior=0.0, edge_step=0.0,
                                          q_window=1)
    # A slower decision (or multi-step credit) takes the hindsight reward and the
    # learner's rates; asked for explicitly, the counterfactual credit refuses them.
    slow = controllers.make("xcsrr_model", torso, 0, decision=30)
    assert slow.reward == "hindsight" and slow.agent.params.beta == xcsrr.Params().beta
    with pytest.raises(ValueError, match="needs decision 1"):
        controllers.make("xcsrr_model", torso, 0, decision=30, reward="counterfactual")
    with pytest.raises(ValueError, match="ahead must be"):
        controllers.make("xcsrr_model", torso, 0, ahead=0.0)
    # Both motors: a population of 1,000 (2-D match sets of N 7000 cost ~2 ms a step);
    # a given N stays the caller's.
    xz = lambda: tasks.make_plant("torso", "xz", 1.0)  # noqa: E731
    assert controllers.make("xcsrr_model", xz, 0).agent.params.N == 1000
    assert controllers.make("xcsrr_model", xz, 0, params={"N": 500}).agent.params.N == 500
    assert controllers.make("xcsrr_model", xz, 0).agent.params.support_margin == 1.0
    np.testing.assert_allclose(c.agent.input_bounds, [[-2.0, 12.0]])
    # The cancelling box: x = -h F / (m g) for F in [0, 10] N, as a stroke fraction, +-0.1.
    lo = sim.torso_cancel_offset(10.0) / torso().params.stroke_x
    np.testing.assert_allclose(c.agent.action_bounds, [[lo - 0.1, 0.1]])
    t = controllers.make("xcsrr_table1", torso, 0)
    assert t.input == "observation" and t.window == 1 and t.smooth == 60.0
    np.testing.assert_allclose(t.agent.action_bounds, [[-1.0, 1.0]])
    assert t.agent.params.exploration == "roulette"
    assert (t.decision, t.reward) == (30, "measured")
    # Multi-step credit replaces the window; asking for both is an error.
    assert controllers.make("xcsrr_model", torso, 0, gamma=0.71).window == 1
    with pytest.raises(ValueError, match="window"):
        controllers.make("xcsrr_model", torso, 0, gamma=0.71, window=4)
    def ballscrew():
        return sim.BallScrew(sim.ballscrew_params(), 0)

    # The rig's formulation (tests/test_force_drive.py): its estimate as the input, its
    # cycles swinging both ways, [-10, 10] N padded by 20 %; forces in the cancelling box.
    rig = controllers.make("xcsrr_model", ballscrew, 0)
    assert rig.input == "disturbance" and rig.window == 1 and rig.drive == "force"
    np.testing.assert_allclose(rig.agent.input_bounds, [[-14.0, 14.0]])
    with pytest.raises(ValueError, match="drive='force'"):
        controllers.make("xcsrr_model", ballscrew, 0, drive="direct")
    obs = controllers.make("xcsrr_model", ballscrew, 0, input="observation", drive="direct",
                           box="full")
    np.testing.assert_allclose(obs.agent.action_bounds, [[-1.0, 1.0]])
    assert controllers.make("xcsrr_table1", ballscrew, 0).drive == "force"
    assert controllers.make("xcsrr_table1", torso, 0).drive == "direct"
    assert controllers.make("xcsrr_model", ballscrew, 0, params={"epsilon_0": 0.05}) \
        .agent.params.epsilon_0 == 0.05


def _reduction(options, seeds, hold=1.0):
    def torso():  # noqa: F811 - the headline's plant at another hold
        return tasks.make_plant("torso", "x", hold)

    locked = controllers.make("locked", torso, 0)
    valid = [SELECTION_SEED_BASE + j for j in range(5)]

    def ms(ctl):
        out = []
        for s in valid:
            p = torso()
            p.reset(s)
            out.append(float(np.mean(ctl.test(p, 2000)["sensor_torque"][:, 2] ** 2)))
        return out

    base = ms(locked)
    reds = []
    for i in seeds:
        ctl = controllers.make("xcsrr_model", torso, i, **options)
        p = torso()
        p.reset(train_seed(STUDY_SEED_BASE + i))
        for _ in range(44):
            ctl.train(p, 750)
        reds.append(reduction(ms(ctl), base))
    return np.array(reds)


def test_the_formulation_learns_at_the_papers_budget():
    # Measured on these 5 seeds: 0.674 0.681 0.684 0.676 0.667 (the feed-forward 0.665,
    # the best constant 0.536); crediting each decision with the measured reward instead:
    # 0.4 lower and more. The bounds: every seed above 0.62, the mean above 0.65.
    reds = _reduction({}, range(5))
    assert reds.min() > 0.62 and reds.mean() > 0.65, reds
    measured = _reduction({"reward": "measured"}, range(5))
    assert measured.mean() < reds.mean() - 0.4, (reds, measured)


def test_the_counterfactual_credit_beats_the_constant_at_short_holds():
    # Hold 0.25 s (50 steps, shorter than the lag): the best constant 0.520 on these
    # validation sequences. Measured: counterfactual 0.540 0.520 0.545 0.524 0.530 (mean
    # 0.532); the hindsight reward of each step's own disturbance (its formulation, lag
    # 120) 0.481 0.484 0.480 0.486 0.483: it learns the feed-forward, which the
    # disturbance outruns.
    cf = _reduction({}, range(5), hold=0.25)
    hs = _reduction({"reward": "hindsight", "smooth": 120.0}, range(5), hold=0.25)
    assert cf.min() > 0.5 and cf.mean() > 0.52, cf
    assert cf.mean() > hs.mean() + 0.03, (cf, hs)


def test_bad_options_name_the_problem():
    with pytest.raises(ValueError, match="credit_window"):
        xcsrr.Params(credit_window=65)
    with pytest.raises(ValueError, match="credit_cut"):
        xcsrr.Params(credit_window=2, credit_cut=-1.0)
    with pytest.raises(ValueError, match="credit_window"):
        xcsrr.Params(gamma=0.0, credit_window=0)
    for bad in ({"window": 0}, {"window": True}, {"window": 2.5}, {"input": "obs"},
                {"box": "half"}, {"reward": "static"}, {"reward": None}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            controllers.make("xcsrr_model", torso, 0, **bad)
    p = torso()
    a = xcsrr.XCSRR([[-2.0, 12.0]], [[-0.9, 0.1]], seed=1, gamma=0.0)
    before = a.to_bytes()
    with pytest.raises(ValueError, match="input must be"):
        loop.run_agent(a, p, 10, input=5)
    assert a.to_bytes() == before
