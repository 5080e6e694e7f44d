// SPDX-License-Identifier: MIT
#include "cluster/grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cluster/kernels.hpp"
#include "common/hash.hpp"

namespace xcsrr::cluster_detail {

void Grid::reserve(std::size_t n) {
  const std::size_t N = std::max<std::size_t>(n, 1);
  cell_.reserve(6 * N);
  next_.reserve(2 * N);
  prev_.reserve(2 * N);
  const std::size_t buckets = hash_buckets(4 * N);
  head_.reserve(std::max(buckets, 8 * N + 64));  // hashed, or 4 cells per point (2N points)
  gstart_.reserve(8 * N + 65);
  gcell_.reserve(2 * N);
  gitem_.reserve(2 * N);
}

// Cells are an array when there are at most 4n + 64 of them (the usual case: sets a few
// thresholds across), else a hash table of cells.
void Grid::build(const double* points, int n, int dim, double t) {
  const int g = std::min(dim, 3);
  double span = 0.0, spans[3] = {0, 0, 0};
  for (int k = 0; k < g; ++k) {
    double lo = kInf, hi = -kInf;
    for (int i = 0; i < n; ++i) {
      lo = std::min(lo, points[i * dim + k]);
      hi = std::max(hi, points[i * dim + k]);
    }
    lo_[k] = lo;
    spans[k] = hi - lo;
    span = std::max(span, hi - lo);
  }
  // One cell (every pair visited) unless the span is finite: a span that overflows (points
  // near +-DBL_MAX) has no cell side. The side is at least span / 2^20 and a normal number,
  // so every cell coordinate of a point in the bounds is in [0, 2^20 + 1], far inside int.
  g_ = (std::isfinite(t) && span > 0.0 && span < kInf && t < span) ? g : 0;
  h_ = std::max({t, span / 1048576.0, std::numeric_limits<double>::min()});
  double cells = 1.0, per_axis[3] = {1.0, 1.0, 1.0};
  for (int k = 0; k < g_; ++k) {
    per_axis[k] = std::floor(spans[k] / h_) + 1.0;
    cells *= per_axis[k];
  }
  dense_ = cells <= 4.0 * n + 64.0;
  if (dense_) {
    for (int k = 0; k < 3; ++k) gcells_[k] = static_cast<int>(per_axis[k]);
    head_.assign(static_cast<std::size_t>(cells), -1);
  } else {
    const unsigned buckets = static_cast<unsigned>(hash_buckets(2 * static_cast<std::size_t>(n)));
    mask_ = buckets - 1;
    head_.assign(buckets, -1);
  }
  cell_.resize(static_cast<std::size_t>(n) * 3);
  next_.resize(n);
  prev_.resize(n);
}

// Cell of coordinate v on grid axis k (clamped to the array in dense mode).
int Grid::coord(double v, int k) const {
  const int b = static_cast<int>(std::floor((v - lo_[k]) / h_));
  return dense_ ? std::min(gcells_[k] - 1, std::max(0, b)) : b;
}

// Cell coordinates of p (unused grid axes stay at 0).
void Grid::cell(const double* p, int* c) const {
  c[0] = c[1] = c[2] = 0;
  for (int k = 0; k < g_; ++k) c[k] = coord(p[k], k);
}

// Bucket of a cell: its index in the array, or its hash.
unsigned Grid::bucket(const int* c) const {
  if (dense_) return static_cast<unsigned>((c[0] * gcells_[1] + c[1]) * gcells_[2] + c[2]);
  return hash(c, g_) & mask_;
}

void Grid::insert(int i, const double* p) {
  int* c = &cell_[static_cast<std::size_t>(i) * 3];
  cell(p, c);
  const unsigned b = bucket(c);
  prev_[i] = -1;
  next_[i] = head_[b];
  if (head_[b] >= 0) prev_[head_[b]] = i;
  head_[b] = i;
}

void Grid::remove(int i) {
  if (prev_[i] >= 0) {
    next_[prev_[i]] = next_[i];
  } else {
    head_[bucket(&cell_[static_cast<std::size_t>(i) * 3])] = next_[i];
  }
  if (next_[i] >= 0) prev_[next_[i]] = prev_[i];
}

// The 3^g cells around p's cell, as ranges per grid axis (unused axes stay at 0; array
// cells clipped to the array).
void Grid::around(const double* p, int* lo, int* hi) const {
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = 0;
  for (int k = 0; k < g_; ++k) {
    const int b = static_cast<int>(std::floor((p[k] - lo_[k]) / h_));
    lo[k] = dense_ ? std::max(0, b - 1) : b - 1;
    hi[k] = dense_ ? std::min(gcells_[k] - 1, b + 1) : b + 1;
  }
}

// With array cells, a counting sort of the points by cell in index order.
void Grid::fill(const double* points, int n, int dim, double t) {
  build(points, n, dim, t);
  if (!dense_) {
    for (int i = 0; i < n; ++i) insert(i, points + static_cast<std::size_t>(i) * dim);
    return;
  }
  const int cells = gcells_[0] * gcells_[1] * gcells_[2];
  gstart_.assign(cells + 1, 0);
  gcell_.resize(n);
  for (int i = 0; i < n; ++i) {
    int c[3];
    cell(points + static_cast<std::size_t>(i) * dim, c);
    gcell_[i] = static_cast<int>(bucket(c));
    ++gstart_[gcell_[i] + 1];
  }
  for (int c = 0; c < cells; ++c) gstart_[c + 1] += gstart_[c];
  gitem_.resize(n);
  for (int i = 0; i < n; ++i) gitem_[gstart_[gcell_[i]]++] = i;
  // The fill advanced each start to the next cell's: shift back.
  for (int c = cells; c > 0; --c) gstart_[c] = gstart_[c - 1];
  gstart_[0] = 0;
}

}  // namespace xcsrr::cluster_detail
