# SPDX-License-Identifier: MIT
import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from xcsrr import envs

envs.register_envs()
IDS = ["xcsrr/Torso-v0", "xcsrr/BallScrew-v0"]


@pytest.mark.parametrize("env_id", IDS)
def test_check_env_passes(env_id):
    check_env(gym.make(env_id).unwrapped, skip_render_check=False)


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_same_trajectory(env_id):
    def run():
        e = gym.make(env_id)
        obs, _ = e.reset(seed=42)
        e.action_space.seed(0)
        out = [obs]
        for _ in range(500):
            o, r, term, trunc, info = e.step(e.action_space.sample())
            out.append(np.concatenate([o, [r], info["hip_force"], info["hip_torque"],
                                       info["disturbance"]]))
        return np.concatenate(out)

    a, b = run(), run()
    assert np.array_equal(a, b)
    e = gym.make(env_id)
    e.reset(seed=43)
    o = [e.step(np.zeros(e.action_space.shape))[4]["disturbance"] for _ in range(400)]
    e.reset(seed=42)
    p = [e.step(np.zeros(e.action_space.shape))[4]["disturbance"] for _ in range(400)]
    assert not np.array_equal(np.array(o), np.array(p))


@pytest.mark.parametrize("env_id", IDS)
def test_info_and_spaces(env_id):
    e = gym.make(env_id)
    obs, info = e.reset(seed=1)
    assert e.observation_space.contains(obs)
    assert np.all(np.isfinite(e.observation_space.low))
    assert np.all(np.isfinite(e.observation_space.high))
    assert e.action_space.low.min() == -1.0 and e.action_space.high.max() == 1.0
    for _ in range(200):
        obs, r, term, trunc, info = e.step(e.action_space.sample())
        assert e.observation_space.contains(obs)
        assert 0.0 <= r <= 10.0
        for k in ("hip_force", "hip_torque", "disturbance"):
            assert info[k].shape == (3,)


def test_paper_observation_has_three_inputs_and_xz_has_two_actions():
    assert gym.make("xcsrr/Torso-v0").observation_space.shape == (3,)
    e = gym.make("xcsrr/Torso-v0", motors="xz")
    assert e.action_space.shape == (2,) and e.observation_space.shape == (6,)
    assert gym.make("xcsrr/BallScrew-v0").observation_space.shape == (3,)


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("bad", [np.array([np.nan]), np.array([np.inf]), np.zeros(3),
                                 np.zeros((1, 1)), [0.0, 0.0], np.zeros(0)])
def test_bad_actions_raise_value_error(env_id, bad):
    e = gym.make(env_id).unwrapped
    e.reset(seed=0)
    with pytest.raises(ValueError):
        e.step(bad)


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("bad", [["0.3"], "0.3", "x", [b"1"], np.array(["0.3"]), [None],
                                 [True], np.array([True]), [object()], {"a": 1}, [1 + 2j]])
def test_non_numeric_actions_raise_type_error(env_id, bad):
    e = gym.make(env_id).unwrapped
    e.reset(seed=0)
    with pytest.raises(TypeError, match="action"):
        e.step(bad)


@pytest.mark.parametrize("env_id", IDS)
def test_numeric_actions_of_any_number_type_step(env_id):
    e = gym.make(env_id).unwrapped
    e.reset(seed=0)
    for a in ([0], [np.float32(0.25)], np.array([1], dtype=np.int64), (0.5,)):
        e.step(a)


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("bad,error", [("1", TypeError), (1.5, TypeError), (True, TypeError),
                                       ([1], TypeError), (-1, ValueError),
                                       (2**64, ValueError)])
def test_bad_seeds_are_refused(env_id, bad, error):
    e = gym.make(env_id).unwrapped
    with pytest.raises(error, match="seed"):
        e.reset(seed=bad)
    with pytest.raises(error, match="seed"):
        e.reset(seed=0, options={"plant_seed": bad})
    e.reset(seed=np.int64(3), options={"plant_seed": 2**64 - 1})


def test_truncation_is_the_time_limit():
    e = gym.make("xcsrr/Torso-v0", max_episode_steps=5)
    e.reset(seed=0)
    flags = [e.step(np.zeros(1))[3] for _ in range(5)]
    assert flags == [False] * 4 + [True]


def test_unknown_parameter_raises():
    with pytest.raises(TypeError):
        gym.make("xcsrr/Torso-v0", mass_q=3.0)
    with pytest.raises(ValueError):
        gym.make("xcsrr/Torso-v0", motors="y")


def test_parameters_reach_the_plant():
    e = gym.make("xcsrr/Torso-v0", mass_x=7.5, disturbance=dict(hold=2.0)).unwrapped
    assert e.plant.params.mass_x == 7.5 and e.plant.params.disturbance.hold == 2.0


def test_plant_seed_option_matches_the_plant():
    from xcsrr import loop, sim

    e = gym.make("xcsrr/Torso-v0").unwrapped
    e.reset(seed=0, options={"plant_seed": 77})
    d = np.array([e.step(np.zeros(1))[4]["disturbance"] for _ in range(300)])
    tr = loop.run_actions(sim.Torso(seed=77), np.zeros((300, 1)))
    assert np.array_equal(d, tr["disturbance"])


@pytest.mark.parametrize("env_id", IDS)
def test_rgb_array_render_shows_the_state(env_id, tmp_path):
    e = gym.make(env_id, render_mode="rgb_array")
    e.reset(seed=3)
    img0 = e.render()
    assert img0.dtype == np.uint8 and img0.shape == (240, 320, 3)
    assert img0.std() > 5.0
    for _ in range(200):
        e.step(np.ones(e.action_space.shape))
    img1 = e.render()
    assert np.count_nonzero(np.any(img0 != img1, axis=2)) > 50
    path = tmp_path / "state.png"
    e.unwrapped.snapshot(path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_no_render_mode_renders_nothing():
    e = gym.make("xcsrr/Torso-v0").unwrapped
    e.reset(seed=0)
    assert e.render() is None
