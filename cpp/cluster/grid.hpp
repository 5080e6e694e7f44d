// SPDX-License-Identifier: MIT
// Internal: a grid of cells of side >= t over the first g <= 3 coordinates, so that all
// points within t of a point lie in the 3^g cells around its cell. Cells are an array
// when there are few enough of them, else a hash table of cells.
#pragma once
#include <cstddef>
#include <vector>

namespace xcsrr::cluster_detail {

class Grid {
 public:
  // Sizes the grid for up to n points (2n - 1 with build/insert, as the component check
  // grids points and formed centers), so that neither build nor fill allocates.
  void reserve(std::size_t n);

  // Sets up an empty grid for n points of dim coordinates with threshold t; points are
  // only read for the bounds. g = 0 (one cell) when t is infinite or spans the data.
  void build(const double* points, int n, int dim, double t);
  // Point i at p into (out of) its cell's list (after build).
  void insert(int i, const double* p);
  void remove(int i);
  // Calls f(j) once for every point listed in the cells around p.
  template <class F>
  void visit(const double* p, F&& f) const;

  // A grid of all n points at once, for sets that do not change: with array cells, the
  // points sorted by cell, so each row of cells around a point is one run; hashed cells
  // are filled by insert.
  void fill(const double* points, int n, int dim, double t);
  // Calls f(j) once for every point of the cells around p in a grid made by fill.
  template <class F>
  void visit_filled(const double* p, F&& f) const;

  int axes() const { return g_; }
  bool array_cells() const { return dense_; }

 private:
  int coord(double v, int k) const;
  void cell(const double* p, int* c) const;
  void around(const double* p, int* lo, int* hi) const;
  unsigned bucket(const int* c) const;
  static unsigned hash(const int* c, int g);

  int g_ = 0;
  double h_ = 1.0;
  double lo_[3] = {0, 0, 0};
  std::vector<int> cell_, head_, next_, prev_;  // cell of each point, lists by bucket
  unsigned mask_ = 0;
  bool dense_ = false;                       // cells in an array (else hashed)
  int gcells_[3] = {1, 1, 1};                // cells per grid axis (array cells)
  std::vector<int> gstart_, gcell_, gitem_;  // fill: cell starts, cells, sorted points
};

template <class F>
void Grid::visit(const double* p, F&& f) const {
  if (g_ == 0) {
    for (int j = head_[0]; j >= 0; j = next_[j]) f(j);
    return;
  }
  int lo[3], hi[3];
  around(p, lo, hi);
  int c[3];
  if (dense_) {
    // Exact cells: no test of membership.
    for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0])
      for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1]) {
        const int row = (c[0] * gcells_[1] + c[1]) * gcells_[2];
        for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
          for (int j = head_[row + c[2]]; j >= 0; j = next_[j]) f(j);
      }
    return;
  }
  for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0])
    for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
      for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
        for (int j = head_[hash(c, g_) & mask_]; j >= 0; j = next_[j]) {
          const int* cj = &cell_[static_cast<std::size_t>(j) * 3];
          if (cj[0] == c[0] && (g_ < 2 || cj[1] == c[1]) && (g_ < 3 || cj[2] == c[2])) f(j);
        }
}

template <class F>
void Grid::visit_filled(const double* p, F&& f) const {
  if (!dense_) {
    visit(p, f);
    return;
  }
  int lo[3], hi[3];
  around(p, lo, hi);
  for (int c0 = lo[0]; c0 <= hi[0]; ++c0)
    for (int c1 = lo[1]; c1 <= hi[1]; ++c1) {
      const int row = (c0 * gcells_[1] + c1) * gcells_[2];
      const int end = gstart_[row + hi[2] + 1];
      for (int q = gstart_[row + lo[2]]; q < end; ++q) f(gitem_[q]);
    }
}

inline unsigned Grid::hash(const int* c, int g) {
  static constexpr unsigned kPrimes[3] = {73856093u, 19349663u, 83492791u};
  unsigned h = 0;
  for (int k = 0; k < g; ++k) h ^= static_cast<unsigned>(c[k]) * kPrimes[k];
  return h;
}

}  // namespace xcsrr::cluster_detail
