// SPDX-License-Identifier: MIT
#include "cluster/components.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "cluster/kernels.hpp"
#include "cluster/sweep.hpp"

namespace xcsrr::cluster_detail {

namespace {

// A component of more than kDenseMax points and 3/4 of the set: the whole set goes to the
// grid path (the split would save little and the check would add to it).
inline bool too_large(int size, int n) { return size > kDenseMax && 4 * size > 3 * n; }
// Rounds of regrouping after a clash before the whole set goes to the grid path.
constexpr int kRegroupRounds = 4;
enum RunStatus { kRunsOk = 0, kClash = 1, kGroupTooLarge = 2 };

// Padding after the points in sweep order: the screen of two candidates reads one past the
// window's end, the single-precision screen of four three past it.
constexpr int kSweepPad = 2;
constexpr int kSweepPadF = 4;

// The points in sweep order (sp: rows of dim, or for dim 2 and 3 one array of n + kSweepPad
// per coordinate, sp[k * (n + kSweepPad) + r], the padding +inf), with their coordinate on
// the sweep axis (sx).
// Returns the largest magnitude of a coordinate. For dim 2 and 3 also the coordinates in
// single precision, by coordinate (spf[k * (n + kSweepPadF) + r], the padding +inf), and
// sx padded with +inf to n + kSweepPadF.
double sweep_order(const double* points, int n, int dim, const int* order, int axis,
                   ComponentsWork& ws) {
  ws.sorder.assign(order, order + n);
  const bool by_coordinate = dim == 2 || dim == 3;
  ws.sx.assign(static_cast<std::size_t>(n) + kSweepPadF, kInf);
  const std::size_t ns = static_cast<std::size_t>(n) + kSweepPad;
  const std::size_t nf = static_cast<std::size_t>(n) + kSweepPadF;
  ws.sp.resize(by_coordinate ? ns * dim : static_cast<std::size_t>(n) * dim);
  ws.spf.resize(by_coordinate ? nf * dim : 0);
  for (int k = 0; by_coordinate && k < dim; ++k) {
    std::fill_n(ws.sp.begin() + static_cast<std::size_t>(k) * ns + n, kSweepPad, kInf);
    std::fill_n(ws.spf.begin() + static_cast<std::size_t>(k) * nf + n, kSweepPadF,
                std::numeric_limits<float>::infinity());
  }
  double big = 0.0;
  for (int r = 0; r < n; ++r) {
    const double* p = points + static_cast<std::size_t>(ws.sorder[r]) * dim;
    if (by_coordinate) {
      for (int k = 0; k < dim; ++k) {
        ws.sp[static_cast<std::size_t>(k) * ns + r] = p[k];
        ws.spf[static_cast<std::size_t>(k) * nf + r] = static_cast<float>(p[k]);
        big = std::max(big, std::fabs(p[k]));
      }
    } else {
      std::copy(p, p + dim, ws.sp.begin() + static_cast<std::size_t>(r) * dim);
    }
    ws.sx[r] = p[axis];
  }
  return big;
}

// The bound of the single-precision screen: every pair whose squared distance in double
// precision is not above within.hi has a squared distance in single precision not above
// it. big is the largest magnitude of a coordinate: each coordinate rounded to single
// precision moves by at most 2^-24 big (and 1e-30 where it is flushed to zero), their
// difference by 2^-23 big plus its own rounding of 2^-24 of itself, so the difference
// vector's norm by 3.5 * 2^-24 big plus 2^-24 of the norm, and the sum of the three
// squares rounds by 3 * 2^-24 of itself: the bound's margins cover each with room. 0 when
// the screen would not serve: thresholds far from 1, coordinates near single precision's
// range, or a rounding that is not small against t (the double screen runs then).
float single_screen_bound(const Within& within, double big) {
  const double t = within.t;
  if (!(within.lo > 0.0 && t >= 1e-15 && t <= 1e15 && big <= 1e30)) return 0.0F;
  const double slack = 8.0 * big * 0x1p-24 + 1e-30;
  if (!(slack <= 0.01 * t)) return 0.0F;
  const double b = std::sqrt(within.hi) * (1.0 + 1e-6) + slack;
  return static_cast<float>(b * b * (1.0 + 1e-5));
}

// The lower bound of the same screen, where single_screen_bound serves (big as there): a
// pair whose squared distance in single precision is not above it lies within t for sure.
// Its single-precision distance F and its exact distance D differ by at most the rounding
// that single_screen_bound covers (D <= (1 + 2e-7) F + 3.5 * 2^-24 big + the flush to
// zero), so F <= a = t (1 - 1e-6) - slack gives D <= t (1 - 8e-7), and the squared
// distance in double, D^2 to a few ulps, is below within.lo (t^2 (1 - 1e-12)): Within
// accepts the pair. The factor 1 - 1e-5 covers the conversion of a^2 to single precision.
float single_sure_bound(const Within& within, double big) {
  const double slack = 8.0 * big * 0x1p-24 + 1e-30;
  const double a = within.t * (1.0 - 1e-6) - slack;
  return static_cast<float>(a * a * (1.0 - 1e-5));
}

// Calls pair(r, q) for the pairs r < q of the sweep (rows of sp, in sweep order, their
// axis coordinates in sx) within the window along the axis and within t, until stop().
// The squared distance is decided as Within decides it.
template <class Pair, class Stop>
void sweep_pairs(const double* sx, const double* sp, int n, int dim, double window,
                 const Within& within, Pair&& pair, Stop&& stop) {
  for (int r = 0; r < n && !stop(); ++r) {
    const double* a = sp + static_cast<std::size_t>(r) * dim;
    for (int q = r + 1; q < n && sx[q] - sx[r] <= window; ++q) {
      const double s = squared_distance(a, sp + static_cast<std::size_t>(q) * dim, dim);
      if (s > within.hi) continue;
      if (s <= within.lo || std::sqrt(s) <= within.t) pair(r, q);
    }
  }
}

// The same for D = 2 or 3 coordinates stored by coordinate (c[k * (n + kSweepPad) + r]):
// the window of each r (the q > r with sx[q] - sx[r] <= window, a run that only moves
// forwards as r grows) found once, the squared distances screened two at a time where SSE2
// serves (the same operations in the same order as squared_distance, lane by lane; a lane
// past the window's end masked off), the candidates not above within.hi gathered without a
// branch each, and each decided, in order, as Within decides it.
template <int D, class Pair, class Stop>
void sweep_pairs_by_coordinate(const double* sx, const double* c, int n, double window,
                               const Within& within, int* buf, Pair&& pair, Stop&& stop) {
  static_assert(D == 2 || D == 3, "two or three coordinates");
  const std::size_t ns = static_cast<std::size_t>(n) + kSweepPad;
  const double* c0 = c;
  const double* c1 = c + ns;
  const double* c2 = D == 3 ? c + 2 * ns : c;
  auto squared = [&](int r, int q) {
    if (D == 3) {
      const double e0 = c0[r] - c0[q], e1 = c1[r] - c1[q], e2 = c2[r] - c2[q];
      return (e0 * e0 + e1 * e1) + e2 * e2;
    }
    const double e0 = c0[r] - c0[q], e1 = c1[r] - c1[q];
    return e0 * e0 + e1 * e1;
  };
  int end = 0;
  for (int r = 0; r < n && !stop(); ++r) {
    if (end <= r) end = r + 1;
    while (end < n && sx[end] - sx[r] <= window) ++end;
    int m = 0;  // candidates of r in buf
    int q = r + 1;
#ifdef __SSE2__
    const __m128d hi = _mm_set1_pd(within.hi);
    const __m128d v0 = _mm_set1_pd(c0[r]), v1 = _mm_set1_pd(c1[r]), v2 = _mm_set1_pd(c2[r]);
    for (; q < end; q += 2) {
      const __m128d s = squared_distance_pair(v0, v1, v2, c0, c1, c2, q, D == 3);
      // Not above hi (a NaN included: the decision below refuses it as Within does).
      const int bits = _mm_movemask_pd(_mm_cmpngt_pd(s, hi)) & (1 | (q + 1 < end) << 1);
      buf[m] = q;
      m += bits & 1;
      buf[m] = q + 1;
      m += bits >> 1;
    }
#endif
    for (; q < end; ++q) {
      buf[m] = q;
      m += !(squared(r, q) > within.hi);
    }
    for (int u = 0; u < m; ++u) {
      const int qq = buf[u];
      const double s = squared(r, qq);
      if (s > within.hi) continue;
      if (s <= within.lo || std::sqrt(s) <= within.t) pair(r, qq);
    }
  }
}

#ifdef __SSE2__
// For each mask of four lanes: the offsets of its set lanes in order, and their number.
struct PassedLanes {
  __m128i offsets[16];
  int count[16];
  PassedLanes() : offsets(), count() {
    for (int bits = 0; bits < 16; ++bits) {
      alignas(16) int o[4] = {0, 0, 0, 0};
      for (int lane = 0; lane < 4; ++lane)
        if (bits >> lane & 1) o[count[bits]++] = lane;
      offsets[bits] = _mm_load_si128(reinterpret_cast<const __m128i*>(o));
    }
  }
};
const PassedLanes kPassedLanes;

// The sweep of sweep_pairs_by_coordinate with the screen in single precision, four
// candidates at a time (f: the coordinates as sweep_order gives them in spf; bound from
// single_screen_bound): each r's candidates run in blocks of four from r + 1 until a
// block holds the first point beyond the window (sx, the double coordinates, padded with
// +inf), each candidate whose single-precision squared distance is not above the bound
// gathered, then each decided in order as Within decides it. Every pair the double
// screen passes within the window passes this one; the candidates past the window that it
// passes lie farther than the window along the axis, so the decision refuses them: the
// same pairs in the same order. Where every candidate of r is also not above sure
// (single_sure_bound), each is a pair without the decision (most sets: clumps well within
// t).
template <int D, class Pair, class Run, class Stop>
void sweep_pairs_single(const double* sx, const double* c, const float* f, int n, double window,
                        float bound, float sure, const Within& within, int* buf, Pair&& pair,
                        Run&& run, Stop&& stop) {
  static_assert(D == 2 || D == 3, "two or three coordinates");
  const std::size_t ns = static_cast<std::size_t>(n) + kSweepPad;
  const std::size_t nf = static_cast<std::size_t>(n) + kSweepPadF;
  const double* c0 = c;
  const double* c1 = c + ns;
  const double* c2 = D == 3 ? c + 2 * ns : c;
  const float* f0 = f;
  const float* f1 = f + nf;
  const float* f2 = D == 3 ? f + 2 * nf : f;
  const __m128 hi = _mm_set1_ps(bound), lo = _mm_set1_ps(sure);
  for (int r = 0; r < n && !stop(); ++r) {
    const __m128 v0 = _mm_set1_ps(f0[r]), v1 = _mm_set1_ps(f1[r]), v2 = _mm_set1_ps(f2[r]);
    const double reach = sx[r];
    int m = 0;       // candidates of r in buf
    int unsure = 0;  // lanes of the candidates above sure
    for (int q = r + 1;; q += 4) {
      const __m128 e0 = _mm_sub_ps(v0, _mm_loadu_ps(f0 + q));
      const __m128 e1 = _mm_sub_ps(v1, _mm_loadu_ps(f1 + q));
      __m128 s = _mm_add_ps(_mm_mul_ps(e0, e0), _mm_mul_ps(e1, e1));
      if (D == 3) {
        const __m128 e2 = _mm_sub_ps(v2, _mm_loadu_ps(f2 + q));
        s = _mm_add_ps(s, _mm_mul_ps(e2, e2));
      }
      // The padding's +inf is above the bound. The lanes that pass, compacted: their
      // offsets from the table, plus q, stored four at a time (buf has room past m + 3).
      const int bits = _mm_movemask_ps(_mm_cmple_ps(s, hi));
      unsure |= bits & ~_mm_movemask_ps(_mm_cmple_ps(s, lo));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(buf + m),
                       _mm_add_epi32(_mm_set1_epi32(q), kPassedLanes.offsets[bits]));
      m += kPassedLanes.count[bits];
      if (!(sx[q + 3] - reach <= window)) break;
    }
    if (!unsure) {
      run(r, buf, m);  // pair(r, buf[u]) for each u
      continue;
    }
    for (int u = 0; u < m; ++u) {
      const int qq = buf[u];
      double s;
      if (D == 3) {
        const double e0 = c0[r] - c0[qq], e1 = c1[r] - c1[qq], e2 = c2[r] - c2[qq];
        s = (e0 * e0 + e1 * e1) + e2 * e2;
      } else {
        const double e0 = c0[r] - c0[qq], e1 = c1[r] - c1[qq];
        s = e0 * e0 + e1 * e1;
      }
      if (s > within.hi) continue;
      if (s <= within.lo || std::sqrt(s) <= within.t) pair(r, qq);
    }
  }
}
#endif

// The sweep's pairs on the points in sweep order (ws.sx, ws.sp, ws.spf from sweep_order,
// big its largest magnitude): the single-precision screen where its bound serves, else
// the double one, and the general loop beyond 3 dimensions.
template <class Pair, class Run, class Stop>
void sweep_pairs_of(int n, int dim, double window, const Within& within, double big,
                    ComponentsWork& ws, Pair&& pair, Run&& run, Stop&& stop) {
  const double *sx = ws.sx.data(), *sp = ws.sp.data();
  int* buf = ws.sbuf.data();
#ifdef __SSE2__
  const float bound = dim == 2 || dim == 3 ? single_screen_bound(within, big) : 0.0F;
  const float sure = bound > 0.0F ? single_sure_bound(within, big) : 0.0F;
  if (bound > 0.0F && dim == 2)
    return sweep_pairs_single<2>(sx, sp, ws.spf.data(), n, window, bound, sure, within, buf, pair,
                                 run, stop);
  if (bound > 0.0F && dim == 3)
    return sweep_pairs_single<3>(sx, sp, ws.spf.data(), n, window, bound, sure, within, buf, pair,
                                 run, stop);
#else
  (void)big;
  (void)run;
#endif
  if (dim == 2)
    sweep_pairs_by_coordinate<2>(sx, sp, n, window, within, buf, pair, stop);
  else if (dim == 3)
    sweep_pairs_by_coordinate<3>(sx, sp, n, window, within, buf, pair, stop);
  else
    sweep_pairs(sx, sp, n, dim, window, within, pair, stop);
}

// Members of each group (named by its root) in index order, by counting sort, into
// cstart/members; vcomp[i] = group of point i. Returns false when a group is too large.
bool group_members(int n, ComponentsWork& ws) {
  auto& cstart = ws.cstart;
  ws.vcomp.resize(n);
  cstart.assign(n + 1, 0);
  // The groups' unions put the higher root under the lower.
  ws.groups.roots_of_ordered(ws.vcomp.data());
  for (int i = 0; i < n; ++i) ++cstart[ws.vcomp[i] + 1];
  for (int i = 0; i < n; ++i) cstart[i + 1] += cstart[i];
  ws.members.resize(n);
  ws.cfill.assign(cstart.begin(), cstart.end() - 1);
  for (int i = 0; i < n; ++i) ws.members[ws.cfill[ws.vcomp[i]]++] = i;
  for (int r = 0; r < n; ++r)
    if (too_large(cstart[r + 1] - cstart[r], n)) return false;
  return true;
}

// Whether every pair of the s points mem[] lies within t, with a margin that no
// rounding of the centers of their merges can cross: the centers of median and centroid
// merges are convex combinations of the points (to rounding, and clamped into the box of
// their parts), two points of the convex hull are never farther apart than the farthest
// pair of points, so every merge down to one cluster is within t. The margin (relative
// 1e-9 on the squared distance) exceeds the rounding of up to s merges while s times the
// largest coordinate stays below 1e5 t; beyond that the group is run. lo, hi: the box of
// the points. The largest magnitude of a coordinate is read from the box (it lies at a
// side of it). Where the box's diagonal passes the test, every pair does: each pair's
// computed squared distance is at most the diagonal's (|fl(a - b)| <= fl(hi - lo) per
// coordinate, and the squares and their sums in the same order are monotone in them), so
// the answer is the pairs' own without their loop.
bool within_diameter(const double* points, const int* mem, int s, int dim, double t,
                     const double* lo, const double* hi) {
  double big = 0.0;
  for (int k = 0; k < dim; ++k) big = std::max(big, std::max(std::fabs(lo[k]), std::fabs(hi[k])));
  if (!(static_cast<double>(s) * big <= 1e5 * t)) return false;
  const double lim = t * t * (1.0 - 1e-9);
  if (!(lim >= std::numeric_limits<double>::min() && lim < kInf)) return false;
  if (squared_distance(hi, lo, dim) <= lim) return true;
  for (int a = 0; a < s; ++a) {
    const double* pa = points + static_cast<std::size_t>(mem[a]) * dim;
    for (int b = a + 1; b < s; ++b)
      if (!(squared_distance(pa, points + static_cast<std::size_t>(mem[b]) * dim, dim) <= lim))
        return false;
  }
  return true;
}

// Runs group r (s = its size >= 2 members mem[]) on its own into parent, appending each
// center formed to vpts/vcomp.
void run_group(const double* points, int dim, const double* w, double t, bool median, int r,
               const int* mem, int s, ComponentsWork& ws, ComponentPaths paths, UnionFind& parent) {
  auto& vpts = ws.vpts;
  auto& vcomp = ws.vcomp;
  auto record = [&](int a, int b, double, const double* c) {
    parent.link(mem[b], mem[a]);
    vpts.insert(vpts.end(), c, c + dim);
    vcomp.push_back(r);
  };
  ws.formed[r] = 1;
  if (s == 2) {
    // A pair within t: one merge into its (weighted) mean, as the dense path does it.
    ws.lpts.assign(points + static_cast<std::size_t>(mem[0]) * dim,
                   points + static_cast<std::size_t>(mem[0] + 1) * dim);
    const double wa = w ? w[mem[0]] : 1.0, wb = w ? w[mem[1]] : 1.0;
    merge_center(ws.lpts.data(), points + static_cast<std::size_t>(mem[1]) * dim, dim,
                 median ? 0.5 : wb / (wa + wb));
    parent.link(mem[1], mem[0]);
    vpts.insert(vpts.end(), ws.lpts.begin(), ws.lpts.end());
    vcomp.push_back(r);
    return;
  }
  ws.lpts.resize(static_cast<std::size_t>(s) * dim);
  ws.lw.resize(s);
  for (int q = 0; q < s; ++q) {
    std::copy(points + static_cast<std::size_t>(mem[q]) * dim,
              points + static_cast<std::size_t>(mem[q] + 1) * dim,
              ws.lpts.begin() + static_cast<std::size_t>(q) * dim);
    ws.lw[q] = w ? w[mem[q]] : 1.0;
  }
  const double* lw = w ? ws.lw.data() : nullptr;
  if (s <= kDenseMax) {
    dense_centers(ws.lpts.data(), s, dim, lw, t, median, paths.dense, record);
  } else {
    // A large component: the grid path on its own.
    generic_linkage_grid(ws.lpts.data(), s, dim, lw, t, median, paths.generic, paths.grid, record);
  }
}

// Every dirty group: its box, and its merges into parent. A group whose points all lie
// within t of each other (within_diameter) is one cluster; its centers are formed only
// when the check needs them (formed[r] = 0 until then). vpts/vcomp get the points, then
// the centers kept from the previous round (rerun), then every center formed.
void run_groups(const double* points, int n, int dim, const double* w, double t, bool median,
                bool rerun, ComponentsWork& ws, ComponentPaths paths, UnionFind& parent) {
  auto& vcomp = ws.vcomp;
  const auto& cstart = ws.cstart;
  const auto& cdirty = ws.cdirty;
  ws.vpts.assign(points, points + static_cast<std::size_t>(n) * dim);
  if (rerun) {
    for (int i = 0; i < n; ++i)
      if (cdirty[vcomp[i]]) parent.link(i, i);
    for (std::size_t c = 0; c < ws.ocomp.size(); ++c) {
      const int r = ws.groups.find(ws.ocomp[c]);
      if (cdirty[r]) continue;
      ws.vpts.insert(ws.vpts.end(), ws.opts.begin() + c * dim, ws.opts.begin() + (c + 1) * dim);
      vcomp.push_back(r);
    }
  }
  for (int r = 0; r < n; ++r) {
    const int s = cstart[r + 1] - cstart[r];
    if (s < 1 || !cdirty[r]) continue;
    const int* mem = &ws.members[cstart[r]];
    double* lo = &ws.blo[static_cast<std::size_t>(r) * dim];
    double* hi = &ws.bhi[static_cast<std::size_t>(r) * dim];
    std::copy(points + static_cast<std::size_t>(mem[0]) * dim,
              points + static_cast<std::size_t>(mem[0] + 1) * dim, lo);
    std::copy(lo, lo + dim, hi);
    for (int q = 1; q < s; ++q)
      for (int k = 0; k < dim; ++k) {
        const double v = points[static_cast<std::size_t>(mem[q]) * dim + k];
        lo[k] = std::min(lo[k], v);
        hi[k] = std::max(hi[k], v);
      }
    if (s == 1) {
      ws.formed[r] = 1;
    } else if (within_diameter(points, mem, s, dim, t, lo, hi)) {
      for (int q = 1; q < s; ++q) parent.link(mem[q], mem[0]);
      ws.formed[r] = 0;
    } else {
      run_group(points, dim, w, t, median, r, mem, s, ws, paths, parent);
    }
  }
}

// Appends to cand the pairs (gorder[x], gorder[y]), x < y, of the g groups whose boxes
// come within t: the boxes gathered in gorder's order, by coordinate (L[k * g + y],
// H[k * g + y]), S[y] whether group gorder[y] is a single point. D is the dimension (0: dim
// at run time). Two points: no center. Boxes apart by more than the window along a
// coordinate, or farther apart than t (with a margin far above the rounding of gap2 and of
// any distance between their points and centers), cannot clash. Every coordinate is tested
// (no early exit): the same decision, fewer branches.
template <int D>
void box_pairs(const double* L, const double* H, const std::uint8_t* S, const int* gorder, int g,
               int dim, int axis, double t, double window, std::vector<int>& cand) {
  if (D != 0) dim = D;
  const double far = t * t * (1.0 + 1e-9);
  const double* Lx = L + static_cast<std::size_t>(axis) * g;
  const double* Hx = H + static_cast<std::size_t>(axis) * g;
  for (int x = 0; x < g; ++x) {
    const int single_a = S[x];
    const double reach = Hx[x] + window;
    for (int y = x + 1; y < g; ++y) {
      if (!(Lx[y] <= reach)) break;
      bool ok = !(single_a & S[y]);
      double gap2 = 0.0;  // the squared distance between the two boxes
      for (int k = 0; k < dim; ++k) {
        const double* Lk = L + static_cast<std::size_t>(k) * g;
        const double* Hk = H + static_cast<std::size_t>(k) * g;
        const double la = Lk[x], ha = Hk[x], lb = Lk[y], hb = Hk[y];
        ok &= (lb <= ha + window) & (la <= hb + window);
        const double gap = std::max(lb - ha, la - hb);
        gap2 += gap > 0.0 ? gap * gap : 0.0;
      }
      if (ok & !(gap2 > far)) {
        cand.push_back(gorder[x]);
        cand.push_back(gorder[y]);
      }
    }
  }
}

// The pairs of groups whose boxes come within t (flattened into ws.cand), by a sweep of
// the groups along the axis by the low side of their boxes. swept: the points' sweep order
// (ws.sorder) is along this axis, so the groups come in the order of their first members
// in it (a group's low side is its first member's coordinate); else they are sorted. Among
// groups of equal low sides the order may differ between the two, the pairs do not: every
// test in box_pairs is symmetric in the two groups.
void candidate_pairs(int n, int dim, double t, double window, int axis, bool swept,
                     ComponentsWork& ws) {
  const auto& cstart = ws.cstart;
  auto& gorder = ws.gorder;
  const auto& blo = ws.blo;
  const auto& bhi = ws.bhi;
  auto lo = [&](int r, int k) { return blo[static_cast<std::size_t>(r) * dim + k]; };
  if (swept) {
    // Each group at its first member in sweep order, without a branch per point.
    auto& seen = ws.gseen;
    seen.assign(n, 0);
    gorder.resize(n);
    int g = 0;
    for (int r = 0; r < n; ++r) {
      const int c = ws.vcomp[ws.sorder[r]];
      gorder[g] = c;
      g += 1 - seen[c];
      seen[c] = 1;
    }
    gorder.resize(g);
  } else {
    gorder.clear();
    for (int r = 0; r < n; ++r)
      if (cstart[r + 1] > cstart[r]) gorder.push_back(r);
    std::sort(gorder.begin(), gorder.end(), [&](int a, int b) {
      return lo(a, axis) < lo(b, axis) || (lo(a, axis) == lo(b, axis) && a < b);
    });
  }
  // The boxes in gorder's order, by coordinate: contiguous loads in the loop over pairs.
  const int g = static_cast<int>(gorder.size());
  ws.glo.resize(static_cast<std::size_t>(g) * dim);
  ws.ghi.resize(static_cast<std::size_t>(g) * dim);
  ws.gsingle.resize(g);
  for (int y = 0; y < g; ++y) {
    const int r = gorder[y];
    for (int k = 0; k < dim; ++k) {
      ws.glo[static_cast<std::size_t>(k) * g + y] = blo[static_cast<std::size_t>(r) * dim + k];
      ws.ghi[static_cast<std::size_t>(k) * g + y] = bhi[static_cast<std::size_t>(r) * dim + k];
    }
    ws.gsingle[y] = cstart[r + 1] - cstart[r] < 2;
  }
  ws.cand.clear();
  const double *L = ws.glo.data(), *H = ws.ghi.data();
  const std::uint8_t* S = ws.gsingle.data();
  if (dim == 3)
    box_pairs<3>(L, H, S, gorder.data(), g, dim, axis, t, window, ws.cand);
  else if (dim == 2)
    box_pairs<2>(L, H, S, gorder.data(), g, dim, axis, t, window, ws.cand);
  else
    box_pairs<0>(L, H, S, gorder.data(), g, dim, axis, t, window, ws.cand);
}

// The check: no formed center (vpts rows n..) within t of a point or center of another
// group. Centers lie in their group's box (every merged center is clamped into the box of
// its parts), so only pairs of groups whose boxes come within t (per coordinate, with the
// sweep's window) can clash; their centers are formed if they were not, and compared.
// Unites every clashing pair of groups and marks them dirty (cdirty cleared first).
// Returns whether any clashed.
bool check_groups(const double* points, int n, int dim, const double* w, double t, bool median,
                  double window, int axis, bool swept, ComponentsWork& ws, ComponentPaths paths,
                  UnionFind& parent) {
  const auto& cstart = ws.cstart;
  auto& cdirty = ws.cdirty;
  std::fill(cdirty.begin(), cdirty.end(), 0);
  candidate_pairs(n, dim, t, window, axis, swept, ws);
  const auto& cand = ws.cand;
  if (cand.empty()) return false;
  // The centers of the groups in a candidate pair, formed where they were not.
  for (const int r : cand)
    if (!ws.formed[r])
      run_group(points, dim, w, t, median, r, &ws.members[cstart[r]], cstart[r + 1] - cstart[r], ws,
                paths, parent);
  // Centers by group (counting sort over the rows n.. of vpts).
  const int nv = static_cast<int>(ws.vcomp.size());
  auto& ccount = ws.ccount;
  auto& crow = ws.crow;
  ccount.assign(n + 1, 0);
  for (int i = n; i < nv; ++i) ++ccount[ws.vcomp[i] + 1];
  for (int r = 0; r < n; ++r) ccount[r + 1] += ccount[r];
  crow.resize(nv - n);
  ws.cfill.assign(ccount.begin(), ccount.end() - 1);
  for (int i = n; i < nv; ++i) crow[ws.cfill[ws.vcomp[i]]++] = i;
  const Within within(t);
  const auto& vpts = ws.vpts;
  auto row = [&](int i) { return &vpts[static_cast<std::size_t>(i) * dim]; };
  // Whether a center of group a comes within t of a point or center of group b.
  auto reaches = [&](int a, int b) {
    for (int u = ccount[a]; u < ccount[a + 1]; ++u) {
      const double* c = row(crow[u]);
      for (int q = cstart[b]; q < cstart[b + 1]; ++q)
        if (within(c, row(ws.members[q]), dim)) return true;
      for (int v = ccount[b]; v < ccount[b + 1]; ++v)
        if (within(c, row(crow[v]), dim)) return true;
    }
    return false;
  };
  bool clash = false;
  for (std::size_t p = 0; p < cand.size(); p += 2) {
    const int a = cand[p], b = cand[p + 1];
    if (reaches(a, b) || reaches(b, a)) {
      const int ra = ws.groups.find(a), rb = ws.groups.find(b);
      ws.groups.join_roots(ra, rb);
      cdirty[ra] = cdirty[rb] = 1;
      clash = true;
    }
  }
  return clash;
}

// One round: runs every dirty group of ws.groups on its own, then checks that no formed
// center comes within t of another group. Returns kRunsOk, kGroupTooLarge (nothing run),
// or kClash after uniting every clashing pair of groups.
RunStatus runs_independent(const double* points, int n, int dim, const double* w, double t,
                           bool median, double window, int axis, bool swept, bool rerun,
                           ComponentsWork& ws, ComponentPaths paths, UnionFind& parent) {
  // On a rerun, the centers of the groups that did not change are kept.
  if (rerun) {
    ws.opts.assign(ws.vpts.begin() + static_cast<std::size_t>(n) * dim, ws.vpts.end());
    ws.ocomp.assign(ws.vcomp.begin() + n, ws.vcomp.end());
  }
  if (!group_members(n, ws)) return kGroupTooLarge;
  run_groups(points, n, dim, w, t, median, rerun, ws, paths, parent);
  return check_groups(points, n, dim, w, t, median, window, axis, swept, ws, paths, parent)
             ? kClash
             : kRunsOk;
}

}  // namespace

