# SPDX-License-Identifier: MIT
"""Figures of ``xcsrr reproduce`` and ``xcsrr plot``: analogues of the paper's Figs. 1, 2,
4, 5 and 6, a torso snapshot, the controllers' bar chart and the time-scale curve (PNG,
PDF or SVG; Agg only).

Drawing only: the numbers come from results.json and from ``figdata.figure_data`` (which
reads results.json's ``figure_inputs`` and recomputes the rest without training); the
paper's claims from the protocol; a number printed in a figure is formatted by the
report's own function, so figure and report agree. Every figure is one print column wide
(``COLUMN``), its legends outside the axes; every controller has one colour (``color``),
one marker (``marker``) and one place in the order (``ORDER``) in every figure; where
many controllers overlap, one panel per information class (``panel_classes``). Every
axis showing a reduction is in percent. ``draw_*`` build a figure, ``*_figure`` save it."""

from __future__ import annotations

import os
import zlib
from typing import Any, Dict, List, Optional, Sequence, Tuple

import matplotlib

# Agg only: a GUI backend loads libGL, which blanks the OSMesa renders.
matplotlib.use("Agg")
import numpy as np  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import PercentFormatter  # noqa: E402

from .protocol import PAPER_NN_REDUCTION, PAPER_PEAK, PAPER_REDUCTION, percent  # noqa: E402

#: One colour per controller, the same in every figure (tab10, black and dark tones: the
#: learners apart from each other). Other names: ``FALLBACK`` by a stable hash.
COLORS = {"locked": "#7f7f7f", "xcsrr_model": "#1f77b4", "xcsrr_model_adaptive": "#ff7f0e",
          "xcsrr_reward": "#393b79", "xcsrr_table1": "#17becf", "xcsr": "#2ca02c",
          "nn": "#9467bd", "lqr": "#d62728", "oracle": "#000000", "sac": "#8c564b",
          "ppo": "#8c6d31", "constant": "#a6a61c", "feedforward": "#e377c2",
          "feedforward_ls": "#7b4173"}
#: Okabe-Ito colours for controllers without an entry in ``COLORS``.
FALLBACK = ("#E69F00", "#56B4E9", "#009E73", "#F0E442", "#0072B2", "#D55E00", "#CC79A7")
#: One marker per controller (open markers: overlapping points of two series both show).
MARKERS = {"locked": "", "xcsrr_reward": "o", "xcsrr_table1": "v", "nn": "P",
           "sac": "X", "ppo": "x", "constant": "d", "xcsrr_model": "s",
           "xcsrr_model_adaptive": "D", "xcsr": "^", "feedforward": "<",
           "feedforward_ls": ">", "lqr": "h", "oracle": "*"}
#: The order of controllers in every figure: by information class (reward only, given
#: the plant's model, given the future), learners first; locked, the baseline, last.
ORDER = ("xcsrr_reward", "xcsrr_table1", "nn", "sac", "ppo", "constant", "xcsrr_model",
         "xcsrr_model_adaptive", "xcsr", "feedforward", "feedforward_ls", "lqr", "oracle",
         "locked")
SHORT = {"moment_x": "M_z (X motor)", "moment_z": "M_x (Z motor)", "force_x": "F_x"}
AXIS_LABEL = {"moment_x": "tipping moment M_z (X motor)",
              "moment_z": "tipping moment M_x (Z motor)", "force_x": "total force F_x"}
#: Figure formats and the default resolution (dots per inch).
FORMATS = ("png", "pdf", "svg")
DPI = 150
#: The width of one print column (inches) and the text sizes (points) at that width.
COLUMN = 3.4
STYLE = {"font.size": 7.0, "axes.titlesize": 7.0, "axes.labelsize": 7.0,
         "xtick.labelsize": 6.5, "ytick.labelsize": 6.5, "legend.fontsize": 6.5,
         "figure.titlesize": 7.5, "lines.linewidth": 1.1, "lines.markersize": 3.5,
         "axes.linewidth": 0.6, "legend.frameon": False, "legend.handlelength": 2.2,
         "axes.spines.top": False, "axes.spines.right": False}
