// SPDX-License-Identifier: MIT
// Internal: the arithmetic shared by every clustering path (distances, the merge rule of
// centers, the key order of candidate merges) and the callback that reports merges.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace xcsrr::cluster_detail {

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

#ifdef __SSE2__
// The squared distances from the point (v0, v1, v2), each coordinate in both lanes, to
// the points q and q + 1 of the by-coordinate arrays x0, x1, x2, in 2 or 3 dimensions:
// squared_distance's arithmetic, lane by lane.
inline __m128d squared_distance_pair(__m128d v0, __m128d v1, __m128d v2, const double* x0,
                                     const double* x1, const double* x2, std::ptrdiff_t q,
                                     bool three) {
  const __m128d e0 = _mm_sub_pd(v0, _mm_loadu_pd(x0 + q));
  const __m128d e1 = _mm_sub_pd(v1, _mm_loadu_pd(x1 + q));
  __m128d s = _mm_add_pd(_mm_mul_pd(e0, e0), _mm_mul_pd(e1, e1));
  if (three) {
    const __m128d e2 = _mm_sub_pd(v2, _mm_loadu_pd(x2 + q));
    s = _mm_add_pd(s, _mm_mul_pd(e2, e2));
  }
  return s;
}
#endif

inline double distance(const double* a, const double* b, int dim) {
  if (dim == 1) return std::fabs(a[0] - b[0]);
  return std::sqrt(squared_distance(a, b, dim));
}

// distance(a, b) <= t, deciding on the squared distance away from the boundary (a
// relative margin far above rounding) and on the exact distance near it. Where t * t
// leaves the normal range (it overflows, or underflows into subnormals, at extreme
// thresholds) every pair is decided on the exact distance, so that a squared distance
// that overflows to inf (a distance of inf, as distance() computes it) is within t only
// when t is inf.
struct Within {
  double t, lo, hi;
  explicit Within(double thr)
      : t(thr), lo(thr * thr * (1.0 - 1e-12)), hi(thr * thr * (1.0 + 1e-12)) {
    if (!(lo >= std::numeric_limits<double>::min() && hi < kInf)) {
      lo = -1.0;
      hi = kInf;
    }
  }
  bool operator()(const double* a, const double* b, int dim) const {
    const double s = squared_distance(a, b, dim);
    if (s <= lo) return true;
    if (s > hi) return false;
    return std::sqrt(s) <= t;
  }
};

// Moves a towards b by fraction f (b's share of the weight), per coordinate within [a, b].
// Where b - a overflows (coordinates of opposite signs near DBL_MAX) the weighted mean is
// taken term by term, which stays finite.
inline void merge_center(double* a, const double* b, int dim, double f) {
  for (int k = 0; k < dim; ++k) {
    const double lo = std::min(a[k], b[k]), hi = std::max(a[k], b[k]);
    const double e = b[k] - a[k];
    const double m = std::isfinite(e) ? a[k] + e * f : a[k] * (1.0 - f) + b[k] * f;
    a[k] = std::min(hi, std::max(lo, m));
  }
}

// Index of pair (i, j), i < j, in a condensed distance matrix of n points.
inline std::size_t condensed(int n, int i, int j) {
  return static_cast<std::size_t>(i) * n - static_cast<std::size_t>(i) * (i + 1) / 2 +
         static_cast<std::size_t>(j - i - 1);
}

// The report of one merge: clusters a < b (each named by its lowest member, or slot) join
// at height d into a cluster that keeps the name a; center is the merged center where
// the path keeps centers in a buffer (dense and grid centers), else nullptr. A non-owning
// reference to a callable, so that the paths compile on their own.
class MergeFn {
 public:
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, MergeFn>>>
  MergeFn(F& f)  // NOLINT(google-explicit-constructor): built from lambdas at call sites
      : obj_(&f), call_([](void* o, int a, int b, double d, const double* center) {
          (*static_cast<F*>(o))(a, b, d, center);
        }) {}
  void operator()(int a, int b, double d, const double* center) const {
    call_(obj_, a, b, d, center);
  }

 private:
  void* obj_;
  void (*call_)(void*, int, int, double, const double*);
};

}  // namespace xcsrr::cluster_detail
