# SPDX-License-Identifier: MIT
"""results.json of ``xcsrr reproduce`` from the finished tasks: per setting and
controller the reductions with their intervals, learning curves, the time-scale curve,
the rig's peaks and the targets against the paper."""

from __future__ import annotations

import math
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from .protocol import (
    CREDIT_OPTIONS,
    FIXED,
    PAPER_NN_REDUCTION,
    PAPER_PEAK,
    PAPER_REDUCTION,
    SIGNALS,
    settings,
    task_key,
)
from .stats import ci95, paired, reduction
from .tasks import make_plant


def _rig_disturbance_max() -> float:
    # The largest disturbance force of the ball-screw rig (N), read from the plant.
    return make_plant("ballscrew", "-", None).params.disturbance.max


def _locked_ms(p, res, sig, part="test") -> Optional[List[float]]:
    spec = p["fixed"].get("locked")
    r = None if spec is None else res.get(task_key(spec))
    return None if r is None or part not in r else [t["ms"][sig] for t in r[part]]


def _stats_for(p, res, name, sig, what="ms", part="test") -> Optional[Dict[str, Any]]:
    # Reduction (what="ms") or peak (what="peak") of one controller in one setting, on
    # the test (part="test") or the validation sequences (part="valid").
    locked = _locked_ms(p, res, sig, part)
    if name in p["learn"]:
        vals = []
        for s in p["learn"][name]:
            r = res.get(task_key(s))
            if r is None or part not in r:
                continue
            if what == "peak":
                vals.append(max(t["peak"][sig] for t in r[part]))
            elif locked is not None:
                vals.append(reduction([t["ms"][sig] for t in r[part]], locked))
        if not vals:
            return None
        st = ci95(vals)
        st.update(per_seed=vals, over="training seeds")
        return st
    spec = p["fixed"].get(name)
    r = None if spec is None else res.get(task_key(spec))
    if r is None or not r.get(part) or (what == "ms" and locked is None):
        return None
    # Deterministic on the fixed test set: a zero-width interval (the learners' intervals
    # are over training seeds on the same set); the spread over test sequences apart.
    if what == "peak":
        vals = [t["peak"][sig] for t in r[part]]
        m = max(vals)
    else:
        ms = [t["ms"][sig] for t in r[part]]
        vals = [reduction([a], [b]) for a, b in zip(ms, locked)]
        m = reduction(ms, locked)
    spread = ci95(vals)
    return {"mean": m, "ci95": [m, m], "n": len(vals), "per_seed": vals, "over": "test seeds",
            "test_seed_mean": spread["mean"], "test_seed_ci95": spread["ci95"]}


def _table(p, res, names, sig, what="ms", part="test") -> Dict[str, Any]:
    out = {}
    for n in names:
        st = _stats_for(p, res, n, sig, what, part)
        if st is not None:
            out[n] = st
    return out


