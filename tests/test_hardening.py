# SPDX-License-Identifier: MIT
"""Bad input is refused with a clear exception, and forged saved files with a valid
checksum load to a ValueError in bounded time and memory."""
import math
import os
import pathlib
import struct
import subprocess
import sys

import numpy as np
import pytest
import xcsrr
from conftest import needs_plants
from savefile import SavedFile


def _agent(**kw):
    kw.setdefault("N", 50)
    return xcsrr.XCSRR([[0.0, 1.0], [0.0, 1.0]], [[0.0, 1.0]], seed=1, **kw)


# ---- numbers are numbers, flags are bools --------------------------------------------

@pytest.mark.parametrize("call, match", [
    (lambda a: a.act(["0.5", "0.5"]), "x must be a numeric array"),
    (lambda a: a.act([True, False]), "x must be a numeric array"),
    (lambda a: a.act([0.5, 0.5], explore="no"), "explore must be a bool"),
    (lambda a: a.act([0.5, 0.5], learn=float("nan")), "learn must be a bool"),
    (lambda a: a.act([0.5, 0.5], explore=1), "explore must be a bool"),
    (lambda a: a.predict([["0.1", "0.2"]]), "X must be a numeric array"),
])
def test_non_numbers_and_non_bools_are_refused(call, match):
    a = _agent()
    before = a.to_bytes()
    with pytest.raises(TypeError, match=match):
        call(a)
    assert a.to_bytes() == before


@pytest.mark.parametrize("r", ["1.0", True, None, [1.0]])
def test_reward_must_be_a_real_number(r):
    a = _agent()
    a.act([0.5, 0.5])
    with pytest.raises(TypeError, match="reward must be a real number"):
        a.reward(r)
    with pytest.raises(TypeError, match="done must be a bool"):
        a.reward(1.0, done="yes")
    a.reward(np.float32(1.0), done=np.bool_(True))  # NumPy scalars are fine


def test_seeds_outside_64_bits_and_bool_numerosity_are_refused():
    with pytest.raises(ValueError, match=r"seed must be in \[0, 2\*\*64\)"):
        xcsrr.XCSRR([[0, 1]], [[0, 1]], seed=2**64)
    with pytest.raises(ValueError, match="seed must be in"):
        xcsrr.XCSRR([[0, 1]], [[0, 1]], seed=-1)
    with pytest.raises(TypeError, match="seed must be an integer"):
        xcsrr.XCSRR([[0, 1]], [[0, 1]], seed=1.5)
    assert xcsrr.XCSRR([[0, 1]], [[0, 1]], seed=2**64 - 1).seed == 2**64 - 1
    a = _agent()
    with pytest.raises(ValueError, match="numerosity must be an integer"):
        a.insert([0, 0], [1, 1], [0.5], numerosity=True)
    with pytest.raises(TypeError, match="fitness must be a real number"):
        a.insert([0, 0], [1, 1], [0.5], fitness="0.5")


def test_params_state_is_validated():
    p = xcsrr.Params()
    state = p.__getstate__().copy()
    state["beta"] = 0.0
    with pytest.raises(ValueError, match="beta"):
        xcsrr.Params().__setstate__(state)
    with pytest.raises(ValueError, match="every parameter"):
        xcsrr.Params().__setstate__({"beta": 0.1})


# ---- center-spread don't-care rules cover the bounds ----------------------------------

def test_center_spread_dont_care_rules_match_clipped_inputs_at_both_bounds():
    rng = np.random.default_rng(5)
    misses = 0
    for _ in range(400):
        lo = rng.uniform(-100, 100)
        hi = lo + 10 ** rng.uniform(-3, 3)
        a = xcsrr.XCSRR([[lo, hi]], [[0.0, 1.0]], seed=1, N=10, condition="center_spread",
                        p_hash=1.0, theta_mna=1)
        a.act([hi + 1.0])
        a.reward(1.0, done=True)
        for x in (lo - 1.0, hi + 1.0, lo, hi):
            a.act([x], explore=False, learn=False)
            misses += a.stats()["fallback"]
    assert misses == 0


# ---- forged files ----------------------------------------------------------------------

def _trained():
    a = _agent(N=40)
    rng = np.random.default_rng(2)
    for _ in range(300):
        out = a.act(rng.uniform(size=2))
        a.reward(10 - abs(out[0] - 0.5), done=True)
    return a


