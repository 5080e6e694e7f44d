# SPDX-License-Identifier: MIT
"""The paper's experiment end to end: ``xcsrr reproduce`` (docs/experiment.md).

The run is a list of independent tasks, each a pure function of its JSON spec:
a *learn* task trains one learning controller on one training seed (with a learning
curve) and tests it on the held-out test seeds; a *fixed* task builds one non-learning
controller (locked, lqr, oracle) once per setting and runs it on every test sequence
of that setting. Results are cached per task
under ``DIR/cache/``, aggregated into ``DIR/results.json`` after every task, and turned
into figures and ``DIR/report.md`` at the end.
"""

from __future__ import annotations

import argparse
import functools
import hashlib
import importlib
import json
import math
import os
import sys
import tempfile
import time
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence

import numpy as np

#: Control step (s): 200 Hz, an epoch of 30 steps is 0.15 s.
DT = 0.005
#: Controllers that do not learn: run once per setting and test sequence, not per
#: training seed.
FIXED = ("locked", "lqr", "oracle")
#: Controllers whose credit assignment (single-step or multi-step) is a choice.
CREDIT_LEARNERS = ("xcsrr", "xcsrr_table1", "xcsrr_adaptive", "xcsr")
#: Controller options of each credit mode.
CREDIT_OPTIONS = {"single": {"gamma": 0.0}, "multi": {"gamma": 0.71}}
#: The default credit, chosen from the measured comparison (docs/experiment.md).
DEFAULT_CREDIT = "single"
#: The paper's headline claim (section 4.1) and its neural-network reference.
PAPER_REDUCTION, PAPER_NN_REDUCTION = 0.65, 0.50
#: Signals of a trace: the tipping moment of the X force (M_z) and of the Z force (M_x),
#: and the horizontal hip force along X and Z.
SIGNALS = ("moment_x", "moment_z", "force_x", "force_z")


# ---- configuration -------------------------------------------------------------------

def default_config(quick: bool = False, seeds: Optional[int] = None) -> Dict[str, Any]:
    """The protocol as a plain dict: the full run, or the ``--quick`` smoke run."""
    cfg: Dict[str, Any] = {
        "quick": bool(quick),
        "controllers_module": "xcsrr.controllers",
        "sac": False,
        "dt": DT,
        "epoch": 30,
        # 165 s of online training in chunks of 25 epochs (3.75 s), a test after each.
        "train_steps": 33000,
        "chunk": 750,
        # Learning-curve test: 3 s of one fixed unseen sequence (eval_seed(curve_seed)).
        "curve_steps": 600,
        "curve_seed": 1000,
        # Final test: 10 s (Fig. 4's window) on each held-out sequence eval_seed(j).
        "test_steps": 2000,
        "test_seeds": [0, 1, 2, 3, 4],
        # Training seeds of every setting (a setting's own "seeds" overrides it).
        "seeds": 10,
        "default": {"rig": "torso", "motors": "x", "hold": 1.0, "credit": DEFAULT_CREDIT},
        "timescale": {"holds": [0.25, 0.5, 1.0, 2.0, 4.0], "seeds": None, "test_seeds": [0, 1]},
        "xz": {"seeds": None},
        # The other credit mode, on the classifier systems.
        "credit": {"seeds": None, "controllers": list(CREDIT_LEARNERS)},
        "ballscrew": {"seeds": None},
        # Per-controller options on top of the registry's defaults.
        "controller_options": {},
    }
    if quick:
        cfg.update(train_steps=1500, curve_steps=200, test_steps=400, test_seeds=[0], seeds=2)
        cfg["timescale"] = {"holds": [0.5, 1.0, 2.0], "seeds": None, "test_seeds": [0]}
        cfg["credit"] = {"seeds": None, "controllers": ["xcsrr"]}
        cfg["controller_options"] = {"lqr": {"valid_steps": 1000}}
    if seeds is not None:
        if int(seeds) < 1:
            raise ValueError("--seeds must be >= 1")
        cfg["seeds"] = int(seeds)
    return cfg


