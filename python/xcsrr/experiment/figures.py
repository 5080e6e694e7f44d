# SPDX-License-Identifier: MIT
"""Figures of ``xcsrr reproduce``: analogues of the paper's Figs. 1, 2, 4, 5 and 6, a
torso snapshot, the controllers' bar chart and the time-scale curve (PNG, Agg only).

Drawing only: the numbers come from results.json and from ``figdata.figure_data`` (run
by the runner); the paper's claims from the protocol."""

from __future__ import annotations

import os
from typing import Any, Dict, List

import matplotlib

# Agg only: a GUI backend loads libGL, which blanks the OSMesa renders.
matplotlib.use("Agg")
import numpy as np  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from .protocol import PAPER_NN_REDUCTION, PAPER_PEAK, PAPER_REDUCTION  # noqa: E402

COLORS = {"locked": "0.5", "xcsrr": "C0", "xcsrr_table1": "C5", "xcsrr_adaptive": "C9",
          "xcsr": "C2", "nn": "C1", "lqr": "C3", "oracle": "k", "sac": "C4"}
AXIS_LABEL = {"moment_x": "X: tipping moment M_z", "moment_z": "Z: tipping moment M_x",
              "force_x": "total force F_x"}


def _figure(w: float = 7.0, h: float = 4.0) -> Figure:
    fig = Figure(figsize=(w, h), dpi=100)
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Figure, path: str) -> str:
    fig.tight_layout()
    fig.savefig(path)
    return path


def _color(name: str) -> str:
    return COLORS.get(name, "C5")


def dendrogram_figure(path: str, dd: Dict[str, Any]) -> str:
    """Fig. 1: the dendrogram of Table 3's actions (``figdata.dendrogram``)."""
    fig = _figure(6, 4)
    ax = fig.add_subplot()
    for xs, ys in zip(dd["icoord"], dd["dcoord"]):
        ax.plot(xs, ys, color="C0")
    ticks = 5 + 10 * np.arange(len(dd["ivl"]))
    ax.set_xticks(ticks, [f"{lab}\n{dd['points'][int(lab) - 1, 0]:.2f}" for lab in dd["ivl"]])
    ax.set_xlabel("classifier (Table 3) and its action")
    ax.set_ylabel("merge distance")
    ax.set_title("Fig. 1 analogue: agglomerative clustering of Table 3's actions")
    return _save(fig, path)


def threshold_figure(path: str, th: Dict[str, Any]) -> str:
    """Fig. 2: number of action sets and within-set spread versus the threshold
    (``figdata.threshold_profiles``)."""
    fig = _figure(9, 3.6)
    ax1, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    ts = th["thresholds"]
    for prof, c in zip(th["profiles"], ("C1", "C0")):
        ax1.plot(ts, prof["n_sets"], color=c, label=prof["label"])
        ax2.plot(ts, prof["mean_spread"], color=c, label=prof["label"])
    for ax in (ax1, ax2):
        ax.axvline(th["default"], color="0.6", ls=":",
                   label=f"default threshold {th['default']:g}")
        ax.set_xlabel("threshold (scaled action units)")
    ax1.set_ylabel("number of action sets")
    ax2.set_ylabel("within-set spread (weighted RMS)")
    ax1.legend(fontsize=7)
    fig.suptitle("Fig. 2 analogue: action sets versus threshold")
    return _save(fig, path)


def disturbance_figure(path: str, dist: Dict[str, Any]) -> str:
    """Fig. 4: the torso's disturbances along X and Z (10 s), and the rig's
    (``figdata.disturbances``)."""
    fig = _figure(8, 4.5)
    ax1, ax2 = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    t, d = dist["torso"]["t"], dist["torso"]["force"]
    ax1.plot(t, d[:, 0], label="X")
    ax1.plot(t, d[:, 2], label="Z", alpha=0.7)
    ax1.set_ylabel("force (N)")
    ax1.set_title(f"torso: steps, mean hold {dist['hold']:g} s, lag 50 ms")
    ax1.legend(fontsize=8)
    t, d = dist["ballscrew"]["t"], dist["ballscrew"]["force"]
    ax2.plot(t, d[:, 0], color="C2")
    ax2.set_ylabel("force (N)")
    ax2.set_xlabel("time (s)")
    ax2.set_title("ball-screw rig: zero-impulse cycles (1.5-3 Hz)")
    fig.suptitle("Fig. 4 analogue: external forces, 0-10 N")
    return _save(fig, path)


