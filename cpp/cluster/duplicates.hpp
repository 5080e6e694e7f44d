// SPDX-License-Identifier: MIT
// Internal: collapsing of exactly equal points before a cut.
#pragma once
#include <cstddef>
#include <vector>

namespace xcsrr::cluster_detail {

// Groups of equal points from an open-addressing table filled in index order, so group g
// is the g-th distinct point by lowest index.
class Duplicates {
 public:
  void reserve(std::size_t n, std::size_t dim);
  // Groups the n points; returns the number of groups.
  int group(const double* points, int n, int dim);
  // The same groups from the n points sorted by (coordinate axis, index) (sorted: their
  // indices in that order): equal points share that coordinate, so they lie in one run of
  // equal coordinates, in index order; no hash table.
  int group_sorted(const double* points, int n, int dim, const int* sorted, int axis);
  int groups() const { return static_cast<int>(rep_.size()); }
  // Group of point i, lowest member (representative) of group g.
  int group_of(int i) const { return uid_[i]; }
  const int* representatives() const { return rep_.data(); }
  // The distinct points (row g: group g's point) and their summed weights (weights or
  // ones); after group().
  void collapse(const double* points, int n, int dim, const double* weights);
  const double* points() const { return upoints_.data(); }
  const double* weights() const { return uweights_.data(); }

 private:
  std::vector<int> htab_, uid_, rep_, first_;  // first_: lowest index of the equal points
  std::vector<double> upoints_, uweights_;
};

}  // namespace xcsrr::cluster_detail
