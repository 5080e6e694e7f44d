// SPDX-License-Identifier: MIT
#include "xcsrr/cluster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "common/hash.hpp"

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

constexpr double kInf = std::numeric_limits<double>::infinity();

// Key order of candidate merges: distance, then the lowest member indices of the pair.
inline bool key_less(double d1, int a1, int b1, double d2, int a2, int b2) {
  if (d1 != d2) return d1 < d2;
  if (a1 != a2) return a1 < a2;
  return b1 < b2;
}

// Squared Euclidean distance, summed in coordinate order (unrolled for 2 and 3
// dimensions, the common action sizes; the same sums either way).
inline double squared_distance(const double* a, const double* b, int dim) {
  if (dim == 3) {
    const double e0 = a[0] - b[0], e1 = a[1] - b[1], e2 = a[2] - b[2];
    return (e0 * e0 + e1 * e1) + e2 * e2;
  }
  if (dim == 2) {
    const double e0 = a[0] - b[0], e1 = a[1] - b[1];
    return e0 * e0 + e1 * e1;
  }
  double s = 0.0;
  for (int k = 0; k < dim; ++k) {
    const double e = a[k] - b[k];
    s += e * e;
  }
  return s;
}

inline double distance(const double* a, const double* b, int dim) {
  if (dim == 1) return std::fabs(a[0] - b[0]);
  return std::sqrt(squared_distance(a, b, dim));
}

// distance(a, b) <= t, deciding on the squared distance away from the boundary (a
// relative margin far above rounding) and on the exact distance near it.
struct Within {
  double t, lo, hi;
  explicit Within(double thr) : t(thr), lo(thr * thr * (1.0 - 1e-12)), hi(thr * thr * (1.0 + 1e-12)) {}
  bool operator()(const double* a, const double* b, int dim) const {
    const double s = squared_distance(a, b, dim);
    if (s <= lo) return true;
    if (s > hi) return false;
    return std::sqrt(s) <= t;
  }
};

// Moves a towards b by fraction f (b's share of the weight), per coordinate within [a, b].
inline void merge_center(double* a, const double* b, int dim, double f) {
  for (int k = 0; k < dim; ++k) {
    const double lo = std::min(a[k], b[k]), hi = std::max(a[k], b[k]);
    a[k] = std::min(hi, std::max(lo, a[k] + (b[k] - a[k]) * f));
  }
}

// Components up to this size are clustered by the dense path (O(s^3) at worst), larger
// ones by the grid path.
constexpr int kDenseMax = 64;
// A component of more than kDenseMax points and 3/4 of the set: the whole set goes to the
// grid path (the split would save little and the check would add to it).
inline bool too_large(int size, int n) { return size > kDenseMax && 4 * size > 3 * n; }
// Sets up to this size skip the components and run the dense path on the whole set.
constexpr int kDirectDenseMax = 16;
// Up to this many points, neighbours within t are found by a sweep over the points sorted
// along their widest coordinate instead of a hash grid (cheaper for small sets).
constexpr int kSweepMax = 384;
// Rounds of regrouping after a clash before the whole set goes to the grid path.
constexpr int kRegroupRounds = 4;
constexpr int kRunsOk = 0, kClash = 1, kGroupTooLarge = 2;

inline std::size_t condensed(int n, int i, int j) {
  return static_cast<std::size_t>(i) * n - static_cast<std::size_t>(i) * (i + 1) / 2 +
         static_cast<std::size_t>(j - i - 1);
}

inline unsigned cell_hash(const int* c, int g) {
  static constexpr unsigned kPrimes[3] = {73856093u, 19349663u, 83492791u};
  unsigned h = 0;
  for (int k = 0; k < g; ++k) h ^= static_cast<unsigned>(c[k]) * kPrimes[k];
  return h;
}

}  // namespace

int Clusterer::find(int i) {
  while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
  return i;
}

// One-sided nearest neighbour of i in the condensed matrix: the alive j > i at the least
// distance, the lowest j on ties (nn_[i] = -1 when there is none).
void Clusterer::nearest_after(int i, int n) {
  double bd = kInf;
  int bj = -1;
  for (int j = i + 1; j < n; ++j) {
    if (!alive_[j]) continue;
    const double d = dist_[condensed(n, i, j)];
    if (bj < 0 || d < bd) {
      bd = d;
      bj = j;
    }
  }
  nn_[i] = bj;
  nnd_[i] = bd;
}

// Heap order: the least key (d, s1, s2) on top.
bool Clusterer::entry_after(const Entry& x, const Entry& y) {
  return key_less(y.d, y.s1, y.s2, x.d, x.s1, x.s2);
}

// Min-heap of candidate merges; compacts stale entries instead of growing past 4n + 16.
void Clusterer::heap_push(const Entry& e, int n) {
  if (heap_.size() >= static_cast<std::size_t>(4 * n + 16)) {
    std::size_t keep = 0;
    for (const Entry& x : heap_)
      if (alive_[x.c] && x.stamp == stamp_[x.c]) heap_[keep++] = x;
    heap_.resize(keep);
    std::make_heap(heap_.begin(), heap_.end(), entry_after);
  }
  heap_.push_back(e);
  std::push_heap(heap_.begin(), heap_.end(), entry_after);
}

Clusterer::Entry Clusterer::heap_pop() {
  std::pop_heap(heap_.begin(), heap_.end(), entry_after);
  const Entry e = heap_.back();
  heap_.pop_back();
  return e;
}

