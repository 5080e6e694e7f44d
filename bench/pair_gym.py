# SPDX-License-Identifier: MIT
"""Two versions of the torso from Python timed side by side: ``bench_gym.py`` with
package A and with package B, alternately (A B, then B A, ...), so that the load of a
shared machine falls on both alike. A version is a folder holding the package
(``PKG/xcsrr``, e.g. a ``git archive COMMIT python`` unpacked, its ``python`` folder)
and a build folder holding its compiled modules (``XCSRR_CORE_DIR``); the installed
package's own finder is left out of each run, so the folder's Python is the one run.
Prints each pair's seconds, then the medians and the ratio B / A pair by pair (its
median, lowest and highest), and checks that both learnt the same (the macro-classifiers
at the end): a change meant to keep the bytes must leave them equal.

    python bench/pair_gym.py --a-pkg /tmp/a/python --a-build /tmp/a-build \\
        --b-pkg /tmp/b/python --b-build /tmp/b-build --pairs 10 [--seed 0]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys

GYM = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bench_gym.py")
# Run bench_gym.py with the package from the folder in argv[1], no editable finder.
LAUNCH = ("import runpy, sys; "
          "sys.meta_path[:] = [f for f in sys.meta_path if 'editable' not in type(f).__module__]; "
          "sys.path.insert(0, sys.argv[1]); sys.argv = sys.argv[2:]; "
          "runpy.run_path(sys.argv[0], run_name='__main__')")


def run(pkg: str, build: str, seed: int) -> dict:
    env = dict(os.environ, XCSRR_CORE_DIR=build)
    out = subprocess.run([sys.executable, "-c", LAUNCH, pkg, GYM, "--seeds", str(seed)],
                         env=env, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for side in ("a", "b"):
        ap.add_argument(f"--{side}-pkg", required=True, help="folder holding xcsrr/")
        ap.add_argument(f"--{side}-build", required=True, help="folder of the compiled modules")
    ap.add_argument("--pairs", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    if args.pairs < 1:
        ap.error("--pairs must be >= 1")
    a_s, b_s, ratio, same = [], [], [], True
    for k in range(args.pairs):
        order = ("a", "b") if k % 2 == 0 else ("b", "a")
        got = {s: run(getattr(args, f"{s}_pkg"), getattr(args, f"{s}_build"), args.seed)
               for s in order}
        a, b = got["a"], got["b"]
        a_s.append(a["seconds"])
        b_s.append(b["seconds"])
        ratio.append(b["seconds"] / a["seconds"])
        same &= a["macro_size"] == b["macro_size"]
        print(f"pair {k}: A {a['seconds']:.3f} s, B {b['seconds']:.3f} s, B / A "
              f"{ratio[-1]:.3f} (macro-classifiers {a['macro_size']}, {b['macro_size']})",
              flush=True)
    print(json.dumps({"benchmark": "pair_gym", "pairs": args.pairs, "seed": args.seed,
                      "a_median": round(statistics.median(a_s), 3),
                      "b_median": round(statistics.median(b_s), 3),
                      "ratio_median": round(statistics.median(ratio), 3),
                      "ratio_low": round(min(ratio), 3), "ratio_high": round(max(ratio), 3),
                      "same_population": same}))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
