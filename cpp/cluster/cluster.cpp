// SPDX-License-Identifier: MIT
// Clusterer: the dispatcher over the clustering paths, and linkage_from_string.
#include "cluster/cluster.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "cluster/components.hpp"
#include "cluster/dendrogram.hpp"
#include "cluster/dense.hpp"
#include "cluster/duplicates.hpp"
#include "cluster/generic_grid.hpp"
#include "cluster/grid.hpp"
#include "cluster/kernels.hpp"
#include "cluster/single.hpp"
#include "cluster/sorted_1d.hpp"
#include "cluster/sweep.hpp"
#include "cluster/union_find.hpp"

namespace xcsrr {

using namespace cluster_detail;

Linkage linkage_from_string(const std::string& name) {
  if (name == "median") return Linkage::Median;
  if (name == "centroid") return Linkage::Centroid;
  if (name == "single") return Linkage::Single;
  if (name == "complete") return Linkage::Complete;
  if (name == "average") return Linkage::Average;
  throw std::invalid_argument("unknown linkage method '" + name +
                              "' (expected median, centroid, single, complete or average)");
}

namespace {

// Sets up to this size skip the components and run the dense path on the whole set.
constexpr int kDirectDenseMax = 16;
// Up to this many points, neighbours within t are found by a sweep over the points sorted
// along their widest coordinate instead of a hash grid (cheaper for small sets).
constexpr int kSweepMax = 768;

inline bool has_centers(Linkage method) {
  return method == Linkage::Median || method == Linkage::Centroid;
}

}  // namespace

// The workspaces of the paths; the grid is shared by the paths that run one after another.
struct Clusterer::Workspace {
  Duplicates dups;
  SweepOrder sweep;
  Grid grid;
  Sorted1dWork line;
  GenericGridWork generic;
  DenseWork dense;
  ComponentsWork components;
  UnionFind parent;  // the cut: slots (lowest member indices) are roots
  std::vector<int> relabel, ulabels, id;

