# SPDX-License-Identifier: MIT
"""Every output file gets the mode the process umask gives (0666 & ~umask): saved
agents, results.json and the cache were 0600 (mkstemp), the report and figures 0644."""

import os
import stat

import pytest
from xcsrr._atomic import atomic_write


@pytest.fixture(params=[0o022, 0o077, 0o002])
def umask(request):
    old = os.umask(request.param)
    yield request.param
    os.umask(old)


def _mode(path):
    return stat.S_IMODE(os.stat(path).st_mode)


def test_atomic_write_follows_the_umask(tmp_path, umask):
    p = tmp_path / "f.bin"
    atomic_write(p, b"x")
    assert _mode(p) == 0o666 & ~umask
    atomic_write(p, b"y")  # replacing keeps to the rule too
    assert p.read_bytes() == b"y" and _mode(p) == 0o666 & ~umask
    assert sorted(os.listdir(tmp_path)) == ["f.bin"]


def test_saved_agent_follows_the_umask(tmp_path, umask):
    from xcsrr import XCSRR
    a = XCSRR([[0.0, 1.0]], [[0.0, 1.0]], seed=1, N=50)
    a.save(tmp_path / "a.xcsrr")
    assert _mode(tmp_path / "a.xcsrr") == 0o666 & ~umask
    assert XCSRR.load(tmp_path / "a.xcsrr").to_bytes() == a.to_bytes()


def test_experiment_files_follow_the_umask(tmp_path, umask):
    from xcsrr.experiment import files
    files.write_json(str(tmp_path / "results.json"), {"a": 1})
    files.write_json(str(tmp_path / "cache" / "k.json"), {"a": 1})
    assert _mode(tmp_path / "results.json") == 0o666 & ~umask
    assert _mode(tmp_path / "cache" / "k.json") == 0o666 & ~umask
