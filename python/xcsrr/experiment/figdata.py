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
from .protocol import HEADLINE_LEARNER, cluster_threshold, task_key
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


def torso_snapshot(scene: Any) -> Dict[str, Any]:
    """The render of ``torso_scene``'s rows and what the snapshot figure states."""
    from ..render import frame_camera, render_scene
    scene = np.asarray(scene, float)
    w, h = SNAPSHOT_SIZE
    img = render_scene(scene, frame_camera(scene), width=w, height=h)
    return {"image": img,
            "title": "Torso at the final test's largest X disturbance\n"
                     "(a trained xcsrr's test actions replayed; seed 0)"}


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