#: The smallest text in a figure (points), the rule the tests check.
MIN_FONT = 6.0
REDUCTION = "reduction (%)"
#: What a fixed controller's legend entry adds to "fixed".
FIXED_NOTE = {"oracle": ", knows the future"}
#: The colours of the torso's scene (cpp/sim/torso.cpp, Torso::scene) for the legend.
SNAPSHOT_LEGEND = (("hip sensor disc, rails", (0.35, 0.36, 0.40)),
                   ("trunk plate, column, shoulder", (0.55, 0.57, 0.62)),
                   ("mass on the X rail", (0.85, 0.25, 0.20)),
                   ("mass on the Y rail", (0.25, 0.65, 0.30)),
                   ("mass on the Z rail", (0.20, 0.40, 0.85)),
                   ("disturbance (arrow)", (0.95, 0.55, 0.05)))


def _figure(w: float = COLUMN, h: float = 2.4) -> Figure:
    fig = Figure(figsize=(w, h), dpi=100, layout="constrained")
    fig.get_layout_engine().set(w_pad=0.02, h_pad=0.02, hspace=0.04, wspace=0.04)
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Figure, path: str, dpi: int = DPI) -> str:
    """Save by the path's extension; PDF and SVG without dates and with fixed ids, so the
    same data gives the same bytes."""
    fmt = os.path.splitext(path)[1][1:].lower() or "png"
    meta = {"pdf": {"CreationDate": None, "ModDate": None}, "svg": {"Date": None}}.get(fmt)
    with matplotlib.rc_context({**STYLE, "svg.hashsalt": "xcsrr", "svg.fonttype": "path"}):
        fig.savefig(path, format=fmt, dpi=dpi, metadata=meta)
    return path


def _styled(draw):
    # Build the figure under the column's text sizes (they are read when artists are made).
    def wrapped(*args, **kwargs):
        with matplotlib.rc_context(STYLE):
            return draw(*args, **kwargs)
    wrapped.__name__, wrapped.__doc__ = draw.__name__, draw.__doc__
    return wrapped


def color(name: str) -> str:
    """The colour of controller ``name`` in every figure (a hex string)."""
    if name in COLORS:
        return COLORS[name]
    return FALLBACK[zlib.crc32(name.encode()) % len(FALLBACK)]


def marker(name: str) -> str:
    """The marker of controller ``name`` in every figure ('' for none)."""
    return MARKERS.get(name, "d")


def ordered(names) -> List[str]:
    """``names`` in the figures' order (``ORDER``; other names after it, sorted)."""
    rank = {n: i for i, n in enumerate(ORDER)}
    return sorted(dict.fromkeys(names), key=lambda n: (rank.get(n, len(ORDER)), n))


def panel_classes(out: Optional[Dict[str, Any]] = None) -> List[Tuple[str, str, List[str]]]:
    """The information classes as (key, label, members in ``ORDER``): results.json's
    ``classes`` when ``out`` has them, else the controllers' registry."""
    blocks = (out or {}).get("classes") or {}
    if blocks:
        return [(k, b["label"], ordered(b["members"])) for k, b in blocks.items()]
    from ..controllers import CLASSES, INFORMATION
    return [(k, lab, ordered(n for n, c in INFORMATION.items() if c == k))
            for k, lab in CLASSES.items()]


def _percent(ax, axis: str = "y") -> None:
    getattr(ax, f"{axis}axis").set_major_formatter(PercentFormatter(xmax=1.0, decimals=0))


def _limits(values, lo_cap: float = -1.5, hi_cap: float = 1.05) -> Tuple[float, float]:
    # A range fitted to the values (means, not bands), on 10% steps, within the caps.
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], float)
    if v.size == 0:
        return -0.1, 1.0
    lo, hi = float(v.min()), float(v.max())
    pad = max(0.05, 0.08 * (hi - lo))
    lo = max(lo_cap, np.floor((lo - pad) * 10) / 10)
    hi = min(hi_cap, np.ceil((hi + pad) * 10) / 10)
    return lo, max(hi, lo + 0.2)