def _module(cfg: Dict[str, Any]):
    return importlib.import_module(cfg["controllers_module"])


def controller_names(cfg: Dict[str, Any]) -> List[str]:
    """The controllers of a run: the registry's names, without sac unless asked."""
    names = [str(n) for n in _module(cfg).NAMES]
    return [n for n in names if n != "sac" or cfg.get("sac")]


def _setting(rig: str, motors: str, hold: float, credit: Optional[str]) -> Dict[str, Any]:
    return {"rig": rig, "motors": motors if rig == "torso" else "-",
            "hold": float(hold) if rig == "torso" else None, "credit": credit}


def settings(cfg: Dict[str, Any]) -> Dict[str, Dict[str, Any]]:
    """Named experimental settings: rig, motors, hold, credit, seeds, test seeds, curve."""
    d = cfg["default"]

    def seeds(key: str) -> int:
        return int(cfg[key]["seeds"] or cfg["seeds"])

    out = {"headline": dict(_setting("torso", d["motors"], d["hold"], d["credit"]),
                            seeds=cfg["seeds"], test_seeds=cfg["test_seeds"], curve=True)}
    ts = cfg["timescale"]
    for h in ts["holds"]:
        if float(h) != float(d["hold"]):
            out[f"hold_{float(h):g}"] = dict(_setting("torso", d["motors"], h, d["credit"]),
                                             seeds=seeds("timescale"),
                                             test_seeds=ts["test_seeds"],
                                             curve=False)
    out["xz"] = dict(_setting("torso", "xz", d["hold"], d["credit"]), seeds=seeds("xz"),
                     test_seeds=cfg["test_seeds"], curve=True)
    other = "multi" if d["credit"] == "single" else "single"
    out["credit_" + other] = dict(_setting("torso", d["motors"], d["hold"], other),
                                  seeds=seeds("credit"),
                                  test_seeds=cfg["test_seeds"],
                                  curve=False, only=list(cfg["credit"]["controllers"]))
    out["ballscrew"] = dict(_setting("ballscrew", "-", 0.0, d["credit"]),
                            seeds=seeds("ballscrew"), test_seeds=cfg["test_seeds"],
                            curve=True)
    return out


# ---- tasks ---------------------------------------------------------------------------

def task_key(spec: Dict[str, Any]) -> str:
    """A readable, unique file name for a task: its fields and a hash of its spec."""
    blob = json.dumps(spec, sort_keys=True, separators=(",", ":")).encode()
    h = hashlib.sha1(blob).hexdigest()[:12]
    seed = f"-s{spec['seed']}" if spec["kind"] == "learn" else ""
    hold = "" if spec["hold"] is None else f"-h{spec['hold']:g}"
    cred = f"-{spec['credit']}" if spec.get("credit") else ""
    return (f"{spec['kind']}-{spec['controller']}-{spec['rig']}-{spec['motors']}{hold}{cred}"
            f"{seed}-{h}")


def _options(cfg, name: str, credit: Optional[str]) -> Dict[str, Any]:
    opt = dict(cfg.get("controller_options", {}).get(name, {}))
    if credit and name in CREDIT_LEARNERS:
        opt.update(CREDIT_OPTIONS[credit])
    return opt


def _fixed_spec(cfg, st, name, curve, extras=False) -> Dict[str, Any]:
    # One task per setting and controller: every test sequence, one controller build.
    return {"kind": "fixed", "controller": name, "rig": st["rig"], "motors": st["motors"],
            "hold": st["hold"], "credit": None, "options": _options(cfg, name, None),
            "test_seeds": [int(s) for s in st["test_seeds"]], "test_steps": int(cfg["test_steps"]),
            "curve_steps": int(cfg["curve_steps"]) if curve else 0,
            "curve_seed": int(cfg["curve_seed"]), "extras": bool(extras),
            "module": cfg["controllers_module"]}


