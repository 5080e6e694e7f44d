// SPDX-License-Identifier: MIT
#include "cluster/single.hpp"

#include <cstddef>

#include "cluster/kernels.hpp"

namespace xcsrr::cluster_detail {

void single_linkage_cut(const double* points, int n, int dim, double t, Grid& grid,
                        UnionFind& parent) {
  grid.fill(points, n, dim, t);
  for (int i = 0; i < n; ++i) {
    const double* p = points + static_cast<std::size_t>(i) * dim;
    grid.visit_filled(p, [&](int j) {
      if (j <= i) return;
      if (!(distance(p, points + static_cast<std::size_t>(j) * dim, dim) <= t)) return;
      parent.join_roots(parent.find(i), parent.find(j));
    });
  }
}

}  // namespace xcsrr::cluster_detail