// Grid over the first g <= 3 coordinates, cell side h >= t: all points within t of a
// point lie in its 3^g neighbouring cells. g = 0 (one cell) when t is infinite or spans
// the data. Cells are an array when there are at most 4n + 64 of them (the usual case:
// sets a few thresholds across), else a hash table of cells.
void Clusterer::grid_build(const double* points, int n, int dim, double t) {
  const int g = std::min(dim, 3);
  double span = 0.0, spans[3] = {0, 0, 0};
  for (int k = 0; k < g; ++k) {
    double lo = kInf, hi = -kInf;
    for (int i = 0; i < n; ++i) {
      lo = std::min(lo, points[i * dim + k]);
      hi = std::max(hi, points[i * dim + k]);
    }
    lo_[k] = lo;
    spans[k] = hi - lo;
    span = std::max(span, hi - lo);
  }
  g_ = (std::isfinite(t) && span > 0.0 && t < span) ? g : 0;
  h_ = std::max(t, span / 1048576.0);
  double cells = 1.0, per_axis[3] = {1.0, 1.0, 1.0};
  for (int k = 0; k < g_; ++k) {
    per_axis[k] = std::floor(spans[k] / h_) + 1.0;
    cells *= per_axis[k];
  }
  dense_ = cells <= 4.0 * n + 64.0;
  if (dense_) {
    for (int k = 0; k < 3; ++k) gcells_[k] = static_cast<int>(per_axis[k]);
    head_.assign(static_cast<std::size_t>(cells), -1);
  } else {
    unsigned buckets = 16;
    while (buckets < 2u * static_cast<unsigned>(n)) buckets <<= 1;
    mask_ = buckets - 1;
    head_.assign(buckets, -1);
  }
  cell_.resize(static_cast<std::size_t>(n) * 3);
  next_.resize(n);
  prev_.resize(n);
}

// Cell of coordinate v on grid axis k (clamped to the array in dense mode).
int Clusterer::grid_coord(double v, int k) const {
  const int b = static_cast<int>(std::floor((v - lo_[k]) / h_));
  return dense_ ? std::min(gcells_[k] - 1, std::max(0, b)) : b;
}

// Cell coordinates of p (unused grid axes stay at 0).
void Clusterer::grid_cell(const double* p, int* c) const {
  c[0] = c[1] = c[2] = 0;
  for (int k = 0; k < g_; ++k) c[k] = grid_coord(p[k], k);
}

// Bucket of a cell: its index in the array, or its hash.
unsigned Clusterer::grid_bucket(const int* c) const {
  if (dense_)
    return static_cast<unsigned>((c[0] * gcells_[1] + c[1]) * gcells_[2] + c[2]);
  return cell_hash(c, g_) & mask_;
}

void Clusterer::grid_insert(int i, const double* p) {
  int* c = &cell_[static_cast<std::size_t>(i) * 3];
  grid_cell(p, c);
  const unsigned b = grid_bucket(c);
  prev_[i] = -1;
  next_[i] = head_[b];
  if (head_[b] >= 0) prev_[head_[b]] = i;
  head_[b] = i;
}

void Clusterer::grid_remove(int i) {
  if (prev_[i] >= 0) {
    next_[prev_[i]] = next_[i];
  } else {
    head_[grid_bucket(&cell_[static_cast<std::size_t>(i) * 3])] = next_[i];
  }
  if (next_[i] >= 0) prev_[next_[i]] = prev_[i];
}

// The 3^g cells around p's cell, as ranges per grid axis (unused axes stay at 0; array
// cells clipped to the array).
void Clusterer::grid_around(const double* p, int* lo, int* hi) const {
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = 0;
  for (int k = 0; k < g_; ++k) {
    const int b = static_cast<int>(std::floor((p[k] - lo_[k]) / h_));
    lo[k] = dense_ ? std::max(0, b - 1) : b - 1;
    hi[k] = dense_ ? std::min(gcells_[k] - 1, b + 1) : b + 1;
  }
}

// Calls f(j) once for every member of the cells around p.
template <class F>
void Clusterer::grid_visit(const double* p, F&& f) const {
  if (g_ == 0) {
    for (int j = head_[0]; j >= 0; j = next_[j]) f(j);
    return;
  }
  int lo[3], hi[3];
  grid_around(p, lo, hi);
  int c[3];
  if (dense_) {
    // Exact cells: no test of membership.
    for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0])
      for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1]) {
        const int row = (c[0] * gcells_[1] + c[1]) * gcells_[2];
        for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
          for (int j = head_[row + c[2]]; j >= 0; j = next_[j]) f(j);
      }
    return;
  }
  for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0])
    for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
      for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
        for (int j = head_[cell_hash(c, g_) & mask_]; j >= 0; j = next_[j]) {
          const int* cj = &cell_[static_cast<std::size_t>(j) * 3];
          if (cj[0] == c[0] && (g_ < 2 || cj[1] == c[1]) && (g_ < 3 || cj[2] == c[2])) f(j);
        }
}

// A grid of all n points at once, for sets that do not change: with array cells, the
// points sorted by cell (a counting sort in index order), so that each row of three cells
// around a point is one run of the sorted points; hashed cells are filled one by one.
void Clusterer::grid_fill(const double* points, int n, int dim, double t) {
  grid_build(points, n, dim, t);
  if (!dense_) {
    for (int i = 0; i < n; ++i) grid_insert(i, points + static_cast<std::size_t>(i) * dim);
    return;
  }
  const int cells = gcells_[0] * gcells_[1] * gcells_[2];
  gstart_.assign(cells + 1, 0);
  gcell_.resize(n);
  for (int i = 0; i < n; ++i) {
    int c[3];
    grid_cell(points + static_cast<std::size_t>(i) * dim, c);
    gcell_[i] = static_cast<int>(grid_bucket(c));
    ++gstart_[gcell_[i] + 1];
  }
  for (int c = 0; c < cells; ++c) gstart_[c + 1] += gstart_[c];
  gitem_.resize(n);
  for (int i = 0; i < n; ++i) gitem_[gstart_[gcell_[i]]++] = i;
  // The fill advanced each start to the next cell's: shift back.
  for (int c = cells; c > 0; --c) gstart_[c] = gstart_[c - 1];
  gstart_[0] = 0;
}