def _learn_spec(cfg, st, name, seed, extras=False) -> Dict[str, Any]:
    credit = st["credit"] if name in CREDIT_LEARNERS else None
    return {"kind": "learn", "controller": name, "rig": st["rig"], "motors": st["motors"],
            "hold": st["hold"], "credit": credit, "options": _options(cfg, name, credit),
            "seed": int(seed), "train_steps": int(cfg["train_steps"]), "chunk": int(cfg["chunk"]),
            "curve_steps": int(cfg["curve_steps"]) if st["curve"] else 0,
            "curve_seed": int(cfg["curve_seed"]), "test_steps": int(cfg["test_steps"]),
            "test_seeds": [int(s) for s in st["test_seeds"]], "extras": bool(extras),
            "module": cfg["controllers_module"]}


def plan(cfg: Dict[str, Any], names: Sequence[str]) -> Dict[str, Dict[str, Any]]:
    """Every task of a run, per setting: {"learn": {name: [spec per training seed]},
    "fixed": {name: spec}}."""
    out: Dict[str, Any] = {}
    for sname, st in settings(cfg).items():
        learners = [n for n in names if n not in FIXED]
        fixed = [n for n in names if n in FIXED]
        curve = st["curve"]
        if "only" in st:
            # Compared with the headline: its locked baseline is the headline's task.
            learners = [n for n in learners if n in st["only"]]
            fixed, curve = [n for n in fixed if n == "locked"], True
        extras = sname in ("headline", "ballscrew", "xz")
        out[sname] = {
            "learn": {n: [_learn_spec(cfg, st, n, i, extras and i == 0)
                          for i in range(st["seeds"])] for n in learners},
            "fixed": {n: _fixed_spec(cfg, st, n, curve, extras) for n in fixed}}
    return out


def all_specs(tasks: Dict[str, Any]) -> List[Dict[str, Any]]:
    """The distinct specs of a plan: the locked baselines, then the longest (one build of
    lqr or oracle per setting), then the learning runs."""
    seen, learn, fixed = set(), [], []
    for p in tasks.values():
        for specs in p["learn"].values():
            learn += specs
        fixed += list(p["fixed"].values())
    # The locked baselines (cheap) first, so partial results already show reductions.
    locked = [s for s in fixed if s["controller"] == "locked"]
    out = []
    for s in locked + [s for s in fixed if s["controller"] != "locked"] + learn:
        k = task_key(s)
        if k not in seen:
            seen.add(k)
            out.append(s)
    return out


def make_plant(rig: str, motors: str, hold: Optional[float]):
    """A fresh plant of a setting (the plant factory handed to the controllers)."""
    from . import sim
    if rig == "torso":
        return sim.Torso(sim.torso_params(motors=motors, disturbance={"hold": float(hold)}), 0)
    if rig == "ballscrew":
        return sim.BallScrew(sim.ballscrew_params(), 0)
    raise ValueError(f"unknown rig {rig!r}")


def trace_metrics(tr: Dict[str, np.ndarray], height_x: Optional[float] = None
                  ) -> Dict[str, Dict[str, float]]:
    """Mean square, peak and mean of the four signals of a trace. With the X mass's
    height (torso), also M_z split into its inertial part m y x'' = y (F_d - F_x) and the
    rest, -m g x - h F_d (the static cancellation error)."""
    f = np.asarray(tr["hip_force"], dtype=np.float64)
    m = np.asarray(tr["hip_torque"], dtype=np.float64)
    sig = {"moment_x": m[:, 2], "moment_z": m[:, 0], "force_x": f[:, 0], "force_z": f[:, 2]}
    if height_x is not None:
        d = np.asarray(tr["disturbance"], dtype=np.float64)
        sig["inertial_x"] = height_x * (d[:, 0] - f[:, 0])
        sig["static_x"] = m[:, 2] - sig["inertial_x"]
    return {"ms": {k: float(np.mean(v * v)) for k, v in sig.items()},
            "peak": {k: float(np.max(np.abs(v))) for k, v in sig.items()},
            "mean": {k: float(np.mean(v)) for k, v in sig.items()}}


