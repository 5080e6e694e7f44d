# SPDX-License-Identifier: MIT
"""The figures' rules, checked on the committed results (docs/results/results.json): one
print column wide with readable text inside the figure, legends and labels off the data,
every series drawn and told apart, the numbers a figure prints the report's, a caption for
each figure."""

import json
import re
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")
pytest.importorskip("scipy")

from matplotlib.collections import Collection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402
from matplotlib.text import Text  # noqa: E402
from matplotlib.transforms import Bbox  # noqa: E402
from xcsrr.experiment import figdata, figures, report  # noqa: E402

RESULTS = Path(__file__).resolve().parents[1] / "docs" / "results" / "results.json"


@pytest.fixture(scope="module")
def drawn():
    out = json.loads(RESULTS.read_text())
    data = figdata.figure_data(out)
    figs = figures.draw_all(out, data)
    for fig in figs.values():
        fig.canvas.draw()
    paths = {k: f"figures/{v}.png" for k, v in figures.FILES.items()}
    return out, data, figs, report.render(out, paths)


def _ticklabels(fig):
    # Tick labels a draw shows: those of ticks within their axes' span.
    r = fig.canvas.get_renderer()
    out = {}
    for ax in fig.axes:
        for axis, lo, hi, k in ((ax.xaxis, ax.bbox.x0, ax.bbox.x1, 0),
                                (ax.yaxis, ax.bbox.y0, ax.bbox.y1, 1)):
            for t in axis.get_ticklabels():
                c = t.get_window_extent(r).get_points().mean(axis=0)[k]
                out[id(t)] = ax.axison and lo - 1 <= c <= hi + 1
    return out


def _texts(fig, ticks=True):
    # The texts a draw shows (tick labels only when ``ticks``, and only those drawn).
    shown = _ticklabels(fig)
    return [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()
            and shown.get(id(t), True) and (ticks or id(t) not in shown)]


def _data_paths(ax):
    # Every data artist of the axes as display-space paths, with whether it is filled.
    for a in ax.get_children():
        if not a.get_visible():
            continue
        if isinstance(a, Line2D):
            yield a.get_transform().transform_path(a.get_path()), False, a
        elif isinstance(a, Collection):
            for p in a.get_paths():
                yield a.get_transform().transform_path(p), True, a
        elif isinstance(a, Rectangle) and a is not ax.patch:
            yield a.get_transform().transform_path(a.get_path()), True, a


def test_every_figure_is_one_column_wide_with_readable_text_inside_it(drawn):
    _, _, figs, _ = drawn
    assert set(figs) == set(figures.FILES)
    for name, fig in figs.items():
        w, _ = fig.get_size_inches()
        assert w <= figures.COLUMN + 1e-9, name
        box = fig.bbox
        r = fig.canvas.get_renderer()
        for t in _texts(fig):
            assert t.get_fontsize() >= figures.MIN_FONT, (name, t.get_text())
            e = t.get_window_extent(r)
            assert (e.x0 >= box.x0 - 1 and e.x1 <= box.x1 + 1 and e.y0 >= box.y0 - 1
                    and e.y1 <= box.y1 + 1), (name, t.get_text(), e, box)


def test_no_legend_lies_over_data(drawn):
    _, _, figs, _ = drawn
    for name, fig in figs.items():
        r = fig.canvas.get_renderer()
        legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
        for leg in legends:
            lb = leg.get_window_extent(r)
            for ax in fig.axes:
                # Data are clipped to their axes: only the legend's part inside them counts.
                inside = Bbox.intersection(lb, ax.bbox)
                if inside is None:
                    continue
                for path, filled, a in _data_paths(ax):
                    assert not path.intersects_bbox(inside, filled=filled), (name, a)


def test_the_overlap_check_catches_a_legend_over_the_data(drawn):
    # The check above, on a figure whose legend is put back over its lines.
    out, _, _, _ = drawn
    fig = figures.draw_learning_curves(out["learning_curves"]["torso_x"], "t", ("moment_x",))
    ax = fig.axes[0]
    leg = ax.legend(loc="center")
    fig.canvas.draw()
    inside = Bbox.intersection(leg.get_window_extent(fig.canvas.get_renderer()), ax.bbox)
    assert any(p.intersects_bbox(inside, filled=f) for p, f, _ in _data_paths(ax))


