# SPDX-License-Identifier: MIT
"""Selection sweep of the classifier controllers' options on the torso or the ball-screw
rig (the figures of docs/studies/controllers.md). Each configuration is trained for 165 s on
training seeds 101.., then tested with learning off on selection disturbances (neither
training, validation nor test seeds). Prints one line per configuration: mean reduction
against locked of the tipping moment (torso) or of the total force (rig), per-seed values, options.

Usage: python studies/classifier_sweep.py [--seeds K] [--controller xcsrr] [--rig ballscrew]
       [--plant PLANT_JSON] CONFIG_JSON ...
(--plant: fields of the plant's parameters, e.g. '{"drive_centring": 0.3}' on the rig)
e.g.   python studies/classifier_sweep.py '{}' '{"decision": 10}' '{"params": {"theta_ga": 60}}'
"""
import argparse
import functools
import json
from concurrent.futures import ProcessPoolExecutor

import numpy as np
from xcsrr import controllers, loop, sim
from xcsrr.seeds import STUDY_SEED_BASE, selecting, selection_seed, train_seed

STEPS, CHUNK, TEST_STEPS, VALID_RUNS = 33000, 750, 2000, 2


def _torso(**kw):
    return sim.Torso(sim.torso_params(**kw), 0)


def _rig(**kw):
    return sim.BallScrew(sim.ballscrew_params(**kw), 0)


PLANTS = {"torso": (_torso, "sensor_torque", 2), "ballscrew": (_rig, "sensor_force", 0)}


def _rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def run(task):
    name, opts, seed, rig, plant_kw = task
    make, key, col = PLANTS[rig]
    factory = functools.partial(make, **plant_kw)
    c = controllers.make(name, factory, seed, **opts)
    plant = factory()
    plant.reset(train_seed(STUDY_SEED_BASE + seed))
    for _ in range(STEPS // CHUNK):
        c.train(plant, CHUNK)
    red = []
    for i in range(VALID_RUNS):
        p = factory()
        p.reset(selection_seed(i))
        tr = c.test(p, TEST_STEPS, seed=selection_seed(i))
        q = factory()
        q.reset(selection_seed(i))
        locked = loop.run_actions(q, np.zeros((TEST_STEPS, q.n_act)))
        red.append(1.0 - _rms(tr[key][:, col]) / _rms(locked[key][:, col]))
    return json.dumps(opts, sort_keys=True), seed, float(np.mean(red))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="+", help="controller options as JSON objects")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--controller", default="xcsrr")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--rig", choices=sorted(PLANTS), default="torso")
    ap.add_argument("--plant", default="{}", help="plant parameter fields as a JSON object")
    args = ap.parse_args()
    plant_kw = json.loads(args.plant)
    tasks = [(args.controller, json.loads(c), s, args.rig, plant_kw) for c in args.configs
             for s in range(1, args.seeds + 1)]
    res = {}
    with ProcessPoolExecutor(args.jobs) as ex:
        for key, _seed, r in ex.map(run, tasks):
            res.setdefault(key, []).append(round(r, 3))
    for key, v in res.items():
        print(f"{np.mean(v):7.3f} {v} {key}")


if __name__ == "__main__":
    selecting()  # a study chooses: the validation and test sequences are out of reach
    main()
