// SPDX-License-Identifier: MIT
// Internal: the order of a set along its widest coordinate, for the sweep of the
// component path (pairs within t are found between neighbours in that order).
#pragma once
#include <cstddef>
#include <vector>

namespace xcsrr::cluster_detail {

class Duplicates;

class SweepOrder {
 public:
  void reserve(std::size_t n);
  // The coordinate of widest span of n points (the lowest one on ties).
  static int widest_axis(const double* points, int n, int dim);
  // Orders the m points rep[0..m-1] (indices into points) along the widest axis of all
  // n points, equal coordinates by position in rep (a counting sort into 2m buckets over
  // the coordinates' range, finished by an insertion sort).
  // Returns the positions in rep, in sweep order (valid until the next call).
  const int* sort(const double* points, int n, int dim, const int* rep, int m);
  int axis() const { return axis_; }
  // All n points along the widest axis, equal coordinates by index: their indices in that
  // order (valid until the next call).
  const int* sort_all(const double* points, int n, int dim);
  // After sort_all and dups.group_sorted on its order: the groups' representatives in that
  // order, by group (what sort(points, n, dim, dups.representatives(), m) returns).
  const int* distinct(const Duplicates& dups, int n);

 private:
  struct Keyed {
    double key;
    int i;
  };
  void sort_keyed();
  int axis_ = 0;
  std::vector<Keyed> keyed_, sorted_;  // the points with their sweep coordinate; sort output
  std::vector<int> bucket_, bstart_, order_, all_;
};

}  // namespace xcsrr::cluster_detail
