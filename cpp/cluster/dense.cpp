// SPDX-License-Identifier: MIT
#include "cluster/dense.hpp"

#include <algorithm>

namespace xcsrr::cluster_detail {

void DenseWork::reserve(std::size_t n, std::size_t dim, std::size_t matrix_n) {
  dist.reserve(matrix_n * (matrix_n - 1) / 2);
  centers.reserve(std::min(n, matrix_n) * dim);
  size.reserve(n);
  nnd.reserve(n);
  alive.reserve(n);
  nn.reserve(n);
}

void DenseWork::nearest_after(int i, int n) {
  double bd = kInf;
  int bj = -1;
  for (int j = i + 1; j < n; ++j) {
    if (!alive[j]) continue;
    const double d = dist[condensed(n, i, j)];
    if (bj < 0 || d < bd) {
      bd = d;
      bj = j;
    }
  }
  nn[i] = bj;
  nnd[i] = bd;
}

void dense_lance_williams(const double* points, int n, int dim, const double* w, double t,
                          Linkage method, DenseWork& ws, MergeFn merge) {
  auto& dist = ws.dist;
  auto& size = ws.size;
  auto& alive = ws.alive;
  auto& nn = ws.nn;
  auto& nnd = ws.nnd;
  dist.resize(static_cast<std::size_t>(n) * (n - 1) / 2);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      dist[condensed(n, i, j)] = distance(points + static_cast<std::size_t>(i) * dim,
                                          points + static_cast<std::size_t>(j) * dim, dim);
  size.resize(n);
  for (int i = 0; i < n; ++i) size[i] = (w && method == Linkage::Average) ? w[i] : 1.0;
  alive.assign(n, 1);
  nn.assign(n, -1);
  nnd.assign(n, kInf);
  auto D = [&](int i, int j) -> double& {
    return i < j ? dist[condensed(n, i, j)] : dist[condensed(n, j, i)];
  };
  for (int i = 0; i + 1 < n; ++i) ws.nearest_after(i, n);
  for (int step = 0; step + 1 < n; ++step) {
    int i = -1;
    for (int k = 0; k < n; ++k)
      if (alive[k] && nn[k] >= 0 && (i < 0 || nnd[k] < nnd[i])) i = k;
    if (i < 0 || !(nnd[i] <= t)) return;
    const int j = nn[i];
    const double dij = nnd[i];
    merge(i, j, dij, nullptr);
    const double si = size[i], sj = size[j];
    for (int k = 0; k < n; ++k) {
      if (!alive[k] || k == i || k == j) continue;
      const double a = D(k, i), b = D(k, j);
      double d;
      if (method == Linkage::Single)
        d = std::min(a, b);
      else if (method == Linkage::Complete)
        d = std::max(a, b);
      else
        d = (si * a + sj * b) / (si + sj);
      // The weighted sum overflowed for distances near DBL_MAX: the mean term by term.
      if (d == kInf && a < kInf && b < kInf) d = a * (si / (si + sj)) + b * (sj / (si + sj));
      D(k, i) = d;
    }
    size[i] = si + sj;
    alive[j] = 0;
    for (int k = 0; k < j; ++k) {
      if (!alive[k] || k == i) continue;
      if (nn[k] == i || nn[k] == j) {
        ws.nearest_after(k, n);
      } else if (k < i) {
        const double d = D(k, i);
        if (d < nnd[k] || (d == nnd[k] && i < nn[k])) {
          nn[k] = i;
          nnd[k] = d;
        }
      }
    }
    ws.nearest_after(i, n);
  }
}

void dense_centers(const double* points, int n, int dim, const double* w, double t, bool median,
                   DenseWork& ws, MergeFn merge) {
  auto& dist = ws.dist;
  auto& size = ws.size;
  auto& alive = ws.alive;
  auto& nn = ws.nn;
  auto& nnd = ws.nnd;
  ws.centers.assign(points, points + static_cast<std::size_t>(n) * dim);
  size.resize(n);
  for (int i = 0; i < n; ++i) size[i] = w ? w[i] : 1.0;
  dist.resize(static_cast<std::size_t>(n) * (n - 1) / 2);
  auto C = [&](int i) { return &ws.centers[static_cast<std::size_t>(i) * dim]; };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) dist[condensed(n, i, j)] = distance(C(i), C(j), dim);
  alive.assign(n, 1);
  nn.assign(n, -1);
  nnd.assign(n, kInf);
  for (int i = 0; i + 1 < n; ++i) ws.nearest_after(i, n);
  for (int step = 0; step + 1 < n; ++step) {
    int a = -1;
    double best = kInf;
    for (int k = 0; k < n; ++k)
      if (alive[k] && nn[k] >= 0 && (a < 0 || nnd[k] < best)) {  // inf is a distance too
        best = nnd[k];
        a = k;
      }
    if (a < 0 || !(best <= t)) return;
    const int b = nn[a];
    merge_center(C(a), C(b), dim, median ? 0.5 : size[b] / (size[a] + size[b]));
    size[a] += size[b];
    alive[b] = 0;
    merge(a, b, best, C(a));
    for (int k = 0; k < n; ++k) {
      if (!alive[k] || k == a) continue;
      const double d = distance(C(a), C(k), dim);
      if (k < a) {
        dist[condensed(n, k, a)] = d;
        if (nn[k] == a || nn[k] == b) {
          ws.nearest_after(k, n);
        } else if (d < nnd[k] || (d == nnd[k] && a < nn[k])) {
          nn[k] = a;
          nnd[k] = d;
        }
      } else {
        dist[condensed(n, a, k)] = d;
        if (k < b && nn[k] == b) ws.nearest_after(k, n);
      }
    }
    ws.nearest_after(a, n);
  }
}

}  // namespace xcsrr::cluster_detail
