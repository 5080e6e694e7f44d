// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>

#include "support.hpp"

using namespace xcsrr;
using test::put;
using test::quiet_params;
using test::unit_bounds;

namespace {
void step(Agent& a, double r) {
  const double x[1] = {0.3};
  a.act(x, false, true);
  a.reward(r, true);
}

// The counterfactual credit's tests: the action update at rate 0.5, probe noise 0.1 of
// the action range, clusters of actions within 0.1.
Params counterfactual_params() {
  Params p = quiet_params();
  p.action_update = ActionUpdate::Cacla;
  p.beta_action = 0.5;
  p.action_noise = 0.1;
  p.cluster_threshold = 0.1;
  return p;
}
}  // namespace

TEST_CASE("MAM updates: prediction, then error with the new prediction, then fitness") {
  Agent a(quiet_params(), unit_bounds(1), unit_bounds(1), 1);
  const int s = put(a, 0.0, 1.0, {0.5}, 3.0, 0.0, 0.5);
  step(a, 10.0);  // exp 1, rate 1
  CHECK(a.experience(s) == 1.0);
  CHECK(a.prediction(s) == 10.0);
  CHECK(a.error(s) == 0.0);
  CHECK(a.fitness(s) == doctest::Approx(0.5 + 0.15 * (1.0 - 0.5)));  // alone: share 1
  step(a, 0.0);                                                      // exp 2, rate 1/2
  CHECK(a.prediction(s) == 5.0);
  CHECK(a.error(s) == 2.5);
  CHECK(a.fitness(s) == doctest::Approx(0.575 + 0.15 * (1.0 - 0.575)));
}

TEST_CASE("accuracy is shared by numerosity within the action set") {
  Agent a(quiet_params(), unit_bounds(1), unit_bounds(1), 1);
  // Experienced rules (rate beta) in one cluster, both above epsilon_0 after the update.
  const int A = put(a, 0.0, 1.0, {0.50}, 10.0, 0.30, 0.3, 10.0, 1.0, 2);
  const int B = put(a, 0.0, 1.0, {0.52}, 10.0, 0.25, 0.3, 10.0, 1.0, 1);
  const int C = put(a, 0.0, 1.0, {0.54}, 0.0, 5.0, 0.3, 10.0, 1.0, 1);
  step(a, 10.0);
  const double eA = 0.30 * 0.85, eB = 0.25 * 0.85, eC = 5.0 + 0.15 * (8.5 - 5.0);
  CHECK(a.prediction(C) == doctest::Approx(1.5));
  CHECK(a.error(A) == doctest::Approx(eA));
  CHECK(a.error(C) == doctest::Approx(eC));
  auto k = [](double e) { return 0.1 * std::pow(e / 0.2, -5.0); };
  const double ksum = 2 * k(eA) + k(eB) + k(eC);
  CHECK(a.fitness(A) == doctest::Approx(0.3 + 0.15 * (2 * k(eA) / ksum - 0.3)));
  CHECK(a.fitness(B) == doctest::Approx(0.3 + 0.15 * (k(eB) / ksum - 0.3)));
  CHECK(a.set_size(A) == doctest::Approx(1.0 + 0.15 * (4.0 - 1.0)));
}

TEST_CASE("epsilon_units = range: epsilon_0 times the range of the payoffs credited so far") {
  Params p = quiet_params();
  p.epsilon_units = EpsilonUnits::Range;
  p.epsilon_0 = 0.02;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  // Two experienced rules (rate beta) in one cluster.
  const int A = put(a, 0.0, 1.0, {0.50}, 1.0, 0.0, 0.3, 10.0, 1.0, 1);
  put(a, 0.0, 1.0, {0.52}, 1.0, 0.0, 0.3, 10.0, 1.0, 1);
  CHECK(a.epsilon_threshold() == 0.02);  // no payoff yet: payoff units
  step(a, 1.0);                          // one payoff: range 0, still payoff units
  CHECK(a.epsilon_threshold() == 0.02);
  step(a, 0.0);  // range 1: threshold 0.02 of it
  CHECK(a.epsilon_threshold() == doctest::Approx(0.02));
  step(a, 10.0);  // range 10: threshold 0.2
  CHECK(a.epsilon_threshold() == doctest::Approx(0.2));
  step(a, -10.0);  // range 20: threshold 0.4
  CHECK(a.epsilon_threshold() == doctest::Approx(0.4));
  // Accuracy reads it.
  const double eA = a.error(A);
  REQUIRE(eA > 0.4);
  CHECK(a.accuracy(A) == doctest::Approx(0.1 * std::pow(eA / 0.4, -5.0)));
  const int E = put(a, 0.0, 1.0, {0.9}, 0.0, 0.3);  // not credited: the range stays 20
  CHECK(a.accuracy(E) == 1.0);
  CHECK(a.epsilon_threshold() == doctest::Approx(0.4));
  // clear() forgets the payoffs with the rules: payoff units again until two differ.
  a.clear();
  CHECK(a.epsilon_threshold() == 0.02);
  put(a, 0.0, 1.0, {0.50}, 1.0, 0.0, 0.3, 10.0, 1.0, 1);
  step(a, 5.0);
  CHECK(a.epsilon_threshold() == 0.02);
  step(a, 6.0);
  CHECK(a.epsilon_threshold() == doctest::Approx(0.02));
  // Payoff units: the same error against 0.02 whatever the payoffs.
  p.epsilon_units = EpsilonUnits::Payoff;
  Agent b(p, unit_bounds(1), unit_bounds(1), 1);
  put(b, 0.0, 1.0, {0.50}, 0.0, 0.0, 0.3, 10.0, 1.0, 1);
  step(b, 0.0);
  step(b, -10.0);
  step(b, 10.0);
  const int F = put(b, 0.0, 1.0, {0.9}, 0.0, 0.3);
  CHECK(b.epsilon_threshold() == 0.02);
  CHECK(b.accuracy(F) == doctest::Approx(0.1 * std::pow(0.3 / 0.02, -5.0)));
}

