# SPDX-License-Identifier: MIT
"""Figures of ``xcsrr reproduce`` and ``xcsrr plot``: analogues of the paper's Figs. 1, 2,
4, 5 and 6, a torso snapshot, the controllers' bar chart and the time-scale curve (PNG,
PDF or SVG; Agg only).

Drawing only: the numbers come from results.json and from ``figdata.figure_data`` (which
reads results.json's ``figure_inputs`` and recomputes the rest without training); the
paper's claims from the protocol. Every controller has one colour (``color``) in every
figure; every axis showing a reduction is in percent."""

from __future__ import annotations

import os
import zlib
from typing import Any, Dict, Optional, Sequence

import matplotlib

# Agg only: a GUI backend loads libGL, which blanks the OSMesa renders.
matplotlib.use("Agg")
import numpy as np  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.ticker import PercentFormatter  # noqa: E402

from .protocol import PAPER_NN_REDUCTION, PAPER_PEAK, PAPER_REDUCTION  # noqa: E402

#: One colour per controller, the same in every figure (tab10 and black: distinguishable,
#: the learners apart from each other). Other names: ``FALLBACK`` by a stable hash.
COLORS = {"locked": "#7f7f7f", "xcsrr_model": "#1f77b4", "xcsrr_model_adaptive": "#ff7f0e",
          "xcsrr_table1": "#17becf", "xcsr": "#2ca02c", "nn": "#9467bd", "lqr": "#d62728",
          "oracle": "#000000", "sac": "#8c564b", "constant": "#bcbd22",
          "feedforward": "#e377c2", "feedforward_ls": "#c5b0d5"}
#: Okabe-Ito colours for controllers without an entry in ``COLORS``.
FALLBACK = ("#E69F00", "#56B4E9", "#009E73", "#F0E442", "#0072B2", "#D55E00", "#CC79A7")
AXIS_LABEL = {"moment_x": "X: tipping moment M_z", "moment_z": "Z: tipping moment M_x",
              "force_x": "total force F_x"}
#: Figure formats and the default resolution (dots per inch).
FORMATS = ("png", "pdf", "svg")
DPI = 150
REDUCTION = "reduction 1 - RMS/RMS(locked)"
#: The colours of the torso's scene (cpp/sim/torso.cpp, Torso::scene) for the legend.
SNAPSHOT_LEGEND = (("hip sensor disc (under the plate), rails", (0.35, 0.36, 0.40)),
                   ("trunk plate and column", (0.55, 0.57, 0.62)),
                   ("mass on the X rail", (0.85, 0.25, 0.20)),
                   ("mass on the Y rail", (0.25, 0.65, 0.30)),
                   ("mass on the Z rail", (0.20, 0.40, 0.85)),
                   ("disturbance at the shoulder (0.04 m/N)", (0.95, 0.55, 0.05)))


def _figure(w: float = 7.0, h: float = 4.0) -> Figure:
    fig = Figure(figsize=(w, h), dpi=100)
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Figure, path: str, dpi: int = DPI) -> str:
    """Save by the path's extension; PDF and SVG without dates and with fixed ids, so the
    same data gives the same bytes."""
    fig.tight_layout()
    fmt = os.path.splitext(path)[1][1:].lower() or "png"
    meta = {"pdf": {"CreationDate": None, "ModDate": None}, "svg": {"Date": None}}.get(fmt)
    with matplotlib.rc_context({"svg.hashsalt": "xcsrr", "svg.fonttype": "path"}):
        fig.savefig(path, format=fmt, dpi=dpi, metadata=meta)
    return path


def color(name: str) -> str:
    """The colour of controller ``name`` in every figure (a hex string)."""
    if name in COLORS:
        return COLORS[name]
    return FALLBACK[zlib.crc32(name.encode()) % len(FALLBACK)]



def _percent(ax) -> None:
    ax.yaxis.set_major_formatter(PercentFormatter(xmax=1.0, decimals=0))


def dendrogram_figure(path: str, dd: Dict[str, Any], dpi: int = DPI) -> str:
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
    return _save(fig, path, dpi)


def threshold_figure(path: str, th: Dict[str, Any], dpi: int = DPI) -> str:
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
    return _save(fig, path, dpi)


def disturbance_figure(path: str, dist: Dict[str, Any], dpi: int = DPI) -> str:
    """Fig. 4: the torso's disturbances along X and Z (10 s), and the rig's
    (``figdata.disturbances``). The legend sits right of the axes, off the data."""
    fig = _figure(8.8, 4.5)
    ax1, ax2 = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    t, d = dist["torso"]["t"], dist["torso"]["force"]
    ax1.plot(t, d[:, 0], label="X")
    ax1.plot(t, d[:, 2], label="Z", alpha=0.7)
    ax1.set_ylabel("force (N)")
    ax1.set_title(f"torso: steps, mean hold {dist['hold']:g} s, lag 50 ms")
    ax1.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    t, d = dist["ballscrew"]["t"], dist["ballscrew"]["force"]
    ax2.plot(t, d[:, 0], color="C2")
    ax2.set_ylabel("force (N)")
    ax2.set_xlabel("time (s)")
    ax2.set_title("ball-screw rig: zero-impulse cycles (1.5-3 Hz)")
    ax2.set_xlim(ax1.get_xlim())
    fig.suptitle("Fig. 4 analogue: external forces, 0-10 N")
    return _save(fig, path, dpi)


