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

TEST_CASE("UnionFind: roots_of_ordered gives find's roots where parents never exceed children") {
  // Random joins under the lower root, some paths halved by find between them.
  UnionFind uf;
  const int n = 300;
  uf.reset(n);
  unsigned state = 12345u;
  auto next = [&] { return (state = state * 1103515245u + 12345u) >> 8; };
  for (int step = 0; step < 200; ++step) {
    const int a = static_cast<int>(next() % n), b = static_cast<int>(next() % n);
    uf.join_roots(uf.find(a), uf.find(b));
    if (step % 3 == 0) uf.find(static_cast<int>(next() % n));
  }
  std::vector<int> root(n, -1);
  uf.roots_of_ordered(root.data());
  int roots = 0;
  for (int i = 0; i < n; ++i) {
    CHECK(root[i] == uf.find(i));
    CHECK(root[i] <= i);
    roots += root[i] == i;
  }
  CHECK(roots > 1);
  CHECK(roots < n);
}
