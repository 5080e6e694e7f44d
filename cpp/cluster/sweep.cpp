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

namespace {

// widest_axis for D coordinates: every coordinate's range in one pass over the points.
template <int D>
int widest_axis_of(const double* points, int n) {
  double lo[D], hi[D];
  for (int k = 0; k < D; ++k) {
    lo[k] = kInf;
    hi[k] = -kInf;
  }
  for (int i = 0; i < n; ++i) {
    const double* p = points + static_cast<std::size_t>(i) * D;
    for (int k = 0; k < D; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  }
  int best = 0;
  double span = -1.0;
  for (int k = 0; k < D; ++k)
    if (hi[k] - lo[k] > span) {
      span = hi[k] - lo[k];
      best = k;
    }
  return best;
}

}  // namespace

int SweepOrder::widest_axis(const double* points, int n, int dim) {
  if (dim == 2) return widest_axis_of<2>(points, n);
  if (dim == 3) return widest_axis_of<3>(points, n);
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

const int* SweepOrder::sort(const double* points, int n, int dim, const int* rep, int m) {
  const int ax = axis_ = widest_axis(points, n, dim);
  keyed_.resize(m);
  for (int g = 0; g < m; ++g) keyed_[g] = {points[static_cast<std::size_t>(rep[g]) * dim + ax], g};
  sort_keyed();
  order_.resize(m);
  for (int r = 0; r < m; ++r) order_[r] = keyed_[r].i;
  return order_.data();
}

const int* SweepOrder::sort_all(const double* points, int n, int dim) {
  const int ax = axis_ = widest_axis(points, n, dim);
  keyed_.resize(n);
  for (int i = 0; i < n; ++i) keyed_[i] = {points[static_cast<std::size_t>(i) * dim + ax], i};
  sort_keyed();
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

// keyed_ in (key, index) order. A stable counting sort into 2n buckets of equal width over
// the keys' range leaves the keys nearly sorted (half a key a bucket on average, so the
// insertion sort that finishes the work seldom moves one: few mispredicted exits), and
// both keep equal keys in index order (a bucket never decreases with its key); std::sort
// where the range is not finite and positive.
void SweepOrder::sort_keyed() {
  const int n = static_cast<int>(keyed_.size());
  double lo = kInf, hi = -kInf;
  for (const Keyed& k : keyed_) {
    lo = std::min(lo, k.key);
    hi = std::max(hi, k.key);
  }
  if (n < 2 || hi == lo) return;  // in index order already
  const int nb = 2 * n;
  const double h = (hi - lo) / nb;
  if (!(h > 0.0 && h < kInf)) {
    std::sort(keyed_.begin(), keyed_.end(), [](const Keyed& x, const Keyed& y) {
      return x.key < y.key || (x.key == y.key && x.i < y.i);
    });
    return;
  }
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
