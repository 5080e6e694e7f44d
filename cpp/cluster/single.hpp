// SPDX-License-Identifier: MIT
// Internal: single linkage threshold cut.
#pragma once
#include "cluster/grid.hpp"
#include "cluster/union_find.hpp"

namespace xcsrr::cluster_detail {

// The connected components of the graph of pairs within t (found on the grid), joined
// into parent (roots: the lowest member index).
void single_linkage_cut(const double* points, int n, int dim, double t, Grid& grid,
                        UnionFind& parent);

}  // namespace xcsrr::cluster_detail
