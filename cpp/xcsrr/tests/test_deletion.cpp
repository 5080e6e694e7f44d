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
