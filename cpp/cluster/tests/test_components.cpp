// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "cluster/components.hpp"
#include "cluster/sweep.hpp"
#include "helpers.hpp"

using namespace xcsrr::cluster_detail;
using xcsrr::cluster_test::clumped;

namespace {

struct Paths {
  DenseWork dense;
  GenericGridWork generic;
  Grid grid;
  ComponentsWork ws;
  ComponentPaths ref() { return {dense, generic, grid}; }
};

}  // namespace

TEST_CASE("components_cut agrees with the generic path on the whole set (sweep and grid)") {
  int split = 0;
  for (unsigned seed = 0; seed < 30; ++seed)
    for (int dim = 2; dim <= 3; ++dim)
      for (bool median : {true, false})
        for (bool swept : {true, false}) {
          const int n = 40 + static_cast<int>(seed) * 12;
          const auto p = clumped(seed, n, dim, 3 + static_cast<int>(seed % 8), 0.02);
          const auto w = xcsrr::cluster_test::random_weights(seed, n);
          const double* wp = median ? nullptr : w.data();
          const double t = 0.05;
          std::vector<int> idx(n);
          for (int i = 0; i < n; ++i) idx[i] = i;
          SweepOrder sweep;
          const int* order = swept ? sweep.sort(p.data(), n, dim, idx.data(), n) : nullptr;
          Paths a;
          UnionFind ua;
          ua.reset(n);
          const bool done = components_cut(p.data(), n, dim, wp, t, median, order, sweep.axis(),
                                           a.ws, a.ref(), ua);
          Paths b;
          UnionFind ub;
          ub.reset(n);
          auto rec = [&](int i, int j, double, const double*) { ub.link(j, i); };
          generic_linkage_grid(p.data(), n, dim, wp, t, median, b.generic, b.grid, rec);
          if (!done) {
            for (int i = 0; i < n; ++i) CHECK(ua.find(i) == i);  // left as singletons
            continue;
          }
          ++split;
          for (int i = 0; i < n; ++i) CHECK(ua.find(i) == ub.find(i));
        }
  CHECK(split > 100);  // most of these sets split into components
}

TEST_CASE("components_cut gives up on one giant component") {
  const int n = 200, dim = 2;
  const auto p = xcsrr::cluster_test::random_points(9, n, dim);
  Paths a;
  UnionFind uf;
  uf.reset(n);
  CHECK_FALSE(components_cut(p.data(), n, dim, nullptr, 0.5, true, nullptr, 0, a.ws, a.ref(), uf));
  for (int i = 0; i < n; ++i) CHECK(uf.find(i) == i);
}

TEST_CASE("components_cut: a center of a compact component reaches another component") {
  // t = 1: (0, 0) and (0.95, 0) are one component of diameter <= t, whose centers are
  // formed only for the check; their midpoint lies 0.9 from (0.475, 0.9), which is more
  // than t from both: the whole run merges all three. (5, 5) and (5, 5.5) are a compact
  // component whose box reaches no other; (9, 0) stays alone.
  const std::vector<double> p = {0, 0, 0.95, 0, 0.475, 0.9, 5, 5, 9, 0, 5, 5.5};
  const int n = 6, dim = 2;
  for (bool median : {true, false}) {
    const std::vector<double> w = {1, 2, 1, 1, 1, 3};
    const double* wp = median ? nullptr : w.data();
    for (bool swept : {true, false}) {
      std::vector<int> idx = {0, 1, 2, 3, 4, 5};
      SweepOrder sweep;
      const int* order = swept ? sweep.sort(p.data(), n, dim, idx.data(), n) : nullptr;
      Paths a;
      UnionFind uf;
      uf.reset(n);
      REQUIRE(components_cut(p.data(), n, dim, wp, 1.0, median, order, sweep.axis(), a.ws, a.ref(),
                             uf));
      CHECK(uf.find(1) == 0);
      CHECK(uf.find(2) == 0);
      CHECK(uf.find(3) == 3);
      CHECK(uf.find(5) == 3);
      CHECK(uf.find(4) == 4);
    }
  }
}
