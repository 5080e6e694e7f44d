# SPDX-License-Identifier: MIT
"""``report.md`` of ``xcsrr reproduce``: the results tables, the targets stated with
their numbers, and the figures."""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional

from .._atomic import atomic_write
from .protocol import (
    BOOTSTRAP_RESAMPLES,
    PAPER_NN_REDUCTION,
    PAPER_PEAK,
    PAPER_REDUCTION,
    SNAPSHOT_ARROW_SCALE,
    SNAPSHOT_SUPERSAMPLE,
    percent,
)


def _lags(out: Dict[str, Any]) -> str:
    path = out.get("command_path", {})
    smooth, decision = path.get("smooth", {}), path.get("decision", {})
    if not isinstance(smooth, dict):  # results of older versions: one shared lag
        return f"{smooth:g}" if isinstance(smooth, (int, float)) else "?"
    if not isinstance(decision, dict):  # one shared decision period
        decision = {k: decision for k in smooth}
    return "; ".join(f"{k} {decision.get(k, '?')} / {v:g}" for k, v in smooth.items()) or "?"


def _ff_decision(out: Dict[str, Any]) -> Any:
    d = out.get("command_path", {}).get("decision", {})
    return d.get("feedforward", "?") if isinstance(d, dict) else d


def _f(v: Optional[float], pct: bool = True) -> str:
    if v is None or pct:
        return percent(v)
    s = f"{v:.2f}"
    return s[1:] if s == "-0.00" else s


def _st(st: Optional[Dict[str, Any]], pct: bool = True) -> str:
    # The value and, when there is one, its 95% interval in brackets.
    if not st or st.get("mean") is None:
        return "-"
    lo, hi = st.get("ci95") or [None, None]
    if lo is None or lo == hi:
        return _f(st["mean"], pct)
    return f"{_f(st['mean'], pct)} [{_g(lo, pct)}, {_g(hi, pct)}]"


def _g(v: float, pct: bool = True) -> str:
    # An interval's end: the number alone (percent points or the value).
    return _f(v, pct).rstrip("%")


def _spread(st: Optional[Dict[str, Any]]) -> str:
    # The spread over sequences: the per-sequence reductions' range and standard deviation.
    v = (st or {}).get("per_sequence") or []
    if len(v) < 2:
        return "-"
    import statistics
    return f"{_g(min(v))} to {_f(max(v))} (sd {100 * statistics.stdev(v):.1f})"


def _n(st: Optional[Dict[str, Any]]) -> str:
    if not st:
        return "-"
    q = st.get("sequences")
    return f"{st['n']} x {q}" if q else str(st["n"])


