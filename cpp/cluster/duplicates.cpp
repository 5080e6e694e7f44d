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
