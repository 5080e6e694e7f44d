// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <vector>

#include "cluster/dense.hpp"
#include "cluster/generic_grid.hpp"
#include "helpers.hpp"

using namespace xcsrr::cluster_detail;
using xcsrr::cluster_test::Merge;

TEST_CASE("generic_linkage_grid agrees with dense_centers bit for bit") {
  for (unsigned seed = 0; seed < 30; ++seed)
    for (int dim = 2; dim <= 4; ++dim)
      for (bool median : {true, false}) {
        const int n = 10 + static_cast<int>(seed % 5) * 25;
        const auto p =
            xcsrr::cluster_test::random_points(seed * 7 + dim, n, dim, seed % 3 == 0 ? 12 : 0);
        const auto w = xcsrr::cluster_test::random_weights(seed, n);
        const double* wp = median ? nullptr : w.data();
        for (double t : {0.05, 0.2, kInf}) {
          GenericGridWork gs;
          Grid grid;
          DenseWork ds;
          std::vector<Merge> a, b;
          std::vector<double> ca, cb;
          auto ra = [&](int i, int j, double d, const double* c) {
            a.push_back({i, j, d});
            ca.insert(ca.end(), c, c + dim);
          };
          auto rb = [&](int i, int j, double d, const double* c) {
            b.push_back({i, j, d});
            cb.insert(cb.end(), c, c + dim);
          };
          generic_linkage_grid(p.data(), n, dim, wp, t, median, gs, grid, ra);
          dense_centers(p.data(), n, dim, wp, t, median, ds, rb);
          CHECK(a == b);
          CHECK(ca == cb);
        }
      }
}
