// SPDX-License-Identifier: MIT
// Matching and covering: the match set [M] of an input, and new rules where [M] is too small.
#include <algorithm>
#include <cmath>
#include <limits>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "xcsrr/agent.hpp"

namespace xcsrr {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// The interval tests of inputs 0..C-1 on the slots [0, hw), two slots at a time, the
// slots that pass appended to m in slot order without branches; returns how many.
// lo, hi: the bounds by input ([i * cap + slot]). Leaves the last slot of an odd hw.
#ifdef __SSE2__
template <int C>
int match_pairs(const double* lo, const double* hi, std::size_t cap, const double* x, int hw,
                int* m) {
  __m128d xv[C];
  for (int i = 0; i < C; ++i) xv[i] = _mm_set1_pd(x[i]);
  int n = 0;
  for (int s = 0; s + 2 <= hw; s += 2) {
    __m128d ok = _mm_and_pd(_mm_cmple_pd(_mm_loadu_pd(lo + s), xv[0]),
                            _mm_cmple_pd(xv[0], _mm_loadu_pd(hi + s)));
    for (int i = 1; i < C; ++i)
      ok = _mm_and_pd(ok, _mm_and_pd(_mm_cmple_pd(_mm_loadu_pd(lo + i * cap + s), xv[i]),
                                     _mm_cmple_pd(xv[i], _mm_loadu_pd(hi + i * cap + s))));
    const int bits = _mm_movemask_pd(ok);
    m[n] = s;
    n += bits & 1;
    m[n] = s + 1;
    n += bits >> 1;
  }
  return n;
}
#endif
}  // namespace

void Agent::match(const double* x) {
  // The interval tests of the first inputs (up to 4) on every slot below hw, two slots at
  // a time where SSE2 serves, the slots that pass compacted in slot order without
  // branches (dead slots hold empty intervals); each further input compacts the
  // survivors. [M] comes out in slot order.
  int* m = mbuf_.data();
  const int hw = pop_.hw;
  const int cols = std::min(d_, 4);
  const double* lo = pop_.lo.data();
  const double* hi = pop_.hi.data();
  const std::size_t cap = static_cast<std::size_t>(pop_.cap);
  int n = 0;
  int s = 0;
#ifdef __SSE2__
  switch (cols) {
    case 1:
      n = match_pairs<1>(lo, hi, cap, x, hw, m);
      break;
    case 2:
      n = match_pairs<2>(lo, hi, cap, x, hw, m);
      break;
    case 3:
      n = match_pairs<3>(lo, hi, cap, x, hw, m);
      break;
    default:
      n = match_pairs<4>(lo, hi, cap, x, hw, m);
      break;
  }
  s = hw - hw % 2;
#endif
  for (; s < hw; ++s) {
    int ok = 1;
    for (int i = 0; i < cols; ++i) ok &= (lo[i * cap + s] <= x[i]) & (x[i] <= hi[i * cap + s]);
    m[n] = s;
    n += ok;
  }
  for (int i = cols; i < d_ && n > 0; ++i) {
    const double* li = lo + i * cap;
    const double* hi_i = hi + i * cap;
    const double xi = x[i];
    int w = 0;
    for (int j = 0; j < n; ++j) {
      const int q = m[j];
      m[w] = q;
      w += (li[q] <= xi) & (xi <= hi_i[q]);
    }
    n = w;
  }
  M_.assign(m, m + n);
}

void Agent::nearest_match(const double* x) {
  // Fallback on an empty [M] (test steps): the rules whose condition is nearest to x,
  // distances scaled by the input ranges.
  M_.clear();
  double best = kInf;
  for (int s = 0; s < pop_.hw; ++s) {
    if (!pop_.alive[s]) continue;
    double d2 = 0.0;
    for (int i = 0; i < d_; ++i) {
      const double r = in_b_(i, 1) - in_b_(i, 0);
      const double lo = pop_.lo[i * pop_.cap + s], hi = pop_.hi[i * pop_.cap + s];
      const double e = x[i] < lo ? (lo - x[i]) / r : (x[i] > hi ? (x[i] - hi) / r : 0.0);
      d2 += e * e;
    }
    if (d2 < best) {
      best = d2;
      M_.clear();
      M_.push_back(s);
    } else if (d2 == best) {
      M_.push_back(s);
    }
  }
}