  // The whole agglomeration up to height t on one path: sorted 1-D or grid for
  // median/centroid, the dense matrix otherwise.
  void run(const double* points, int n, int dim, const double* weights, double t, Linkage method,
           MergeFn merge) {
    if (n < 2) return;
    if (has_centers(method)) {
      const bool median = method == Linkage::Median;
      const double* w = median ? nullptr : weights;
      if (dim == 1)
        centers_sorted_1d(points, n, w, t, median, line, merge);
      else
        generic_linkage_grid(points, n, dim, w, t, median, generic, grid, merge);
    } else {
      dense_lance_williams(points, n, dim, weights, t, method, dense, merge);
    }
  }
};

Clusterer::Clusterer() : ws_(new Workspace) {}
Clusterer::~Clusterer() = default;
Clusterer::Clusterer(const Clusterer& o) : ws_(new Workspace) {
  reserve(o.reserved_n_, o.reserved_dim_);
}
Clusterer& Clusterer::operator=(const Clusterer& o) {
  if (this != &o) reserve(o.reserved_n_, o.reserved_dim_);
  return *this;
}

void Clusterer::reserve(int n, int dim) {
  reserved_n_ = std::max(reserved_n_, n);
  reserved_dim_ = std::max(reserved_dim_, dim);
  const std::size_t N = static_cast<std::size_t>(std::max(n, 1));
  const std::size_t D = static_cast<std::size_t>(std::max(dim, 1));
  Workspace& w = *ws_;
  w.dups.reserve(N, D);
  w.sweep.reserve(N);
  w.grid.reserve(N);  // the component check grids up to 2N - 1 points and centers
  w.line.reserve(N);
  w.generic.reserve(N, D);
  w.dense.reserve(N, D, kDenseMax);
  w.components.reserve(N, D);
  w.parent.reserve(N);
  for (auto* v : {&w.relabel, &w.ulabels, &w.id}) v->reserve(N);
}

int Clusterer::cut(const double* points, int n, int dim, const double* weights, double threshold,
                   Linkage method, int* labels) {
  if (n < 0) throw std::invalid_argument("cut: negative number of points");
  if (dim < 1) throw std::invalid_argument("cut: dimension must be >= 1");
  if (!(threshold >= 0.0)) throw std::invalid_argument("cut: threshold must be >= 0");
  // The sorts and grids below index by coordinate: a NaN or infinite one has no place.
  const std::size_t values = static_cast<std::size_t>(n) * dim;
  for (std::size_t k = 0; k < values; ++k)
    if (!std::isfinite(points[k])) throw std::invalid_argument("cut: points must be finite");
  if (weights)
    for (int i = 0; i < n; ++i)
      if (!(weights[i] >= 0.0) || !std::isfinite(weights[i]))
        throw std::invalid_argument("cut: weights must be finite and >= 0");
  if (n == 0) return 0;
  if (n < 8) return cut_unique(points, n, dim, weights, threshold, method, labels, nullptr);
  // Exact duplicates merge first, at distance 0, in every method, into a cluster at the
  // same point (weights add up): cluster the distinct points, each represented by its
  // lowest index, in index order, so the tie rule is unchanged. GA children copy their
  // parents' actions, so match sets hold many duplicates.
  Workspace& w = *ws_;
  if (dim == 1 && has_centers(method)) {
    // One dimension: duplicates found by the sort the chain needs anyway.
    const int k =
        cut_labels_1d(points, n, weights, threshold, method == Linkage::Median, w.line, labels);
    if (k >= 0) return k;
  }
  // The distinct points along the widest coordinate, for the sweep (only the component
  // path of median and centroid sweeps). Up to kSweepMax points, all of them are sorted
  // and the duplicates found in the runs of equal coordinates; else by the hash table.
  const bool centers = has_centers(method) && dim >= 2;
  int nu;
  const int* order = nullptr;
  if (centers && n <= kSweepMax) {
    // The sort first: it sets the axis (the order of a call's arguments is unspecified).
    const int* all = w.sweep.sort_all(points, n, dim);
    nu = w.dups.group_sorted(points, n, dim, all, w.sweep.axis());
    if (nu > kDirectDenseMax) order = w.sweep.distinct(w.dups, n);
  } else {
    nu = w.dups.group(points, n, dim);
    if (centers && nu > kDirectDenseMax && nu <= kSweepMax)
      order = w.sweep.sort(points, n, dim, w.dups.representatives(), nu);
  }
  if (nu == n) return cut_unique(points, n, dim, weights, threshold, method, labels, order);
  w.dups.collapse(points, n, dim, weights);
  w.ulabels.resize(nu);
  cut_unique(w.dups.points(), nu, dim, w.dups.weights(), threshold, method, w.ulabels.data(),
             order);
  // Labels by first appearance over the original points.
  return relabel_by_first_appearance(
      n, nu, [&](int i) { return w.ulabels[w.dups.group_of(i)]; }, w.relabel, labels);
}

// A cut of points with no two equal (or fewer than 8). order: the points sorted along the
// sweep axis; nullptr where no sweep runs.
int Clusterer::cut_unique(const double* points, int n, int dim, const double* weights,
                          double threshold, Linkage method, int* labels, const int* order) {
  Workspace& w = *ws_;
  UnionFind& parent = w.parent;
  parent.reset(n);
  // Slots are union-find roots: the merged cluster keeps the lower slot.
  auto link = [&](int a, int b, double, const double*) { parent.link(b, a); };
  const bool median = method == Linkage::Median;
  const double* cw = median ? nullptr : weights;
  if (method == Linkage::Single) {
    single_linkage_cut(points, n, dim, threshold, w.grid, parent);
  } else if (has_centers(method) && dim >= 2 && n <= kDirectDenseMax) {
    // Small sets: the dense path on the whole set (no grid to build).
    dense_centers(points, n, dim, cw, threshold, median, w.dense, link);
  } else if (has_centers(method) && dim >= 2 &&
             components_cut(points, n, dim, cw, threshold, median, order, w.sweep.axis(),
                            w.components, {w.dense, w.generic, w.grid}, parent)) {
    // Done component by component.
  } else if (!(has_centers(method) && dim == 1 &&
               cut_sorted_1d(points, n, median ? nullptr : weights, threshold, median, w.line,
                             link))) {
    w.run(points, n, dim, weights, threshold, method, link);
  }
  return relabel_by_first_appearance(
      n, n, [&](int i) { return parent.find(i); }, w.relabel, labels);
}

void Clusterer::linkage(const double* points, int n, int dim, const double* weights, Linkage method,
                        double* Z) {
  if (n < 2) return;
  const bool weighted = weights && (method == Linkage::Centroid || method == Linkage::Average);
  std::vector<int>& id = ws_->id;
  id.resize(n);
  std::iota(id.begin(), id.end(), 0);
  std::vector<double> count(n);
  for (int i = 0; i < n; ++i) count[i] = weighted ? weights[i] : 1.0;
  int row = 0;
  auto record = [&](int a, int b, double d, const double*) {
    double* z = Z + 4 * row;
    z[0] = std::min(id[a], id[b]);
    z[1] = std::max(id[a], id[b]);
    z[2] = d;
    z[3] = count[a] + count[b];
    count[a] += count[b];
    id[a] = n + row;
    ++row;
  };
  ws_->run(points, n, dim, weights, kInf, method, record);
  // Reducible methods: stable sort by height and relabel, as SciPy does.
  if (!has_centers(method)) sort_and_label(Z, n, weighted ? weights : nullptr);
}

}  // namespace xcsrr
