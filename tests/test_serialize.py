# SPDX-License-Identifier: MIT
"""Saved format: determinism, exact continuation, damage detection."""
import pickle

import numpy as np
import pytest
import xcsrr


def run(ag, steps, rng, done_every=5):
    out = []
    for t in range(steps):
        x = rng.uniform(size=ag.n_inputs)
        a = ag.act(x)
        out.append(a)
        ag.reward(float(10 - np.abs(a - x[: ag.n_actions]).sum()), done=(t % done_every == 4))
    return np.array(out)


def make(seed=7, **kw):
    kw.setdefault("q_window", 1)  # one-step Q credit unless a test asks for a window
    return xcsrr.XCSRR([[0, 1]] * 3, [[0, 1]] * 2, seed=seed, N=300, theta_mna=6, theta_ga=10,
                       **kw)


def test_same_seed_same_actions_same_bytes():
    a, b = make(), make()
    ra, rb = run(a, 500, np.random.default_rng(0)), run(b, 500, np.random.default_rng(0))
    assert np.array_equal(ra, rb)
    assert a.to_bytes() == b.to_bytes()
    c = make(seed=8)
    assert not np.array_equal(run(c, 500, np.random.default_rng(0)), ra)


def test_load_continues_exactly(tmp_path):
    a = make()
    run(a, 400, np.random.default_rng(1))
    # Leave multi-step credit pending (gamma > 0 and no episode end).
    a.act(np.full(3, 0.3))
    a.reward(4.0, done=False)
    path = tmp_path / "agent.xcsrr"
    a.save(path)
    b = xcsrr.XCSRR.load(path)
    c = pickle.loads(pickle.dumps(a))
    d = a.copy()
    ra = run(a, 300, np.random.default_rng(2))
    for other in (b, c, d):
        assert np.array_equal(run(other, 300, np.random.default_rng(2)), ra)
        assert other.to_bytes() == a.to_bytes()
    assert b.params == a.params and b.seed == a.seed


def test_load_continues_exactly_with_the_gas_mates_of_pending_credit():
    # mate_trust keeps each pending set's match set for its GA's mates (multi-step credit
    # here: gamma 0.95, the previous set credited at the next step): saved, loaded and run
    # on, the same actions and bytes; and the mates change the run. The payoff here takes
    # many values, so mate_binary (the default) would shut the gate: off.
    def mk(**kw):
        return xcsrr.XCSRR([[0, 1]] * 3, [[0, 1]] * 2, seed=7, N=300, theta_mna=6,
                           theta_ga=10, mate_binary=False, **kw)
    a = mk(mate_trust=0.5)
    run(a, 400, np.random.default_rng(1))
    a.act(np.full(3, 0.3))
    a.reward(4.0, done=False)
    b = xcsrr.XCSRR.from_bytes(a.to_bytes())
    ra = run(a, 300, np.random.default_rng(2))
    assert np.array_equal(run(b, 300, np.random.default_rng(2)), ra)
    assert b.to_bytes() == a.to_bytes()
    plain = mk()
    assert not np.array_equal(run(plain, 700, np.random.default_rng(1))[400:],
                              run(mk(mate_trust=0.5), 700, np.random.default_rng(1))[400:])


