// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>

#include "cluster/kernels.hpp"

using namespace xcsrr::cluster_detail;

TEST_CASE("distance: Euclidean, summed in coordinate order, exact in 1-D") {
  const double a[4] = {0, 0, 0, 0}, b[4] = {3, 4, 12, 84};
  CHECK(distance(a, b, 1) == 3.0);
  CHECK(distance(a, b, 2) == 5.0);
  CHECK(distance(a, b, 3) == 13.0);
  CHECK(distance(a, b, 4) == 85.0);
  CHECK(squared_distance(a, b, 3) == 169.0);
  const double x = -0.25, y = 0.5;
  CHECK(distance(&x, &y, 1) == 0.75);
}

TEST_CASE("Within decides at the boundary on the exact distance") {
  const double a[2] = {0, 0}, b[2] = {3, 4};
  CHECK(Within(5.0)(a, b, 2));
  CHECK_FALSE(Within(std::nextafter(5.0, 0.0))(a, b, 2));
  CHECK(Within(10.0)(a, b, 2));
  CHECK_FALSE(Within(1.0)(a, b, 2));
}

TEST_CASE("merge_center: moves a by fraction f towards b, clamped to [a, b]") {
  double a[2] = {0.0, 4.0};
  const double b[2] = {2.0, 0.0};
  merge_center(a, b, 2, 0.5);
  CHECK(a[0] == 1.0);
  CHECK(a[1] == 2.0);
  double c[1] = {0.1};
  const double e[1] = {0.3};
  merge_center(c, e, 1, 1.0);
  CHECK(c[0] <= 0.3);
  CHECK(c[0] >= 0.1);
}

TEST_CASE("key_less: distance, then lowest members lexicographically") {
  CHECK(key_less(1.0, 5, 6, 2.0, 0, 1));
  CHECK(key_less(1.0, 0, 9, 1.0, 1, 2));
  CHECK(key_less(1.0, 0, 2, 1.0, 0, 3));
  CHECK_FALSE(key_less(1.0, 0, 3, 1.0, 0, 3));
}

TEST_CASE("condensed: row-major upper triangle") {
  const int n = 4;
  int k = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) CHECK(condensed(n, i, j) == static_cast<std::size_t>(k++));
}

TEST_CASE("MergeFn forwards every argument to the callable") {
  int calls = 0;
  auto f = [&](int a, int b, double d, const double* c) {
    CHECK(a == 1);
    CHECK(b == 2);
    CHECK(d == 0.5);
    CHECK(c == nullptr);
    ++calls;
  };
  MergeFn m(f);
  MergeFn copy = m;
  copy(1, 2, 0.5, nullptr);
  CHECK(calls == 1);
}