def _trace_extract(tr: Dict[str, np.ndarray]) -> Dict[str, List[float]]:
    f, m, d = (np.asarray(tr[k]) for k in ("hip_force", "hip_torque", "disturbance"))
    a = np.asarray(tr["action"]).reshape(len(f), -1)
    return {"force_x": f[:, 0].tolist(), "moment_x": m[:, 2].tolist(),
            "moment_z": m[:, 0].tolist(), "dist_x": d[:, 0].tolist(), "dist_z": d[:, 2].tolist(),
            "action": a.tolist()}


def _matched_actions(ctl, obs: np.ndarray) -> Optional[Dict[str, Any]]:
    # The actions of the rules matching one observation, if the controller is an XCSRR.
    agent = getattr(ctl, "agent", None)
    if agent is None or not callable(getattr(agent, "population", None)):
        return None
    pop = agent.population()
    x = np.clip(obs, agent.input_bounds[:, 0], agent.input_bounds[:, 1])
    ok = np.all((pop["lower"] <= x) & (x <= pop["upper"]), axis=1)
    lo, hi = agent.action_bounds[:, 0], agent.action_bounds[:, 1]
    scaled = (np.asarray(pop["action"])[ok] - lo) / (hi - lo)
    return {"obs": x.tolist(), "actions": scaled.tolist(),
            "numerosity": np.asarray(pop["numerosity"])[ok].tolist()}


def run_task(spec: Dict[str, Any]) -> Dict[str, Any]:
    """Run one task (picklable, pure: the same spec gives the same result anywhere)."""
    from .seeds import eval_seed, train_seed
    t0 = time.perf_counter()
    mod = importlib.import_module(spec["module"])
    factory = functools.partial(make_plant, spec["rig"], spec["motors"], spec["hold"])
    out: Dict[str, Any] = {"key": task_key(spec), "spec": spec}
    hx = factory().params.height_x if spec["rig"] == "torso" else None
    metrics = functools.partial(trace_metrics, height_x=hx)
    learns = spec["kind"] == "learn"
    ctl = mod.make(spec["controller"], factory, spec["seed"] if learns else 0, **spec["options"])
    if bool(getattr(ctl, "learns", learns)) != learns:
        raise ValueError(f"{spec['controller']}: learns={ctl.learns} but a {spec['kind']} task")
    test_plant = factory()
    curve: List[Dict[str, Any]] = []
    rewards: List[float] = []

    def curve_point() -> None:
        test_plant.reset(eval_seed(spec["curve_seed"]))
        tr = ctl.test(test_plant, spec["curve_steps"], seed=eval_seed(spec["curve_seed"]))
        curve.append(metrics(tr))

    if spec["curve_steps"]:
        curve_point()
    if learns:
        train_plant = factory()
        train_plant.reset(train_seed(spec["seed"]))
        done = 0
        # Online training in chunks; the training plant continues its sequence.
        while done < spec["train_steps"]:
            n = min(spec["chunk"], spec["train_steps"] - done)
            tr = ctl.train(train_plant, n)
            rewards.append(float(np.mean(tr["reward"])))
            done += n
            if spec["curve_steps"]:
                curve_point()
    final = []
    for j in spec["test_seeds"]:
        test_plant.reset(eval_seed(j))
        tr = ctl.test(test_plant, spec["test_steps"], seed=eval_seed(j))
        final.append(metrics(tr))
        if spec["extras"] and j == spec["test_seeds"][0]:
            out["trace"] = _trace_extract(tr)
            k = int(np.argmax(np.abs(np.asarray(tr["disturbance"])[:, 0])))
            m = _matched_actions(ctl, np.asarray(tr["obs"])[k])
            if m is not None:
                out["matched"] = m
    out.update(curve=curve, train_reward=rewards, test=final)
    out["seconds"] = time.perf_counter() - t0
    return out


# ---- statistics ----------------------------------------------------------------------