def test_load_keeps_whether_the_payoff_was_binary():
    # mate_binary's flag (every payoff so far one of two) is saved: an agent saved on a 0/1
    # reward and run on continues as the original, the gate open; one that saw a third
    # value keeps it shut. Dropping the flag on load (loading it as "more than two") changes
    # the run, so the flag is what carries the gate across the save.
    def binary_run(ag, steps, rng, third=False):
        out = []
        for t in range(steps):
            x = rng.uniform(size=3)
            a = ag.act(x)
            out.append(a)
            r = float((a[0] > 0.5) == (x[0] > 0.5))
            ag.reward(0.5 if third and t == 0 else r, done=True)
        return np.array(out)
    for third in (False, True):
        a = make(mate_trust=0.5, gamma=0.0)
        binary_run(a, 300, np.random.default_rng(1), third)
        data = a.to_bytes()
        b = xcsrr.XCSRR.from_bytes(data)
        ra = binary_run(a, 300, np.random.default_rng(2))
        assert np.array_equal(binary_run(b, 300, np.random.default_rng(2)), ra)
        assert b.to_bytes() == a.to_bytes()
    from savefile import SavedFile
    a = make(mate_trust=0.5, gamma=0.0)
    binary_run(a, 300, np.random.default_rng(1))
    f = SavedFile(a.to_bytes())
    assert f.data[f.payoff] == 2  # two values at most
    f.data[f.payoff] = 1
    b = xcsrr.XCSRR.from_bytes(f.seal())
    ra = binary_run(a, 300, np.random.default_rng(2))
    assert not np.array_equal(binary_run(b, 300, np.random.default_rng(2)), ra)


def test_save_bytes_are_stable():
    a = make()
    run(a, 100, np.random.default_rng(3))
    data = a.to_bytes()
    assert data[:8] == b"XCSRRAG\0"
    assert xcsrr.XCSRR.from_bytes(data).to_bytes() == data


def test_damaged_files_raise_value_error(tmp_path):
    a = make()
    run(a, 100, np.random.default_rng(4))
    data = bytearray(a.to_bytes())
    rng = np.random.default_rng(5)
    for pos in rng.integers(0, len(data), size=40):
        bad = bytearray(data)
        bad[pos] ^= 0x5A
        with pytest.raises(ValueError):
            xcsrr.XCSRR.from_bytes(bytes(bad))
    for cut in (0, 7, 20, len(data) // 2, len(data) - 1):
        with pytest.raises(ValueError):
            xcsrr.XCSRR.from_bytes(bytes(data[:cut]))
    with pytest.raises(ValueError, match="magic"):
        xcsrr.XCSRR.from_bytes(b"PK\x03\x04" + bytes(100))
    with pytest.raises(ValueError):
        xcsrr.XCSRR.from_bytes(bytes(data) + b"x")
    foreign = tmp_path / "foreign.bin"
    foreign.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(64))
    with pytest.raises(ValueError):
        xcsrr.XCSRR.load(foreign)
    with pytest.raises(TypeError):
        xcsrr.XCSRR.from_bytes("not bytes")


def test_version_mismatch_named():
    data = bytearray(make().to_bytes())
    data[8] = 99
    with pytest.raises(ValueError, match="version 99"):
        xcsrr.XCSRR.from_bytes(bytes(data))


def test_a_parameter_the_file_does_not_list_takes_its_table1_value():
    # A file written before a parameter existed loads as that version ran: the parameter
    # at its Table 1 value, where the mechanisms added since are off.
    import struct

    from savefile import SavedFile
    a = make()
    run(a, 500, np.random.default_rng(0))
    data = a.to_bytes()
    defaults, table1 = xcsrr.Params().to_dict(), xcsrr.Params.table1().to_dict()
    for name in ("test_experience", "pessimism"):  # no section of their own
        assert defaults[name] != table1[name]
        got = xcsrr.XCSRR.from_bytes(SavedFile(data).without_param(name)).params.to_dict()
        assert got[name] == table1[name], name
        assert {k: v for k, v in got.items() if k != name} == \
            {k: v for k, v in a.params.to_dict().items() if k != name}
    # With test_experience absent the test decisions are those of a file that sets it 0,
    # and they differ from the default's on this population.
    old = xcsrr.XCSRR.from_bytes(SavedFile(data).without_param("test_experience"))
    f = SavedFile(data)
    struct.pack_into("<d", f.data, f.param_at["test_experience"], 0.0)
    off = xcsrr.XCSRR.from_bytes(f.seal())
    x = np.random.default_rng(3).uniform(0, 1, (200, 3))
    assert np.array_equal(old.predict(x), off.predict(x))
    assert not np.array_equal(old.predict(x), a.predict(x))
    assert xcsrr.XCSRR.from_bytes(data).params.test_experience == 400.0