void ComponentsWork::reserve(std::size_t n, std::size_t dim) {
  groups.reserve(2 * n + 1);
  for (auto* v : {&members, &cfill, &vcomp, &ocomp}) v->reserve(2 * n + 1);
  cdirty.reserve(n);
  opts.reserve(2 * n * dim);
  cstart.reserve(n + 1);
  sorder.reserve(2 * n);
  sx.reserve(2 * n + kSweepPadF);
  sp.reserve((n + kSweepPad) * dim);
  spf.reserve((n + kSweepPadF) * dim);
  sbuf.reserve(n + kSweepPadF);
  vpts.reserve(2 * n * dim);
  lpts.reserve(n * dim);
  lw.reserve(n);
  blo.reserve(n * dim);
  bhi.reserve(n * dim);
  formed.reserve(n);
  gseen.reserve(n);
  gorder.reserve(n);
  glo.reserve(n * dim);
  ghi.reserve(n * dim);
  gsingle.reserve(n);
  cand.reserve(2 * n);
  ccount.reserve(n + 1);
  crow.reserve(n);
}

// A point r's sure pairs with q[0..m) ascending (the screen's most common case), for a sweep
// whose points come in order: the points of the sweep order from at most r to run_hi are
// known to lie in one set, so the pairs of r with q in them join nothing and are passed
// over (a point's candidates are mostly the points right after it, which the last points'
// pairs have joined); pair(r, q) for the others. The sets and their sizes are those of
// every union taken.
template <class Pair>
void pair_run(int r, const int* q, int m, int& run_hi, Pair&& pair) {
  int u = 0;
  if (r <= run_hi)
    while (u < m && q[u] <= run_hi) ++u;
  else
    run_hi = r;  // a run of r alone
  for (; u < m; ++u) {
    pair(r, q[u]);
    if (q[u] == run_hi + 1) run_hi = q[u];  // r's set holds the run, and now q[u]
  }
}