def ci95(values: Iterable[float]) -> Dict[str, Any]:
    """Mean and two-sided 95% confidence interval of the mean (Student t, n - 1 degrees
    of freedom). With fewer than two values the interval is the mean itself."""
    v = np.asarray(list(values), dtype=np.float64)
    n = v.size
    if n == 0:
        return {"mean": None, "ci95": [None, None], "n": 0}
    m = float(v.mean())
    if n < 2:
        return {"mean": m, "ci95": [m, m], "n": 1}
    from scipy.special import stdtrit
    half = float(stdtrit(n - 1, 0.975)) * float(v.std(ddof=1)) / math.sqrt(n)
    return {"mean": m, "ci95": [m - half, m + half], "n": int(n)}


def _reduction(ms_ctl: Sequence[float], ms_locked: Sequence[float]) -> float:
    # 1 - RMS(controlled) / RMS(locked) over equally long test sequences.
    den = math.sqrt(float(np.mean(ms_locked)))
    return 0.0 if den == 0 else 1.0 - math.sqrt(float(np.mean(ms_ctl))) / den


# ---- aggregation ---------------------------------------------------------------------

def _locked_ms(p, res, sig) -> Optional[List[float]]:
    spec = p["fixed"].get("locked")
    r = None if spec is None else res.get(task_key(spec))
    return None if r is None else [t["ms"][sig] for t in r["test"]]


def _stats_for(p, res, name, sig, what="ms") -> Optional[Dict[str, Any]]:
    # Reduction (what="ms") or peak (what="peak") of one controller in one setting.
    locked = _locked_ms(p, res, sig)
    if name in p["learn"]:
        vals = []
        for s in p["learn"][name]:
            r = res.get(task_key(s))
            if r is None:
                continue
            if what == "peak":
                vals.append(max(t["peak"][sig] for t in r["test"]))
            elif locked is not None:
                vals.append(_reduction([t["ms"][sig] for t in r["test"]], locked))
        if not vals:
            return None
        st = ci95(vals)
        st.update(per_seed=vals, over="training seeds")
        return st
    spec = p["fixed"].get(name)
    r = None if spec is None else res.get(task_key(spec))
    if r is None or (what == "ms" and locked is None):
        return None
    # Deterministic on the fixed test set: a zero-width interval (the learners' intervals
    # are over training seeds on the same set); the spread over test sequences apart.
    if what == "peak":
        vals = [t["peak"][sig] for t in r["test"]]
        m = max(vals)
    else:
        ms = [t["ms"][sig] for t in r["test"]]
        vals = [_reduction([a], [b]) for a, b in zip(ms, locked)]
        m = _reduction(ms, locked)
    spread = ci95(vals)
    return {"mean": m, "ci95": [m, m], "n": len(vals), "per_seed": vals, "over": "test seeds",
            "test_seed_mean": spread["mean"], "test_seed_ci95": spread["ci95"]}


def _table(p, res, names, sig, what="ms") -> Dict[str, Any]:
    out = {}
    for n in names:
        st = _stats_for(p, res, n, sig, what)
        if st is not None:
            out[n] = st
    return out


def _curves(cfg, p, res, names, sigs) -> Dict[str, Any]:
    steps = cfg["train_steps"]
    chunks = list(range(0, steps, cfg["chunk"]))[1:] + [steps]
    t = [0.0] + [c * cfg["dt"] for c in chunks]
    locked_spec = p["fixed"].get("locked")
    locked = None if locked_spec is None else res.get(task_key(locked_spec))
    out: Dict[str, Any] = {"t": t, "controllers": {}, "reference": {}}
    if locked is None or not locked["curve"]:
        return out
    base = locked["curve"][0]["ms"]
    for n in names:
        if n in p["learn"]:
            rows = [res.get(task_key(s)) for s in p["learn"][n]]
            rows = [r for r in rows if r is not None and r["curve"]]
            if not rows:
                continue
            c = {}
            for sig in sigs:
                red = np.array([[_reduction([pt["ms"][sig]], [base[sig]])
                                 for pt in r["curve"]] for r in rows])
                cols = [ci95(red[:, k]) for k in range(red.shape[1])]
                c[sig] = {"mean": [x["mean"] for x in cols],
                          "lo": [x["ci95"][0] for x in cols], "hi": [x["ci95"][1] for x in cols],
                          "n": len(rows)}
            out["controllers"][n] = c
        elif n in p["fixed"]:
            r = res.get(task_key(p["fixed"][n]))
            if r is not None and r["curve"]:
                out["reference"][n] = {sig: _reduction([r["curve"][0]["ms"][sig]], [base[sig]])
                                       for sig in sigs}
    return out


