// SPDX-License-Identifier: MIT
// Threshold cuts of clumped sets in 2 and 3 dimensions against the cut of the whole
// dendrogram (the generic path on every point): sizes around the paths' thresholds, lattice
// ties and duplicates, thresholds that split the sets along one axis or across several.
#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "cluster/cluster.hpp"
#include "helpers.hpp"

using xcsrr::Clusterer;
using xcsrr::Linkage;
using xcsrr::cluster_test::canonical;
using xcsrr::cluster_test::clumped;

namespace {

// The partition of the dendrogram Z of n points cut at t, the rows taken up to the first
// one above t (median and centroid: the cut stops there).
std::vector<int> dendrogram_cut(const std::vector<double>& Z, int n, double t) {
  std::vector<int> parent(2 * n - 1);
  for (int i = 0; i < 2 * n - 1; ++i) parent[i] = i;
  auto root = [&](int x) {
    while (parent[x] != x) x = parent[x];
    return x;
  };
  for (int r = 0; r < n - 1 && Z[4 * r + 2] <= t; ++r) {
    parent[root(static_cast<int>(Z[4 * r]))] = n + r;
    parent[root(static_cast<int>(Z[4 * r + 1]))] = n + r;
  }
  std::vector<int> want(n);
  for (int i = 0; i < n; ++i) want[i] = root(i);
  return canonical(want);
}

}  // namespace

TEST_CASE("Clusterer::cut: clumped sets around the paths' thresholds give the dendrogram's cut") {
  // 16 and 17 points: the dense path on the whole set and the first sets the components
  // take; 64 and 65: the largest dense component; 768 and 769: the sweep and the grid;
  // 128 and 129 for a dense path of up to 128 points (tried: docs/studies/speed_rounds.md).
  // t = 0.125 is the step of the coarse lattice (pairs at exactly t); t = 0.45 joins most
  // clumps (the giant component: the grid path on the whole set).
  int cuts = 0, split = 0;
  Clusterer c;
  for (const int n : {16, 17, 40, 64, 65, 120, 128, 129, 200, 337, 384, 385, 768, 769})
    for (int dim = 2; dim <= 3; ++dim)
      for (const int lattice : {0, 8, 40})
        for (const Linkage method : {Linkage::Median, Linkage::Centroid}) {
          const unsigned seed = static_cast<unsigned>(n * 7 + dim * 3 + lattice);
          const auto p = clumped(seed, n, dim, 6 + n / 40, 0.04, lattice);
          const auto w = xcsrr::cluster_test::random_weights(seed, n);
          const double* wp = method == Linkage::Centroid ? w.data() : nullptr;
          std::vector<double> Z(4 * (n - 1));
          c.linkage(p.data(), n, dim, wp, method, Z.data());
          for (const double t : {0.05, 0.1, 0.125, 0.45}) {
            std::vector<int> labels(n);
            const int k = c.cut(p.data(), n, dim, wp, t, method, labels.data());
            const auto want = dendrogram_cut(Z, n, t);
            CHECK(labels == want);
            ++cuts;
            split += k > 1;
          }
        }
  CHECK(cuts == 672);
  CHECK(split > 420);  // most cuts leave several clusters
}

TEST_CASE("Clusterer::cut: sets far from the origin give the dendrogram's cut on both screens") {
  // The sweep screens its candidates in single precision while the rounding of the
  // coordinates there stays small against t, else in double. Shifted by 1000 the single
  // precision coordinates round by up to 3e-5, and the pairs of the lattice of step 1/40 at
  // exactly t (0.05, 0.1, 0.125) need the bound's margin for that rounding (without it 6
  // checks fail); shifted by 1e6 the double screen runs. Either way the pairs are the
  // same, so the cut is the dendrogram's.
  int cuts = 0, split = 0;
  Clusterer c;
  for (const double shift : {1000.0, -1000.0, 1e6})
    for (const int n : {40, 200, 384, 768})
      for (int dim = 2; dim <= 3; ++dim)
        for (const int lattice : {0, 8, 40}) {
          const unsigned seed = static_cast<unsigned>(n * 5 + dim + lattice);
          auto p = clumped(seed, n, dim, 6 + n / 40, 0.04, lattice);
          for (double& v : p) v += shift;
          std::vector<double> Z(4 * (n - 1));
          c.linkage(p.data(), n, dim, nullptr, Linkage::Median, Z.data());
          for (const double t : {0.05, 0.1, 0.125}) {
            std::vector<int> labels(n);
            const int k = c.cut(p.data(), n, dim, nullptr, t, Linkage::Median, labels.data());
            CHECK(labels == dendrogram_cut(Z, n, t));
            ++cuts;
            split += k > 1;
          }
        }
  CHECK(cuts == 216);
  CHECK(split > 170);
}
