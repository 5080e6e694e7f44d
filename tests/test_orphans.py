# SPDX-License-Identifier: MIT
"""SIGKILL of ``xcsrr reproduce`` takes its pool workers (and so the multiprocessing
resource tracker) with it; before, both were left running under PID 1."""

import os
import signal
import subprocess
import sys
import time

import pytest

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")


def _group(pgid):
    """(pid, ppid) of the live processes of process group pgid."""
    out = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if fields[0] != "Z" and int(fields[2]) == pgid:
            out.append((int(d), int(fields[1])))
    return out


def test_sigkill_of_reproduce_leaves_no_process(tmp_path):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    p = subprocess.Popen([sys.executable, "-m", "xcsrr", "reproduce", "--quick", "--jobs", "2",
                          "--no-progress", "--no-figures", "--out", str(tmp_path / "out")],
                         env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while sum(1 for _, pp in _group(p.pid) if pp == p.pid) < 2:
            assert p.poll() is None, "reproduce ended before starting its workers"
            assert time.monotonic() < deadline, "the workers did not start"
            time.sleep(0.1)
        time.sleep(1.0)  # workers busy with their first tasks
        assert len(_group(p.pid)) >= 3
        p.send_signal(signal.SIGKILL)
        p.wait()
        deadline = time.monotonic() + 5
        while _group(p.pid) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert _group(p.pid) == []
    finally:
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        p.wait()


def _sigint_default():
    # SIGINT as at a terminal: a suite run in the background of a shell without job
    # control hands its children SIGINT ignored, and Python then never raises
    # KeyboardInterrupt.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_sigint_to_reproduce_alone_stops_it_and_its_workers(tmp_path):
    # SIGINT to the main process alone (not its group, as a terminal sends) left the
    # workers running their tasks (minutes each) while reproduce waited for them.
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    err = tmp_path / "stderr"
    with open(err, "wb") as f:
        p = subprocess.Popen([sys.executable, "-m", "xcsrr", "reproduce", "--quick", "--jobs",
                              "2", "--no-progress", "--no-figures", "--set",
                              "train_steps=300000", "--out", str(tmp_path / "out")],
                             env=env, stdout=subprocess.DEVNULL, stderr=f,
                             start_new_session=True, preexec_fn=_sigint_default)
    try:
        deadline = time.monotonic() + 60
        while sum(1 for _, pp in _group(p.pid) if pp == p.pid) < 2:
            assert p.poll() is None, "reproduce ended before starting its workers"
            assert time.monotonic() < deadline, "the workers did not start"
            time.sleep(0.1)
        time.sleep(3.0)  # workers busy with their first (long) tasks
        t0 = time.monotonic()
        p.send_signal(signal.SIGINT)
        code = p.wait(timeout=30)
        stopped = time.monotonic() - t0
        while _group(p.pid) and time.monotonic() < t0 + 5:
            time.sleep(0.1)
        assert _group(p.pid) == []
        assert code == 130 and b"interrupted" in err.read_bytes()
        assert stopped < 2.0, stopped
    finally:
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        p.wait()
