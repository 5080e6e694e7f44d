# SPDX-License-Identifier: MIT
"""Times headless OSMesa renders and PNG encoding; prints one JSON object."""

import argparse
import json
import os
import platform
import tempfile
import time

import numpy as np
import xcsrr
from xcsrr import render as R


def scene_rows(n):
    # A fixed scene: boxes, spheres, cylinders and an arrow on a ring.
    rng = np.random.default_rng(7)
    rows = np.zeros((n, R.SCENE_COLUMNS))
    for i in range(n):
        a = 2 * np.pi * i / n
        rows[i, 0] = i % 4
        rows[i, 1:4] = (np.cos(a), 0.3 + 0.5 * rng.random(), np.sin(a))
        rows[i, 4:13] = np.eye(3).ravel()
        rows[i, 13:16] = (0.15, 0.3, 0.15) if i % 4 != 3 else (0.0, 0.4, 0.0)
        rows[i, 16:R.SCENE_COLUMNS] = (*rng.random(3), 1.0)
    return rows


def time_it(fn, repeat, warmup):
    for _ in range(warmup):
        fn()
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    ts = np.array(ts) * 1e3
    return {"median_ms": float(np.median(ts)), "min_ms": float(ts.min()), "repeat": repeat}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=200)
    ap.add_argument("--warmup", type=int, default=10)
    args = ap.parse_args()

    out = {
        "benchmark": "render",
        "machine": platform.machine(),
        "python": platform.python_version(),
        "lp_num_threads": os.environ.get("LP_NUM_THREADS"),
        "results": {},
    }
    cam = R.Camera()
    for w, h in ((320, 240), (640, 480)):
        r = R.Renderer(w, h)
        for n in (10, 100):
            rows = scene_rows(n)
            out["results"][f"render_{w}x{h}_{n}prims"] = time_it(
                lambda r=r, rows=rows: R.render_scene(rows, cam, renderer=r),
                args.repeat,
                args.warmup,
            )
    # Real plants, framed as in snapshot().
    for name in ("Torso", "BallScrew"):
        plant = getattr(xcsrr, name)()
        out["results"][f"snapshot_{name}_320x240"] = time_it(
            lambda plant=plant: R.snapshot(plant, width=320, height=240), args.repeat, args.warmup
        )
    img = R.render_scene(scene_rows(10), cam, width=640, height=480)
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "b.png")
        out["results"]["save_png_640x480"] = time_it(
            lambda: R.save_png(path, img), max(1, args.repeat // 4), 2
        )
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
