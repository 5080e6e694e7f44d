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
                vals.append(reduction([t["ms"][sig] for t in r["test"]], locked))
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
        vals = [reduction([a], [b]) for a, b in zip(ms, locked)]
        m = reduction(ms, locked)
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
                red = np.array([[reduction([pt["ms"][sig]], [base[sig]])
                                 for pt in r["curve"]] for r in rows])
                cols = [ci95(red[:, k]) for k in range(red.shape[1])]
                c[sig] = {"mean": [x["mean"] for x in cols],
                          "lo": [x["ci95"][0] for x in cols], "hi": [x["ci95"][1] for x in cols],
                          "n": len(rows)}
            out["controllers"][n] = c
        elif n in p["fixed"]:
            r = res.get(task_key(p["fixed"][n]))
            if r is not None and r["curve"]:
                out["reference"][n] = {sig: reduction([r["curve"][0]["ms"][sig]], [base[sig]])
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
            diffs.append(reduction([t["ms"][sig] for t in ra["test"]], locked)
                         - reduction([t["ms"][sig] for t in rb["test"]], locked))
    if not diffs:
        return None
    return paired(diffs)


def verdict(x: Optional[Dict[str, Any]], diff: Optional[Dict[str, Any]]) -> Dict[str, Any]:
    """The verdict on the paper's claims: xcsrr's mean reduction (x: stats with mean and
    ci95) reaches PAPER_REDUCTION, its CI lies above it, and the paired xcsrr - nn mean
    (diff) is positive; None where the stats are missing."""
    return {
        "xcsrr_reaches_paper": None if x is None else bool(x["mean"] >= PAPER_REDUCTION),
        "xcsrr_ci_above_paper": None if x is None else bool(x["ci95"][0] >= PAPER_REDUCTION),
        "xcsrr_beats_nn": None if diff is None else bool(diff["mean"] > 0)}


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
                        "paper_peak": PAPER_PEAK, "disturbance_max": _rig_disturbance_max()}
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
        **verdict(x, diff),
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
