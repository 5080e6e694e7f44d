// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <vector>

#include "cluster/dense.hpp"
#include "cluster/single.hpp"
#include "helpers.hpp"

using namespace xcsrr::cluster_detail;

TEST_CASE("single_linkage_cut: connected components, roots at the lowest member") {
  // 1-D: 0, 0.1, 0.25, 1, 1.05 at t = 0.15: {0, 1, 2}, {3, 4}.
  const double x[5] = {0.25, 1.0, 0.0, 1.05, 0.1};
  Grid grid;
  UnionFind uf;
  uf.reset(5);
  single_linkage_cut(x, 5, 1, 0.15, grid, uf);
  CHECK(uf.find(0) == 0);
  CHECK(uf.find(2) == 0);
  CHECK(uf.find(4) == 0);
  CHECK(uf.find(1) == 1);
  CHECK(uf.find(3) == 1);
}

TEST_CASE("single_linkage_cut agrees with the dense single-linkage cut") {
  for (unsigned seed = 0; seed < 20; ++seed)
    for (int dim = 1; dim <= 3; ++dim) {
      const int n = 30 + static_cast<int>(seed) * 5;
      const auto p = xcsrr::cluster_test::random_points(seed + 100 * dim, n, dim);
      for (double t : {0.03, 0.1, 0.4}) {
        Grid grid;
        UnionFind a, b;
        a.reset(n);
        b.reset(n);
        single_linkage_cut(p.data(), n, dim, t, grid, a);
        DenseWork ws;
        auto rec = [&](int i, int j, double, const double*) { b.link(j, i); };
        dense_lance_williams(p.data(), n, dim, nullptr, t, xcsrr::Linkage::Single, ws, rec);
        for (int i = 0; i < n; ++i) CHECK(a.find(i) == b.find(i));
      }
    }
}
