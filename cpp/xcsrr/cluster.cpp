// SPDX-License-Identifier: MIT
#include "xcsrr/cluster.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace xcsrr {

Linkage linkage_from_string(const std::string& name) {
  if (name == "median") return Linkage::Median;
  if (name == "centroid") return Linkage::Centroid;
  if (name == "single") return Linkage::Single;
  if (name == "complete") return Linkage::Complete;
  if (name == "average") return Linkage::Average;
  throw std::invalid_argument("unknown linkage method '" + name +
                              "' (expected median, centroid, single, complete or average)");
}

const char* linkage_name(Linkage method) {
  switch (method) {
    case Linkage::Median: return "median";
    case Linkage::Centroid: return "centroid";
    case Linkage::Single: return "single";
    case Linkage::Complete: return "complete";
    case Linkage::Average: return "average";
  }
  return "?";
}

namespace {

// Generic agglomeration on an explicit distance matrix (first correct version: O(n^3)).
// Calls merge(a, b, d) for each merge of the two active clusters a < b at distance d;
// the merged cluster keeps slot a. Stops when the nearest pair is farther than stop.
template <class OnMerge>
void agglomerate(const double* points, int n, int dim, const double* weights, Linkage method,
                 double stop, std::vector<double>& centers, std::vector<double>& size,
                 std::vector<double>& dist, std::vector<int>& active, OnMerge&& merge) {
  centers.assign(points, points + static_cast<std::size_t>(n) * dim);
  size.resize(n);
  for (int i = 0; i < n; ++i) size[i] = weights ? weights[i] : 1.0;
  dist.resize(static_cast<std::size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      double s = 0.0;
      for (int k = 0; k < dim; ++k) {
        const double d = points[i * dim + k] - points[j * dim + k];
        s += d * d;
      }
      dist[static_cast<std::size_t>(i) * n + j] = std::sqrt(s);
    }
  active.resize(n);
  for (int i = 0; i < n; ++i) active[i] = 1;
  auto D = [&](int i, int j) -> double& {
    return i < j ? dist[static_cast<std::size_t>(i) * n + j] : dist[static_cast<std::size_t>(j) * n + i];
  };
  for (int step = 0; step < n - 1; ++step) {
    int ba = -1, bb = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      if (!active[i]) continue;
      for (int j = i + 1; j < n; ++j) {
        if (!active[j]) continue;
        const double d = dist[static_cast<std::size_t>(i) * n + j];
        if (d < best) { best = d; ba = i; bb = j; }
      }
    }
    if (ba < 0 || best > stop) return;
    merge(ba, bb, best);
    const double sa = size[ba], sb = size[bb];
    if (method == Linkage::Median || method == Linkage::Centroid) {
      const double wa = method == Linkage::Median ? 0.5 : sa / (sa + sb);
      for (int k = 0; k < dim; ++k)
        centers[ba * dim + k] = wa * centers[ba * dim + k] + (1.0 - wa) * centers[bb * dim + k];
    }
    active[bb] = 0;
    for (int i = 0; i < n; ++i) {
      if (!active[i] || i == ba) continue;
      double d;
      if (method == Linkage::Median || method == Linkage::Centroid) {
        double s = 0.0;
        for (int k = 0; k < dim; ++k) {
          const double e = centers[ba * dim + k] - centers[i * dim + k];
          s += e * e;
        }
        d = std::sqrt(s);
      } else if (method == Linkage::Single) {
        d = std::min(D(i, ba), D(i, bb));
      } else if (method == Linkage::Complete) {
        d = std::max(D(i, ba), D(i, bb));
      } else {
        d = (sa * D(i, ba) + sb * D(i, bb)) / (sa + sb);
      }
      D(i, ba) = d;
    }
    size[ba] = sa + sb;
  }
}

}  // namespace

RowMatrix linkage(const Eigen::Ref<const RowMatrix>& points, Linkage method) {
  const int n = static_cast<int>(points.rows());
  const int dim = static_cast<int>(points.cols());
  RowMatrix Z(n > 0 ? n - 1 : 0, 4);
  if (n < 2) return Z;
  RowMatrix P = points;  // contiguous copy
  std::vector<double> centers, size, dist;
  std::vector<int> active;
  std::vector<int> id(n);
  std::vector<double> count(n, 1.0);
  for (int i = 0; i < n; ++i) id[i] = i;
  int row = 0;
  agglomerate(P.data(), n, dim, nullptr, method, std::numeric_limits<double>::infinity(),
              centers, size, dist, active, [&](int a, int b, double d) {
                const int ia = std::min(id[a], id[b]), ib = std::max(id[a], id[b]);
                Z(row, 0) = ia;
                Z(row, 1) = ib;
                Z(row, 2) = d;
                Z(row, 3) = count[a] + count[b];
                count[a] += count[b];
                id[a] = n + row;
                ++row;
              });
  return Z;
}

int Clusterer::cut(const double* points, int n, int dim, const double* weights, double threshold,
                   Linkage method, int* labels) {
  if (n <= 0) return 0;
  parent_.resize(n);
  for (int i = 0; i < n; ++i) parent_[i] = i;
  auto find = [&](int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  };
  const double* w = (method == Linkage::Centroid || method == Linkage::Average) ? weights : nullptr;
  agglomerate(points, n, dim, w, method, threshold, centers_, size_, dist_, active_,
              [&](int a, int b, double) { parent_[find(b)] = find(a); });
  relabel_.assign(n, -1);
  int k = 0;
  for (int i = 0; i < n; ++i) {
    const int r = find(i);
    if (relabel_[r] < 0) relabel_[r] = k++;
    labels[i] = relabel_[r];
  }
  return k;
}

}  // namespace xcsrr

namespace xcsrr {

double adaptive_threshold(const double* points, const double* weights, int n, int dim,
                          double base, double k) {
  // First version: the weighted RMS spread of [M]'s actions, shrunk by the cube root of
  // the matched numerosity, never below half nor above twice the fixed threshold.
  if (n < 2) return base;
  double wsum = 0.0;
  std::vector<double> mean(dim, 0.0);
  for (int i = 0; i < n; ++i) {
    const double w = weights ? weights[i] : 1.0;
    wsum += w;
    for (int j = 0; j < dim; ++j) mean[j] += w * points[i * dim + j];
  }
  for (int j = 0; j < dim; ++j) mean[j] /= wsum;
  double var = 0.0;
  for (int i = 0; i < n; ++i) {
    const double w = weights ? weights[i] : 1.0;
    for (int j = 0; j < dim; ++j) {
      const double e = points[i * dim + j] - mean[j];
      var += w * e * e;
    }
  }
  const double sd = std::sqrt(var / wsum);
  const double t = k * sd / std::cbrt(wsum);
  return std::min(2.0 * base, std::max(0.5 * base, t));
}

}  // namespace xcsrr