bool components_cut(const double* points, int n, int dim, const double* w, double t, bool median,
                    const int* order, int axis, ComponentsWork& ws, ComponentPaths paths,
                    UnionFind& parent) {
  // Components: union-find over pairs within t.
  UnionFind& groups = ws.groups;
  groups.reset(n);
  ws.cfill.assign(n, 1);  // component sizes, by root
  int largest = 1;
  bool giant = false;  // one component holds most of the set: stop looking
  const Within within(t);
  // Unites the sets of roots a and b (under the lower one); returns the root.
  auto unite = [&](int a, int b) {
    if (a == b) return a;
    const int lo = std::min(a, b), hi = std::max(a, b);
    groups.link(hi, lo);
    ws.cfill[lo] += ws.cfill[hi];
    largest = std::max(largest, ws.cfill[lo]);
    giant = too_large(largest, n);
    return lo;
  };
  auto link = [&](int i, int j) { unite(groups.find(i), groups.find(j)); };
  auto join = [&](int i, int j) {
    if (within(points + static_cast<std::size_t>(i) * dim,
               points + static_cast<std::size_t>(j) * dim, dim))
      link(i, j);
  };
  // The components do not depend on the order in which the pairs are joined.
  // The sweep window is a little wider than t, so rounding never hides a pair.
  const double window = t + 1e-9 * t;
  const bool swept = order != nullptr;
  if (swept) {
    // The pairs within the window along the axis, on the points copied in sweep order.
    const double big = sweep_order(points, n, dim, order, axis, ws);
    ws.sbuf.resize(n + kSweepPadF);
    // The sweep gives the pairs of one r in a row: the root of r's set is found once for
    // them (only their own unions move it, to the root unite returns).
    int last_r = -1, root_r = -1;
    auto pair = [&](int r, int q) {
      if (r != last_r) {
        last_r = r;
        root_r = groups.find(ws.sorder[r]);
      }
      root_r = unite(root_r, groups.find(ws.sorder[q]));
    };
    int run_hi = -1;  // pair_run's run of one set
    auto run = [&](int r, const int* q, int m) { pair_run(r, q, m, run_hi, pair); };
    auto stop = [&] { return giant; };
    sweep_pairs_of(n, dim, window, within, big, ws, pair, run, stop);
  } else {
    paths.grid.fill(points, n, dim, t);
    for (int i = 0; i < n && !giant; ++i)
      paths.grid.visit_filled(points + static_cast<std::size_t>(i) * dim, [&](int j) {
        if (j > i) join(i, j);
      });
  }
  // One component holding most of the set: nothing to gain from the split.
  if (giant) return false;
  // A clash joins the two components into one group, which is run again: groups that are
  // unions of components are as independent as the components themselves.
  ws.cdirty.assign(n, 1);  // groups (by root) to run: all at first, then the united ones
  ws.blo.resize(static_cast<std::size_t>(n) * dim);
  ws.bhi.resize(static_cast<std::size_t>(n) * dim);
  ws.formed.assign(n, 0);
  // The check sweeps the groups' boxes along the sweep axis (the widest, when on the grid).
  const int box_axis = swept ? axis : SweepOrder::widest_axis(points, n, dim);
  for (int round = 0; round < kRegroupRounds; ++round) {
    const RunStatus status = runs_independent(points, n, dim, w, t, median, window, box_axis, swept,
                                              round > 0, ws, paths, parent);
    if (status == kRunsOk) return true;
    if (status == kGroupTooLarge) break;
  }
  parent.reset(n);
  return false;
}

}  // namespace xcsrr::cluster_detail
