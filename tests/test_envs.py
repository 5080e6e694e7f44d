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
            out.append(np.concatenate([o, [r], info["sensor_force"], info["sensor_torque"],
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
        for k in ("sensor_force", "sensor_torque", "disturbance"):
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
def test_step_outputs_and_record_are_the_steps_own(env_id):
    # The observation and the info's arrays are copies: a later step, or a write into
    # one of them, changes none of the others; the recorded action is a copy of the
    # caller's (which may change it after the call); a refused action records nothing.
    e = gym.make(env_id).unwrapped
    e.reset(seed=3)
    a = np.full(e.action_space.shape, 0.5)
    obs, _, _, _, info = e.step(a)
    kept = [obs.copy()] + [info[k].copy() for k in ("sensor_force", "sensor_torque",
                                                     "disturbance")]
    a[:] = -0.25
    e.step(a)
    assert np.array_equal(e._actions[0], np.full(a.shape, 0.5))
    assert np.array_equal(e._actions[1], np.full(a.shape, -0.25))
    got = [obs] + [info[k] for k in ("sensor_force", "sensor_torque", "disturbance")]
    assert all(np.array_equal(x, y) for x, y in zip(got, kept))
    obs[:] = 7.0
    assert all(np.array_equal(x, y) for x, y in zip(got[1:], kept[1:]))
    a[0] = np.nan
    with pytest.raises(ValueError, match="finite"):
        e.step(a)
    assert len(e._actions) == 2


def test_a_strided_action_steps_as_its_contiguous_copy():
    # The two-action torso: a float64 view with a stride reaches the plant as its values,
    # and the record holds them.
    envs_ = [gym.make("xcsrr/Torso-v0", motors="xz").unwrapped for _ in range(2)]
    for e in envs_:
        e.reset(seed=5)
    grid = np.array([[0.75, 9.0, -0.5, 9.0], [-0.25, 9.0, 0.5, 9.0]])
    for row in grid:
        view = row[::2]
        assert not view.flags.c_contiguous
        x, y = envs_[0].step(view), envs_[1].step(np.ascontiguousarray(view))
        assert x[0].tobytes() == y[0].tobytes() and x[1] == y[1]
    assert np.array_equal(envs_[0]._actions, grid[:, ::2])
    assert np.array_equal(envs_[0]._actions, envs_[1]._actions)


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


# ---- registration, time limit, reward shapes, dtype, copies ---------------------------

def _fresh(code):
    import os
    import subprocess
    import sys

    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=dict(os.environ), check=True).stdout.strip()


def test_import_xcsrr_does_not_import_gymnasium_and_still_registers():
    out = _fresh("import sys, xcsrr; print('gymnasium' in sys.modules); import gymnasium as gym;"
                 " e = gym.make('xcsrr/Torso-v0'); print(e.spec.max_episode_steps);"
                 " print(gym.make('xcsrr/BallScrew-v0').spec.id)")
    assert out.split() == ["False", "2000", "xcsrr/BallScrew-v0"]
    # Gymnasium first, then xcsrr; and without importing xcsrr ("module:id").
    assert _fresh("import gymnasium as gym, xcsrr; print(gym.make('xcsrr/Torso-v0').spec.id)"
                  ) == "xcsrr/Torso-v0"
    assert _fresh("import gymnasium as gym; print(gym.make('xcsrr:xcsrr/Torso-v0').spec.id)"
                  ) == "xcsrr/Torso-v0"
    # A check that Gymnasium is installed (the CLI's) does not use up the registration.
    assert _fresh("import importlib.util, xcsrr; importlib.util.find_spec('gymnasium');"
                  " import gymnasium as gym; print(gym.make('xcsrr/Torso-v0').spec.id)"
                  ) == "xcsrr/Torso-v0"


def test_the_entry_point_is_declared_and_registers():
    import importlib
    import pathlib

    try:
        import tomllib
    except ImportError:  # Python < 3.11
        tomllib = pytest.importorskip("tomli")
    root = pathlib.Path(__file__).resolve().parents[1]
    meta = tomllib.loads((root / "pyproject.toml").read_text())
    ep = meta["project"]["entry-points"]["gymnasium.envs"]["xcsrr"]
    mod, attr = ep.split(":")
    getattr(importlib.import_module(mod), attr)()
    assert "xcsrr/Torso-v0" in gym.registry


def test_time_limit_counts_and_the_env_never_truncates():
    assert all(gym.spec(i).max_episode_steps == 2000 for i in IDS)
    e = gym.make("xcsrr/Torso-v0", max_episode_steps=2500)
    assert e.spec.max_episode_steps == 2500
    e.reset(seed=0)
    flags = [e.step(np.zeros(1))[3] for _ in range(2500)]
    assert not any(flags[:-1]) and flags[-1]
    u = gym.make("xcsrr/Torso-v0").unwrapped
    u.reset(seed=0)
    assert not any(u.step(np.zeros(1))[2] or u.step(np.zeros(1))[3] for _ in range(1100))
    with pytest.raises(TypeError, match="max_episode_steps"):
        envs.TorsoEnv(episode_steps=5)


def _big_moments(env_id, reward, steps=300):
    e = gym.make(env_id, reward=reward).unwrapped
    e.reset(seed=0, options={"plant_seed": 3})
    return np.array([e.step(np.ones(e.action_space.shape) * (-1) ** (k // 3))[1]
                     for k in range(steps)])


@pytest.mark.parametrize("env_id", IDS)
def test_reward_shapes(env_id):
    clipped = _big_moments(env_id, "clipped")
    linear = _big_moments(env_id, "linear")
    quadratic = _big_moments(env_id, "quadratic")
    pos = clipped > 0
    assert np.allclose(linear[pos], clipped[pos], rtol=0, atol=1e-9)
    assert np.all(linear[~pos] <= 1e-9) and (~pos).any() and linear.min() < -1.0
    e = 1.0 - linear / 10.0
    assert np.allclose(quadratic, 10.0 * (1.0 - e * e))
    with pytest.raises(ValueError, match="reward"):
        gym.make(env_id, reward="cubic")


def test_motors_xz_linear_reward_matches_the_plant():
    c = gym.make("xcsrr/Torso-v0", motors="xz").unwrapped
    lin = gym.make("xcsrr/Torso-v0", motors="xz", reward="linear").unwrapped
    for x in (c, lin):
        x.reset(seed=1)
    for k in range(300):
        a = np.array([np.sin(k / 7.0), np.cos(k / 5.0)])
        rc, rl = c.step(a)[1], lin.step(a)[1]
        assert rc == 0.0 or abs(rc - rl) < 1e-9


@pytest.mark.parametrize("env_id", IDS)
def test_float32_spaces(env_id):
    e = gym.make(env_id, dtype=np.float32)
    assert e.observation_space.dtype == np.float32 and e.action_space.dtype == np.float32
    obs, _ = e.reset(seed=0)
    assert obs.dtype == np.float32 and e.observation_space.contains(obs)
    obs, *_ = e.step(e.action_space.sample())
    assert obs.dtype == np.float32
    check_env(gym.make(env_id, dtype=np.float32).unwrapped, skip_render_check=True)
    with pytest.raises(ValueError, match="dtype"):
        gym.make(env_id, dtype=np.int32)


@pytest.mark.parametrize("env_id", IDS)
def test_sb3_env_checker(env_id):
    sb3_checker = pytest.importorskip("stable_baselines3.common.env_checker")
    from xcsrr.envs.wrappers import ControlPath

    sb3_checker.check_env(gym.make(env_id, dtype=np.float32).unwrapped)
    sb3_checker.check_env(ControlPath(gym.make(env_id, dtype=np.float32)))


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_copies_continue_bit_for_bit(env_id, how):
    import copy
    import pickle

    from xcsrr.envs.wrappers import ControlPath

    e = ControlPath(gym.make(env_id, reward="linear", dtype=np.float32), decision=7, lag=9)
    fresh = pickle.loads(pickle.dumps(e)) if how == "pickle" else copy.deepcopy(e)
    e.reset(seed=5)
    e.action_space.seed(11)
    rng = np.random.default_rng(0)
    for _ in range(40):
        e.step(rng.uniform(-1, 1, e.action_space.shape))
    c = pickle.loads(pickle.dumps(e)) if how == "pickle" else copy.deepcopy(e)
    assert c.unwrapped.plant is not e.unwrapped.plant
    # The spaces' generators are copied too.
    assert np.array_equal(c.action_space.sample(), e.action_space.sample())
    for _ in range(246):
        a = rng.uniform(-1, 1, e.action_space.shape)
        x, y = e.step(a), c.step(a)
        assert np.array_equal(x[0], y[0]) and x[1] == y[1] and x[2:4] == y[2:4]
        assert all(np.array_equal(x[4][k], y[4][k]) for k in x[4])
    # The copied TimeLimit counted on: 2000 control steps, the last decision of 5.
    assert x[3] and y[3] and x[4]["control_steps"] == 2000 - 285 * 7
    # The generator is copied too: the same reset draws the same plant seed.
    assert c.reset()[1]["plant_seed"] == e.reset()[1]["plant_seed"]
    assert fresh.reset(seed=5)[1]["plant_seed"] == c.reset(seed=5)[1]["plant_seed"]


def test_make_vec_sync():
    v = gym.make_vec("xcsrr/Torso-v0", num_envs=3, vectorization_mode="sync", dtype=np.float32)
    obs, info = v.reset(seed=[1, 2, 3])
    assert obs.shape == (3, 3) and obs.dtype == np.float32
    o, r, term, trunc, info = v.step(np.zeros((3, 1), np.float32))
    assert r.shape == (3,) and not term.any() and not trunc.any()
    v.close()


def test_importing_the_envs_module_first_registers_the_environments():
    import subprocess
    import sys
    code = ("from xcsrr.envs import TorsoEnv\n"
            "import gymnasium as gym\n"
            "env = gym.make('xcsrr/Torso-v0')\n"
            "assert isinstance(env.unwrapped, TorsoEnv)\n")
    out = subprocess.run([sys.executable, "-W", "error", "-c", code], capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stderr[-2000:]