def _parts(p, res, names) -> Dict[str, Dict[str, float]]:
    # RMS of M_z and of its static and inertial parts, as fractions of the locked RMS.
    locked = _locked_ms(p, res, "moment_x")
    out: Dict[str, Dict[str, float]] = {}
    if locked is None:
        return out
    den = math.sqrt(float(np.mean(locked)))
    for n in names:
        specs = p["learn"].get(n) or [p["fixed"].get(n)]
        rows = [res.get(task_key(s)) for s in specs if s is not None]
        rows = [r for r in rows if r is not None and "static_x" in r["test"][0]["ms"]]
        if rows and den > 0:
            out[n] = {k: float(np.mean([math.sqrt(np.mean([t["ms"][sig] for t in r["test"]]))
                                        for r in rows])) / den
                      for k, sig in (("total", "moment_x"), ("static", "static_x"),
                                     ("inertial", "inertial_x"))}
    return out


def _ratio(a: Optional[Dict], b: Optional[Dict]) -> Optional[float]:
    if not a or not b or a["mean"] is None or not b["mean"]:
        return None
    return a["mean"] / b["mean"]


def _paired(p, res, a, b, sig) -> Optional[Dict[str, Any]]:
    # Paired difference a - b over the training seeds both finished.
    if a not in p["learn"] or b not in p["learn"]:
        return None
    locked = _locked_ms(p, res, sig)
    if locked is None:
        return None
    diffs = []
    for sa, sb in zip(p["learn"][a], p["learn"][b]):
        ra, rb = res.get(task_key(sa)), res.get(task_key(sb))
        if ra is not None and rb is not None:
            diffs.append(_reduction([t["ms"][sig] for t in ra["test"]], locked)
                         - _reduction([t["ms"][sig] for t in rb["test"]], locked))
    if not diffs:
        return None
    st = ci95(diffs)
    st["per_seed"] = diffs
    return st


