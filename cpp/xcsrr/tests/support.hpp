// SPDX-License-Identifier: MIT
// Small builders shared by the learner's tests.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "xcsrr/agent.hpp"

namespace xcsrr::test {

inline Eigen::MatrixX2d unit_bounds(int rows) {
  Eigen::MatrixX2d b(rows, 2);
  b.col(0).setZero();
  b.col(1).setOnes();
  return b;
}

// The paper's mechanics with nothing random in the update: no GA (theta_ga huge), no
// noise, no action update, no don't-cares, constant predictions, roulette parents.
inline Params quiet_params() {
  Params p;
  p.N = 100;
  p.theta_ga = 1e9;
  p.action_noise = 0.0;
  p.action_update = ActionUpdate::None;
  p.p_hash = 0.0;
  p.theta_mna = 1;
  p.gamma = 0.0;
  p.advantage = 0.0;                               // multi-step payoffs as XCS's, r + gamma max PA
  p.prediction_model = PredictionModel::Constant;  // the hand-computed updates of XCS
  p.action_model = ActionModel::Constant;          // and its constant actions
  p.cluster_by = ClusterBy::Action;
  p.selection = Selection::Roulette;
  p.exploration = Exploration::Roulette;   // the paper's explore steps
  p.epsilon_units = EpsilonUnits::Payoff;  // Table 1's epsilon_0 = 0.2 in payoff units
  p.epsilon_0 = 0.2;
  p.best_action_deletion = 0.0;              // XCS's deletion vote
  p.absorb_radius = 0.0;                     // only identical children are absorbed (XCS)
  p.support_margin = 0.0;                    // the highest prediction wins (XCS)
  p.pessimism = 0.0;                         // predictions read as they are (XCS)
  p.clip_test = false;                       // test decisions read them as learning ones do
  p.test_support_prior = 0.0;                // and without a support prior
  p.support_target = SupportTarget::Lowest;  // which, set, shrinks toward the lowest payoff
  p.q_window = 1;                            // one-step Q credit (XCS)
  p.edge_step = 0.0;                         // the applied action is the cluster's (XCSRR)
  return p;
}

// A rule over [lo, hi] in every input with the given action, prediction, error,
// fitness, experience, set size and numerosity.
inline int put(Agent& a, double lo, double hi, std::vector<double> action, double p = 10.0,
               double e = 0.0, double f = 0.5, double exp = 0.0, double as = 1.0, int n = 1) {
  std::vector<double> g1(a.n_inputs(), lo), g2(a.n_inputs(), hi);
  return a.insert(g1.data(), g2.data(), action.data(), p, e, f, exp, 0.0, as, n);
}

}  // namespace xcsrr::test