def _legend_below(fig: Figure, axes, ncol: int = 2):
    # One legend for the figure, below its panels (outside them): every labelled series
    # of the axes once, in the axes' order.
    seen: Dict[str, Any] = {}
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    return fig.legend(list(seen.values()), list(seen), loc="outside lower center", ncol=ncol)


def _zero_line(ax, axis: str = "y") -> None:
    # The locked baseline: a reduction of 0 by definition.
    (ax.axhline if axis == "y" else ax.axvline)(
        0.0, color=color("locked"), lw=0.8, zorder=1, gid="locked",
        label="locked (0 by definition)")


def _series_style(name: str, learner: bool) -> Dict[str, Any]:
    # Learners: solid lines with open markers; fixed controllers: dashed, no markers;
    # the oracle dotted; later series above earlier ones, the baseline at the bottom.
    z = 3 + ORDER.index(name) * 0.01 if name in ORDER else 3.2
    if name == "oracle":
        return dict(color=color(name), ls=":", lw=1.2, zorder=z)
    if learner:
        return dict(color=color(name), ls="-", lw=1.1, marker=marker(name), ms=3.5,
                    mfc="white", mew=0.8, zorder=z)
    return dict(color=color(name), ls="--", lw=1.0, zorder=z)


@_styled
def draw_dendrogram(dd: Dict[str, Any]) -> Figure:
    """Fig. 1: the dendrogram of Table 3's actions (``figdata.dendrogram``)."""
    fig = _figure(COLUMN, 2.3)
    ax = fig.add_subplot()
    for xs, ys in zip(dd["icoord"], dd["dcoord"]):
        ax.plot(xs, ys, color="C0", lw=1.0)
    ticks = 5 + 10 * np.arange(len(dd["ivl"]))
    ax.set_xticks(ticks, [f"{lab}\n{dd['points'][int(lab) - 1, 0]:.2f}" for lab in dd["ivl"]])
    ax.set_xlabel("classifier of Table 3 (number and action)")
    ax.set_ylabel("merge distance (action units)")
    ax.set_title("Fig. 1 analogue: agglomerative clustering\nof Table 3's actions "
                 "(median linkage)")
    return fig


def dendrogram_figure(path: str, dd: Dict[str, Any], dpi: int = DPI) -> str:
    """Fig. 1, saved to ``path``."""
    return _save(draw_dendrogram(dd), path, dpi)


@_styled
def draw_threshold(th: Dict[str, Any]) -> Figure:
    """Fig. 2: number of action sets and within-set spread versus the threshold
    (``figdata.threshold_profiles``), one panel above the other."""
    fig = _figure(COLUMN, 3.4)
    ax1 = fig.add_subplot(2, 1, 1)
    ax2 = fig.add_subplot(2, 1, 2, sharex=ax1)
    ts = th["thresholds"]
    for prof, c, ls in zip(th["profiles"], ("C1", "C0"), ("-", "--")):
        ax1.plot(ts, prof["n_sets"], color=c, ls=ls, label=prof["label"])
        ax2.plot(ts, prof["mean_spread"], color=c, ls=ls, label=prof["label"])
    for ax in (ax1, ax2):
        ax.axvline(th["default"], color="0.5", ls=":", lw=1.0,
                   label=f"default threshold {th['default']:g}")
    ax1.tick_params(labelbottom=False)
    ax2.set_xlabel("threshold (scaled action units)")
    ax1.set_ylabel("action sets (count)")
    ax2.set_ylabel("within-set spread\n(weighted RMS, scaled units)")
    ax1.set_title("Fig. 2 analogue: action sets versus the threshold")
    fig.legend(*ax1.get_legend_handles_labels(), loc="outside lower center", ncol=1)
    return fig


def threshold_figure(path: str, th: Dict[str, Any], dpi: int = DPI) -> str:
    """Fig. 2, saved to ``path``."""
    return _save(draw_threshold(th), path, dpi)


