# SPDX-License-Identifier: MIT
"""No tracked text file holds a merge's conflict markers."""
import pathlib
import re
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
MARKER = re.compile(rb"^(<{7} |={7}$|>{7} )", re.M)


def _tracked():
    try:
        out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, check=True,
                             capture_output=True).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    return [ROOT / p.decode() for p in out.split(b"\0") if p]


def test_no_conflict_markers():
    bad = []
    for path in _tracked():
        if path.suffix in {".png", ".pdf", ".whl", ".gz"} or not path.is_file():
            continue
        data = path.read_bytes()
        if b"\0" in data[:4096]:
            continue  # binary
        m = MARKER.search(data)
        if m:
            line = data[:m.start()].count(b"\n") + 1
            bad.append(f"{path.relative_to(ROOT)}:{line}")
    assert not bad, "conflict markers left by a merge: " + ", ".join(bad)


def test_the_check_sees_a_marker(tmp_path):
    text = b"a\n<<<<<<< HEAD\nb\n=======\nc\n>>>>>>> other\n"
    assert len(MARKER.findall(text)) == 3
