# SPDX-License-Identifier: MIT
"""The data of the figures of ``xcsrr reproduce`` and ``xcsrr plot``, computed here so
that ``figures`` only draws: the dendrogram and threshold profiles of the clustering, the
disturbance sequences, the rig's traces and the torso snapshot.

What needs the trained controllers is kept in results.json under ``figure_inputs``
(``figure_inputs``, at the end of every run): one trained xcsrr's matched actions (Fig.
2), the rig's force traces (Fig. 6) and the torso scene at the snapshot's step. The rest
is recomputed without training (``figure_data``), so ``xcsrr plot`` redraws the same
figures from results.json alone."""

from __future__ import annotations

from typing import Any, Dict, Optional

import numpy as np

from .. import loop
from ..seeds import train_seed
from .protocol import (
    HEADLINE_LEARNER,
    SNAPSHOT_ARROW_SCALE,
    SNAPSHOT_SUPERSAMPLE,
    cluster_threshold,
    task_key,
)
from .tasks import make_plant

#: Thresholds of the profile of Fig. 2 (scaled action units).
PROFILE_THRESHOLDS = (0.005, 0.6, 120)
#: Length of the disturbance sequences of Fig. 4 (steps: 10 s).
DISTURBANCE_STEPS = 2000
#: Size of the torso snapshot (pixels).
SNAPSHOT_SIZE = (480, 360)


def dendrogram(points: Any = None) -> Dict[str, Any]:
    """Fig. 1: the dendrogram layout of Table 3's actions (median linkage)."""
    from scipy.cluster.hierarchy import dendrogram as layout

    from ..cluster import dendrogram_data
    d = dendrogram_data(points)
    dd = layout(d["Z"], labels=[str(i) for i in d["labels"]], no_plot=True)
    return {"icoord": dd["icoord"], "dcoord": dd["dcoord"], "ivl": dd["ivl"],
            "points": d["points"]}


def threshold_profiles(matched: Optional[Dict[str, Any]]) -> Dict[str, Any]:
    """Fig. 2: number of action sets and within-set spread versus the threshold, for
    Table 3 and, when given, the matched actions of a trained agent."""
    from ..cluster import TABLE3_ACTIONS, threshold_profile
    t3 = (TABLE3_ACTIONS - TABLE3_ACTIONS.min()) / np.ptp(TABLE3_ACTIONS)
    sets = [("Table 3 (scaled to [0, 1])", t3[:, None], None)]
    if matched and len(matched["actions"]) >= 2:
        sets.append((f"trained xcsrr, one match set ({len(matched['actions'])} rules)",
                     np.asarray(matched["actions"]), np.asarray(matched["numerosity"], float)))
    ts = np.linspace(*PROFILE_THRESHOLDS)
    profiles = []
    for label, pts, w in sets:
        prof = threshold_profile(pts, ts, weights=w)
        profiles.append({"label": label, "n_sets": prof["n_sets"],
                         "mean_spread": prof["mean_spread"]})
    return {"thresholds": ts, "profiles": profiles, "default": cluster_threshold()}


def _disturbance(plant: Any, steps: int) -> Dict[str, np.ndarray]:
    plant.reset(train_seed(0))
    d = loop.run_actions(plant, np.zeros((steps, plant.n_act)))["disturbance"]
    return {"t": plant.dt * np.arange(len(d)), "force": d}


def disturbances(hold: float) -> Dict[str, Any]:
    """Fig. 4: the torso's disturbances (X and Z) and the rig's, 10 s of training seed 0."""
    return {"hold": hold,
            "torso": _disturbance(make_plant("torso", "x", hold), DISTURBANCE_STEPS),
            "ballscrew": _disturbance(make_plant("ballscrew", "-", None), DISTURBANCE_STEPS)}


def torso_scene(trace: Optional[Dict[str, Any]], hold: float, test_seed: int) -> np.ndarray:
    """The torso's scene rows (``Torso.scene_array``) at the test step with the largest X
    disturbance, reached by replaying a controller's test actions (or the locked torso)."""
    p = make_plant("torso", "x", hold)
    p.reset(int(test_seed))
    if trace is not None:
        a = np.asarray(trace["action"], float)
        k = int(np.argmax(np.abs(np.asarray(trace["dist_x"]))))
        loop.run_actions(p, a[:k + 1].reshape(k + 1, -1))
    else:
        loop.run_actions(p, np.zeros((200, p.n_act)))
    return np.array(p.scene_array(), dtype=float)