def test_forged_files_with_valid_checksums_are_refused():
    data = _trained().to_bytes()
    base = SavedFile(data)
    assert base.nfree >= 2 and xcsrr.XCSRR.from_bytes(base.seal()).to_bytes() == data

    dup = SavedFile(data)  # a free slot listed twice (a cycle in the slot chains)
    first = struct.unpack_from("<i", dup.data, dup.free)[0]
    struct.pack_into("<i", dup.data, dup.free + 4, first)
    zero = SavedFile(data)  # an all-zero random state (xoshiro's fixed point)
    zero.data[zero.rng:zero.rng + 32] = bytes(32)
    huge = SavedFile(data)  # numerosity 2^31 - 1
    struct.pack_into("<i", huge.data, huge.num + 4 * huge.alive_slots()[0], 2**31 - 1)
    cap = SavedFile(data)  # a capacity that does not match N
    struct.pack_into("<I", cap.data, cap.cap_at, 10**9)
    flag = SavedFile(data)  # the payoff-range flag neither 0, 1 nor 2 (two values at most)
    flag.data[flag.payoff] = 3
    boot = SavedFile(data)  # a bootstrapped payoff (4) without a credited one
    boot.data[boot.payoff] = 4
    seven = SavedFile(data)  # bootstrapped, and a flag 3
    seven.data[seven.payoff] = 7
    assert struct.unpack_from("<Bdd", base.data, base.payoff)[0] == 1
    order = SavedFile(data)  # the lowest payoff above the highest
    struct.pack_into("<dd", order.data, order.payoff + 1, 5.0, 1.0)
    nan = SavedFile(data)  # a NaN bound
    struct.pack_into("<d", nan.data, nan.payoff + 1, math.nan)
    for forged, match in ((dup, "free-slot list"), (zero, "zero random state"),
                          (huge, "numerosity outside"), (cap, "capacity"),
                          (flag, "payoff-range flag"), (boot, "payoff-range flag"),
                          (seven, "payoff-range flag"), (order, "payoff range"),
                          (nan, "payoff range")):
        with pytest.raises(ValueError, match=match):
            xcsrr.XCSRR.from_bytes(forged.seal())


def test_forged_sizes_fail_before_allocating():
    # N = 10^7 with the matching capacity in a file of a few kB: the slot arrays would
    # need over 1 GB; the loader must refuse before allocating (a child limited to 1 GB).
    data = _trained().to_bytes()
    f = SavedFile(data)
    struct.pack_into("<d", f.data, f.param_at["N"], 1e7)
    struct.pack_into("<I", f.data, f.cap_at, 10**7 + 2)
    forged = f.seal()
    code = ("import resource, sys, xcsrr\n"
            "resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))\n"
            "try:\n    xcsrr.XCSRR.from_bytes(sys.stdin.buffer.read())\n"
            "except ValueError as e:\n    print('refused', e)\n")
    out = subprocess.run([sys.executable, "-c", code], input=forged, capture_output=True,
                         timeout=60)
    assert b"refused" in out.stdout, out.stderr[-400:]


def test_forged_free_slot_state_is_refused():
    # A free slot holding a numerosity (or fitness, or set size) was voted for by the
    # deletion roulette, freed twice and handed out twice: a crash in population().
    data = _trained().to_bytes()
    for field, value in (("num", 5), ("fit", 0.5), ("as", 1e6)):
        f = SavedFile(data)
        s = f.free_slots()[0]
        if field == "num":
            struct.pack_into("<i", f.data, f.num + 4 * s, value)
        else:
            f.put(field, s, value)
        with pytest.raises(ValueError, match="free slot"):
            xcsrr.XCSRR.from_bytes(f.seal())


def test_forged_free_slot_repro_is_refused():
    # The file of the report: num=5, as=1e6, exp=100 in a free slot of a valid file.
    path = pathlib.Path(__file__).parent / "data" / "forged_free_slot.xcsrr"
    with pytest.raises(ValueError, match="free slot"):
        xcsrr.XCSRR.load(path)


def test_loading_a_device_is_refused():
    with pytest.raises(ValueError, match="not a regular file"):
        xcsrr.XCSRR.load("/dev/zero")


# ---- files that are not files ----------------------------------------------------------

def _in_child(code, timeout=30):
    """Run ``code`` in a fresh interpreter (a hang is a failure, not a stuck suite)."""
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=timeout)


