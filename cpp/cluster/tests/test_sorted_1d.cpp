// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <algorithm>
#include <limits>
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

namespace {

// The partition of merges (i, j): each point's lowest-indexed member, by union-find.
std::vector<int> partition(int n, const std::vector<Merge>& merges) {
  std::vector<int> root(n);
  for (int i = 0; i < n; ++i) root[i] = i;
  auto find = [&](int i) {
    while (root[i] != i) i = root[i];
    return i;
  };
  for (const Merge& m : merges) {
    const int a = find(m.a), b = find(m.b);
    root[std::max(a, b)] = std::min(a, b);
  }
  std::vector<int> out(n);
  for (int i = 0; i < n; ++i) out[i] = find(i);
  return out;
}

}  // namespace

TEST_CASE("cut_sorted_1d: the heap path's merges, as a set, on distinct points") {
  // Gridded points tie on distance (equal gaps); the chain must still make the global
  // order's merges. The same merge set, heights and all, in another order.
  for (unsigned seed = 0; seed < 60; ++seed)
    for (bool median : {true, false}) {
      const int n = 8 + static_cast<int>(seed % 9) * 23;
      auto x = xcsrr::cluster_test::random_points(seed, n, 1, seed % 3 ? 0 : 4 * n);
      // Distinct values only (the cut collapses duplicates before this path).
      for (int i = 0; i < n; ++i) x[i] += 1e-9 * i * (seed % 3 ? 0 : 1);
      const auto w = xcsrr::cluster_test::random_weights(seed, n);
      const double* wp = median ? nullptr : w.data();
      for (double t : {0.005, 0.02, 0.1, 0.5}) {
        Sorted1dWork ls, cs;
        std::vector<Merge> a, b;
        auto ra = [&](int i, int j, double d, const double*) { a.push_back({i, j, d}); };
        auto rb = [&](int i, int j, double d, const double*) { b.push_back({i, j, d}); };
        centers_sorted_1d(x.data(), n, wp, t, median, ls, ra);
        REQUIRE(cut_sorted_1d(x.data(), n, wp, t, median, cs, rb));
        CHECK(partition(n, a) == partition(n, b));
        auto by_key = [](const Merge& p, const Merge& q) {
          return p.d < q.d || (p.d == q.d && (p.a < q.a || (p.a == q.a && p.b < q.b)));
        };
        std::sort(b.begin(), b.end(), by_key);
        CHECK(a == b);
      }
    }
}

TEST_CASE("cut_sorted_1d declines duplicates and non-finite points") {
  Sorted1dWork ws;
  int calls = 0;
  auto rec = [&](int, int, double, const double*) { ++calls; };
  const double dup[3] = {0.1, 0.5, 0.1};
  CHECK_FALSE(cut_sorted_1d(dup, 3, nullptr, 1.0, true, ws, rec));
  const double inf[3] = {0.1, 0.5, std::numeric_limits<double>::infinity()};
  CHECK_FALSE(cut_sorted_1d(inf, 3, nullptr, 1.0, true, ws, rec));
  CHECK(calls == 0);
  // A barrier: 0, 0.1 | gap 1 | 1.1, 1.15: two clusters at t = 0.5, merged inside each.
  const double x[4] = {1.15, 0.0, 1.1, 0.1};
  std::vector<Merge> m;
  auto keep = [&](int a, int b, double d, const double*) { m.push_back({a, b, d}); };
  REQUIRE(cut_sorted_1d(x, 4, nullptr, 0.5, true, ws, keep));
  REQUIRE(m.size() == 2);
  CHECK(partition(4, m) == std::vector<int>{0, 1, 0, 1});
}

TEST_CASE("cut_labels_1d: the labels of groups_sorted_1d, the chain and a union-find") {
  // Points with many exact duplicates (gridded) and without, ties of distances included;
  // the labels must be those of the groups' chain, labelled by first appearance.
  for (unsigned seed = 0; seed < 60; ++seed)
    for (bool median : {true, false}) {
      const int n = 8 + static_cast<int>(seed % 9) * 97;
      const int grid = seed % 3 == 0 ? 0 : (seed % 3 == 1 ? 4 * n : n / 4 + 1);
      const auto x = xcsrr::cluster_test::random_points(seed, n, 1, grid);
      const auto w = xcsrr::cluster_test::random_weights(seed, n);
      const double* wp = median ? nullptr : w.data();
      for (double t : {0.0, 0.005, 0.02, 0.1, 0.5, kInf}) {
        Sorted1dWork a, b;
        std::vector<int> group;
        const int m = groups_sorted_1d(x.data(), n, wp, median, a, group);
        REQUIRE(m > 0);
        std::vector<Merge> merges;
        auto rec = [&](int i, int j, double d, const double*) { merges.push_back({i, j, d}); };
        chain_sorted_1d(m, t, median, a, rec);
        const auto part = partition(m, merges);
        std::vector<int> want(n);
        for (int i = 0; i < n; ++i) want[i] = part[group[i]];
        want = xcsrr::cluster_test::canonical(want);
        std::vector<int> got(n, -7);
        const int k = cut_labels_1d(x.data(), n, wp, t, median, b, got.data());
        CHECK(got == want);
        CHECK(k == *std::max_element(want.begin(), want.end()) + 1);
      }
    }
  Sorted1dWork ws;
  const double nan[3] = {0.1, std::numeric_limits<double>::quiet_NaN(), 0.2};
  int labels[3] = {5, 5, 5};
  CHECK(cut_labels_1d(nan, 3, nullptr, 1.0, true, ws, labels) == -1);
  // By hand: 0.3, 0, 0.3, 1, 0.05 at t = 0.2: {0, 0.05} and {0.3, 0.3} merge, 1 alone.
  const double x[5] = {0.3, 0.0, 0.3, 1.0, 0.05};
  int got[5];
  CHECK(cut_labels_1d(x, 5, nullptr, 0.2, true, ws, got) == 3);
  CHECK(std::vector<int>(got, got + 5) == std::vector<int>{0, 1, 0, 2, 1});
}
