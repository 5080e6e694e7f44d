// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <vector>

#include "cluster/cluster.hpp"
#include "helpers.hpp"

// Heap allocations of the test process, to check that reserved cuts allocate nothing.
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// The nothrow form too (std::stable_sort's buffer), so that every allocation that the
// replaced operator delete frees came from malloc (AddressSanitizer checks the pairing).
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using xcsrr::Clusterer;
using xcsrr::Linkage;
using xcsrr::cluster_test::canonical;

namespace {

const std::vector<double> kSix = {0.0, 0.0, 1.0, 0.0, 0.0, 2.0, 4.0, 1.0, 4.5, 1.5, 2.0, 3.0};

std::vector<int> cut(Clusterer& c, const std::vector<double>& p, int dim, double t, Linkage m,
                     const double* w = nullptr) {
  const int n = static_cast<int>(p.size()) / dim;
  std::vector<int> labels(n);
  const int k = c.cut(p.data(), n, dim, w, t, m, labels.data());
  int mx = -1;
  for (int l : labels) mx = std::max(mx, l);
  CHECK(k == mx + 1);
  return labels;
}

}  // namespace

TEST_CASE("linkage_from_string") {
  CHECK(xcsrr::linkage_from_string("median") == Linkage::Median);
  CHECK(xcsrr::linkage_from_string("centroid") == Linkage::Centroid);
  CHECK(xcsrr::linkage_from_string("single") == Linkage::Single);
  CHECK(xcsrr::linkage_from_string("complete") == Linkage::Complete);
  CHECK(xcsrr::linkage_from_string("average") == Linkage::Average);
  CHECK_THROWS_AS(xcsrr::linkage_from_string("ward"), std::invalid_argument);
}

TEST_CASE("Clusterer::linkage: SciPy's dendrograms of a 6-point set") {
  // scipy.cluster.hierarchy.linkage(X, method) (SciPy 1.17.1).
  const double median[5][4] = {{3, 4, 0.7071067811865476, 2},
                               {0, 1, 1.0, 2},
                               {2, 7, 2.0615528128088303, 3},
                               {5, 8, 2.6575364531836625, 4},
                               {6, 9, 3.2137400330456107, 6}};
  const double complete[5][4] = {{3, 4, 0.7071067811865476, 2},
                                 {0, 1, 1.0, 2},
                                 {2, 7, 2.23606797749979, 3},
                                 {5, 6, 2.9154759474226504, 3},
                                 {8, 9, 4.743416490252569, 6}};
  Clusterer c;
  std::vector<double> Z(20);
  c.linkage(kSix.data(), 6, 2, nullptr, Linkage::Median, Z.data());
  for (int r = 0; r < 5; ++r)
    for (int k = 0; k < 4; ++k) CHECK(Z[4 * r + k] == doctest::Approx(median[r][k]).epsilon(1e-12));
  c.linkage(kSix.data(), 6, 2, nullptr, Linkage::Complete, Z.data());
  for (int r = 0; r < 5; ++r)
    for (int k = 0; k < 4; ++k)
      CHECK(Z[4 * r + k] == doctest::Approx(complete[r][k]).epsilon(1e-12));
}

TEST_CASE("Clusterer::cut: fcluster's partitions of the 6-point set at 2.1") {
  // Heights <= 2.1 join {0, 1} and {3, 4} in every method, then 2 with {0, 1} in median
  // (2.06), centroid (2.06) and single (2.0), not in complete (2.24) or average (2.12).
  Clusterer c;
  const std::vector<int> joined = {0, 0, 0, 1, 1, 2}, apart = {0, 0, 1, 2, 2, 3};
  CHECK(cut(c, kSix, 2, 2.1, Linkage::Median) == joined);
  CHECK(cut(c, kSix, 2, 2.1, Linkage::Centroid) == joined);
  CHECK(cut(c, kSix, 2, 2.1, Linkage::Single) == joined);
  CHECK(cut(c, kSix, 2, 2.1, Linkage::Complete) == apart);
  CHECK(cut(c, kSix, 2, 2.1, Linkage::Average) == apart);
  CHECK(cut(c, kSix, 2, 0.0, Linkage::Median) == std::vector<int>{0, 1, 2, 3, 4, 5});
}

