# SPDX-License-Identifier: MIT
"""The learner builds alone (no ODE, no OSMesa), its C++ unit tests pass under ctest, and
the standalone benchmark binary runs and prints JSON."""
import json
import pathlib
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_learner_alone_builds_and_benchmarks(tmp_path):
    build = tmp_path / "build"
    subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build), "-DXCSRR_WITH_SIM=OFF",
                    "-DXCSRR_PYTHON=OFF", "-DXCSRR_BENCH=ON",
                    "-DXCSRR_TESTS=ON", "-DCMAKE_BUILD_TYPE=Release"],
                   check=True, capture_output=True)
    subprocess.run(["cmake", "--build", str(build), "-j2"], check=True, capture_output=True)
    ctest = subprocess.run(["ctest", "--test-dir", str(build), "--output-on-failure"],
                           capture_output=True, text=True)
    assert ctest.returncode == 0, ctest.stdout + ctest.stderr
    assert "xcsrr_core_tests" in ctest.stdout
    out = subprocess.run([str(build / "xcsrr_bench"), "--train", "500", "--measure", "200"],
                         check=True, capture_output=True, text=True).stdout
    res = json.loads(out)
    assert "sim" not in res
    assert [c["N"] for c in res["agent"]] == [2000, 7000]
    for c in res["agent"]:
        assert c["median_us"] > 0 and c["p99_us"] >= c["median_us"]
        assert c["mean_match_size"] >= 1 and c["mean_clusters"] >= 1
        assert c["allocations_per_step"] == 0.0   # a learning step allocates nothing
    bad = subprocess.run([str(build / "xcsrr_bench"), "--nonsense"], capture_output=True)
    assert bad.returncode == 2