def _gids(fig, kind=Line2D):
    return {a.get_gid() for a in fig.findobj(kind) if a.get_gid()}


def test_every_series_is_drawn(drawn):
    out, data, figs, _ = drawn
    for key, (name, _, _) in figures.CURVES.items():
        cv = out["learning_curves"][name]
        want = set(cv["controllers"]) | set(cv["reference"])
        assert want <= _gids(figs[key]), (key, want - _gids(figs[key]))
    assert set(out["timescale"]["controllers"]) <= _gids(figs["timescale"])
    assert set(data["rig_traces"]) <= _gids(figs["fig6_ballscrew"])
    bars = _gids(figs["bars"], Rectangle)
    assert set(out["controllers"]) - {"locked"} <= bars and "locked" in _gids(figs["bars"])


def test_series_in_one_panel_look_different_and_every_one_has_a_legend_entry(drawn):
    _, _, figs, _ = drawn
    for key in list(figures.CURVES) + ["timescale", "fig6_ballscrew"]:
        fig = figs[key]
        labels = set()
        for leg in fig.legends:
            labels |= {t.get_text() for t in leg.get_texts()}
        for ax in fig.axes:
            looks = {}
            for ln in ax.get_lines():
                g = ln.get_gid()
                if not g or ln.get_label().startswith("_"):
                    continue
                look = (ln.get_color(), ln.get_linestyle(), ln.get_marker(), ln.get_linewidth())
                assert looks.setdefault(look, g) == g, (key, g, looks[look])
                assert any(lab.split(" ")[0] == g for lab in labels), (key, g)


def test_one_palette_one_order_across_figures(drawn):
    _, _, figs, _ = drawn
    from matplotlib.colors import to_hex
    for key, fig in figs.items():
        for ln in fig.findobj(Line2D):
            g = ln.get_gid()
            if g in figures.COLORS and not ln.get_label().startswith("_"):
                assert ln.get_color() == figures.color(g), (key, g)
        for p in fig.findobj(Rectangle):
            if p.get_gid() in figures.COLORS:
                assert to_hex(p.get_facecolor()) == figures.color(p.get_gid()), key
    # The legends list controllers in ORDER (the locked baseline aside).
    for key in list(figures.CURVES) + ["timescale"]:
        names = [t.get_text().split(" ")[0] for leg in figs[key].legends
                 for t in leg.get_texts()]
        names = [n for n in names if n in figures.ORDER and n not in ("locked", "oracle")]
        assert names == figures.ordered(names), (key, names)


def test_numbers_in_figures_are_the_reports(drawn):
    out, _, figs, text = drawn
    pattern = re.compile(r"-?\d+(?:\.\d+)?(?: ?%| N\b)")
    found = 0
    for key, fig in figs.items():
        # What a figure states: its titles, legends and labels (the axes' scales aside).
        ticks = {id(t) for ax in fig.axes for t in ax.get_xticklabels() + ax.get_yticklabels()
                 if not re.search("[a-z]", t.get_text())}
        for t in _texts(fig):
            if id(t) in ticks:
                continue
            for num in pattern.findall(t.get_text()):
                found += 1
                assert num in text, (key, num, t.get_text())
    # The bar chart carries every controller's headline value, as the table prints it.
    ticks = {t.get_text() for ax in figs["bars"].axes for t in ax.get_yticklabels()}
    for n, st in out["controllers"].items():
        if n != "locked":
            assert f"{n}  {report.percent(st['mean'])}" in ticks
            assert f"| {n} | {report.percent(st['mean'])} [" in text
    assert found >= len(out["controllers"])


