# SPDX-License-Identifier: MIT
"""Concurrency: calls that release the GIL (``predict``, ``loop.run_agent``,
``loop.run_actions``) racing each other and the GIL-held methods, many rounds of 4
threads. One agent is serialised by its lock, so every concurrent result must equal a
serial order of the same calls; separate plants in separate threads must step exactly as
they do alone. Each race runs in a subprocess, so a crash fails its test instead of
taking pytest down."""

import os
import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.skipif(not hasattr(__import__("xcsrr")._core, "run_agent"),
                                reason="built without the simulation")

PRELUDE = textwrap.dedent("""
    import threading
    import numpy as np
    import xcsrr
    from xcsrr import loop, sim

    def parallel(fns):
        errors = []
        barrier = threading.Barrier(len(fns))
        def wrap(f):
            def run():
                barrier.wait()
                try:
                    f()
                except BaseException as exc:  # reported by the main thread
                    errors.append(exc)
            return run
        threads = [threading.Thread(target=wrap(f)) for f in fns]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        if errors:
            raise errors[0]

    def plant_agent(seed=1, N=300):
        plant = sim.BallScrew(seed=seed)
        agent = xcsrr.XCSRR(np.stack([plant.obs_low, plant.obs_high], 1),
                            [[-1.0, 1.0]] * plant.n_act, seed=seed, N=N)
        return plant, agent

    def same_trace(a, b):
        return all(np.array_equal(a[k], b[k]) for k in a)
""")


def run_script(body, timeout=60):
    env = dict(os.environ)
    env.setdefault("PYTHONFAULTHANDLER", "1")
    p = subprocess.run([sys.executable, "-c", PRELUDE + textwrap.dedent(body)], env=env,
                       capture_output=True, text=True, timeout=timeout)
    assert p.returncode == 0, (f"exit code {p.returncode}\n--- stdout\n{p.stdout[-3000:]}"
                               f"\n--- stderr\n{p.stderr[-3000:]}")
    assert p.stdout.strip().endswith("ok"), p.stdout[-3000:]


def test_predict_from_four_threads_gives_the_serial_rows():
    run_script("""
        plant, agent = plant_agent(N=400)
        loop.run_agent(agent, plant, 3000)
        rng = np.random.default_rng(0)
        lo, hi = plant.obs_low, plant.obs_high
        X = lo + (hi - lo) * rng.random((1500, 3))
        ref, before = agent.predict(X), agent.to_bytes()
        for _ in range(30):
            out = [None] * 4
            def job(i):
                def f():
                    out[i] = [agent.predict(X) for _ in range(2)]
                return f
            parallel([job(i) for i in range(4)])
            assert all(np.array_equal(r, ref) for rows in out for r in rows)
        assert agent.to_bytes() == before
        print("ok")
    """)


def test_run_agent_on_one_agent_from_four_threads_is_a_serial_order():
    run_script("""
        steps = 150
        _, agent = plant_agent()
        for _ in range(30):
            start = agent.copy()
            traces = [None] * 4
            def job(i):
                def f():
                    traces[i] = loop.run_agent(agent, sim.BallScrew(seed=10 + i), steps,
                                               episode=20)
                return f
            parallel([job(i) for i in range(4)])
            # Replay: at each point exactly one remaining call must continue the state.
            state, left = start, set(range(4))
            while left:
                nxt = None
                for i in sorted(left):
                    trial = state.copy()
                    tr = loop.run_agent(trial, sim.BallScrew(seed=10 + i), steps, episode=20)
                    if same_trace(tr, traces[i]):
                        nxt = (i, trial)
                        break
                assert nxt is not None, "no serial order reproduces the traces"
                left.discard(nxt[0])
                state = nxt[1]
            assert state.to_bytes() == agent.to_bytes()
        print("ok")
    """)


