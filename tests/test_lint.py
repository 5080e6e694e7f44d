# SPDX-License-Identifier: MIT
"""One linter configuration (pyproject's [tool.ruff]) holds for the whole Python tree."""
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_ruff_clean():
    out = subprocess.run([sys.executable, "-m", "ruff", "check", "python", "tests", "bench",
                          "studies"],
                         cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