TEST_CASE("epsilon_niche: the set's threshold follows its lowest experienced error") {
  Params p = quiet_params();  // e0 = 0.2 in payoff units
  p.epsilon_niche = 2.0;
  auto k = [](double e, double e0) { return e < e0 ? 1.0 : 0.1 * std::pow(e / e0, -5.0); };
  {
    // Experienced rules (rate beta) credited 0 with prediction 0: errors shrink by 0.85.
    Agent a(p, unit_bounds(1), unit_bounds(1), 1);
    const int A = put(a, 0.0, 1.0, {0.50}, 0.0, 0.02, 0.5, 10.0, 1.0, 1);
    const int B = put(a, 0.0, 1.0, {0.52}, 0.0, 0.10, 0.5, 10.0, 1.0, 1);
    // A new rule's low error does not set the threshold (experience 1 after the update).
    const int C = put(a, 0.0, 1.0, {0.54}, 0.0, 0.001, 0.5, 0.0, 1.0, 1);
    step(a, 0.0);
    const double e0 = 2.0 * 0.02 * 0.85;  // 0.034: above the floor 0.1 x 0.2
    const double kA = k(0.017, e0), kB = k(0.085, e0), kC = k(0.0, e0);
    CHECK(kA == 1.0);
    CHECK(kB == doctest::Approx(0.1 * std::pow(0.085 / 0.034, -5.0)));
    const double ks = kA + kB + kC;
    CHECK(a.fitness(A) == doctest::Approx(0.5 + 0.15 * (kA / ks - 0.5)));
    CHECK(a.fitness(B) == doctest::Approx(0.5 + 0.15 * (kB / ks - 0.5)));
    CHECK(a.fitness(C) == doctest::Approx(0.5 + 0.15 * (kC / ks - 0.5)));
  }
  {
    // An exact rule (error 0): the floor, 0.1 e0 = 0.02.
    Agent a(p, unit_bounds(1), unit_bounds(1), 1);
    const int A = put(a, 0.0, 1.0, {0.50}, 0.0, 0.0, 0.5, 10.0, 1.0, 1);
    const int B = put(a, 0.0, 1.0, {0.52}, 0.0, 0.03, 0.5, 10.0, 1.0, 1);
    step(a, 0.0);
    const double kB = k(0.03 * 0.85, 0.02);
    CHECK(kB == doctest::Approx(0.1 * std::pow(0.0255 / 0.02, -5.0)));
    CHECK(a.fitness(A) == doctest::Approx(0.5 + 0.15 * (1.0 / (1.0 + kB) - 0.5)));
    CHECK(a.fitness(B) == doctest::Approx(0.5 + 0.15 * (kB / (1.0 + kB) - 0.5)));
  }
  {
    // Off (XCS): both below e0, equally accurate.
    p.epsilon_niche = 0.0;
    Agent a(p, unit_bounds(1), unit_bounds(1), 1);
    const int A = put(a, 0.0, 1.0, {0.50}, 0.0, 0.02, 0.5, 10.0, 1.0, 1);
    const int B = put(a, 0.0, 1.0, {0.52}, 0.0, 0.10, 0.5, 10.0, 1.0, 1);
    step(a, 0.0);
    CHECK(a.fitness(A) == doctest::Approx(0.5));
    CHECK(a.fitness(B) == doctest::Approx(0.5));
  }
}