def learning_curve_figure(path: str, curves: Dict[str, Any], title: str) -> str:
    """Fig. 5: reduction on the learning-curve test versus training time, per axis,
    mean and 95% band over training seeds; non-learning controllers as lines."""
    sigs = sorted({s for c in curves["controllers"].values() for s in c} |
                  {s for r in curves["reference"].values() for s in r})
    sigs = sigs or ["moment_x"]
    fig = _figure(5 * len(sigs), 3.8)
    t = np.asarray(curves["t"])
    for i, sig in enumerate(sigs):
        ax = fig.add_subplot(1, len(sigs), i + 1)
        for name, c in curves["controllers"].items():
            if sig not in c:
                continue
            m = np.asarray(c[sig]["mean"], float)
            lo = np.asarray(c[sig]["lo"], float)
            hi = np.asarray(c[sig]["hi"], float)
            ax.plot(t[:len(m)], m, color=_color(name), label=f"{name} (n={c[sig]['n']})")
            ax.fill_between(t[:len(m)], lo, hi, color=_color(name), alpha=0.2, lw=0)
        for name, r in curves["reference"].items():
            if sig in r and name != "locked":
                ax.axhline(r[sig], color=_color(name), ls="--", lw=1, label=name)
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_ylim(max(-1.5, min(-0.1, ax.get_ylim()[0])), 1.05)
        ax.set_xlabel("training time (s)")
        ax.set_ylabel("reduction 1 - RMS/RMS(locked)")
        ax.set_title(AXIS_LABEL.get(sig, sig), fontsize=10)
        if i == 0:
            ax.legend(fontsize=7, loc="lower right")
    fig.suptitle(title)
    return _save(fig, path)


def rig_figure(path: str, traces: Dict[str, Dict[str, List[float]]], dt: float) -> str:
    """Fig. 6: the rig's total force, controlled versus locked, on one test sequence
    (whole test and a 2 s window around the largest disturbance); ``dt``: control step."""
    fig = _figure(9, 5.5)
    ax1, ax2 = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    order = [n for n in ("locked", "xcsrr", "lqr", "oracle") if n in traces]
    order += [n for n in traces if n not in order]
    ref = np.abs(np.asarray(traces[order[0]]["force_x"])) if order else np.zeros(1)
    k = int(np.argmax(np.abs(np.asarray(traces[order[0]]["dist_x"])))) if order else 0
    lim = 1.4 * max(float(ref.max()), PAPER_PEAK)
    for name in order:
        f = np.asarray(traces[name]["force_x"])
        t = dt * np.arange(len(f))
        lw = 2.8 if name == "locked" else 1.0
        for ax in (ax1, ax2):
            ax.plot(t, f, color=_color(name), lw=lw, zorder=1 if name == "locked" else 2,
                    label=f"{name} (peak {np.max(np.abs(f)):.1f} N)")
    for ax in (ax1, ax2):
        ax.axhline(PAPER_PEAK, color="0.6", ls=":", lw=1)
        ax.axhline(-PAPER_PEAK, color="0.6", ls=":", lw=1)
        ax.set_ylim(-lim, lim)
        ax.set_ylabel("total force (N)")
    t0 = max(0.0, dt * k - 1.0)
    ax2.set_xlim(t0, t0 + 2.0)
    ax2.set_xlabel("time (s)")
    ax1.legend(fontsize=7, loc="upper right", ncol=2,
               title=f"peaks beyond the axes are clipped; dotted: {PAPER_PEAK:g} N",
               title_fontsize=7)
    ax1.set_title("Fig. 6 analogue: ball-screw rig, total force on the sensor")
    return _save(fig, path)


