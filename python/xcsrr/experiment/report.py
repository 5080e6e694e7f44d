# SPDX-License-Identifier: MIT
"""``report.md`` of ``xcsrr reproduce``: the results tables, the targets stated with
their numbers, and the figures."""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional

from .._atomic import atomic_write
from .protocol import PAPER_NN_REDUCTION, PAPER_REDUCTION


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
    if v is None:
        return "-"
    s = f"{100 * v:.1f}%" if pct else f"{v:.2f}"
    return s[1:] if s in ("-0.0%", "-0.00") else s


def _st(st: Optional[Dict[str, Any]], pct: bool = True) -> str:
    if not st or st.get("mean") is None:
        return "-"
    lo, hi = st["ci95"]
    if st.get("over") == "test seeds" and len(st.get("per_seed", [])) >= 2:
        # Non-learning controllers: the pooled value, and the range over test sequences.
        v = st["per_seed"]
        return f"{_f(st['mean'], pct)} ({_f(min(v), pct)} to {_f(max(v), pct)})"
    if st.get("n", 0) < 2 or lo == hi:
        return _f(st["mean"], pct)
    return f"{_f(st['mean'], pct)} [{_f(lo, pct)}, {_f(hi, pct)}]"


def _n(st: Optional[Dict[str, Any]]) -> str:
    if not st:
        return "-"
    return f"{st['n']} {'train' if st.get('over') == 'training seeds' else 'test'}"


