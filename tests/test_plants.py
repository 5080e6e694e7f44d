# SPDX-License-Identifier: MIT
"""The plants' descriptions (xcsrr.plants): one per plant, registered once, and the only
place the controllers and the experiment learn what a plant is."""
import pathlib
import re

import numpy as np
import pytest
from xcsrr import controllers, plants, sim
from xcsrr.experiment import tasks

ROOT = pathlib.Path(__file__).resolve().parents[1] / "python" / "xcsrr"


def test_every_plant_is_registered_once_and_found_by_name_and_object():
    assert sorted(plants.PLANTS) == ["ballscrew", "spring_damper", "torso"]
    for name, desc in plants.PLANTS.items():
        p = tasks.make_plant(name, "x" if name == "torso" else "-", 1.0)
        assert plants.of(p) is desc and plants.name_of(p) == name
        assert plants.named(name) is desc and desc.describe(p).kind == name
    with pytest.raises(ValueError, match="unknown rig 'spring'"):
        plants.named("spring")
    with pytest.raises(ValueError, match="unsupported plant object"):
        plants.of(object())
    assert plants.name_of(object()) == "object"
    with pytest.raises(ValueError, match="registered already"):
        plants.register(plants.torso.Torso())
    assert sorted(plants.PLANTS) == ["ballscrew", "spring_damper", "torso"]


def test_the_torso_cancelling_offset_is_one_formula():
    # x = -h F / (m g): in metres through sim, as a fraction of the stroke for the
    # controllers, for X and Z.
    p = sim.torso_params(motors="xz")
    h, g = p.shoulder_height, p.gravity
    assert sim.torso_cancel_offset(5.0, p) == pytest.approx(-h * 5.0 / (p.mass_x * g))
    assert plants.torso.cancel_command(p, 1, 5.0) == pytest.approx(
        sim.torso_cancel_offset(5.0, p) / p.stroke_x, rel=1e-15)
    assert plants.torso.cancel_command(p, 3, 5.0) == pytest.approx(
        -h * 5.0 / (p.mass_z * g * p.stroke_z), rel=1e-15)
    # Clipped to the stroke for a load beyond the cancellable one.
    big = 2 * sim.torso_max_cancellable_force(p)
    u = plants.named("torso").cancelling_command(p, [1, 3], np.array([big, -big]))
    assert list(u) == [-1.0, 1.0]


def test_the_rig_is_force_driven_and_its_cancelling_force_is_sims():
    rig = tasks.make_plant("ballscrew", "-", None)
    spec = plants.describe(rig)
    assert spec.force_drive and spec.servo_gain == 0.0
    assert not plants.describe(tasks.make_plant("torso", "x", 1.0)).force_drive
    f = plants.named("ballscrew").cancelling_command(rig.params, [0], np.array([3.0]))
    assert f[0] == sim.ballscrew_cancel_force(3.0, rig.params) > 3.0


def test_controllers_and_experiment_do_not_switch_on_plant_types():
    # The plant's type is read in xcsrr.plants only: no isinstance of a plant class and no
    # rig-name dispatch in the application.
    bad = []
    for folder in ("controllers", "experiment"):
        for path in sorted((ROOT / folder).glob("*.py")):
            text = path.read_text()
            for pat in (r"isinstance\([^)]*\b(Torso|BallScrew|SpringDamper)\b",
                        r'rig == "(torso|ballscrew)"', r'kind == "(torso|ballscrew)"'):
                bad += [f"{folder}/{path.name}: {m.group(0)}" for m in re.finditer(pat, text)]
    assert not bad, bad


def test_a_controller_names_the_plant_it_was_made_for():
    c = controllers.make("locked", lambda: tasks.make_plant("torso", "x", 1.0), 0)
    with pytest.raises(ValueError, match="made for a torso plant, got a ballscrew plant"):
        c.test(tasks.make_plant("ballscrew", "-", None), 10)


def _ms_force(tr):
    return float(np.mean(tr["sensor_force"][:, 0] ** 2))


def test_a_new_plant_is_one_cpp_class_and_one_description():
    # The spring-damper (cpp/sim/spring_damper.cpp, python/xcsrr/plants/spring_damper.py):
    # its model is exact, so the estimate is the disturbance and the hindsight reward of
    # the cancelling command the full reward.
    desc = plants.named("spring_damper")
    p = desc.make()
    p.reset(3)
    for u in np.linspace(-1.0, 1.0, 50):
        p.step(np.array([u]))
        assert p.estimate_disturbance()[0] == pytest.approx(p.disturbance[0], abs=1e-9)
    d = p.disturbance[0]
    u = desc.cancelling_command(p.params, [0], np.array([d]))
    assert p.hindsight_reward(u, np.array([d])) == pytest.approx(p.params.reward_scale)
    with pytest.raises(ValueError, match="spring-damper parameter mass must be"):
        q = sim.SpringDamperParams()
        q.mass = 0.0
        sim.SpringDamper(q)


def test_every_cpp_plant_has_its_description_and_every_module_is_loaded():
    # The modules of python/xcsrr/plants/ are found without a list to edit, and each C++
    # plant class (sim.PLANT_CLASSES, the headers that declare one) has its description.
    files = sorted(f.stem for f in (ROOT / "plants").glob("*.py") if not f.stem.startswith("_"))
    assert sorted(plants.MODULES) == files and plants.MODULES[:2] == ["torso", "ballscrew"]
    types = {desc.type for desc in plants.PLANTS.values()}
    assert {cls for cls, _ in sim.PLANT_CLASSES.values()} == types
    assert set(sim.PLANT_CLASSES) == {"Torso", "BallScrew", "SpringDamper"}


def test_the_new_plant_runs_through_the_experiments_controllers():
    # Trained 6000 steps on a training sequence, tested 2000 on a selection one; the
    # sensor's mean-square force against the locked plant's (measured: locked 44.7 N^2,
    # constant 6.9, feedforward 0.007, xcsrr_model 0.26, xcsrr_reward 5.7, nn 42).
    from xcsrr.seeds import selection_seed, train_seed

    desc = plants.named("spring_damper")
    ms = {}
    for name in ("locked", "constant", "feedforward", "lqr", "xcsrr_model", "xcsrr_reward",
                 "nn", "oracle"):
        c = controllers.make(name, desc.make, 0)
        if c.learns:
            p = desc.make()
            p.reset(train_seed(0))
            c.train(p, 6000)
        p = desc.make()
        p.reset(selection_seed(0))
        kw = {"seed": selection_seed(0)} if name == "oracle" else {}
        tr = c.test(p, 2000, **kw)
        assert tr["sensor_force"].shape == (2000, 3) and np.all(np.isfinite(tr["sensor_force"]))
        ms[name] = _ms_force(tr)
    assert ms["locked"] > 20.0
    assert ms["constant"] < 0.5 * ms["locked"]
    assert ms["feedforward"] < 0.01 * ms["locked"]
    assert ms["xcsrr_model"] < 0.05 * ms["locked"]
    assert ms["xcsrr_reward"] < 0.5 * ms["locked"]
