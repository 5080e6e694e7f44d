// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <vector>

#include "cluster/dense.hpp"
#include "cluster/sorted_1d.hpp"
#include "helpers.hpp"

using namespace xcsrr::cluster_detail;
using xcsrr::cluster_test::Merge;

TEST_CASE("centers_sorted_1d: hand example with a tie") {
  // 0, 1, 3, 4: (0,1) and (2,3) tie at 1; lowest members first. Then 0.5 and 3.5 at 3.
  const double x[4] = {3, 0, 4, 1};
  Sorted1dWork ws;
  std::vector<Merge> m;
  auto rec = [&](int a, int b, double d, const double*) { m.push_back({a, b, d}); };
  centers_sorted_1d(x, 4, nullptr, kInf, true, ws, rec);
  REQUIRE(m.size() == 3);
  CHECK(m[0] == Merge{0, 2, 1.0});
  CHECK(m[1] == Merge{1, 3, 1.0});
  CHECK(m[2] == Merge{0, 1, 3.0});
}

TEST_CASE("centers_sorted_1d agrees with the dense path bit for bit") {
  for (unsigned seed = 0; seed < 40; ++seed)
    for (bool median : {true, false}) {
      const int n = 5 + static_cast<int>(seed % 7) * 9;
      const auto x = xcsrr::cluster_test::random_points(seed, n, 1, seed % 2 ? 30 : 0);
      const auto w = xcsrr::cluster_test::random_weights(seed, n);
      const double* wp = median ? nullptr : w.data();
      for (double t : {0.02, 0.1, kInf}) {
        Sorted1dWork ls;
        DenseWork ds;
        std::vector<Merge> a, b;
        auto ra = [&](int i, int j, double d, const double*) { a.push_back({i, j, d}); };
        auto rb = [&](int i, int j, double d, const double*) { b.push_back({i, j, d}); };
        centers_sorted_1d(x.data(), n, wp, t, median, ls, ra);
        dense_centers(x.data(), n, 1, wp, t, median, ds, rb);
        CHECK(a == b);
      }
    }
}