// Calls f(j) once for every point of the cells around p in a grid made by grid_fill.
template <class F>
void Clusterer::grid_visit_filled(const double* p, F&& f) const {
  if (!dense_) {
    grid_visit(p, f);
    return;
  }
  int lo[3], hi[3];
  grid_around(p, lo, hi);
  for (int c0 = lo[0]; c0 <= hi[0]; ++c0)
    for (int c1 = lo[1]; c1 <= hi[1]; ++c1) {
      const int row = (c0 * gcells_[1] + c1) * gcells_[2];
      const int end = gstart_[row + hi[2] + 1];
      for (int q = gstart_[row + lo[2]]; q < end; ++q) f(gitem_[q]);
    }
}

// 1-D median/centroid: clusters stay contiguous in sorted order, so the nearest pair is
// an adjacent one; a heap of adjacent pairs gives O(n log n). Equal values are ordered by
// index, so the lexicographic tie rule also picks an adjacent pair.
template <class OnMerge>
void Clusterer::centers_1d(const double* x, int n, const double* w, double t, bool median,
                           OnMerge&& merge) {
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  std::sort(order_.begin(), order_.end(),
            [x](int a, int b) { return x[a] < x[b] || (x[a] == x[b] && a < b); });
  centers_.resize(n);
  size_.resize(n);
  slot_.resize(n);
  left_.resize(n);
  right_.resize(n);
  alive_.assign(n, 1);
  ver_.assign(n, 0);
  stamp_.assign(n, 0);
  for (int p = 0; p < n; ++p) {
    centers_[p] = x[order_[p]];
    size_[p] = w ? w[order_[p]] : 1.0;
    slot_[p] = order_[p];
    left_[p] = p - 1;
    right_[p] = p + 1 < n ? p + 1 : -1;
  }
  heap_.clear();
  heap_.reserve(static_cast<std::size_t>(4 * n + 16));
  // Entry c is the left position of the pair, stamp its version then.
  auto push = [&](int p) {
    const int q = right_[p];
    const double d = centers_[q] - centers_[p];
    if (!(d <= t)) return;
    stamp_[p] = ver_[p];
    heap_push({d, std::min(slot_[p], slot_[q]), std::max(slot_[p], slot_[q]), p, ver_[p]}, n);
  };
  for (int p = 0; p + 1 < n; ++p) push(p);
  while (!heap_.empty()) {
    const Entry e = heap_pop();
    const int p = e.c;
    if (!alive_[p] || ver_[p] != e.stamp) continue;
    const int q = right_[p];
    merge(e.s1, e.s2, e.d);
    // The merged cluster keeps position p; the lower slot is the reference end.
    const double f = median ? 0.5 : size_[q] / (size_[p] + size_[q]);
    const double g = median ? 0.5 : size_[p] / (size_[p] + size_[q]);
    if (slot_[p] < slot_[q]) {
      merge_center(&centers_[p], &centers_[q], 1, f);
    } else {
      double c = centers_[q];
      merge_center(&c, &centers_[p], 1, g);
      centers_[p] = c;
    }
    size_[p] += size_[q];
    slot_[p] = std::min(slot_[p], slot_[q]);
    alive_[q] = 0;
    const int r = right_[q];
    right_[p] = r;
    if (r >= 0) left_[r] = p;
    ++ver_[p];
    const int l = left_[p];
    if (l >= 0) {
      ++ver_[l];
      push(l);
    }
    if (r >= 0) push(p);
  }
}

// Median/centroid in any dimension: the generic algorithm with nearest-neighbour caching
// (lower bounds in a heap, re-checked when popped), neighbours taken from the grid.
template <class OnMerge>
void Clusterer::centers_grid(const double* points, int n, int dim, const double* w, double t,
                             bool median, OnMerge&& merge) {
  centers_.assign(points, points + static_cast<std::size_t>(n) * dim);
  size_.resize(n);
  for (int i = 0; i < n; ++i) size_[i] = w ? w[i] : 1.0;
  alive_.assign(n, 1);
  ver_.assign(n, 0);
  stamp_.assign(n, 0);
  nnver_.assign(n, 0);
  nn_.assign(n, -1);
  nnd_.assign(n, kInf);
  heap_.clear();
  heap_.reserve(static_cast<std::size_t>(4 * n + 16));
  grid_build(points, n, dim, t);
  for (int i = 0; i < n; ++i) grid_insert(i, &centers_[static_cast<std::size_t>(i) * dim]);
  auto C = [&](int i) { return &centers_[static_cast<std::size_t>(i) * dim]; };
  // Nearest cluster of c within t by key; with update, also offers c to each neighbour.
  auto scan = [&](int c, bool update) {
    double bd = kInf;
    int bj = -1;
    grid_visit(C(c), [&](int j) {
      if (j == c) return;
      const double d = distance(C(c), C(j), dim);
      if (!(d <= t)) return;
      const int s1 = std::min(c, j), s2 = std::max(c, j);
      if (bj < 0 || key_less(d, s1, s2, bd, std::min(c, bj), std::max(c, bj))) {
        bd = d;
        bj = j;
      }
      if (update && (nn_[j] < 0 || key_less(d, s1, s2, nnd_[j], std::min(j, nn_[j]),
                                            std::max(j, nn_[j])))) {
        nn_[j] = c;
        nnd_[j] = d;
        nnver_[j] = ver_[c];
        heap_push({d, s1, s2, j, ++stamp_[j]}, n);
      }
    });
    nn_[c] = bj;
    nnd_[c] = bd;
    ++stamp_[c];
    if (bj >= 0) {
      nnver_[c] = ver_[bj];
      heap_push({bd, std::min(c, bj), std::max(c, bj), c, stamp_[c]}, n);
    }
  };
  for (int i = 0; i < n; ++i) scan(i, false);
  while (!heap_.empty()) {
    const Entry e = heap_pop();
    const int c = e.c;
    if (!alive_[c] || e.stamp != stamp_[c]) continue;
    const int j = nn_[c];
    if (!alive_[j] || ver_[j] != nnver_[c]) {
      scan(c, false);
      continue;
    }
    const int a = std::min(c, j), b = std::max(c, j);
    grid_remove(a);
    grid_remove(b);
    merge_center(C(a), C(b), dim, median ? 0.5 : size_[b] / (size_[a] + size_[b]));
    size_[a] += size_[b];
    alive_[b] = 0;
    merge(a, b, e.d);  // the merged center is C(a) by now
    ++ver_[a];
    ++ver_[b];
    ++stamp_[b];
    grid_insert(a, C(a));
    scan(a, true);
  }
}

