// SPDX-License-Identifier: MIT
#include "cluster/sweep.hpp"

#include <algorithm>

#include "cluster/duplicates.hpp"
#include "cluster/kernels.hpp"

namespace xcsrr::cluster_detail {

void SweepOrder::reserve(std::size_t n) {
  keyed_.reserve(n);
  sorted_.reserve(n);
  bucket_.reserve(n);
  bstart_.reserve(2 * n + 18);
  order_.reserve(n);
  all_.reserve(n);
}

int SweepOrder::widest_axis(const double* points, int n, int dim) {
  int best = 0;
  double span = -1.0;
  for (int k = 0; k < dim; ++k) {
    double lo = kInf, hi = -kInf;
    for (int i = 0; i < n; ++i) {
      const double v = points[static_cast<std::size_t>(i) * dim + k];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (hi - lo > span) {
      span = hi - lo;
      best = k;
    }
  }
  return best;
}

const int* SweepOrder::sort(const double* points, int n, int dim, const int* rep, int m, double t) {
  const int ax = axis_ = widest_axis(points, n, dim);
  keyed_.resize(m);
  for (int g = 0; g < m; ++g) keyed_[g] = {points[static_cast<std::size_t>(rep[g]) * dim + ax], g};
  sort_keyed(t);
  order_.resize(m);
  for (int r = 0; r < m; ++r) order_[r] = keyed_[r].i;
  return order_.data();
}

const int* SweepOrder::sort_all(const double* points, int n, int dim, double t) {
  const int ax = axis_ = widest_axis(points, n, dim);
  keyed_.resize(n);
  for (int i = 0; i < n; ++i) keyed_[i] = {points[static_cast<std::size_t>(i) * dim + ax], i};
  sort_keyed(t);
  all_.resize(n);
  for (int r = 0; r < n; ++r) all_[r] = keyed_[r].i;
  return all_.data();
}

const int* SweepOrder::distinct(const Duplicates& dups, int n) {
  // Representatives keep the order of all_ (keys, then indices, rise along it, and a
  // group's representative is its lowest index), so this is the order sort() gives.
  order_.resize(n);
  const int* rep = dups.representatives();
  int m = 0;
  for (int r = 0; r < n; ++r) {
    const int i = all_[r], g = dups.group_of(i);
    order_[m] = g;
    m += rep[g] == i;
  }
  order_.resize(m);
  return order_.data();
}

// keyed_ in (key, index) order. Keys spread over few multiples of t: a stable counting
// sort into buckets of t / 4 leaves the keys nearly sorted, and an insertion sort finishes
// the work with few moves (both keep equal keys in index order); std::sort otherwise.
void SweepOrder::sort_keyed(double t) {
  const int n = static_cast<int>(keyed_.size());
  double lo = kInf, hi = -kInf;
  for (const Keyed& k : keyed_) {
    lo = std::min(lo, k.key);
    hi = std::max(hi, k.key);
  }
  const double h = 0.25 * t;
  const double span = h > 0.0 && h < kInf ? (hi - lo) / h : kInf;
  if (!(span <= 2.0 * n + 16.0)) {
    std::sort(keyed_.begin(), keyed_.end(), [](const Keyed& x, const Keyed& y) {
      return x.key < y.key || (x.key == y.key && x.i < y.i);
    });
    return;
  }
  const int nb = static_cast<int>(span) + 1;
  bstart_.assign(nb + 1, 0);
  bucket_.resize(n);
  for (int r = 0; r < n; ++r) {
    const int b = std::min(nb - 1, static_cast<int>((keyed_[r].key - lo) / h));
    bucket_[r] = b;
    ++bstart_[b + 1];
  }
  for (int b = 0; b < nb; ++b) bstart_[b + 1] += bstart_[b];
  sorted_.resize(n);
  for (int r = 0; r < n; ++r) sorted_[bstart_[bucket_[r]]++] = keyed_[r];
  // Indices rise within equal keys already (stable passes over index order).
  for (int r = 1; r < n; ++r) {
    const Keyed x = sorted_[r];
    int q = r;
    while (q > 0 && x.key < sorted_[q - 1].key) {
      sorted_[q] = sorted_[q - 1];
      --q;
    }
    sorted_[q] = x;
  }
  keyed_.swap(sorted_);
}

}  // namespace xcsrr::cluster_detail