def test_a_bool_parameter_other_than_0_or_1_is_refused():
    # Params writes a bool as 0 or 1; another value is a forgery (it loaded as true).
    import struct

    from savefile import SavedFile
    data = make().to_bytes()
    for name in ("test_experience_optimism", "clip_prediction"):
        for value in (0.5, 2.0, -1.0):
            f = SavedFile(data)
            struct.pack_into("<d", f.data, f.param_at[name], value)
            with pytest.raises(ValueError, match=f"parameter {name} must be 0 or 1"):
                xcsrr.XCSRR.from_bytes(f.seal())
        f = SavedFile(data)
        struct.pack_into("<d", f.data, f.param_at[name], 1.0)
        assert getattr(xcsrr.XCSRR.from_bytes(f.seal()).params, name) is True


def test_a_parameter_this_build_does_not_know_is_named_as_such():
    # A file of a newer version lists a parameter added since: the error says so.
    from savefile import SavedFile, seal
    f = SavedFile(make().to_bytes())
    at = f.param_at["explore_ipw"] - len("explore_ipw")
    body = bytearray(f.data)
    body[at:at + len("explore_ipw")] = b"explore_new"
    with pytest.raises(ValueError, match="lists parameter 'explore_new', which this build "
                                         "does not know .written by a newer xcsrr"):
        xcsrr.XCSRR.from_bytes(seal(body))


def test_a_file_written_before_explore_ipw_test_experience_optimism_and_advantage_loads():
    # As the version before them wrote it (none of the parameters listed, no pending
    # weights or gaps): it loads with all three off and continues as the file's own agent
    # does.
    from savefile import SavedFile
    a = make(advantage=0.0)
    run(a, 400, np.random.default_rng(1))
    a.act(np.full(3, 0.3))
    a.reward(4.0, done=False)
    f = SavedFile(SavedFile(a.to_bytes()).without_param("explore_ipw"))
    f = SavedFile(f.without_param("test_experience_optimism"))
    b = xcsrr.XCSRR.from_bytes(f.without_param("advantage"))
    assert b.params.explore_ipw == 0.0 and b.params.test_experience_optimism is False
    assert b.params.advantage == 0.0
    assert b.params.to_dict() == a.params.to_dict()
    ra = run(a, 300, np.random.default_rng(2))
    assert np.array_equal(run(b, 300, np.random.default_rng(2)), ra)


def test_a_file_written_before_local_first_loads_with_it_off():
    # A version before local_first started every payoff model at 0: its file loads with the
    # option off and continues as the same file with local_first = 0 does, which differs
    # from the saved agent's own continuation (new rules are covered on the way).
    import struct

    from savefile import SavedFile
    a = make()
    run(a, 400, np.random.default_rng(1))
    data = a.to_bytes()
    old = xcsrr.XCSRR.from_bytes(SavedFile(data).without_param("local_first"))
    assert old.params.local_first is False and a.params.local_first is True
    f = SavedFile(data)
    struct.pack_into("<d", f.data, f.param_at["local_first"], 0.0)
    off = xcsrr.XCSRR.from_bytes(f.seal())
    r_old, r_off = (run(b, 300, np.random.default_rng(2)) for b in (old, off))
    assert np.array_equal(r_old, r_off)
    assert not np.array_equal(run(a, 300, np.random.default_rng(2)), r_old)
    for value in (0.5, 2.0):
        struct.pack_into("<d", f.data, f.param_at["local_first"], value)
        with pytest.raises(ValueError, match="parameter local_first must be 0 or 1"):
            xcsrr.XCSRR.from_bytes(f.seal())