def test_every_figure_has_a_caption_that_explains_what_looks_odd(drawn):
    out, _, _, text = drawn
    caps = report.captions(out)
    assert set(figures.FILES) <= set(caps)
    for key, name in figures.FILES.items():
        i = text.index(f"(figures/{name}.png)")
        assert caps[key] in text[i:i + len(caps[key]) + 200], key
    assert "At t = 0" in caps["fig5_torso_x"]
    # On the rig the oracle is below the learners, and the caption says why.
    assert "oracle lies below the learners" in caps["fig6_ballscrew_learning"]
    # The rig's peaks in the caption are the table's.
    for n in ("locked", "xcsrr_model", "oracle"):
        pk = f"{out['ballscrew']['peak'][n]['mean']:.2f} N"
        assert pk in caps["fig6_ballscrew"] and f"| {n} |" in text and pk in text


def test_titles_say_what_the_figures_are(drawn):
    _, _, figs, _ = drawn
    sup = {k: (f.get_suptitle() or " ".join(ax.get_title() for ax in f.axes))
           for k, f in figs.items()}
    assert "Fig. 5 analogue" in sup["fig5_torso_x"] and "Fig. 5 analogue" in sup["fig5_torso_xz"]
    assert "Fig. 6 analogue" in sup["fig6_ballscrew"] and "rig" in sup["fig6_ballscrew"]
    assert sup["fig6_ballscrew_learning"].startswith("Ball-screw rig")
    assert "0-10 N" not in figs["fig4_disturbances"].get_suptitle()
    # Every axis of a plot has a unit or a percent scale.
    for key, fig in figs.items():
        for ax in fig.axes:
            if not ax.axison:
                continue
            for lab in (ax.get_xlabel(), ax.get_ylabel()):
                assert not lab or re.search(r"\((?:.*units?.*|s|N|%|count)\)", lab) or \
                    "classifier" in lab, (key, lab)


def test_the_snapshot_fills_its_frame_and_shows_the_arrow(drawn):
    out, data, _, _ = drawn
    from xcsrr import render
    img = np.asarray(data["snapshot"]["image"]).astype(int)
    h, w = img.shape[:2]
    assert (w, h) == figdata.SNAPSHOT_SIZE
    # Every part of the robot in the frame, spanning nearly its width or its height.
    scene = figdata._arrow_in_view(np.asarray(out["figure_inputs"]["torso_scene"], float),
                                   figdata.ARROW_SCALE / 0.04)
    px = render.project(figdata.snapshot_camera(scene),
                        render._scene_points(render.scene_arrays(scene), corners=True), w, h)
    assert px.min() >= -0.5 and px[:, 0].max() <= w + 0.5 and px[:, 1].max() <= h + 0.5
    assert max(np.ptp(px[:, 0]) / w, np.ptp(px[:, 1]) / h) > 0.9
    # The arrow's orange, clearly visible (the scene's colour 0.95, 0.55, 0.05).
    orange = (np.abs(img - [242, 140, 13]).sum(axis=2) < 90).sum()
    assert orange > 0.004 * img.shape[0] * img.shape[1], orange
    # Antialiased: many levels of grey on the edges, not the two of an aliased render.
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 2000


def test_the_arrow_is_moved_along_its_line_of_action_out_of_the_shoulder_bar():
    from xcsrr.render import KINDS
    out = json.loads(RESULTS.read_text())
    scene = np.asarray(out["figure_inputs"]["torso_scene"], float)
    moved = figdata._arrow_in_view(scene, 1.5)
    a0, a1 = scene[scene[:, 0] == KINDS["arrow"]][0], moved[moved[:, 0] == KINDS["arrow"]][0]
    v0, v1 = a0[13:16], a1[13:16]
    np.testing.assert_allclose(v1, 1.5 * v0)
    tip0, tip1 = a0[1:4] + v0, a1[1:4] + v1
    w = v0 / np.linalg.norm(v0)
    off = tip1 - tip0
    np.testing.assert_allclose(off, np.dot(off, w) * w, atol=1e-12)  # on the same line
    assert np.dot(off, w) < 0  # moved back, towards where the push comes from
    for b in scene[scene[:, 0] == KINDS["box"]]:
        p = b[4:13].reshape(3, 3).T @ (tip1 - b[1:4])
        assert np.any(np.abs(p) > 0.5 * np.abs(b[13:16]))
    # Everything else is untouched.
    keep = scene[:, 0] != KINDS["arrow"]
    np.testing.assert_array_equal(moved[keep], scene[keep])