TEST_CASE("Table 2 as printed: signed error, accuracy beta (e / e0)^-gamma, no numerosity") {
  Params p = quiet_params();
  p.table2 = Table2::Paper;
  p.gamma = 0.5;  // Table 2 uses gamma as the accuracy exponent
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  const int A = put(a, 0.0, 1.0, {0.50}, 10.0, 1.0, 0.3, 10.0, 1.0, 3);
  const int B = put(a, 0.0, 1.0, {0.52}, 4.0, 1.0, 0.3, 10.0, 1.0, 1);
  const double x[1] = {0.3};
  a.act(x, false, true);
  a.reward(6.0, true);
  const double pA = 10.0 + 0.15 * (6.0 - 10.0), pB = 4.0 + 0.15 * 2.0;
  const double eA = 1.0 + 0.15 * ((6.0 - pA) - 1.0), eB = 1.0 + 0.15 * ((6.0 - pB) - 1.0);
  CHECK(a.error(A) == doctest::Approx(eA));
  CHECK(a.error(B) == doctest::Approx(eB));
  const double kA = 0.15 * std::pow(eA / 0.2, -0.5), kB = 0.15 * std::pow(eB / 0.2, -0.5);
  CHECK(a.fitness(A) == doctest::Approx(0.3 + 0.15 * (kA / (kA + kB) - 0.3)));
}

TEST_CASE("CACLA moves an action toward the applied one only when the payoff beat it") {
  Params p = quiet_params();
  p.action_update = ActionUpdate::Cacla;
  p.beta_action = 0.5;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  const int A = put(a, 0.0, 1.0, {0.40}, 5.0, 0.0, 0.5);
  const int B = put(a, 0.0, 1.0, {0.48}, 5.0, 0.0, 0.5);
  const double x[1] = {0.3};
  const double applied = a.act(x, false, true)[0];  // the fitness-weighted mean 0.44
  CHECK(applied == doctest::Approx(0.44));
  a.reward(8.0, true);  // beats both predictions
  CHECK(a.action(A, 0) == doctest::Approx(0.40 + 0.5 * (0.44 - 0.40)));
  CHECK(a.action(B, 0) == doctest::Approx(0.48 + 0.5 * (0.44 - 0.48)));
  const double before = a.action(A, 0);
  a.act(x, false, true);
  a.reward(0.0, true);  // below the predictions: no move
  CHECK(a.action(A, 0) == before);
}

TEST_CASE("multi-step credit: r + gamma max PA of the next step") {
  // A at x1 credited with 2 + 0.5 max PA at x2, where B predicts 8 with error eB. With
  // pessimism, B is chosen as 8 - eB but max PA stays Eq. 1's 8.
  auto run = [&](double pessimism, double eB) {
    Params p = quiet_params();
    p.gamma = 0.5;
    p.pessimism = pessimism;
    Agent a(p, unit_bounds(1), unit_bounds(1), 1);
    const int A = put(a, 0.0, 0.5, {0.2}, 0.0, 0.0, 0.5, 10.0);
    const int B = put(a, 0.5001, 1.0, {0.8}, 8.0, eB, 0.5, 10.0);
    const double x1[1] = {0.2}, x2[1] = {0.9};
    a.act(x1, false, true);
    a.reward(2.0, false);  // pending: credited at the next act
    CHECK(a.prediction(A) == 0.0);
    a.act(x2, false, true);
    CHECK(a.prediction(A) == doctest::Approx(0.15 * (2.0 + 0.5 * 8.0)));
    a.reward(8.0, true);
    CHECK(a.prediction(B) == doctest::Approx(8.0));
  };
  run(0.0, 0.0);
  run(1.0, 2.0);  // bootstraps on Eq. 1, not on the pessimistic choice (6)
}

// Advantage learning's pair of states: at x1, A (action 0.2, predicting 4, error 0) is the
// pessimistic choice over C (0.8, 10, error 8: 10 - 8 = 2), while max PA there is Eq. 1's
// 10: the decision's gap is 6. At x2 only B (8) matches: its gap is 0. Advantage 0.5.
struct AdvantagePair {
  Agent agent;
  int A, B;
  const double x1[1] = {0.2}, x2[1] = {0.9};
  static Params params(int window, double gamma, double cut) {
    Params p = quiet_params();
    p.gamma = gamma;
    p.pessimism = 1.0;
    p.advantage = 0.5;
    p.credit_window = window;
    p.credit_cut = cut;
    return p;
  }
  AdvantagePair(int window, double gamma, double cut = 0.0)
      : agent(params(window, gamma, cut), unit_bounds(1), unit_bounds(1), 1) {
    A = put(agent, 0.0, 0.5, {0.2}, 4.0, 0.0, 0.5, 10.0);
    put(agent, 0.0, 0.5, {0.8}, 10.0, 8.0, 0.5, 10.0);
    B = put(agent, 0.5001, 1.0, {0.8}, 8.0, 0.0, 0.5, 10.0);
  }
  // A greedy learning decision at x, then its reward (the episode goes on).
  void step(const double* x, double r) {
    agent.act(x, false, true);
    agent.reward(r, false);
  }
};