// Complete, average (and single for full dendrograms) on a condensed distance matrix with
// Lance-Williams updates (SciPy's formulas); exact one-sided nearest neighbours
// (j > i, lowest j on ties), global minimum by lowest i: O(n^2) typical.
template <class OnMerge>
void Clusterer::dense(const double* points, int n, int dim, const double* w, double t,
                      Linkage method, OnMerge&& merge) {
  dist_.resize(static_cast<std::size_t>(n) * (n - 1) / 2);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      dist_[condensed(n, i, j)] = distance(points + static_cast<std::size_t>(i) * dim,
                                           points + static_cast<std::size_t>(j) * dim, dim);
  size_.resize(n);
  for (int i = 0; i < n; ++i) size_[i] = (w && method == Linkage::Average) ? w[i] : 1.0;
  alive_.assign(n, 1);
  nn_.assign(n, -1);
  nnd_.assign(n, kInf);
  auto D = [&](int i, int j) -> double& {
    return i < j ? dist_[condensed(n, i, j)] : dist_[condensed(n, j, i)];
  };
  auto recompute = [&](int i) { nearest_after(i, n); };
  for (int i = 0; i + 1 < n; ++i) recompute(i);
  for (int step = 0; step + 1 < n; ++step) {
    int i = -1;
    for (int k = 0; k < n; ++k)
      if (alive_[k] && nn_[k] >= 0 && (i < 0 || nnd_[k] < nnd_[i])) i = k;
    if (i < 0 || !(nnd_[i] <= t)) return;
    const int j = nn_[i];
    const double dij = nnd_[i];
    merge(i, j, dij);
    const double si = size_[i], sj = size_[j];
    for (int k = 0; k < n; ++k) {
      if (!alive_[k] || k == i || k == j) continue;
      const double a = D(k, i), b = D(k, j);
      double d;
      if (method == Linkage::Single) d = std::min(a, b);
      else if (method == Linkage::Complete) d = std::max(a, b);
      else d = (si * a + sj * b) / (si + sj);
      D(k, i) = d;
    }
    size_[i] = si + sj;
    alive_[j] = 0;
    for (int k = 0; k < j; ++k) {
      if (!alive_[k] || k == i) continue;
      if (nn_[k] == i || nn_[k] == j) {
        recompute(k);
      } else if (k < i) {
        const double d = D(k, i);
        if (d < nnd_[k] || (d == nnd_[k] && i < nn_[k])) {
          nn_[k] = i;
          nnd_[k] = d;
        }
      }
    }
    recompute(i);
  }
}

// Median/centroid on a small set (local indices 0..n-1 in global index order): condensed
// distance matrix between current centers and one-sided nearest neighbours (j > i, lowest
// j on ties); the global minimum by lowest i on ties gives the grid path's key order
// (d, i, j), and centers merge with the same arithmetic, so both paths agree bit for bit.
template <class OnMerge>
void Clusterer::centers_dense(const double* points, int n, int dim, const double* w, double t,
                              bool median, OnMerge&& merge) {
  centers_.assign(points, points + static_cast<std::size_t>(n) * dim);
  size_.resize(n);
  for (int i = 0; i < n; ++i) size_[i] = w ? w[i] : 1.0;
  dist_.resize(static_cast<std::size_t>(n) * (n - 1) / 2);
  auto C = [&](int i) { return &centers_[static_cast<std::size_t>(i) * dim]; };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) dist_[condensed(n, i, j)] = distance(C(i), C(j), dim);
  alive_.assign(n, 1);
  nn_.assign(n, -1);
  nnd_.assign(n, kInf);
  auto recompute = [&](int i) { nearest_after(i, n); };
  for (int i = 0; i + 1 < n; ++i) recompute(i);
  for (int step = 0; step + 1 < n; ++step) {
    int a = -1;
    double best = kInf;
    for (int k = 0; k < n; ++k)
      if (alive_[k] && nn_[k] >= 0 && nnd_[k] < best) {
        best = nnd_[k];
        a = k;
      }
    if (a < 0 || !(best <= t)) return;
    const int b = nn_[a];
    merge_center(C(a), C(b), dim, median ? 0.5 : size_[b] / (size_[a] + size_[b]));
    size_[a] += size_[b];
    alive_[b] = 0;
    merge(a, b, C(a));
    for (int k = 0; k < n; ++k) {
      if (!alive_[k] || k == a) continue;
      const double d = distance(C(a), C(k), dim);
      if (k < a) {
        dist_[condensed(n, k, a)] = d;
        if (nn_[k] == a || nn_[k] == b) {
          recompute(k);
        } else if (d < nnd_[k] || (d == nnd_[k] && a < nn_[k])) {
          nn_[k] = a;
          nnd_[k] = d;
        }
      } else {
        dist_[condensed(n, a, k)] = d;
        if (k < b && nn_[k] == b) recompute(k);
      }
    }
    recompute(a);
  }
}

