# SPDX-License-Identifier: MIT
"""xcsrr.envs.wrappers: the classifier controllers' command path for standard RL."""

import gymnasium as gym
import numpy as np
import pytest
import xcsrr
from xcsrr import loop, sim
from xcsrr.envs import TorsoEnv
from xcsrr.envs.wrappers import CommandLag, ControlPath, DecisionPeriod


def _agent(plant, seed=3):
    return xcsrr.XCSRR(np.stack([plant.obs_low, plant.obs_high], 1), [[-1.0, 1.0]] * plant.n_act,
                       seed=seed, N=400)


@pytest.mark.parametrize("motors,decision,lag,steps", [("x", 30, 60.0, 1000),
                                                        ("xz", 7, 1.0, 300),
                                                        ("x", 1, 5.0, 200)])
def test_control_path_is_the_c_loop(motors, decision, lag, steps):
    # The same learning agent through the wrapper and through run_agent: the same trace
    # and the same learned bytes (the last decision is partial when steps % decision).
    plant = sim.Torso(sim.torso_params(motors=motors), 5)
    a, b = _agent(plant), _agent(plant)
    tr = loop.run_agent(a, plant, steps, learn=True, explore=True, episode=1, smooth=lag,
                        decision=decision)
    env = ControlPath(gym.make("xcsrr/Torso-v0", motors=motors, max_episode_steps=steps),
                      decision=decision, lag=lag)
    obs, _ = env.reset(options={"plant_seed": 5})
    k, trunc, cmds, obs_seen = 0, False, [], []
    while not trunc:
        obs_seen.append(obs)
        obs, r, term, trunc, info = env.step(b.act(obs, explore=True, learn=True))
        b.reward(r, True)
        assert not term
        k += info["control_steps"]
        cmds.append(info["command"])
    assert k == steps
    assert a.to_bytes() == b.to_bytes()
    assert np.array_equal(np.array(obs_seen), tr["obs"][::decision])
    ends = np.minimum(np.arange(decision, steps + decision, decision), steps) - 1
    assert np.array_equal(np.array(cmds), tr["action"][ends])


def test_decision_period_holds_the_action_and_averages_the_reward():
    e = DecisionPeriod(TorsoEnv(), decision=4)
    ref = TorsoEnv()
    e.reset(options={"plant_seed": 2})
    ref.reset(options={"plant_seed": 2})
    a = np.array([0.4])
    o, r, _, _, info = e.step(a)
    rs = [ref.step(a) for _ in range(4)]
    assert info["control_steps"] == 4
    assert np.array_equal(o, rs[-1][0]) and r == sum(x[1] for x in rs) / 4


def test_command_lag_is_a_first_order_lag_from_zero_at_reset():
    e = CommandLag(TorsoEnv(), lag=4)
    e.reset(seed=0)
    cmds = [e.step(np.array([1.0]))[4]["command"][0] for _ in range(3)]
    assert cmds == [0.25, 0.25 + 0.25 * 0.75, 0.4375 + 0.25 * 0.5625]
    e.reset(seed=0)
    assert e.u[0] == 0.0 and e.step(np.array([2.0]))[4]["command"][0] == 0.25  # clipped to 1
    assert CommandLag(TorsoEnv(), lag=1).step(np.array([0.3]))[4]["command"][0] == 0.3


@pytest.mark.parametrize("kw", [{"decision": 0}, {"decision": 1.5}, {"decision": True},
                                {"lag": 0.5}, {"lag": float("nan")}, {"lag": "60"}])
def test_bad_options_raise(kw):
    with pytest.raises(ValueError):
        ControlPath(TorsoEnv(), **kw)


def test_bad_actions_leave_the_command_unchanged():
    e = ControlPath(TorsoEnv())
    e.reset(seed=0)
    e.step(np.array([0.5]))
    u = e.u.copy()
    for bad in (np.array([np.nan]), np.zeros(2)):
        with pytest.raises(ValueError):
            e.step(bad)
    with pytest.raises(TypeError):
        e.step(["a"])
    assert np.array_equal(e.u, u)