def _table(header: List[str], rows: List[List[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def _img(paths: Dict[str, str], key: str, alt: str,
         captions: Optional[Dict[str, str]] = None) -> str:
    # The figure and, below it, its numbered caption.
    if key not in paths:
        return ""
    cap = (captions or {}).get(key)
    if not cap:
        return f"![{alt}]({paths[key]})"
    return f"![{alt}]({paths[key]})\n\n*{alt[0].upper() + alt[1:]}.* {cap}"


def _learner_seeds(curves: Dict[str, Any]) -> str:
    ns = sorted({c["n"] for cc in curves.get("controllers", {}).values() for c in cc.values()})
    return "/".join(str(n) for n in ns) or "?"


def _rig_captions(out: Dict[str, Any], curve: str) -> Dict[str, str]:
    """The captions of the rig's figures (Fig. 6 and its learning curve)."""
    lc = out["learning_curves"]
    b = out.get("ballscrew", {})
    peaks = b.get("peak", {})
    traced = [n for n in ("locked", "xcsrr_model", "feedforward", "oracle", "lqr")
              if n in (out.get("figure_inputs", {}).get("rig_traces") or {})]
    parts = []
    for n in traced:
        pk = peaks.get(n)
        if pk and pk.get("mean") is not None:
            seeds = (f" (mean over {pk['n']} training seeds)"
                     if pk.get("over") == "training seeds" else "")
            parts.append(f"{n} {_f(pk['mean'], pct=False)} N{seeds}")
    c = {}
    c["fig6_ballscrew"] = ("Fig. 6 analogue: the total force on the rig's sensor on test "
                           "sequence 1, (a) locked against xcsrr_model (training seed 0), "
                           "(b) the 2 s around its largest disturbance, every traced "
                           "controller; dotted: the paper's largest peak, "
                           f"{b.get('paper_peak', PAPER_PEAK):g} N."
                           + (" The largest peaks over all the test sequences are the "
                              "table's, not this sequence's: " + "; ".join(parts) + "."
                              if parts else ""))
    rc = lc.get("ballscrew", {})
    flat = [n for n in ("nn", "constant")
            if n in rc.get("controllers", {}) or n in rc.get("reference", {})]
    flat = [n for n in flat if abs(_final(rc, n)) < 0.005]
    note = ""
    if flat:
        note += (f" {_names(flat)} stay at 0%, on the locked line: on zero-impulse cycles "
                 "the best constant force is none, and the trained network's command stays "
                 "about zero (docs/studies/controllers.md, \"nn on the rig\").") \
            if set(flat) == {"nn", "constant"} \
            else f" {_names(flat)} stay at 0%, on the locked line."
    orc = rc.get("reference", {}).get("oracle", {}).get("force_x")
    above = [n for n in rc.get("controllers", {}) if orc is not None and _final(rc, n) > orc]
    if above:
        note += (" The oracle lies below the learners on the force-mode driver: its "
                 "identified linear model has no Coulomb friction, which the driver "
                 "compensates (docs/controllers.md, oracle).")
    c["fig6_ballscrew_learning"] = ("The ball-screw rig under Fig. 5's protocol: the F_x "
                                    "reduction " + curve.format(seeds=_learner_seeds(rc))
                                    + note)
    return c


def captions(out: Dict[str, Any]) -> Dict[str, str]:
    """The caption of every figure (``figures.FILES``' keys), its numbers from ``out``
    as the tables print them."""
    cfg = out["config"]
    lc = out["learning_curves"]
    nseq = lc["torso_x"].get("sequences", "?")
    curve = (f"against training time on the first {nseq} test sequences (learning off; the "
             "last point is the final test on them, not the headline's "
             f"{len(cfg['test_seeds'])} sequences); one row of panels per information "
             "class, each row with its own y range and the oracle (given the future, "
             "dotted) in every row for scale; learners: mean over their {seeds} training "
             "seeds and its 95% t band, cut at the panel's edge where wider; dashed: the "
             "fixed controllers on the same sequences; locked is 0 by definition.")
    start = ("At t = 0 (no rules yet) the model-given classifier controllers command the "
             "centre of their action box, the cancelling box, whose centre is close to the "
             "best constant command: they start near the constant's level; the reward-only "
             "learners command 0 (the centre of the full range) and start at 0%.")
    c = {}
    c["bars"] = ("Every controller's reduction on the torso's final test (the headline "
                 "table: a tick label carries its M_z column), mean and 95% interval "
                 "(two-level bootstrap for the learners, over test sequences for the "
                 "rest), grouped by information class; locked is the zero line (0 by "
                 f"definition). Dotted and dash-dotted: the paper's {PAPER_REDUCTION:.0%} "
                 f"for its xcsrr and {PAPER_NN_REDUCTION:.0%} for its neural network.")
    c["fig5_torso_x"] = ("Fig. 5 analogue, the torso with the X motor (the paper's "
                         "setting): the M_z reduction "
                         + curve.format(seeds=_learner_seeds(lc["torso_x"])) + " " + start)
    c["fig5_torso_xz"] = ("The torso with the X and Z motors: the M_z (X motor) and M_x "
                          "(Z motor) reductions "
                          + curve.format(seeds=_learner_seeds(lc["torso_xz"]))
                          + " The panels of a row share their y range.")
    c["timescale"] = ("The torso's M_z reduction at each mean hold time of the disturbance "
                      "steps (the time-scale table), mean and 95% interval; at each hold "
                      "the series stand side by side so that every one shows; one panel "
                      "per information class, each with its own y range, the oracle in "
                      "both.")
    c.update(_rig_captions(out, curve))
    c["fig1_dendrogram"] = ("Fig. 1 analogue: agglomerative clustering (median linkage) "
                            "of Table 3's ten actions; a label is the classifier's number "
                            "and its action, the height of a join the merge distance.")
    c["fig2_threshold"] = ("Fig. 2 analogue: the number of action sets (top) and their "
                           "weighted within-set RMS spread (bottom) against the clustering "
                           "threshold, for Table 3's actions scaled to [0, 1] and for one "
                           "match set of a trained xcsrr_model (at the largest disturbance "
                           "of test sequence 1); dotted: the default threshold.")
    c["fig4_disturbances"] = ("Fig. 4 analogue: the disturbances of training sequence 0, "
                              "(a) the torso's steps along X and Z (0-10 N, mean hold "
                              f"{cfg['default']['hold']:g} s, through a 50 ms lag), (b) the "
                              "rig's zero-impulse cycles (1.5-3 Hz, up to 10 N either way).")
    c["snapshot"] = (f"The torso (OSMesa, drawn {SNAPSHOT_SUPERSAMPLE} times larger and "
                     "averaged down) at the largest X disturbance of test sequence 1, "
                     "xcsrr_model's test actions (training seed 0) replayed up to it; the "
                     "arrow is the "
                     "disturbance on its line of action through the shoulder, "
                     f"{SNAPSHOT_ARROW_SCALE:g} m per N, drawn clear of the shoulder bar.")
    return c


def _final(curves: Dict[str, Any], name: str) -> float:
    # A controller's last learning-curve value (a fixed one's reference), first signal.
    cc = curves.get("controllers", {}).get(name)
    if cc:
        return float(next(iter(cc.values()))["mean"][-1])
    ref = curves.get("reference", {}).get(name) or {0: 0.0}
    return float(next(iter(ref.values())))


def _diff_text(d: Optional[Dict[str, Any]]) -> str:
    # A paired difference: its mean and interval, or that it has none.
    if d is None:
        return "-"
    if d.get("n", 0) < 2 or d["ci95"][0] is None:
        return f"{_f(d['mean'])} (no interval)"
    lo, hi = d["ci95"]
    sign = "+" if d["mean"] > 0 else ""
    return f"{sign}{_f(d['mean'])} [{_g(lo)}, {_g(hi)}]"


def _names(names: List[str]) -> str:
    names = list(names)
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def class_sentence(block: Dict[str, Any], head: Dict[str, Any]) -> str:
    """One sentence on an information class of results.json's ``classes``: the best of
    the class and, by the paired 95% interval over seed x sequence pairs, whom it beats
    and from whom it is not told apart."""
    label = block["label"][0].upper() + block["label"][1:]
    best = block.get("best")
    if best is None:
        return f"**{label}**: {_names(block['members'])} only (the baseline)."
    txt = f"**{label}**: the best is {best}, {_st(head[best])}"
    vs = block.get("versus") or {}
    if not vs:
        return txt + ", alone in its class."
    groups: Dict[Optional[str], List[str]] = {}
    for n, d in vs.items():
        groups.setdefault(None if d is None else d.get("verdict"), []).append(
            f"{n} ({_diff_text(d)})")
    parts = []
    if groups.get("better"):
        parts.append(f"it beats {_names(groups['better'])}")
    if groups.get("tie"):
        parts.append(f"it is not told apart from {_names(groups['tie'])}")
    if groups.get(None):
        parts.append(f"there is no verdict against {_names(groups[None])}")
    if groups.get("worse"):  # the best by mean below another by the interval: impossible
        parts.append(f"it is below {_names(groups['worse'])}")
    return txt + "; paired over seed x sequence pairs, " + "; ".join(parts) + "."


def class_sentences(out: Dict[str, Any]) -> List[str]:
    """The per-class verdicts of a results.json, one sentence per information class."""
    head = out["controllers"]
    return [class_sentence(b, head) for b in (out.get("classes") or {}).values()]


def _class_rows(out: Dict[str, Any]) -> List[tuple]:
    # (class label, controller) in table order: class by class, best first; then any
    # controller of no class.
    rows, seen = [], set()
    for b in (out.get("classes") or {}).values():
        for n in b["members"]:
            rows.append((b["label"], n))
            seen.add(n)
    rows += [("-", n) for n in out["controllers"] if n not in seen]
    return rows


def headline_table(out: Dict[str, Any], extra: bool = True) -> str:
    """The headline table grouped by information class: the tipping-moment reduction on
    the test with its two-level bootstrap interval, the spread over test sequences, the
    reduction on validation, and (``extra``) the other axes, the fractions and costs."""
    head, valid = out["controllers"], out.get("validation", {}).get("controllers", {})
    cpu = out.get("cost", {}).get("cpu_seconds", {})
    force, hz = out.get("force_reduction", {}), out.get("headline", {})
    rows = []
    for label, n in _class_rows(out):
        c = cpu.get(n)
        row = [label, n, _st(head[n]), _spread(head[n]), _st(valid.get(n))]
        if extra:
            row += [_st(force.get(n)), _st(hz.get("moment_z", {}).get(n)), _n(head[n]),
                    _f(out.get("fraction_of_oracle", {}).get(n))]
        row.append("-" if c is None else f"{c['train']:.1f} / {c['test']:.1f}")
        rows.append(row)
    header = ["information", "controller", "M_z reduction, test [95% CI]",
              "per test sequence", "validation"]
    if extra:
        header += ["force F_x", "moment M_x (Z)", "seeds x sequences", "of oracle"]
    return _table(header + ["CPU s (train / test)"], rows)


def rig_table(out: Dict[str, Any]) -> str:
    """The ball-screw rig's table: force reduction with its interval and the peak."""
    b = out["ballscrew"]
    return _table(["controller", "force reduction, test [95% CI]", "per test sequence",
                   "peak force (learners: mean over seeds)"],
                  [[n, _st(b["controllers"].get(n)), _spread(b["controllers"].get(n)),
                    _f((b["peak"].get(n) or {}).get("mean"), pct=False) + " N"]
                   for n in b["controllers"]])


def _verdict(out: Dict[str, Any]) -> List[str]:
    t = out["targets"]
    head = out["controllers"]
    lead = t.get("learner", "xcsrr_model")
    x = head.get(lead)
    if x is None:
        return [f"{lead} has no finished seed yet."]
    reach = "reaches" if t["xcsrr_reaches_paper"] else "does not reach"
    above = {True: "its interval lies above it", False: "its interval does not lie above it",
             None: "no interval"}[t.get("xcsrr_ci_above_paper")]
    labels = {"reward": "reward only", "model": "given the plant's model",
              "future": "given the future"}
    cls = labels.get(t.get("learner_information"), "class unknown")
    member = {n: k for k, b in (out.get("classes") or {}).items() for n in b.get("members", [])}
    lines = [f"- **{lead} ({cls}) {reach} the paper's {PAPER_REDUCTION:.0%}** by its mean: "
             f"{_st(x)} over training seeds and test sequences ({above})."]
    for other, key in (("nn", "xcsrr_minus_nn"), ("constant", "xcsrr_minus_constant")):
        d = t.get(key)
        v = None if d is None else d.get("verdict")
        if v is not None:
            word = {"better": "above", "worse": "below", "tie": "not told apart from"}[v]
            ocls = labels.get(member.get(other), "class unknown")
            note = "the same class" if ocls == cls else f"{ocls}: across classes"
            lines.append(f"- {lead} is {word} {other} ({note}): {lead} - {other} "
                         f"{_diff_text(d)}, paired over seed x sequence pairs.")
    t1 = head.get("xcsrr_table1")
    if t1 is not None:
        lines.append(f"- The paper's configuration and formulation (xcsrr_table1, reward "
                     f"only) reaches {_st(t1)}; the paper quotes {PAPER_NN_REDUCTION:.0%} "
                     "for its neural network.")
    return lines


def _stall_force() -> float:
    from ..sim import ballscrew_stall_force
    return ballscrew_stall_force()


def _intro(out: Dict[str, Any]) -> List[str]:
    """The title, the run's command and size, and the headline's protocol."""
    cfg = out["config"]
    run = out.get("run", {})
    d = cfg["default"]
    s: List[str] = ["# xcsrr reproduce: the paper's experiment", ""]
    cmd = run.get("command") or f"xcsrr reproduce{' --quick' if cfg.get('quick') else ''}"
    s.append(f"Command: `{cmd}`; "
             f"{run.get('done', '?')}/{run.get('tasks', '?')} tasks "
             f"({run.get('cached', 0)} from the cache), {run.get('elapsed_s', 0):.0f} s wall time "
             f"with {run.get('jobs', 1)} local workers"
             + (f" on the Dask cluster {run['scheduler']}" if run.get("scheduler") else "")
             + ("." if run.get("complete") else ". **The run is incomplete.**"))
    if cfg.get("quick"):
        s.append("")
        s.append("**This is a `--quick` smoke run** (short training and tests, few seeds): its "
                 "numbers say nothing about the paper's claims.")
    s += ["", "## Headline", "",
          (f"Torso, {'X motor only (the paper)' if d['motors'] == 'x' else 'X and Z motors'}, "
            f"disturbance steps of mean hold {d['hold']:g} s, {d['credit']}-step credit; "
           f"{cfg['train_steps'] * cfg['dt']:g} s of online training, then the final test on "
           f"{len(cfg['test_seeds'])} held-out sequences of {cfg['test_steps'] * cfg['dt']:g} s."
           " Reduction = 1 - RMS(controlled) / RMS(locked), pooled over the sequences; a "
           "learner's value is the mean over its training seeds. *[95% CI]*: a two-level "
           "bootstrap (training seeds and test sequences resampled with replacement, "
           f"{BOOTSTRAP_RESAMPLES} draws; sequences only for the controllers that do not "
           "learn). *Per test sequence*: the range and standard deviation of the "
           "per-sequence reductions (learners: mean over seeds). *Validation*: the same "
           f"reduction on {out.get('validation', {}).get('sequences', '?')} validation "
           "sequences (neither training, selection nor test: reported, never chosen on). "
           "*Information*: what a controller is given (docs/controllers.md): the observation "
           "and the measured reward only; the plant's model (its equations or parameters: the "
           "model-based disturbance estimate, the cancelling command, the model-computed "
           "credit); or the disturbance to come. Verdicts compare within a class. "
           "*Command path* (torso): each controller takes a "
           "new target every *d* steps and passes it through a first-order lag of *s* steps, "
           f"*d* / *s*: {_lags(out)}; each chosen on selection sequences "
           "(docs/controllers.md; xcsrr_table1 keeps the paper's, sac's and ppo's the "
           "paper's), the constant's its best lag, feedforward's fitted on training "
           "sequences, feedforward_ls's chosen on selection sequences; feedforward decides "
           f"every {_ff_decision(out)} step(s). "
           "*CPU s*: process seconds per run, build and training / final test (learners: "
           "mean over training seeds)."), ""]
    return s


def _headline(out: Dict[str, Any], paths: Dict[str, str], cap: Dict[str, str]) -> List[str]:
    """The headline table, the classes, the verdict and the moment parts."""
    head = out["controllers"]
    hz = out["headline"]
    s: List[str] = []
    s.append(headline_table(out))
    s += ["", "### Per information class", ""] + [f"- {x}" for x in class_sentences(out)]
    sb3 = [n for n in ("sac", "ppo") if n not in head]
    if sb3:
        s += ["", f"Not run: {', '.join(sb3)} (Stable-Baselines3 through the paper's command "
              "path; they need the optional extra, `pip install 'xcsrr[sac]'`, and "
              "`--sac`)."]
    s += ["", "### Against the paper", ""] + _verdict(out)
    parts = out.get("moment_parts", {})
    if parts:
        s += ["", "### Where the remaining moment comes from", "",
              ("M_z = -m g x - h F_d + m y x'': the *static* part (-m g x - h F_d: the mass is "
               "not where it would cancel the disturbance's moment) and the *inertial* part "
               "(m y x'' = y (F_d - F_x), from the sensor: the mass accelerates). RMS as a "
               "fraction of the locked RMS (learners: mean over training seeds)."), "",
              _table(["controller", "RMS M_z", "static part", "inertial part"],
                     [[n, _f(v["total"], False), _f(v["static"], False),
                       _f(v["inertial"], False)] for n, v in parts.items()])]
    bound = hz.get("force_reduction_bound")
    bound_txt = "" if bound is None else (
        f" (on these test sequences at most {_f(bound)}: 1 - |mean F_x| / RMS F_x)")
    s += ["", ("The horizontal force cannot be reduced much by a mass with a finite stroke: "
               "over a long record the mean force stays (docs/physics.md, analysis 1)"
               f"{bound_txt}, so the paper's {PAPER_REDUCTION:.0%} can only be a moment. "
               "With the X motor alone "
               "the Z force's moment M_x is out of reach (analysis 4): its reduction is 0 by "
               "physics."), "",
          _img(paths, "bars", "bar chart", cap), ""]
    return s


def _curves(out: Dict[str, Any], paths: Dict[str, str], cap: Dict[str, str]) -> List[str]:
    """The learning curves (Fig. 5)."""
    cfg = out["config"]
    s: List[str] = []
    s += ["## Learning curves (Fig. 5)", "",
          (f"The test on the first {out['learning_curves']['torso_x'].get('sequences', '?')} "
           f"test sequences ({cfg['test_steps'] * cfg['dt']:g} s each, pooled) with learning "
           "off before training "
           f"and after every {cfg.get('curve_every', 1) * cfg['chunk'] // cfg['epoch']} epochs "
           f"({cfg.get('curve_every', 1) * cfg['chunk'] * cfg['dt']:g} s) of training: the last "
           "point is the final test on those sequences; bands: "
           "95% t interval over training seeds; dashed: non-learning controllers on the same "
           "sequences."),
          "",
          _img(paths, "fig5_torso_x", "learning curves, X motor", cap), "",
          _img(paths, "fig5_torso_xz", "learning curves, X and Z motors", cap), ""]
    return s


def _both_motors(out: Dict[str, Any]) -> List[str]:
    """Both motor configurations."""
    s: List[str] = []
    xz = out["xz"]
    s += ["## Both motor configurations", "",
          "X and Z motors (the two-axis torso), same protocol; per axis.", ""]
    rows = [[n, _st(xz["moment_x"].get(n)), _st(xz["moment_z"].get(n)),
             _st(xz["force_x"].get(n)), _st(xz["force_z"].get(n)), _n(xz["moment_x"].get(n))]
            for n in xz["moment_x"]]
    s += [_table(["controller", "M_z (X)", "M_x (Z)", "F_x", "F_z", "seeds x sequences"],
                 rows), ""]
    return s


def _credit(out: Dict[str, Any]) -> List[str]:
    """Single- against multi-step credit."""
    s: List[str] = []
    cr = out["credit"]
    modes = [m for m in ("single", "multi") if m in cr]
    s += ["## Credit assignment", "",
          (f"Single-step (`{cr['options']['single']}`) versus multi-step "
           f"(`{cr['options']['multi']}`, within the controllers' episodes); the default is "
           f"**{cr['default']}**-step. Tipping-moment reduction:"), ""]
    cn = sorted({n for m in modes for n in cr[m]})
    s += [_table(["controller"] + [f"{m}-step" for m in modes],
                 [[n] + [_st(cr[m].get(n)) for m in modes] for n in cn]), ""]
    if cr.get("better") == "tie":
        lo, hi = cr["multi_minus_single"]["ci95"]
        s += [f"The two modes are not told apart for {cr['multi_minus_single']['controller']} "
              "(multi - single paired over seed x sequence pairs: "
              f"{_f(cr['multi_minus_single']['mean'])} "
              f"[{_f(lo)}, {_f(hi)}]); the default stays {cr['default']}-step.", ""]
    elif "better" in cr:
        agree = "the default" if cr["better"] == cr["default"] else "not the default"
        s += [f"On the test sequences {cr['better']}-step credit is ahead for "
              f"{cr['multi_minus_single']['controller']} by a paired 95% interval ({agree}).",
              ""]
    s += ["The default was chosen on selection sequences (docs/studies/controllers.md); "
          "this comparison on the test sequences is reported, never chosen on.", ""]
    return s


def _timescale(out: Dict[str, Any], paths: Dict[str, str], cap: Dict[str, str]) -> List[str]:
    """The time-scale curve."""
    cfg = out["config"]
    s: List[str] = []
    ts = out["timescale"]
    s += ["## Time scale of the disturbances", "",
          ("Tipping-moment reduction against the mean hold time of the disturbance steps "
           "(the headline at the default hold; elsewhere "
           f"{cfg['timescale']['seeds'] or cfg['seeds']} training seeds; at every hold the "
           f"same {len(cfg['test_seeds'])} test sequences)."), ""]
    rows = []
    for n, c in ts["controllers"].items():
        rows.append([n] + [_st({"mean": m, "ci95": ci}) for m, ci in zip(c["mean"], c["ci95"])])
    s += [_table(["controller"] + [f"hold {h:g} s" for h in ts["holds"]], rows), "",
          _img(paths, "timescale", "time-scale curve", cap), ""]
    return s


def _rig(out: Dict[str, Any], paths: Dict[str, str], cap: Dict[str, str]) -> List[str]:
    """The ball-screw rig (Fig. 6)."""
    s: List[str] = []
    b = out["ballscrew"]
    s += ["## Ball-screw rig (Fig. 6)", "",
          ("Total sensor force under zero-impulse disturbance cycles of up to "
           f"{b['disturbance_max']:g} N; the paper reports a peak never above "
           f"{b['paper_peak']:g} N. RMS reduction (intervals as in the headline) and the "
           "largest peak over the test sequences (learners: mean and t interval over "
           "training seeds). *Command paths*: xcsrr_model, "
           "xcsrr_model_adaptive, xcsr, feedforward and feedforward_ls decide every step on "
           "the rig's estimate of "
           "the disturbance and command the nut's force through the rig's force-mode driver "
           "(docs/physics.md; the formulation chosen on selection runs, "
           "docs/controllers.md), xcsrr_table1 too, with Table 1's parameters (its covering "
           "spread, which Table 1 does not give, 0.15 by the same selection; the paper's "
           "formulation, the motor's voltage on the observation, made the force worse than "
           "locked with them); nn the nut's force through the driver on the observation, "
           "one decision per epoch through a 10-step lag (its best on selection runs); "
           "constant, lqr and "
           "oracle command the voltage every step."), ""]
    s += [rig_table(out), ""]
    op, xp = b["peak"].get("oracle"), b["peak"].get("xcsrr_model")
    if op is not None:
        reach = "within" if op["mean"] <= b["paper_peak"] else "beyond"
        s.append(f"The oracle's peak, {op['mean']:.2f} N, puts the paper's "
                 f"{b['paper_peak']:g} N {reach} "
                 "physical reach on this rig"
                 + (f"; xcsrr_model's peak is {xp['mean']:.2f} N." if xp else "."))
        s.append("")
    om = (b["controllers"].get("oracle") or {}).get("mean")
    above_oracle = [n for n, c in b["controllers"].items() if n != "oracle" and om is not None
                    and (c or {}).get("mean") is not None and c["mean"] > om]
    if above_oracle:
        s += [f"On this rig the oracle is not a bound ({', '.join(above_oracle)} above it): its "
              "identified linear model has no Coulomb friction (its replay error is about 0.3 "
              "of the locked response; docs/controllers.md, oracle), which the force-mode "
              "driver compensates.", ""]
    stall = _stall_force()
    above = [n for n, pk in b["peak"].items() if pk is not None and pk["mean"] > stall]
    if above:
        s += [f"Peaks above the motor's stall force ({stall:.0f} N: {', '.join(above)}) are "
              "not the motor's: they come when the carriage reaches a stroke stop at speed, "
              "and the stop's reaction shows on the sensor (docs/controllers.md, lqr).", ""]
    s += [_img(paths, "fig6_ballscrew", "rig total force", cap), "",
          _img(paths, "fig6_ballscrew_learning", "rig learning curve", cap), ""]
    return s


def _figures_and_cost(out: Dict[str, Any], paths: Dict[str, str], cap: Dict[str, str]) -> List[str]:
    """The clustering and disturbance figures, and the cost."""
    s: List[str] = []
    s += ["## Clustering of actions (Figs. 1 and 2)", "",
          _img(paths, "fig1_dendrogram", "dendrogram", cap), "",
          _img(paths, "fig2_threshold", "threshold profile", cap), "",
          "## Disturbances (Fig. 4) and the torso", "",
          _img(paths, "fig4_disturbances", "disturbances", cap), "",
          _img(paths, "snapshot", "torso snapshot", cap), ""]
    cpu = out.get("cost", {}).get("cpu_seconds", {})
    if cpu:
        s += ["## Cost", "", "Process seconds per run in the headline setting (learners: mean "
              "over training seeds): build and training, the final test, the earlier "
              "learning-curve tests, validation.", "",
              _table(["controller", "runs", "train", "test", "curve tests", "validation"],
                     [[n, str(c["runs"]), f"{c['train']:.1f}", f"{c['test']:.1f}",
                       f"{c['curve']:.1f}", f"{c['valid']:.1f}"] for n, c in cpu.items()]), ""]
    return s


def render(out: Dict[str, Any], paths: Dict[str, str]) -> str:
    """The report as Markdown text."""
    cap = captions(out)
    s = _intro(out) + _headline(out, paths, cap) + _curves(out, paths, cap)
    s += _both_motors(out) + _credit(out) + _timescale(out, paths, cap) + _rig(out, paths, cap)
    s += _figures_and_cost(out, paths, cap)
    s += ["Protocol and choices: docs/experiment.md. Raw numbers: results.json.", ""]
    return "\n".join(x for x in s if x is not None)


#: The markers of the README's generated results block.
README_BEGIN = "<!-- results: generated by `xcsrr plot docs/results --readme README.md` -->"
README_END = "<!-- results: end -->"


def readme_block(out: Dict[str, Any]) -> str:
    """The README's results block from a results.json: the headline table by information
    class, one verdict sentence per class, and the rig's table, between the markers."""
    cfg = out["config"]
    head = out["controllers"]
    n = max((st.get("n", 1) for st in head.values()), default=1)
    lines = [README_BEGIN, "",
             (f"Tipping-moment reduction on {len(cfg['test_seeds'])} test sequences of "
              f"{cfg['test_steps'] * cfg['dt']:g} s after {cfg['train_steps'] * cfg['dt']:g} s "
              f"of online training (learners: mean over {n} training seeds); [95% CI]: "
              "two-level bootstrap over training seeds and test sequences; validation: "
              f"{out.get('validation', {}).get('sequences', '?')} other sequences, reported "
              "only:"), "",
             headline_table(out, extra=False), ""]
    lines += [f"- {x}" for x in class_sentences(out)]
    lines += ["", "The ball-screw rig (force reduction on the same number of test sequences):",
              "", rig_table(out), "", README_END]
    return "\n".join(lines)


def replace_readme_block(text: str, block: str) -> str:
    """``text`` with its results block (between the markers) replaced by ``block``;
    ValueError without the markers."""
    i, j = text.find(README_BEGIN), text.find(README_END)
    if i < 0 or j < i:
        raise ValueError("the README has no results block (its markers are missing)")
    return text[:i] + block + text[j + len(README_END):]


def write_report(out: Dict[str, Any], paths: Dict[str, str], out_dir: str) -> str:
    """Write ``out_dir/report.md``; returns its path."""
    path = os.path.join(out_dir, "report.md")
    atomic_write(path, render(out, paths).encode(), prefix=".tmp-", suffix=".md")
    return path


__all__ = ["render", "write_report", "captions", "percent", "headline_table", "rig_table",
           "class_sentences", "readme_block", "replace_readme_block", "README_BEGIN", "README_END"]