@_styled
def draw_disturbances(dist: Dict[str, Any]) -> Figure:
    """Fig. 4: the torso's disturbances along X and Z (10 s), and the rig's
    (``figdata.disturbances``); the legend below the panels."""
    fig = _figure(COLUMN, 3.3)
    ax1 = fig.add_subplot(2, 1, 1)
    ax2 = fig.add_subplot(2, 1, 2, sharex=ax1)
    t, d = dist["torso"]["t"], dist["torso"]["force"]
    ax1.plot(t, d[:, 0], color="C0", label="torso, along X")
    ax1.plot(t, d[:, 2], color="C1", ls="--", label="torso, along Z")
    ax1.set_ylabel("force (N)")
    ax1.set_title(f"(a) torso: steps of 0-10 N, mean hold {dist['hold']:g} s")
    ax1.tick_params(labelbottom=False)
    t, d = dist["ballscrew"]["t"], dist["ballscrew"]["force"]
    ax2.plot(t, d[:, 0], color="C2", label="rig, along the screw")
    ax2.axhline(0.0, color="0.6", lw=0.6)
    ax2.set_ylabel("force (N)")
    ax2.set_xlabel("time (s)")
    ax2.set_title("(b) ball-screw rig: zero-impulse cycles, up to \u00b110 N")
    fig.suptitle("Fig. 4 analogue: the external forces")
    h1, l1 = ax1.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    fig.legend(h1 + h2, l1 + l2, loc="outside lower center", ncol=3, columnspacing=1.0)
    return fig


def disturbance_figure(path: str, dist: Dict[str, Any], dpi: int = DPI) -> str:
    """Fig. 4, saved to ``path``."""
    return _save(draw_disturbances(dist), path, dpi)


def _rows(names, classes) -> List[Tuple[str, List[str]]]:
    # The panels' rows: (class label, its members among names, locked left out); the
    # future class (the oracle) is a reference line in every row, not a row of its own.
    rows = []
    for key, label, members in classes:
        m = [n for n in members if n in names and n != "locked"]
        if m and key != "future":
            rows.append((label, m))
    seen = {n for _, m in rows for n in m} | {"oracle", "locked"}
    rest = [n for n in ordered(names) if n not in seen]
    if rest:
        rows.append(("other", rest))
    return rows or [("controllers", [])]


@_styled
def draw_learning_curves(curves: Dict[str, Any], title: str,
                         signals: Optional[Sequence[str]] = None,
                         classes: Optional[List[Tuple[str, str, List[str]]]] = None) -> Figure:
    """Fig. 5: reduction on the learning-curve test versus training time, one row of
    panels per information class, one column per signal; learners: mean and 95% band over
    training seeds; fixed controllers and the oracle: lines. The rows share the time
    axis, the panels of a row their y range (fitted to the means; bands beyond it are cut
    at the panel's edge). ``signals``: the columns (default: every signal)."""
    sigs = sorted({s for c in curves["controllers"].values() for s in c} |
                  {s for r in curves["reference"].values() for s in r})
    if signals is not None:
        sigs = [s for s in signals if s in sigs] or list(signals)[:1]
    sigs = sigs or ["moment_x"]
    names = set(curves["controllers"]) | set(curves["reference"])
    rows = _rows(names, classes if classes is not None else panel_classes())
    t = np.asarray(curves["t"], float)
    fig = _figure(COLUMN, 1.2 + 1.65 * len(rows))
    axes = np.empty((len(rows), len(sigs)), dtype=object)
    first = None
    for r, (label, members) in enumerate(rows):
        means: List[float] = []
        for c, sig in enumerate(sigs):
            ax = fig.add_subplot(len(rows), len(sigs), r * len(sigs) + c + 1, sharex=first,
                                 sharey=axes[r, 0] if c else None)
            first = first or ax
            axes[r, c] = ax
            for name in members + ["oracle"]:
                cc = curves["controllers"].get(name, {}).get(sig)
                ref = curves["reference"].get(name, {}).get(sig)
                if cc is not None:
                    m = np.asarray(cc["mean"], float)
                    lo, hi = np.asarray(cc["lo"], float), np.asarray(cc["hi"], float)
                    ax.fill_between(t[:len(m)], lo, hi, color=color(name), alpha=0.15, lw=0,
                                    zorder=2, gid=name)
                    ax.plot(t[:len(m)], m, gid=name, label=name,
                            **_series_style(name, True))
                    means += [float(x) for x in m]
                elif ref is not None:
                    ax.axhline(ref, gid=name, label=f"{name} (fixed{FIXED_NOTE.get(name, '')})",
                               **_series_style(name, False))
                    means.append(float(ref))
            ax.set_title(label if len(sigs) == 1 or r else f"{SHORT.get(sig, sig)}\n{label}")
            _percent(ax)
            if c == 0:
                ax.set_ylabel((SHORT.get(sig, sig) + " " if len(sigs) == 1 else "") + REDUCTION)
            else:
                ax.tick_params(labelleft=False)
            if r == len(rows) - 1:
                ax.set_xlabel("training time (s)")
            else:
                ax.tick_params(labelbottom=False)
        lo, hi = _limits(means)
        axes[r, 0].set_ylim(lo, hi)
        if lo < 0.0 < hi:
            for ax in axes[r]:
                _zero_line(ax)
    _legend_below(fig, axes.ravel())
    fig.suptitle(title)
    return fig