void Agent::cover(const double* x) {
  int covered = 0;
  auto numerosity_of_M = [&] {
    double n = 0;
    for (int s : M_) n += pop_.num[s];
    return n;
  };
  const double cluster_target = cover_cluster_target();
  const bool by_clusters = p_.mna_mode == MnaMode::Clusters && !fitting_;
  // The side, solved once a rule is to be covered: cover runs at every learning step, and
  // the shifted side's bisection (1-3 us) would cost every step that covers nothing.
  double r0 = -1.0;
  while (covered < p_.max_cover) {
    if (by_clusters) {
      if (!M_.empty()) cluster();
      if (!M_.empty() && nclusters_ >= cluster_target) break;
    } else if (numerosity_of_M() >= p_.theta_mna) {
      break;
    }
    if (r0 < 0.0)
      r0 = p_.cover_spread == CoverSpread::Volume    ? std::pow(p_.r0, 1.0 / d_)
           : p_.cover_spread == CoverSpread::Shifted ? shifted_spread(p_.r0, d_)
                                                     : p_.r0;
    cover_condition(x, r0);
    double* a = cover_.act.data();
    cover_action(by_clusters, a);
    // A supervised trial's new rule acts its target.
    if (fit_target_)
      for (int k = 0; k < na_; ++k) a[k] = fit_target_[k];
    // The new rule is spared by the deletion it triggers, so [M] is never left empty.
    protect_ = -2;
    insert(cover_.g1.data(), cover_.g2.data(), a, p_.p_init, p_.epsilon_init, p_.f_init, 0.0,
           static_cast<double>(t_), 1.0, 1);
    protect_ = -1;
    ++covered;
    match(x);
  }
  last_.covered = covered;
}

double Agent::cover_cluster_target() const {
  // At most about (1/threshold + 1)^na clusters can coexist at a fixed threshold.
  double cluster_target = p_.theta_mna;
  const bool discrete = p_.action_levels >= 2;
  if (p_.mna_mode == MnaMode::Clusters && (discrete || p_.cluster_threshold > 0)) {
    const double per_dim =
        discrete ? p_.action_levels : std::floor(1.0 / p_.cluster_threshold) + 1.0;
    cluster_target = std::min(cluster_target, std::pow(per_dim, na_));
  }
  return cluster_target;
}

void Agent::cover_condition(const double* x, double r0) {
  // An interval around x per input, or don't care with probability P#.
  if (p_.cover_spread == CoverSpread::Shares) {
    cover_condition_shares(x);
    return;
  }
  if (p_.cover_spread == CoverSpread::Shifted) {
    cover_condition_shifted(x, r0);
    return;
  }
  for (int i = 0; i < d_; ++i) {
    const double L = in_b_(i, 0), U = in_b_(i, 1), R = U - L;
    double a, b;
    if (rng_.uniform() < p_.p_hash) {
      whole_range(i, a, b);
    } else if (p_.condition == Condition::CenterSpread) {
      a = x[i];
      b = rng_.uniform() * r0 * R;
    } else {
      a = std::max(L, x[i] - rng_.uniform() * r0 * R);
      b = std::min(U, x[i] + rng_.uniform() * r0 * R);
      if (p_.condition == Condition::Unordered && rng_.uniform() < 0.5) std::swap(a, b);
    }
    cover_.g1[i] = a;
    cover_.g2[i] = b;
  }
}

void Agent::whole_range(int i, double& a, double& b) const {
  const double L = in_b_(i, 0), U = in_b_(i, 1), R = U - L;
  if (p_.condition == Condition::CenterSpread) {
    // The smallest spread whose interval a -/+ b contains [L, U] in floating point
    // (0.5 R can miss a bound by an ulp, and a clipped input at it would match
    // nothing); at most a few steps.
    a = 0.5 * (L + U);
    b = 0.5 * R;
    for (int k = 0; k < 8 && (a - b > L || a + b < U); ++k) b = std::nextafter(b, kInf);
  } else {
    a = L;
    b = U;
  }
}

void Agent::hold(double x, double a, double& b) {
  // a - b and a + b round on their own: a - |x - a| can land above x (x at a lower bound
  // far from 0, a far from x); the smallest b whose interval holds x, in a few steps.
  for (int k = 0; k < 8 && (a - b > x || a + b < x); ++k) b = std::nextafter(b, kInf);
}

