# SPDX-License-Identifier: MIT
"""The ``reproduce`` subcommand of ``xcsrr``: its arguments and its run."""

from __future__ import annotations

import argparse
import importlib.util
import os
import sys
import time

from .protocol import controller_names, default_config
from .runner import SchedulerUnreachable, run


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Register the ``reproduce`` subcommand."""
    p = subparsers.add_parser(
        "reproduce", help="run the paper's experiment: results.json, figures, report.md",
        description="Train and test every controller on the torso and the ball-screw rig "
                    "(the paper's section 4 protocol; docs/experiment.md). Resumes from "
                    "DIR/cache.")
    p.add_argument("--seeds", type=int, default=None, metavar="K",
                   help="training seeds of every setting (default 10; quick 2)")
    p.add_argument("--out", default="results", metavar="DIR", help="output folder")
    p.add_argument("--quick", action="store_true", help="a short smoke run (< 1 minute)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run the tasks on the Dask cluster at ADDRESS (tcp://host:port)")
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="local worker processes (default: the number of CPUs)")
    p.add_argument("--sac", action="store_true", help="include sac (needs the sac extra)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--no-figures", action="store_true", help="skip figures and report.md")
    return p


SCHEDULER_SCHEMES = ("tcp", "tls", "inproc", "ucx", "ws", "wss")
#: Seconds to wait for the Dask scheduler before giving up.
CONNECT_TIMEOUT = 5.0


def _error(msg: str) -> int:
    print(f"xcsrr reproduce: error: {msg}", file=sys.stderr)
    return 2


def _check_out(out: str) -> str:
    """Why ``out`` cannot be the output folder (empty when it can; it is created)."""
    if not out or not out.strip():
        return "--out must name a folder"
    if os.path.exists(out) and not os.path.isdir(out):
        return f"--out {out!r} exists and is not a folder"
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as exc:
        return f"--out {out!r} cannot be created: {exc.strerror or exc}"
    if not os.access(out, os.W_OK | os.X_OK):
        return f"--out {out!r} is not writable"
    return ""


def _check_scheduler(address: str) -> str:
    """Why ``address`` is not a scheduler address (empty when it looks like one)."""
    scheme, sep, rest = address.partition("://")
    if not sep or scheme not in SCHEDULER_SCHEMES or not rest or rest.startswith(":"):
        return (f"--scheduler needs an address such as tcp://host:8786 (schemes: "
                f"{', '.join(SCHEDULER_SCHEMES)}), got {address!r}")
    host, colon, port = rest.rpartition(":")
    if scheme != "inproc" and colon and host and not (port.isdigit() and 0 < int(port) < 65536):
        return f"--scheduler port must be in [1, 65535], got {port!r}"
    try:
        import distributed  # noqa: F401
    except ImportError:
        return "--scheduler needs the dask extra (distributed)"
    return ""


def run_from_args(args: argparse.Namespace) -> int:
    """Run ``reproduce`` from parsed arguments; returns the exit status (2, with one line
    on stderr, for bad arguments, an unusable --out or an unreachable scheduler)."""
    try:
        cfg = default_config(quick=args.quick, seeds=args.seeds)
    except ValueError as exc:
        return _error(str(exc))
    if args.jobs is not None and args.jobs < 1:
        return _error(f"--jobs must be >= 1, got {args.jobs}")
    if args.scheduler is not None:
        why = _check_scheduler(args.scheduler)
        if why:
            return _error(why)
    cfg["sac"] = bool(args.sac)
    # sac is always registered; the extra may still be missing.
    if cfg["sac"] and ("sac" not in controller_names(cfg)
                       or importlib.util.find_spec("stable_baselines3") is None):
        return _error("--sac needs the sac extra (stable-baselines3, torch==2.13.0)")
    why = _check_out(args.out)
    if why:
        return _error(why)
    jobs = args.jobs if args.jobs is not None else (os.cpu_count() or 1)
    t0 = time.perf_counter()
    command = " ".join(["xcsrr reproduce"] + (["--quick"] if args.quick else [])
                       + ([f"--seeds {args.seeds}"] if args.seeds is not None else [])
                       + [f"--out {args.out}"]
                       + ([f"--scheduler {args.scheduler}"] if args.scheduler else [])
                       + ([f"--jobs {args.jobs}"] if args.jobs is not None else []))
    try:
        out = run(cfg, args.out, jobs=max(1, jobs), scheduler=args.scheduler,
                  progress=not args.no_progress, figures=not args.no_figures, command=command,
                  connect_timeout=CONNECT_TIMEOUT)
    except SchedulerUnreachable as exc:
        return _error(str(exc))
    except KeyboardInterrupt:
        print(f"\ninterrupted: finished tasks are kept in {args.out}/cache; rerun to resume",
              file=sys.stderr)
        return 130
    head = out["controllers"]
    print(f"xcsrr reproduce: {out['run']['done']}/{out['run']['tasks']} tasks "
          f"({out['run']['cached']} cached) in {time.perf_counter() - t0:.0f} s -> {args.out}")
    for n, st in head.items():
        lo, hi = st["ci95"]
        print(f"  {n:16s} tipping-moment reduction {st['mean']:+.3f}  95% CI "
              f"[{lo:+.3f}, {hi:+.3f}]  (n={st['n']}, {st['over']})")
    return 0