def bar_figure(path: str, out: Dict[str, Any]) -> str:
    """All controllers' headline reductions (tipping moment and force) with 95% CIs."""
    fig = _figure(9, 3.8)
    panels = [("controllers", "tipping moment (M_z)"), ("force_reduction", "horizontal force F_x")]
    for i, (key, label) in enumerate(panels):
        ax = fig.add_subplot(1, 2, i + 1)
        tab = out.get(key, {})
        names = list(tab)
        m = np.array([tab[n]["mean"] for n in names], float)
        err = np.array([[tab[n]["mean"] - tab[n]["ci95"][0], tab[n]["ci95"][1] - tab[n]["mean"]]
                        for n in names], float).T.reshape(2, len(names))
        ax.bar(range(len(names)), m, yerr=err, capsize=3,
               color=[_color(n) for n in names])
        ax.set_xticks(range(len(names)), names, rotation=30, ha="right", fontsize=8)
        ax.axhline(0.0, color="0.4", lw=0.8)
        if key == "controllers":
            ax.axhline(PAPER_REDUCTION, color="C0", ls=":", lw=1,
                       label=f"paper {PAPER_REDUCTION:.0%}")
            ax.axhline(PAPER_NN_REDUCTION, color="C1", ls=":", lw=1,
                       label=f"paper nn {PAPER_NN_REDUCTION:.0%}")
            ax.legend(fontsize=7)
        ax.set_ylabel("reduction")
        ax.set_title(label, fontsize=10)
    fig.suptitle("Torso, final test: mean and 95% CI")
    return _save(fig, path)


def timescale_figure(path: str, ts: Dict[str, Any]) -> str:
    """Every controller's reduction versus the disturbances' mean hold time."""
    fig = _figure(6.5, 4)
    ax = fig.add_subplot()
    h = np.asarray(ts["holds"], float)
    for name, c in ts["controllers"].items():
        m = np.array([np.nan if v is None else v for v in c["mean"]], float)
        lo = np.array([np.nan if v[0] is None else v[0] for v in c["ci95"]], float)
        hi = np.array([np.nan if v[1] is None else v[1] for v in c["ci95"]], float)
        ax.plot(h, m, "o-", color=_color(name), label=name, ms=3)
        ax.fill_between(h, lo, hi, color=_color(name), alpha=0.15, lw=0)
    ax.set_xscale("log")
    ax.minorticks_off()
    ax.set_xticks(h, [f"{v:g}" for v in h])
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_ylim(max(-1.5, min(-0.1, ax.get_ylim()[0])), 1.05)
    ax.set_xlabel("mean hold time of the disturbance steps (s)")
    ax.set_ylabel("tipping-moment reduction")
    ax.legend(fontsize=7)
    ax.set_title("Reduction versus the disturbances' time scale")
    return _save(fig, path)


def make_all(out: Dict[str, Any], data: Dict[str, Any], out_dir: str) -> Dict[str, str]:
    """Write every figure under ``out_dir/figures`` from results.json's content ``out``
    and the figure data ``data`` (``figdata.figure_data``); returns {name: path relative
    to out_dir}."""
    from ..render import save_png
    fdir = os.path.join(out_dir, "figures")
    os.makedirs(fdir, exist_ok=True)
    paths = {
        "fig1_dendrogram": dendrogram_figure(os.path.join(fdir, "fig1_dendrogram.png"),
                                             data["dendrogram"]),
        "fig2_threshold": threshold_figure(os.path.join(fdir, "fig2_threshold.png"),
                                           data["threshold"]),
        "fig4_disturbances": disturbance_figure(os.path.join(fdir, "fig4_disturbances.png"),
                                                data["disturbances"]),
    }
    lc = out["learning_curves"]
    for key, title in (("torso_x", "Fig. 5 analogue: torso, X motor (the paper's)"),
                       ("torso_xz", "torso, X and Z motors"),
                       ("ballscrew", "ball-screw rig")):
        paths[f"fig5_{key}"] = learning_curve_figure(os.path.join(fdir, f"fig5_{key}.png"),
                                                     lc[key], title)
    paths["fig6_ballscrew"] = rig_figure(os.path.join(fdir, "fig6_ballscrew.png"),
                                         data["rig_traces"], data["dt"])
    paths["bars"] = bar_figure(os.path.join(fdir, "bars.png"), out)
    paths["timescale"] = timescale_figure(os.path.join(fdir, "timescale.png"), out["timescale"])
    paths["snapshot"] = save_png(os.path.join(fdir, "torso_snapshot.png"), data["snapshot"])
    return {k: os.path.relpath(v, out_dir) for k, v in paths.items()}


__all__ = ["make_all", "dendrogram_figure", "threshold_figure", "disturbance_figure",
           "learning_curve_figure", "rig_figure", "bar_figure", "timescale_figure"]