double Agent::shifted_spread(double r0, int d) {
  // The side r with E[min(1, r S)] = r0^(1/d), S = U1 + U2 (triangular on [0, 2]): the
  // mean width, as a fraction of the range, of an interval of sides U(0, r) capped at the
  // range; by bisection (the mean rises with r).
  auto mean_width = [](double r) {
    const double c = 1.0 / r;  // the S at which the width reaches the range
    if (c >= 2.0) return r;
    if (c >= 1.0) return r * (c * c - c * c * c / 3.0 - 1.0 / 3.0) + 0.5 * (2.0 - c) * (2.0 - c);
    return 1.0 - c * c / 6.0;
  };
  const double target = std::pow(r0, 1.0 / d);
  // Up to r = 0.5 the mean width is r itself; the bisection below resolves 1e6 / 2^100
  // (8e-25) only, so a tiny target is its own side (above 1e-9 the bisection is kept: the
  // same bytes as before).
  if (target < 1e-9) return target;
  double lo = 0.0, hi = 1e6;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (mean_width(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void Agent::place_interval(int i, double xi, double lo, double w, double& a, double& b) {
  // An interval of width w starting at lo, shifted (not clipped) inside input i's bounds,
  // as genes that hold xi despite rounding.
  const double L = in_b_(i, 0), U = in_b_(i, 1);
  lo = std::min(std::max(lo, L), U - w);
  if (p_.condition == Condition::CenterSpread) {
    a = lo + 0.5 * w;
    b = std::max(0.5 * w, std::abs(xi - a));
    hold(xi, a, b);
  } else {
    a = std::min(lo, xi);
    b = std::max(xi, std::min(U, lo + w));
    if (p_.condition == Condition::Unordered && rng_.uniform() < 0.5) std::swap(a, b);
  }
}

void Agent::cover_condition_shifted(const double* x, double r) {
  // cover_spread = shifted: sides U(0, r) of the range around x (volume's draws), the width
  // capped at the range and the interval shifted (not clipped) inside the bounds.
  for (int i = 0; i < d_; ++i) {
    double a, b;
    if (rng_.uniform() < p_.p_hash) {
      whole_range(i, a, b);
    } else {
      const double R = in_b_(i, 1) - in_b_(i, 0);
      const double left = rng_.uniform() * r * R, right = rng_.uniform() * r * R;
      const double w = std::min(R, left + right);
      place_interval(i, x[i], x[i] - (left + right > 0.0 ? left * (w / (left + right)) : 0.0), w, a,
                     b);
    }
    cover_.g1[i] = a;
    cover_.g2[i] = b;
  }
}

void Agent::cover_condition_shares(const double* x) {
  // cover_spread = shares: the inputs that are not don't care (probability P#) split the
  // volume r0 by log-shares s from a Dirichlet of concentration cover_shape, input i's
  // width r0^(s_i) of its range; each interval holds x at a uniform position and is
  // shifted (not clipped) inside the bounds, so the rule matches exactly r0 of the space
  // (of the inputs it cares for) in any dimension.
  // Log-Gamma(alpha) draws (Marsaglia and Tsang; alpha < 1 by Gamma(alpha + 1) U^(1/alpha)),
  // in logs so that small alphas do not underflow; shares exp(g_i - log sum exp g).
  const double alpha = p_.cover_shape;
  const double shape = alpha < 1.0 ? alpha + 1.0 : alpha;
  const double dd = shape - 1.0 / 3.0, cc = 1.0 / std::sqrt(9.0 * dd);
  double gmax = -kInf;
  for (int i = 0; i < d_; ++i) {
    if (rng_.uniform() < p_.p_hash) {
      cover_.g2[i] = kInf;  // don't care
      continue;
    }
    // Each try is accepted with probability above 0.95 (shape >= 1); after 256 the mode.
    double g = std::log(dd);
    for (int tries = 0; tries < 256; ++tries) {
      const double z = rng_.normal(), v = std::pow(1.0 + cc * z, 3);
      if (v <= 0.0) continue;
      const double u = rng_.uniform();
      if (std::log1p(-u) < 0.5 * z * z + dd - dd * v + dd * std::log(v)) {
        g = std::log(dd * v);
        break;
      }
    }
    if (alpha < 1.0) g += std::log1p(-rng_.uniform()) / alpha;
    cover_.g2[i] = g;
    gmax = std::max(gmax, g);
  }
  double total = 0.0;
  for (int i = 0; i < d_; ++i)
    if (cover_.g2[i] != kInf) total += std::exp(cover_.g2[i] - gmax);
  for (int i = 0; i < d_; ++i) {
    double a, b;
    if (cover_.g2[i] == kInf) {
      whole_range(i, a, b);
    } else {
      const double R = in_b_(i, 1) - in_b_(i, 0);
      const double w = R * std::pow(p_.r0, std::exp(cover_.g2[i] - gmax) / total);
      place_interval(i, x[i], x[i] - rng_.uniform() * w, w, a, b);
    }
    cover_.g1[i] = a;
    cover_.g2[i] = b;
  }
}

void Agent::cover_action(bool by_clusters, double* a) {
  // Uniform in the bounds; by clusters, the candidate farthest from the existing clusters
  // of 16 (the first beyond the clustering threshold).
  const bool discrete = p_.action_levels >= 2;
  double best_gap = -1.0;
  const int tries = by_clusters && nclusters_ > 0 ? 16 : 1;
  for (int t = 0; t < tries; ++t) {
    double* cand = cover_.cand.data();
    for (int k = 0; k < na_; ++k) cand[k] = random_action(k);
    double gap = kInf;
    if (tries > 1) {
      for (std::size_t j = 0; j < M_.size(); ++j) {
        double d2 = 0.0;
        for (int k = 0; k < na_; ++k) {
          const double e = scaled_action(k, cand[k]) - Mact_[j * na_ + k];
          d2 += e * e;
        }
        gap = std::min(gap, std::sqrt(d2));
      }
    }
    if (gap > best_gap) {
      best_gap = gap;
      std::copy(cand, cand + na_, a);
    }
    if (gap > (discrete ? 0.0 : p_.cluster_threshold)) break;
  }
}

double Agent::random_action(int k) {
  const double Lb = act_b_(k, 0), Ub = act_b_(k, 1);
  if (p_.action_levels >= 2) {
    const int i = static_cast<int>(rng_.below(p_.action_levels));
    return i == p_.action_levels - 1 ? Ub : Lb + i * (Ub - Lb) / (p_.action_levels - 1);
  }
  return rng_.uniform(Lb, Ub);
}

}  // namespace xcsrr