def aggregate(cfg: Dict[str, Any], names: Sequence[str], tasks: Dict[str, Any],
              res: Dict[str, Dict[str, Any]]) -> Dict[str, Any]:
    """results.json from the finished tasks (missing ones are left out)."""
    names = list(names)
    hp = tasks["headline"]
    sets = settings(cfg)
    out: Dict[str, Any] = {
        "controllers": _table(hp, res, names, "moment_x"),
        "force_reduction": _table(hp, res, names, "force_x"),
        "headline": {"setting": {k: sets["headline"][k] for k in ("rig", "motors", "hold",
                                                                   "credit")},
                     "quantity": "reduction of the RMS hip tipping moment of the X force "
                                 "(M_z), 1 - RMS(controlled)/RMS(locked), on the final test",
                     "moment_z": _table(hp, res, names, "moment_z"),
                     "force_z": _table(hp, res, names, "force_z")},
    }
    out["moment_parts"] = _parts(hp, res, names)
    # Bound on any bounded-stroke controller's force reduction: 1 - |mean F| / RMS F.
    lk = res.get(task_key(hp["fixed"]["locked"])) if "locked" in hp["fixed"] else None
    if lk is not None:
        mf = float(np.mean([t["mean"]["force_x"] for t in lk["test"]]))
        rf = math.sqrt(float(np.mean([t["ms"]["force_x"] for t in lk["test"]])))
        out["headline"]["force_reduction_bound"] = 1.0 - abs(mf) / rf if rf > 0 else 0.0
    xp = tasks["xz"]
    out["xz"] = {sig: _table(xp, res, names, sig) for sig in SIGNALS}
    # Credit: the default arm is the headline, the other its own setting.
    other = next(k for k in tasks if k.startswith("credit_"))
    cp = tasks[other]
    cn = [n for n in names if n in cp["learn"]]
    out["credit"] = {"default": cfg["default"]["credit"],
                     cfg["default"]["credit"]: _table(hp, res, cn, "moment_x"),
                     other[len("credit_"):]: _table(cp, res, cn, "moment_x"),
                     "options": CREDIT_OPTIONS}
    means = {m: out["credit"][m].get("xcsrr", {}).get("mean") for m in CREDIT_OPTIONS}
    if None not in means.values():
        out["credit"]["better"] = max(means, key=lambda m: means[m])
    # Time-scale curve over the mean hold time.
    holds = [float(h) for h in cfg["timescale"]["holds"]]
    ts: Dict[str, Any] = {"holds": holds, "controllers": {}}
    for n in names:
        rows = []
        for h in holds:
            sname = "headline" if h == float(cfg["default"]["hold"]) else f"hold_{h:g}"
            rows.append(_stats_for(tasks[sname], res, n, "moment_x"))
        ts["controllers"][n] = {
            "mean": [None if r is None else r["mean"] for r in rows],
            "ci95": [[None, None] if r is None else r["ci95"] for r in rows],
            "per_seed": [[] if r is None else r["per_seed"] for r in rows]}
    out["timescale"] = ts
    bp = tasks["ballscrew"]
    out["ballscrew"] = {"controllers": _table(bp, res, names, "force_x"),
                        "peak": _table(bp, res, names, "force_x", "peak"),
                        "paper_peak": 3.0, "disturbance_max": 10.0}
    out["learning_curves"] = {"torso_x": _curves(cfg, hp, res, names, ("moment_x", "moment_z")),
                              "torso_xz": _curves(cfg, xp, res, names, ("moment_x", "moment_z")),
                              "ballscrew": _curves(cfg, bp, res, names, ("force_x",))}
    head = out["controllers"]
    out["fraction_of_lqr"] = {n: _ratio(head.get(n), head.get("lqr")) for n in head
                              if n not in FIXED}
    out["fraction_of_oracle"] = {n: _ratio(head.get(n), head.get("oracle")) for n in head
                                 if n not in FIXED}
    x, nn = head.get("xcsrr"), head.get("nn")
    diff = _paired(hp, res, "xcsrr", "nn", "moment_x")
    out["targets"] = {
        "paper_reduction": PAPER_REDUCTION, "paper_nn_reduction": PAPER_NN_REDUCTION,
        "xcsrr": None if x is None else x["mean"], "nn": None if nn is None else nn["mean"],
        "xcsrr_reaches_paper": None if x is None else bool(x["mean"] >= PAPER_REDUCTION),
        "xcsrr_ci_above_paper": None if x is None else bool(x["ci95"][0] >= PAPER_REDUCTION),
        "xcsrr_beats_nn": None if diff is None else bool(diff["mean"] > 0),
        "xcsrr_minus_nn": diff,
        "xcsrr_fraction_of_lqr": out["fraction_of_lqr"].get("xcsrr"),
        "xcsrr_fraction_of_oracle": out["fraction_of_oracle"].get("xcsrr")}
    seconds: Dict[str, List[float]] = {}
    for r in res.values():
        if r["spec"]["kind"] == "learn":
            seconds.setdefault(r["spec"]["controller"], []).append(r["seconds"])
    out["cost"] = {"seconds_per_learning_run": {k: float(np.mean(v)) for k, v in seconds.items()}}
    out["config"] = cfg
    return out


# ---- files ---------------------------------------------------------------------------

