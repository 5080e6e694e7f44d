// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <vector>

#include "cluster/dendrogram.hpp"

using namespace xcsrr::cluster_detail;

TEST_CASE("sort_and_label: rows by height, clusters renumbered as SciPy does") {
  // 4 points; merge order (0,1)@2 -> 4, (2,3)@1 -> 5, (4,5)@3 -> 6.
  std::vector<double> Z = {0, 1, 2, 2, 2, 3, 1, 2, 4, 5, 3, 4};
  sort_and_label(Z.data(), 4, nullptr);
  const std::vector<double> want = {2, 3, 1, 2, 0, 1, 2, 2, 4, 5, 3, 4};
  CHECK(Z == want);
  // Weighted sizes.
  std::vector<double> Zw = {0, 1, 2, 2, 2, 3, 1, 2, 4, 5, 3, 4};
  const double w[4] = {1, 2, 3, 4};
  sort_and_label(Zw.data(), 4, w);
  CHECK(Zw[3] == 7);
  CHECK(Zw[7] == 3);
  CHECK(Zw[11] == 10);
}

TEST_CASE("sort_and_label leaves sorted rows alone") {
  std::vector<double> Z = {0, 1, 1, 5, 2, 3, 2, 2, 4, 5, 3, 4};
  const auto before = Z;
  sort_and_label(Z.data(), 4, nullptr);
  CHECK(Z == before);
}
