// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <vector>

#include "cluster/sweep.hpp"
#include "helpers.hpp"

using namespace xcsrr::cluster_detail;

TEST_CASE("widest_axis: the coordinate of widest span, the lowest on ties") {
  const std::vector<double> p = {0, 0, 0, 1, 3, 1, 0.5, 1, 3};
  CHECK(SweepOrder::widest_axis(p.data(), 3, 3) == 1);
  const std::vector<double> q = {0, 0, 2, 2};
  CHECK(SweepOrder::widest_axis(q.data(), 2, 2) == 0);
}

TEST_CASE("SweepOrder sorts along the widest axis, ties by position") {
  // Axis 1 is the widest; values 0.5, 0.1, 0.5, 0.3, 0.1.
  const std::vector<double> p = {0.0, 0.5, 0.1, 0.1, 0.0, 0.5, 0.1, 0.3, 0.0, 0.1, 0.2, 0.9};
  const int rep[5] = {0, 1, 2, 3, 4};
  SweepOrder s;
  for (double t : {0.1, 1e-9, 0.0}) {  // bucket sort, then std::sort (too many buckets, t 0)
    const int* order = s.sort(p.data(), 6, 2, rep, 5, t);
    CHECK(s.axis() == 1);
    const std::vector<int> got(order, order + 5);
    CHECK(got == std::vector<int>{1, 4, 3, 0, 2});
  }
  // Positions in rep, not point indices.
  const int rep2[3] = {5, 0, 3};
  const int* order = s.sort(p.data(), 6, 2, rep2, 3, 0.1);
  CHECK(std::vector<int>(order, order + 3) == std::vector<int>{2, 1, 0});
}

TEST_CASE("SweepOrder agrees with a plain sort on random keys") {
  const int n = 300;
  const auto p = xcsrr::cluster_test::random_points(5, n, 2, 40);
  std::vector<int> rep(n);
  for (int i = 0; i < n; ++i) rep[i] = i;
  SweepOrder s;
  const int* order = s.sort(p.data(), n, 2, rep.data(), n, 0.05);
  const int ax = s.axis();
  for (int r = 1; r < n; ++r) {
    const double a = p[order[r - 1] * 2 + ax], b = p[order[r] * 2 + ax];
    CHECK((a < b || (a == b && order[r - 1] < order[r])));
  }
}
