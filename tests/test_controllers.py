# SPDX-License-Identifier: MIT
import numpy as np
import pytest
from xcsrr import controllers, loop, seeds, sim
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
    assert set(controllers.NAMES) >= {"locked", "xcsrr_model", "xcsrr_model_adaptive", "xcsr", "nn",
                                      "lqr", "oracle"}
    with pytest.raises(ValueError):
        controllers.make("pid", torso, 0)
    with pytest.raises(ValueError):
        controllers.make("xcsrr_model", torso, 0, bogus=1)
    with pytest.raises(ValueError):
        controllers.make("xcsrr_model", torso, 0, params={"no_such_param": 1})
    with pytest.raises(ValueError):
        controllers.make("locked", torso, -1)
    with pytest.raises(ValueError):
        controllers.make("xcsrr_model", torso, 0, action_levels=5)  # only xcsr has levels
    with pytest.raises(ValueError):
        controllers.make("nn", torso, 0, hidden=0)


def test_flags():
    flags = {n: controllers.make(n, torso, 0) for n in ("locked", "xcsrr_model", "nn")}
    assert not flags["locked"].learns and flags["xcsrr_model"].learns and flags["nn"].learns
    assert all(c.causal for c in flags.values())


def test_locked_zero_actions():
    c = controllers.make("locked", torso, 0)
    p = torso()
    p.reset(seeds.eval_seed(0))
    assert c.train(p, 10) == {}
    tr = c.test(p, 200)
    assert np.all(tr["action"] == 0.0) and tr["action"].shape == (200, 1)
    assert np.all(tr["q"][:, 1] == pytest.approx(0.0, abs=1e-6))


@pytest.mark.parametrize("name", ["xcsrr_model", "xcsrr_model_adaptive", "xcsr"])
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
    return ("obs", "action", "reward", "sensor_force", "sensor_torque", "disturbance", "q", "qd")


def test_xcsr_discrete_actions():
    # Without the command lag the applied actions are the discrete levels themselves.
    # In the cancelling box [lo, hi] the 3 levels are lo, its centre and hi.
    c = controllers.make("xcsr", torso, 0, action_levels=3, smooth=1.0, decision=1)
    lo, hi = c.agent.action_bounds[0]
    assert lo == pytest.approx(-0.8645, abs=1e-3) and hi == pytest.approx(0.1)
    allowed = np.round([lo, 0.5 * (lo + hi), hi], 6)
    p = torso()
    p.reset(seeds.train_seed(0))
    tr = c.train(p, 300)
    levels = np.unique(np.round(tr["action"], 6))
    assert len(levels) >= 2 and set(levels) <= set(allowed)
    # With decisions every 30 steps the agent's command is held: the lagged command
    # approaches one level geometrically within each decision period.
    c = controllers.make("xcsr", torso, 0, action_levels=3, smooth=10.0, decision=30)
    tr = c.train(p, 300)
    u = tr["action"][:, 0]
    target = u[29] + (u[29] - u[28]) * 9.0  # u[k] = u[k-1] + (a - u[k-1]) / 10
    assert np.round(target, 6) in allowed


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


def test_nn_step_size_decays():
    # Adam's step lr / (1 + t / lr_decay): with lr_decay = 1 window the weights move far
    # less over the same 20 windows than with a constant step (sum of steps ~3.6 vs 20).
    def moved(decay):
        c = controllers.make("nn", torso, 0, lr_decay=decay)
        w0 = {k: v.copy() for k, v in c.theta.items()}
        p = torso()
        p.reset(seeds.train_seed(0))
        c.train(p, 1200)
        return sum(float(np.abs(c.theta[k] - w0[k]).sum()) for k in w0)

    slow, constant = moved(1.0), moved(None)
    assert slow < 0.5 * constant, (slow, constant)
    assert controllers.make("nn", torso, 0).options["lr_decay"] == 550.0
    with pytest.raises(ValueError, match="lr_decay"):
        controllers.make("nn", torso, 0, lr_decay=0)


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


# ---- the yardsticks ------------------------------------------------------------------

def test_golden_finds_a_known_minimum():
    from xcsrr.controllers.yardstick import golden
    assert golden(lambda x: (x - 0.3137) ** 2, -1.0, 1.0) == pytest.approx(0.3137, abs=1e-3)
    # At the bound, and with a kink.
    assert golden(lambda x: (x - 2.0) ** 2, -1.0, 1.0) == pytest.approx(1.0, abs=1e-3)
    assert golden(lambda x: abs(x + 0.61), -1.0, 1.0) == pytest.approx(-0.61, abs=1e-3)


def test_lagged_is_run_agents_command_lag():
    from xcsrr.controllers.yardstick import lagged
    u, want = np.zeros(1), []
    for _ in range(200):
        u = u + (np.array([-0.4]) - u) / 60.0
        want.append(u.copy())
    np.testing.assert_allclose(lagged([-0.4], 200, 60.0), np.array(want), rtol=1e-12)


