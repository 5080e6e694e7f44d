// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cstdint>
#include <vector>

#include "cluster/merge_heap.hpp"

using namespace xcsrr::cluster_detail;

TEST_CASE("MergeHeap pops by (d, s1, s2)") {
  MergeHeap h;
  const int n = 8;
  std::vector<std::uint8_t> alive(n, 1);
  std::vector<std::uint32_t> stamp(n, 0);
  h.start(n);
  h.push({2.0, 0, 1, 0, 0}, n, alive, stamp);
  h.push({1.0, 3, 4, 3, 0}, n, alive, stamp);
  h.push({1.0, 2, 5, 2, 0}, n, alive, stamp);
  h.push({1.0, 2, 4, 1, 0}, n, alive, stamp);
  MergeEntry e = h.pop();
  CHECK((e.s1 == 2 && e.s2 == 4));
  e = h.pop();
  CHECK((e.s1 == 2 && e.s2 == 5));
  e = h.pop();
  CHECK((e.s1 == 3 && e.s2 == 4));
  e = h.pop();
  CHECK(e.d == 2.0);
  CHECK(h.empty());
}

TEST_CASE("MergeHeap drops stale entries once it holds 4n + 16") {
  MergeHeap h;
  const int n = 1;
  std::vector<std::uint8_t> alive(n, 1);
  std::vector<std::uint32_t> stamp(n, 0);
  h.start(n);
  for (int k = 0; k < 20; ++k) h.push({double(k), 0, 0, 0, 0}, n, alive, stamp);
  CHECK(h.size() == 20);
  stamp[0] = 1;  // every entry so far is stale
  h.push({100.0, 0, 0, 0, 1}, n, alive, stamp);
  CHECK(h.size() == 1);
  CHECK(h.pop().d == 100.0);
}