def test_run_agent_against_act_sees_the_agent_before_or_after():
    run_script("""
        plant, agent = plant_agent(N=300)
        loop.run_agent(agent, plant, 500)
        rng = np.random.default_rng(1)
        lo, hi = plant.obs_low, plant.obs_high
        xs = lo + (hi - lo) * rng.random((40, 3))
        for r in range(30):
            start = agent.copy()
            ref_plant = sim.BallScrew(seed=20 + r)
            ref = start.copy()
            ref_trace = loop.run_agent(ref, ref_plant, 300)
            before = [start.act(x, explore=False, learn=False).copy() for x in xs]
            after = [ref.act(x, explore=False, learn=False).copy() for x in xs]
            seen = [[] for _ in range(3)]
            res = {}
            def runner():
                res["trace"] = loop.run_agent(agent, sim.BallScrew(seed=20 + r), 300)
            def actor(i):
                def f():
                    for x in xs:
                        seen[i].append(agent.act(x, explore=False, learn=False).copy())
                        agent.stats()
                return f
            parallel([runner] + [actor(i) for i in range(3)])
            assert same_trace(res["trace"], ref_trace)
            assert agent.to_bytes() == ref.to_bytes()
            for got in seen:
                for k, a in enumerate(got):
                    assert np.array_equal(a, before[k]) or np.array_equal(a, after[k])
        print("ok")
    """)


def test_act_and_reward_against_predict_keep_the_serial_learner():
    run_script("""
        steps = 400
        rng = np.random.default_rng(2)
        xs = rng.random((steps, 2))
        rs = rng.random(steps) * 1000
        X = rng.random((60, 2))
        def fresh():
            return xcsrr.XCSRR([[0, 1], [0, 1]], [[0, 1]], seed=5, N=200, theta_ga=5)
        # Serial reference: the learner alone, and predict() at every point between calls.
        ref, allowed = fresh(), set()
        allowed.add(ref.predict(X).tobytes())
        for x, r in zip(xs, rs):
            ref.act(x)
            allowed.add(ref.predict(X).tobytes())
            ref.reward(r, True)
            allowed.add(ref.predict(X).tobytes())
        final = ref.to_bytes()
        for _ in range(30):
            agent = fresh()
            seen = [[] for _ in range(3)]
            def learner():
                for x, r in zip(xs, rs):
                    agent.act(x)
                    agent.reward(r, True)
            def predictor(i):
                def f():
                    for _ in range(40):
                        seen[i].append(agent.predict(X).tobytes())
                return f
            parallel([learner] + [predictor(i) for i in range(3)])
            assert agent.to_bytes() == final
            assert all(s in allowed for got in seen for s in got)
        print("ok")
    """)


@pytest.mark.parametrize("kind", ["torso", "ballscrew"])
def test_separate_plants_in_four_threads_step_bit_for_bit(kind):
    run_script(f"""
        kind = {kind!r}
        make = (lambda s: sim.Torso(seed=s)) if kind == "torso" else (
            lambda s: sim.BallScrew(seed=s))
        steps = 200 if kind == "torso" else 1000
        rng = np.random.default_rng(3)
        actions = [np.clip(rng.normal(size=(steps, make(0).n_act)), -1, 1) for _ in range(4)]
        def agent_run(i):
            plant = make(40 + i)
            agent = xcsrr.XCSRR(np.stack([plant.obs_low, plant.obs_high], 1),
                                [[-1.0, 1.0]] * plant.n_act, seed=i, N=200)
            return loop.run_agent(agent, plant, steps), agent
        ref_actions = [loop.run_actions(make(30 + i), actions[i]) for i in range(4)]
        ref_agent = [agent_run(i) for i in range(4)]
        ref_agent = [(t, a.to_bytes()) for t, a in ref_agent]
        for _ in range(30):
            out = [None] * 4
            def job(i):
                def f():
                    if i % 2 == 0:
                        out[i] = loop.run_actions(make(30 + i), actions[i])
                    else:
                        t, a = agent_run(i)
                        out[i] = (t, a.to_bytes())
                return f
            parallel([job(i) for i in range(4)])
            for i in range(4):
                if i % 2 == 0:
                    assert same_trace(out[i], ref_actions[i]), i
                else:
                    assert same_trace(out[i][0], ref_agent[i][0]) and out[i][1] == ref_agent[i][1]
        print("ok")
    """)
