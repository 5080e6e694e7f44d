# SPDX-License-Identifier: MIT
import numpy as np
import pytest
import xcsrr

#: For tests that step a plant: skipped in a core built without the plants and the loop
#: (the learner-only extension of tests/test_sanitizers.py, -DXCSRR_WITH_SIM=OFF).
needs_plants = pytest.mark.skipif(not hasattr(xcsrr._core, "Torso"),
                                  reason="the core was built without the plants")


def near(a, b, tol=1e-12):
    """The one tolerance helper: elementwise |a - b| <= tol * max(1, |b|)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return bool(np.all(np.abs(a - b) <= tol * np.maximum(1.0, np.abs(b))))


@pytest.fixture
def bare_agent():
    """A 1-D agent that never covers (theta_mna = 1) and never runs the GA, with the
    paper's selection, action and prediction mechanics (roulette, no action noise, no action
    update, constant actions, numerosity-weighted Eq. 2, constant predictions, roulette
    parents, Table 1's epsilon_0 in payoff units, XCS's deletion vote, only identical
    children absorbed, the highest plain prediction exploited, every rule's whole fitness
    voting at test, no support prior at test) unless a test asks for others."""
    def make(**kw):
        opts = dict(gamma=0.0, theta_mna=1, theta_ga=1e9, N=50, seed=3,
                    exploration="roulette", action_noise=0.0, action_update="none",
                    action_weight="numerosity", prediction_model="constant",
                    action_model="constant", cluster_by="action",
                    selection="roulette", epsilon_units="payoff", epsilon_0=0.2,
                    best_action_deletion=0.0, absorb_radius=0.0,
                    support_margin=0.0, pessimism=0.0, test_experience=0.0,
                    test_support_prior=0.0, support_target="lowest", edge_step=0.0,
                    q_window=1)
        opts.update(kw)
        return xcsrr.XCSRR([[0.0, 1.0]], [[0.0, 1.0]], **opts)
    return make
