// SPDX-License-Identifier: MIT
// Internal: the order of a set along its widest coordinate, for the sweep of the
// component path (pairs within t are found between neighbours in that order).
#pragma once
#include <cstddef>
#include <vector>

namespace xcsrr::cluster_detail {

class SweepOrder {
 public:
  void reserve(std::size_t n);
  // The coordinate of widest span of n points (the lowest one on ties).
  static int widest_axis(const double* points, int n, int dim);
  // Orders the m points rep[0..m-1] (indices into points) along the widest axis of all
  // n points, equal coordinates by position in rep. Buckets of t / 4 serve the sort.
  // Returns the positions in rep, in sweep order (valid until the next call).
  const int* sort(const double* points, int n, int dim, const int* rep, int m, double t);
  int axis() const { return axis_; }

 private:
  struct Keyed {
    double key;
    int i;
  };
  void sort_keyed(double t);
  int axis_ = 0;
  std::vector<Keyed> keyed_, sorted_;  // the points with their sweep coordinate; sort output
  std::vector<int> bucket_, bstart_, order_;
};

}  // namespace xcsrr::cluster_detail
