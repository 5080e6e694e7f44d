// SPDX-License-Identifier: MIT
#include "cluster/duplicates.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "common/hash.hpp"

namespace xcsrr::cluster_detail {

void Duplicates::reserve(std::size_t n, std::size_t dim) {
  const std::size_t hb = hash_buckets(2 * n);
  htab_.reserve(hb);
  uid_.reserve(n);
  rep_.reserve(n);
  first_.reserve(n);
  upoints_.reserve(n * dim);
  uweights_.reserve(n);
}

int Duplicates::group(const double* points, int n, int dim) {
  auto P = [&](int i) { return points + static_cast<std::size_t>(i) * dim; };
  const unsigned buckets = static_cast<unsigned>(hash_buckets(2 * static_cast<std::size_t>(n)));
  htab_.assign(buckets, -1);
  uid_.resize(n);
  rep_.clear();
  for (int i = 0; i < n; ++i) {
    const double* p = P(i);
    ValueHash hv;
    for (int k = 0; k < dim; ++k) hv.add(p[k]);
    unsigned h = static_cast<unsigned>(hv.h) & (buckets - 1);
    int g;
    for (;;) {
      g = htab_[h];
      if (g < 0) {
        g = static_cast<int>(rep_.size());
        rep_.push_back(i);
        htab_[h] = g;
        break;
      }
      const double* q = P(rep_[g]);
      bool same = true;
      for (int k = 0; k < dim && same; ++k) same = q[k] == p[k];
      if (same) break;
      h = (h + 1) & (buckets - 1);
    }
    uid_[i] = g;
  }
  return static_cast<int>(rep_.size());
}

int Duplicates::group_sorted(const double* points, int n, int dim, const int* sorted, int axis) {
  auto P = [&](int i) { return points + static_cast<std::size_t>(i) * dim; };
  first_.resize(n);
  for (int r = 0; r < n;) {
    const double key = P(sorted[r])[axis];
    int e = r + 1;
    while (e < n && P(sorted[e])[axis] == key) ++e;
    // The run r..e-1: each point joins the first earlier one of the run equal to it (the
    // lowest index: the run is in index order), as group() joins it to its group's lowest.
    for (int u = r; u < e; ++u) {
      const int i = sorted[u];
      int f = i;
      for (int v = r; v < u && f == i; ++v) {
        const int j = sorted[v];
        if (first_[j] != j) continue;
        const double *p = P(i), *q = P(j);
        bool same = true;
        for (int k = 0; k < dim && same; ++k) same = q[k] == p[k];
        if (same) f = j;
      }
      first_[i] = f;
    }
    r = e;
  }
  // Groups numbered by lowest index, without a branch per point.
  uid_.resize(n);
  rep_.resize(n);
  int g = 0;
  for (int i = 0; i < n; ++i) {
    const int f = first_[i];
    const int own = f == i;
    rep_[g] = i;
    uid_[i] = own ? g : uid_[f];
    g += own;
  }
  rep_.resize(g);
  return g;
}

void Duplicates::collapse(const double* points, int n, int dim, const double* weights) {
  const int nu = groups();
  upoints_.resize(static_cast<std::size_t>(nu) * dim);
  uweights_.assign(nu, 0.0);
  for (int g = 0; g < nu; ++g) {
    const double* p = points + static_cast<std::size_t>(rep_[g]) * dim;
    std::copy(p, p + dim, upoints_.begin() + static_cast<std::size_t>(g) * dim);
  }
  for (int i = 0; i < n; ++i) uweights_[uid_[i]] += weights ? weights[i] : 1.0;
}

}  // namespace xcsrr::cluster_detail
