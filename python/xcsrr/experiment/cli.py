# SPDX-License-Identifier: MIT
"""The ``reproduce`` subcommand of ``xcsrr``: its arguments and its run."""

from __future__ import annotations

import argparse
import os
import sys
import time

from .protocol import controller_names, default_config
from .runner import run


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


def run_from_args(args: argparse.Namespace) -> int:
    """Run ``reproduce`` from parsed arguments; returns the exit status."""
    try:
        cfg = default_config(quick=args.quick, seeds=args.seeds)
    except ValueError as exc:
        print(f"xcsrr reproduce: {exc}", file=sys.stderr)
        return 2
    cfg["sac"] = bool(args.sac)
    if cfg["sac"] and "sac" not in controller_names(cfg):
        print("xcsrr reproduce: --sac needs the sac extra (stable-baselines3, torch==2.13.0)",
              file=sys.stderr)
        return 2
    jobs = args.jobs if args.jobs is not None else (os.cpu_count() or 1)
    t0 = time.perf_counter()
    command = " ".join(["xcsrr reproduce"] + (["--quick"] if args.quick else [])
                       + ([f"--seeds {args.seeds}"] if args.seeds is not None else [])
                       + [f"--out {args.out}"]
                       + ([f"--scheduler {args.scheduler}"] if args.scheduler else [])
                       + ([f"--jobs {args.jobs}"] if args.jobs is not None else []))
    try:
        out = run(cfg, args.out, jobs=max(1, jobs), scheduler=args.scheduler,
                  progress=not args.no_progress, figures=not args.no_figures, command=command)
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