def write_json(path: str, obj: Any) -> None:
    """Write JSON atomically (a temporary file in the same folder, then a rename)."""
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=d, prefix=".tmp-", suffix=".json")
    try:
        with os.fdopen(fd, "w") as f:
            json.dump(obj, f, indent=1, allow_nan=False)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def load_cache(cache_dir: str, specs: Sequence[Dict[str, Any]]) -> Dict[str, Dict[str, Any]]:
    """The cached results of the given specs (unreadable or stale files are ignored)."""
    out = {}
    for s in specs:
        k = task_key(s)
        path = os.path.join(cache_dir, k + ".json")
        try:
            with open(path) as f:
                r = json.load(f)
        except (OSError, ValueError):
            continue
        if r.get("spec") == s:
            out[k] = r
    return out


# ---- execution -----------------------------------------------------------------------

def execute(specs: Sequence[Dict[str, Any]], on_result: Callable[[Dict[str, Any]], None],
            jobs: int = 1, scheduler: Optional[str] = None) -> None:
    """Run tasks serially, on a local process pool (jobs > 1), or on the Dask cluster
    at ``scheduler``; call ``on_result`` in this process as each one finishes."""
    if not specs:
        return
    if scheduler:
        from distributed import Client, as_completed
        with Client(scheduler) as client:
            futs = [client.submit(run_task, s, key="xcsrr-" + task_key(s), pure=False)
                    for s in specs]
            try:
                for fut in as_completed(futs):
                    on_result(fut.result())
            except BaseException:
                client.cancel(futs)
                raise
        return
    if jobs <= 1:
        for s in specs:
            on_result(run_task(s))
        return
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    # Fresh interpreters (spawn): workers inherit nothing but the environment.
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context("spawn"))
    try:
        pending = {pool.submit(run_task, s) for s in specs}
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for fut in done:
                on_result(fut.result())
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def run(cfg: Dict[str, Any], out_dir: str, jobs: int = 1, scheduler: Optional[str] = None,
        progress: bool = True, figures: bool = True,
        command: Optional[str] = None) -> Dict[str, Any]:
    """Run (or resume) the experiment into ``out_dir``; returns results.json's content.

    Finished tasks are read back from ``out_dir/cache``; results.json is rewritten after
    every task; figures and report.md are written when every task has finished.
    """
    t0 = time.perf_counter()
    names = controller_names(cfg)
    tasks = plan(cfg, names)
    specs = all_specs(tasks)
    cache_dir = os.path.join(out_dir, "cache")
    os.makedirs(cache_dir, exist_ok=True)
    res = load_cache(cache_dir, specs)
    todo = [s for s in specs if task_key(s) not in res]
    cached = len(res)
    results_path = os.path.join(out_dir, "results.json")

    def write() -> Dict[str, Any]:
        out = aggregate(cfg, names, tasks, res)
        out["run"] = {"command": command, "tasks": len(specs), "done": len(res), "cached": cached,
                      "computed": len(res) - cached, "jobs": jobs, "scheduler": scheduler,
                      "elapsed_s": time.perf_counter() - t0, "complete": len(res) == len(specs)}
        write_json(results_path, out)
        return out

    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(specs), initial=cached, desc="reproduce", unit="task",
                   file=sys.stderr, dynamic_ncols=True)

    def on_result(r: Dict[str, Any]) -> None:
        write_json(os.path.join(cache_dir, r["key"] + ".json"), r)
        res[r["key"]] = r
        write()
        if bar is not None:
            bar.set_postfix_str(r["key"].rsplit("-", 1)[0], refresh=False)
            bar.update(1)

    out = write()
    try:
        execute(todo, on_result, jobs=jobs, scheduler=scheduler)
    finally:
        if bar is not None:
            bar.close()
    out = write()
    if figures:
        from . import figures as figs
        from . import report
        paths = figs.make_all(out, res, tasks, out_dir)
        out["run"]["elapsed_s"] = time.perf_counter() - t0
        report.write_report(out, paths, out_dir)
        write_json(results_path, out)
    return out


# ---- command line --------------------------------------------------------------------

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
