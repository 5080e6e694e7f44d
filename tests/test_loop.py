# SPDX-License-Identifier: MIT
import numpy as np
import pytest
import xcsrr
from xcsrr import envs, loop, seeds, sim


def agent_for(plant, seed=1, **kw):
    lo, hi = plant.obs_low, plant.obs_high
    kw.setdefault("N", 400)
    return xcsrr.XCSRR(np.stack([lo, hi], 1), [[-1.0, 1.0]] * plant.n_act, seed=seed, **kw)


def test_agent_loop_trace_shapes_and_ranges():
    plant = sim.Torso(seed=seeds.train_seed(0))
    tr = loop.run_agent(agent_for(plant), plant, 1500)
    assert tr["obs"].shape == (1500, 3) and tr["action"].shape == (1500, 1)
    assert tr["q"].shape == (1500, 4) and tr["qd"].shape == (1500, 4)
    for k in ("sensor_force", "sensor_torque", "disturbance"):
        assert tr[k].shape == (1500, 3) and np.all(np.isfinite(tr[k]))
    assert np.all((tr["reward"] >= 0) & (tr["reward"] <= 10))
    assert np.all(np.abs(tr["action"]) <= 1.0)
    assert plant.steps == 1500
    # The trace is the plant's own record: obs rows are the observations acted on.
    assert np.all(tr["obs"] >= plant.obs_low) and np.all(tr["obs"] <= plant.obs_high)


def test_agent_loop_is_deterministic_bit_for_bit():
    runs = []
    for _ in range(2):
        plant = sim.BallScrew(seed=3)
        agent = agent_for(plant, seed=9)
        tr = loop.run_agent(agent, plant, 1000, episode=30)
        runs.append((tr, agent.to_bytes()))
    for k in runs[0][0]:
        assert np.array_equal(runs[0][0][k], runs[1][0][k]), k
    assert runs[0][1] == runs[1][1]


def test_test_mode_leaves_the_agent_unchanged():
    plant = sim.Torso(seed=1)
    agent = agent_for(plant)
    loop.run_agent(agent, plant, 600)
    before = agent.to_bytes()
    plant.reset(seeds.eval_seed(0))
    tr = loop.run_agent(agent, plant, 300, learn=False, explore=False)
    assert agent.to_bytes() == before
    assert tr["reward"].shape == (300,)


def test_loop_matches_python_stepping():
    plant = sim.Torso(seed=5)
    agent_c = agent_for(plant, seed=4)
    tr = loop.run_agent(agent_c, plant, 400)
    env = envs.TorsoEnv()
    obs, _ = env.reset(options={"plant_seed": 5})
    agent_p = agent_for(plant, seed=4)
    for k in range(400):
        assert np.array_equal(obs, tr["obs"][k])
        a = agent_p.act(obs)
        obs, r, _, _, info = env.step(a)
        agent_p.reward(r, True)
        assert r == tr["reward"][k]
        assert np.array_equal(info["sensor_torque"], tr["sensor_torque"][k])


def test_replay_and_zero_gain_are_the_locked_controller():
    a = np.zeros((800, 1))
    locked = loop.run_actions(sim.Torso(seed=2), a)
    K = np.zeros((1, len(sim.feature_names(sim.Torso()))))
    lin = loop.run_linear(sim.Torso(seed=2), K, 800)
    for k in locked:
        assert np.array_equal(locked[k], lin[k]), k


def test_disturbance_feedforward_cancels_most_of_a_slow_moment():
    # Slow disturbances: the inertial moment m y x'' of the moving mass stays small.
    p = sim.torso_params(disturbance=dict(hold=4.0, smooth=0.5))
    names = sim.feature_names(sim.Torso(p))
    K = np.zeros((1, len(names)))
    # u = x / stroke with x = -h F / (m g): the analysis' cancelling offset.
    K[0, names.index("disturbance_x")] = p.shoulder_height / (p.mass_x * p.gravity * p.stroke_x)
    locked = loop.run_actions(sim.Torso(p, 8), np.zeros((12000, 1)))
    ff = loop.run_linear(sim.Torso(p, 8), K, 12000)
    rms = lambda tr: np.sqrt(np.mean(tr["sensor_torque"][:, 2] ** 2))
    assert rms(ff) < 0.3 * rms(locked)
    fast = loop.run_linear(sim.Torso(sim.TorsoParams(), 8), K, 12000)
    assert rms(fast) > rms(ff)  # the right-half-plane zero: fast moves cost moment
    # The same controller cannot remove the mean of the horizontal force.
    f = lambda tr: np.sqrt(np.mean(tr["sensor_force"][:, 0] ** 2))
    assert f(ff) > 0.7 * f(locked)