def test_waiting_counterfactual_decisions_are_saved_and_forgeries_refused():
    import struct

    from savefile import SavedFile, seal
    a = xcsrr.XCSRR([[0, 1]] * 3, [[0, 1]] * 2, seed=7, N=300, theta_mna=6, theta_ga=10,
                    gamma=0.0, m_adapt=0.0)  # no mutation steps' section after the models
    rng = np.random.default_rng(8)
    for _ in range(30):  # a population, then one decision left waiting
        acts, _ = a.counterfactual_act(rng.uniform(size=3))
        a.reward_counterfactual(-np.abs(acts).sum(1), -np.abs(acts).sum(1))
    acts, _ = a.counterfactual_act(rng.uniform(size=3))
    data = a.to_bytes()
    b = xcsrr.XCSRR.from_bytes(data)
    assert b.counterfactual_waiting == 1 and b.to_bytes() == data
    # The section, last in the payload but for the local credit's payoff models (a tag
    # and cap ((na + 1) (d + 1) + 3) f64): count, K, chosen, whether its actions are
    # computed (u8), x, actions, probes, noise, the clusters' rules (count, then slot and
    # generation each), [M] (empty here).
    K, d, na, m = len(acts), 3, 2, a.step_stats()["match_size"]
    length = 4 + 9 + 8 * d + 24 * K * na + 4 * K + 8 * m + 4
    models = 1 + 8 * SavedFile(data).cap * ((na + 1) * (d + 1) + 3)
    start = len(data) - 4 - models - length

    def forged(pos, fmt, value):
        body = bytearray(data)
        struct.pack_into(fmt, body, pos, value)
        return seal(body)

    assert SavedFile(data).has_at == start  # the tests' parser agrees
    assert struct.unpack_from("<I", data, start)[0] == 1
    assert forged(start + 4, "<i", K) == data  # the layout is where the test says
    for pos, fmt, value, msg in (
            (start, "<I", 1 << 21, "implausible"),
            (start, "<I", 2, "saved agent"),  # a second entry the bytes do not hold
            (start + 4, "<i", 0, "waiting clusters"),
            (start + 4, "<i", 1 << 30, "waiting clusters"),
            (start + 8, "<i", K, "chosen"),
            (start + 8, "<i", -1, "chosen"),
            (start + 12, "<B", 2, "waiting-actions flag"),
            (start + 13, "<d", float("nan"), "waiting input"),
            (start + 13 + 8 * d, "<d", float("inf"), "waiting cluster action"),
            (start + 13 + 8 * d + 24 * K * na + 4, "<i", 1 << 30, "slot")):
        with pytest.raises(ValueError, match=msg):
            xcsrr.XCSRR.from_bytes(forged(pos, fmt, value))
    # A decision whose actions were left to the refresh is saved so and refused until
    # refreshed.
    a.counterfactual_act(rng.uniform(size=3), keep=2, actions=False)
    c = xcsrr.XCSRR.from_bytes(a.to_bytes())
    c.reward_counterfactual(-np.abs(acts).sum(1), -np.abs(acts).sum(1))  # the first: computed
    with pytest.raises(RuntimeError, match="refresh_counterfactual"):
        c.reward_counterfactual(np.zeros(c._core.waiting_clusters(0)),
                           np.zeros(c._core.waiting_clusters(0)))
    k = len(c.refresh_counterfactual()[0])
    c.reward_counterfactual(np.zeros(k), np.zeros(k))
    assert c.counterfactual_waiting == 0