def learning_curve_figure(path: str, curves: Dict[str, Any], title: str,
                          signals: Optional[Sequence[str]] = None, dpi: int = DPI) -> str:
    """Fig. 5: reduction on the learning-curve test versus training time, per axis,
    mean and 95% band over training seeds; non-learning controllers as lines.
    ``signals``: the panels (default: every signal of the curves)."""
    sigs = sorted({s for c in curves["controllers"].values() for s in c} |
                  {s for r in curves["reference"].values() for s in r})
    if signals is not None:
        sigs = [s for s in signals if s in sigs] or list(signals)[:1]
    sigs = sigs or ["moment_x"]
    fig = _figure(5 * len(sigs) + (1.5 if len(sigs) == 1 else 0.0), 3.8)
    t = np.asarray(curves["t"])
    for i, sig in enumerate(sigs):
        ax = fig.add_subplot(1, len(sigs), i + 1)
        for name, c in curves["controllers"].items():
            if sig not in c:
                continue
            m = np.asarray(c[sig]["mean"], float)
            lo = np.asarray(c[sig]["lo"], float)
            hi = np.asarray(c[sig]["hi"], float)
            ax.plot(t[:len(m)], m, color=color(name), label=f"{name} (n={c[sig]['n']})")
            ax.fill_between(t[:len(m)], lo, hi, color=color(name), alpha=0.2, lw=0)
        for name, r in curves["reference"].items():
            if sig in r and name != "locked":
                ax.axhline(r[sig], color=color(name), ls="--", lw=1, label=name)
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_ylim(max(-1.5, min(-0.1, ax.get_ylim()[0])), 1.05)
        _percent(ax)
        ax.set_xlabel("training time (s)")
        ax.set_ylabel(REDUCTION + " (%)")
        ax.set_title(AXIS_LABEL.get(sig, sig), fontsize=10)
        if i == 0:
            ax.legend(fontsize=7, loc="lower right")
    fig.suptitle(title)
    return _save(fig, path, dpi)


def rig_figure(path: str, traces: Dict[str, Dict[str, Any]], dt: float,
               peaks: Optional[Dict[str, Any]] = None, dpi: int = DPI) -> str:
    """Fig. 6: the rig's total force, controlled versus locked, on one test sequence
    (whole test and a 2 s window around the largest disturbance); ``dt``: control step.
    ``traces``: {name: {"force_x": [...], "peak_step": k}}; ``peaks``: results.json's
    ballscrew peak table, whose means (over training seeds for the learners, the largest
    over the test sequences for the others) the legend states, as the report does."""
    peaks = peaks or {}
    fig = _figure(9, 5.5)
    ax1, ax2 = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    order = [n for n in ("locked", "xcsrr_model", "lqr", "oracle") if n in traces]
    order += [n for n in traces if n not in order]
    ref = np.abs(np.asarray(traces[order[0]]["force_x"])) if order else np.zeros(1)
    k = int(traces[order[0]].get("peak_step", 0)) if order else 0
    lim = 1.4 * max(float(ref.max()), PAPER_PEAK)
    for name in order:
        f = np.asarray(traces[name]["force_x"])
        t = dt * np.arange(len(f))
        lw = 2.8 if name == "locked" else 1.0
        st = peaks.get(name)
        if st and st.get("mean") is not None:
            over = ("mean over " + f"{st['n']} seeds" if st.get("over") == "training seeds"
                    else "largest over the tests")
            label = f"{name} (peak {st['mean']:.1f} N, {over})"
        else:
            label = f"{name} (peak {np.max(np.abs(f)):.1f} N, this test)"
        for ax in (ax1, ax2):
            ax.plot(t, f, color=color(name), lw=lw, zorder=1 if name == "locked" else 2,
                    label=label)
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
    ax1.set_title("Fig. 6 analogue: ball-screw rig, total force on the sensor "
                  "(one test sequence, training seed 0)")
    return _save(fig, path, dpi)


def bar_figure(path: str, out: Dict[str, Any], dpi: int = DPI) -> str:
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
               color=[color(n) for n in names])
        ax.set_xticks(range(len(names)), names, rotation=30, ha="right", fontsize=8)
        ax.axhline(0.0, color="0.4", lw=0.8)
        if key == "controllers":
            ax.axhline(PAPER_REDUCTION, color=color("xcsrr_model"), ls=":", lw=1,
                       label=f"paper {PAPER_REDUCTION:.0%}")
            ax.axhline(PAPER_NN_REDUCTION, color=color("nn"), ls=":", lw=1,
                       label=f"paper nn {PAPER_NN_REDUCTION:.0%}")
            ax.legend(fontsize=7)
        _percent(ax)
        ax.set_ylabel("reduction (%)")
        ax.set_title(label, fontsize=10)
    fig.suptitle("Torso, final test: mean and 95% CI")
    return _save(fig, path, dpi)


