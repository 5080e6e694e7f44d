# SPDX-License-Identifier: MIT
"""Where the torso's time from Python goes: shares of ``perf record`` samples (the
software clock, no call chains) of ``bench/bench_gym.py`` by part of the process (the
cut, the learner's stages, the rest of the extension, ODE, the interpreter, NumPy),
each sample to the part its own function names. The whole process is sampled: the
imports and the environment's construction (some tenths of a second) are in the
interpreter's share.

    python bench/profile_gym.py [--seeds 0] [--steps 33000] [--N 7000]

Needs ``perf``. The installed extension is stripped (nanobind links it with ``-s`` in
Release): only its exported functions have names, the others are the "rest of the
extension". A build with every symbol (``XCSRR_SYMBOLS``: no strip, ``-g``, the same code)
names them all, loaded through ``XCSRR_CORE_DIR``:

    cmake -S . -B /tmp/prof-py -G Ninja -DXCSRR_PYTHON=ON -DXCSRR_SYMBOLS=ON \
        -DPython_EXECUTABLE=$(which python)
    ninja -C /tmp/prof-py
    XCSRR_CORE_DIR=/tmp/prof-py python bench/profile_gym.py

No frame pointers are needed (each sample goes to its own function). Prints a Markdown
table (part, share of the samples, microseconds per step at the samples' rate) and the
functions with the most samples.
"""

from __future__ import annotations

import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile

# Part of a sample, from its library and function; the first match wins.
PARTS = [
    ("the cut (1-D chain, sort, labels)", r"xcsrr::cluster_detail::|xcsrr::Clusterer::"),
    ("prediction array, choice, Eq. 2",
     r"xcsrr::Agent::(build_prediction_array|select_cluster|apply_action|update_best_action)\b"),
    ("actions of [M] and at x",
     r"xcsrr::Agent::(cluster|rule_action_any|regressors|fill_set_inputs|action_from_centred)\b"),
    ("matching, covering", r"xcsrr::Agent::(match|cover|nearest_match)\b"),
    ("update", r"xcsrr::Agent::(credit|update_set|move_actions|reward)\b"),
    ("deletion, GA, population",
     r"xcsrr::Agent::(delete_until_fits|vote|mean_fitness|run_ga|insert_child|"
     r"tournament_parent|ga_due_for|near_rule|do_action_set_subsumption|could_subsume)\b|"
     r"xcsrr::Population::"),
    ("the plant (C++ around ODE)", r"xcsrr::sim::"),
    ("the binding (nanobind)", r"^nanobind::|xcsrr::bindings::"),
    # The extension: the library that holds the xcsrr:: functions.
    ("the rest of the extension (learner, library calls)", None),
    ("ODE", r"^libode"),
    ("Python interpreter", r"^libpython"),
    ("NumPy", r"^_multiarray|^_umath|numpy"),
    ("kernel, libc, libm, other", r""),
]
COMPILED = [(name, re.compile(rx) if rx is not None else None) for name, rx in PARTS]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0])
    ap.add_argument("--steps", type=int, default=33000)
    ap.add_argument("--N", type=int, default=7000)
    ap.add_argument("--freq", type=int, default=1999, help="samples per second")
    ap.add_argument("--top", type=int, default=12, help="functions listed by own samples")
    args = ap.parse_args()
    gym = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bench_gym.py")
    cmd = [sys.executable, gym, "--steps", str(args.steps), "--N", str(args.N),
           "--seeds"] + [str(s) for s in args.seeds]
    with tempfile.TemporaryDirectory() as d:
        data = os.path.join(d, "perf.data")
        run = subprocess.run(["perf", "record", "-q", "-e", "cpu-clock", "-F", str(args.freq),
                              "-o", data, "--"] + cmd, check=True, capture_output=True,
                             text=True)
        script = subprocess.run(["perf", "script", "-i", data, "-F", "ip,sym,dso"], check=True,
                                capture_output=True, text=True).stdout
    samples = []
    for line in script.splitlines():
        line = line.strip()
        if line:
            # "address function (library path)".
            m = re.match(r"[0-9a-f]+\s+(.*)\s+\(([^()]*)\)$", line)
            samples.append((m.group(1), os.path.basename(m.group(2))) if m else (line, ""))
    extension = {dso for sym, dso in samples if sym.startswith("xcsrr::")}
    parts, own = collections.Counter(), collections.Counter()
    for sym, dso in samples:
        for name, rx in COMPILED:
            if (dso in extension) if rx is None else (rx.search(sym) or rx.search(dso)):
                parts[name] += 1
                break
        name = re.sub(r'[(].*', '', sym.replace("(anonymous namespace)::", ""))
        own[f"{name or '?'} ({dso})"] += 1
    total = sum(parts.values())
    if total == 0:
        print("no samples", file=sys.stderr)
        return 1
    steps = args.steps * len(args.seeds)
    per_step = total / args.freq / steps * 1e6
    print(f"`python bench/bench_gym.py --steps {args.steps} --N {args.N} --seeds "
          f"{' '.join(map(str, args.seeds))}` under `perf record -e cpu-clock`: {total} "
          f"samples, {per_step:.1f} us of CPU a step (the whole process); the bench: "
          f"{run.stdout.strip()[:160]}\n")
    print("| part | share | us per step |")
    print("|---|---|---|")
    for name, _ in PARTS:
        if parts[name]:
            share = parts[name] / total
            print(f"| {name} | {100 * share:.1f} % | {share * per_step:.1f} |")
    print(f"\nOwn samples (top {args.top}):\n")
    print("| function | share |")
    print("|---|---|")
    for fn, c in own.most_common(args.top):
        fn = fn if len(fn) <= 80 else fn[:77] + "..."
        print(f"| `{fn}` | {100 * c / total:.1f} % |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