def test_self_adaptive_mutation_steps_are_saved_and_forgeries_refused():
    # m_adapt > 0: each slot's mutation step is a tagged last section (3: cap f64), and a
    # load continues the run exactly; without the option the file has no such section.
    import struct

    from savefile import SavedFile, seal
    off = xcsrr.XCSRR([[0, 1]] * 3, [[0, 1]] * 2, seed=7, N=300, theta_mna=6, theta_ga=10,
                      m_adapt=0.0)
    run(off, 200, np.random.default_rng(5))
    assert SavedFile(off.to_bytes()).mutation_steps is None
    assert SavedFile(make().to_bytes()).mutation_steps is not None  # the default: on
    a = xcsrr.XCSRR([[0, 1]] * 3, [[0, 1]] * 2, seed=7, N=300, theta_mna=6, theta_ga=10,
                    m_adapt=0.5)
    run(a, 400, np.random.default_rng(1))
    data = a.to_bytes()
    f = SavedFile(data)
    assert f.mutation_steps == len(data) - 4 - 8 * f.cap
    steps = a.population()["mutation_step"]
    assert steps.min() >= 0.001 and steps.max() <= 0.1 and steps.min() < 0.1
    b = xcsrr.XCSRR.from_bytes(data)
    assert np.array_equal(b.population()["mutation_step"], steps)
    ra = run(a, 300, np.random.default_rng(2))
    assert np.array_equal(run(b, 300, np.random.default_rng(2)), ra)
    assert b.to_bytes() == a.to_bytes()
    slot = int(a.population()["slot"][0])
    for value in (0.2, 1e-4, float("nan")):
        body = bytearray(data)
        struct.pack_into("<d", body, f.mutation_steps + 8 * slot, value)
        with pytest.raises(ValueError, match="mutation step out of range"):
            xcsrr.XCSRR.from_bytes(seal(body))
    # The section in a file whose parameters do not call for it.
    body = bytearray(off.to_bytes()[:-4] + bytes([3]) + struct.pack("<d", 0.1) + b"\0" * 4)
    struct.pack_into("<Q", body, 12, len(body) - 24)
    with pytest.raises(ValueError, match="trailing bytes"):
        xcsrr.XCSRR.from_bytes(seal(body))


def _continues_exactly(a, data):
    """The agent loaded from ``data`` (saved by ``a`` with a set pending) takes the same
    reward, then the same 300 actions, and ends in the same bytes as ``a``."""
    b = xcsrr.XCSRR.from_bytes(data)
    a.reward(3.0, done=True)
    b.reward(3.0, done=True)
    ra = run(a, 300, np.random.default_rng(2))
    assert np.array_equal(run(b, 300, np.random.default_rng(2)), ra)
    assert b.to_bytes() == a.to_bytes()


def test_explore_ipw_weights_of_pending_credit_are_saved_and_forgeries_refused():
    # explore_ipw > 0: the error weight of the previous and the current pending set (f64
    # each, after the noisy-step flags), so that a load between act and reward continues
    # the run exactly; without the option the file holds none of these bytes.
    import struct

    from savefile import SavedFile, seal
    assert SavedFile(make().to_bytes()).weights is None
    a = xcsrr.XCSRR([[0, 1]] * 3, [[0, 1]] * 2, seed=7, N=300, theta_mna=6, theta_ga=10,
                    explore_ipw=1.0, advantage=0.0, q_window=1)
    run(a, 400, np.random.default_rng(1))
    a.act(np.full(3, 0.3))
    a.reward(4.0, done=False)   # the previous set pending (gamma 0.95)
    a.act(np.full(3, 0.6))      # and the current one
    data = a.to_bytes()
    f = SavedFile(data)
    prev, cur = struct.unpack_from("<2d", data, f.weights)
    # the previous set a greedy choice (0.087), the current a random one (weight 1)
    assert 0.0 < prev < 1.0 and cur == 1.0
    _continues_exactly(a, data)
    for value in (-0.5, 1.5, float("nan")):
        body = bytearray(data)
        struct.pack_into("<d", body, f.weights + 8, value)
        with pytest.raises(ValueError, match="bad pending error weight"):
            xcsrr.XCSRR.from_bytes(seal(body))


