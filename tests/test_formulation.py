# SPDX-License-Identifier: MIT
"""The torso formulation of the classifier controllers: the disturbance estimate, the
loop's estimate input, the cancelling box, the credit window, and that together they
learn (bounds from measured values, studies/torso_formulation.py)."""
import numpy as np
import pytest
import xcsrr
from xcsrr import controllers, loop, sim
from xcsrr.experiment import tasks
from xcsrr.experiment.stats import reduction
from xcsrr.seeds import STUDY_SEED_BASE, VALID_SEED_BASE, train_seed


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
    c = controllers.make("xcsrr", torso, 0)
    assert c.input == "disturbance" and c.window == 4 and c.smooth == 160.0
    assert c.agent.params.exploration == "greedy" and c.agent.params.credit_window == 4
    np.testing.assert_allclose(c.agent.input_bounds, [[-2.0, 12.0]])
    # The cancelling box: x = -h F / (m g) for F in [0, 10] N, as a stroke fraction, +-0.1.
    lo = sim.torso_cancel_offset(10.0) / torso().params.stroke_x
    np.testing.assert_allclose(c.agent.action_bounds, [[lo - 0.1, 0.1]])
    t = controllers.make("xcsrr_table1", torso, 0)
    assert t.input == "observation" and t.window == 1 and t.smooth == 60.0
    np.testing.assert_allclose(t.agent.action_bounds, [[-1.0, 1.0]])
    assert t.agent.params.exploration == "roulette"
    # Multi-step credit replaces the window; asking for both is an error.
    assert controllers.make("xcsrr", torso, 0, gamma=0.71).window == 1
    with pytest.raises(ValueError, match="window"):
        controllers.make("xcsrr", torso, 0, gamma=0.71, window=4)
    def ballscrew():
        return sim.BallScrew(sim.ballscrew_params(), 0)

    # The rig's formulation (tests/test_force_drive.py): its estimate as the input, its
    # cycles swinging both ways, [-10, 10] N padded by 20 %; forces in the cancelling box.
    rig = controllers.make("xcsrr", ballscrew, 0)
    assert rig.input == "disturbance" and rig.window == 1 and rig.drive == "force"
    np.testing.assert_allclose(rig.agent.input_bounds, [[-14.0, 14.0]])
    with pytest.raises(ValueError, match="drive='force'"):
        controllers.make("xcsrr", ballscrew, 0, drive="direct")
    obs = controllers.make("xcsrr", ballscrew, 0, input="observation", drive="direct",
                           box="full")
    np.testing.assert_allclose(obs.agent.action_bounds, [[-1.0, 1.0]])
    assert controllers.make("xcsrr_table1", ballscrew, 0).drive == "direct"
    # The torso's error threshold is a pair (0.2 in payoff units): one of it alone is an
    # error, both together are taken.
    for one in ({"epsilon_0": 0.02}, {"epsilon_units": "range"}):
        with pytest.raises(ValueError, match="epsilon_0 and epsilon_units together"):
            controllers.make("xcsrr", torso, 0, params=one)
    both = controllers.make("xcsrr", torso, 0,
                            params={"epsilon_0": 0.02, "epsilon_units": "range"})
    assert (both.agent.params.epsilon_0, both.agent.params.epsilon_units) == (0.02, "range")
    assert controllers.make("xcsrr", ballscrew, 0, params={"epsilon_0": 0.05}) \
        .agent.params.epsilon_0 == 0.05


def _reduction(options, seeds):
    locked = controllers.make("locked", torso, 0)
    valid = [VALID_SEED_BASE + j for j in range(5)]

    def ms(ctl):
        out = []
        for s in valid:
            p = torso()
            p.reset(s)
            out.append(float(np.mean(ctl.test(p, 2000)["hip_torque"][:, 2] ** 2)))
        return out

    base = ms(locked)
    reds = []
    for i in seeds:
        ctl = controllers.make("xcsrr", torso, i, **options)
        p = torso()
        p.reset(train_seed(STUDY_SEED_BASE + i))
        for _ in range(44):
            ctl.train(p, 750)
        reds.append(reduction(ms(ctl), base))
    return np.array(reds)


def test_the_formulation_learns_at_the_papers_budget():
    # Measured on these 5 seeds: 0.568 0.491 0.509 0.574 0.546 (mean 0.538); roulette
    # 0.556 0.256 0.488 0.297 0.468 (mean 0.413); the locked torso 0. The bounds: every
    # seed above 0.44, the mean above 0.50, greedy above roulette by 0.08.
    reds = _reduction({}, range(5))
    assert reds.min() > 0.44 and reds.mean() > 0.50, reds
    roulette = _reduction({"params": {"exploration": "roulette"}}, range(5))
    assert reds.mean() > roulette.mean() + 0.08, (reds, roulette)


def test_bad_options_name_the_problem():
    with pytest.raises(ValueError, match="credit_window"):
        xcsrr.Params(credit_window=2)  # gamma 0.71 by default: n-step credit needs 0
    with pytest.raises(ValueError, match="credit_window"):
        xcsrr.Params(gamma=0.0, credit_window=65)
    with pytest.raises(ValueError, match="credit_window"):
        xcsrr.Params(gamma=0.0, credit_window=0)
    for bad in ({"window": 0}, {"window": True}, {"window": 2.5}, {"input": "obs"},
                {"box": "half"}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            controllers.make("xcsrr", torso, 0, **bad)
    p = torso()
    a = xcsrr.XCSRR([[-2.0, 12.0]], [[-0.9, 0.1]], seed=1, gamma=0.0)
    before = a.to_bytes()
    with pytest.raises(ValueError, match="input must be"):
        loop.run_agent(a, p, 10, input=5)
    assert a.to_bytes() == before
