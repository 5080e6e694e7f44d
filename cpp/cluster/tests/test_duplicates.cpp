// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "cluster/duplicates.hpp"
#include "cluster/sweep.hpp"
#include "common/rng.hpp"

using namespace xcsrr::cluster_detail;

TEST_CASE("Duplicates: groups by first appearance, -0.0 equal to 0.0, weights summed") {
  const std::vector<double> p = {1, 2, 0.0, 5, 1, 2, -0.0, 5, 3, 3, 1, 2};
  const std::vector<double> w = {1, 2, 3, 4, 5, 6};
  Duplicates d;
  CHECK(d.group(p.data(), 6, 2) == 3);
  CHECK(d.groups() == 3);
  const int expect[6] = {0, 1, 0, 1, 2, 0};
  for (int i = 0; i < 6; ++i) CHECK(d.group_of(i) == expect[i]);
  CHECK(d.representatives()[0] == 0);
  CHECK(d.representatives()[1] == 1);
  CHECK(d.representatives()[2] == 4);
  d.collapse(p.data(), 6, 2, w.data());
  CHECK(d.points()[0] == 1);
  CHECK(d.points()[3] == 5);
  CHECK(d.points()[4] == 3);
  CHECK(d.weights()[0] == 1 + 3 + 6);
  CHECK(d.weights()[1] == 2 + 4);
  CHECK(d.weights()[2] == 5);
  d.collapse(p.data(), 6, 2, nullptr);
  CHECK(d.weights()[0] == 3);
}

TEST_CASE("Duplicates: all distinct and all equal") {
  std::vector<double> p(100);
  for (int i = 0; i < 100; ++i) p[i] = i * 0.5;
  Duplicates d;
  CHECK(d.group(p.data(), 100, 1) == 100);
  for (int i = 0; i < 100; ++i) CHECK(d.group_of(i) == i);
  std::fill(p.begin(), p.end(), 0.25);
  CHECK(d.group(p.data(), 50, 2) == 1);
}

TEST_CASE("Duplicates: group_sorted on the sweep's order of all points gives group()'s groups") {
  // Clumps of equal points (GA children copy their parents' actions), -0.0 beside 0.0,
  // equal coordinates on the sweep axis with the others different, at sizes around the
  // bucket sort's limits; and the sweep's order of the distinct points agrees with sort().
  xcsrr::Rng rng(11);
  for (const int dim : {2, 3}) {
    for (const int n : {1, 2, 9, 40, 200, 384}) {
      std::vector<double> p(static_cast<std::size_t>(n) * dim);
      for (int i = 0; i < n; ++i) {
        const int from = static_cast<int>(rng.below(static_cast<std::uint64_t>(i) + 1));
        const double u = rng.uniform();
        for (int k = 0; k < dim; ++k) {
          double& v = p[static_cast<std::size_t>(i) * dim + k];
          if (i > 0 && u < 0.4)
            v = p[static_cast<std::size_t>(from) * dim + k];  // a copy of an earlier point
          else if (u < 0.6)
            v = k == 0 ? 0.25 : std::floor(rng.uniform() * 4) / 4;  // equal on axis 0
          else
            v = std::floor(rng.uniform() * 50) / 50;
          if (v == 0.0 && rng.uniform() < 0.5) v = -0.0;
        }
      }
      Duplicates hashed, sorted;
      const int m = hashed.group(p.data(), n, dim);
      SweepOrder all, reps;
      const int* order = all.sort_all(p.data(), n, dim);
      REQUIRE(sorted.group_sorted(p.data(), n, dim, order, all.axis()) == m);
      for (int i = 0; i < n; ++i) CHECK(sorted.group_of(i) == hashed.group_of(i));
      for (int g = 0; g < m; ++g) CHECK(sorted.representatives()[g] == hashed.representatives()[g]);
      const int* want = reps.sort(p.data(), n, dim, hashed.representatives(), m);
      const int* got = all.distinct(sorted, n);
      CHECK(std::vector<int>(got, got + m) == std::vector<int>(want, want + m));
    }
  }
}