def test_advantage_gaps_of_pending_credit_are_saved_and_forgeries_refused():
    # advantage > 0 (the default): the action gap of the previous, the current and each
    # windowed pending set (f64 each, after the error weights), so that a load between act
    # and reward continues the run exactly; advantage 0 (Table 1) writes none of them.
    import struct

    from savefile import SavedFile, seal
    assert SavedFile(make(advantage=0.0).to_bytes()).gaps is None
    for window in (1, 3):
        # Every explore step a uniformly random cluster: a few decisions on, one pending
        # set's cluster is not the best of its state (a gap above 0).
        a = make(credit_window=window, epsilon=1.0, exploration="epsilon")
        run(a, 400, np.random.default_rng(1))
        a.act(np.full(3, 0.3))
        for x in np.random.default_rng(3).uniform(0, 1, (20, 3)):
            a.reward(4.0, done=False)
            a.act(x)
            data = a.to_bytes()
            f = SavedFile(data)
            gaps = struct.unpack_from(f"<{2 + f.nwin}d", data, f.gaps)
            if (gaps[0] if window == 1 else max(gaps[2:], default=0.0)) > 0.0:
                break
        assert (f.nwin == 0) == (window == 1)
        assert all(g >= 0.0 for g in gaps) and max(gaps) > 0.0, gaps
        _continues_exactly(a, data)
        for value in (-0.5, float("inf"), float("nan")):
            body = bytearray(data)
            struct.pack_into("<d", body, f.gaps + 8, value)
            with pytest.raises(ValueError, match="bad pending action gap"):
                xcsrr.XCSRR.from_bytes(seal(body))


def test_a_pending_windows_reward_sum_beyond_its_bound_is_refused():
    # A window's sum holds its discounted rewards (|r| <= 1e100 each) and, with advantage,
    # the gaps of the decisions it ran on through (each within twice the predictions'
    # bound 1e300): a sum beyond (1e100 + those) per reward, or not a number, is forged.
    import struct

    from savefile import SavedFile, seal
    for advantage, ok in ((0.0, ()), (0.8, (1e200,))):
        a = make(credit_window=3, advantage=advantage)
        run(a, 300, np.random.default_rng(1))
        a.act(np.full(3, 0.3))
        a.reward(4.0, done=False)
        a.act(np.full(3, 0.6))
        a.reward(5.0, done=False)
        f = SavedFile(a.to_bytes())
        assert f.nwin >= 1
        at = f.window_values[a.n_actions + a.n_inputs]  # the first set's sum
        (count,) = struct.unpack_from("<i", f.data, -f.window_values[a.n_actions + a.n_inputs + 1])
        assert 1 <= count <= 2  # rewards so far: 1e301 is beyond (1e100 + 2e300) count
        for value in (float("nan"), 1e200, 1e301):
            body = bytearray(f.data)
            struct.pack_into("<d", body, at, value)
            if value in ok:
                xcsrr.XCSRR.from_bytes(seal(body))
            else:
                with pytest.raises(ValueError, match="bad pending reward sum"):
                    xcsrr.XCSRR.from_bytes(seal(body))


def test_explore_ipw_weights_of_zero_are_saved_and_loaded():
    # epsilon 0: every explore step takes the greedy cluster (pc = 1) and a random draw
    # none (pr = 0), so the weight (pr / pc)^q is 0, a value the agent holds: its file
    # loads and continues exactly (it was refused as a bad pending error weight).
    import struct

    from savefile import SavedFile
    a = xcsrr.XCSRR([[0, 1]] * 3, [[0, 1]] * 2, seed=7, N=300, theta_mna=6, theta_ga=10,
                    epsilon=0.0, explore_ipw=1.0, q_window=1)
    run(a, 400, np.random.default_rng(1))
    a.act(np.full(3, 0.3))
    a.reward(4.0, done=False)
    a.act(np.full(3, 0.6))
    data = a.to_bytes()
    assert struct.unpack_from("<2d", data, SavedFile(data).weights) == (0.0, 0.0)
    _continues_exactly(a, data)
