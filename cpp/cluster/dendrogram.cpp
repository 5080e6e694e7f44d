// SPDX-License-Identifier: MIT
#include "cluster/dendrogram.hpp"

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

#include "cluster/union_find.hpp"

namespace xcsrr::cluster_detail {

void sort_and_label(double* Z, int n, const double* weights) {
  std::vector<int> ord(n - 1);
  std::iota(ord.begin(), ord.end(), 0);
  std::stable_sort(ord.begin(), ord.end(),
                   [Z](int a, int b) { return Z[4 * a + 2] < Z[4 * b + 2]; });
  bool sorted = true;
  for (int k = 0; k < n - 1; ++k) sorted = sorted && ord[k] == k;
  if (sorted) return;
  std::vector<double> copy(Z, Z + 4 * static_cast<std::size_t>(n - 1));
  std::vector<int> leaf_of(2 * n - 1);
  std::vector<double> cnt(2 * n - 1, 1.0);
  // Each old cluster id is represented by one of its leaves.
  for (int i = 0; i < n; ++i) leaf_of[i] = i;
  for (int k = 0; k < n - 1; ++k) leaf_of[n + k] = leaf_of[static_cast<int>(copy[4 * k])];
  UnionFind uf;
  uf.reset(2 * n - 1);
  for (int i = 0; i < n; ++i) cnt[i] = weights ? weights[i] : 1.0;
  for (int k = 0; k < n - 1; ++k) {
    const double* src = &copy[4 * static_cast<std::size_t>(ord[k])];
    const int x = uf.find(leaf_of[static_cast<int>(src[0])]);
    const int y = uf.find(leaf_of[static_cast<int>(src[1])]);
    double* z = Z + 4 * k;
    z[0] = std::min(x, y);
    z[1] = std::max(x, y);
    z[2] = src[2];
    cnt[n + k] = cnt[x] + cnt[y];
    z[3] = cnt[n + k];
    uf.link(x, n + k);
    uf.link(y, n + k);
  }
}

}  // namespace xcsrr::cluster_detail
