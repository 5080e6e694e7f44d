// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "xcsrr/population.hpp"

using namespace xcsrr;

namespace {
Population make(int N, int d, int na, Condition c = Condition::LowerUpper) {
  Population p;
  p.allocate(Population::capacity_for(N), d, na, c);
  p.clear();
  return p;
}
}  // namespace

TEST_CASE("capacity is N plus the two staged GA children") {
  CHECK(Population::capacity_for(10) == 12);
  Population p = make(3, 1, 1);
  CHECK(p.cap == 5);
  CHECK(p.free.size() == 5);
}

TEST_CASE("slots come lowest first, are reused last-freed first and run out") {
  Population p = make(1, 1, 1);  // capacity 3
  CHECK(p.alloc_slot() == 0);
  CHECK(p.alloc_slot() == 1);
  CHECK(p.alloc_slot() == 2);
  CHECK(p.alive_count == 3);
  CHECK(p.hw == 3);
  CHECK_THROWS_AS(p.alloc_slot(), std::logic_error);
  const auto g = p.gen[1];
  p.num[1] = 1;
  p.free_slot(1);
  CHECK(p.gen[1] == g + 1);  // generation bumped: pending sets see the slot changed
  CHECK(!p.alive[1]);
  CHECK(std::isinf(p.lo[1]));
  CHECK(p.alloc_slot() == 1);
}

TEST_CASE("genes read as the condition says") {
  const double a[2] = {0.7, 0.5}, b[2] = {0.2, -0.1};
  Population lu = make(2, 2, 1, Condition::LowerUpper);
  int s = lu.alloc_slot();
  lu.set_genes(s, a, b);
  CHECK(lu.g1[0 * lu.cap + s] == 0.2);  // ordered: swapped
  CHECK(lu.lo[0 * lu.cap + s] == 0.2);
  CHECK(lu.hi[0 * lu.cap + s] == 0.7);
  Population un = make(2, 2, 1, Condition::Unordered);
  s = un.alloc_slot();
  un.set_genes(s, a, b);
  CHECK(un.g1[s] == 0.7);  // kept as given
  CHECK(un.lo[s] == 0.2);
  CHECK(un.hi[s] == 0.7);
  Population cs = make(2, 2, 1, Condition::CenterSpread);
  s = cs.alloc_slot();
  cs.set_genes(s, a, b);
  const int i = 1;  // centre 0.5, spread |-0.1|
  CHECK(cs.g2[i * cs.cap + s] == 0.1);
  CHECK(cs.lo[i * cs.cap + s] == doctest::Approx(0.4));
  CHECK(cs.hi[i * cs.cap + s] == doctest::Approx(0.6));
}

TEST_CASE("generality, validity and the gene index") {
  Population p = make(4, 1, 1);
  const double w1[1] = {0.0}, w2[1] = {1.0}, n1[1] = {0.2}, n2[1] = {0.4};
  const int wide = p.alloc_slot(), narrow = p.alloc_slot(), twin = p.alloc_slot();
  p.set_genes(wide, w1, w2);
  p.set_genes(narrow, n1, n2);
  p.set_genes(twin, n1, n2);
  for (int s : {wide, narrow, twin}) {
    p.act[s] = 0.5;
    p.num[s] = 1;
    p.index_add(s);
  }
  CHECK(p.more_general(wide, narrow));
  CHECK(!p.more_general(narrow, wide));
  CHECK(!p.more_general(narrow, twin));  // equal: not strictly more general
  CHECK(p.find_identical(twin) == narrow);
  CHECK(p.find_identical(narrow) == twin);
  CHECK(p.find_identical(wide) == -1);
  p.act[twin] = 0.6;  // changed genes must be re-indexed
  p.index_remove(twin);
  p.index_add(twin);
  CHECK(p.find_identical(narrow) == -1);

  std::vector<int> set = {wide, narrow, twin};
  std::vector<std::uint32_t> gens = {p.gen[wide], p.gen[narrow], p.gen[twin]};
  p.micro = 3;
  p.remove_micro(narrow);  // numerosity 1 -> 0: the slot is freed
  CHECK(!p.alive[narrow]);
  CHECK(p.micro == 2);
  p.filter_valid(set, gens);
  CHECK(set == std::vector<int>{wide, twin});
  p.rebuild_index();
  CHECK(p.hw == 3);
  CHECK(p.find_identical(wide) == -1);
}
