// SPDX-License-Identifier: MIT
// Internal: the dense paths on a condensed distance matrix with exact one-sided nearest
// neighbours (j > i, lowest j on ties) and the global minimum by lowest i: O(n^2)
// typical, O(n^3) at worst.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cluster/cluster.hpp"
#include "cluster/kernels.hpp"

namespace xcsrr::cluster_detail {

struct DenseWork {
  std::vector<double> dist;  // condensed distance matrix
  std::vector<double> centers, size, nnd;
  std::vector<std::uint8_t> alive;
  std::vector<int> nn;
  // dense_centers in 2 and 3 dimensions: the alive centers by coordinate in index order
  // (live_xyz[k * matrix_n + p] for the point live[p]), and one center's distances to them.
  std::vector<double> live_xyz, row;
  std::vector<int> live;
  // Per-point state for n points; the distance matrix and centers for up to matrix_n.
  void reserve(std::size_t n, std::size_t dim, std::size_t matrix_n);
  // One-sided nearest neighbour of i among the alive j > i (nn[i] = -1 when none).
  void nearest_after(int i, int n);
};

// Single, complete and average linkage with Lance-Williams updates (SciPy's formulas);
// w: weights used by average, or nullptr. Merges up to height t, reported without
// centers.
void dense_lance_williams(const double* points, int n, int dim, const double* w, double t,
                          Linkage method, DenseWork& ws, MergeFn merge);

// Median/centroid on a small set: distances between the current centers, recomputed
// after each merge. Key order (d, i, j) and center arithmetic are those of
// generic_linkage_grid, so both agree bit for bit. Merges reported with the merged center.
void dense_centers(const double* points, int n, int dim, const double* w, double t, bool median,
                   DenseWork& ws, MergeFn merge);

}  // namespace xcsrr::cluster_detail
