// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <vector>

#include "cluster/union_find.hpp"

using namespace xcsrr::cluster_detail;

TEST_CASE("UnionFind: join_roots keeps the lower root, link sets a parent") {
  UnionFind uf;
  uf.reset(6);
  for (int i = 0; i < 6; ++i) CHECK(uf.find(i) == i);
  uf.join_roots(uf.find(4), uf.find(2));
  CHECK(uf.find(4) == 2);
  uf.join_roots(uf.find(5), uf.find(4));
  CHECK(uf.find(5) == 2);
  uf.link(2, 1);
  CHECK(uf.find(5) == 1);
  CHECK(uf.find(4) == 1);
  CHECK(uf.find(0) == 0);
  CHECK(uf.find(3) == 3);
  uf.join_roots(1, 1);  // no-op
  CHECK(uf.find(1) == 1);
  uf.reset(6);
  CHECK(uf.find(5) == 5);
  CHECK(uf.size() == 6);
}

TEST_CASE("UnionFind: long chains flatten and stay correct") {
  UnionFind uf;
  uf.reset(1000);
  for (int i = 999; i > 0; --i) uf.link(i, i - 1);
  CHECK(uf.find(999) == 0);
  CHECK(uf.find(500) == 0);
}

TEST_CASE("relabel_by_first_appearance numbers groups in order of first use") {
  const std::vector<int> key = {7, 3, 7, 0, 3, 9};
  std::vector<int> seen, labels(6);
  const int k = relabel_by_first_appearance(
      6, 10, [&](int i) { return key[i]; }, seen, labels.data());
  CHECK(k == 4);
  CHECK(labels == std::vector<int>{0, 1, 0, 2, 1, 3});
}
