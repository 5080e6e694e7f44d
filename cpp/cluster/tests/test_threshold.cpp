// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>

#include "cluster/cluster.hpp"

TEST_CASE("adaptive_threshold: Scott's rule, clamped to [base / 4, 4 base]") {
  // 1-D points 0, 1, 2, 3: variance 1.25, sigma sqrt(1.25), N = 4, exponent -1/5.
  const double p[4] = {0, 1, 2, 3};
  const double want = std::sqrt(1.25) * std::pow(4.0, -1.0 / 5.0);
  CHECK(xcsrr::adaptive_threshold(p, nullptr, 4, 1, 1.0, 1.0) == doctest::Approx(want));
  CHECK(xcsrr::adaptive_threshold(p, nullptr, 4, 1, 0.01, 1.0) == 0.04);
  CHECK(xcsrr::adaptive_threshold(p, nullptr, 4, 1, 100.0, 1.0) == 25.0);
  CHECK(xcsrr::adaptive_threshold(p, nullptr, 1, 1, 0.3, 1.0) == 0.3);
  // Weights 3, 1 on points 0, 4: mean 1, variance (3 + 9) / 4 = 3, N = 4.
  const double q[2] = {0, 4}, w[2] = {3, 1};
  CHECK(xcsrr::adaptive_threshold(q, w, 2, 1, 1.0, 2.0) ==
        doctest::Approx(2.0 * std::sqrt(3.0) * std::pow(4.0, -0.2)));
}
