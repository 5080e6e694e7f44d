// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <algorithm>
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
  {
    const int* order = s.sort(p.data(), 6, 2, rep, 5);
    CHECK(s.axis() == 1);
    const std::vector<int> got(order, order + 5);
    CHECK(got == std::vector<int>{1, 4, 3, 0, 2});
  }
  // Positions in rep, not point indices.
  const int rep2[3] = {5, 0, 3};
  const int* order = s.sort(p.data(), 6, 2, rep2, 3);
  CHECK(std::vector<int>(order, order + 3) == std::vector<int>{2, 1, 0});
}

TEST_CASE("SweepOrder agrees with a plain sort on random keys") {
  const int n = 300;
  const auto p = xcsrr::cluster_test::random_points(5, n, 2, 40);
  std::vector<int> rep(n);
  for (int i = 0; i < n; ++i) rep[i] = i;
  SweepOrder s;
  const int* order = s.sort(p.data(), n, 2, rep.data(), n);
  const int ax = s.axis();
  for (int r = 1; r < n; ++r) {
    const double a = p[order[r - 1] * 2 + ax], b = p[order[r] * 2 + ax];
    CHECK((a < b || (a == b && order[r - 1] < order[r])));
  }
}

TEST_CASE("SweepOrder: clumped keys, equal keys, and a range that overflows") {
  // Every key one value (no sort), most keys in one bucket beside a far one (the
  // insertion sort does the work), finite keys up to +-1e308 (the range overflows:
  // std::sort) and infinite ones;
  // each against the order by (key, position).
  std::vector<std::vector<double>> cases;
  cases.push_back(std::vector<double>(40, 0.5));
  std::vector<double> clump(60);
  for (int i = 0; i < 60; ++i) clump[i] = i == 7 ? 1e6 : 1e-9 * ((i * 37) % 11);
  cases.push_back(clump);
  std::vector<double> wide(30), infinite(30);
  for (int i = 0; i < 30; ++i) {
    wide[i] = (i % 3 == 0 ? -1e308 : 1e308) * (((i * 7) % 5) / 4.0);    // finite, span 2e308
    infinite[i] = (i % 3 == 0 ? -1e308 : 1e308) * ((i * 7) % 5) / 4.0;  // -inf to inf
  }
  cases.push_back(wide);
  cases.push_back(infinite);
  SweepOrder s;
  for (const auto& keys : cases) {
    const int n = static_cast<int>(keys.size());
    std::vector<int> rep(n), want(n);
    for (int i = 0; i < n; ++i) rep[i] = want[i] = i;
    std::stable_sort(want.begin(), want.end(), [&](int a, int b) { return keys[a] < keys[b]; });
    const int* order = s.sort(keys.data(), n, 1, rep.data(), n);
    CHECK(std::vector<int>(order, order + n) == want);
  }
}
