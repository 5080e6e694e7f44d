// SPDX-License-Identifier: MIT
// Internal: median/centroid linkage in one dimension over the sorted points.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cluster/kernels.hpp"
#include "cluster/merge_heap.hpp"

namespace xcsrr::cluster_detail {

// State by sorted position: center, weight, slot (lowest member index), neighbours.
struct Sorted1dWork {
  std::vector<int> order, slot, left, right;
  std::vector<double> centers, size;
  std::vector<std::uint8_t> alive;
  std::vector<std::uint32_t> ver, stamp;
  MergeHeap heap;
  void reserve(std::size_t n);
};

// Clusters stay contiguous in sorted order, so the nearest pair is an adjacent one; a
// heap of adjacent pairs gives O(n log n). Equal values are ordered by index, so the
// lexicographic tie rule also picks an adjacent pair. Merges up to height t; w: weights
// (centroid) or nullptr. Reports merges by slot, without centers.
void centers_sorted_1d(const double* x, int n, const double* w, double t, bool median,
                       Sorted1dWork& ws, MergeFn merge);

}  // namespace xcsrr::cluster_detail