TEST_CASE("advantage learning: a bootstrapped payoff less advantage times its decision's gap") {
  {  // one-step credit: A gets 2 + 0.5 * 8 - 0.5 * 6 = 3 (XCS's payoff 6); B's own gap is 0
    AdvantagePair n(1, 0.5);
    Agent& a = n.agent;
    CHECK(a.act(n.x1, false, true)[0] == 0.2);
    a.reward(2.0, false);
    a.act(n.x2, false, true);
    CHECK(a.prediction(n.A) == doctest::Approx(4.0 + 0.15 * (3.0 - 4.0)));
    a.reward(5.0, true);
    CHECK(a.prediction(n.B) == doctest::Approx(8.0 + 0.15 * (5.0 - 8.0)));
  }
  {  // a final payoff takes no gap: A ends the episode with 2
    AdvantagePair n(1, 0.5);
    n.agent.act(n.x1, false, true);
    n.agent.reward(2.0, true);
    CHECK(n.agent.prediction(n.A) == doctest::Approx(4.0 + 0.15 * (2.0 - 4.0)));
  }
  {  // a truncated step bootstraps on max PA at the cut state, less the gap
    AdvantagePair n(1, 0.5);
    n.agent.act(n.x1, false, true);
    n.agent.reward_truncated(2.0, n.x2);
    CHECK(n.agent.prediction(n.A) == doctest::Approx(4.0 + 0.15 * (3.0 - 4.0)));
  }
  {  // gamma 0 (single-step payoffs): no gap is taken
    AdvantagePair n(1, 0.0);
    n.agent.act(n.x1, false, true);
    n.agent.reward(2.0, false);
    CHECK(n.agent.prediction(n.A) == doctest::Approx(4.0 + 0.15 * (2.0 - 4.0)));
  }
}

TEST_CASE("advantage learning in n-step windows: the gap of the first decision, and those run on") {
  {  // A's window of 2 closes at x1 again, on max PA 10 there: 2 + 0.5 * 4 + 0.25 * 10 - 0.5
     // * 6 = 3.5; A's choice there (below max PA) cuts B's window at once: 4 + 0.5 * 10, its
     // own gap 0
    AdvantagePair n(2, 0.5);
    Agent& a = n.agent;
    n.step(n.x1, 2.0);
    n.step(n.x2, 4.0);
    a.act(n.x1, false, true);
    CHECK(a.prediction(n.A) == doctest::Approx(4.0 + 0.15 * (3.5 - 4.0)));
    CHECK(a.prediction(n.B) == doctest::Approx(8.0 + 0.15 * (9.0 - 8.0)));
  }
  {  // a window through exploration (credit_cut 1e6) adds the gaps of the decisions it runs
     // on through: A's window of 3 (rewards 2, 4, 1, then max PA 8) closes with 2 + 0.5 * 4
     // + 0.25 * 1 + 0.125 * 8, plus 0.5 (1 - 0.5) 6 for its second decision (A again,
     // gap 6) and 0.25 (1 - 0.5) 0 for its third (B), less 0.5 * 6: 3.75
    AdvantagePair n(3, 0.5, 1e6);
    Agent& a = n.agent;
    n.step(n.x1, 2.0);
    n.step(n.x1, 4.0);
    n.step(n.x2, 1.0);
    CHECK(a.prediction(n.A) == 4.0);
    a.act(n.x2, false, true);
    CHECK(a.prediction(n.A) == doctest::Approx(4.0 + 0.15 * (3.75 - 4.0)));
    CHECK(a.prediction(n.B) == 8.0);
  }
}

TEST_CASE("linear actions: NLMS on z = (1, (x - c) / h), slopes per range") {
  Params p = quiet_params();
  p.action_update = ActionUpdate::Cacla;
  p.action_model = ActionModel::Linear;
  p.beta_action = 0.5;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  const int A = put(a, 0.0, 1.0, {0.50}, 5.0, 0.0, 0.5);  // centre 0.5, half-width 0.5
  const double x[1] = {0.9};
  const double applied = a.act(x, false, true)[0];
  CHECK(applied == 0.5);
  a.reward(6.0, true);  // beats 5: but applied - own action = 0: nothing moves
  CHECK(a.slope(A, 0, 0) == 0.0);
  const int B = put(a, 0.8, 1.0, {0.56}, 8.0, 0.0, 0.5);
  // Eq. 2 by fitness: A's rose to 0.575 with its first update.
  const double u = (0.575 * 0.50 + 0.5 * 0.56) / 1.075;
  CHECK(a.act(x, false, true)[0] == doctest::Approx(u));
  a.reward(9.0, true);  // beats both (A now predicts 6, B 8)
  // A: z = 0.4 / 0.5 = 0.8, z.z = 1.64; B: centre 0.9, z = 0, z.z = 1.
  const double sA = 0.5 * (u - 0.50) / 1.64, sB = 0.5 * (u - 0.56);
  CHECK(a.action(A, 0) == doctest::Approx(0.5 + sA));
  CHECK(a.slope(A, 0, 0) == doctest::Approx(sA * 0.8 * 2.0));
  CHECK(a.action(B, 0) == doctest::Approx(0.56 + sB));
  CHECK(a.slope(B, 0, 0) == 0.0);
}

