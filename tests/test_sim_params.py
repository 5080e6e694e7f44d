# SPDX-License-Identifier: MIT
"""Disturbance and plant parameters out of range raise ValueError naming the field,
and a disturbance step runs in bounded time whatever its state (each case runs in a
subprocess with a timeout: before the checks, a zero hold spun forever with the GIL
held)."""

import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

sim = pytest.importorskip("xcsrr.sim")

BAD_DISTURBANCE = [("hold", 0.0), ("hold", -1.0), ("hold", 1e-300), ("hold", math.nan),
                   ("max", math.inf), ("max", -1.0), ("max", 1e300), ("smooth", -0.1),
                   ("smooth", math.nan), ("f_lo", 0.0), ("f_hi", 0.5), ("f_hi", math.inf),
                   ("scale", math.nan), ("mode", 2), ("mode", -1)]


def _run(code: str, timeout: float = 20.0) -> str:
    r = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                       text=True, timeout=timeout, env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    return r.stdout


@pytest.mark.parametrize("field,value", BAD_DISTURBANCE)
def test_bad_disturbance_is_refused_everywhere(field, value):
    lit = f"float({str(value)!r})" if isinstance(value, float) else repr(value)
    out = _run(f"""
        import numpy as np
        from xcsrr import sim
        v = {lit}
        p = sim.DisturbanceParams()
        setattr(p, {field!r}, v)
        for make in (lambda: sim.Disturbance(p, 1), p.check,
                     lambda: sim.disturbance_params(**{{{field!r}: v}}),
                     lambda: sim.torso_params(disturbance={{{field!r}: v}}),
                     lambda: sim.ballscrew_params(disturbance={{{field!r}: v}})):
            try:
                make()
            except ValueError as e:
                assert {field!r} in str(e), str(e)
                print("refused")
                continue
            print("accepted")
        tp = sim.TorsoParams(); tp.disturbance = p
        bp = sim.BallScrewParams(); bp.disturbance = p
        for make in (lambda: sim.Torso(tp, 1), lambda: sim.BallScrew(bp, 1)):
            try:
                make().step(np.zeros(1))
            except ValueError as e:
                assert "disturbance." + {field!r} in str(e), str(e)
                print("refused")
                continue
            print("accepted")
    """)
    assert out.split() == ["refused"] * 7


@pytest.mark.parametrize("dt", [0.0, -0.005, math.nan, math.inf, 1e300])
def test_bad_step_is_refused(dt):
    d = sim.Disturbance(sim.DisturbanceParams(), 1)
    with pytest.raises(ValueError, match="dt"):
        d.next(dt)


def test_next_runs_in_bounded_time_from_any_state():
    # A huge step past many changes, then steps too small to move a huge time.
    out = _run("""
        from xcsrr import sim
        p = sim.disturbance_params(hold=1e-3)
        d = sim.Disturbance(p, 3)
        d.next(1e6)
        for _ in range(3):
            d.next(1e-300)
        print(d.next(0.005) >= 0)
    """)
    assert out.strip() == "True"


BAD_TORSO = [("dt", 0.0), ("dt", -0.005), ("dt", math.nan), ("dt", math.inf), ("dt", 1e-300),
             ("mass_x", 0.0), ("mass_x", -1.0), ("base_mass", math.inf), ("stroke_x", 0.0),
             ("gravity", math.nan), ("height_x", math.inf), ("motor_kp", 0.0),
             ("substeps", 0), ("iterations", -1), ("force_weight", -1.0), ("yaw", math.nan)]
BAD_BALLSCREW = [("dt", 0.0), ("dt", math.nan), ("dt", 1e-300), ("carriage_mass", 0.0),
                 ("frame_mass", -2.0), ("lead", 0.0), ("efficiency", 1.5),
                 ("inductance", math.inf), ("coulomb", -1.0), ("substeps", 0),
                 ("drive_centring", -0.1), ("drive_breakaway", 0.0), ("drive_guard", math.nan)]


@pytest.mark.parametrize("field,value", BAD_TORSO)
def test_bad_torso_params_name_the_field(field, value):
    with pytest.raises(ValueError, match=f"torso parameter {field} "):
        sim.torso_params(**{field: value})
    p = sim.TorsoParams()
    setattr(p, field, value)
    with pytest.raises(ValueError, match=field):
        sim.Torso(p, 0)


@pytest.mark.parametrize("field,value", BAD_BALLSCREW)
def test_bad_ballscrew_params_name_the_field(field, value):
    with pytest.raises(ValueError, match=f"ball-screw parameter {field} "):
        sim.ballscrew_params(**{field: value})
    p = sim.BallScrewParams()
    setattr(p, field, value)
    with pytest.raises(ValueError, match=field):
        sim.BallScrew(p, 0)


def test_defaults_and_edges_are_accepted():
    sim.disturbance_params(hold=1e-3, smooth=0.0, max=0.0, scale=0.0).check()
    sim.Torso(sim.torso_params(), 0).step(np.zeros(1))
    sim.BallScrew(sim.ballscrew_params(), 0).step(np.zeros(1))