// The points in sweep order (given by cut(), sorted along sweep_axis_), with their
// coordinate on that axis (sx_).
int Clusterer::widest_axis(const double* points, int n, int dim) {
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

void Clusterer::sweep_order(const double* points, int n, int dim, const int* order) {
  sorder_.assign(order, order + n);
  sx_.resize(n);
  for (int r = 0; r < n; ++r)
    sx_[r] = points[static_cast<std::size_t>(sorder_[r]) * dim + sweep_axis_];
}

// Median/centroid cut of the components of the single-linkage graph at t, each run on its
// own. Merges inside one component never depend on another, so the union of the runs is
// the run on the whole set as long as no center ever formed comes within t of a point or
// center of another component; that is checked on a grid, and on failure (rare) this
// returns false and leaves parent_ as it was. Match sets are clumps of similar actions:
// the cost falls from the cube of the set's size to the sum of the clumps' cubes.
bool Clusterer::components_cut(const double* points, int n, int dim, const double* w,
                               double t, bool median, const int* order) {
  // Components: union-find over pairs within t, found on the grid.
  cparent_.resize(n);
  std::iota(cparent_.begin(), cparent_.end(), 0);
  auto cfind = [&](int i) {
    while (cparent_[i] != i) i = cparent_[i] = cparent_[cparent_[i]];
    return i;
  };
  cfill_.assign(n, 1);  // component sizes, by root
  int largest = 1;
  bool giant = false;  // one component holds most of the set: stop looking
  const Within within(t);
  auto join = [&](int i, int j) {
    if (!within(points + static_cast<std::size_t>(i) * dim,
                points + static_cast<std::size_t>(j) * dim, dim))
      return;
    const int a = cfind(i), b = cfind(j);
    if (a == b) return;
    const int lo = std::min(a, b), hi = std::max(a, b);
    cparent_[hi] = lo;
    cfill_[lo] += cfill_[hi];
    largest = std::max(largest, cfill_[lo]);
    giant = too_large(largest, n);
  };
  // The components do not depend on the order in which the pairs are joined.
  // The sweep window is a little wider than t, so rounding never hides a pair.
  const double window = t + 1e-9 * t;
  const bool swept = order != nullptr;
  if (swept) {
    sweep_order(points, n, dim, order);
    for (int r = 0; r < n && !giant; ++r)
      for (int q = r + 1; q < n; ++q) {
        if (!(sx_[q] - sx_[r] <= window)) break;
        join(sorder_[r], sorder_[q]);
      }
  } else {
    grid_fill(points, n, dim, t);
    for (int i = 0; i < n && !giant; ++i)
      grid_visit_filled(points + static_cast<std::size_t>(i) * dim, [&](int j) {
        if (j > i) join(i, j);
      });
  }
  // One component holding most of the set: nothing to gain from the split.
  if (giant) return false;
  // A clash joins the two components into one group, which is run again: groups that are
  // unions of components are as independent as the components themselves.
  cdirty_.assign(n, 1);  // groups (by root) to run: all at first, then the united ones
  for (int round = 0; round < kRegroupRounds; ++round) {
    const int status =
        runs_independent(points, n, dim, w, t, median, window, swept, round > 0, cfind);
    if (status == kRunsOk) return true;
    if (status == kGroupTooLarge) break;
  }
  std::iota(parent_.begin(), parent_.end(), 0);
  return false;
}

// One round of the component path: runs every group of cparent_ on its own, then checks
// that no formed center comes within t of another group. Returns kRunsOk, kGroupTooLarge
// (nothing run), or kClash after uniting every clashing pair of groups.
template <class Find>
int Clusterer::runs_independent(const double* points, int n, int dim, const double* w,
                                 double t, bool median, double window, bool swept,
                                 bool rerun, Find&& cfind) {
  const Within within(t);
  // On a rerun, the centers of the groups that did not change are kept.
  if (rerun) {
    opts_.assign(vpts_.begin() + static_cast<std::size_t>(n) * dim, vpts_.end());
    ocomp_.assign(vcomp_.begin() + n, vcomp_.end());
  }
  // Members of each component (named by its root) in index order, by counting sort.
  vcomp_.resize(n);
  cstart_.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) ++cstart_[(vcomp_[i] = cfind(i)) + 1];
  for (int i = 0; i < n; ++i) cstart_[i + 1] += cstart_[i];
  members_.resize(n);
  cfill_.assign(cstart_.begin(), cstart_.end() - 1);
  for (int i = 0; i < n; ++i) members_[cfill_[vcomp_[i]]++] = i;
  for (int r = 0; r < n; ++r)
    if (too_large(cstart_[r + 1] - cstart_[r], n)) return kGroupTooLarge;
  // Points and every center formed, with their component, for the check.
  vpts_.assign(points, points + static_cast<std::size_t>(n) * dim);
  if (rerun) {
    for (int i = 0; i < n; ++i)
      if (cdirty_[vcomp_[i]]) parent_[i] = i;
    for (std::size_t c = 0; c < ocomp_.size(); ++c) {
      const int r = cfind(ocomp_[c]);
      if (cdirty_[r]) continue;
      vpts_.insert(vpts_.end(), opts_.begin() + c * dim, opts_.begin() + (c + 1) * dim);
      vcomp_.push_back(r);
    }
  }
  for (int r = 0; r < n; ++r) {
    const int s = cstart_[r + 1] - cstart_[r];
    if (s < 2 || !cdirty_[r]) continue;
    const int* mem = &members_[cstart_[r]];
    if (s == 2) {
      // A pair within t: one merge into its (weighted) mean, as the dense path does it.
      lpts_.assign(points + static_cast<std::size_t>(mem[0]) * dim,
                   points + static_cast<std::size_t>(mem[0] + 1) * dim);
      const double wa = w ? w[mem[0]] : 1.0, wb = w ? w[mem[1]] : 1.0;
      merge_center(lpts_.data(), points + static_cast<std::size_t>(mem[1]) * dim, dim,
                   median ? 0.5 : wb / (wa + wb));
      parent_[mem[1]] = mem[0];
      vpts_.insert(vpts_.end(), lpts_.begin(), lpts_.end());
      vcomp_.push_back(r);
      continue;
    }
    lpts_.resize(static_cast<std::size_t>(s) * dim);
    lw_.resize(s);
    for (int q = 0; q < s; ++q) {
      std::copy(points + static_cast<std::size_t>(mem[q]) * dim,
                points + static_cast<std::size_t>(mem[q] + 1) * dim,
                lpts_.begin() + static_cast<std::size_t>(q) * dim);
      lw_[q] = w ? w[mem[q]] : 1.0;
    }
    const double* lw = w ? lw_.data() : nullptr;
    if (s <= kDenseMax) {
      centers_dense(lpts_.data(), s, dim, lw, t, median, [&](int a, int b, const double* c) {
        parent_[mem[b]] = mem[a];
        vpts_.insert(vpts_.end(), c, c + dim);
        vcomp_.push_back(r);
      });
    } else {
      // A large component: the grid path on its own.
      centers_grid(lpts_.data(), s, dim, lw, t, median, [&](int a, int b, double) {
        parent_[mem[b]] = mem[a];
        const double* c = &centers_[static_cast<std::size_t>(a) * dim];
        vpts_.insert(vpts_.end(), c, c + dim);
        vcomp_.push_back(r);
      });
    }
  }
  // The check: no formed center within t of anything of another component.
  std::fill(cdirty_.begin(), cdirty_.end(), 0);
  const int nv = static_cast<int>(vcomp_.size());
  if (nv == n) return kRunsOk;
  auto near_other = [&](int i, int j) {
    return vcomp_[j] != vcomp_[i] &&
           within(&vpts_[static_cast<std::size_t>(i) * dim],
                  &vpts_[static_cast<std::size_t>(j) * dim], dim);
  };
  bool clash = false;
  auto unite = [&](int i, int j) {
    const int a = cfind(vcomp_[i]), b = cfind(vcomp_[j]);
    if (a != b) cparent_[std::max(a, b)] = std::min(a, b);
    cdirty_[a] = cdirty_[b] = 1;
    clash = true;
  };
  if (swept) {
    // Formed centers along the sweep axis; each against the points (sorted in sorder_)
    // and the later centers within the window.
    const int m = nv - n;
    corder_.resize(m);
    std::iota(corder_.begin(), corder_.end(), n);
    const int ax = sweep_axis_;
    std::sort(corder_.begin(), corder_.end(), [&](int a, int b) {
      return vpts_[static_cast<std::size_t>(a) * dim + ax] <
             vpts_[static_cast<std::size_t>(b) * dim + ax];
    });
    for (int r = 0; r < m; ++r) {
      const int i = corder_[r];
      const double xi = vpts_[static_cast<std::size_t>(i) * dim + ax];
      int q = static_cast<int>(std::lower_bound(sx_.begin(), sx_.begin() + n, xi - window) -
                               sx_.begin());
      for (; q < n && sx_[q] <= xi + window; ++q)
        if (near_other(i, sorder_[q])) unite(i, sorder_[q]);
      for (int u = r + 1; u < m; ++u) {
        const int j = corder_[u];
        if (!(vpts_[static_cast<std::size_t>(j) * dim + ax] - xi <= window)) break;
        if (near_other(i, j)) unite(i, j);
      }
    }
  } else {
    grid_fill(vpts_.data(), nv, dim, t);
    for (int i = n; i < nv; ++i)
      grid_visit_filled(&vpts_[static_cast<std::size_t>(i) * dim], [&](int j) {
        if (near_other(i, j)) unite(i, j);
      });
  }
  return clash ? kClash : kRunsOk;
}

