// SPDX-License-Identifier: MIT
#include "cluster/dense.hpp"

#include <algorithm>
#include <cmath>

#include "cluster/kernels.hpp"

namespace xcsrr::cluster_detail {

void DenseWork::reserve(std::size_t n, std::size_t dim, std::size_t matrix_n) {
  dist.reserve(matrix_n * (matrix_n - 1) / 2);
  centers.reserve(std::min(n, matrix_n) * dim);
  size.reserve(n);
  nnd.reserve(n);
  alive.reserve(n);
  nn.reserve(n);
  const std::size_t m = std::min(n, matrix_n);
  live_xyz.reserve(m * std::min<std::size_t>(dim, 3));
  row.reserve(m);
  live.reserve(m);
}

namespace {

// distance(c, x_p) for the m points of x (by coordinate: x[k * stride + p], dim 2 or 3)
// into out[p]: the same arithmetic lane by lane, two points at a time.
void distances_by_coordinate(const double* c, const double* x, std::size_t stride, int m, int dim,
                             double* out) {
  const double* x1 = x + stride;
  const double* x2 = x1 + stride;
  int p = 0;
#ifdef __SSE2__
  const __m128d c0 = _mm_set1_pd(c[0]), c1 = _mm_set1_pd(c[1]);
  const __m128d c2 = _mm_set1_pd(dim == 3 ? c[2] : 0.0);
  for (; p + 1 < m; p += 2) {
    const __m128d s = squared_distance_pair(c0, c1, c2, x, x1, x2, p, dim == 3);
    _mm_storeu_pd(out + p, _mm_sqrt_pd(s));
  }
#endif
  for (; p < m; ++p) {
    const double e0 = c[0] - x[p], e1 = c[1] - x1[p];
    double s = e0 * e0 + e1 * e1;
    if (dim == 3) {
      const double e2 = c[2] - x2[p];
      s += e2 * e2;
    }
    out[p] = std::sqrt(s);
  }
}

}  // namespace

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

namespace {

// The alive points of dense_centers in index order (ws.live, count L) and, in 2 and 3
// dimensions, their centers by coordinate (ws.live_xyz, stride n), so that the distances of
// one center to all of them run two at a time.
struct LiveCenters {
  DenseWork& ws;
  int n, dim, L, pa = -1;  // pa: the position of the last merge's a
  bool by_coordinate;
  LiveCenters(DenseWork& w, const double* points, int np, int d)
      : ws(w), n(np), dim(d), L(np), by_coordinate(d == 2 || d == 3) {
    ws.live.resize(n);
    ws.row.resize(n);
    for (int p = 0; p < n; ++p) ws.live[p] = p;
    if (!by_coordinate) return;
    ws.live_xyz.resize(static_cast<std::size_t>(n) * dim);
    for (int k = 0; k < dim; ++k)
      for (int p = 0; p < n; ++p) ws.live_xyz[k * stride() + p] = points[p * dim + k];
  }
  std::size_t stride() const { return static_cast<std::size_t>(n); }
  const double* C(int i) const { return &ws.centers[static_cast<std::size_t>(i) * dim]; }
  int position(int i) const {
    return static_cast<int>(std::lower_bound(ws.live.begin(), ws.live.begin() + L, i) -
                            ws.live.begin());
  }
  // The condensed matrix of all the points (every point alive).
  void all_distances(std::vector<double>& dist) const {
    for (int i = 0; i + 1 < n; ++i) {
      double* out = &dist[condensed(n, i, i + 1)];
      if (by_coordinate)
        distances_by_coordinate(C(i), &ws.live_xyz[i + 1], stride(), n - i - 1, dim, out);
      else
        for (int j = i + 1; j < n; ++j) out[j - i - 1] = distance(C(i), C(j), dim);
    }
  }
  // b merged into a: b leaves, a's center is C(a) now; then ws.row[p] = distance(C(a),
  // C(live[p])) for every live p.
  void merged(int a, int b) {
    const int pb = position(b);
    std::copy(ws.live.begin() + pb + 1, ws.live.begin() + L, ws.live.begin() + pb);
    --L;
    pa = position(a);
    if (!by_coordinate) {
      for (int p = 0; p < L; ++p) ws.row[p] = distance(C(a), C(ws.live[p]), dim);
      return;
    }
    double* x = ws.live_xyz.data();
    for (int k = 0; k < dim; ++k) {
      double* xk = x + k * stride();
      std::copy(xk + pb + 1, xk + L + 1, xk + pb);
      xk[pa] = C(a)[k];
    }
    distances_by_coordinate(C(a), x, stride(), L, dim, ws.row.data());
  }
  // DenseWork::nearest_after(i) for the point at position pi: the same choice over the live
  // points after it, without the alive test.
  void nearest_after(int i, int pi) {
    const std::size_t base = condensed(n, i, i + 1) - static_cast<std::size_t>(i + 1);
    const double* dist = ws.dist.data();
    double bd = kInf;
    int bj = -1;
    for (int p = pi + 1; p < L; ++p) {
      const int j = ws.live[p];
      const double d = dist[base + j];  // the pair (i, j), wrapping back into range
      if (bj < 0 || d < bd) {
        bd = d;
        bj = j;
      }
    }
    ws.nn[i] = bj;
    ws.nnd[i] = bd;
  }
};

}  // namespace

void dense_centers(const double* points, int n, int dim, const double* w, double t, bool median,
                   DenseWork& ws, MergeFn merge) {
  auto& dist = ws.dist;
  auto& size = ws.size;
  auto& nn = ws.nn;
  auto& nnd = ws.nnd;
  ws.centers.assign(points, points + static_cast<std::size_t>(n) * dim);
  size.resize(n);
  for (int i = 0; i < n; ++i) size[i] = w ? w[i] : 1.0;
  dist.resize(static_cast<std::size_t>(n) * (n - 1) / 2);
  auto C = [&](int i) { return &ws.centers[static_cast<std::size_t>(i) * dim]; };
  LiveCenters live(ws, points, n, dim);
  live.all_distances(dist);
  nn.assign(n, -1);
  nnd.assign(n, kInf);
  for (int i = 0; i + 1 < n; ++i) live.nearest_after(i, i);
  for (int step = 0; step + 1 < n; ++step) {
    int a = -1;
    double best = kInf;
    for (int p = 0; p < live.L; ++p) {
      const int k = ws.live[p];
      if (nn[k] >= 0 && (a < 0 || nnd[k] < best)) {  // inf is a distance too
        best = nnd[k];
        a = k;
      }
    }
    if (a < 0 || !(best <= t)) return;
    const int b = nn[a];
    merge_center(C(a), C(b), dim, median ? 0.5 : size[b] / (size[a] + size[b]));
    size[a] += size[b];
    merge(a, b, best, C(a));
    live.merged(a, b);
    for (int p = 0; p < live.L; ++p) {
      const int k = ws.live[p];
      if (k == a) continue;
      const double d = ws.row[p];
      if (k < a) {
        dist[condensed(n, k, a)] = d;
        if (nn[k] == a || nn[k] == b) {
          live.nearest_after(k, p);
        } else if (d < nnd[k] || (d == nnd[k] && a < nn[k])) {
          nn[k] = a;
          nnd[k] = d;
        }
      } else {
        dist[condensed(n, a, k)] = d;
        if (k < b && nn[k] == b) live.nearest_after(k, p);
      }
    }
    live.nearest_after(a, live.pa);
  }
}

}  // namespace xcsrr::cluster_detail
