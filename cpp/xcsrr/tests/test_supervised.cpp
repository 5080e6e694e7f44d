// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "support.hpp"

using namespace xcsrr;
using test::quiet_params;

namespace {
// One rule over x in [0, 4] (interval [1, 3]: c = 2, h = 1, R = 4), actions in [-10, 10].
Agent one_rule(FitUpdate update) {
  Params p = quiet_params();
  p.action_model = ActionModel::Linear;
  p.fit_update = update;
  p.rls_delta = 100.0;
  p.eta = 0.5;
  Eigen::MatrixX2d in(1, 2), out(1, 2);
  in << 0.0, 4.0;
  out << -10.0, 10.0;
  Agent a(p, in, out, 1);
  const double g1[1] = {1.0}, g2[1] = {3.0}, act[1] = {1.0};
  a.insert(g1, g2, act, 0.0, 0.0, 0.5, 0.0, 0.0, 1.0, 1);
  return a;
}
}  // namespace

TEST_CASE("a supervised trial moves one rule by recursive least squares") {
  Agent a = one_rule(FitUpdate::Rls);
  const double x[1] = {2.5}, y[1] = {3.0};
  a.fit(x, y);
  // z = (1, 0.5), P = 100 I, k = (100, 50) / 126, residual 2; slope in units of R / h = 4.
  CHECK(a.action(0, 0) == doctest::Approx(1.0 + 200.0 / 126.0));
  CHECK(a.slope(0, 0, 0) == doctest::Approx(100.0 / 126.0 * 4.0));
  CHECK(a.error(0) == doctest::Approx(2.0 / 20.0));
  double est = 0.0;
  a.estimate(x, 1, &est);
  CHECK(est == doctest::Approx(1.0 + 2.0 * 125.0 / 126.0));
}

TEST_CASE("a supervised trial moves one rule by normalised least mean squares") {
  Agent a = one_rule(FitUpdate::Nlms);
  const double x[1] = {2.5}, y[1] = {3.0};
  a.fit(x, y);
  const double step = 0.5 * 2.0 / 1.25;
  CHECK(a.action(0, 0) == doctest::Approx(1.0 + step));
  CHECK(a.slope(0, 0, 0) == doctest::Approx(step * 0.5 * 4.0));
}

TEST_CASE("a supervised trial refuses a non-finite target and covers an empty match set") {
  Params p = quiet_params();
  Agent a(p, test::unit_bounds(2), test::unit_bounds(1), 2);
  const double x[2] = {0.3, 0.6}, bad[1] = {std::nan("")}, y[1] = {0.25};
  CHECK_THROWS_AS(a.fit(x, bad), std::invalid_argument);
  CHECK(a.macro_size() == 0);
  a.fit(x, y);
  REQUIRE(a.macro_size() == 1);
  double est = 0.0;
  a.estimate(x, 1, &est);
  CHECK(est == doctest::Approx(0.25));
}

TEST_CASE("a held-out trial measures a rule and a training trial of a split trains it") {
  Agent a = one_rule(FitUpdate::Rls);
  const double x[1] = {2.5}, y[1] = {3.0};
  a.fit(x, y, Agent::FitRole::Evaluate);
  CHECK(a.action(0, 0) == 1.0);
  CHECK(a.slope(0, 0, 0) == 0.0);
  CHECK(a.error(0) == doctest::Approx(2.0 / 20.0));
  a.fit(x, y, Agent::FitRole::Train);
  CHECK(a.action(0, 0) == doctest::Approx(1.0 + 200.0 / 126.0));
  CHECK(a.error(0) == doctest::Approx(2.0 / 20.0));  // untouched by the training trial
  // A held-out input that nothing matches covers nothing.
  const double far[1] = {0.2};
  a.fit(far, y, Agent::FitRole::Evaluate);
  CHECK(a.macro_size() == 1);
  a.fit(far, y, Agent::FitRole::Train);
  CHECK(a.macro_size() == 2);
}
