// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <stdexcept>
#include <vector>

#include "xcsrr/ring.hpp"

using xcsrr::Ring;

TEST_CASE("a ring keeps its entries oldest first and its slots' buffers") {
  Ring<std::vector<int>> r;
  r.assign(3);
  CHECK(r.capacity() == 3);
  CHECK(r.size() == 0);
  for (int v = 1; v <= 3; ++v) r.push_back().assign(1, v);
  CHECK(r.size() == 3);
  CHECK(r[0][0] == 1);
  CHECK(r[2][0] == 3);
  // The oldest leaves; its slot is the next one pushed, with its old contents.
  const std::vector<int>* first = &r[0];
  r.pop_front();
  CHECK(r.size() == 2);
  CHECK(r[0][0] == 2);
  std::vector<int>& again = r.push_back();
  CHECK(&again == first);
  CHECK(again[0] == 1);
  again[0] = 4;
  CHECK(r[0][0] == 2);
  CHECK(r[1][0] == 3);
  CHECK(r[2][0] == 4);
  CHECK(r.capacity() == 3);
  // A full ring grows by a slot, its entries in order.
  r.push_back().assign(1, 5);
  CHECK(r.capacity() == 4);
  REQUIRE(r.size() == 4);
  for (int i = 0; i < 4; ++i) CHECK(r[i][0] == i + 2);
  CHECK(r.at(3, "x")[0] == 5);
  CHECK_THROWS_AS(r.at(4, "no such entry"), std::out_of_range);
  CHECK_THROWS_AS(r.at(-1, "no such entry"), std::out_of_range);
  r.clear();
  CHECK(r.size() == 0);
  CHECK(r.capacity() == 4);
  CHECK_THROWS_AS(r.at(0, "no such entry"), std::out_of_range);
}

TEST_CASE("an empty ring grows from no slot") {
  Ring<int> r;
  CHECK(r.capacity() == 0);
  r.push_back() = 7;
  r.push_back() = 8;
  CHECK(r.capacity() == 2);
  CHECK(r[0] == 7);
  CHECK(r[1] == 8);
  r.pop_front();
  r.push_back() = 9;  // into the freed slot: no growth
  CHECK(r.capacity() == 2);
  CHECK(r[0] == 8);
  CHECK(r[1] == 9);
}
