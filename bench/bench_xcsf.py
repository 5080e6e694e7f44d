# SPDX-License-Identifier: MIT
"""xcsrr against xcsf 1.5.0 on a single-step task both can learn, printed as JSON.

Run: OMP_NUM_THREADS=1 PYTHONPATH=python XCSRR_CORE_DIR=<build dir> \
     python bench/bench_xcsf.py [--quick] [--task quad4|rmux6] [--N 2000 7000]

Both learners are driven from Python the same way: one explore trial (learning) and one
exploit trial (a test step) per pair, interleaved block by block in the same process so
machine noise falls on both alike. xcsrr emits a real action a in [0, 1]; the task maps
it to the discrete action floor(k * a) (clipped to k - 1). xcsf uses its integer actions,
hyperrectangle (lower-upper) conditions and constant predictions. See docs/xcsf.md.
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
import xcsf
import xcsrr
from xcsf_trials import decisions, trial

REWARD = 10.0  # payoff of a correct action (XCSRR's scale); a wrong one earns 0


# Tasks: x in [0, 1]^d, the correct action among k is a function of x.
def rmux6(x):
    # Real 6-multiplexer: two address inputs (> 0.5 is a 1) select one of four data inputs.
    return int(x[2 + 2 * (x[0] > 0.5) + (x[1] > 0.5)] > 0.5)


def quad4(x):
    # Four actions, one per quadrant of the unit square.
    return int(x[0] > 0.5) + 2 * int(x[1] > 0.5)


TASKS = {"rmux6": (rmux6, 6, 2), "quad4": (quad4, 2, 4)}


def to_discrete(a, k):
    # XCSRR's real action in [0, 1] -> one of k discrete actions.
    return min(k - 1, int(k * float(a[0])))


def make_xcsrr(d, N, seed, overrides):
    # Table 1 defaults, single-step, plus any --xcsrr overrides.
    return xcsrr.XCSRR(np.tile([0.0, 1.0], (d, 1)), [[0.0, 1.0]], seed=seed, N=N, gamma=0.0,
                       **overrides)


def make_xcsf(d, k, N, seed):
    # Plain XCSR: integer actions, lower-upper rectangles, constant predictions, settings
    # matched to xcsrr's where both have the parameter (table in docs/xcsf.md).
    return xcsf.XCS(
        x_dim=d, y_dim=1, n_actions=k, omp_num_threads=1, random_state=seed,
        pop_init=False, pop_size=N, loss_func="mae", gamma=0.0, p_explore=1.0,
        e0=0.2, alpha=0.1, nu=5, beta=0.15, delta=0.1, theta_del=20,
        init_fitness=0.01, init_error=0.02, set_subsumption=False, theta_sub=20,
        ea={"select_type": "roulette", "theta_ea": 60, "lambda": 2, "p_crossover": 1.0,
            "err_reduc": 1.0, "fit_reduc": 0.1, "subsumption": False, "pred_reset": False},
        condition={"type": "hyperrectangle_ubr",
                   "args": {"min": 0.0, "max": 1.0, "spread_min": 0.0, "eta": 0.0,
                            "sam": False, "p_mu": 0.03, "mu": 0.1}},
        prediction={"type": "constant"},
        action={"type": "integer"},
    )


def xcsrr_block(ag, X, task, k, out):
    # Explore (learning) trial on X[2i], exploit test trial on X[2i+1].
    for i in range(0, len(X), 2):
        x = X[i]
        a = ag.act(x, explore=True, learn=True)
        ag.reward(REWARD if to_discrete(a, k) == task(x) else 0.0, done=True)
        y = X[i + 1]
        out.append(to_discrete(ag.act(y, explore=False, learn=False), k) == task(y))


def xcsf_block(xc, X, task, k, out, exploit_update):
    # The same pairs through xcsf's step API (its own reinforcement loop, one step a trial).
    for i in range(0, len(X), 2):
        x, y = X[i], X[i + 1]
        trial(xc, x, True, task(x), REWARD)
        out.append(trial(xc, y, False, task(y) if exploit_update else None, REWARD) == task(y))


def heldout_accuracy(ag, xc, task, rng, n):
    # Fresh inputs, pure exploit; xcsf's exploit decision may still cover.
    f, d, k = TASKS[task]
    X = rng.random((n, d))
    truth = np.array([f(x) for x in X])
    a_r = np.array([to_discrete(a, k) for a in ag.predict(X)])
    return float(np.mean(a_r == truth)), float(np.mean(decisions(xc, X) == truth))


def match_stats(ag, rng, d, n=200):
    # Mean |[M]| and number of action clusters over test steps on fresh inputs.
    m = c = 0.0
    for x in rng.random((n, d)):
        ag.act(x, explore=False, learn=False)
        st = ag.stats()
        m += st["match_size"]
        c += st["clusters"]
    return m / n, c / n



def run(task, N, seed, pairs, block, exploit_update, n_test, overrides):
    f, d, k = TASKS[task]
    rng = np.random.default_rng(seed)
    ag = make_xcsrr(d, N, seed, overrides)
    xc = make_xcsf(d, k, N, seed)
    ok_r, ok_f, t_r, t_f = [], [], [], []
    for b in range(pairs // block):
        X = rng.random((2 * block, d))
        rows = [np.ascontiguousarray(x) for x in X]
        # Alternate which learner goes first, so neither always follows the other.
        order = (0, 1) if b % 2 == 0 else (1, 0)
        for who in order:
            t0 = time.perf_counter()
            if who == 0:
                xcsrr_block(ag, rows, f, k, ok_r)
                t_r.append((time.perf_counter() - t0) / block)
            else:
                xcsf_block(xc, rows, f, k, ok_f, exploit_update)
                t_f.append((time.perf_counter() - t0) / block)
    # Steady state: the second half of the blocks (population full, rules learned).
    h = len(t_r) // 2
    ratios = [a / b for a, b in zip(t_r[h:], t_f[h:])]
    last = min(len(ok_r), 5 * block)
    acc_r_test, acc_f_test = heldout_accuracy(ag, xc, task, rng, n_test)
    s = ag.stats()
    m_r, c_r = match_stats(ag, rng, d)
    return {
        "seed": seed,
        "xcsrr_us_per_pair": 1e6 * statistics.median(t_r[h:]),
        "xcsf_us_per_pair": 1e6 * statistics.median(t_f[h:]),
        "ratio_xcsrr_over_xcsf": statistics.median(ratios),
        "xcsrr_total_s": sum(t_r) * block,
        "xcsf_total_s": sum(t_f) * block,
        "xcsrr_exploit_acc_last": float(np.mean(ok_r[-last:])),
        "xcsf_exploit_acc_last": float(np.mean(ok_f[-last:])),
        "xcsrr_test_acc": acc_r_test,
        "xcsf_test_acc": acc_f_test,
        "xcsrr_macro": int(s["macro_size"]),
        "xcsf_macro": int(xc.pset_size()),
        "xcsrr_mean_M": m_r,
        "xcsrr_mean_clusters": c_r,
        "xcsf_mean_M": float(xc.mset_size()),
    }


def git_commit():
    try:
        here = os.path.dirname(os.path.abspath(__file__))
        return subprocess.run(["git", "-C", here, "log", "-1", "--format=%h"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None


def summarise(runs):
    keys = [k for k in runs[0] if k != "seed"]
    return {k: statistics.median(r[k] for r in runs) for k in keys}


def parse_override(kv):
    # "name=value" -> (name, value) with the value typed by xcsrr's parameter table.
    name, _, value = kv.partition("=")
    current = getattr(xcsrr.Params(), name)
    if isinstance(current, bool):
        return name, value.lower() in ("1", "true", "yes")
    if isinstance(current, (int, float)):
        return name, type(current)(float(value))
    return name, value


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", choices=sorted(TASKS), default="quad4")
    ap.add_argument("--N", type=int, nargs="+", default=[2000, 7000])
    ap.add_argument("--pairs", type=int, default=None, help="explore+exploit pairs per run")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--block", type=int, default=500, help="pairs per timed block")
    ap.add_argument("--xcsf-exploit-update", action="store_true",
                    help="let xcsf update on exploit trials too (its own loop does)")
    ap.add_argument("--xcsrr", nargs="*", default=[], metavar="NAME=VALUE",
                    help="xcsrr parameter overrides, e.g. cluster_threshold=0.5")
    ap.add_argument("--quick", action="store_true", help="one seed, fewer pairs, N=2000")
    args = ap.parse_args()
    pairs = args.pairs or (4000 if args.quick else 10000)
    seeds = args.seeds[:1] if args.quick else args.seeds
    Ns = [2000] if args.quick else args.N
    overrides = dict(parse_override(kv) for kv in args.xcsrr)
    out = {
        "bench": "bench_xcsf", "task": args.task, "reward": [REWARD, 0.0],
        "pairs": pairs, "block": args.block, "seeds": seeds,
        "xcsf_exploit_update": args.xcsf_exploit_update, "xcsrr_overrides": overrides,
        "commit": git_commit(), "xcsf_version": xcsf.XCS(x_dim=1, y_dim=1, n_actions=1)
        .get_params()["version"], "python": platform.python_version(),
        "machine": platform.machine(), "cpus": os.cpu_count(),
        "omp_num_threads": os.environ.get("OMP_NUM_THREADS"),
        "results": {},
    }
    for N in Ns:
        runs = [run(args.task, N, s, pairs, args.block, args.xcsf_exploit_update, 2000,
                    overrides)
                for s in seeds]
        out["results"][str(N)] = {"median": summarise(runs), "runs": runs}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