def learning_curve_figure(path: str, curves: Dict[str, Any], title: str,
                          signals: Optional[Sequence[str]] = None, dpi: int = DPI,
                          classes: Optional[List[Tuple[str, str, List[str]]]] = None) -> str:
    """Fig. 5 (``draw_learning_curves``), saved to ``path``."""
    return _save(draw_learning_curves(curves, title, signals, classes), path, dpi)


@_styled
def draw_rig(traces: Dict[str, Dict[str, Any]], dt: float) -> Figure:
    """Fig. 6: the rig's total force on the first test sequence: (a) the whole sequence,
    locked against the headline learner (training seed 0); (b) 2 s around the largest
    disturbance, every traced controller. ``dt``: the control step; ``traces``:
    {name: {"force_x": [...], "peak_step": k}}. The peaks over all test sequences are
    the report's (its caption and table), not read off one trace."""
    fig = _figure(COLUMN, 3.9)
    ax1 = fig.add_subplot(2, 1, 1)
    ax2 = fig.add_subplot(2, 1, 2)
    names = ordered(traces)
    lead = next((n for n in ("xcsrr_model", "xcsrr_reward") if n in traces), None)
    ref = np.abs(np.asarray(traces["locked"]["force_x"])) if "locked" in traces else \
        np.zeros(1)
    k = int(traces[names[0]].get("peak_step", 0)) if names else 0
    lim = 1.15 * max(float(ref.max()), PAPER_PEAK)
    for name in names:
        f = np.asarray(traces[name]["force_x"], float)
        t = dt * np.arange(len(f))
        base = name == "locked"
        style = (dict(color=color(name), lw=2.4, zorder=1) if base else
                 dict(color=color(name), lw=0.9, ls="--" if name == "lqr" else "-",
                      zorder=2 + (name == lead)))
        clipped = float(np.max(np.abs(f))) > lim
        label = name + (" (training seed 0)" if name == lead else "") + \
            (" (beyond the axis: cut)" if clipped else "")
        if base or name == lead:
            ax1.plot(t, f, gid=name, **style)
        ax2.plot(t, f, gid=name, label=label, **style)
    for ax in (ax1, ax2):
        ax.axhline(PAPER_PEAK, color="0.35", ls=":", lw=0.9, zorder=0)
        ax.axhline(-PAPER_PEAK, color="0.35", ls=":", lw=0.9, zorder=0)
        ax.set_ylim(-lim, lim)
        ax.set_ylabel("total force (N)")
        ax.set_xlabel("time (s)")
    t0 = max(0.0, dt * k - 1.0)
    ax2.set_xlim(t0, t0 + 2.0)
    ax1.set_title("(a) test sequence 1 (10 s): locked and " + (lead or "-"))
    ax2.set_title("(b) 2 s around its largest disturbance")
    fig.suptitle("Fig. 6 analogue: ball-screw rig, force on the sensor")
    h, lab = ax2.get_legend_handles_labels()
    h.append(Line2D([], [], color="0.35", ls=":", lw=0.9))
    lab.append(f"\u00b1{PAPER_PEAK:g} N: the paper's peak")
    fig.legend(h, lab, loc="outside lower center", ncol=2)
    return fig


