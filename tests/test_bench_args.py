# SPDX-License-Identifier: MIT
"""The bench binary refuses bad arguments with one line on stderr and status 2 (before,
``--measure 0`` crashed on an empty sample and other values were read by atoi)."""

import os
import pathlib
import shutil
import subprocess

import pytest
import xcsrr


def _bench():
    places = [pathlib.Path(os.environ["XCSRR_CORE_DIR"]) / "xcsrr_bench"] \
        if os.environ.get("XCSRR_CORE_DIR") else []
    places.append(pathlib.Path(xcsrr.__file__).parent / "bin" / "xcsrr_bench")
    for p in places:
        if p.is_file() and os.access(p, os.X_OK):
            return str(p)
    return shutil.which("xcsrr_bench")


BENCH = _bench()
pytestmark = pytest.mark.skipif(BENCH is None, reason="xcsrr_bench is not built")

BAD = [["--measure", "0"], ["--measure", "-5"], ["--measure", "x"], ["--measure", "10x"],
       ["--measure"], ["--train", "-1"], ["--train", "1e3"], ["--fill", "-2"],
       ["--N", "0"], ["--N", "-3"], ["--N", "99999999999"], ["--N", "20000000"],
       ["--cut-sets", "-1"], ["--cut-sets", "many"], ["--overlap", "-1"], ["--overlap", "2.5"],
       ["--param", "foo"], ["--param", "=1"],
       ["--param", "N="], ["--param", "N=nan"], ["--param", "N=0"],
       ["--param", "nonsense=3"], ["--param", "selection=bogus"], ["--nonsense"],
       ["--cut"], ["--cut", "/nonexistent", "1", "0.1", "single", "1"],
       ["--cut", "/dev/null", "0", "0.1", "single", "1"],
       ["--cut", "/dev/null", "x", "0.1", "single", "1"],
       ["--cut", "/dev/null", "1", "nan", "single", "1"],
       ["--cut", "/dev/null", "1", "-1", "single", "1"],
       ["--cut", "/dev/null", "1", "0.1", "bogus", "1"],
       ["--cut", "/dev/null", "1", "0.1", "single", "0"]]


@pytest.mark.parametrize("args", BAD, ids=" ".join)
def test_bad_argument_is_one_line_and_status_2(args):
    r = subprocess.run([BENCH, *args], capture_output=True, text=True, timeout=30)
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("xcsrr_bench: "), r.stderr
    assert r.stdout == ""


def test_small_valid_run_still_works():
    import json
    r = subprocess.run([BENCH, "--train", "0", "--measure", "1", "--N", "50", "--cut-sets", "1"],
                       capture_output=True, text=True, timeout=120, check=True)
    assert json.loads(r.stdout)["agent"][0]["measure_steps"] == 1


def test_overlap_runs_after_the_measured_steps_and_gives_shares():
    import json
    base = [BENCH, "--train", "2000", "--measure", "100", "--N", "200"]
    plain = json.loads(subprocess.run(base, capture_output=True, text=True, timeout=120,
                                      check=True).stdout)["agent"][0]
    got = json.loads(subprocess.run(base + ["--overlap", "200"], capture_output=True, text=True,
                                    timeout=120, check=True).stdout)["agent"][0]
    # The measured figures are those of the run without it (it runs after them).
    for key in ("exploit_regret", "mean_match_size", "mean_clusters", "macro_size"):
        assert got[key] == plain[key], key
    # Covering keeps every learning step's [M] non-empty: all 200 steps count.
    assert got["overlap_steps"] == 200
    # Measured: [M] of 19.0 rules, 0.250 of them in the previous step's [M] with the same
    # genes, 0.028 of them moved by the step; a fresh input shares some of [M], not most.
    assert 12 < got["overlap_mean_match"] < 28
    assert 0.1 < got["overlap_shared"] < 0.5
    assert 0.0 < got["overlap_moved"] < 0.2


def test_pair_bench_gives_each_bench_its_own_params():
    import json
    import sys
    script = pathlib.Path(__file__).parent.parent / "bench" / "pair_bench.py"
    run = [sys.executable, str(script), "--a", BENCH, "--b", BENCH, "--pairs", "1"]
    small = ["--", "--train", "500", "--measure", "50", "--N", "100"]
    # One bench with other parameters learns differently: refused unless allowed.
    other = ["--a-param", "cover_spread=volume", "--a-param", "r0=0.2"]
    r = subprocess.run(run + other + small, capture_output=True, text=True, timeout=120)
    assert r.returncode == 1 and "learnt differently" in r.stderr
    r = subprocess.run(run + other + ["--learnt-may-differ"] + small, capture_output=True,
                       text=True, timeout=120, check=True)
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert out["mean_match_size"] != out["b_mean_match_size"]
    # The same parameter on both: the same learning, checked.
    same = ["--a-param", "r0=0.2", "--b-param", "r0=0.2"]
    r = subprocess.run(run + same + small, capture_output=True, text=True, timeout=120,
                       check=True)
    assert "b_mean_match_size" not in json.loads(r.stdout.strip().splitlines()[-1])
    r = subprocess.run(run + ["--a-param", "r0"] + small, capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 2 and "NAME=VALUE" in r.stderr