TEST_CASE("Clusterer::cut: duplicates, labels by first appearance, argument checks") {
  Clusterer c;
  // Five copies of two points, interleaved, and far apart: two clusters.
  std::vector<double> p;
  for (int i = 0; i < 10; ++i) {
    p.push_back(i % 2 ? 5.0 : 1.0);
    p.push_back(0.5);
  }
  for (int m = 0; m < 5; ++m) {
    const auto l = cut(c, p, 2, 0.1, static_cast<Linkage>(m));
    for (int i = 0; i < 10; ++i) CHECK(l[i] == i % 2);
  }
  int lab[1];
  CHECK(c.cut(p.data(), 0, 2, nullptr, 0.1, Linkage::Median, lab) == 0);
  CHECK_THROWS_AS(c.cut(p.data(), -1, 2, nullptr, 0.1, Linkage::Median, lab),
                  std::invalid_argument);
  CHECK_THROWS_AS(c.cut(p.data(), 1, 0, nullptr, 0.1, Linkage::Median, lab), std::invalid_argument);
  CHECK_THROWS_AS(c.cut(p.data(), 1, 2, nullptr, -1.0, Linkage::Median, lab),
                  std::invalid_argument);
  // A NaN or infinite coordinate, on every path (n < 8, 1-D chain, sweep, grid), and bad
  // weights.
  int labels[500];
  for (int dim : {1, 2, 3})
    for (int n : {5, 40, 450})
      for (double bad : {std::nan(""), double(INFINITY), -double(INFINITY)}) {
        std::vector<double> q(static_cast<std::size_t>(n) * dim, 0.25);
        q[static_cast<std::size_t>(n / 2) * dim] = bad;
        for (int m = 0; m < 5; ++m)
          CHECK_THROWS_AS(c.cut(q.data(), n, dim, nullptr, 0.1, static_cast<Linkage>(m), labels),
                          std::invalid_argument);
      }
  std::vector<double> q(10 * 2, 0.5), w(10, 1.0);
  for (double bad : {std::nan(""), double(INFINITY), -1.0}) {
    w[3] = bad;
    CHECK_THROWS_AS(c.cut(q.data(), 10, 2, w.data(), 0.1, Linkage::Centroid, labels),
                    std::invalid_argument);
  }
}

TEST_CASE("Clusterer::cut: every path gives the partition of the full dendrogram") {
  // Cut heights between the dendrogram's merge heights: the partition fcluster derives.
  for (unsigned seed = 0; seed < 12; ++seed)
    for (int dim = 1; dim <= 3; ++dim)
      for (int m = 0; m < 5; ++m) {
        const int n = 6 + static_cast<int>(seed) * 37;
        const auto p = xcsrr::cluster_test::random_points(seed * 11 + dim, n, dim);
        const Linkage method = static_cast<Linkage>(m);
        Clusterer c;
        std::vector<double> Z(4 * (n - 1));
        c.linkage(p.data(), n, dim, nullptr, method, Z.data());
        for (double t : {0.03, 0.08, 0.2}) {
          // Union of the rows at height <= t (for median, once a row is above t the later
          // rows do not count: the cut stops at the first merge above t).
          std::vector<int> id(2 * n - 1);
          for (int i = 0; i < 2 * n - 1; ++i) id[i] = i;
          std::vector<int> parent(2 * n - 1);
          for (int i = 0; i < 2 * n - 1; ++i) parent[i] = i;
          auto root = [&](int x) {
            while (parent[x] != x) x = parent[x];
            return x;
          };
          bool stopped = false;
          for (int r = 0; r < n - 1; ++r) {
            const bool below = Z[4 * r + 2] <= t;
            if (!below && (m == 0 || m == 1)) stopped = true;
            if (below && !stopped) {
              parent[root(static_cast<int>(Z[4 * r]))] = n + r;
              parent[root(static_cast<int>(Z[4 * r + 1]))] = n + r;
            }
          }
          std::vector<int> want(n);
          for (int i = 0; i < n; ++i) want[i] = root(i);
          CHECK(cut(c, p, dim, t, method) == canonical(want));
        }
      }
}

TEST_CASE("Clusterer: no allocation in median, centroid and single cuts after reserve") {
  Clusterer c;
  c.reserve(600, 3);
  Clusterer copy(c);  // a copy is reserved as well
  std::vector<std::vector<double>> sets;
  for (int dim = 1; dim <= 3; ++dim)
    for (int n : {5, 12, 40, 200, 390, 600}) {
      sets.push_back(xcsrr::cluster_test::random_points(n + dim, n, dim));
      sets.push_back(xcsrr::cluster_test::random_points(n * dim, n, dim, 8));  // duplicates
    }
  std::vector<int> labels(600);
  const std::vector<double> w(600, 2.0);
  const long before = g_allocations.load();
  for (Clusterer* cl : {&c, &copy})
    for (const auto& p : sets)
      for (int dim = 1; dim <= 3; ++dim) {
        const int n = static_cast<int>(p.size()) / dim;
        if (n * dim != static_cast<int>(p.size()) || n > 600) continue;
        for (Linkage m : {Linkage::Median, Linkage::Centroid, Linkage::Single})
          for (double t : {0.0, 0.05, 0.3, 10.0})
            cl->cut(p.data(), n, dim, w.data(), t, m, labels.data());
      }
  CHECK(g_allocations.load() - before == 0);
}
