# SPDX-License-Identifier: MIT
"""Two builds of ``xcsrr_bench`` timed side by side: the runs alternate A B A B in one
process, so that the load of a shared machine falls on both alike. Prints each run's
median act + reward, the medians of the runs and the ratio B / A pair by pair (its
median, lowest and highest), and checks that both builds learnt the same (regret, mean
[M], clusters, population): a change meant to keep the bytes must leave them equal.

    python bench/pair_bench.py --a /tmp/base/xcsrr_bench --b /tmp/new/xcsrr_bench \\
        --pairs 5 -- --train 30000 --fill 1000000 --measure 20000 --N 2000

The arguments after ``--`` go to both benches (default: the line above); ``--a-param`` and
``--b-param NAME=VALUE`` (repeated) go to one bench alone, as its ``--param``. Where the two
are meant to learn differently (other defaults or parameters), ``--learnt-may-differ``
skips the check and prints each run's mean [M] beside its time.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys

DEFAULT = ["--train", "30000", "--fill", "1000000", "--measure", "20000", "--N", "2000"]
SAME = ("exploit_regret", "mean_match_size", "mean_clusters", "macro_size",
        "micro_after_measure")


def run(bench: str, args: list[str]) -> dict:
    out = subprocess.run([bench, *args], check=True, capture_output=True, text=True).stdout
    return json.loads(out)["agent"][0]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--a", required=True, help="the bench before")
    ap.add_argument("--b", required=True, help="the bench after")
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("--a-param", action="append", default=[], metavar="NAME=VALUE",
                    help="a --param of bench A alone (repeatable)")
    ap.add_argument("--b-param", action="append", default=[], metavar="NAME=VALUE",
                    help="a --param of bench B alone (repeatable)")
    ap.add_argument("--learnt-may-differ", action="store_true",
                    help="no check that both learnt the same (other defaults or parameters)")
    ap.add_argument("rest", nargs="*", help="arguments of both benches (after --)")
    args = ap.parse_args()
    if args.pairs < 1:
        ap.error("--pairs must be >= 1")
    bench_args = args.rest or DEFAULT
    if "--N" not in bench_args:
        ap.error("give one --N SIZE in the bench arguments (the pair compares one agent)")
    for kv in args.a_param + args.b_param:
        if "=" not in kv:
            ap.error(f"--a-param / --b-param need NAME=VALUE, got {kv!r}")
    a_args = bench_args + [x for kv in args.a_param for x in ("--param", kv)]
    b_args = bench_args + [x for kv in args.b_param for x in ("--param", kv)]
    a_us, b_us, ratio = [], [], []
    for p in range(args.pairs):
        ra, rb = run(args.a, a_args), run(args.b, b_args)
        differ = [k for k in SAME if ra.get(k) != rb.get(k)]
        if differ and not args.learnt_may_differ:
            print(f"pair {p}: the builds learnt differently ({', '.join(differ)})",
                  file=sys.stderr)
            return 1
        a_us.append(ra["median_us"])
        b_us.append(rb["median_us"])
        ratio.append(rb["median_us"] / ra["median_us"])
        sizes = (f"  [M] {ra['mean_match_size']} / {rb['mean_match_size']}"
                 if args.learnt_may_differ else "")
        print(f"pair {p}: A {ra['median_us']:.1f} us  B {rb['median_us']:.1f} us  "
              f"B/A {ratio[-1]:.3f}{sizes}", flush=True)
    print(json.dumps({
        "args": bench_args, "pairs": args.pairs,
        "a_median_us": round(statistics.median(a_us), 2),
        "a_range_us": [min(a_us), max(a_us)],
        "b_median_us": round(statistics.median(b_us), 2),
        "b_range_us": [min(b_us), max(b_us)],
        "ratio_median": round(statistics.median(ratio), 3),
        "ratio_range": [round(min(ratio), 3), round(max(ratio), 3)],
        "mean_match_size": ra["mean_match_size"], "mean_clusters": ra["mean_clusters"],
        "exploit_regret": ra["exploit_regret"],
        **({"b_mean_match_size": rb["mean_match_size"], "b_mean_clusters": rb["mean_clusters"],
            "b_exploit_regret": rb["exploit_regret"]} if args.learnt_may_differ else {}),
    }))
    return 0


if __name__ == "__main__":
    sys.exit(main())