@pytest.mark.parametrize("kind", ["fifo", "folder", "symlink to /dev/zero"])
def test_loading_a_non_file_is_refused_before_reading(tmp_path, kind):
    # A FIFO blocked open() for ever (the file-type check came after it); a symbolic link
    # to /dev/zero would read without end.
    p = tmp_path / "agent.xcsrr"
    if kind == "fifo":
        os.mkfifo(p)
    elif kind == "folder":
        p.mkdir()
    else:
        p.symlink_to("/dev/zero")
    out = _in_child("import sys, xcsrr\n"
                    "try:\n    xcsrr.XCSRR.load(sys.argv[1])\n"
                    "except ValueError as e:\n    print('refused:', e)\n".replace(
                        "sys.argv[1]", repr(str(p))), timeout=30)
    assert "refused:" in out.stdout and "not a regular file" in out.stdout, out.stderr[-400:]


def test_a_file_longer_than_its_header_says_is_refused_unread(tmp_path):
    data = _trained().to_bytes()
    p = tmp_path / "agent.xcsrr"
    p.write_bytes(data + b"\0" * 100)
    with pytest.raises(ValueError, match="payload size does not match the file size"):
        xcsrr.XCSRR.load(p)
    p.write_bytes(data)
    assert xcsrr.XCSRR.load(p).to_bytes() == data


# ---- what the constructor accepts, save and load round-trip ----------------------------

@pytest.mark.parametrize("model", ["linear", "xcsf", "constant"])
def test_extreme_bounds_round_trip_or_are_refused(model):
    # Bounds of +-1e308 were accepted and overflowed into non-finite slopes, which the
    # agent's own save then carried and load refused.
    with pytest.raises(ValueError, match=r"within \[-1e\+100, 1e\+100\]"):
        xcsrr.XCSRR([[-1e308, 1e308]], [[0.0, 1.0]], seed=1)
    with pytest.raises(ValueError, match="action_bounds must lie within"):
        xcsrr.XCSRR([[0.0, 1.0]], [[0.0, 1.01e100]], seed=1)
    B = xcsrr.agent.MAX_BOUND
    rng = np.random.default_rng(3)
    for lo in (-B, 0.0, B / 2):
        a = xcsrr.XCSRR([[lo, B]] * 2, [[lo, B]] * 2, seed=1, N=60, prediction_model=model)
        for t in range(200):
            x = [float(t), lo + (B - lo) * rng.uniform()] if t % 3 else [lo, B]
            a.act(x)
            a.reward(float(rng.uniform(-1e100, 1e100)), done=True)
        data = a.to_bytes()
        b = xcsrr.XCSRR.from_bytes(data)
        assert b.to_bytes() == data
        assert np.all(np.isfinite(b.predict([[lo, B], [B, lo]])))


@pytest.mark.parametrize("d, na", [(100_001, 1), (1, 100_001)])
def test_many_inputs_or_actions_round_trip(d, na):
    # The loader refused more than 100,000 inputs or actions ("bad dimensions").
    a = xcsrr.XCSRR([[0.0, 1.0]] * d, [[0.0, 1.0]] * na, seed=1, N=2)
    for _ in range(3):
        a.act([0.5] * d)
        a.reward(1.0, done=True)
    data = a.to_bytes()
    assert xcsrr.XCSRR.from_bytes(data).to_bytes() == data


def test_out_of_memory_says_what_does_not_fit():
    out = _in_child("import resource, xcsrr\n"
                    "resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))\n"
                    "try:\n    xcsrr.XCSRR([[0, 1]] * 100000, [[0, 1]], seed=1)\n"
                    "except MemoryError as e:\n    print('refused:', e)\n", timeout=60)
    assert "refused: an agent of N=" in out.stdout and "GiB" in out.stdout, out.stderr[-400:]


