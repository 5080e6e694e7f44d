# SPDX-License-Identifier: MIT
"""Where the learning step's time goes: shares of the measured act + reward steps of
``xcsrr_bench`` by stage (matching, covering, clustering, the prediction array and the
choice, the update, the GA, deletion), from ``perf record`` samples (the software clock,
call chains by frame pointer). Only samples under the bench's ``measured_steps`` count;
each goes to the stage of the innermost frame that names one.

Needs ``perf`` and a bench built with frame pointers and symbols, e.g.

    cmake -S . -B /tmp/prof -G Ninja -DXCSRR_WITH_SIM=OFF -DXCSRR_PYTHON=OFF \\
        -DCMAKE_CXX_FLAGS_RELEASE="-O3 -DNDEBUG -g -fno-omit-frame-pointer"
    ninja -C /tmp/prof xcsrr_bench
    python bench/profile_step.py --bench /tmp/prof/xcsrr_bench --N 2000

Prints a Markdown table (stage, share of the step's samples, microseconds per step at
the bench's mean step time) and the functions with the most samples of their own.
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import re
import subprocess
import sys
import tempfile

# Stage of a frame, tested from the innermost frame outwards; the first match wins.
STAGES = [
    ("clustering: the cut", r"xcsrr::Clusterer::|xcsrr::cluster_detail::|adaptive_threshold"),
    ("matching", r"xcsrr::Agent::(match|nearest_match)\b"),
    ("clustering: actions of [M]", r"xcsrr::Agent::cluster\b"),
    ("prediction array, choice, Eq. 2",
     r"xcsrr::Agent::(build_prediction_array|select_cluster|apply_action|update_best_action)\b"),
    ("deletion", r"xcsrr::Agent::(delete_until_fits|vote|mean_fitness|deletion_vote)\b"),
    ("GA", r"xcsrr::Agent::(run_ga|insert_child|do_action_set_subsumption|near_rule|"
           r"ga_due_for|could_subsume)\b|xcsrr::Population::"),
    ("covering", r"xcsrr::Agent::cover\b"),
    ("update", r"xcsrr::Agent::(credit|update_set|move_actions|regressors|reward)\b"),
    ("act: rest", r"xcsrr::Agent::(decide|act)\b"),
    ("bench loop (clock, environment)", r"measured_steps"),
]
ORDER = [name for name, _ in STAGES]
COMPILED = [(name, re.compile(rx)) for name, rx in STAGES]


def stacks(perf_data: str):
    """Yields each sample's frames (symbol names), innermost first."""
    out = subprocess.run(["perf", "script", "-i", perf_data, "-F", "ip,sym"], check=True,
                         capture_output=True, text=True).stdout
    for block in out.split("\n\n"):
        frames = [line.strip().split(None, 1)[-1] for line in block.strip().splitlines()
                  if line.strip()]
        if frames:
            yield frames


def stage_of(frames):
    for f in frames:
        for name, rx in COMPILED:
            if rx.search(f):
                return name
    return "other"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", required=True, help="xcsrr_bench built with frame pointers")
    ap.add_argument("--N", type=int, default=2000)
    ap.add_argument("--train", type=int, default=30000)
    ap.add_argument("--fill", type=int, default=1000000)
    ap.add_argument("--measure", type=int, default=20000)
    ap.add_argument("--freq", type=int, default=4000, help="samples per second")
    ap.add_argument("--top", type=int, default=12, help="functions listed by own samples")
    args = ap.parse_args()
    cmd = [args.bench, "--train", str(args.train), "--fill", str(args.fill), "--measure",
           str(args.measure), "--N", str(args.N)]
    with tempfile.TemporaryDirectory() as d:
        data = os.path.join(d, "perf.data")
        run = subprocess.run(["perf", "record", "-q", "-e", "cpu-clock", "-F", str(args.freq),
                              "-g", "-o", data, "--"] + cmd, check=True, capture_output=True,
                             text=True)
        bench = json.loads(run.stdout)["agent"][0]
        counts, own = collections.Counter(), collections.Counter()
        for frames in stacks(data):
            if not any("measured_steps" in f for f in frames):
                continue
            counts[stage_of(frames)] += 1
            own[re.sub(r"\(.*", "", frames[0])] += 1
    total = sum(counts.values())
    if total == 0:
        print("no samples under measured_steps (is the bench built with frame pointers?)",
              file=sys.stderr)
        return 1
    # CPU time per step from the samples (the clock runs only while the bench does).
    step_us = total / args.freq / args.measure * 1e6
    print(f"`{' '.join(['xcsrr_bench'] + cmd[1:])}` under `perf record -e cpu-clock -g`: "
          f"{total} samples, {step_us:.1f} us of CPU a step (the bench's median "
          f"{bench['median_us']:.1f} us), mean [M] {bench['mean_match_size']:.0f}, "
          f"clusters {bench['mean_clusters']:.0f}\n")
    print("| stage | share | us per step |")
    print("|---|---|---|")
    for name in ORDER + ["other"]:
        if counts[name]:
            share = counts[name] / total
            print(f"| {name} | {100 * share:.1f} % | {share * step_us:.1f} |")
    print(f"\nOwn samples (top {args.top}):\n")
    print("| function | share |")
    print("|---|---|")
    for fn, c in own.most_common(args.top):
        fn = fn if len(fn) <= 70 else fn[:67] + "..."
        print(f"| `{fn}` | {100 * c / total:.1f} % |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