TEST_CASE("linear actions: the update reads the raw action, not the clipped one") {
  Params p = quiet_params();
  p.action_update = ActionUpdate::Cacla;
  p.action_model = ActionModel::Linear;
  p.cluster_by = ClusterBy::Offset;
  p.beta_action = 0.5;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  const int A = put(a, 0.0, 1.0, {0.90}, 5.0, 0.0, 0.5);  // centre 0.5, half-width 0.5
  a.set_slope(A, 0, 0, 1.0);                              // raw 1.4 at x = 1, clipped 1
  const int B = put(a, 0.9, 1.0, {0.85}, 5.0, 0.0, 0.5);  // offsets 0.05 apart: one set
  const double x[1] = {1.0};
  const double u = a.act(x, false, true)[0];
  CHECK(a.last_stats().clusters == 1);
  CHECK(u == doctest::Approx(0.5 * (1.0 + 0.85)));  // Eq. 2 on the clipped actions at x
  a.reward(9.0, true);
  // A: z = (1 - 0.5) / 0.5 = 1, z.z = 2, step 0.5 (u - 1.4) / 2 (1.0 in place of 1.4
  // would move it less than half as far).
  const double sA = 0.5 * (u - 1.4) / 2.0;
  CHECK(a.action(A, 0) == doctest::Approx(0.9 + sA));
  CHECK(a.slope(A, 0, 0) == doctest::Approx(1.0 + sA * 1.0 * 2.0));
  // B (beaten too): centre 0.95, half-width 0.05, z = 1, z.z = 2, its action 0.85 at x.
  CHECK(a.action(B, 0) == doctest::Approx(0.85 + 0.5 * (u - 0.85) / 2.0));
}

TEST_CASE("noise_share < 1: the error learns only from the explore steps without noise") {
  Params p = quiet_params();
  p.action_noise = 0.1;
  p.noise_share = 0.5;
  Agent a(p, unit_bounds(1), unit_bounds(1), 5);
  const int s = put(a, 0.0, 1.0, {0.5}, 10.0, 0.0, 0.5, 100.0);
  int noisy = 0, clean = 0;
  for (int t = 0; t < 200; ++t) {
    const double x[1] = {0.3};
    const double u = a.act(x, true, true)[0];
    const double e = a.error(s), pred = a.prediction(s);
    a.reward(4.0, true);
    CHECK(a.prediction(s) == doctest::Approx(pred + 0.15 * (4.0 - pred)));  // every step
    if (u == 0.5) {
      ++clean;
      CHECK(a.error(s) == doctest::Approx(e + 0.15 * (std::fabs(4.0 - a.prediction(s)) - e)));
    } else {
      ++noisy;
      CHECK(a.error(s) == e);
    }
  }
  CHECK(noisy > 70);
  CHECK(clean > 70);
  // noise_share = 1: noise on every explore step.
  Params q = quiet_params();
  q.action_noise = 0.1;
  q.noise_share = 1.0;
  Agent b(q, unit_bounds(1), unit_bounds(1), 5);
  put(b, 0.0, 1.0, {0.5}, 10.0, 0.0, 0.5, 100.0);
  const double x[1] = {0.3};
  int moved = 0;
  for (int t = 0; t < 50; ++t) {
    moved += b.act(x, true, true)[0] != 0.5;
    b.reward(4.0, true);
  }
  CHECK(moved == 50);
}

TEST_CASE("cluster_by: linear actions clustered at x or by their offsets") {
  for (const bool by_offset : {false, true}) {
    CAPTURE(by_offset);
    Params p = quiet_params();
    p.action_model = ActionModel::Linear;
    p.cluster_by = by_offset ? ClusterBy::Offset : ClusterBy::Action;
    Agent a(p, unit_bounds(1), unit_bounds(1), 1);
    const int A = put(a, 0.0, 1.0, {0.2}, 9.0, 0.0, 0.5);
    a.set_slope(A, 0, 0, 1.2);  // 0.2 + 1.2 (1.0 - 0.5) = 0.8 at x = 1
    put(a, 0.0, 1.0, {0.8}, 1.0, 0.0, 0.5);
    const double x[1] = {1.0};
    const double u = a.act(x, false, false)[0];
    // At x both act 0.8: one set at x; offsets 0.2 and 0.8: two, A's predicts more.
    CHECK(a.last_stats().clusters == (by_offset ? 2 : 1));
    CHECK(u == doctest::Approx(0.8));  // the applied action is A's action at x either way
  }
}