def test_a_population_larger_than_the_machine_is_refused_before_allocating():
    # Without an address-space limit Linux overcommits and the process was killed when
    # the pages were touched (24 GiB resident before the kill).
    import time

    from xcsrr.agent import _memory_need, _physical_memory
    total = _physical_memory()
    assert total is not None
    d = total // (8 * 7002 * 6) + 1  # just more than the machine holds
    assert _memory_need(7000, d, 1) > total > _memory_need(7000, d // 2, 1)
    t = time.perf_counter()
    with pytest.raises(MemoryError, match=r"needs at least .* GiB .*this machine has"):
        xcsrr.XCSRR([[0.0, 1.0]] * d, [[0.0, 1.0]], seed=1)
    assert time.perf_counter() - t < 5


def test_forged_prediction_and_error_are_refused():
    data = _trained().to_bytes()
    for field, value, match in (("pred", 1e308, "prediction outside"),
                                ("err", -1.0, "negative or implausible prediction error"),
                                ("err", 1e308, "negative or implausible prediction error")):
        f = SavedFile(data)
        f.put(field, f.alive_slots()[0], value)
        with pytest.raises(ValueError, match=match):
            xcsrr.XCSRR.from_bytes(f.seal())
    # Signed errors are Table 2 as printed (P - p): a negative one can be legitimate there.
    a = _agent(N=40, table2="paper")
    rng = np.random.default_rng(2)
    for _ in range(300):
        out = a.act(rng.uniform(size=2))
        a.reward(10 - abs(out[0] - 0.5), done=True)
    f = SavedFile(a.to_bytes())
    f.put("err", f.alive_slots()[0], -1.0)
    assert xcsrr.XCSRR.from_bytes(f.seal()).population()["error"].min() == -1.0
    with pytest.raises(ValueError, match="prediction must be within"):
        _agent().insert([0, 0], [1, 1], [0.5], prediction=1e101)


def test_save_errors_name_the_path_asked(tmp_path):
    # They named the temporary .xcsrr-XXXX file beside it.
    a = _agent()
    for target, kind in ((tmp_path / "no" / "a.xcsrr", FileNotFoundError),
                         (tmp_path, IsADirectoryError)):
        with pytest.raises(kind) as got:
            a.save(target)
        assert got.value.filename == str(target) and ".xcsrr-" not in str(got.value)
    assert os.listdir(tmp_path) == []


# ---- what was accepted silently, and what was refused wrongly ---------------------------

@needs_plants
def test_fractional_steps_and_infinite_k_are_refused():
    from xcsrr import loop, sim
    plant = sim.Torso()
    agent = xcsrr.XCSRR([[-1.0, 1.0]] * plant.n_obs, [[-1.0, 1.0]], seed=1)
    with pytest.raises(TypeError, match="steps must be an integer"):
        loop.run_agent(agent, plant, 1.5)  # ran one step
    with pytest.raises(ValueError, match=r"steps must be in \[0, 2\*\*31\)"):
        loop.run_agent(agent, plant, 2**31)
    assert agent.time == 0
    with pytest.raises(ValueError, match="k must be finite"):
        xcsrr.cluster.adaptive_threshold(np.linspace(0, 1, 10)[:, None], 0.1, math.inf)


@needs_plants
def test_numpy_scalars_and_0d_arrays_are_taken_for_bools_and_numbers():
    from xcsrr import loop, sim
    yes, one = np.bool_(True), np.array(True)
    p = xcsrr.Params(ga_subsumption=yes, beta=np.array(0.2), N=np.int64(80),
                     exploration=np.str_("roulette"))
    assert (p.ga_subsumption, p.beta, p.N, p.exploration) == (True, 0.2, 80, "roulette")
    a = xcsrr.XCSRR([[0.0, 1.0]], [[0.0, 1.0]], seed=np.array(4), set_subsumption=yes)
    b = xcsrr.XCSRR([[0.0, 1.0]], [[0.0, 1.0]], seed=4, set_subsumption=True)
    for ag, flag in ((a, one), (b, True)):
        ag.act(np.array([0.5]), explore=flag, learn=flag)
        ag.reward(np.float32(1.0), done=flag)
    assert a.to_bytes() == b.to_bytes()
    plant = sim.Torso()
    tr = loop.run_agent(xcsrr.XCSRR([[-1.0, 1.0]] * plant.n_obs, [[-1.0, 1.0]], seed=1), plant,
                        np.array(5), learn=one, explore=np.bool_(False), smooth=np.array(2.0))
    assert len(tr["reward"]) == 5
    # Still refused: truthy stand-ins.
    with pytest.raises(TypeError, match="must be a bool"):
        xcsrr.Params(ga_subsumption="yes")
    with pytest.raises(TypeError, match="explore must be a bool"):
        a.act([0.5], explore=np.array(1.0))


@needs_plants
def test_out_of_memory_of_a_run_and_a_linkage_says_what_does_not_fit():
    out = _in_child(
        "import resource, numpy as np, xcsrr\n"
        "from xcsrr import loop, sim\n"
        "resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))\n"
        "p = sim.Torso()\n"
        "a = xcsrr.XCSRR([[-1.0, 1.0]] * p.n_obs, [[-1.0, 1.0]], seed=1)\n"
        "for f in (lambda: loop.run_agent(a, p, 2**31 - 1),\n"
        "          lambda: xcsrr.linkage(np.random.default_rng(0).uniform(size=(60000, 2)),\n"
        "                                'complete')):\n"
        "    try:\n        f()\n"
        "    except MemoryError as e:\n        print('refused:', e)\n", timeout=120)
    assert "refused: a trace of 2147483647 steps needs about" in out.stdout, out.stderr[-400:]
    assert "refused: complete linkage of 60000 points" in out.stdout, out.stderr[-400:]
