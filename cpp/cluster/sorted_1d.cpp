// SPDX-License-Identifier: MIT
#include "cluster/sorted_1d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace xcsrr::cluster_detail {

namespace {

// Merges the cluster at position q into the one at p (the merged cluster keeps p; the
// lower slot is the reference end of the center's interpolation).
inline void absorb_into(int p, int q, bool median, Sorted1dWork& ws) {
  double* centers = ws.centers.data();
  double* size = ws.size.data();
  int* slot = ws.slot.data();
  // The fraction of the part that moves toward the other (the lower slot's is the
  // reference end): only the one needed is computed.
  if (slot[p] < slot[q]) {
    const double f = median ? 0.5 : size[q] / (size[p] + size[q]);
    merge_center(&centers[p], &centers[q], 1, f);
  } else {
    const double g = median ? 0.5 : size[p] / (size[p] + size[q]);
    double c = centers[q];
    merge_center(&c, &centers[p], 1, g);
    centers[p] = c;
    slot[p] = slot[q];
  }
  size[p] += size[q];
}

}  // namespace

void Sorted1dWork::reserve(std::size_t n) {
  for (auto* v : {&order, &slot, &left, &right, &stack, &pending}) v->reserve(n);
  byval.reserve(n);
  sorted.reserve(n);
  bstart.reserve(n + 1);
  bucket.reserve(n);
  group.reserve(n);
  centers.reserve(n);
  size.reserve(n);
  alive.reserve(n);
  ver.reserve(n);
  stamp.reserve(n);
  heap.reserve(n);
}

void centers_sorted_1d(const double* x, int n, const double* w, double t, bool median,
                       Sorted1dWork& ws, MergeFn merge) {
  auto& order = ws.order;
  auto& centers = ws.centers;
  auto& size = ws.size;
  auto& slot = ws.slot;
  auto& left = ws.left;
  auto& right = ws.right;
  auto& alive = ws.alive;
  auto& ver = ws.ver;
  auto& stamp = ws.stamp;
  order.resize(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [x](int a, int b) { return x[a] < x[b] || (x[a] == x[b] && a < b); });
  centers.resize(n);
  size.resize(n);
  slot.resize(n);
  left.resize(n);
  right.resize(n);
  alive.assign(n, 1);
  ver.assign(n, 0);
  stamp.assign(n, 0);
  for (int p = 0; p < n; ++p) {
    centers[p] = x[order[p]];
    size[p] = w ? w[order[p]] : 1.0;
    slot[p] = order[p];
    left[p] = p - 1;
    right[p] = p + 1 < n ? p + 1 : -1;
  }
  ws.heap.start(n);
  // Entry c is the left position of the pair, stamp its version then.
  auto push = [&](int p) {
    const int q = right[p];
    const double d = centers[q] - centers[p];
    if (!(d <= t)) return;
    stamp[p] = ver[p];
    ws.heap.push({d, std::min(slot[p], slot[q]), std::max(slot[p], slot[q]), p, ver[p]}, n, alive,
                 stamp);
  };
  for (int p = 0; p + 1 < n; ++p) push(p);
  while (!ws.heap.empty()) {
    const MergeEntry e = ws.heap.pop();
    const int p = e.c;
    if (!alive[p] || ver[p] != e.stamp) continue;
    const int q = right[p];
    merge(e.s1, e.s2, e.d, nullptr);
    absorb_into(p, q, median, ws);
    alive[q] = 0;
    const int r = right[q];
    right[p] = r;
    if (r >= 0) left[r] = p;
    ++ver[p];
    const int l = left[p];
    if (l >= 0) {
      ++ver[l];
      push(l);
    }
    if (r >= 0) push(p);
  }
}

bool cut_sorted_1d(const double* x, int n, const double* w, double t, bool median, Sorted1dWork& ws,
                   MergeFn merge) {
  // Distinct finite points only: then every point is its own group, numbered by its index.
  if (groups_sorted_1d(x, n, w, median, ws, ws.group) != n) return false;
  chain_sorted_1d(n, t, median, ws, merge);
  return true;
}

