# SPDX-License-Identifier: MIT
"""Command line: ``xcsrr demo`` (a short learning run), ``xcsrr reproduce`` (the paper's
experiment), ``xcsrr plot`` (its figures again, from results.json) and ``xcsrr compare``
(two results folders side by side)."""

from __future__ import annotations

import argparse
import sys
import time
from typing import List, Optional

import numpy as np


def demo(steps: int = 20000, seed: int = 1) -> dict:
    """Learn a*(x) = 0.5 + 0.4 sin(2 pi x) online from a reward; print exploit error."""
    from .agent import XCSRR
    from .problems import sine as best

    agent = XCSRR([[0.0, 1.0]], [[0.0, 1.0]], seed=seed, N=1000, gamma=0.0)
    rng = np.random.default_rng(seed)
    t0 = time.perf_counter()
    for _ in range(steps):
        x = rng.uniform()
        a = agent.act([x])[0]
        agent.reward(10.0 * (1.0 - abs(a - best(x))), done=True)
    elapsed = time.perf_counter() - t0
    X = np.linspace(0.0, 1.0, 201)
    err = float(np.mean(np.abs(agent.predict(X[:, None])[:, 0] - best(X))))
    rand = float(np.mean(np.abs(rng.uniform(size=X.size) - best(X))))
    out = {"steps": steps, "exploit_mean_abs_error": err, "random_mean_abs_error": rand,
           "us_per_step": 1e6 * elapsed / steps, **agent.stats()}
    print(f"xcsrr demo: {steps} online steps learning a*(x) = 0.5 + 0.4 sin(2 pi x)")
    print(f"  exploit mean |a - a*| = {err:.4f}   (random actions: {rand:.4f})")
    print(f"  {out['us_per_step']:.1f} us per act+reward from Python; population "
          f"{out['macro_size']} macro / {out['micro_size']} micro classifiers")
    print("  strongest rules (accurate and widespread; a strong rule may predict a low "
          "payoff):")
    print("   " + agent.rules(top=5).replace("\n", "\n   "))
    return out


def _error(command: str, msg: str) -> int:
    print(f"xcsrr {command}: error: {msg}", file=sys.stderr)
    return 2


def parser() -> argparse.ArgumentParser:
    """The command line's parser (its subcommands' too)."""
    from . import __version__
    parser = argparse.ArgumentParser(prog="xcsrr", description=__doc__.replace("``", ""))
    parser.add_argument("--version", action="version", version=f"xcsrr {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("demo", help="a short online learning run")
    d.add_argument("--steps", type=int, default=20000,
                   help="online act/reward steps (default 20000)")
    d.add_argument("--seed", type=int, default=1,
                   help="seed of the agent and of the inputs (default 1)")
    from .experiment import cli as reproduce  # its heavy imports happen on use

    reproduce.add_parser(sub)
    reproduce.add_plot_parser(sub)
    reproduce.add_compare_parser(sub)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    from .experiment import cli as reproduce
    args = parser().parse_args(argv)
    if args.command == "demo":
        from ._check import MAX_SEED
        if args.steps < 1:
            return _error("demo", f"--steps must be >= 1, got {args.steps}")
        if not 0 <= args.seed <= MAX_SEED:
            return _error("demo", f"--seed must be in [0, 2**64), got {args.seed}")
        demo(args.steps, args.seed)
        return 0
    if args.command == "plot":
        return reproduce.plot_from_args(args)
    if args.command == "compare":
        return reproduce.compare_from_args(args)
    return reproduce.run_from_args(args)


if __name__ == "__main__":
    sys.exit(main())
