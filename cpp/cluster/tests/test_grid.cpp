// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <algorithm>
#include <set>
#include <vector>

#include "cluster/grid.hpp"
#include "cluster/kernels.hpp"
#include "helpers.hpp"

using namespace xcsrr::cluster_detail;
using xcsrr::cluster_test::random_points;

namespace {

// Every j within t of i is visited, and visited once.
void check_neighbours(const Grid& g, const std::vector<double>& p, int n, int dim, double t,
                      bool filled) {
  for (int i = 0; i < n; ++i) {
    std::multiset<int> seen;
    auto f = [&](int j) { seen.insert(j); };
    if (filled)
      g.visit_filled(&p[i * dim], f);
    else
      g.visit(&p[i * dim], f);
    for (int j = 0; j < n; ++j) {
      if (distance(&p[i * dim], &p[j * dim], dim) <= t) CHECK(seen.count(j) == 1);
      CHECK(seen.count(j) <= 1);
    }
  }
}

}  // namespace

TEST_CASE("Grid finds all neighbours within the threshold (array and hashed cells)") {
  for (int dim = 1; dim <= 4; ++dim)
    for (double t : {0.01, 0.07, 0.3, 2.0}) {
      const int n = 200;
      const auto p = random_points(17 + dim, n, dim, dim == 2 ? 50 : 0);
      Grid g;
      g.fill(p.data(), n, dim, t);
      check_neighbours(g, p, n, dim, t, true);
      Grid h;
      h.build(p.data(), n, dim, t);
      for (int i = 0; i < n; ++i) h.insert(i, &p[i * dim]);
      check_neighbours(h, p, n, dim, t, false);
      if (t == 2.0) CHECK(g.axes() == 0);
      if (t == 0.01 && dim >= 2) CHECK_FALSE(g.array_cells());
      if (t == 0.3) CHECK(g.array_cells());
    }
}

TEST_CASE("Grid: removed points are no longer visited, reinserted ones are") {
  const int n = 50, dim = 2;
  const auto p = random_points(3, n, dim);
  for (double t : {0.01, 0.2}) {
    Grid g;
    g.build(p.data(), n, dim, t);
    for (int i = 0; i < n; ++i) g.insert(i, &p[i * dim]);
    for (int i = 0; i < n; i += 2) g.remove(i);
    for (int i = 0; i < n; ++i) {
      std::set<int> seen;
      g.visit(&p[i * dim], [&](int j) { seen.insert(j); });
      for (int j : seen) CHECK(j % 2 == 1);
      if (i % 2 == 1) CHECK(seen.count(i) == 1);
    }
    g.insert(0, &p[0]);
    std::set<int> seen;
    g.visit(&p[0], [&](int j) { seen.insert(j); });
    CHECK(seen.count(0) == 1);
  }
}
