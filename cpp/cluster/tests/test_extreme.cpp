// SPDX-License-Identifier: MIT
// Points and thresholds near DBL_MAX: no cast of NaN or inf to int, no overflowing cell
// arithmetic, and distances that overflow to inf compared as inf (never within a finite
// threshold, always within an infinite one), as SciPy's fcluster sees them.
#include <doctest/doctest.h>

#include <cfloat>
#include <limits>
#include <set>
#include <vector>

#include "cluster/cluster.hpp"
#include "cluster/grid.hpp"
#include "cluster/kernels.hpp"

using namespace xcsrr::cluster_detail;
using xcsrr::Clusterer;
using xcsrr::Linkage;

namespace {

constexpr Linkage kMethods[] = {Linkage::Median, Linkage::Centroid, Linkage::Single,
                                Linkage::Complete, Linkage::Average};

// Two groups of m points each, one near +c and one near -c on every coordinate, spread
// by multiples of s within a group; the first group comes first.
std::vector<double> two_groups(int m, int dim, double c, double s) {
  std::vector<double> p;
  for (double sign : {1.0, -1.0})
    for (int i = 0; i < m; ++i)
      for (int k = 0; k < dim; ++k) p.push_back(sign * c - sign * s * (i * (k + 1) + k));
  return p;
}

std::vector<int> cut(const std::vector<double>& p, int dim, double t, Linkage m) {
  Clusterer c;
  const int n = static_cast<int>(p.size()) / dim;
  std::vector<int> labels(n);
  c.cut(p.data(), n, dim, nullptr, t, m, labels.data());
  return labels;
}

}  // namespace

TEST_CASE("Within: a squared distance that overflows is inf, within t only when t is inf") {
  const double far[2] = {1e250, 0.0}, near_[2] = {1e100, 0.0}, origin[2] = {0.0, 0.0};
  const double opposite[2] = {-1e308, -1e308}, corner[2] = {1e308, 1e308};
  CHECK_FALSE(Within(1e200)(origin, far, 2));
  CHECK(Within(1e200)(origin, near_, 2));
  CHECK(Within(1e300)(origin, far, 2) == (distance(origin, far, 2) <= 1e300));  // inf > 1e300
  CHECK_FALSE(Within(DBL_MAX)(opposite, corner, 2));
  CHECK(Within(kInf)(opposite, corner, 2));
  CHECK(Within(kInf)(origin, far, 2));
  // A threshold whose square is subnormal: decided on the distance itself.
  const double a[2] = {0.0, 0.0}, b[2] = {3e-160, 0.0}, c[2] = {1e-160, 0.0};
  CHECK_FALSE(Within(2e-160)(a, b, 2));
  CHECK(Within(2e-160)(a, c, 2));
}

TEST_CASE("merge_center: the mean of coordinates near -DBL_MAX and +DBL_MAX is finite") {
  double a[2] = {-1e308, DBL_MAX};
  const double b[2] = {1e308, -DBL_MAX};
  merge_center(a, b, 2, 0.5);
  CHECK(a[0] == 0.0);
  CHECK(a[1] == 0.0);
  double c[1] = {-DBL_MAX};
  const double d[1] = {DBL_MAX};
  merge_center(c, d, 1, 0.25);
  CHECK(c[0] == doctest::Approx(-0.5 * DBL_MAX));
}

TEST_CASE("Grid: spans beyond DBL_MAX and subnormal spans give valid cells") {
  for (double t : {0.0, 1e300, 1e307, DBL_MAX, kInf})
    for (double c : {1e150, 1e308, DBL_MAX}) {
      const int dim = 2;
      const auto p = two_groups(20, dim, c, c * 1e-7);
      const int n = static_cast<int>(p.size()) / dim;
      Grid g;
      g.fill(p.data(), n, dim, t);
      for (int i = 0; i < n; ++i) {
        std::multiset<int> seen;
        g.visit_filled(&p[i * dim], [&](int j) { seen.insert(j); });
        for (int j = 0; j < n; ++j) {
          CHECK(seen.count(j) <= 1);
          if (distance(&p[i * dim], &p[j * dim], dim) <= t) CHECK(seen.count(j) == 1);
        }
      }
    }
  // Points a few subnormals apart with t = 0.
  const double tiny = std::numeric_limits<double>::denorm_min();
  std::vector<double> q;
  for (int i = 0; i < 40; ++i) q.insert(q.end(), {i * tiny, (i % 5) * tiny});
  Grid g;
  g.fill(q.data(), 40, 2, 0.0);
  for (int i = 0; i < 40; ++i) {
    int self = 0;
    g.visit_filled(&q[2 * i], [&](int j) { self += j == i; });
    CHECK(self == 1);
  }
}

// Two groups whose distance overflows: at +-1e160 in 2 or more dimensions (the squared
// distance overflows, as in SciPy's pdist), at +-1e308 on a line (the difference does).
std::vector<double> far_groups(int m, int dim) {
  return dim == 1 ? two_groups(m, 1, 1e308, 1e300) : two_groups(m, dim, 1e160, 1e150);
}

TEST_CASE("cut: groups at infinite distance never merge under a finite threshold") {
  for (int dim : {1, 2, 3, 5})
    for (int m : {3, 12, 40})  // the small, dense, component and grid paths
      for (Linkage method : kMethods) {
        const auto p = far_groups(m, dim);
        const double s = dim == 1 ? 1e300 : 1e150;  // the spacing within a group
        CAPTURE(dim);
        CAPTURE(m);
        CAPTURE(static_cast<int>(method));
        for (double t : {1e5 * s, 1e306, DBL_MAX}) {
          const auto labels = cut(p, dim, t, method);
          for (int i = 0; i < 2 * m; ++i) CHECK(labels[i] == (i < m ? 0 : 1));
        }
        const auto alone = cut(p, dim, 0.5 * s, method);
        CHECK(std::set<int>(alone.begin(), alone.end()).size() == 2u * m);
        // Everything merges under an infinite threshold, as in SciPy's fcluster.
        for (int l : cut(p, dim, kInf, method)) CHECK(l == 0);
      }
}

TEST_CASE("cut: at 1e308 in 2-D only duplicates are at a finite distance") {
  for (Linkage method : kMethods) {
    std::vector<double> p;
    for (int i = 0; i < 30; ++i) {
      const double x = (i % 2 ? -1e308 : 1e308) + (i / 2) * 1e300 * (i % 2 ? -1 : 1);
      p.insert(p.end(), {x, 1e308, x, 1e308});  // each point twice
    }
    const auto labels = cut(p, 2, DBL_MAX, method);
    for (int i = 0; i < 60; ++i) CHECK(labels[i] == i / 2);
    for (int l : cut(p, 2, kInf, method)) CHECK(l == 0);
  }
}

TEST_CASE("linkage: groups at infinite distance join last, at height inf") {
  for (int dim : {1, 2, 3})
    for (Linkage method : kMethods) {
      const int m = 10, n = 2 * m;
      const auto p = far_groups(m, dim);
      Clusterer c;
      std::vector<double> Z(4 * (n - 1));
      c.linkage(p.data(), n, dim, nullptr, method, Z.data());
      for (int r = 0; r + 1 < n - 1; ++r) {
        CHECK(Z[4 * r + 2] >= 0.0);
        CHECK(Z[4 * r + 2] < kInf);
      }
      CHECK(Z[4 * (n - 2) + 2] == kInf);
      CHECK(Z[4 * (n - 2) + 3] == n);
    }
}
