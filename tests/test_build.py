# SPDX-License-Identifier: MIT
"""The learner builds alone (no ODE, no OSMesa) and its C++ unit tests pass under ctest; the
plants and the loop build without the renderer; the standalone benchmark binary runs and
prints JSON; a profiling build (XCSRR_SYMBOLS) keeps the extension's symbols. Marker
``builds``: deselected by default, run with -m builds."""
import json
import pathlib
import shutil
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
# Two CMake builds (minutes on 2 cores): run by .ci/run after the README's test command.
pytestmark = pytest.mark.builds


def build(tmp_path, *options):
    out = tmp_path / "build"
    subprocess.run(["cmake", "-S", str(ROOT), "-B", str(out), *options, "-DXCSRR_PYTHON=OFF",
                    "-DXCSRR_BENCH=ON", "-DCMAKE_BUILD_TYPE=Release"],
                   check=True, capture_output=True)
    subprocess.run(["cmake", "--build", str(out), "-j2"], check=True, capture_output=True)
    return out


def test_learner_alone_builds_and_benchmarks(tmp_path):
    out = build(tmp_path, "-DXCSRR_WITH_SIM=OFF", "-DXCSRR_WITH_RENDER=OFF", "-DXCSRR_TESTS=ON")
    assert not (out / "cpp" / "sim").exists() and not (out / "cpp" / "render").exists()
    ctest = subprocess.run(["ctest", "--test-dir", str(out), "--output-on-failure"],
                           capture_output=True, text=True)
    assert ctest.returncode == 0, ctest.stdout + ctest.stderr
    for suite in ("xcsrr_core_tests", "xcsrr_cluster_tests"):
        assert suite in ctest.stdout
    res = json.loads(subprocess.run([str(out / "xcsrr_bench"), "--train", "500", "--measure",
                                     "200"], check=True, capture_output=True, text=True).stdout)
    assert "sim" not in res
    assert [c["N"] for c in res["agent"]] == [2000, 7000]
    for c in res["agent"]:
        assert c["median_us"] > 0 and c["p99_us"] >= c["median_us"]
        assert c["mean_match_size"] >= 1 and c["mean_clusters"] >= 1
        assert c["allocations_per_step"] == 0.0   # a learning step allocates nothing
    bad = subprocess.run([str(out / "xcsrr_bench"), "--nonsense"], capture_output=True)
    assert bad.returncode == 2


def test_sim_builds_without_the_renderer(tmp_path):
    out = build(tmp_path, "-DXCSRR_WITH_SIM=ON", "-DXCSRR_WITH_RENDER=OFF", "-DXCSRR_TESTS=ON")
    ctest = subprocess.run(["ctest", "--test-dir", str(out), "--output-on-failure"],
                           capture_output=True, text=True)
    assert ctest.returncode == 0, ctest.stdout + ctest.stderr
    for suite in ("xcsrr_common_tests", "xcsrr_sim_tests", "xcsrr_loop_tests"):
        assert suite in ctest.stdout
    assert "xcsrr_render_tests" not in ctest.stdout
    assert (out / "cpp" / "sim" / "libxcsrr_sim.a").is_file()
    assert (out / "cpp" / "loop" / "libxcsrr_loop.a").is_file()
    assert not (out / "cpp" / "render").exists()
    if shutil.which("ldd"):
        libs = subprocess.run(["ldd", str(out / "xcsrr_bench")], capture_output=True,
                              text=True).stdout
        assert "libode" in libs and "OSMesa" not in libs
    # The plant step timing lives in the bench binary.
    res = json.loads(subprocess.run([str(out / "xcsrr_bench"), "--train", "100", "--measure",
                                     "200", "--N", "100"], check=True, capture_output=True,
                                    text=True).stdout)
    for name in ("torso", "torso_xz", "ballscrew"):
        assert 0.0 < res["sim"][f"{name}_step_us"] < 1e4


def test_symbols_build_keeps_the_extension_symbols(tmp_path):
    # XCSRR_SYMBOLS (profiling builds, bench/profile_gym.py): the extension keeps its symbol
    # table, the functions that the stripped module leaves unnamed included, and has debug
    # information; the default build strips them (nanobind's -s in Release).
    readelf = shutil.which("readelf")
    if readelf is None:
        pytest.skip("needs readelf")
    sections = {}
    for name, options in (("symbols", ["-DXCSRR_SYMBOLS=ON"]), ("default", [])):
        out = tmp_path / name
        subprocess.run(["cmake", "-S", str(ROOT), "-B", str(out), "-DXCSRR_PYTHON=ON",
                        "-DXCSRR_WITH_SIM=OFF", "-DXCSRR_BENCH=OFF", "-DCMAKE_BUILD_TYPE=Release",
                        f"-DPython_EXECUTABLE={sys.executable}", *options],
                       check=True, capture_output=True)
        subprocess.run(["cmake", "--build", str(out), "-j2", "--target", "_core"], check=True,
                       capture_output=True)
        (core,) = out.glob("_core*.so")
        sections[name] = subprocess.run([readelf, "-S", "-W", str(core)], check=True,
                                        capture_output=True, text=True).stdout
        if name == "symbols":
            syms = subprocess.run([readelf, "-s", "-W", "-C", str(core)], check=True,
                                  capture_output=True, text=True).stdout
            assert "sort_finite" in syms and "cut_labels_1d" in syms
    assert ".symtab" in sections["symbols"] and ".debug_info" in sections["symbols"]
    assert ".symtab" not in sections["default"] and ".debug_info" not in sections["default"]
