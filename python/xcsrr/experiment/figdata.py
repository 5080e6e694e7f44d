# SPDX-License-Identifier: MIT
"""The data of the figures of ``xcsrr reproduce``, computed here so that ``figures`` only
draws: the dendrogram and threshold profiles of the clustering, the disturbance
sequences, the rig's traces and the torso snapshot. Passed in memory (results.json
holds none of it)."""

from __future__ import annotations

from typing import Any, Dict, Optional

import numpy as np

from .. import loop
from ..seeds import eval_seed, train_seed
from .protocol import cluster_threshold, task_key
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


def torso_snapshot(trace: Optional[Dict[str, Any]], hold: float, test_seed: int) -> np.ndarray:
    """A render of the torso at the test step with the largest X disturbance, reached by
    replaying a controller's test actions (or the locked torso)."""
    from ..render import snapshot
    p = make_plant("torso", "x", hold)
    p.reset(eval_seed(test_seed))
    if trace is not None:
        a = np.asarray(trace["action"], float)
        k = int(np.argmax(np.abs(np.asarray(trace["dist_x"]))))
        loop.run_actions(p, a[:k + 1].reshape(k + 1, -1))
    else:
        loop.run_actions(p, np.zeros((200, p.n_act)))
    w, h = SNAPSHOT_SIZE
    return snapshot(p, None, width=w, height=h)


def _result(res, spec) -> Optional[Dict[str, Any]]:
    return None if spec is None else res.get(task_key(spec))


def figure_data(out: Dict[str, Any], res: Dict[str, Any], tasks: Dict[str, Any]
                ) -> Dict[str, Any]:
    """Everything ``figures.make_all`` draws beyond results.json's content."""
    cfg = out["config"]
    hold = cfg["default"]["hold"]
    hp, bp = tasks["headline"], tasks["ballscrew"]
    head_x = _result(res, hp["learn"].get("xcsrr", [None])[0])
    traces = {}
    for name in ("locked", "oracle", "lqr"):
        r = _result(res, bp["fixed"].get(name))
        if r is not None and "trace" in r:
            traces[name] = r["trace"]
    r = _result(res, (bp["learn"].get("xcsrr") or [None])[0])
    if r is not None and "trace" in r:
        traces["xcsrr"] = r["trace"]
    return {"dt": cfg["dt"],
            "dendrogram": dendrogram(),
            "threshold": threshold_profiles(None if head_x is None else head_x.get("matched")),
            "disturbances": disturbances(hold),
            "rig_traces": traces,
            "snapshot": torso_snapshot(None if head_x is None else head_x.get("trace"), hold,
                                       cfg["test_seeds"][0])}


__all__ = ["figure_data", "dendrogram", "threshold_profiles", "disturbances",
           "torso_snapshot"]
