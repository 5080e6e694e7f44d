// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include "support.hpp"

using namespace xcsrr;
using test::put;
using test::quiet_params;
using test::unit_bounds;

TEST_CASE("XCS deletion vote: set size times numerosity, scaled for weak experienced rules") {
  Agent a(quiet_params(), unit_bounds(1), unit_bounds(1), 1);
  const int A = put(a, 0.0, 1.0, {0.1}, 1.0, 0.0, 0.01, 30.0, 4.0, 2);
  const int B = put(a, 0.0, 1.0, {0.5}, 1.0, 0.0, 0.9, 30.0, 2.0, 1);
  const int C = put(a, 0.0, 1.0, {0.9}, 1.0, 0.0, 0.001, 5.0, 3.0, 1);
  const double fbar = (0.01 + 0.9 + 0.001) / 4;
  CHECK(a.deletion_vote(A) == doctest::Approx(4.0 * 2 * fbar / 0.005));
  CHECK(a.deletion_vote(B) == 2.0);
  CHECK(a.deletion_vote(C) == 3.0);  // not experienced: no fitness factor
}

TEST_CASE("the paper's deletion vote: numerosity over fitness") {
  Params p = quiet_params();
  p.deletion = Deletion::Paper;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  const int A = put(a, 0.0, 1.0, {0.1}, 1.0, 0.0, 0.01, 30.0, 4.0, 2);
  const int C = put(a, 0.0, 1.0, {0.9}, 1.0, 0.0, 0.001, 5.0, 3.0, 1);
  CHECK(a.deletion_vote(A) == doctest::Approx(2 / 0.005));
  CHECK(a.deletion_vote(C) == doctest::Approx(1 / 0.001));
}

TEST_CASE("the deletion roulette follows the votes") {
  // A's vote 364 against 2 + 3 + 1: A loses a micro-classifier ~98% of the time; without
  // the fitness factor (8 against 6) it would be ~57%.
  int hits = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    Params p = quiet_params();
    p.N = 4;
    Agent a(p, unit_bounds(1), unit_bounds(1), seed);
    const int A = put(a, 0.0, 1.0, {0.1}, 1.0, 0.0, 0.01, 30.0, 4.0, 2);
    put(a, 0.0, 1.0, {0.5}, 1.0, 0.0, 0.9, 30.0, 2.0, 1);
    put(a, 0.0, 1.0, {0.9}, 1.0, 0.0, 0.001, 5.0, 3.0, 1);
    put(a, 0.0, 1.0, {0.7}, 1.0, 0.0, 0.9, 0.0, 1.0, 1);  // the fifth micro-classifier
    CHECK(a.micro_size() == 4);
    hits += a.numerosity(A) == 1;
  }
  CHECK(hits >= 90);
}

TEST_CASE("best-action map: shares follow the best cluster, votes grow for the others") {
  Params p = quiet_params();
  p.best_action_deletion = 10.0;
  p.best_action_margin = 5.0;  // 5 x 0.2 = 1 payoff unit
  p.best_action_rate = 0.1;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  // Two clusters: B at 0.2 predicts 9.5 (within 1 of A's 10), C at 0.9 predicts 5.
  const int A = put(a, 0.0, 1.0, {0.50}, 10.0, 0.0, 0.5, 30.0, 2.0, 1);
  const int B = put(a, 0.0, 1.0, {0.20}, 9.5, 0.0, 0.5, 30.0, 2.0, 1);
  const int C = put(a, 0.0, 1.0, {0.90}, 5.0, 0.0, 0.5, 30.0, 2.0, 1);
  CHECK(a.best_action(C) == 1.0);  // a new rule starts as best
  const double x[1] = {0.3};
  a.act(x, false, true);
  a.reward(10.0, true);
  CHECK(a.best_action(A) == 1.0);
  CHECK(a.best_action(B) == 1.0);
  CHECK(a.best_action(C) == doctest::Approx(0.9));
  a.act(x, false, false);  // test steps leave the shares alone
  CHECK(a.best_action(C) == doctest::Approx(0.9));
  // XCS's vote as n times 1 + 10 (1 - b); the fitness factor does not apply (equal F).
  CHECK(a.deletion_vote(C) == doctest::Approx(a.set_size(C) * (1.0 + 10.0 * 0.1)));
  CHECK(a.deletion_vote(A) == doctest::Approx(a.set_size(A)));
  // Off (best_action_deletion = 0, Table 1): no shares are kept and the vote is XCS's.
  Params q = quiet_params();
  Agent b(q, unit_bounds(1), unit_bounds(1), 1);
  put(b, 0.0, 1.0, {0.50}, 10.0, 0.0, 0.5, 30.0, 2.0, 1);
  const int D = put(b, 0.0, 1.0, {0.90}, 5.0, 0.0, 0.5, 30.0, 2.0, 1);
  b.act(x, false, true);
  b.reward(10.0, true);
  CHECK(b.best_action(D) == 1.0);
  CHECK(b.deletion_vote(D) == doctest::Approx(b.set_size(D)));
}
