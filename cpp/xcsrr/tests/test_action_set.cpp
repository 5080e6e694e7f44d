// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include "support.hpp"

using namespace xcsrr;
using test::put;
using test::quiet_params;
using test::unit_bounds;

TEST_CASE("matched actions form clusters; exploitation takes the best prediction (Eq. 1)") {
  Agent a(quiet_params(), unit_bounds(1), unit_bounds(1), 1);
  put(a, 0.0, 1.0, {0.1}, 10.0);
  put(a, 0.0, 1.0, {0.9}, 5.0);
  const double x[1] = {0.4};
  const double* out = a.act(x, false, false);
  CHECK(a.last_stats().clusters == 2);
  CHECK(out[0] == 0.1);
  // Eq. 1 weighs predictions by fitness: 20 at fitness 0.01 does not beat 10 at 0.5.
  put(a, 0.0, 1.0, {0.95}, 20.0, 0.0, 0.01);
  put(a, 0.0, 1.0, {0.85}, 5.0, 0.0, 0.01);
  out = a.act(x, false, false);
  // cluster {0.85, 0.9, 0.95}: (5 * 0.5 + 20 * 0.01 + 5 * 0.01) / 0.52 = 5.288 < 10
  CHECK(out[0] == 0.1);
}

TEST_CASE("the applied action is the cluster's weighted mean (Eq. 2)") {
  Params p = quiet_params();
  Agent byfit(p, unit_bounds(1), unit_bounds(1), 1);
  put(byfit, 0.0, 1.0, {0.10}, 10.0, 0.0, 0.2, 0.0, 1.0, 1);
  put(byfit, 0.0, 1.0, {0.14}, 10.0, 0.0, 0.6, 0.0, 1.0, 3);
  const double x[1] = {0.5};
  CHECK(byfit.act(x, false, false)[0] == doctest::Approx((0.10 * 0.2 + 0.14 * 0.6) / 0.8));
  p.action_weight = ActionWeight::Numerosity;
  Agent bynum(p, unit_bounds(1), unit_bounds(1), 1);
  put(bynum, 0.0, 1.0, {0.10}, 10.0, 0.0, 0.2, 0.0, 1.0, 1);
  put(bynum, 0.0, 1.0, {0.14}, 10.0, 0.0, 0.6, 0.0, 1.0, 3);
  CHECK(bynum.act(x, false, false)[0] == doctest::Approx((0.10 + 3 * 0.14) / 4));
  CHECK(bynum.last_stats().clusters == 1);
  CHECK(bynum.last_stats().action_set_size == 2);
}

TEST_CASE("discrete actions: one action set per distinct level") {
  Params p = quiet_params();
  p.action_levels = 3;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  put(a, 0.0, 1.0, {0.5});
  put(a, 0.0, 1.0, {0.5});
  put(a, 0.0, 1.0, {1.0});
  const double x[1] = {0.5};
  a.act(x, false, false);
  CHECK(a.last_stats().clusters == 2);
  CHECK(a.last_stats().threshold == 0.0);
}

TEST_CASE("exploration noise moves explore steps only") {
  Params p = quiet_params();
  p.action_noise = 0.05;
  Agent a(p, unit_bounds(1), unit_bounds(1), 1);
  put(a, 0.0, 1.0, {0.5});
  const double x[1] = {0.5};
  CHECK(a.act(x, false, false)[0] == 0.5);
  double moved = 0.0;
  for (int t = 0; t < 20; ++t) moved += std::fabs(a.act(x, true, false)[0] - 0.5);
  CHECK(moved > 0.0);
  CHECK(moved / 20 < 0.2);
}