TEST_CASE("n-step credit: each set gets the mean of the window's rewards, done flushes") {
  Params p = quiet_params();
  p.credit_window = 3;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  const int A = put(a, 0.0, 0.5, {0.2}, 0.0, 0.0, 0.5);
  const int B = put(a, 0.5001, 1.0, {0.8}, 0.0, 0.0, 0.5);
  const double xa[1] = {0.2}, xb[1] = {0.9};
  // Decisions A, B, A, B with rewards 3, 6, 9, 12; the window is 3 decisions.
  a.act(xa, false, true);
  a.reward(3.0, false);
  a.act(xb, false, true);
  a.reward(6.0, false);
  CHECK(a.prediction(A) == 0.0);  // still pending
  CHECK(a.experience(A) == 0.0);
  a.act(xa, false, true);
  a.reward(9.0, false);  // the first A: (3 + 6 + 9) / 3, first update (rate 1)
  CHECK(a.experience(A) == 1.0);
  CHECK(a.prediction(A) == doctest::Approx(6.0));
  CHECK(a.experience(B) == 0.0);
  a.act(xb, false, true);
  a.reward(12.0, true);  // B: (6 + 9 + 12) / 3; then done: A (9 + 12) / 2, B 12
  CHECK(a.experience(A) == 2.0);
  CHECK(a.prediction(A) == doctest::Approx(6.0 + 0.5 * (10.5 - 6.0)));
  CHECK(a.experience(B) == 2.0);
  CHECK(a.prediction(B) == doctest::Approx(9.0 + 0.5 * (12.0 - 9.0)));
}

namespace {
// n-step Q credit at gamma 0.5 with a window of w: A over [0, 0.5] predicting 4, B over
// (0.5, 1] predicting 8, both experienced (rate beta).
struct NStepPair {
  static Params params(int w) {
    Params p = quiet_params();
    p.credit_window = w;
    p.gamma = 0.5;
    return p;
  }
  explicit NStepPair(int w)
      : agent(params(w), unit_bounds(1), unit_bounds(1), 1),
        A(put(agent, 0.0, 0.5, {0.2}, 4.0, 0.0, 0.5, 100.0)),
        B(put(agent, 0.5001, 1.0, {0.8}, 8.0, 0.0, 0.5, 100.0)) {}
  Agent agent;
  int A, B;
  const double xa[1] = {0.2}, xb[1] = {0.9};  // A's and B's inputs
};
}  // namespace

TEST_CASE("n-step Q credit (gamma > 0): discounted rewards, then gamma^W max PA") {
  // Decisions A, B, A, B, A with rewards 3, 6, 9, 12, 15 under gamma 0.5 and a window of
  // 2: a set is credited at the act two decisions on, on that state's max PA; B's
  // prediction stays 8 (experienced, rate beta 0.15) until its own credit.
  NStepPair n(2);
  Agent& a = n.agent;
  const int A = n.A, B = n.B;
  const double *xa = n.xa, *xb = n.xb;
  a.act(xa, false, true);
  a.reward(3.0, false);
  a.act(xb, false, true);
  a.reward(6.0, false);
  CHECK(a.prediction(A) == 4.0);  // two rewards, awaiting the next state's max PA
  a.act(xa, false, true);         // A: 3 + 0.5 * 6 + 0.25 * 4 (A's own prediction at xa)
  const double pA = 4.0 + 0.15 * (3.0 + 3.0 + 1.0 - 4.0);
  CHECK(a.prediction(A) == doctest::Approx(pA));
  CHECK(a.prediction(B) == 8.0);
  a.reward(9.0, false);
  a.act(xb, false, true);  // B: 6 + 0.5 * 9 + 0.25 * 8
  const double pB = 8.0 + 0.15 * (6.0 + 4.5 + 2.0 - 8.0);
  CHECK(a.prediction(B) == doctest::Approx(pB));
  a.reward(12.0, false);
  // Then a truncated step: the pending B (12) and the new A (15) bootstrap on max PA at
  // the cut state (B's pB, read before either credit), each by its number of rewards.
  a.act(xa, false, true);  // the A of reward 9: 9 + 0.5 * 12 + 0.25 * pA
  const double pA2 = pA + 0.15 * (9.0 + 6.0 + 0.25 * pA - pA);
  CHECK(a.prediction(A) == doctest::Approx(pA2));
  const double xn[1] = {0.9};
  a.reward_truncated(15.0, xn);
  const double pB2 = pB + 0.15 * (12.0 + 0.5 * 15.0 + 0.25 * pB - pB);
  CHECK(a.prediction(B) == doctest::Approx(pB2));
  CHECK(a.prediction(A) == doctest::Approx(pA2 + 0.15 * (15.0 + 0.5 * pB - pA2)));
}

