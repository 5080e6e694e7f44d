// SPDX-License-Identifier: MIT
#include "cluster/generic_grid.hpp"

#include <algorithm>

namespace xcsrr::cluster_detail {

void GenericGridWork::reserve(std::size_t n, std::size_t dim) {
  centers.reserve(n * dim);
  size.reserve(n);
  nnd.reserve(n);
  alive.reserve(n);
  for (auto* v : {&ver, &stamp, &nnver}) v->reserve(n);
  nn.reserve(n);
  heap.reserve(n);
}

void generic_linkage_grid(const double* points, int n, int dim, const double* w, double t,
                          bool median, GenericGridWork& ws, Grid& grid, MergeFn merge) {
  auto& size = ws.size;
  auto& alive = ws.alive;
  auto& ver = ws.ver;
  auto& stamp = ws.stamp;
  auto& nnver = ws.nnver;
  auto& nn = ws.nn;
  auto& nnd = ws.nnd;
  auto& heap = ws.heap;
  ws.centers.assign(points, points + static_cast<std::size_t>(n) * dim);
  size.resize(n);
  for (int i = 0; i < n; ++i) size[i] = w ? w[i] : 1.0;
  alive.assign(n, 1);
  ver.assign(n, 0);
  stamp.assign(n, 0);
  nnver.assign(n, 0);
  nn.assign(n, -1);
  nnd.assign(n, kInf);
  heap.start(n);
  grid.build(points, n, dim, t);
  auto C = [&](int i) { return &ws.centers[static_cast<std::size_t>(i) * dim]; };
  for (int i = 0; i < n; ++i) grid.insert(i, C(i));
  // Nearest cluster of c within t by key; with update, also offers c to each neighbour.
  auto scan = [&](int c, bool update) {
    double bd = kInf;
    int bj = -1;
    grid.visit(C(c), [&](int j) {
      if (j == c) return;
      const double d = distance(C(c), C(j), dim);
      if (!(d <= t)) return;
      const int s1 = std::min(c, j), s2 = std::max(c, j);
      if (bj < 0 || key_less(d, s1, s2, bd, std::min(c, bj), std::max(c, bj))) {
        bd = d;
        bj = j;
      }
      if (update &&
          (nn[j] < 0 || key_less(d, s1, s2, nnd[j], std::min(j, nn[j]), std::max(j, nn[j])))) {
        nn[j] = c;
        nnd[j] = d;
        nnver[j] = ver[c];
        heap.push({d, s1, s2, j, ++stamp[j]}, n, alive, stamp);
      }
    });
    nn[c] = bj;
    nnd[c] = bd;
    ++stamp[c];
    if (bj >= 0) {
      nnver[c] = ver[bj];
      heap.push({bd, std::min(c, bj), std::max(c, bj), c, stamp[c]}, n, alive, stamp);
    }
  };
  for (int i = 0; i < n; ++i) scan(i, false);
  while (!heap.empty()) {
    const MergeEntry e = heap.pop();
    const int c = e.c;
    if (!alive[c] || e.stamp != stamp[c]) continue;
    const int j = nn[c];
    if (!alive[j] || ver[j] != nnver[c]) {
      scan(c, false);
      continue;
    }
    const int a = std::min(c, j), b = std::max(c, j);
    grid.remove(a);
    grid.remove(b);
    merge_center(C(a), C(b), dim, median ? 0.5 : size[b] / (size[a] + size[b]));
    size[a] += size[b];
    alive[b] = 0;
    merge(a, b, e.d, C(a));
    ++ver[a];
    ++ver[b];
    ++stamp[b];
    grid.insert(a, C(a));
    scan(a, true);
  }
}

}  // namespace xcsrr::cluster_detail