def test_loop_validates_shapes():
    plant = sim.Torso()
    with pytest.raises(ValueError):
        loop.run_actions(plant, np.zeros((10, 2)))
    with pytest.raises(ValueError):
        loop.run_actions(plant, np.full((10, 1), np.nan))
    with pytest.raises(ValueError):
        loop.run_linear(plant, np.zeros((1, 3)), 10)
    with pytest.raises(ValueError):
        loop.run_agent(agent_for(sim.BallScrew(), N=50),
                       sim.Torso(sim.torso_params(motors="xz")), 5)


def test_feature_names_layout():
    names = sim.feature_names(sim.Torso())
    assert names[:6] == ["force_x", "force_y", "force_z", "torque_x", "torque_y", "torque_z"]
    assert names[-1] == "one" and "disturbance_x" in names and "u0" in names
    assert len(names) == 6 + 2 * 4 + 1 + 3 + 1


def test_decision_period_and_command_lag():
    plant = sim.Torso(seed=3)
    agent = agent_for(plant, seed=1)
    tr = loop.run_agent(agent, plant, 100, decision=5)
    a = tr["action"][:, 0]
    assert agent.time == 20                      # one learning decision per 5 steps
    assert all(np.all(a[k:k + 5] == a[k]) for k in range(0, 100, 5))
    plant.reset(3)
    lagged = loop.run_agent(agent_for(plant, seed=1), plant, 100, decision=5, smooth=4.0,
                           u0=[0.5])
    u = lagged["action"][:, 0]
    # u_k = u_{k-1} + (a_k - u_{k-1}) / 4, from u0 = 0.5: the held command is recoverable.
    held = u[0] + 3.0 * (u[0] - 0.5)
    assert abs(u[1] - (u[0] + (held - u[0]) / 4.0)) < 1e-12
    for bad in (dict(smooth=0.5), dict(decision=0), dict(u0=[0.1, 0.2]), dict(u0=[np.nan])):
        with pytest.raises(ValueError):
            loop.run_agent(agent_for(plant, seed=1), plant, 10, **bad)