def rig_figure(path: str, traces: Dict[str, Dict[str, Any]], dt: float,
               peaks: Optional[Dict[str, Any]] = None, dpi: int = DPI) -> str:
    """Fig. 6 (``draw_rig``), saved to ``path``; ``peaks`` is accepted for callers of
    earlier versions and unused (the report states the peaks)."""
    return _save(draw_rig(traces, dt), path, dpi)


def _bar_groups(names, classes) -> List[Tuple[str, List[str]]]:
    groups = []
    for _, label, members in classes:
        m = [n for n in members if n in names and n != "locked"]
        if m:
            groups.append((label, m))
    seen = {n for _, m in groups for n in m} | {"locked"}
    rest = [n for n in ordered(names) if n not in seen]
    return groups + ([("other", rest)] if rest else [])


@_styled
def draw_bars(out: Dict[str, Any],
              classes: Optional[List[Tuple[str, str, List[str]]]] = None) -> Figure:
    """Every controller's headline reductions on the torso's final test, tipping moment
    and force, with their 95% intervals (two-level bootstrap for learners, over test
    sequences for the rest), grouped by information class; locked is the zero line.
    A tick label carries the M_z value as the report prints it (``protocol.percent``)."""
    classes = classes if classes is not None else panel_classes(out)
    tab_m, tab_f = out.get("controllers", {}), out.get("force_reduction", {})
    groups = _bar_groups(set(tab_m) | set(tab_f), classes)
    ys, labels, pos, y = [], [], {}, 0.0
    for label, members in groups:
        ys.append(y)
        labels.append(label)
        y += 1.0
        for n in members:
            pos[n] = y
            ys.append(y)
            labels.append(n)
            y += 1.0
        y += 0.4
    fig = _figure(COLUMN, 0.9 + 0.155 * len(ys))
    gs = fig.add_gridspec(1, 2, width_ratios=(1.45, 1.0))
    ax1 = fig.add_subplot(gs[0])
    ax2 = fig.add_subplot(gs[1], sharey=ax1)
    top = {}
    for ax, tab, title in ((ax1, tab_m, "(a) moment M_z"), (ax2, tab_f, "(b) force F_x")):
        hi_end = 0.0
        for n, yy in pos.items():
            st = tab.get(n)
            if not st or st.get("mean") is None:
                continue
            m = float(st["mean"])
            lo, hi = st.get("ci95") or (None, None)
            lo, hi = (m, m) if lo is None else (float(lo), float(hi))
            ax.barh(yy, m, height=0.7, color=color(n), gid=n, zorder=2)
            ax.errorbar(m, yy, xerr=[[m - lo], [hi - m]], fmt="none", ecolor="0.15",
                        elinewidth=0.8, capsize=2, zorder=3, gid=n)
            hi_end = max(hi_end, hi, m)
        ax.axvline(0.0, color=color("locked"), lw=0.8, zorder=1, gid="locked")
        _percent(ax, "x")
        ax.set_title(title)
        ax.set_xlabel("reduction (%)")
        ax.grid(axis="x", color="0.9", lw=0.5, zorder=0)
        top[ax] = hi_end
    ax1.axvline(PAPER_REDUCTION, color=color("xcsrr_model"), ls=":", lw=1.0, zorder=1,
                label=f"the paper's xcsrr, {PAPER_REDUCTION:.0%}")
    ax1.axvline(PAPER_NN_REDUCTION, color=color("nn"), ls="-.", lw=1.0, zorder=1,
                label=f"the paper's neural network, {PAPER_NN_REDUCTION:.0%}")
    ax1.set_xlim(min(0.0, ax1.get_xlim()[0]), max(1.0, top[ax1] + 0.05))
    # A controller's tick label carries its M_z value, as the report prints it.
    ax1.set_yticks(ys, [f"{n}  {percent(tab_m[n]['mean'])}" if n in pos and
                        (tab_m.get(n) or {}).get("mean") is not None else n for n in labels])
    for tick, lab in zip(ax1.get_yticklabels(), labels):
        if lab not in pos:
            tick.set_fontweight("bold")
            tick.set_fontstyle("italic")
    ax1.tick_params(axis="y", length=0)
    ax2.tick_params(axis="y", labelleft=False, length=0)
    ax1.set_ylim(y - 0.2, -0.8)
    fig.suptitle("Torso, final test: reduction, mean and 95% interval")
    fig.legend(*ax1.get_legend_handles_labels(), loc="outside lower center", ncol=1)
    return fig


