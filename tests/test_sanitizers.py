# SPDX-License-Identifier: MIT
"""The C++ unit tests of the learner and the clustering, and the Python tests that drive
them through the bindings (PYTHON_SUBSET, on the learner-only extension with the ASan
runtime preloaded), built with AddressSanitizer and UndefinedBehaviorSanitizer (every UB
report fatal), report nothing. Separate builds of the learner alone (no ODE, no OSMesa),
a few minutes on 2 cores; deselected by default (pyproject.toml), run by .ci/run with
-m sanitizers. Skipped when the compiler has no sanitizer runtime."""
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
FLAGS = "-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
ENV = {"ASAN_OPTIONS": "detect_leaks=0:abort_on_error=1:strict_string_checks=1",
       "UBSAN_OPTIONS": "print_stacktrace=1:halt_on_error=1"}

pytestmark = pytest.mark.sanitizers


def _sanitizers_link(tmp_path):
    cxx = os.environ.get("CXX") or shutil.which("c++") or shutil.which("g++")
    if not cxx:
        return False
    src = tmp_path / "probe.cpp"
    src.write_text("#include <vector>\nint main() { std::vector<int> v(3); return v[1]; }\n")
    out = subprocess.run([cxx, *FLAGS.split(), str(src), "-o", str(tmp_path / "probe")],
                         capture_output=True)
    return out.returncode == 0 and subprocess.run([str(tmp_path / "probe")]).returncode == 0


def test_unit_tests_under_asan_and_ubsan(tmp_path):
    if not _sanitizers_link(tmp_path):
        pytest.skip("the C++ compiler cannot build and run with -fsanitize=address,undefined")
    out = tmp_path / "build"
    generator = ["-G", "Ninja"] if shutil.which("ninja") else []
    subprocess.run(["cmake", "-S", str(ROOT), "-B", str(out), *generator,
                    "-DCMAKE_BUILD_TYPE=RelWithDebInfo", f"-DCMAKE_CXX_FLAGS={FLAGS}",
                    f"-DCMAKE_EXE_LINKER_FLAGS={FLAGS}", "-DXCSRR_WITH_SIM=OFF",
                    "-DXCSRR_WITH_RENDER=OFF", "-DXCSRR_PYTHON=OFF", "-DXCSRR_BENCH=OFF",
                    "-DXCSRR_TESTS=ON"], check=True, capture_output=True)
    build = subprocess.run(["cmake", "--build", str(out), "-j2"], capture_output=True, text=True)
    assert build.returncode == 0, build.stdout[-3000:] + build.stderr[-3000:]
    ctest = subprocess.run(["ctest", "--test-dir", str(out), "--output-on-failure"],
                           capture_output=True, text=True, env={**os.environ, **ENV})
    report = ctest.stdout + ctest.stderr
    assert ctest.returncode == 0, report[-6000:]
    for suite in ("xcsrr_core_tests", "xcsrr_cluster_tests"):
        assert suite in ctest.stdout
    assert "runtime error" not in report and "AddressSanitizer" not in report, report[-6000:]


# The Python tests that drive the learner and the clustering through the bindings (the
# learner-only extension). test_forged_sizes_fail_before_allocating and the out-of-memory
# tests are left out: they limit a child's address space, which ASan's shadow memory
# cannot live in.
PYTHON_SUBSET = ["tests/test_agent.py", "tests/test_params.py", "tests/test_serialize.py",
                 "tests/test_mechanisms.py", "tests/test_hardening.py",
                 "tests/test_user_api.py", "tests/test_cluster.py"]


def test_python_tests_of_the_core_under_asan_and_ubsan(tmp_path):
    if not _sanitizers_link(tmp_path):
        pytest.skip("the C++ compiler cannot build and run with -fsanitize=address,undefined")
    cxx = os.environ.get("CXX") or shutil.which("c++") or shutil.which("g++")
    runtime = [subprocess.run([cxx, f"-print-file-name={lib}"], capture_output=True,
                              text=True).stdout.strip() for lib in ("libasan.so", "libstdc++.so")]
    if not all(os.path.isabs(p) and os.path.exists(p) for p in runtime):
        pytest.skip("no shared ASan runtime to preload into Python")
    out = tmp_path / "build"
    generator = ["-G", "Ninja"] if shutil.which("ninja") else []
    subprocess.run(["cmake", "-S", str(ROOT), "-B", str(out), *generator,
                    "-DCMAKE_BUILD_TYPE=RelWithDebInfo", f"-DCMAKE_CXX_FLAGS={FLAGS}",
                    f"-DCMAKE_SHARED_LINKER_FLAGS={FLAGS}", f"-DCMAKE_MODULE_LINKER_FLAGS={FLAGS}",
                    "-DXCSRR_WITH_SIM=OFF", "-DXCSRR_WITH_RENDER=OFF", "-DXCSRR_PYTHON=ON",
                    "-DXCSRR_BENCH=OFF", f"-DPython_EXECUTABLE={sys.executable}"],
                   check=True, capture_output=True)
    build = subprocess.run(["cmake", "--build", str(out), "-j2", "--target", "_core"],
                           capture_output=True, text=True)
    assert build.returncode == 0, build.stdout[-3000:] + build.stderr[-3000:]
    log = tmp_path / "asan"
    env = {**os.environ, **ENV, "LD_PRELOAD": " ".join(runtime), "XCSRR_CORE_DIR": str(out),
           "PYTHONPATH": str(ROOT / "python"),
           "ASAN_OPTIONS": ENV["ASAN_OPTIONS"] + f":log_path={log}"}
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-n", "0", "-p",
                          "no:cacheprovider", "-k", "not forged_sizes and not out_of_memory",
                          *PYTHON_SUBSET],
                         cwd=ROOT, env=env, capture_output=True, text=True)
    reports = "".join(p.read_text() for p in tmp_path.glob("asan*"))
    assert run.returncode == 0, run.stdout[-4000:] + reports[-4000:]
    assert not reports, reports[-6000:]