TEST_CASE(
    "n-step Q credit: done credits the discounted rewards alone; a non-greedy "
    "decision cuts the windows") {
  NStepPair n(3);
  Agent& a = n.agent;
  const int A = n.A, B = n.B;
  const double *xa = n.xa, *xb = n.xb;
  a.act(xa, false, true);
  a.reward(2.0, false);
  a.act(xb, false, true);
  a.reward(4.0, true);  // A: 2 + 0.5 * 4, B: 4, no bootstrap
  CHECK(a.prediction(A) == doctest::Approx(4.0 + 0.15 * (4.0 - 4.0)));
  CHECK(a.prediction(B) == doctest::Approx(8.0 + 0.15 * (4.0 - 8.0)));
  // Two rules at x = 0.9, C predicting 20 (the greedy choice) and D 1; every decision
  // explores (a uniform cluster). D's choice ends A's window at once, on max PA 20 there
  // (credit_cut 0); C's, or any choice at a cut of 1e6 error thresholds, leaves it open.
  Params q = quiet_params();
  q.credit_window = 3;
  q.gamma = 0.5;
  q.exploration = Exploration::Epsilon;
  q.epsilon = 1.0;
  int seen[2][2] = {{0, 0}, {0, 0}};  // [cut 0 / 1e6][C / D chosen]
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    for (int c = 0; c < 2; ++c) {
      q.credit_cut = c == 0 ? 0.0 : 1e6;
      Agent b(q, unit_bounds(1), unit_bounds(1), seed);
      const int A2 = put(b, 0.0, 0.5, {0.2}, 4.0, 0.0, 0.5, 100.0);
      put(b, 0.5001, 1.0, {0.8}, 20.0, 0.0, 0.5, 100.0);
      put(b, 0.5001, 1.0, {0.1}, 1.0, 0.0, 0.5, 100.0);
      b.act(xa, true, true);
      b.reward(2.0, false);
      const bool d = b.act(xb, true, true)[0] < 0.5;
      ++seen[c][d];
      if (c == 0 && d)
        CHECK(b.prediction(A2) == doctest::Approx(4.0 + 0.15 * (2.0 + 0.5 * 20.0 - 4.0)));
      else
        CHECK(b.prediction(A2) == 4.0);
    }
  }
  CHECK(seen[0][0] > 5);
  CHECK(seen[0][1] > 5);
}

TEST_CASE("n-step credit needs a window within bounds") {
  Params p = quiet_params();
  p.credit_window = 2;
  p.gamma = 0.5;
  CHECK_NOTHROW(p.validate());
  p.gamma = 0.0;
  p.credit_window = kMaxCreditWindow + 1;
  CHECK_THROWS_AS(p.validate(), std::invalid_argument);
  p.credit_window = 0;
  CHECK_THROWS_AS(p.validate(), std::invalid_argument);
}

TEST_CASE("counterfactual credit: every cluster learns its own payoff, probes move actions") {
  Agent a(counterfactual_params(), unit_bounds(1), unit_bounds(1), 1);
  // Two clusters: {A, B} around 0.2 and C at 0.8 (predictions 5, experienced: rate beta).
  const int A = put(a, 0.0, 1.0, {0.18}, 5.0, 0.0, 0.5, 100.0);
  const int B = put(a, 0.0, 1.0, {0.22}, 5.0, 0.0, 0.5, 100.0);
  const int C = put(a, 0.0, 1.0, {0.80}, 5.0, 0.0, 0.5, 100.0);
  const double x[1] = {0.3};
  const int K = a.counterfactual_act(x);
  REQUIRE(K == 2);
  const int low = a.waiting_actions(0)[0] < a.waiting_actions(0)[1] ? 0 : 1;
  CHECK(a.waiting_actions(0)[low] == doctest::Approx(0.20));
  CHECK(a.waiting_actions(0)[1 - low] == doctest::Approx(0.80));
  const double probe_low = a.waiting_probes(0)[low];
  const double probe_high = a.waiting_probes(0)[1 - low];
  CHECK(probe_low != 0.20);  // the noise was drawn
  // The low cluster's probe beats its action (9 > 8); the high one's does not (1 < 2).
  double plain[2], probe[2];
  plain[low] = 8.0, probe[low] = 9.0;
  plain[1 - low] = 2.0, probe[1 - low] = 1.0;
  a.reward_counterfactual(plain, probe);
  // Each cluster's prediction moves by beta toward its own payoff, error likewise.
  CHECK(a.prediction(A) == doctest::Approx(5.0 + 0.15 * 3.0));
  CHECK(a.prediction(B) == doctest::Approx(5.0 + 0.15 * 3.0));
  CHECK(a.prediction(C) == doctest::Approx(5.0 + 0.15 * -3.0));
  CHECK(a.error(C) == doctest::Approx(0.15 * std::fabs(2.0 - (5.0 - 0.45))));
  // Alone in its cluster, C's fitness share is 1; A and B share theirs.
  CHECK(a.fitness(C) == doctest::Approx(0.5 + 0.15 * (1.0 - 0.5)));
  CHECK(a.fitness(A) == doctest::Approx(0.5 + 0.15 * (0.5 - 0.5)));
  // The low cluster's rules step toward its probe; C stays.
  CHECK(a.action(A, 0) == doctest::Approx(0.18 + 0.5 * (probe_low - 0.18)));
  CHECK(a.action(B, 0) == doctest::Approx(0.22 + 0.5 * (probe_low - 0.22)));
  CHECK(a.action(C, 0) == 0.80);
  (void)probe_high;
  // Once credited, or after a learning act, there is nothing to credit.
  CHECK_THROWS_AS(a.reward_counterfactual(plain, probe), std::logic_error);
  a.counterfactual_act(x);
  a.act(x, false, true);
  CHECK_THROWS_AS(a.reward_counterfactual(plain, probe), std::logic_error);
  a.reward(1.0, true);
  // Non-finite payoffs are refused before anything changes.
  a.counterfactual_act(x);
  const double before = a.prediction(C);
  double bad[2] = {NAN, 1.0};
  CHECK_THROWS_AS(a.reward_counterfactual(bad, probe), std::invalid_argument);
  CHECK(a.prediction(C) == before);
  // Multi-step or windowed credit has no counterfactual form.
  Params q = quiet_params();
  q.gamma = 0.5;
  Agent m(q, unit_bounds(1), unit_bounds(1), 1);
  CHECK_THROWS_AS(m.counterfactual_act(x), std::invalid_argument);
}