def _arrow_in_view(scene: np.ndarray, scale: float) -> np.ndarray:
    # The disturbance arrows scaled by `scale` and moved back along their line of action
    # until the head leaves the box it ends in (the shoulder bar hides it otherwise):
    # the same force, drawn where it shows.
    from ..render import KINDS
    scene = scene.copy()
    boxes = scene[scene[:, 0] == KINDS["box"]]
    for i in np.flatnonzero(scene[:, 0] == KINDS["arrow"]):
        row = scene[i]
        vec = row[13:16] * scale
        n = float(np.linalg.norm(vec))
        if n == 0.0:
            continue
        w, tip = vec / n, row[1:4] + row[13:16]
        back = 0.0
        for b in boxes:
            R, half = b[4:13].reshape(3, 3), 0.5 * np.abs(b[13:16])
            p, d = R.T @ (tip - b[1:4]), R.T @ (-w)
            if np.all(np.abs(p) <= half):
                with np.errstate(divide="ignore", invalid="ignore"):
                    exits = np.where(np.abs(d) > 1e-12, (np.sign(d) * half - p) / d, np.inf)
                back = max(back, float(exits.min()) + 0.01)
        row[1:4] = tip - back * w - vec
        row[13:16] = vec
    return scene


#: The snapshot's disturbance arrow: metres per newton (the scene's own is 0.04).
ARROW_SCALE = SNAPSHOT_ARROW_SCALE
#: The snapshot's view direction (the camera's eye for a target at the origin): from the
#: front and a little from the side the disturbance arrow (along X) shows its length.
SNAPSHOT_EYE = (-0.6, 1.4, 3.0)
#: The snapshot's supersampling (drawn this many times larger on each side, averaged).
SUPERSAMPLE = SNAPSHOT_SUPERSAMPLE


def snapshot_camera(scene: Any) -> Any:
    """The snapshot's camera: from ``SNAPSHOT_EYE``'s direction, fitted to the scene's rows
    (``render.fit_camera``) in an image of ``SNAPSHOT_SIZE``."""
    from ..render import Camera, fit_camera
    w, h = SNAPSHOT_SIZE
    return fit_camera(scene, Camera(eye=SNAPSHOT_EYE, target=(0.0, 0.0, 0.0)), width=w,
                      height=h)


def torso_snapshot(scene: Any) -> Dict[str, Any]:
    """The render of ``torso_scene``'s rows (the arrow ``ARROW_SCALE`` m per N, clear of
    the shoulder bar), framed tight and supersampled, and what the snapshot states."""
    from ..render import render_scene
    scene = _arrow_in_view(np.asarray(scene, float), ARROW_SCALE / 0.04)
    w, h = SNAPSHOT_SIZE
    img = render_scene(scene, snapshot_camera(scene), width=w, height=h,
                       supersample=SUPERSAMPLE)
    return {"image": img,
            "title": "Torso at the largest X disturbance of test sequence 1\n"
                     f"({HEADLINE_LEARNER}'s test actions, training seed 0; arrow "
                     f"{ARROW_SCALE:g} m per N)"}


def _result(res, spec) -> Optional[Dict[str, Any]]:
    return None if spec is None else res.get(task_key(spec))


def figure_inputs(out: Dict[str, Any], res: Dict[str, Any], tasks: Dict[str, Any]
                  ) -> Dict[str, Any]:
    """What the figures need from the finished tasks (results.json's ``figure_inputs``):
    one trained xcsrr's matched actions, the rig's force traces (force_x and the step of
    the largest disturbance) and the torso scene of the snapshot. Plain JSON values."""
    cfg = out["config"]
    hp, bp = tasks["headline"], tasks["ballscrew"]
    head_x = _result(res, (hp["learn"].get(HEADLINE_LEARNER) or [None])[0])
    found = {}
    for name in ("locked", "oracle", "lqr", "feedforward"):
        found[name] = _result(res, bp["fixed"].get(name))
    found[HEADLINE_LEARNER] = _result(res, (bp["learn"].get(HEADLINE_LEARNER) or [None])[0])
    traces = {}
    for name, r in found.items():
        if r is not None and "trace" in r:
            tr = r["trace"]
            traces[name] = {"force_x": [float(v) for v in tr["force_x"]],
                            "peak_step": int(np.argmax(np.abs(np.asarray(tr["dist_x"]))))}
    matched = None if head_x is None else head_x.get("matched")
    scene = torso_scene(None if head_x is None else head_x.get("trace"),
                        cfg["default"]["hold"], cfg["test_seeds"][0])
    return {"matched": None if matched is None else
            {"actions": np.asarray(matched["actions"], float).tolist(),
             "numerosity": np.asarray(matched["numerosity"], float).tolist()},
            "rig_traces": traces, "torso_scene": scene.tolist()}


def figure_data(out: Dict[str, Any]) -> Dict[str, Any]:
    """Everything ``figures.make_all`` draws beyond results.json's tables, from its
    ``figure_inputs`` and what is recomputed without training (the dendrogram, the
    threshold profiles and the disturbance sequences)."""
    cfg = out["config"]
    fi = out["figure_inputs"]
    return {"dt": cfg["dt"],
            "dendrogram": dendrogram(),
            "threshold": threshold_profiles(fi["matched"]),
            "disturbances": disturbances(cfg["default"]["hold"]),
            "rig_traces": fi["rig_traces"],
            "snapshot": torso_snapshot(fi["torso_scene"])}


__all__ = ["figure_inputs", "figure_data", "dendrogram", "threshold_profiles",
           "disturbances", "torso_scene", "torso_snapshot"]