template <class OnMerge>
void Clusterer::run(const double* points, int n, int dim, const double* weights, double t,
                    Linkage method, OnMerge&& merge) {
  if (n < 2) return;
  switch (method) {
    case Linkage::Median:
    case Linkage::Centroid: {
      const bool median = method == Linkage::Median;
      const double* w = median ? nullptr : weights;
      if (dim == 1) centers_1d(points, n, w, t, median, merge);
      else centers_grid(points, n, dim, w, t, median, merge);
      break;
    }
    default:
      dense(points, n, dim, weights, t, method, merge);
  }
}

// Single linkage cut: connected components of the graph of pairs within t (grid).
void Clusterer::single_cut(const double* points, int n, int dim, double t) {
  grid_fill(points, n, dim, t);
  for (int i = 0; i < n; ++i) {
    const double* p = points + static_cast<std::size_t>(i) * dim;
    grid_visit_filled(p, [&](int j) {
      if (j <= i) return;
      if (!(distance(p, points + static_cast<std::size_t>(j) * dim, dim) <= t)) return;
      const int a = find(i), b = find(j);
      if (a != b) parent_[std::max(a, b)] = std::min(a, b);
    });
  }
}

void Clusterer::reserve(int n, int dim) {
  reserved_n_ = std::max(reserved_n_, n);
  reserved_dim_ = std::max(reserved_dim_, dim);
  const std::size_t N = static_cast<std::size_t>(std::max(n, 1));
  const std::size_t D = static_cast<std::size_t>(std::max(dim, 1));
  for (auto* v : {&uid_, &rep_, &ulabels_, &nn_, &order_, &left_,
                  &right_, &slot_, &next_, &prev_, &parent_, &relabel_, &id_})
    v->reserve(N);
  for (auto* v : {&size_, &nnd_, &uweights_}) v->reserve(N);
  upoints_.reserve(N * D);
  centers_.reserve(N * D);
  alive_.reserve(N);
  for (auto* v : {&ver_, &stamp_, &nnver_}) v->reserve(N);
  heap_.reserve(4 * N + 16);
  // The component check grids up to 2N - 1 points and centers.
  cell_.reserve(6 * N);
  next_.reserve(2 * N);
  prev_.reserve(2 * N);
  std::size_t buckets = 16;
  while (buckets < 4 * N) buckets <<= 1;
  head_.reserve(std::max(buckets, 8 * N + 64));  // hashed, or 4 cells per point (2N points)
  gstart_.reserve(8 * N + 65);
  gcell_.reserve(2 * N);
  gitem_.reserve(2 * N);
  for (auto* v : {&cparent_, &members_, &cfill_, &vcomp_, &ocomp_}) v->reserve(2 * N + 1);
  cdirty_.reserve(N);
  opts_.reserve(2 * N * D);
  cstart_.reserve(N + 1);
  sorder_.reserve(2 * N);
  corder_.reserve(N);
  keyed_.reserve(N);
  sorted_.reserve(N);
  bucket_.reserve(N);
  bstart_.reserve(2 * N + 18);
  {
    std::size_t hb = 16;
    while (hb < 2 * N) hb <<= 1;
    htab_.reserve(hb);
  }
  uorder_.reserve(N);
  sx_.reserve(2 * N);
  vpts_.reserve(2 * N * D);
  lpts_.reserve(N * D);
  lw_.reserve(N);
  dist_.reserve(static_cast<std::size_t>(kDenseMax) * (kDenseMax - 1) / 2);
}

