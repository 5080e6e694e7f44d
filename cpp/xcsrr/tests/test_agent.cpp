// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "support.hpp"

using namespace xcsrr;
using test::put;
using test::quiet_params;
using test::unit_bounds;

TEST_CASE("construction validates bounds and parameters") {
  Eigen::MatrixX2d bad(1, 2);
  bad << 1.0, 0.0;
  CHECK_THROWS_AS(Agent(Params{}, bad, unit_bounds(1), 1), std::invalid_argument);
  Params p;
  p.N = 0;
  CHECK_THROWS_AS(Agent(p, unit_bounds(1), unit_bounds(1), 1), std::invalid_argument);
}

TEST_CASE("reward needs a learning act and a finite value") {
  Agent a(quiet_params(), unit_bounds(1), unit_bounds(1), 1);
  CHECK_THROWS_AS(a.reward(1.0, true), std::logic_error);
  const double x[1] = {0.3};
  a.act(x, false, false);  // a test step leaves nothing to credit
  CHECK_THROWS_AS(a.reward(1.0, true), std::logic_error);
  a.act(x, true, true);
  CHECK_THROWS_AS(a.reward(std::nan(""), true), std::invalid_argument);
  a.reward(1.0, true);
  CHECK(a.time() == 1);
}

TEST_CASE("an empty population answers a test step with the centre of the bounds") {
  Eigen::MatrixX2d ab(2, 2);
  ab << -1.0, 3.0, 0.0, 10.0;
  Agent a(quiet_params(), unit_bounds(1), ab, 1);
  const double x[1] = {0.5};
  const double* out = a.act(x, false, false);
  CHECK(out[0] == 1.0);
  CHECK(out[1] == 5.0);
  CHECK(a.macro_size() == 0);  // a test step never covers
}

TEST_CASE("predict is act without learning, and copies continue identically") {
  Agent a(Params{}, unit_bounds(2), unit_bounds(2), 5);
  Rng env(9);
  double x[2];
  for (int t = 0; t < 300; ++t) {
    x[0] = env.uniform();
    x[1] = env.uniform();
    const double* out = a.act(x, true, true);
    a.reward(10.0 * (1.0 - std::fabs(out[0] - x[0])), true);
  }
  const double X[4] = {0.1, 0.2, 0.8, 0.9};
  double P[4];
  Agent b = a;
  a.predict(X, 2, P);
  for (int i = 0; i < 2; ++i) {
    const double* out = b.act(X + 2 * i, false, false);
    CHECK(out[0] == P[2 * i]);
    CHECK(out[1] == P[2 * i + 1]);
  }
  for (int t = 0; t < 50; ++t) {
    x[0] = env.uniform();
    x[1] = 0.5;
    const double* oa = a.act(x, true, true);
    const double va = oa[0];
    const double* ob = b.act(x, true, true);
    CHECK(va == ob[0]);
    a.reward(va, true);
    b.reward(va, true);
  }
  CHECK(a.serialize() == b.serialize());
}

TEST_CASE("insert keeps actions in bounds and the population within N") {
  Params p = quiet_params();
  p.N = 3;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  CHECK(put(a, 0.0, 1.0, {1.7}) >= 0);
  CHECK(a.action(0, 0) == 1.0);  // clipped to the action bounds
  CHECK_THROWS_AS(put(a, 0.0, 1.0, {0.5}, 1, 0, 0.5, 0, 1, 0), std::invalid_argument);
  CHECK_THROWS_AS(put(a, 0.0, 1.0, {0.5}, 1, 0, 0.5, 0, 1, 4), std::invalid_argument);
  for (int i = 0; i < 5; ++i) put(a, 0.0, 1.0, {0.1 * i});
  CHECK(a.micro_size() == 3);
}