def timescale_figure(path: str, ts: Dict[str, Any], dpi: int = DPI) -> str:
    """Every controller's reduction versus the disturbances' mean hold time."""
    fig = _figure(6.5, 4)
    ax = fig.add_subplot()
    h = np.asarray(ts["holds"], float)
    for name, c in ts["controllers"].items():
        m = np.array([np.nan if v is None else v for v in c["mean"]], float)
        lo = np.array([np.nan if v[0] is None else v[0] for v in c["ci95"]], float)
        hi = np.array([np.nan if v[1] is None else v[1] for v in c["ci95"]], float)
        ax.plot(h, m, "o-", color=color(name), label=name, ms=3)
        ax.fill_between(h, lo, hi, color=color(name), alpha=0.15, lw=0)
    ax.set_xscale("log")
    ax.minorticks_off()
    ax.set_xticks(h, [f"{v:g}" for v in h])
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_ylim(max(-1.5, min(-0.1, ax.get_ylim()[0])), 1.05)
    _percent(ax)
    ax.set_xlabel("mean hold time of the disturbance steps (s)")
    ax.set_ylabel("tipping-moment reduction (%)")
    ax.legend(fontsize=7)
    ax.set_title("Reduction versus the disturbances' time scale")
    return _save(fig, path, dpi)


def snapshot_figure(path: str, snap: Dict[str, Any], dpi: int = DPI) -> str:
    """The torso render (``figdata.figure_data``'s ``snapshot``: an RGB image and what it
    shows) with a title and a legend of its parts."""
    from matplotlib.patches import Patch
    img = np.asarray(snap["image"])
    h, w = img.shape[:2]
    fig = _figure(w / 100 + 0.4, h / 100 + 1.4)
    ax = fig.add_subplot()
    ax.imshow(img, interpolation="nearest")
    ax.set_axis_off()
    ax.set_title(snap["title"], fontsize=9)
    handles = [Patch(facecolor=c, edgecolor="0.2", lw=0.5, label=lab)
               for lab, c in SNAPSHOT_LEGEND]
    ax.legend(handles=handles, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.01),
              ncol=2, borderaxespad=0.0, frameon=False)
    return _save(fig, path, dpi)


def make_all(out: Dict[str, Any], data: Dict[str, Any], out_dir: str, fmt: str = "png",
             dpi: int = DPI) -> Dict[str, str]:
    """Write every figure under ``out_dir/figures`` as ``fmt`` (png, pdf or svg) at
    ``dpi`` from results.json's content ``out`` and the figure data ``data``
    (``figdata.figure_data``); returns {name: path relative to out_dir}."""
    if fmt not in FORMATS:
        raise ValueError(f"figure format must be one of {', '.join(FORMATS)}, got {fmt!r}")
    if isinstance(dpi, bool) or not isinstance(dpi, (int, np.integer)) or not 10 <= dpi <= 2400:
        raise ValueError(f"dpi must be an int in [10, 2400], got {dpi!r}")
    fdir = os.path.join(out_dir, "figures")
    os.makedirs(fdir, exist_ok=True)

    def at(name: str) -> str:
        return os.path.join(fdir, f"{name}.{fmt}")

    paths = {
        "fig1_dendrogram": dendrogram_figure(at("fig1_dendrogram"), data["dendrogram"], dpi),
        "fig2_threshold": threshold_figure(at("fig2_threshold"), data["threshold"], dpi),
        "fig4_disturbances": disturbance_figure(at("fig4_disturbances"), data["disturbances"],
                                                dpi),
    }
    lc = out["learning_curves"]
    # With the X motor only, M_x (moment_z) is zero by physics: no panel for it.
    for key, title, sigs in (("torso_x", "Fig. 5 analogue: torso, X motor (the paper's)",
                              ("moment_x",)),
                             ("torso_xz", "torso, X and Z motors", None),
                             ("ballscrew", "ball-screw rig", None)):
        paths[f"fig5_{key}"] = learning_curve_figure(at(f"fig5_{key}"), lc[key], title, sigs,
                                                     dpi)
    paths["fig6_ballscrew"] = rig_figure(at("fig6_ballscrew"), data["rig_traces"], data["dt"],
                                         out.get("ballscrew", {}).get("peak"), dpi)
    paths["bars"] = bar_figure(at("bars"), out, dpi)
    paths["timescale"] = timescale_figure(at("timescale"), out["timescale"], dpi)
    paths["snapshot"] = snapshot_figure(at("torso_snapshot"), data["snapshot"], dpi)
    return {k: os.path.relpath(v, out_dir) for k, v in paths.items()}


__all__ = ["make_all", "color", "COLORS", "FORMATS", "DPI", "dendrogram_figure",
           "threshold_figure", "disturbance_figure", "learning_curve_figure", "rig_figure",
           "bar_figure", "timescale_figure", "snapshot_figure"]
