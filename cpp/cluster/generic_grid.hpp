// SPDX-License-Identifier: MIT
// Internal: median/centroid linkage in any dimension, the generic algorithm with
// nearest-neighbour caching (SciPy's fast_linkage), neighbours taken from a grid.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cluster/grid.hpp"
#include "cluster/kernels.hpp"
#include "cluster/merge_heap.hpp"

namespace xcsrr::cluster_detail {

// State by slot (lowest member index): center, weight, cached nearest neighbour within t
// with its distance and the neighbour's version then.
struct GenericGridWork {
  std::vector<double> centers, size, nnd;
  std::vector<std::uint8_t> alive;
  std::vector<std::uint32_t> ver, stamp, nnver;
  std::vector<int> nn;
  MergeHeap heap;
  void reserve(std::size_t n, std::size_t dim);
};

// Merges up to height t (lower bounds in the heap, re-checked when popped); w: weights
// (centroid) or nullptr. grid is rebuilt for the points. Reports merges with the merged
// center.
void generic_linkage_grid(const double* points, int n, int dim, const double* w, double t,
                          bool median, GenericGridWork& ws, Grid& grid, MergeFn merge);

}  // namespace xcsrr::cluster_detail