def bar_figure(path: str, out: Dict[str, Any], dpi: int = DPI) -> str:
    """The bar chart (``draw_bars``), saved to ``path``."""
    return _save(draw_bars(out), path, dpi)


@_styled
def draw_timescale(ts: Dict[str, Any],
                   classes: Optional[List[Tuple[str, str, List[str]]]] = None,
                   fixed: Sequence[str] = ()) -> Figure:
    """Every controller's tipping-moment reduction versus the disturbances' mean hold
    time, one panel per information class (the oracle in each), means with their 95%
    intervals, the series side by side at each hold so that every one shows; ``fixed``:
    the controllers that do not learn online (dashed, as in the learning curves)."""
    names = set(ts["controllers"])
    rows = _rows(names, classes if classes is not None else panel_classes())
    h = np.asarray(ts["holds"], float)
    fig = _figure(COLUMN, 1.2 + 1.65 * len(rows))
    first, axes = None, []
    for r, (label, members) in enumerate(rows):
        ax = fig.add_subplot(len(rows), 1, r + 1, sharex=first)
        first = first or ax
        axes.append(ax)
        series = [n for n in members + ["oracle"] if n in ts["controllers"]]
        means: List[float] = []
        for i, name in enumerate(series):
            c = ts["controllers"][name]
            m = np.array([np.nan if v is None else v for v in c["mean"]], float)
            lo = np.array([np.nan if v[0] is None else v[0] for v in c["ci95"]], float)
            hi = np.array([np.nan if v[1] is None else v[1] for v in c["ci95"]], float)
            x = h * 10 ** (0.022 * (i - 0.5 * (len(series) - 1)))
            st = _series_style(name, name not in fixed)
            st.update(marker=marker(name), ms=4.5 if name == "oracle" else 3.5, mfc="white",
                      mew=0.8)
            ax.errorbar(x, m, yerr=[m - lo, hi - m], ecolor=color(name), elinewidth=0.7,
                        capsize=0, gid=name, label=name, **st)
            means += [float(v) for v in m if np.isfinite(v)]
        ax.set_xscale("log")
        ax.minorticks_off()
        ax.set_xticks(h, [f"{v:g}" for v in h])
        lo, hi = _limits(means)
        ax.set_ylim(lo, hi)
        if lo < 0.0 < hi:
            _zero_line(ax)
        _percent(ax)
        ax.set_ylabel("M_z " + REDUCTION)
        ax.set_title(label)
        if r == len(rows) - 1:
            ax.set_xlabel("mean hold time of the disturbance steps (s)")
        else:
            ax.tick_params(labelbottom=False)
    _legend_below(fig, axes)
    fig.suptitle("Torso: reduction versus the disturbances' time scale")
    return fig


def timescale_figure(path: str, ts: Dict[str, Any], dpi: int = DPI,
                     classes: Optional[List[Tuple[str, str, List[str]]]] = None,
                     fixed: Sequence[str] = ()) -> str:
    """The time-scale figure (``draw_timescale``), saved to ``path``."""
    return _save(draw_timescale(ts, classes, fixed), path, dpi)