def _curves(cfg, p, res, names, sigs) -> Dict[str, Any]:
    steps, every = cfg["train_steps"], int(cfg.get("curve_every", 1))
    # The test before training, after every `every` chunks and at the end.
    chunks = [c for i, c in enumerate(range(0, steps, cfg["chunk"])) if i and i % every == 0]
    chunks = [c for c in chunks if c < steps] + [steps]
    t = [0.0] + [c * cfg["dt"] for c in chunks]
    out: Dict[str, Any] = {"t": t, "controllers": {}, "reference": {}}
    # Every point is the test of the final table (its sequences pooled), against the
    # locked test: the last point is the table's value.
    base = {}
    for sig in sigs:
        lk = _locked_ms(p, res, sig)
        if lk is None:
            return out
        base[sig] = float(np.mean(lk))
    for n in names:
        if n in p["learn"]:
            rows = [res.get(task_key(s)) for s in p["learn"][n]]
            rows = [r for r in rows if r is not None and r["curve"]]
            if not rows:
                continue
            c = {}
            for sig in sigs:
                red = np.array([[reduction([pt["ms"][sig]], [base[sig]])
                                 for pt in r["curve"]] for r in rows])
                cols = [ci95(red[:, k]) for k in range(red.shape[1])]
                c[sig] = {"mean": [x["mean"] for x in cols],
                          "lo": [x["ci95"][0] for x in cols], "hi": [x["ci95"][1] for x in cols],
                          "n": len(rows)}
            out["controllers"][n] = c
        elif n in p["fixed"]:
            r = res.get(task_key(p["fixed"][n]))
            if r is not None:
                out["reference"][n] = {sig: reduction([t["ms"][sig] for t in r["test"]],
                                                      _locked_ms(p, res, sig))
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


def _per_sequence(p, res, name, sig, locked) -> Optional[List[float]]:
    # Reduction per test sequence (learners: mean over the finished training seeds).
    specs = p["learn"].get(name) or ([p["fixed"][name]] if name in p["fixed"] else [])
    rows = [res.get(task_key(s)) for s in specs]
    rows = [r for r in rows if r is not None]
    if not rows:
        return None
    per = np.array([[reduction([t["ms"][sig]], [lk]) for t, lk in zip(r["test"], locked)]
                    for r in rows])
    return [float(v) for v in per.mean(0)]


def compare(p, res, a, b, sig="moment_x") -> Optional[Dict[str, Any]]:
    """The paired difference of the reductions a - b with its 95% interval and verdict.
    Two learners: paired over the training seeds both finished (seed i of each trained
    on the same sequence, tested on the same set); otherwise paired over the test
    sequences (learners: their mean over training seeds on each sequence)."""
    locked = _locked_ms(p, res, sig)
    if locked is None or not all(n in p["learn"] or n in p["fixed"] for n in (a, b)):
        return None
    if a in p["learn"] and b in p["learn"]:
        diffs = []
        for sa, sb in zip(p["learn"][a], p["learn"][b]):
            ra, rb = res.get(task_key(sa)), res.get(task_key(sb))
            if ra is not None and rb is not None:
                diffs.append(reduction([t["ms"][sig] for t in ra["test"]], locked)
                             - reduction([t["ms"][sig] for t in rb["test"]], locked))
        over = "training seeds"
    else:
        va, vb = _per_sequence(p, res, a, sig, locked), _per_sequence(p, res, b, sig, locked)
        if va is None or vb is None:
            return None
        diffs = [x - y for x, y in zip(va, vb)]
        over = "test sequences"
    if not diffs:
        return None
    out = paired(diffs)
    out.update(a=a, b=b, over=over, verdict=verdict(out))
    return out


def verdict(d: Optional[Dict[str, Any]]) -> Optional[str]:
    """"better" (the paired 95% interval of a - b above 0), "worse" (below 0), "tie"
    (it includes 0), or None (no difference, or n = 1: no interval)."""
    if not d or d.get("n", 0) < 2 or d["ci95"][0] is None:
        return None
    lo, hi = d["ci95"]
    return "better" if lo > 0 else "worse" if hi < 0 else "tie"


def _cpu(tasks, res, names) -> Dict[str, Dict[str, float]]:
    # Process seconds per run of each controller in the headline setting (learners:
    # mean over training seeds): build and training, final test, curve tests, validation.
    hp = tasks["headline"]
    out: Dict[str, Dict[str, float]] = {}
    for n in names:
        specs = hp["learn"].get(n) or ([hp["fixed"][n]] if n in hp["fixed"] else [])
        rows = [res.get(task_key(s)) for s in specs]
        rows = [r["cpu"] for r in rows if r is not None and "cpu" in r]
        if rows:
            out[n] = {k: float(np.mean([c[k] for c in rows])) for k in rows[0]}
            out[n]["runs"] = len(rows)
    return out


def paper_claims(x: Optional[Dict[str, Any]], diff: Optional[Dict[str, Any]]
                 ) -> Dict[str, Any]:
    """The verdict on the paper's claims: xcsrr's mean reduction (x: stats with mean, ci95
    and n) reaches PAPER_REDUCTION; its CI lies above it (None with n < 2: no interval);
    xcsrr beats nn by the paired interval of xcsrr - nn (diff; None without one)."""
    interval = x is not None and x.get("n", 0) >= 2
    return {
        "xcsrr_reaches_paper": None if x is None else bool(x["mean"] >= PAPER_REDUCTION),
        "xcsrr_ci_above_paper": bool(x["ci95"][0] >= PAPER_REDUCTION) if interval else None,
        "xcsrr_beats_nn": None if verdict(diff) is None else verdict(diff) == "better"}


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
    # The better mode for xcsrr by the paired interval over the training seeds (the two
    # arms share seeds and test sequences); "tie" when it includes 0.
    seeds = {m: out["credit"][m].get("xcsrr", {}).get("per_seed") for m in CREDIT_OPTIONS}
    if all(seeds.values()) and len(seeds["multi"]) == len(seeds["single"]):
        d = paired([x - y for x, y in zip(seeds["multi"], seeds["single"])])
        v = verdict(d)
        if v is not None:
            out["credit"]["multi_minus_single"] = d
            out["credit"]["better"] = {"better": "multi", "worse": "single"}.get(v, "tie")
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
                        "paper_peak": PAPER_PEAK, "disturbance_max": _rig_disturbance_max()}
    out["learning_curves"] = {"torso_x": _curves(cfg, hp, res, names, ("moment_x", "moment_z")),
                              "torso_xz": _curves(cfg, xp, res, names, ("moment_x", "moment_z")),
                              "ballscrew": _curves(cfg, bp, res, names, ("force_x",))}
    head = out["controllers"]
    out["fraction_of_lqr"] = {n: _ratio(head.get(n), head.get("lqr")) for n in head
                              if n not in FIXED}
    out["fraction_of_oracle"] = {n: _ratio(head.get(n), head.get("oracle")) for n in head
                                 if n not in FIXED}
    out["fraction_of_constant"] = {n: _ratio(head.get(n), head.get("constant")) for n in head
                                   if n not in FIXED}
    out["validation"] = {"controllers": _table(hp, res, names, "moment_x", part="valid"),
                         "sequences": len(cfg["valid_seeds"]),
                         "steps": int(cfg["valid_steps"])}
    x, nn = head.get("xcsrr"), head.get("nn")
    diff = compare(hp, res, "xcsrr", "nn")
    dc = compare(hp, res, "xcsrr", "constant")
    out["targets"] = {
        "paper_reduction": PAPER_REDUCTION, "paper_nn_reduction": PAPER_NN_REDUCTION,
        "xcsrr": None if x is None else x["mean"], "nn": None if nn is None else nn["mean"],
        "constant": None if head.get("constant") is None else head["constant"]["mean"],
        **paper_claims(x, diff),
        "xcsrr_minus_nn": diff,
        "xcsrr_beats_constant": None if verdict(dc) is None else verdict(dc) == "better",
        "xcsrr_minus_constant": dc,
        "nn_minus_constant": compare(hp, res, "nn", "constant"),
        "xcsrr_fraction_of_lqr": out["fraction_of_lqr"].get("xcsrr"),
        "xcsrr_fraction_of_constant": out["fraction_of_constant"].get("xcsrr"),
        "xcsrr_fraction_of_oracle": out["fraction_of_oracle"].get("xcsrr")}
    seconds: Dict[str, List[float]] = {}
    for r in res.values():
        if r["spec"]["kind"] == "learn":
            seconds.setdefault(r["spec"]["controller"], []).append(r["seconds"])
    out["cost"] = {"seconds_per_learning_run": {k: float(np.mean(v)) for k, v in seconds.items()},
                   "cpu_seconds": _cpu(tasks, res, names)}
    out["command_path"] = _command_path(cfg, names)
    out["config"] = cfg
    return out


