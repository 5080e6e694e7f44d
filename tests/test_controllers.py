# SPDX-License-Identifier: MIT
import numpy as np
import pytest
from xcsrr import controllers, seeds, sim
from xcsrr.controllers._base import outputs_of

STEPS = 1500


def torso():
    return sim.Torso(sim.torso_params())


def slow_torso():
    return sim.Torso(sim.torso_params(disturbance={"hold": 4.0, "smooth": 0.5}))


def rms_cost(tr, c):
    return float(np.sqrt(np.mean(outputs_of(tr, c.spec.cost) ** 2)))


def run_test(c, factory, seed, steps=STEPS):
    p = factory()
    p.reset(seed)
    return c.test(p, steps, seed=seed)


@pytest.fixture(scope="module")
def lqr():
    return controllers.make("lqr", torso, 0)


@pytest.fixture(scope="module")
def locked_rms():
    c = controllers.make("locked", torso, 0)
    return rms_cost(run_test(c, torso, seeds.eval_seed(0)), c)


def test_names_and_errors():
    assert set(controllers.NAMES) >= {"locked", "xcsrr", "xcsrr_adaptive", "xcsr", "nn",
                                      "lqr", "oracle"}
    with pytest.raises(ValueError):
        controllers.make("pid", torso, 0)
    with pytest.raises(ValueError):
        controllers.make("xcsrr", torso, 0, bogus=1)
    with pytest.raises(ValueError):
        controllers.make("xcsrr", torso, 0, params={"no_such_param": 1})
    with pytest.raises(ValueError):
        controllers.make("locked", torso, -1)
    with pytest.raises(ValueError):
        controllers.make("xcsrr", torso, 0, action_levels=5)  # only xcsr has levels
    with pytest.raises(ValueError):
        controllers.make("nn", torso, 0, hidden=0)


def test_flags():
    flags = {n: controllers.make(n, torso, 0) for n in ("locked", "xcsrr", "nn")}
    assert not flags["locked"].learns and flags["xcsrr"].learns and flags["nn"].learns
    assert all(c.causal for c in flags.values())


def test_locked_zero_actions():
    c = controllers.make("locked", torso, 0)
    p = torso()
    p.reset(seeds.eval_seed(0))
    assert c.train(p, 10) == {}
    tr = c.test(p, 200)
    assert np.all(tr["action"] == 0.0) and tr["action"].shape == (200, 1)
    assert np.all(tr["q"][:, 1] == pytest.approx(0.0, abs=1e-6))


@pytest.mark.parametrize("name", ["xcsrr", "xcsrr_adaptive", "xcsr"])
def test_classifier_determinism_and_frozen_test(name):
    traces, blobs = [], []
    for _ in range(2):
        c = controllers.make(name, torso, 3, gamma=0.0)
        p = torso()
        p.reset(seeds.train_seed(1))
        tr = c.train(p, 300)
        before = c.state_bytes()
        p.reset(seeds.eval_seed(1))
        tt = c.test(p, 200)
        assert c.state_bytes() == before
        traces.append((tr, tt))
        blobs.append(before)
    assert blobs[0] == blobs[1]
    for a, b in zip(traces[0], traces[1]):
        for k in sim_keys():
            np.testing.assert_array_equal(a[k], b[k])


def sim_keys():
    return ("obs", "action", "reward", "hip_force", "hip_torque", "disturbance", "q", "qd")


def test_xcsr_discrete_actions():
    # Without the command lag the applied actions are the discrete levels themselves.
    c = controllers.make("xcsr", torso, 0, action_levels=3, smooth=1.0, decision=1)
    p = torso()
    p.reset(seeds.train_seed(0))
    tr = c.train(p, 300)
    levels = np.unique(np.round(tr["action"], 9))
    assert set(levels) <= {-1.0, 0.0, 1.0}
    # With decisions every 30 steps the agent's command is held: the lagged command
    # approaches one level geometrically within each decision period.
    c = controllers.make("xcsr", torso, 0, action_levels=3, smooth=10.0, decision=30)
    tr = c.train(p, 300)
    u = tr["action"][:, 0]
    target = u[29] + (u[29] - u[28]) * 9.0  # u[k] = u[k-1] + (a - u[k-1]) / 10
    assert np.round(target, 6) in (-1.0, 0.0, 1.0)


def test_lqr_beats_locked(lqr, locked_rms):
    tr = run_test(lqr, torso, seeds.eval_seed(0))
    assert rms_cost(tr, lqr) < 0.6 * locked_rms
    assert lqr.learns is False and lqr.causal


def test_oracle_beats_lqr_within_limits(lqr):
    o = controllers.make("oracle", torso, 0)
    assert not o.causal and not o.learns
    tr = run_test(o, torso, seeds.eval_seed(0))
    assert rms_cost(tr, o) < rms_cost(run_test(lqr, torso, seeds.eval_seed(0)), lqr)
    p = torso().params
    assert np.abs(tr["q"][:, 1]).max() <= p.stroke_x
    assert np.abs(tr["qd"][:, 1]).max() <= p.motor_vmax + 1e-9
    # The identified model replays the plan within 1% of the locked moment's RMS.
    assert o.replay_error < 0.01
    p2 = torso()
    p2.reset(seeds.eval_seed(0))
    with pytest.raises(ValueError):
        o.test(p2, 10)


def test_oracle_ballscrew_limits():
    o = controllers.make("oracle", sim.BallScrew, 0)
    tr = run_test(o, sim.BallScrew, seeds.eval_seed(0), 800)
    assert np.abs(tr["q"][:, 0]).max() < sim.BallScrew().params.stroke
    assert o.replay_error < 0.5


def test_nn_learns_slow_disturbance():
    c = controllers.make("nn", slow_torso, 0)
    lk = controllers.make("locked", slow_torso, 0)
    base = rms_cost(run_test(lk, slow_torso, seeds.eval_seed(0), 2000), lk)
    before = rms_cost(run_test(c, slow_torso, seeds.eval_seed(0), 2000), c)
    p = slow_torso()
    p.reset(seeds.train_seed(0))
    c.train(p, 5000)
    blob = c.state_bytes()
    after = rms_cost(run_test(c, slow_torso, seeds.eval_seed(0), 2000), c)
    assert c.state_bytes() == blob
    assert after < 0.8 * before and after < 0.8 * base


def test_nn_determinism():
    out = []
    for _ in range(2):
        c = controllers.make("nn", torso, 5)
        p = torso()
        p.reset(seeds.train_seed(2))
        out.append(c.train(p, 400)["action"])
    np.testing.assert_array_equal(out[0], out[1])


def test_nn_trace_records_the_joints():
    c = controllers.make("nn", torso, 0)
    p = torso()
    p.reset(seeds.train_seed(0))
    tr = c.train(p, 200)
    assert np.any(tr["q"] != 0) and np.any(tr["qd"] != 0)
    assert np.array_equal(tr["q"][-1], p.joint_positions)
