# SPDX-License-Identifier: MIT
"""Invariants under random problems, inputs and parameters."""
import json

import numpy as np
import xcsrr
from hypothesis import given, settings
from hypothesis import strategies as st


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32), d=st.integers(1, 4), na=st.integers(1, 3),
       N=st.integers(5, 120), theta_mna=st.integers(1, 12),
       condition=st.sampled_from(["lower_upper", "unordered", "center_spread"]),
       linkage=st.sampled_from(["median", "centroid", "single", "complete", "average"]),
       deletion=st.sampled_from(["xcs", "paper"]), gamma=st.sampled_from([0.0, 0.71]),
       subsume=st.booleans(), mna_mode=st.sampled_from(["numerosity", "clusters"]))
def test_invariants(seed, d, na, N, theta_mna, condition, linkage, deletion, gamma, subsume,
                    mna_mode):
    rng = np.random.default_rng(seed)
    lo = rng.uniform(-5, 5, size=d)
    ib = np.stack([lo, lo + rng.uniform(0.1, 10, size=d)], 1)
    alo = rng.uniform(-3, 3, size=na)
    ab = np.stack([alo, alo + rng.uniform(0.1, 5, size=na)], 1)
    ag = xcsrr.XCSRR(ib, ab, seed=seed, N=N, theta_mna=theta_mna, condition=condition,
                     linkage=linkage, deletion=deletion, gamma=gamma, theta_ga=3,
                     ga_subsumption=subsume, set_subsumption=subsume, theta_sub=2,
                     mna_mode=mna_mode, max_cover=8, mu=0.3)
    for t in range(60):
        x = rng.uniform(ib[:, 0] - 0.5, ib[:, 1] + 0.5)
        a = ag.act(x, explore=bool(t % 2))
        assert ag.stats()["match_size"] >= 1
        assert np.all(a >= ab[:, 0] - 1e-12) and np.all(a <= ab[:, 1] + 1e-12)
        ag.reward(float(rng.uniform(0, 10)), done=bool(rng.uniform() < 0.2))
        pop = ag.population()
        assert pop["numerosity"].sum() <= N and np.all(pop["numerosity"] >= 1)
        assert np.all(pop["fitness"] >= 0) and np.all(pop["fitness"] <= 1 + 1e-12)
        assert np.all(pop["action"] >= ab[:, 0]) and np.all(pop["action"] <= ab[:, 1])
        assert np.all(pop["lower"] <= pop["upper"])
        assert np.all(np.isfinite(pop["prediction"])) and np.all(pop["error"] >= 0)
        # A test step matches exactly the classifiers containing the (clipped) input.
        y = rng.uniform(ib[:, 0] - 0.5, ib[:, 1] + 0.5)
        ag.act(y, learn=False)
        yc = np.clip(y, ib[:, 0], ib[:, 1])
        matched = np.all((pop["lower"] <= yc) & (yc <= pop["upper"]), axis=1).sum()
        s = ag.stats()
        assert s["match_size"] == matched if not s["fallback"] else matched == 0
    assert len(json.loads(ag.rules("json"))) == len(pop["numerosity"])
