# SPDX-License-Identifier: MIT
"""Online learning from a reward on problems whose best action is a continuous function
of a real input. Exploit error against the best action, and against random actions
(measured with these seeds: sine 0.044 vs 0.32, plane 0.059 vs 0.33, curve 0.14 vs 0.42,
as RMS distance of the action to the best action, actions in [0, 1])."""
import numpy as np
import pytest
import xcsrr

PROBLEMS = {
    # name: (inputs, actions, best action, steps, bound on the exploit RMS error)
    "sine": (1, 1, lambda x: np.array([0.5 + 0.4 * np.sin(2 * np.pi * x[0])]), 20000, 0.07),
    "plane": (2, 1, lambda x: np.array([0.5 + 0.35 * (x[0] - x[1])]), 20000, 0.09),
    "curve": (1, 2, lambda x: np.array([x[0], 1.0 - x[0] ** 2]), 20000, 0.2),
}


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_learns_continuous_policy(name):
    d, na, best, steps, bound = PROBLEMS[name]
    agent = xcsrr.XCSRR([[0, 1]] * d, [[0, 1]] * na, seed=1, gamma=0.0, N=1000)
    rng = np.random.default_rng(0)
    early = None
    for t in range(steps):
        x = rng.uniform(size=d)
        a = agent.act(x)
        agent.reward(10.0 * (1.0 - np.sqrt(np.mean((a - best(x)) ** 2))), done=True)
        if t == 200:
            early = agent.copy()
    X = rng.uniform(size=(500, d))
    target = np.array([best(x) for x in X])
    rms = lambda ag: np.sqrt(np.mean((ag.predict(X) - target) ** 2))  # noqa: E731
    err = rms(agent)
    rand = np.sqrt(np.mean((rng.uniform(size=target.shape) - target) ** 2))
    assert err < bound, (name, err)
    assert err < 0.5 * rand, (name, err, rand)
    # Learning, not luck: the exploit error falls well below that after 200 steps.
    assert err < 0.85 * rms(early), (name, err, rms(early))