// keyed_ in (key, index) order. Keys spread over few multiples of t: a stable counting
// sort into buckets of t / 4 leaves the keys nearly sorted, and an insertion sort finishes
// the work with few moves (both keep equal keys in index order); std::sort otherwise.
void Clusterer::sort_keyed(double t) {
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

int Clusterer::cut(const double* points, int n, int dim, const double* weights, double threshold,
                   Linkage method, int* labels) {
  if (n < 0) throw std::invalid_argument("cut: negative number of points");
  if (dim < 1) throw std::invalid_argument("cut: dimension must be >= 1");
  if (!(threshold >= 0.0)) throw std::invalid_argument("cut: threshold must be >= 0");
  if (n == 0) return 0;
  if (n < 8) return cut_unique(points, n, dim, weights, threshold, method, labels, nullptr);
  // Exact duplicates merge first, at distance 0, in every method, into a cluster at the
  // same point (weights add up): cluster the distinct points, each represented by its
  // lowest index, in index order, so the tie rule is unchanged. GA children copy their
  // parents' actions, so match sets hold many duplicates. Groups come from a hash table
  // filled in index order, so group g is the g-th distinct point by lowest index.
  auto P = [&](int i) { return points + static_cast<std::size_t>(i) * dim; };
  unsigned buckets = 16;
  while (buckets < 2u * static_cast<unsigned>(n)) buckets <<= 1;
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
  const int nu = static_cast<int>(rep_.size());
  // The distinct points along the widest coordinate, for the sweep (only the component
  // path of median and centroid sweeps).
  const bool sweep = (method == Linkage::Median || method == Linkage::Centroid) && dim >= 2 &&
                     nu > kDirectDenseMax && nu <= kSweepMax;
  if (sweep) {
    const int ax = sweep_axis_ = widest_axis(points, n, dim);
    keyed_.resize(nu);
    for (int g = 0; g < nu; ++g) keyed_[g] = {P(rep_[g])[ax], g};
    sort_keyed(threshold);
    uorder_.resize(nu);
    for (int r = 0; r < nu; ++r) uorder_[r] = keyed_[r].i;
  }
  const int* order = sweep ? uorder_.data() : nullptr;
  if (nu == n) return cut_unique(points, n, dim, weights, threshold, method, labels, order);
  upoints_.resize(static_cast<std::size_t>(nu) * dim);
  uweights_.assign(nu, 0.0);
  for (int g = 0; g < nu; ++g)
    std::copy(P(rep_[g]), P(rep_[g]) + dim, upoints_.begin() + static_cast<std::size_t>(g) * dim);
  for (int i = 0; i < n; ++i) uweights_[uid_[i]] += weights ? weights[i] : 1.0;
  ulabels_.resize(nu);
  cut_unique(upoints_.data(), nu, dim, uweights_.data(), threshold, method, ulabels_.data(),
             order);
  // Labels by first appearance over the original points.
  relabel_.assign(nu, -1);
  int k = 0;
  for (int i = 0; i < n; ++i) {
    const int u = ulabels_[uid_[i]];
    if (relabel_[u] < 0) relabel_[u] = k++;
    labels[i] = relabel_[u];
  }
  return k;
}

int Clusterer::cut_unique(const double* points, int n, int dim, const double* weights,
                          double threshold, Linkage method, int* labels, const int* order) {
  parent_.resize(n);
  std::iota(parent_.begin(), parent_.end(), 0);
  if (method == Linkage::Single) {
    single_cut(points, n, dim, threshold);
  } else if ((method == Linkage::Median || method == Linkage::Centroid) && dim >= 2 &&
             n <= kDirectDenseMax) {
    // Small sets: the dense path on the whole set (no grid to build).
    const bool median = method == Linkage::Median;
    centers_dense(points, n, dim, median ? nullptr : weights, threshold, median,
                  [&](int a, int b, const double*) { parent_[b] = a; });
  } else if ((method == Linkage::Median || method == Linkage::Centroid) && dim >= 2 &&
             components_cut(points, n, dim, method == Linkage::Median ? nullptr : weights,
                            threshold, method == Linkage::Median, order)) {
    // Done component by component.
  } else {
    // Slots are union-find roots: the merged cluster keeps the lower slot.
    run(points, n, dim, weights, threshold, method, [&](int a, int b, double) { parent_[b] = a; });
  }
  relabel_.assign(n, -1);
  int k = 0;
  for (int i = 0; i < n; ++i) {
    const int r = find(i);
    if (relabel_[r] < 0) relabel_[r] = k++;
    labels[i] = relabel_[r];
  }
  return k;
}

void Clusterer::linkage(const double* points, int n, int dim, const double* weights,
                        Linkage method, double* Z) {
  if (n < 2) return;
  const bool weighted = weights && (method == Linkage::Centroid || method == Linkage::Average);
  id_.resize(n);
  std::iota(id_.begin(), id_.end(), 0);
  std::vector<double> count(n);
  for (int i = 0; i < n; ++i) count[i] = weighted ? weights[i] : 1.0;
  int row = 0;
  run(points, n, dim, weights, kInf, method, [&](int a, int b, double d) {
    double* z = Z + 4 * row;
    z[0] = std::min(id_[a], id_[b]);
    z[1] = std::max(id_[a], id_[b]);
    z[2] = d;
    z[3] = count[a] + count[b];
    count[a] += count[b];
    id_[a] = n + row;
    ++row;
  });
  if (method == Linkage::Median || method == Linkage::Centroid) return;
  // Reducible methods: stable sort by height and relabel, as SciPy does.
  std::vector<int> ord(n - 1);
  std::iota(ord.begin(), ord.end(), 0);
  std::stable_sort(ord.begin(), ord.end(),
                   [Z](int a, int b) { return Z[4 * a + 2] < Z[4 * b + 2]; });
  bool sorted = true;
  for (int k = 0; k < n - 1; ++k) sorted = sorted && ord[k] == k;
  if (sorted) return;
  std::vector<double> copy(Z, Z + 4 * static_cast<std::size_t>(n - 1));
  std::vector<int> leaf_of(2 * n - 1), uf(2 * n - 1);
  std::vector<double> cnt(2 * n - 1, 1.0);
  // Each old cluster id is represented by one of its leaves.
  for (int i = 0; i < n; ++i) leaf_of[i] = i;
  for (int k = 0; k < n - 1; ++k) leaf_of[n + k] = leaf_of[static_cast<int>(copy[4 * k])];
  std::iota(uf.begin(), uf.end(), 0);
  for (int i = 0; i < n; ++i) cnt[i] = weighted ? weights[i] : 1.0;
  auto root = [&](int x) {
    while (uf[x] != x) x = uf[x] = uf[uf[x]];
    return x;
  };
  for (int k = 0; k < n - 1; ++k) {
    const double* src = &copy[4 * static_cast<std::size_t>(ord[k])];
    const int x = root(leaf_of[static_cast<int>(src[0])]);
    const int y = root(leaf_of[static_cast<int>(src[1])]);
    double* z = Z + 4 * k;
    z[0] = std::min(x, y);
    z[1] = std::max(x, y);
    z[2] = src[2];
    cnt[n + k] = cnt[x] + cnt[y];
    z[3] = cnt[n + k];
    uf[x] = uf[y] = n + k;
  }
}

RowMatrix linkage(const Eigen::Ref<const RowMatrix>& points, Linkage method,
                  const double* weights) {
  const int n = static_cast<int>(points.rows());
  const int dim = static_cast<int>(points.cols());
  RowMatrix Z(n > 0 ? n - 1 : 0, 4);
  if (n < 2) return Z;
  RowMatrix P = points;  // contiguous copy
  Clusterer c;
  c.linkage(P.data(), n, dim, weights, method, Z.data());
  return Z;
}

RowMatrix linkage(const Eigen::Ref<const RowMatrix>& points, Linkage method) {
  return linkage(points, method, nullptr);
}

double adaptive_threshold(const double* points, const double* weights, int n, int dim,
                          double base, double k) {
  if (n < 2 || dim < 1) return base;
  double wsum = 0.0;
  for (int i = 0; i < n; ++i) wsum += weights ? weights[i] : 1.0;
  if (!(wsum > 0.0)) return base;
  // Weighted variance per coordinate (two passes, nothing allocated).
  double var = 0.0;
  for (int j = 0; j < dim; ++j) {
    double mean = 0.0;
    for (int i = 0; i < n; ++i) mean += (weights ? weights[i] : 1.0) * points[i * dim + j];
    mean /= wsum;
    double v = 0.0;
    for (int i = 0; i < n; ++i) {
      const double e = points[i * dim + j] - mean;
      v += (weights ? weights[i] : 1.0) * e * e;
    }
    var += v / wsum;
  }
  const double sigma = std::sqrt(var / dim);
  const double t = k * sigma * std::pow(wsum, -1.0 / (dim + 4));
  return std::min(4.0 * base, std::max(0.25 * base, t));
}

}  // namespace xcsrr
