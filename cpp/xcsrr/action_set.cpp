// SPDX-License-Identifier: MIT
// The action sets: clustering the matched actions (the paper's step), the prediction
// array over the clusters (Eq. 1), the choice of a cluster and its applied action (Eq. 2).
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "xcsrr/agent.hpp"

namespace xcsrr {

void Agent::rule_action_any(int s, const double* x, double* out, bool clip) const {
  const int na = na_, d = d_;
  const double* a = pop_.act.data() + static_cast<std::size_t>(s) * na;
  if (p_.action_model == ActionModel::Constant) {
    std::copy(a, a + na, out);
    return;
  }
  const double* w = pop_.W.data() + static_cast<std::size_t>(s) * na * d;
  constexpr int kHoisted = 8;
  if (d > kHoisted) {
    // Beyond 8 inputs, the centred inputs per term.
    for (int k = 0; k < na; ++k) {
      double v = a[k];
      for (int i = 0; i < d; ++i) v += w[k * d + i] * centred_input(s, x, i);
      out[k] = clip ? std::min(act_b_(k, 1), std::max(act_b_(k, 0), v)) : v;
    }
    return;
  }
  // The centred inputs once per rule, through local pointers (the stores into out could
  // alias the population's arrays, which the compiler would otherwise reload): the
  // values of centred_input and the sums in the same order.
  const std::size_t cap = static_cast<std::size_t>(pop_.cap);
  const double *lo_c = pop_.lo.data() + s, *hi_c = pop_.hi.data() + s;
  double c[kHoisted];
  for (int i = 0; i < d; ++i) {
    const double L = in_b_(i, 0), R = in_b_(i, 1) - L;
    const double lo = std::max(L, lo_c[i * cap]), hi = std::min(L + R, hi_c[i * cap]);
    c[i] = (x[i] - 0.5 * (lo + hi)) / R;
  }
  for (int k = 0; k < na; ++k) {
    const double* wk = w + k * d;
    double v = a[k];
    for (int i = 0; i < d; ++i) v += wk[i] * c[i];
    out[k] = clip ? std::min(act_b_(k, 1), std::max(act_b_(k, 0), v)) : v;
  }
}

void Agent::cluster() {
  const int n = static_cast<int>(M_.size());
  Mact_.resize(static_cast<std::size_t>(n) * na_);
  Mraw_.resize(static_cast<std::size_t>(n) * na_);
  Mw_.resize(n);
  // Clustered: the actions at x, or (linear actions, cluster_by=offset) the offsets. By
  // offset, the actions at x wait for apply_action, which needs its cluster's alone
  // (counterfactual_act asks for all of them here).
  const bool by_offset = p_.cluster_by == ClusterBy::Offset;
  mraw_full_ = !by_offset || all_actions_;
  // Through local pointers and the action bounds read once (the stores into the buffers
  // could alias the population's arrays, which the compiler would otherwise reload for
  // every rule): scaled_action's arithmetic, in its order.
  constexpr int kActions = 8;
  const int na = na_;
  const bool local = na <= kActions;
  double a_lo[kActions], a_w[kActions];
  for (int k = 0; local && k < na; ++k)
    a_lo[k] = act_b_(k, 0), a_w[k] = act_b_(k, 1) - act_b_(k, 0);
  const bool full = mraw_full_;
  const int* M = M_.data();
  const int* num = pop_.num.data();
  const double *act = pop_.act.data(), *x = x_.data();
  double *mact = Mact_.data(), *mraw = Mraw_.data(), *mw = Mw_.data();
  // The actions' loop unrolled for NA (0: na at run time) actions.
  auto rows = [&](auto na_c) {
    constexpr int NA = decltype(na_c)::value;
    const int nk = NA > 0 ? NA : na;
    for (int j = 0; j < n; ++j) {
      const int s = M[j];
      double* raw = mraw + static_cast<std::size_t>(j) * nk;
      if (full) rule_action(s, x, raw);
      const double* a = by_offset ? act + static_cast<std::size_t>(s) * nk : raw;
      double* out = mact + static_cast<std::size_t>(j) * nk;
      for (int k = 0; k < nk; ++k) {
        if (local) {
          const double u = (a[k] - a_lo[k]) / a_w[k];
          out[k] = std::max(-1e150, std::min(1e150, u));
        } else {
          out[k] = scaled_action(k, a[k]);
        }
      }
      mw[j] = num[s];
    }
  };
  if (na == 1)
    rows(std::integral_constant<int, 1>{});
  else if (na == 2)
    rows(std::integral_constant<int, 2>{});
  else if (na == 3)
    rows(std::integral_constant<int, 3>{});
  else
    rows(std::integral_constant<int, 0>{});
  double thr = p_.cluster_threshold;
  if (p_.action_levels >= 2)
    thr = 0.0;  // discrete actions: one action set per distinct action (XCS)
  else if (p_.threshold_mode == Threshold::Adaptive)
    thr = adaptive_threshold(Mact_.data(), Mw_.data(), n, na_, p_.cluster_threshold, p_.adaptive_k);
  last_.threshold = thr;
  nclusters_ = clusterer_.cut(Mact_.data(), n, na_, Mw_.data(), thr, p_.linkage, labels_.data());
}

namespace {

// A rule's vote (fitness f) at a test decision: test_experience's discount d = min(1, (exp
// + 1) / kexp) (kexp <= 1: none); test_experience_optimism (opt) scales it by the place u
// of the rule's prediction p in the payoffs credited, [plo, phi]: 1 - (1 - d) u.
inline double test_vote(double f, double ex, double p, double kexp, bool opt, double plo,
                        double phi) {
  if (!(kexp > 1.0)) return f;
  const double d = std::min(1.0, (ex + 1.0) / kexp);
  if (opt && phi > plo)
    return f * (1.0 - (1.0 - d) * std::min(1.0, std::max(0.0, (p - plo) / (phi - plo))));
  return f * d;
}

}  // namespace

template <int D>
void Agent::prediction_sums(bool clamp, bool opt, double kexp) {
  // Through local pointers and the inputs' bounds in local arrays (the stores into the sums
  // could alias the population's arrays, which the compiler would otherwise reload for
  // every rule): rule_prediction's arithmetic, in its order.
  constexpr int kInputs = 8;
  const int d = D > 0 ? D : d_;
  double lo_b[kInputs], hi_b[kInputs], range[kInputs], xi[kInputs];
  for (int i = 0; D >= 0 && i < d; ++i) {
    const double L = in_b_(i, 0), R = in_b_(i, 1) - L;
    lo_b[i] = L, hi_b[i] = L + R, range[i] = in_b_(i, 1) - in_b_(i, 0), xi[i] = x_[i];
  }
  const double plo = payoff_lo_, phi = payoff_hi_, k = p_.pessimism;
  const int n = static_cast<int>(M_.size());
  const std::size_t cap = static_cast<std::size_t>(pop_.cap);
  const int *M = M_.data(), *labels = labels_.data();
  const double *Q = pop_.Q.data(), *V = pop_.V.data(), *plo_c = pop_.lo.data(),
               *phi_c = pop_.hi.data(), *fit = pop_.fit.data(), *err = pop_.err.data(),
               *ex = pop_.exp.data();
  double *pa = pa_.data(), *choice = choice_.data(), *fsum_c = pa_fsum_.data(),
         *plain = pa_plain_.data();
  for (int j = 0; j < n; ++j) {
    const int s = M[j], c = labels[j];
    double p;
    if (D < 0) {
      p = rule_prediction(s, x_.data());
    } else {
      p = Q[s];
      const double* v = V + static_cast<std::size_t>(s) * d;
      for (int i = 0; i < d; ++i) {
        const double lo = std::max(lo_b[i], plo_c[i * cap + s]);
        const double hi = std::min(hi_b[i], phi_c[i * cap + s]);
        p += v[i] * ((xi[i] - 0.5 * (lo + hi)) / range[i]);
      }
    }
    if (clamp) p = std::min(phi, std::max(plo, p));
    const double f = test_vote(fit[s], ex[s], p, kexp, opt, plo, phi);
    pa[c] += p * f;
    choice[c] += (p - k * err[s]) * f;
    fsum_c[c] += f;
    plain[c] += p;
  }
}

void Agent::build_prediction_array(bool test) {
  pa_.assign(nclusters_, 0.0);
  pa_fsum_.assign(nclusters_, 0.0);
  choice_.assign(nclusters_, 0.0);
  pa_plain_.assign(nclusters_, 0.0);
  const bool clip = (p_.clip_prediction || (test && p_.clip_test)) &&
                    p_.prediction_model != PredictionModel::Constant;
  const double k = p_.pessimism;
  // test_experience: a test decision discounts each young rule's vote (its fitness here).
  const double kexp = test ? p_.test_experience : 0.0;
  const bool clamp = clip && payoff_seen_, opt = p_.test_experience_optimism && payoff_seen_;
  constexpr int kInputs = 8;
  const bool general = p_.prediction_model == PredictionModel::Constant || d_ > kInputs;
  // The inputs' loop unrolled where their number is small (the same sums in order).
  switch (general ? -1 : d_) {
    case -1:
      prediction_sums<-1>(clamp, opt, kexp);
      break;
    case 1:
      prediction_sums<1>(clamp, opt, kexp);
      break;
    case 2:
      prediction_sums<2>(clamp, opt, kexp);
      break;
    case 3:
      prediction_sums<3>(clamp, opt, kexp);
      break;
    default:
      prediction_sums<0>(clamp, opt, kexp);
      break;
  }
  // Eq. 1; the unweighted mean where every fitness in the cluster is zero. The choice of
  // the best cluster reads the same mean of each prediction less k times its error (a
  // lower bound: an inaccurate rule alone in its cluster does not outbid accurate ones);
  // max PA, which the payoff bootstraps on, stays Eq. 1.
  // support_prior: the choice shrinks each cluster's value toward support_target (the
  // lowest payoff credited so far, or [M]'s mean value), as if the cluster held a further
  // support_prior of [M]'s fitness there: a cluster of little fitness cannot outbid on its
  // prediction alone.
  double fsum = 0.0;
  for (int c = 0; c < nclusters_; ++c) fsum += pa_fsum_[c];
  // test_support_prior: test decisions add their own prior (learning reads support_prior).
  const double prior = test ? p_.support_prior + p_.test_support_prior : p_.support_prior;
  // support_target: the lowest payoff credited, or [M]'s fitness-weighted mean choice value
  // (read only where a prior is on: learning decisions at support_prior 0 skip it).
  double m0 = payoff_lo_;
  if (prior > 0.0 && p_.support_target == SupportTarget::Mean && fsum > 0.0) {
    double csum = 0.0;
    for (int c = 0; c < nclusters_; ++c) csum += choice_[c];
    m0 = csum / fsum;
  }
  const double f0 = payoff_seen_ ? prior * fsum : 0.0;
  for (int c = 0; c < nclusters_; ++c) {
    if (pa_fsum_[c] > 0.0) {
      pa_[c] /= pa_fsum_[c];
      choice_[c] = (choice_[c] + f0 * m0) / (pa_fsum_[c] + f0);
    } else {
      int members = 0;
      double err = 0.0;
      for (std::size_t j = 0; j < M_.size(); ++j)
        if (labels_[j] == c) {
          ++members;
          err += pop_.err[M_[j]];
        }
      pa_[c] = pa_plain_[c] / members;
      choice_[c] = pa_[c] - k * err / members;
    }
  }
}

// cluster_merge = K > 0: the clusters of one payoff level become one action set. Two
// clusters are neighbours when no third cluster's centroid (numerosity-weighted, scaled
// actions) lies in the ball whose diameter joins their centroids (the Gabriel graph: in
// one action dimension, the clusters next to each other). A cluster's payoff at x is
// vouched for by its accurate, experienced rules (as a subsumer's: exp > theta_sub, error
// below e0), their fitness-weighted prediction at x; neighbours that both have such rules
// and whose vouched payoffs lie within K e0 of each other are joined, the pairs of closest
// payoffs first, a group never spanning more than K e0 (no chain along a slope). A step
// payoff (every action above 0.5 pays the same) leaves the actions of one niche in
// several clusters, each credited and evolved on a share of its trials; joined, they are
// one niche for the choice, the credit and the GA, and the applied action is their Eq. 2
// mean.
void Agent::merge_candidates(double e0, double tol) {
  const int K = nclusters_, na = na_, n = static_cast<int>(M_.size());
  // Per cluster: centroid (na values), numerosity, the accurate rules' fitness and
  // fitness-weighted prediction at x.
  const std::size_t stride = static_cast<std::size_t>(na) + 3;
  merge_buf_.assign(stride * K, 0.0);
  for (int j = 0; j < n; ++j) {
    const int s = M_[j];
    double* b = merge_buf_.data() + stride * labels_[j];
    const double w = Mw_[j];
    for (int k = 0; k < na; ++k) b[k] += w * Mact_[static_cast<std::size_t>(j) * na + k];
    b[na] += w;
    if (pop_.exp[s] > p_.theta_sub && pop_.err[s] < e0) {
      b[na + 1] += pop_.fit[s];
      b[na + 2] += pop_.fit[s] * rule_prediction(s, x_.data());
    }
  }
  auto cen = [&](int c) { return merge_buf_.data() + stride * c; };
  for (int c = 0; c < K; ++c) {
    double* b = cen(c);
    for (int k = 0; k < na; ++k) b[k] /= b[na];
  }
  auto dist2 = [&](int a, int b) {
    double d = 0.0;
    for (int k = 0; k < na; ++k) d += (cen(a)[k] - cen(b)[k]) * (cen(a)[k] - cen(b)[k]);
    return d;
  };
  auto vouch = [&](int c) { return cen(c)[na + 1] > 0.0; };
  auto payoff = [&](int c) { return cen(c)[na + 2] / cen(c)[na + 1]; };
  merge_edges_.clear();
  for (int a = 0; a < K; ++a) {
    if (!vouch(a)) continue;
    for (int b = a + 1; b < K; ++b) {
      if (!vouch(b)) continue;
      const double gap = std::fabs(payoff(a) - payoff(b));
      if (!(gap <= tol)) continue;
      const double dab = dist2(a, b);
      bool adjacent = true;
      for (int c = 0; c < K && adjacent; ++c)
        if (c != a && c != b && dist2(a, c) + dist2(b, c) < dab) adjacent = false;
      if (adjacent) merge_edges_.push_back({gap, a, b});
    }
  }
  // Each cluster's vouched payoff as the lowest and highest of its group, to begin with.
  merge_span_.resize(2 * static_cast<std::size_t>(K));
  for (int c = 0; c < K; ++c) merge_span_[c] = merge_span_[K + c] = vouch(c) ? payoff(c) : 0.0;
}

void Agent::merge_clusters(bool test) {
  const int K = nclusters_, n = static_cast<int>(M_.size());
  // Discrete actions: each level stays its own action set (XCS), and the mean of joined
  // levels would be no level.
  if (K < 2 || p_.action_levels >= 2) return;
  const double e0 = epsilon_threshold(), tol = p_.cluster_merge * e0;
  merge_candidates(e0, tol);
  if (merge_edges_.empty()) return;
  std::stable_sort(merge_edges_.begin(), merge_edges_.end(),
                   [](const MergeEdge& u, const MergeEdge& v) { return u.gap < v.gap; });
  // Union-find over the clusters, each group's lowest and highest vouched payoff.
  merge_ibuf_.resize(2 * static_cast<std::size_t>(K));
  int* parent = merge_ibuf_.data();
  int* relabel = parent + K;
  double *lo = merge_span_.data(), *hi = lo + K;
  for (int c = 0; c < K; ++c) parent[c] = c;
  auto root = [&](int c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  bool joined = false;
  for (const MergeEdge& e : merge_edges_) {
    const int ra = root(e.a), rb = root(e.b);
    if (ra == rb) continue;
    const double l = std::min(lo[ra], lo[rb]), h = std::max(hi[ra], hi[rb]);
    if (!(h - l <= tol)) continue;
    const int r = std::min(ra, rb), o = std::max(ra, rb);
    parent[o] = r;
    lo[r] = l, hi[r] = h;
    joined = true;
  }
  if (!joined) return;
  // The groups numbered in the order of their lowest cluster.
  int G = 0;
  for (int c = 0; c < K; ++c) relabel[c] = -1;
  for (int c = 0; c < K; ++c) {
    const int r = root(c);
    if (relabel[r] < 0) relabel[r] = G++;
    relabel[c] = relabel[r];
  }
  for (int j = 0; j < n; ++j) labels_[j] = relabel[labels_[j]];
  nclusters_ = G;
  build_prediction_array(test);
}

int Agent::select_cluster(bool explore, Rng& rng) {
  choice_weight_ = 1.0;
  if (nclusters_ == 1) return 0;
  const int c = select_cluster_draw(explore, rng);
  if (explore && p_.exploration == Exploration::Epsilon && p_.explore_ipw > 0.0) {
    // explore_ipw: the chosen cluster's probability pc against the random draw's pr (with
    // explore_thin the cluster's share of that draw, not 1 / clusters).
    const double pr = p_.explore_thin > 0.0 ? p_.epsilon * thin_share(c) : p_.epsilon / nclusters_;
    const double pc = pr + (c == greedy_cluster() ? 1.0 - p_.epsilon : 0.0);
    choice_weight_ = pc > 0.0 ? std::pow(pr / pc, p_.explore_ipw) : 1.0;
  }
  return c;
}

int Agent::select_cluster_draw(bool explore, Rng& rng) {
  const auto mode = p_.exploration;
  if (explore && mode == Exploration::Epsilon && rng.uniform() < p_.epsilon) {
    if (!(p_.explore_thin > 0.0)) return static_cast<int>(rng.below(nclusters_));
    // explore_thin: the clusters of the least fitness at x drawn the most often.
    const double fsum = thin_fsum();
    double total = 0.0;
    for (int c = 0; c < nclusters_; ++c) total += thin_weight(c, fsum);
    double r = rng.uniform() * total;
    for (int c = 0; c < nclusters_; ++c) {
      r -= thin_weight(c, fsum);
      if (r < 0.0) return c;
    }
    return nclusters_ - 1;
  }
  if (explore && mode == Exploration::Roulette) {
    // Roulette wheel on the prediction array (negative entries count as zero).
    double total = 0.0;
    for (int c = 0; c < nclusters_; ++c) total += std::max(0.0, pa_[c]);
    if (total <= 0.0) return static_cast<int>(rng.below(nclusters_));
    double r = rng.uniform() * total;
    for (int c = 0; c < nclusters_; ++c) {
      r -= std::max(0.0, pa_[c]);
      if (r < 0.0) return c;
    }
    for (int c = nclusters_ - 1; c >= 0; --c)
      if (pa_[c] > 0.0) return c;
    return nclusters_ - 1;
  }
  return greedy_cluster();
}

double Agent::thin_fsum() const {
  double fsum = 0.0;
  for (int c = 0; c < nclusters_; ++c) fsum += pa_fsum_[c];
  return fsum;
}

double Agent::thin_weight(int c, double fsum) const {
  return std::pow((fsum > 0.0 ? pa_fsum_[c] / fsum : 0.0) + 0.01, -p_.explore_thin);
}

double Agent::thin_share(int c) const {
  const double fsum = thin_fsum();
  double total = 0.0;
  for (int k = 0; k < nclusters_; ++k) total += thin_weight(k, fsum);
  return thin_weight(c, fsum) / total;
}

int Agent::greedy_cluster() const {
  int best = 0;
  for (int c = 1; c < nclusters_; ++c)
    if (choice_[c] > choice_[best]) best = c;
  if (p_.support_margin > 0.0) {
    // Predictions within the margin are not told apart: the best-supported cluster wins
    // (a lone new rule whose prediction overshoots does not outbid an established one).
    const double floor = choice_[best] - p_.support_margin * epsilon_threshold();
    int chosen = best;
    for (int c = 0; c < nclusters_; ++c)
      if (choice_[c] >= floor && pa_fsum_[c] > pa_fsum_[chosen]) chosen = c;
    best = chosen;
  }
  return best;
}

void Agent::apply_action(int c) {
  // Eq. 2, numerosity-weighted for macro-classifiers (or fitness-weighted).
  A_.clear();
  for (std::size_t j = 0; j < M_.size(); ++j)
    if (labels_[j] == c) {
      A_.push_back(M_[j]);
      if (!mraw_full_) rule_action(M_[j], x_.data(), &Mraw_[j * na_]);
    }
  eq2_action(
      [&](auto&& f) {
        for (std::size_t j = 0; j < M_.size(); ++j)
          if (labels_[j] == c) f(M_[j], &Mraw_[j * na_]);
      },
      applied_.data());
}

void Agent::edge_step(int best) {
  // edge_step: along each action dimension where the best cluster is the outermost of
  // [M] at x, its applied action steps beyond it, away from the next cluster, by
  // edge_step times their gap (clipped to the bounds). The clusters' actions are their
  // Eq. 2 means at x, from every rule's action there (apply_action computed the chosen
  // cluster's alone where clustering by offset).
  const int K = nclusters_, n = static_cast<int>(M_.size()), na = na_;
  if (!mraw_full_)
    for (int j = 0; j < n; ++j)
      if (labels_[j] != best) rule_action(M_[j], x_.data(), &Mraw_[j * na]);
  edge_u_.resize(static_cast<std::size_t>(K) * na);
  for (int c = 0; c < K; ++c)
    eq2_action(
        [&](auto&& f) {
          for (int j = 0; j < n; ++j)
            if (labels_[j] == c) f(M_[j], &Mraw_[j * na]);
        },
        &edge_u_[c * na]);
  for (int k = 0; k < na; ++k) {
    const double ub = edge_u_[best * na + k];
    double below = -1e300, above = 1e300;
    for (int c = 0; c < K; ++c) {
      if (c == best) continue;
      const double v = edge_u_[c * na + k];
      if (v < ub) below = std::max(below, v);
      if (v > ub) above = std::min(above, v);
    }
    const bool lo_edge = above < 1e300 && below == -1e300;
    const bool hi_edge = below > -1e300 && above == 1e300;
    if (!lo_edge && !hi_edge) continue;
    const double next = lo_edge ? above : below;
    const double a = applied_[k] + p_.edge_step * (ub - next);
    applied_[k] = std::min(act_b_(k, 1), std::max(act_b_(k, 0), a));
  }
}
}  // namespace xcsrr
