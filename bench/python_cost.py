# SPDX-License-Identifier: MIT
"""The Python around one torso step, in instructions per call (JSON): each piece run
``--calls`` and 5 x ``--calls`` times under ``valgrind --tool=callgrind``, the difference
of the two totals over the extra calls (the process start and the imports cancel).
Pieces: ``env.step`` through ``gym.make("xcsrr/Torso-v0")``'s wrappers, the
environment's own ``step`` and the plant's ``step_into`` (the C++ step and its
binding), each on the action 0 from a reset. Instructions, not time: they hold on a loaded
machine (OpenBLAS's thread server, which spins at NumPy's import, is off in the runs).

    python bench/python_cost.py [--calls 5000] [--pieces env.step ...] [--pkg DIR]

``--pkg DIR``: the package in DIR (``DIR/xcsrr``, e.g. another commit's ``python``
folder; the installed package's own finder left out), with the compiled modules of
``XCSRR_CORE_DIR`` or the installed ones.

Needs ``valgrind``.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

PIECES = ("env.step", "env.unwrapped.step", "plant.step_into")


def piece(name: str, calls: int, pkg: str | None) -> None:
    """Runs one piece calls times (the child process)."""
    if pkg:
        sys.meta_path[:] = [f for f in sys.meta_path if "editable" not in type(f).__module__]
        sys.path.insert(0, pkg)
    import gymnasium as gym
    import numpy as np
    import xcsrr  # noqa: F401 (registers the environments)

    env = gym.make("xcsrr/Torso-v0")
    env.reset(seed=0)
    u = env.unwrapped
    a = np.zeros(1)

    if name == "env.step":
        for _ in range(calls):
            env.step(a)
    elif name == "env.unwrapped.step":
        for _ in range(calls):
            u.step(a)
    elif name == "plant.step_into":
        for _ in range(calls):
            u.plant.step_into(a, u._buf)


def instructions(name: str, calls: int, pkg: str | None) -> int:
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "cg.out")
        env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
        subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                        sys.executable, os.path.abspath(__file__), "--piece", name,
                        "--calls", str(calls)] + (["--pkg", pkg] if pkg else []), env=env,
                       check=True, capture_output=True)
        with open(out) as f:
            m = re.search(r"^summary: (\d+)", f.read(), re.M)
    return int(m.group(1))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=5000)
    ap.add_argument("--pieces", nargs="+", choices=PIECES, default=list(PIECES))
    ap.add_argument("--pkg", help="folder holding the xcsrr package to measure")
    ap.add_argument("--piece", choices=PIECES, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.calls < 1:
        ap.error("--calls must be >= 1")
    if args.piece:
        piece(args.piece, args.calls, args.pkg)
        return 0
    per_call = {}
    for name in args.pieces:
        lo = instructions(name, args.calls, args.pkg)
        hi = instructions(name, 5 * args.calls, args.pkg)
        per_call[name] = round((hi - lo) / (4 * args.calls))
    print(json.dumps({"benchmark": "python_cost", "calls": args.calls,
                      "instructions_per_call": per_call}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