@_styled
def draw_snapshot(snap: Dict[str, Any]) -> Figure:
    """The torso render (``figdata.figure_data``'s ``snapshot``: an RGB image and what it
    shows) with a title and, below it, a legend of its parts."""
    from matplotlib.patches import Patch
    img = np.asarray(snap["image"])
    h, w = img.shape[:2]
    fig = _figure(COLUMN, COLUMN * h / w + 0.8)
    ax = fig.add_subplot()
    ax.imshow(img, interpolation="antialiased")
    ax.set_axis_off()
    fig.suptitle(snap["title"])
    handles = [Patch(facecolor=c, edgecolor="0.2", lw=0.5, label=lab)
               for lab, c in SNAPSHOT_LEGEND]
    fig.legend(handles=handles, loc="outside lower center", ncol=2, columnspacing=0.8,
               handlelength=1.2, fontsize=6)
    return fig


def snapshot_figure(path: str, snap: Dict[str, Any], dpi: int = DPI) -> str:
    """The torso snapshot (``draw_snapshot``), saved to ``path``."""
    return _save(draw_snapshot(snap), path, dpi)


#: The figures' file names (without the format's extension) by their key in
#: ``make_all``'s result, in the report's order.
FILES = {"bars": "bars", "fig5_torso_x": "fig5_torso_x", "fig5_torso_xz": "fig5_torso_xz",
         "timescale": "timescale", "fig6_ballscrew": "fig6_ballscrew",
         "fig6_ballscrew_learning": "fig6_ballscrew_learning",
         "fig1_dendrogram": "fig1_dendrogram", "fig2_threshold": "fig2_threshold",
         "fig4_disturbances": "fig4_disturbances", "snapshot": "torso_snapshot"}
#: The learning-curve figures: results.json's key, title and columns (signals). With the
#: X motor only, M_x (moment_z) is zero by physics: no column for it.
CURVES = {"fig5_torso_x": ("torso_x", "Fig. 5 analogue: torso, X motor (the paper's "
                                      "setting),\nlearning curves", ("moment_x",)),
          "fig5_torso_xz": ("torso_xz", "Fig. 5 analogue: torso, X and Z motors,\n"
                                        "learning curves", None),
          "fig6_ballscrew_learning": ("ballscrew", "Ball-screw rig: learning curves\n"
                                                   "(Fig. 5's protocol on the rig)",
                                      ("force_x",))}


def draw_all(out: Dict[str, Any], data: Dict[str, Any]) -> Dict[str, Figure]:
    """Every figure of results.json's content ``out`` and the figure data ``data``
    (``figdata.figure_data``), unsaved, by ``FILES``' keys."""
    classes = panel_classes(out)
    figs = {"bars": draw_bars(out, classes)}
    lc = out["learning_curves"]
    for key, (name, title, sigs) in CURVES.items():
        figs[key] = draw_learning_curves(lc[name], title, sigs, classes)
    figs["timescale"] = draw_timescale(out["timescale"], classes,
                                       fixed=tuple(lc["torso_x"]["reference"]))
    figs["fig6_ballscrew"] = draw_rig(data["rig_traces"], data["dt"])
    figs["fig1_dendrogram"] = draw_dendrogram(data["dendrogram"])
    figs["fig2_threshold"] = draw_threshold(data["threshold"])
    figs["fig4_disturbances"] = draw_disturbances(data["disturbances"])
    figs["snapshot"] = draw_snapshot(data["snapshot"])
    return {k: figs[k] for k in FILES}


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
    paths = {}
    for key, fig in draw_all(out, data).items():
        paths[key] = _save(fig, os.path.join(fdir, f"{FILES[key]}.{fmt}"), dpi)
    return {k: os.path.relpath(v, out_dir) for k, v in paths.items()}


__all__ = ["make_all", "draw_all", "color", "marker", "ordered", "panel_classes", "COLORS",
           "MARKERS", "ORDER", "FILES", "CURVES", "FORMATS", "DPI", "COLUMN", "MIN_FONT",
           "dendrogram_figure", "threshold_figure", "disturbance_figure",
           "learning_curve_figure", "rig_figure", "bar_figure", "timescale_figure",
           "snapshot_figure", "draw_dendrogram", "draw_threshold", "draw_disturbances",
           "draw_learning_curves", "draw_rig", "draw_bars", "draw_timescale",
           "draw_snapshot"]
