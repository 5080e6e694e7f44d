// SPDX-License-Identifier: MIT
// Internal: median/centroid linkage in one dimension over the sorted points.
#pragma once
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "cluster/kernels.hpp"
#include "cluster/merge_heap.hpp"

namespace xcsrr::cluster_detail {

// State by sorted position: center, weight, slot (lowest member index), neighbours.
struct Sorted1dWork {
  std::vector<int> order, slot, left, right, stack, pending;
  std::vector<std::pair<double, int>> byval, sorted;  // points by (value, index)
  std::vector<int> bstart, bucket;                    // the counting sort of byval
  std::vector<int> group;  // cut_sorted_1d: the groups of groups_sorted_1d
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

// The same merges up to height t in O(n) after the sort, for distinct finite points (false,
// nothing reported, otherwise). In one dimension a merged center lies between its two
// parts, so it is farther from both neighbours than they were: the linkage is
// reducible, merge heights only grow, and merging any pair that is nearer than both
// its neighbour pairs (in the (d, s1, s2) order) gives the merges of the global order,
// in another order (a chain over the sorted points; a local minimum beyond t is a
// barrier no merge crosses). For cuts only: the merges are not reported by height.
bool cut_sorted_1d(const double* x, int n, const double* w, double t, bool median, Sorted1dWork& ws,
                   MergeFn merge);

// The chain of cut_sorted_1d on ws.centers / size / slot, n distinct sorted values.
void chain_sorted_1d(int n, double t, bool median, Sorted1dWork& ws, MergeFn merge);

// Points with exact duplicates (finite; -1 otherwise): their distinct values sorted into
// ws.centers, each with the weight of its points (1 each without w; 1 per value for the
// median) and its slot, the number of its group by first appearance; group[i] the slot of
// point i. Returns the number of distinct values. What Clusterer::cut's duplicates path
// hands the chain, without the hash table and the second sort.
int groups_sorted_1d(const double* x, int n, const double* w, bool median, Sorted1dWork& ws,
                     std::vector<int>& group);

// A cut's labels by first appearance (the number of clusters; -1 for a point that is not
// finite): exact duplicates merged first, at distance 0, then the chain over the distinct
// values; the partition of groups_sorted_1d + chain_sorted_1d + a union-find of the
// merges, labelled by first appearance, with no union-find (a cluster is a run of sorted
// positions) and no numbering of the groups.
int cut_labels_1d(const double* x, int n, const double* w, double t, bool median, Sorted1dWork& ws,
                  int* labels);

}  // namespace xcsrr::cluster_detail