namespace {

// The chain of chain_sorted_1d; on_merge(a, b, s1, s2, d) before position b (the right
// cluster) is absorbed into position a (the left). A pair's key is its distance, then the
// lowest member indices of its two clusters, read only on a tie of distances (a
// cluster's slot does not change while it waits on the stack); the stacks are arrays
// of n with their heights.
template <class OnMerge>
void chain_core(int n, double t, bool median, Sorted1dWork& ws, OnMerge&& on_merge) {
  const double* centers = ws.centers.data();
  const int* slot = ws.slot.data();
  // Whether pair (a, b) comes before pair (c, e) on a tie of their distances.
  auto tie_less = [slot](int a, int b, int c, int e) {
    return key_less(0.0, std::min(slot[a], slot[b]), std::max(slot[a], slot[b]), 0.0,
                    std::min(slot[c], slot[e]), std::max(slot[c], slot[e]));
  };
  // stack: clusters whose adjacent pairs' keys decrease upward; pending: merged clusters
  // to re-insert (top first), then the points from `next` on.
  // top: the distance of the stack's top pair while the stack holds two or more (the
  // pair each push forms is the one just compared, or computed at the push).
  ws.stack.resize(n);
  ws.pending.resize(n);
  int* st = ws.stack.data();
  int* pend = ws.pending.data();
  int sh = 0, ph = 0, next = 0;
  double top = 0.0;
  for (;;) {
    // The candidate: the last merged cluster waiting, else the next point.
    const int c = ph > 0 ? pend[ph - 1] : next;
    if (ph == 0 && next == n) {
      // None left: the stack's top pair merges if it is within t, else nothing does.
      if (sh < 2 || !(top <= t)) break;
    } else if (sh >= 2) {
      const double right = centers[c] - centers[st[sh - 1]];
      if (!(top < right || (top == right && tie_less(st[sh - 2], st[sh - 1], st[sh - 1], c)))) {
        // The top pair is not a local minimum: c goes on the stack.
        ph > 0 ? --ph : ++next;
        top = right;
        st[sh++] = c;
        continue;
      }
      if (!(top <= t)) {
        // A local minimum beyond t: no pair of the stack below its top merges any more.
        st[0] = st[sh - 1];
        ph > 0 ? --ph : ++next;
        top = right;
        st[1] = c;
        sh = 2;
        continue;
      }
    } else {
      ph > 0 ? --ph : ++next;
      if (sh == 1) top = centers[c] - centers[st[0]];
      st[sh++] = c;
      continue;
    }
    // The top pair merges.
    const int p = st[sh - 2], q = st[sh - 1];
    on_merge(p, q, std::min(slot[p], slot[q]), std::max(slot[p], slot[q]), top);
    absorb_into(p, q, median, ws);
    sh -= 2;
    pend[ph++] = p;
    if (sh >= 2) top = centers[st[sh - 1]] - centers[st[sh - 2]];
  }
}

}  // namespace

void chain_sorted_1d(int n, double t, bool median, Sorted1dWork& ws, MergeFn merge) {
  chain_core(n, t, median, ws,
             [&](int, int, int s1, int s2, double d) { merge(s1, s2, d, nullptr); });
}

namespace {

// ws.byval in (value, index) order, from index order. Values spread over the range: a
// stable counting sort into about n buckets of equal width leaves them nearly sorted,
// and an insertion sort finishes (equal values stay in index order, so duplicates cost no
// moves); std::sort when a bucket holds too many (the moves would grow with its square).
void sort_by_value(Sorted1dWork& ws) {
  auto& v = ws.byval;
  const int n = static_cast<int>(v.size());
  constexpr int kBucketMax = 64;
  double lo = v.empty() ? 0.0 : v[0].first, hi = lo;
  for (const auto& e : v) {
    lo = std::min(lo, e.first);
    hi = std::max(hi, e.first);
  }
  // Buckets of width (hi - lo) / n: the key times its inverse (any bucket that grows with
  // the value gives the same order, the sorts being stable).
  const double h = (hi - lo) / n, inv = n / (hi - lo);
  if (n < 32 || !(h > 0.0 && h < std::numeric_limits<double>::infinity()) ||
      !(inv < std::numeric_limits<double>::infinity())) {
    std::sort(v.begin(), v.end());
    return;
  }
  auto& bstart = ws.bstart;  // bucket starts (n + 1), then fill positions
  auto& bucket = ws.bucket;
  bstart.assign(n + 1, 0);
  bucket.resize(n);
  for (int r = 0; r < n; ++r) {
    const int b = std::min(n - 1, static_cast<int>((v[r].first - lo) * inv));
    bucket[r] = b;
    ++bstart[b + 1];
  }
  for (int b = 0; b < n; ++b) {
    if (bstart[b + 1] > kBucketMax) {
      std::sort(v.begin(), v.end());
      return;
    }
    bstart[b + 1] += bstart[b];
  }
  auto& out = ws.sorted;
  out.resize(n);
  for (int r = 0; r < n; ++r) out[bstart[bucket[r]]++] = v[r];
  for (int r = 1; r < n; ++r) {
    const auto e = out[r];
    int q = r;
    while (q > 0 && e.first < out[q - 1].first) {
      out[q] = out[q - 1];
      --q;
    }
    out[q] = e;
  }
  v.swap(out);
}

// ws.byval: x's values with their indices, sorted by (value, index); false (nothing
// sorted) if a value is NaN or infinite.
bool sort_finite(const double* x, int n, Sorted1dWork& ws) {
  auto& byval = ws.byval;
  byval.resize(n);
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return false;
    byval[i] = {x[i], i};
  }
  sort_by_value(ws);
  return true;
}

}  // namespace

