// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <vector>

#include "cluster/duplicates.hpp"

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
