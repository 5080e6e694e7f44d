# SPDX-License-Identifier: MIT
"""The source distribution holds the project's tracked files and nothing else (no build
trees, no scratch output, no stray files at the top level)."""
import os
import pathlib
import subprocess
import tarfile

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
TOP = {".ci", ".clang-format", ".gitignore", "CITATION.cff", "CMakeLists.txt", "LICENSE",
       "PKG-INFO", "README.md", "bench", "cpp", "docs", "pyproject.toml", "python", "studies",
       "tests", "tools"}


def test_sdist_holds_only_tracked_files(tmp_path):
    build = pytest.importorskip("scikit_build_core.build")
    if not (ROOT / ".git").exists():
        pytest.skip("needs the git checkout")
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        name = build.build_sdist(str(tmp_path))
    finally:
        os.chdir(cwd)
    with tarfile.open(tmp_path / name) as tar:
        members = [m.name.split("/", 1)[1] for m in tar.getmembers()
                   if "/" in m.name and m.isfile()]
    assert {m.split("/")[0] for m in members} == TOP
    tracked = set(subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True,
                                 text=True, check=True).stdout.split())
    assert set(members) - {"PKG-INFO"} <= tracked