TEST_CASE("counterfactual credit: each cluster's action is Eq. 2 as a learning act applies it") {
  Params p = quiet_params();
  p.action_weight = ActionWeight::Fitness;
  p.cluster_threshold = 0.1;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  // A cluster whose fitness sums to zero takes the numerosity-weighted mean:
  // (1 * 0.20 + 3 * 0.24) / 4 = 0.23; the other, fitness-weighted:
  // (0.2 * 0.70 + 0.6 * 0.78) / 0.8 = 0.76.
  put(a, 0.0, 1.0, {0.20}, 5.0, 0.0, 0.0, 100.0, 1.0, 1);
  put(a, 0.0, 1.0, {0.24}, 5.0, 0.0, 0.0, 100.0, 1.0, 3);
  put(a, 0.0, 1.0, {0.70}, 5.0, 0.0, 0.2, 100.0, 1.0, 1);
  put(a, 0.0, 1.0, {0.78}, 5.0, 0.0, 0.6, 100.0, 1.0, 1);
  const double x[1] = {0.5};
  REQUIRE(a.counterfactual_act(x) == 2);
  const double* c = a.waiting_actions(0);
  const double lo = std::min(c[0], c[1]), hi = std::max(c[0], c[1]);
  CHECK(lo == doctest::Approx(0.23));
  CHECK(hi == doctest::Approx(0.76));
}

TEST_CASE("counterfactual credit deferred: decisions wait oldest first and refresh") {
  Agent a(counterfactual_params(), unit_bounds(1), unit_bounds(1), 1);
  const int A = put(a, 0.0, 1.0, {0.20}, 5.0, 0.0, 0.5, 100.0);
  put(a, 0.0, 1.0, {0.80}, 5.0, 0.0, 0.5, 100.0);
  const double x[1] = {0.3};
  // Three decisions with keep 2: the first is dropped; two wait.
  for (int i = 0; i < 3; ++i) REQUIRE(a.counterfactual_act(x, 2) == 2);
  REQUIRE(a.counterfactual_waiting() == 2);
  CHECK_THROWS_AS(a.waiting_actions(2), std::out_of_range);
  CHECK_THROWS_AS(a.counterfactual_act(x, 0), std::invalid_argument);
  const int low = a.waiting_actions(1)[0] < a.waiting_actions(1)[1] ? 0 : 1;
  const double p_old = a.waiting_probes(0)[low], p_new = a.waiting_probes(1)[low];
  CHECK(p_old != p_new);  // each decision drew its own noise
  // The oldest is credited: the low cluster's rule A moves halfway to its probe.
  double plain[2], probe[2];
  plain[low] = 8.0, probe[low] = 9.0;
  plain[1 - low] = 2.0, probe[1 - low] = 1.0;
  a.reward_counterfactual(plain, probe);
  REQUIRE(a.counterfactual_waiting() == 1);
  const double moved = 0.20 + 0.5 * (p_old - 0.20);
  CHECK(a.action(A, 0) == doctest::Approx(moved));
  // The newer one still holds the actions of its decision until refreshed; then its
  // low cluster is A as it is now, its probe the same noise around it.
  CHECK(a.waiting_actions(0)[low] == doctest::Approx(0.20));
  REQUIRE(a.refresh_counterfactual() == 2);
  CHECK(a.waiting_actions(0)[low] == doctest::Approx(moved));
  CHECK(a.waiting_probes(0)[low] == doctest::Approx(moved + (p_new - 0.20)));
  CHECK(a.waiting_actions(0)[1 - low] == doctest::Approx(0.80));
  a.act(x, false, true);  // a learning act cancels what waits
  CHECK(a.counterfactual_waiting() == 0);
  CHECK_THROWS_AS(a.refresh_counterfactual(), std::logic_error);
}