def test_constant_fit_matches_brute_force_on_the_training_sequences():
    # A hand-made case: a short training sequence, where the cost of every constant on
    # a fine grid is computed by brute force; the fit must land at the grid's minimum.
    c = controllers.make("constant", torso, 0, fit_seeds=[3], fit_steps=1200)
    assert not c.learns and c.causal and c.value.shape == (1,)
    grid = np.linspace(-1.0, 1.0, 401)
    costs = [c.cost([v], [3], 1200) for v in grid]
    best = grid[int(np.argmin(costs))]
    assert abs(c.value[0] - best) <= 0.006
    assert c.fit_cost <= min(costs) + 1e-9
    # The test applies exactly the lagged constant.
    tr = run_test(c, torso, seeds.eval_seed(0), 300)
    from xcsrr.controllers.yardstick import lagged
    np.testing.assert_allclose(tr["action"], lagged(c.value, 300, 60.0))


def test_constant_two_motors_is_a_2d_fit():
    xz = lambda: sim.Torso(sim.torso_params(motors="xz"))  # noqa: E731
    c = controllers.make("constant", xz, 0, fit_seeds=[1], fit_steps=800)
    assert c.value.shape == (2,)
    base = c.cost(c.value, [1], 800)
    for dx in ((0.02, 0), (-0.02, 0), (0, 0.02), (0, -0.02)):
        assert c.cost(np.clip(c.value + dx, -1, 1), [1], 800) >= base - 1e-12


def test_feedforward_estimates_the_disturbance_and_beats_locked(locked_rms):
    ff = controllers.make("feedforward", torso, 0, smooth=120.0)
    p = torso()
    p.reset(seeds.eval_seed(0))
    # The target cancels a steady force: x = -h F / (m g), as a stroke fraction, clipped.
    pp = torso().params
    scale = pp.mass_x * pp.gravity * pp.stroke_x / pp.shoulder_height
    assert ff.target([4.0])[0] == pytest.approx(-4.0 / scale)
    assert ff.target([100.0])[0] == -1.0 and ff.target([-100.0])[0] == 1.0
    tr = run_test(ff, torso, seeds.eval_seed(0))
    assert rms_cost(tr, ff) < 0.7 * locked_rms
    # By default a new target every step, on the last step's estimate: the target
    # recovered from the lagged command is the cancelling command of the step before.
    assert ff.decision == 1
    a = tr["action"][:, 0]
    target = (a[1:] - (1 - 1 / 120.0) * a[:-1]) * 120.0
    est = tr["disturbance"][:, 0]  # the true force: the estimate is close to it
    assert np.abs(target[200:] - np.clip(-est[:-1][200:] / scale, -1, 1)).mean() < 0.02
    # With decision 30: a new target only every 30 steps.
    ff = controllers.make("feedforward", torso, 0, smooth=120.0, decision=30)
    tr = run_test(ff, torso, seeds.eval_seed(0))
    a = tr["action"][:, 0]
    target = a[1:] - (1 - 1 / 120.0) * a[:-1]
    changes = np.flatnonzero(np.abs(np.diff(target)) > 1e-12) + 2
    assert np.all(changes % 30 == 0)


def test_nn_takes_its_own_validated_command_path():
    from xcsrr.controllers.classifier import DEFAULTS
    from xcsrr.plants.torso import FORMULATION
    c = controllers.make("nn", torso, 0)
    # The torso: a target every step (the classifier controllers' decision) through a
    # 160-step lag, 16 neurons of time constant 8.6 (its search's best; theirs is 90).
    assert c.decision == FORMULATION["decision"] == 1 and 1 / c.beta == 160.0
    assert c.options["hidden"] == 16 and round(c.options["tau"], 1) == 8.6
    # The rig: one decision per epoch, the nut force through the force drive, lag 10.
    rig = controllers.make("nn", lambda: sim.BallScrew(sim.ballscrew_params(), 0), 0)
    assert rig.decision == DEFAULTS["decision"] and 1 / rig.beta == 10.0
    assert rig.drive == "force"
    c = controllers.make("nn", torso, 0, smooth=1.0, decision=10)
    tr = run_test(c, torso, seeds.eval_seed(0), 100)
    a = tr["action"][:, 0]
    # Lag 1: the command is the target, held over each decision period.
    assert np.all(np.diff(a).reshape(-1)[np.arange(99) % 10 != 9] == 0)


@pytest.mark.parametrize("name", ["nn", "locked", "lqr"])
def test_a_plant_of_the_other_kind_is_refused(name):
    # The torso's and the rig's observations have the same shape: nn trained on the rig
    # with the torso's scaling and cost (xcsrr refused the same call).
    c = controllers.make(name, torso, 0)
    rig = sim.BallScrew()
    with pytest.raises(ValueError, match="made for a torso plant, got a ballscrew plant"):
        c.train(rig, 10)
    with pytest.raises(ValueError, match="made for a torso plant"):
        c.test(rig, 10)


def test_counterfactual_snapshot_holds_the_credit():
    # With the counterfactual credit the snapshot is the credit's image (its look-ahead
    # and open rows with the agent), not the agent's bytes alone: it resumes to the same
    # agent, and it differs from the agent's bytes while rows are open.
    c = controllers.make("xcsrr_model", torso, 2, gamma=0.0)
    assert c.credit is not None
    p = torso()
    p.reset(seeds.train_seed(2))
    c.train(p, 120)
    blob = c.state_bytes()
    image = blob[:len(blob) - len(c.model.state().tobytes())] if c.model is not None else blob
    assert image == c.credit.save(c.agent)
    assert image != c.agent.to_bytes()
    agent, _ = loop.resume_credit(image)
    assert agent.to_bytes() == c.agent.to_bytes()