int groups_sorted_1d(const double* x, int n, const double* w, bool median, Sorted1dWork& ws,
                     std::vector<int>& group) {
  // Sorted by (value, index): equal values are adjacent, each run's lowest index first.
  if (!sort_finite(x, n, ws)) return -1;
  const auto& byval = ws.byval;
  // A group's slot is the rank of its lowest index among the groups' lowest indices (the
  // numbering of the duplicates path: groups by first appearance).
  auto& rank = ws.order;
  rank.assign(n, 0);
  for (int r = 0; r < n; ++r)
    if (r == 0 || byval[r].first != byval[r - 1].first) rank[byval[r].second] = 1;
  int nu = 0;
  for (int i = 0; i < n; ++i) rank[i] = rank[i] ? nu++ : -1;
  auto& centers = ws.centers;
  auto& size = ws.size;
  auto& slot = ws.slot;
  centers.resize(nu);
  size.resize(nu);
  slot.resize(nu);
  group.resize(n);
  int p = -1;
  for (int r = 0; r < n; ++r) {
    const int i = byval[r].second;
    if (r == 0 || byval[r].first != byval[r - 1].first) {
      ++p;
      centers[p] = byval[r].first;
      size[p] = 0.0;
      slot[p] = rank[i];
    }
    // Weights summed in index order, from 0 (as the duplicates path collapses them).
    size[p] += w ? w[i] : 1.0;
    group[i] = slot[p];
  }
  if (median) std::fill(size.begin(), size.end(), 1.0);
  return nu;
}

int cut_labels_1d(const double* x, int n, const double* w, double t, bool median, Sorted1dWork& ws,
                  int* labels) {
  if (!sort_finite(x, n, ws)) return -1;
  const auto& byval = ws.byval;
  // The distinct values in order, each with its lowest index as its slot (the first of
  // its run): the slots order the pairs' ties as the groups' ranks by first appearance
  // do, the same comparisons.
  auto& centers = ws.centers;
  auto& size = ws.size;
  auto& slot = ws.slot;
  centers.resize(n);
  size.resize(n);
  slot.resize(n);
  int m = 0;
  for (int r = 0; r < n; ++r) {
    const int i = byval[r].second;
    if (r == 0 || byval[r].first != byval[r - 1].first) {
      centers[m] = byval[r].first;
      size[m] = 0.0;
      slot[m] = i;
      ++m;
    }
    // Weights summed in index order, from 0 (as the duplicates path collapses them).
    size[m - 1] += w ? w[i] : 1.0;
  }
  if (median) std::fill(size.begin(), size.begin() + m, 1.0);
  // Clusters are runs of positions: a merge removes the boundary before its right part.
  auto& starts = ws.alive;
  starts.assign(m, 1);
  chain_core(m, t, median, ws, [&](int, int b, int, int, double) { starts[b] = 0; });
  // Each point's run, then labels by first appearance over the points.
  auto& run = ws.order;
  run.resize(n);
  int c = -1, p = -1;
  for (int r = 0; r < n; ++r) {
    if (r == 0 || byval[r].first != byval[r - 1].first) c += starts[++p];
    run[byval[r].second] = c;
  }
  auto& seen = ws.left;
  seen.assign(c + 1, -1);
  int k = 0;
  for (int i = 0; i < n; ++i) {
    int& g = seen[run[i]];
    if (g < 0) g = k++;
    labels[i] = g;
  }
  return k;
}

}  // namespace xcsrr::cluster_detail