_INTERRUPT = """
import os, signal, sys, threading, time
# Ctrl-C raises KeyboardInterrupt, as at a terminal (a run started in the background of a
# shell without job control inherits SIGINT ignored).
signal.signal(signal.SIGINT, signal.default_int_handler)
import numpy as np, xcsrr
from xcsrr import loop, sim
a = xcsrr.XCSRR([[0.0, 1.0]], [[0.0, 1.0]], seed=1)
for t in range(500):
    a.act([t / 500])
    a.reward(1.0, done=True)
def agent_run():
    p = sim.Torso()
    ag = xcsrr.XCSRR([[-50.0, 50.0]] * p.n_obs, [[-1.0, 1.0]] * p.n_act, seed=1)
    return loop.run_agent(ag, p, 600_000)
ctl = plant = None
if sys.argv[1] == "controller":  # the counterfactual credit, open rows carried between runs
    from xcsrr import controllers
    from xcsrr.experiment import tasks
    ctl = controllers.make("xcsrr_reward", lambda: tasks.make_plant("torso", "x", 1.0), 0)
    plant = tasks.make_plant("torso", "x", 1.0)
    plant.reset(5)
    ctl.train(plant, 750)
# Each entry prepares its inputs and returns the long call: the signal is sent 1.5 s after
# the call starts, never while its inputs are being made (on a loaded machine that took
# longer than 1.5 s, and a signal before the call left the call to run to its end).
def predict_call():
    X = np.linspace(0, 1, 20_000_000)[:, None]
    return lambda: a.predict(X)
def actions_call():
    A = np.zeros((4_000_000, 1))
    return lambda: loop.run_actions(sim.Torso(), A)
work = {"predict": predict_call,
        "controller": lambda: lambda: ctl.train(plant, 3_000_000),
        "run_actions": actions_call,
        "run_agent": lambda: agent_run,
        "run_linear": lambda: lambda: loop.run_linear(
            sim.Torso(), np.zeros((1, len(sim.feature_names(sim.Torso())))), 1_000_000)}
if sys.argv[1] == "handler":  # a signal handler that calls the agent being predicted
    def handler(*_):
        a.act([0.5], learn=False)
    signal.signal(signal.SIGUSR1, handler)
    sig, f = signal.SIGUSR1, work["predict"]()
else:
    sig, f = signal.SIGINT, work[sys.argv[1]]()
sent = []
started = threading.Event()
def fire():
    started.wait()
    time.sleep(1.5)
    sent.append(time.perf_counter())
    os.kill(os.getpid(), sig)
threading.Thread(target=fire, daemon=True).start()
try:
    started.set()
    f()
    print("ran to the end")
except (KeyboardInterrupt, RuntimeError) as e:
    print(type(e).__name__, time.perf_counter() - sent[0], e)
if ctl is not None:  # the interrupted controller trains on
    tr = ctl.train(plant, 750)
    print("trained on", len(tr["reward"]), ctl.agent.stats()["macro_size"] > 0)
"""


@pytest.mark.parametrize("what", ["predict", "run_actions", "run_agent", "run_linear"])
def test_ctrl_c_stops_long_calls_within_two_seconds(what):
    # Ctrl-C waited for the end: predict on 30M rows ran 21.8 s on, run_actions on 10^7
    # steps 180 s, run_agent to its last step.
    import subprocess
    import sys
    out = subprocess.run([sys.executable, "-c", _INTERRUPT, what], capture_output=True,
                         text=True, timeout=120)
    words = out.stdout.split()
    assert words and words[0] == "KeyboardInterrupt", out.stdout + out.stderr[-400:]
    assert float(words[1]) < 2.0, out.stdout  # the goal: within 2 s (about 0.1 s quiet)


def test_an_interrupted_counterfactual_run_leaves_the_controller_trainable():
    # The open look-ahead's decisions go with the interrupted run: the agent and the
    # controller both start the next chunk without them.
    import subprocess
    import sys
    out = subprocess.run([sys.executable, "-c", _INTERRUPT, "controller"], capture_output=True,
                         text=True, timeout=120)
    lines = out.stdout.splitlines()
    assert lines and lines[0].startswith("KeyboardInterrupt"), out.stdout + out.stderr[-400:]
    assert lines[-1] == "trained on 750 True", out.stdout + out.stderr[-400:]


def test_a_signal_handler_calling_the_busy_agent_is_refused_not_deadlocked():
    import subprocess
    import sys
    out = subprocess.run([sys.executable, "-c", _INTERRUPT, "handler"], capture_output=True,
                         text=True, timeout=120)
    assert out.stdout.startswith("RuntimeError") and "busy in this thread" in out.stdout, \
        out.stdout + out.stderr[-400:]


def test_run_actions_in_pieces_is_one_run():
    # The replay runs in pieces of 4096 steps (for Ctrl-C): the trace is that of one
    # stepping loop, and bad actions anywhere leave the plant unstepped.
    rng = np.random.default_rng(5)
    A = rng.uniform(-1, 1, size=(10_000, 1))
    p = sim.Torso()
    p.reset(3)
    whole = loop.run_actions(p, A)
    q = sim.Torso()
    q.reset(3)
    obs = []
    for a in A:
        obs.append(q.observe())
        q.step(a)
    assert np.array_equal(whole["obs"], np.array(obs))
    bad = A.copy()
    bad[-1, 0] = np.nan
    r = sim.Torso()
    r.reset(3)
    before = r.observe()
    with pytest.raises(ValueError, match="actions is not finite"):
        loop.run_actions(r, bad)
    assert np.array_equal(r.observe(), before)