def _table(header: List[str], rows: List[List[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def _img(paths: Dict[str, str], key: str, alt: str) -> str:
    return f"![{alt}]({paths[key]})" if key in paths else ""


def _diff_text(d: Optional[Dict[str, Any]]) -> str:
    # A paired difference: "n = 1: no interval", or the mean, interval and what it says.
    if d["n"] < 2 or d["ci95"][0] is None:
        return f"{_f(d['mean'])} (n = 1: no interval)"
    says = {"better": "lies above 0", "worse": "lies below 0",
            "tie": "includes 0"}[d["verdict"]]
    return (f"{_st(d)} paired over the same {d['n']} {d['over']}; the paired 95% CI "
            f"{says}")


def _compare_line(out: Dict[str, Any], key: str, other: str, note: str = "") -> Optional[str]:
    d = out["targets"].get(key)
    head = out["controllers"]
    if d is None or head.get(other) is None:
        return None
    v = d.get("verdict")
    if v is None:
        head_txt = f"xcsrr against {other}: no verdict"
    else:
        head_txt = {"better": f"xcsrr beats {other}", "worse": f"{other} beats xcsrr",
                    "tie": f"xcsrr and {other} are not told apart"}[v]
    return (f"- **{head_txt}**: {other} reaches {_st(head[other])}{note}; xcsrr - {other} = "
            f"{_diff_text(d)}.")


def _verdict(out: Dict[str, Any]) -> List[str]:
    t = out["targets"]
    head = out["controllers"]
    lines = []
    x = head.get("xcsrr")
    if x is None:
        return ["xcsrr has no finished seed yet."]
    reach = "reaches" if t["xcsrr_reaches_paper"] else "does not reach"
    over = (f"mean and 95% CI over {x['n']} training seeds" if x["n"] >= 2 else
            "n = 1: no interval")
    lines.append(f"- **xcsrr {reach} the paper's {PAPER_REDUCTION:.0%}**: its tipping-moment "
                 f"reduction is {_st(x)} ({over}).")
    for key, other, note in (
            ("xcsrr_minus_constant", "constant", " (the best constant command through its "
             "best lag, fitted on the training sequences)"),
            ("xcsrr_minus_nn", "nn", f" (the paper quotes {PAPER_NN_REDUCTION:.0%} for its "
             "neural network)")):
        line = _compare_line(out, key, other, note)
        if line is not None:
            lines.append(line)
    for ref in ("constant", "lqr", "oracle"):
        fr = out[f"fraction_of_{ref}"].get("xcsrr")
        if fr is not None and head.get(ref) is not None:
            lines.append(f"- xcsrr reaches **{_f(fr)} of {ref}** ({ref}: {_st(head[ref])}).")
    return lines


def _stall_force() -> float:
    from ..sim import ballscrew_stall_force
    return ballscrew_stall_force()


def render(out: Dict[str, Any], paths: Dict[str, str]) -> str:
    """The report as Markdown text."""
    cfg = out["config"]
    run = out.get("run", {})
    d = cfg["default"]
    head, force = out["controllers"], out["force_reduction"]
    hz = out["headline"]
    names = list(head)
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
           " Reduction = 1 - RMS(controlled) / RMS(locked); learners: mean and 95% t interval "
           "over training seeds [in brackets]; the non-learning controllers (locked, constant, "
           "feedforward, lqr, oracle) are deterministic on the test set: the pooled value, and "
           "(in parentheses) the range of the per-sequence values. *Validation*: the same "
           f"reduction on {out.get('validation', {}).get('sequences', '?')} validation "
           "sequences (neither training nor test). *Command path* (torso): each controller takes a "
           "new target every *d* steps and passes it through a first-order lag of *s* steps, "
           f"*d* / *s*: {_lags(out)}; nn's the best of decision {{1, 30}} x lag "
           "{60, 120, 160} on validation runs, the classifier systems' (one decision per "
           "step, counterfactual credit) the best lag of {60, 90, 120} there (xcsrr_table1 "
           "keeps the paper's), "
           "sac's and ppo's the paper's (one decision per epoch: a decision per step would be "
           "30 times their gradient steps), the constant's its best lag; feedforward decides "
           f"every {_ff_decision(out)} step(s) "
           "through its lag fitted on training sequences. "
           "*CPU s*: process seconds per run, build and training / final test (learners: "
           "mean over training seeds). The controllers: docs/controllers.md."), ""]
    cpu = out.get("cost", {}).get("cpu_seconds", {})
    valid = out.get("validation", {}).get("controllers", {})
    rows = []
    for n in names:
        c = cpu.get(n)
        rows.append([n, _st(head[n]), _st(valid.get(n)), _st(force.get(n)),
                     _st(hz["moment_z"].get(n)), _n(head[n]),
                     _f(out["fraction_of_lqr"].get(n)),
                     _f(out.get("fraction_of_constant", {}).get(n)),
                     _f(out["fraction_of_oracle"].get(n)),
                     "-" if c is None else f"{c['train']:.1f} / {c['test']:.1f}"])
    s.append(_table(["controller", "tipping moment M_z (X), test", "M_z, validation",
                     "force F_x", "moment M_x (Z)", "seeds", "of lqr", "of constant",
                     "of oracle", "CPU s"], rows))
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
          _img(paths, "bars", "bar chart"), ""]
    s += ["## Learning curves (Fig. 5)", "",
          (f"The final table's test ({len(cfg['test_seeds'])} held-out sequences of "
           f"{cfg['test_steps'] * cfg['dt']:g} s, pooled) with learning off before training "
           f"and after every {cfg.get('curve_every', 1) * cfg['chunk'] // cfg['epoch']} epochs "
           f"({cfg.get('curve_every', 1) * cfg['chunk'] * cfg['dt']:g} s) of training: the last "
           "point is the table's value; bands: "
           "95% CI over training seeds; dashed: non-learning controllers on the same test."),
          "",
          _img(paths, "fig5_torso_x", "learning curves, X motor"), "",
          _img(paths, "fig5_torso_xz", "learning curves, X and Z motors"), ""]
    xz = out["xz"]
    s += ["## Both motor configurations", "",
          "X and Z motors (the two-axis torso), same protocol; per axis.", ""]
    rows = [[n, _st(xz["moment_x"].get(n)), _st(xz["moment_z"].get(n)),
             _st(xz["force_x"].get(n)), _st(xz["force_z"].get(n)), _n(xz["moment_x"].get(n))]
            for n in xz["moment_x"]]
    s += [_table(["controller", "M_z (X)", "M_x (Z)", "F_x", "F_z", "seeds"], rows), ""]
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
        s += ["The two modes are not told apart for xcsrr (multi - single paired over the "
              f"training seeds: {_f(cr['multi_minus_single']['mean'])} "
              f"[{_f(lo)}, {_f(hi)}]); the default stays {cr['default']}-step.", ""]
    elif "better" in cr:
        agree = ("the default" if cr["better"] == cr["default"] else
                 "**not the default: switch `experiment.DEFAULT_CREDIT`**")
        s += [f"The measurements favour {cr['better']}-step credit for xcsrr by a paired "
              f"95% interval ({agree}).", ""]
    ts = out["timescale"]
    s += ["## Time scale of the disturbances", "",
          ("Tipping-moment reduction against the mean hold time of the disturbance steps "
           "(the headline at the default hold; elsewhere "
           f"{cfg['timescale']['seeds'] or cfg['seeds']} training seeds; at every hold the "
           f"same {len(cfg['test_seeds'])} test sequences)."), ""]
    rows = []
    for n, c in ts["controllers"].items():
        rows.append([n] + [_st({"mean": m, "ci95": ci, "n": len(ps)})
                           for m, ci, ps in zip(c["mean"], c["ci95"], c["per_seed"])])
    s += [_table(["controller"] + [f"hold {h:g} s" for h in ts["holds"]], rows), "",
          _img(paths, "timescale", "time-scale curve"), ""]
    b = out["ballscrew"]
    s += ["## Ball-screw rig (Fig. 6)", "",
          ("Total sensor force under zero-impulse disturbance cycles of up to "
           f"{b['disturbance_max']:g} N; the paper reports a peak never above "
           f"{b['paper_peak']:g} N. RMS reduction and the largest peak over the test "
           "sequences (learners: mean over training seeds). *Command paths*: xcsrr, "
           "xcsrr_adaptive, xcsr and feedforward decide every step on the rig's estimate of "
           "the disturbance and command the nut's force through the rig's force-mode driver "
           "(docs/physics.md; the formulation chosen on validation runs, "
           "docs/controllers.md), xcsrr_table1 too, with Table 1's parameters (its covering "
           "spread, which Table 1 does not give, 0.15 by the same validation; the paper's "
           "formulation, the motor's voltage on the observation, made the force worse than "
           "locked with them); nn the nut's force through the driver on the observation, "
           "one decision per epoch through a 10-step lag (its best on validation runs); "
           "constant, lqr and "
           "oracle command the voltage every step."), ""]
    rows = [[n, _st(b["controllers"].get(n)), _st(b["peak"].get(n), pct=False) + " N",
             _n(b["controllers"].get(n))] for n in b["controllers"]]
    s += [_table(["controller", "RMS reduction", "peak force", "seeds"], rows), ""]
    op, xp = b["peak"].get("oracle"), b["peak"].get("xcsrr")
    if op is not None:
        reach = "within" if op["mean"] <= b["paper_peak"] else "beyond"
        s.append(f"The oracle's peak, {op['mean']:.2f} N, puts the paper's "
                 f"{b['paper_peak']:g} N {reach} "
                 "physical reach on this rig"
                 + (f"; xcsrr's peak is {xp['mean']:.2f} N." if xp else "."))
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
    s += [_img(paths, "fig6_ballscrew", "rig total force"), "", _img(paths, "fig5_ballscrew",
                                                                     "rig learning curve"), ""]
    s += ["## Clustering of actions (Figs. 1 and 2)", "",
          _img(paths, "fig1_dendrogram", "dendrogram"), "",
          _img(paths, "fig2_threshold", "threshold profile"), "",
          "## Disturbances (Fig. 4) and the torso", "",
          _img(paths, "fig4_disturbances", "disturbances"), "",
          _img(paths, "snapshot", "torso snapshot"), ""]
    if cpu:
        s += ["## Cost", "", "Process seconds per run in the headline setting (learners: mean "
              "over training seeds): build and training, the final test, the earlier "
              "learning-curve tests, validation.", "",
              _table(["controller", "runs", "train", "test", "curve tests", "validation"],
                     [[n, str(c["runs"]), f"{c['train']:.1f}", f"{c['test']:.1f}",
                       f"{c['curve']:.1f}", f"{c['valid']:.1f}"] for n, c in cpu.items()]), ""]
    s += ["Protocol and choices: docs/experiment.md. Raw numbers: results.json.", ""]
    return "\n".join(x for x in s if x is not None)


def write_report(out: Dict[str, Any], paths: Dict[str, str], out_dir: str) -> str:
    """Write ``out_dir/report.md``; returns its path."""
    path = os.path.join(out_dir, "report.md")
    atomic_write(path, render(out, paths).encode(), prefix=".tmp-", suffix=".md")
    return path


__all__ = ["render", "write_report"]
