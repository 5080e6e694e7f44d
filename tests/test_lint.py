# SPDX-License-Identifier: MIT
"""One linter configuration holds for each language: pyproject's [tool.ruff] for the Python
tree, .clang-format (Google style, 100 columns) for every C++ file."""
import pathlib
import shutil
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_ruff_clean():
    out = subprocess.run([sys.executable, "-m", "ruff", "check", "python", "tests", "bench",
                          "studies", "tools"],
                         cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr


def cpp_files():
    return sorted(p for pattern in ("cpp/**/*.cpp", "cpp/**/*.hpp", "bench/*.cpp")
                  for p in ROOT.glob(pattern))


@pytest.mark.skipif(shutil.which("clang-format") is None,
                    reason="clang-format is installed by tools/setup.sh")
def test_cpp_is_clang_formatted():
    files = cpp_files()
    assert len(files) > 50
    out = subprocess.run(["clang-format", "--dry-run", "--Werror", *map(str, files)],
                         cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-3000:]
