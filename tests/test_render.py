# SPDX-License-Identifier: MIT
import struct
import subprocess
import sys
import threading
import zlib

import numpy as np
import pytest
from xcsrr import render as R

W, H = 320, 240
BG = (0.2, 0.4, 0.6)
BG8 = np.array([round(c * 255) for c in BG], dtype=np.uint8)
RED = (1.0, 0.0, 0.0, 1.0)
# Looks along -Z at the point (0, 0, 0) from 3 m, Y up: image right = +X, image up = +Y.
FRONT = R.Camera(eye=(0, 0, 3), target=(0, 0, 0), up=(0, 1, 0), fovy_deg=45)


def plain_renderer(w=W, h=H):
    r = R.Renderer(w, h)
    r.background = BG
    g = r.ground
    g.visible = False
    r.ground = g
    return r


def box(pos=(0, 0, 0), size=(0.6, 0.6, 0.6), rgba=RED):
    return {"kind": "box", "pos": pos, "size": size, "rgba": rgba}


def is_red(img):
    px = img.astype(int)
    return (px[..., 0] > 150) & (px[..., 1] < 60) & (px[..., 2] < 60)


def is_bg(img):
    return np.all(img == BG8, axis=-1)


def test_red_box_in_front_is_red_in_the_middle_and_background_elsewhere():
    img = R.render_scene([box()], FRONT, renderer=plain_renderer())
    assert img.shape == (H, W, 3) and img.dtype == np.uint8
    assert is_red(img[H // 2 - 10 : H // 2 + 10, W // 2 - 10 : W // 2 + 10]).all()
    for corner in (img[:20, :20], img[:20, -20:], img[-20:, :20], img[-20:, -20:]):
        assert is_bg(corner).all()
    # The box covers a central patch only: about 0.6 m of the 2.49 m visible height.
    frac = is_red(img).mean()
    assert 0.03 < frac < 0.2


def test_empty_scene_is_background_only():
    img = R.render_scene([], FRONT, renderer=plain_renderer())
    assert is_bg(img).all()


@pytest.mark.parametrize("w,h", [(320, 240), (400, 300), (641, 97)])
def test_image_shape_and_dtype_follow_the_renderer(w, h):
    r = R.Renderer(w, h)
    assert (r.width, r.height) == (w, h)
    img = R.render_scene([box()], FRONT, renderer=r)
    assert img.shape == (h, w, 3) and img.dtype == np.uint8 and img.flags.c_contiguous
    shared = R.render_scene([box()], FRONT, width=w, height=h)
    assert shared.shape == (h, w, 3)


def red_centroid(img):
    rows, cols = np.nonzero(is_red(img))
    assert rows.size > 50
    return rows.mean(), cols.mean()


def test_top_row_first_and_right_is_right():
    r = plain_renderer()
    high = red_centroid(R.render_scene([box((0, 0.7, 0), (0.3, 0.3, 0.3))], FRONT, renderer=r))
    low = red_centroid(R.render_scene([box((0, -0.7, 0), (0.3, 0.3, 0.3))], FRONT, renderer=r))
    right = red_centroid(R.render_scene([box((0.7, 0, 0), (0.3, 0.3, 0.3))], FRONT, renderer=r))
    assert high[0] < H / 2 - 30 and low[0] > H / 2 + 30
    assert right[1] > W / 2 + 30


@pytest.mark.parametrize(
    "prim",
    [
        {"kind": "sphere", "pos": (0, 0, 0), "size": (0.3, 0, 0)},
        # A cylinder along Z seen end on, then one turned to lie along X.
        {"kind": "cylinder", "pos": (0, 0, 0), "size": (0.3, 0.5, 0)},
        {
            "kind": "cylinder",
            "pos": (0, 0, 0),
            "rot": [[0, 0, 1], [0, 1, 0], [-1, 0, 0]],
            "size": (0.1, 1.2, 0),
        },
        {
            "kind": "box",
            "pos": (0, 0, 0),
            "rot": [[0.8, -0.6, 0], [0.6, 0.8, 0], [0, 0, 1]],
            "size": (0.5, 0.2, 0.2),
        },
    ],
)
def test_every_kind_draws_at_its_place(prim):
    img = R.render_scene([dict(prim, rgba=RED)], FRONT, renderer=plain_renderer())
    assert is_red(img[H // 2 - 3 : H // 2 + 3, W // 2 - 3 : W // 2 + 3]).all()
    assert is_bg(img[:10]).all()


def test_arrow_runs_from_tail_to_head_with_a_wider_head():
    arrow = {
        "kind": "arrow",
        "pos": (-0.8, 0, 0),
        "rot": np.zeros((3, 3)),
        "size": (1.6, 0, 0),
        "rgba": RED,
    }
    red = is_red(R.render_scene([arrow], FRONT, renderer=plain_renderer()))
    cols = np.nonzero(red.any(axis=0))[0]
    # 1.6 m of the 3.31 m visible width at 3 m is about 155 px, centred.
    assert abs((cols.min() + cols.max()) / 2 - W / 2) < 4
    assert 145 < cols.max() - cols.min() < 165
    thickness = red.sum(axis=0)
    assert thickness[cols.max() - 8] > 1.5 * thickness[cols.min() + 20]


def test_translucent_primitive_blends_with_the_background():
    half_red = box(rgba=(1.0, 0.0, 0.0, 0.5))
    px = R.render_scene([half_red], FRONT, renderer=plain_renderer())[H // 2, W // 2].astype(int)
    assert px[0] > BG8[0] + 40
    # Two surfaces (front and back) each keep half of what lies behind them.
    assert 0.15 * BG8[2] < px[2] < 0.6 * BG8[2]


def test_ground_grid_is_drawn_on_the_y_plane_when_visible():
    cam = R.Camera(eye=(0, 3, 0.01), target=(0, 0, 0), up=(0, 0, -1), fovy_deg=60)
    on = R.Renderer(W, H)
    on.background = BG
    off = plain_renderer()
    grid = ~is_bg(R.render_scene([], cam, renderer=on))
    assert 0.02 < grid.mean() < 0.4
    assert is_bg(R.render_scene([], cam, renderer=off)).all()
    g = on.ground
    assert g.up_axis == 1 and g.visible


def test_two_renderers_do_not_interfere():
    a, b = plain_renderer(), plain_renderer(400, 300)
    b.background = (1.0, 1.0, 1.0)
    scene_a = [box()]
    scene_b = [{"kind": "sphere", "pos": (0.5, 0.5, 0), "size": (0.2, 0, 0), "rgba": (0, 0, 1, 1)}]
    ref_a = R.render_scene(scene_a, FRONT, renderer=a)
    ref_b = R.render_scene(scene_b, FRONT, renderer=b)
    for _ in range(3):
        assert np.array_equal(R.render_scene(scene_b, FRONT, renderer=b), ref_b)
        assert np.array_equal(R.render_scene(scene_a, FRONT, renderer=a), ref_a)
    # A third renderer created and destroyed in between changes nothing.
    c = plain_renderer(320, 240)
    R.render_scene(scene_b, FRONT, renderer=c)
    del c
    assert np.array_equal(R.render_scene(scene_a, FRONT, renderer=a), ref_a)
    assert np.all(ref_b[0, 0] == 255) and np.all(ref_a[0, 0] == BG8)


def test_renderers_used_from_threads_give_the_same_images():
    scenes = [[box()], [box((0, 0.7, 0), (0.3, 0.3, 0.3))]]
    renderers = [plain_renderer(), plain_renderer()]
    refs = [R.render_scene(s, FRONT, renderer=r) for s, r in zip(scenes, renderers)]
    bad = []

    def work(i):
        for _ in range(20):
            if not np.array_equal(R.render_scene(scenes[i], FRONT, renderer=renderers[i]), refs[i]):
                bad.append(i)

    threads = [threading.Thread(target=work, args=(i,)) for i in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert bad == []


def test_scene_forms_agree():
    prims = [
        R.Primitive(R.PrimitiveKind.Box, (0, 0, 0), size=(0.6, 0.6, 0.6), rgba=RED),
        R.Primitive(R.PrimitiveKind.Sphere, (0.6, 0.6, 0), size=(0.2, 0, 0), rgba=(0, 1, 0, 1)),
    ]
    arrays = {
        "kind": np.array([0, 1]),
        "pos": [[0, 0, 0], [0.6, 0.6, 0]],
        "rot": np.stack([np.eye(3)] * 2),
        "size": [[0.6, 0.6, 0.6], [0.2, 0, 0]],
        "rgba": [RED, (0, 1, 0, 1)],
    }
    r = plain_renderer()
    ref = r.render(prims, FRONT)
    assert np.array_equal(R.render_scene(prims, FRONT, renderer=r), ref)
    assert np.array_equal(R.render_scene(arrays, FRONT, renderer=r), ref)
    assert np.array_equal(
        R.render_scene(
            [box(), {"kind": 1, "pos": (0.6, 0.6, 0), "size": (0.2, 0, 0), "rgba": (0, 1, 0, 1)}],
            FRONT,
            renderer=r,
        ),
        ref,
    )


def _unfilter(raw, h, stride, bpp):
    # PNG's five row filters (None, Sub, Up, Average, Paeth), undone row by row.
    out = np.zeros((h, stride), dtype=np.uint8)
    prev = [0] * stride
    for y in range(h):
        f, row = raw[y, 0], [int(v) for v in raw[y, 1:]]
        assert f in (0, 1, 2, 3, 4), f
        for x in range(stride):
            a = row[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                row[x] = (row[x] + a) & 0xFF
            elif f == 2:
                row[x] = (row[x] + b) & 0xFF
            elif f == 3:
                row[x] = (row[x] + (a + b) // 2) & 0xFF
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                row[x] = (row[x] + pred) & 0xFF
        out[y] = row
        prev = row
    return out


def decode_png(data, filters=False):
    """Independent PNG reader for 8-bit RGB/RGBA, checking every CRC; filter type 0 on
    every row (the standard-library writer's), or any filters with ``filters``."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, ihdr, kinds = 8, b"", None, []
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + n]
        (crc,) = struct.unpack(">I", data[pos + 8 + n : pos + 12 + n])
        assert crc == zlib.crc32(kind + body) & 0xFFFFFFFF
        kinds.append(kind)
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    assert kinds[0] == b"IHDR" and kinds[-1] == b"IEND"
    w, h, depth, ctype = ihdr[:4]
    assert depth == 8 and ihdr[6] == 0  # not interlaced
    c = {2: 3, 6: 4}[ctype]
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(h, 1 + w * c)
    if not filters:
        assert np.all(raw[:, 0] == 0)
        return raw[:, 1:].reshape(h, w, c)
    return _unfilter(raw, h, w * c, c).reshape(h, w, c)


def test_png_round_trips(tmp_path):
    img = R.render_scene([box((0, 0.7, 0), (0.3, 0.3, 0.3))], FRONT, renderer=plain_renderer())
    rgba = np.random.default_rng(1).integers(0, 256, size=(7, 5, 4), dtype=np.uint8)
    for pillow in (False, True):
        path = R.save_png(tmp_path / f"snap{pillow}.png", img, use_pillow=pillow)
        with open(path, "rb") as f:
            data = f.read()
        assert np.array_equal(decode_png(data, filters=pillow), img)
        R.save_png(tmp_path / f"rgba{pillow}.png", rgba, use_pillow=pillow)
        back = decode_png((tmp_path / f"rgba{pillow}.png").read_bytes(), filters=pillow)
        assert np.array_equal(back, rgba)


def test_pillow_and_the_standard_library_writer_give_the_same_pixels(tmp_path):
    from PIL import Image
    rng = np.random.default_rng(2)
    img = R.render_scene([box((0, 0.7, 0), (0.3, 0.3, 0.3))], FRONT, renderer=plain_renderer())
    for a in (img, rng.integers(0, 256, size=(9, 13, 4), dtype=np.uint8),
              rng.integers(0, 256, size=(1, 1, 3), dtype=np.uint8)):
        pil = R.save_png(tmp_path / "pil.png", a, use_pillow=True)
        std = R.save_png(tmp_path / "std.png", a, use_pillow=False)
        with Image.open(pil) as p, Image.open(std) as s:
            assert p.mode == s.mode == ("RGB" if a.shape[2] == 3 else "RGBA")
            assert np.array_equal(np.asarray(p), np.asarray(s))
            assert np.array_equal(np.asarray(p), a)
        # The default is Pillow: the same file as use_pillow=True.
        R.save_png(tmp_path / "default.png", a)
        assert (tmp_path / "default.png").read_bytes() == (tmp_path / "pil.png").read_bytes()


def test_save_png_falls_back_to_the_standard_library_without_pillow(tmp_path, monkeypatch):
    a = np.random.default_rng(3).integers(0, 256, size=(6, 4, 3), dtype=np.uint8)
    R.save_png(tmp_path / "std.png", a, use_pillow=False)
    monkeypatch.setitem(sys.modules, "PIL", None)  # import PIL raises ImportError
    R.save_png(tmp_path / "fallback.png", a)
    assert (tmp_path / "fallback.png").read_bytes() == (tmp_path / "std.png").read_bytes()
    with pytest.raises(ImportError):
        R.save_png(tmp_path / "x.png", a, use_pillow=True)


def test_png_reads_back_with_matplotlib_agg(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image as mpimg

    img = R.render_scene([box()], FRONT, renderer=plain_renderer())
    R.save_png(tmp_path / "a.png", img)
    back = np.round(mpimg.imread(tmp_path / "a.png") * 255).astype(np.uint8)
    assert np.array_equal(back[..., :3], img)


class FakePlant:
    def __init__(self):
        self.calls = 0

    def scene_array(self):
        self.calls += 1
        return [R.Primitive(R.PrimitiveKind.Box, (0, 1.0, 0), size=(0.4, 0.4, 0.4), rgba=RED)]


class FakeEnv:
    def __init__(self, plant):
        self.plant = plant


class FakeWrapper:
    def __init__(self, env):
        self.unwrapped = env


def test_snapshot_frames_the_plant_and_writes_a_png(tmp_path):
    plant = FakePlant()
    img = R.snapshot(FakeWrapper(FakeEnv(plant)), tmp_path / "s.png", width=320, height=240)
    assert plant.calls == 1
    assert img.shape == (240, 320, 3)
    assert np.array_equal(decode_png((tmp_path / "s.png").read_bytes(), filters=True), img)
    # Framed on the box: it sits in the middle and fills a good part of the picture.
    red = (img[..., 0].astype(int) > 120) & (img[..., 1] < 60) & (img[..., 2] < 60)
    rows, cols = np.nonzero(red)
    assert abs(rows.mean() - 120) < 20 and abs(cols.mean() - 160) < 20
    assert red.mean() > 0.1
    with pytest.raises(ValueError, match="scene"):
        R.snapshot(object())


def test_plant_scene_rows_render_like_primitives():
    rows = np.zeros((2, 20))
    rows[0, :] = [0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.6, 0.6, 0.6, *RED]
    rows[1, :] = [1, 0.6, 0.6, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.2, 0, 0, 0, 1, 0, 1]
    prims = [
        box(),
        {"kind": "sphere", "pos": (0.6, 0.6, 0), "size": (0.2, 0, 0), "rgba": (0, 1, 0, 1)},
    ]
    r = plain_renderer()
    assert np.array_equal(
        R.render_scene(rows, FRONT, renderer=r), R.render_scene(prims, FRONT, renderer=r)
    )
    with pytest.raises(ValueError, match="20"):
        R.render_scene(rows[:, :19], FRONT, renderer=r)


class RowsPlant:
    def scene_array(self):
        rows = np.zeros((1, 20))
        rows[0, :] = [0, 0, 1, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.4, 0.4, 0.4, *RED]
        return rows


def test_snapshot_takes_scene_array_from_a_plant():
    img = R.snapshot(RowsPlant(), width=320, height=240)
    ref = R.snapshot(FakePlant(), width=320, height=240)
    assert np.array_equal(img, ref)


@pytest.mark.parametrize("name", ["Torso", "BallScrew"])
def test_snapshot_of_the_simulated_plants_shows_their_parts(name, tmp_path):
    from xcsrr import _core

    plant = getattr(_core, name)()
    rows = plant.scene_array()
    img = R.snapshot(plant, tmp_path / "p.png", width=320, height=240)
    assert img.shape == (240, 320, 3)
    assert np.array_equal(decode_png((tmp_path / "p.png").read_bytes(), filters=True), img)
    # Framed: the middle of the picture is mechanism, not background.
    bg = np.array([round(c * 255) for c in R.Renderer(8, 8).background], dtype=np.uint8)
    middle = img[90:150, 120:200]
    assert np.mean(np.any(middle != bg, axis=-1)) > 0.5
    # Each saturated colour of the scene shows up somewhere.
    for rgba in rows[:, 16:20]:
        if rgba.max() - rgba.min() > 0.5:
            c = np.argmax(rgba[:3])
            others = [k for k in range(3) if k != c]
            px = img.astype(int)
            hit = (px[..., c] > 100) & np.all(px[..., others] < px[..., c : c + 1] - 60, axis=-1)
            assert hit.sum() > 20


@pytest.mark.parametrize(
    "scene",
    [
        {"kind": [0], "pos": [[0, 0]], "size": [[1, 1, 1]]},
        {"kind": [0], "pos": [[0, 0, 0]], "rot": np.zeros((1, 9)), "size": [[1, 1, 1]]},
        {"kind": [0, 0], "pos": [[0, 0, 0]], "size": [[1, 1, 1]]},
        {"kind": [[0]], "pos": [[0, 0, 0]], "size": [[1, 1, 1]]},
        {"kind": [0], "pos": [[np.nan, 0, 0]], "size": [[1, 1, 1]]},
        {"kind": [1], "pos": [[0, np.inf, 0]], "size": [[1, 1, 1]]},
        {"kind": [0], "pos": [[0, 0, 0]], "size": [[1, np.nan, 1]]},
        {"kind": [0], "pos": [[0, 0, 0]], "size": [[-1, 1, 1]]},
        {"kind": [0], "pos": [[0, 0, 0]], "rot": [2 * np.eye(3)], "size": [[1, 1, 1]]},
        {"kind": [0], "pos": [[0, 0, 0]], "size": [[1, 1, 1]], "rgba": [[1, 0, 0, 2]]},
        {"kind": [7], "pos": [[0, 0, 0]], "size": [[1, 1, 1]]},
        {"kind": ["cone"], "pos": [[0, 0, 0]], "size": [[1, 1, 1]]},
        {"kind": [0.5], "pos": [[0, 0, 0]], "size": [[1, 1, 1]]},
        {"kind": [3], "pos": [[0, 0, 0]], "size": [[np.nan, 0, 0]]},
        [{"kind": "box", "pos": (0, 0, 0)}],
    ],
)
def test_bad_scenes_raise_value_error(scene):
    with pytest.raises(ValueError):
        R.render_scene(scene, FRONT, width=W, height=H)


@pytest.mark.parametrize(
    "scene", [[42], "box", 3.0, [{"kind": True, "pos": (0, 0, 0), "size": (1, 1, 1)}]]
)
def test_scenes_of_wrong_types_raise_type_error(scene):
    with pytest.raises(TypeError):
        R.render_scene(scene, FRONT, width=W, height=H)


def test_bad_primitive_through_the_binding_raises_value_error():
    r = plain_renderer()
    with pytest.raises(ValueError, match="finite"):
        r.render([R.Primitive(R.PrimitiveKind.Box, (np.nan, 0, 0), size=(1, 1, 1))], FRONT)
    ok = (
        np.zeros(1, np.int32),
        np.zeros((1, 3)),
        np.eye(3)[None],
        np.ones((1, 3)),
        np.ones((1, 4), np.float32),
    )
    with pytest.raises(ValueError, match="shape"):
        r.render_arrays(ok[0], np.zeros((1, 2)), *ok[2:], FRONT)
    with pytest.raises(ValueError, match="kind"):
        r.render_arrays(np.full(1, 9, np.int32), *ok[1:], FRONT)


@pytest.mark.parametrize("w,h", [(0, 240), (320, 0), (-5, 10), (100000, 10)])
def test_bad_sizes_raise_value_error(w, h):
    with pytest.raises(ValueError):
        R.Renderer(w, h)
    with pytest.raises(ValueError):
        R.render_scene([box()], FRONT, width=w, height=h)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"eye": (0, 0, 0), "target": (0, 0, 0)},
        {"eye": (0, 3, 0), "target": (0, 0, 0), "up": (0, 1, 0)},
        {"fovy_deg": 0.0},
        {"fovy_deg": 180.0},
        {"znear": 0.0},
        {"znear": 2.0, "zfar": 1.0},
        {"eye": (np.nan, 0, 3)},
    ],
)
def test_bad_cameras_raise_value_error(kwargs):
    with pytest.raises(ValueError):
        R.Camera(**kwargs)


def test_bad_options_and_images_raise_value_error(tmp_path):
    r = R.Renderer(W, H)
    with pytest.raises(ValueError):
        r.background = (2.0, 0.0, 0.0)
    g = r.ground
    g.spacing = 0.0
    with pytest.raises(ValueError):
        r.ground = g
    g = R.Ground()
    g.up_axis = 3
    with pytest.raises(ValueError):
        r.ground = g
    for bad in (np.zeros((4, 4, 3)), np.zeros((4, 4), np.uint8), np.zeros((0, 4, 3), np.uint8)):
        with pytest.raises(ValueError):
            R.save_png(tmp_path / "x.png", bad)


def test_rendering_is_deterministic():
    scene = [
        box(),
        {"kind": "arrow", "pos": (-1, -0.5, 0), "size": (0.8, 0.4, 0.2), "rgba": (0, 0.5, 0, 1)},
    ]
    a = R.render_scene(scene, R.Camera(), width=W, height=H)
    b = R.render_scene(scene, R.Camera(), renderer=R.Renderer(W, H))
    assert np.array_equal(a, b)


LIBGL_SCRIPT = """
import ctypes, sys
if sys.argv[1] == "1":
    ctypes.CDLL("libGL.so.1", mode=ctypes.RTLD_GLOBAL)
from xcsrr import render as R
scene = [{"kind": "box", "pos": (0, 1, 0), "size": (1, 1, 1), "rgba": (1, 0, 0, 1)}]
img = R.render_scene(scene, R.Camera(eye=(0, 1.5, 3), target=(0, 1, 0)), width=64, height=48)
sys.stdout.write(img.tobytes().hex())
"""


def test_still_draws_when_libgl_is_loaded_in_the_process():
    # libGL's own gl* entry points would dispatch to no context: the renderer must not use them.
    imgs = []
    for load in ("0", "1"):
        out = subprocess.run(
            [sys.executable, "-c", LIBGL_SCRIPT, load],
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )
        assert out.returncode == 0, out.stderr
        imgs.append(np.frombuffer(bytes.fromhex(out.stdout), dtype=np.uint8).reshape(48, 64, 3))
    assert np.array_equal(imgs[0], imgs[1])
    assert is_red(imgs[1][20:28, 28:36]).all()


def test_the_learner_imports_without_loading_the_renderer():
    code = ("import xcsrr\n"
            "maps = open('/proc/self/maps').read()\n"
            "assert 'OSMesa' not in maps and 'LLVM' not in maps, 'renderer loaded at import'\n"
            "xcsrr.snapshot(xcsrr.Torso(seed=1), width=32, height=24)\n"
            "assert 'OSMesa' in open('/proc/self/maps').read()\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-2000:]


def test_project_puts_points_where_the_renderer_draws_them():
    # Small boxes off the centre: each one's red pixels sit around its projected centre.
    cam = R.Camera(eye=(1.0, 0.8, 3.0), target=(0.1, 0.0, 0.0), fovy_deg=40)
    r = plain_renderer()
    for pos in ((0.5, 0.3, 0.0), (-0.6, -0.2, 0.4), (0.0, 0.0, -0.5)):
        img = R.render_scene([box(pos, (0.08, 0.08, 0.08))], cam, renderer=r)
        rows, cols = np.nonzero(is_red(img))
        u, v = R.project(cam, [pos], W, H)[0]
        # (a box's faces are not seen alike: its pixels' centroid is a pixel or two off)
        assert abs(cols.mean() + 0.5 - u) < 3 and abs(rows.mean() + 0.5 - v) < 3
    assert np.isnan(R.project(cam, [(2.0, 1.6, 6.0)], W, H)).all()  # behind the eye


def test_fit_camera_fills_the_frame_with_the_scene():
    scene = R.scene_arrays([box((0.4, 0.2, 0.0), (0.2, 0.5, 0.3)), box((-0.3, 0.0, 0.1))])
    corners = R._scene_points(scene, corners=True)
    for w, h in ((W, H), (200, 300)):
        wide = R.frame_camera(scene)
        fit = R.fit_camera(scene, width=w, height=h, margin=1.05)
        px = R.project(fit, corners, w, h)
        span = max(np.ptp(px[:, 0]) / w, np.ptp(px[:, 1]) / h)
        assert span == pytest.approx(1 / 1.05, abs=0.01)
        assert px.min() > 0 and px[:, 0].max() < w and px[:, 1].max() < h
        # The sphere framing (landscape) leaves much of the frame empty.
        loose = R.project(wide, corners, w, h)
        if w > h:
            assert max(np.ptp(loose[:, 0]) / w, np.ptp(loose[:, 1]) / h) < 0.8 * span
        # Same direction of view.
        d0 = np.subtract(wide.target, wide.eye)
        d1 = np.subtract(fit.target, fit.eye)
        np.testing.assert_allclose(d0 / np.linalg.norm(d0), d1 / np.linalg.norm(d1), atol=1e-9)
    with pytest.raises(ValueError, match="margin"):
        R.fit_camera(scene, margin=0.5)


def test_supersampling_antialiases_edges_and_keeps_the_size():
    cam = R.Camera(eye=(0.7, 0.5, 3.0), target=(0, 0, 0), fovy_deg=45)
    scene = [{"kind": "box", "pos": (0, 0, 0), "size": (0.9, 0.9, 0.9),
              "rot": [[0.8, -0.6, 0], [0.6, 0.8, 0], [0, 0, 1]], "rgba": RED}]
    one = R.render_scene(scene, cam, width=W, height=H)
    three = R.render_scene(scene, cam, width=W, height=H, supersample=3)
    big = R.render_scene(scene, cam, width=3 * W, height=3 * H)
    assert three.shape == one.shape == (H, W, 3)
    np.testing.assert_array_equal(
        three, np.rint(big.reshape(H, 3, W, 3, 3).mean(axis=(1, 3))).astype(np.uint8))
    # Edge pixels take in-between shades: more distinct colours than the aliased image.
    assert len(np.unique(three.reshape(-1, 3), axis=0)) > 1.5 * len(
        np.unique(one.reshape(-1, 3), axis=0))
    for bad in (0, 9, 2.0, True):
        with pytest.raises(ValueError, match="supersample"):
            R.render_scene(scene, cam, width=W, height=H, supersample=bad)
    with pytest.raises(ValueError, match="supersample"):
        R.render_scene(scene, cam, renderer=plain_renderer(), supersample=2)