def _command_path(cfg: Dict[str, Any], names: Sequence[str]) -> Dict[str, Any]:
    # The torso's command paths: each learner's decision period and lag (chosen by one
    # validation procedure, docs/controllers.md), the constant's and feedforward's.
    from ..controllers.classifier import DEFAULTS, FORMULATION
    from ..controllers.nn import TORSO_PATH
    from ..controllers.sb3 import DEFAULTS as SB3
    from ..controllers.yardstick import DECISION
    opts = cfg.get("controller_options", {})
    paper = (DEFAULTS["decision"], DEFAULTS["smooth"])
    base = {"xcsrr_table1": paper, "nn": (TORSO_PATH["decision"], TORSO_PATH["smooth"]),
            "constant": (1, DEFAULTS["smooth"]), "sac": (SB3["decision"], SB3["lag"]),
            "ppo": (SB3["decision"], SB3["lag"])}
    for name in ("xcsrr", "xcsrr_adaptive", "xcsr"):
        base[name] = (FORMULATION["decision"], FORMULATION["smooth"])
    decision, smooth = {}, {}
    for name in names:
        if name not in base:
            continue
        o = opts.get(name, {})
        decision[name] = int(o.get("decision", base[name][0]))
        smooth[name] = float(o.get("lag" if name in ("sac", "ppo") else "smooth", base[name][1]))
    if "feedforward" in names:
        decision["feedforward"] = int(opts.get("feedforward", {}).get("decision", DECISION))
    return {"decision": decision, "smooth": smooth}
