// SPDX-License-Identifier: MIT
// Internal: union-find over indices and numbering of groups by first appearance.
#pragma once
#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace xcsrr::cluster_detail {

// Disjoint sets of 0..n-1 with path halving. Roots are set by the caller: link() makes
// one root the parent of another, join_roots() keeps the lower of two roots.
class UnionFind {
 public:
  void reserve(std::size_t n) { parent_.reserve(n); }
  // Every element its own set.
  void reset(int n) {
    parent_.resize(n);
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int size() const { return static_cast<int>(parent_.size()); }
  int find(int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  // Every element's root into root[0..n), in one pass in index order without a loop per
  // element, for sets whose every parent is at most its child (link(i, p) with p <= i and
  // join_roots only: path halving keeps that).
  void roots_of_ordered(int* root) const {
    const int n = size();
    for (int i = 0; i < n; ++i) {
      root[i] = i;
      root[i] = root[parent_[i]];
    }
  }
  // Sets the parent of i (a root, or i itself to make it a singleton again).
  void link(int i, int parent) { parent_[i] = parent; }
  // Joins the sets of roots a and b under the lower one.
  void join_roots(int a, int b) {
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

// labels[i] = the number of group key(i) (in [0, m)) by first appearance over i = 0..n-1;
// seen is scratch of m ints. Returns the number of groups.
template <class Key>
int relabel_by_first_appearance(int n, int m, Key&& key, std::vector<int>& seen, int* labels) {
  seen.assign(m, -1);
  int k = 0;
  for (int i = 0; i < n; ++i) {
    const int g = key(i);
    if (seen[g] < 0) seen[g] = k++;
    labels[i] = seen[g];
  }
  return k;
}

}  // namespace xcsrr::cluster_detail
