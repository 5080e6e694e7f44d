// SPDX-License-Identifier: MIT
#include "xcsrr/agent.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/hash.hpp"

namespace xcsrr {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kUnindexed = -2;  // hprev_ of a slot outside the gene index
}  // namespace

void check_bounds(const Eigen::MatrixX2d& b, const char* what) {
  if (b.rows() < 1) throw std::invalid_argument(std::string(what) + " must have at least one row");
  for (int i = 0; i < b.rows(); ++i) {
    if (!std::isfinite(b(i, 0)) || !std::isfinite(b(i, 1)))
      throw std::invalid_argument(std::string(what) + " must be finite (row " + std::to_string(i) + ")");
    if (!(b(i, 0) < b(i, 1)))
      throw std::invalid_argument(std::string(what) + " need low < high (row " + std::to_string(i) + ")");
  }
}

Agent::Agent(const Params& params, const Eigen::MatrixX2d& input_bounds,
             const Eigen::MatrixX2d& action_bounds, std::uint64_t seed)
    : p_(params), in_b_(input_bounds), act_b_(action_bounds), seed_(seed) {
  p_.validate();
  check_bounds(in_b_, "input_bounds");
  check_bounds(act_b_, "action_bounds");
  d_ = static_cast<int>(in_b_.rows());
  na_ = static_cast<int>(act_b_.rows());
  cap_ = p_.N + 2;
  rng_.reseed(seed);
  std::uint64_t z = seed ^ 0x5deece66dULL;
  test_rng_.reseed(Rng::splitmix64(z));
  allocate();
  clear();
}

void Agent::allocate() {
  cond_ = static_cast<Condition>(p_.condition);
  link_ = static_cast<Linkage>(p_.linkage);
  const std::size_t cd = static_cast<std::size_t>(cap_) * d_;
  g1_.assign(cd, 0.0);
  g2_.assign(cd, 0.0);
  lo_.assign(cd, kInf);
  hi_.assign(cd, -kInf);
  act_.assign(static_cast<std::size_t>(cap_) * na_, 0.0);
  W_.assign(static_cast<std::size_t>(cap_) * na_ * d_, 0.0);
  Mraw_.reserve(static_cast<std::size_t>(cap_) * na_);
  prev_x_.assign(d_, 0.0);
  cur_x_.assign(d_, 0.0);
  wbuf1_.assign(static_cast<std::size_t>(na_) * d_, 0.0);
  wbuf2_.assign(static_cast<std::size_t>(na_) * d_, 0.0);
  pred_.assign(cap_, 0.0);
  err_.assign(cap_, 0.0);
  fit_.assign(cap_, 0.0);
  exp_.assign(cap_, 0.0);
  ts_.assign(cap_, 0.0);
  as_.assign(cap_, 0.0);
  num_.assign(cap_, 0);
  alive_.assign(cap_, 0);
  gen_.assign(cap_, 0);
  M_.reserve(cap_);
  Mact_.reserve(static_cast<std::size_t>(cap_) * na_);
  Mw_.reserve(cap_);
  labels_.assign(cap_, 0);
  pa_.reserve(cap_);
  pa_fsum_.reserve(cap_);
  A_.reserve(cap_);
  applied_.assign(na_, 0.0);
  prev_applied_.assign(na_, 0.0);
  cur_applied_.assign(na_, 0.0);
  pre_pred_.reserve(cap_);
  for (auto* v : {&prev_M_, &cur_M_}) v->reserve(cap_);
  for (auto* v : {&prev_M_gen_, &cur_M_gen_}) v->reserve(cap_);
  x_.assign(d_, 0.0);
  mbuf_.assign(cap_, 0);
  clusterer_.reserve(cap_, na_);
  scratch_.reserve(cap_);
  genes1_.assign(2 * d_ + na_, 0.0);
  genes2_.assign(2 * d_ + na_, 0.0);
  child_cond1_.assign(2 * d_, 0.0);
  child_cond2_.assign(2 * d_, 0.0);
  prev_.reserve(cap_);
  prev_gen_.reserve(cap_);
  cur_.reserve(cap_);
  cur_gen_.reserve(cap_);
  free_.reserve(cap_);
  std::size_t buckets = 16;
  while (buckets < 2 * static_cast<std::size_t>(cap_)) buckets <<= 1;
  hhead_.assign(buckets, -1);
  hnext_.assign(cap_, -1);
  hprev_.assign(cap_, kUnindexed);
  hval_.assign(cap_, 0);
}

void Agent::clear() {
  std::fill(lo_.begin(), lo_.end(), kInf);
  std::fill(hi_.begin(), hi_.end(), -kInf);
  std::fill(alive_.begin(), alive_.end(), 0);
  std::fill(num_.begin(), num_.end(), 0);
  std::fill(fit_.begin(), fit_.end(), 0.0);
  std::fill(as_.begin(), as_.end(), 0.0);
  std::fill(hhead_.begin(), hhead_.end(), -1);
  std::fill(hprev_.begin(), hprev_.end(), kUnindexed);
  free_.clear();
  for (int s = cap_ - 1; s >= 0; --s) free_.push_back(s);
  alive_count_ = 0;
  micro_ = 0;
  hw_ = 0;
  prev_.clear();
  prev_gen_.clear();
  cur_.clear();
  cur_gen_.clear();
  for (auto* v : {&prev_M_, &cur_M_}) v->clear();
  for (auto* v : {&prev_M_gen_, &cur_M_gen_}) v->clear();
  has_prev_ = has_cur_ = prev_rewarded_ = false;
  M_.clear();
  A_.clear();
  nclusters_ = 0;
}

// ---- slots -------------------------------------------------------------------------

int Agent::alloc_slot() {
  if (free_.empty()) throw std::logic_error("population capacity exhausted");
  const int s = free_.back();
  free_.pop_back();
  alive_[s] = 1;
  ++alive_count_;
  hw_ = std::max(hw_, s + 1);
  return s;
}

void Agent::free_slot(int s) {
  index_remove(s);
  alive_[s] = 0;
  fit_[s] = 0.0;
  as_[s] = 0.0;
  ++gen_[s];
  num_[s] = 0;
  for (int i = 0; i < d_; ++i) {
    lo_[i * cap_ + s] = kInf;
    hi_[i * cap_ + s] = -kInf;
  }
  free_.push_back(s);
  --alive_count_;
}

void Agent::set_genes(int s, const double* a, const double* b) {
  for (int i = 0; i < d_; ++i) {
    double x = a[i], y = b[i];
    if (cond_ == Condition::LowerUpper && x > y) std::swap(x, y);
    if (cond_ == Condition::CenterSpread) y = std::fabs(y);
    g1_[i * cap_ + s] = x;
    g2_[i * cap_ + s] = y;
    if (cond_ == Condition::CenterSpread) {
      lo_[i * cap_ + s] = x - y;
      hi_[i * cap_ + s] = x + y;
    } else {
      lo_[i * cap_ + s] = std::min(x, y);
      hi_[i * cap_ + s] = std::max(x, y);
    }
  }
}

int Agent::insert(const double* g1, const double* g2, const double* action, double prediction,
                  double error, double fitness, double experience, double time_stamp,
                  double set_size, int numerosity) {
  if (numerosity < 1) throw std::invalid_argument("numerosity must be >= 1");
  if (numerosity > p_.N) throw std::invalid_argument("numerosity must be <= N");
  const int s = alloc_slot();
  if (protect_ == -2) protect_ = s;
  set_genes(s, g1, g2);
  for (int k = 0; k < na_; ++k)
    act_[s * na_ + k] = std::min(act_b_(k, 1), std::max(act_b_(k, 0), action[k]));
  std::fill_n(W_.begin() + static_cast<std::size_t>(s) * na_ * d_, na_ * d_, 0.0);
  index_add(s);
  pred_[s] = prediction;
  err_[s] = error;
  fit_[s] = fitness;
  exp_[s] = experience;
  ts_[s] = time_stamp;
  as_[s] = set_size;
  num_[s] = numerosity;
  micro_ += numerosity;
  // Keep the population within N; the new rule may itself be the victim.
  delete_until_fits();
  return alive_[s] ? s : -1;
}

// ---- gene index --------------------------------------------------------------------

std::uint64_t Agent::gene_hash(int s) const {
  ValueHash h;
  for (int i = 0; i < d_; ++i) {
    h.add(g1_[i * cap_ + s]);
    h.add(g2_[i * cap_ + s]);
  }
  for (int k = 0; k < na_; ++k) h.add(act_[s * na_ + k]);
  return h.h;
}

bool Agent::same_genes(int q, int s) const {
  for (int i = 0; i < d_; ++i)
    if (g1_[i * cap_ + q] != g1_[i * cap_ + s] || g2_[i * cap_ + q] != g2_[i * cap_ + s])
      return false;
  for (int k = 0; k < na_; ++k)
    if (act_[q * na_ + k] != act_[s * na_ + k]) return false;
  return true;
}

void Agent::index_add(int s) {
  hval_[s] = gene_hash(s);
  const std::size_t b = hval_[s] & (hhead_.size() - 1);
  hprev_[s] = -1;
  hnext_[s] = hhead_[b];
  if (hhead_[b] >= 0) hprev_[hhead_[b]] = s;
  hhead_[b] = s;
}

void Agent::index_remove(int s) {
  if (hprev_[s] == kUnindexed) return;
  if (hprev_[s] >= 0)
    hnext_[hprev_[s]] = hnext_[s];
  else
    hhead_[hval_[s] & (hhead_.size() - 1)] = hnext_[s];
  if (hnext_[s] >= 0) hprev_[hnext_[s]] = hprev_[s];
  hnext_[s] = -1;
  hprev_[s] = kUnindexed;
}

void Agent::rebuild_index() {
  hw_ = 0;
  for (int s = 0; s < cap_; ++s)
    if (alive_[s]) hw_ = s + 1;
  std::fill(hhead_.begin(), hhead_.end(), -1);
  std::fill(hprev_.begin(), hprev_.end(), kUnindexed);
  for (int s = cap_ - 1; s >= 0; --s)
    if (alive_[s]) index_add(s);
}

void Agent::remove_micro(int s) {
  --num_[s];
  --micro_;
  if (num_[s] == 0) free_slot(s);
}

void Agent::filter_valid(std::vector<int>& set, const std::vector<std::uint32_t>& gens) {
  std::size_t w = 0;
  for (std::size_t i = 0; i < set.size(); ++i)
    if (valid(set[i], gens[i])) set[w++] = set[i];
  set.resize(w);
}

// ---- matching ----------------------------------------------------------------------

void Agent::match(const double* x) {
  // One column of interval tests per input, each compacting the surviving slots without
  // branches (dead slots hold empty intervals); [M] comes out in slot order.
  int* m = mbuf_.data();
  int n = 0;
  {
    const double* lo = lo_.data();
    const double* hi = hi_.data();
    const double xi = x[0];
    for (int s = 0; s < hw_; ++s) {
      m[n] = s;
      n += (lo[s] <= xi) & (xi <= hi[s]);
    }
  }
  for (int i = 1; i < d_ && n > 0; ++i) {
    const double* lo = lo_.data() + static_cast<std::size_t>(i) * cap_;
    const double* hi = hi_.data() + static_cast<std::size_t>(i) * cap_;
    const double xi = x[i];
    int w = 0;
    for (int j = 0; j < n; ++j) {
      const int s = m[j];
      m[w] = s;
      w += (lo[s] <= xi) & (xi <= hi[s]);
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
  for (int s = 0; s < hw_; ++s) {
    if (!alive_[s]) continue;
    double d2 = 0.0;
    for (int i = 0; i < d_; ++i) {
      const double r = in_b_(i, 1) - in_b_(i, 0);
      const double lo = lo_[i * cap_ + s], hi = hi_[i * cap_ + s];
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

// ---- covering ----------------------------------------------------------------------

void Agent::cover(const double* x) {
  int covered = 0;
  auto numerosity_of_M = [&] {
    double n = 0;
    for (int s : M_) n += num_[s];
    return n;
  };
  // At most about (1/threshold + 1)^na clusters can coexist at a fixed threshold.
  double cluster_target = p_.theta_mna;
  const bool discrete = p_.action_levels >= 2;
  if (static_cast<MnaMode>(p_.mna_mode) == MnaMode::Clusters &&
      (discrete || p_.cluster_threshold > 0)) {
    const double per_dim =
        discrete ? p_.action_levels : std::floor(1.0 / p_.cluster_threshold) + 1.0;
    cluster_target = std::min(cluster_target, std::pow(per_dim, na_));
  }
  const bool by_clusters = static_cast<MnaMode>(p_.mna_mode) == MnaMode::Clusters;
  const double r0 = static_cast<CoverSpread>(p_.cover_spread) == CoverSpread::Volume
                        ? std::pow(p_.r0, 1.0 / d_)
                        : p_.r0;
  while (covered < p_.max_cover) {
    if (by_clusters) {
      if (!M_.empty()) cluster();
      if (!M_.empty() && nclusters_ >= cluster_target) break;
    } else if (numerosity_of_M() >= p_.theta_mna) {
      break;
    }
    // Condition: an interval around x per input, or don't care with probability P#.
    for (int i = 0; i < d_; ++i) {
      const double L = in_b_(i, 0), U = in_b_(i, 1), R = U - L;
      double a, b;
      if (rng_.uniform() < p_.p_hash) {
        if (cond_ == Condition::CenterSpread) {
          a = 0.5 * (L + U);
          b = 0.5 * R;
        } else {
          a = L;
          b = U;
        }
      } else if (cond_ == Condition::CenterSpread) {
        a = x[i];
        b = rng_.uniform() * r0 * R;
      } else {
        a = std::max(L, x[i] - rng_.uniform() * r0 * R);
        b = std::min(U, x[i] + rng_.uniform() * r0 * R);
        if (cond_ == Condition::Unordered && rng_.uniform() < 0.5) std::swap(a, b);
      }
      child_cond1_[i] = a;
      child_cond2_[i] = b;
    }
    // Action: uniform in the bounds; by clusters, away from the existing clusters.
    double* a = genes1_.data();
    double best_gap = -1.0;
    const int tries = by_clusters && nclusters_ > 0 ? 16 : 1;
    for (int t = 0; t < tries; ++t) {
      double* cand = genes2_.data();
      for (int k = 0; k < na_; ++k) cand[k] = random_action(k);
      double gap = kInf;
      if (tries > 1) {
        for (std::size_t j = 0; j < M_.size(); ++j) {
          double d2 = 0.0;
          for (int k = 0; k < na_; ++k) {
            const double e = (cand[k] - act_b_(k, 0)) / (act_b_(k, 1) - act_b_(k, 0)) -
                             Mact_[j * na_ + k];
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
    // The new rule is spared by the deletion it triggers, so [M] is never left empty.
    protect_ = -2;
    insert(child_cond1_.data(), child_cond2_.data(), a, p_.p_init, p_.epsilon_init, p_.f_init,
           0.0, static_cast<double>(t_), 1.0, 1);
    protect_ = -1;
    ++covered;
    match(x);
  }
  last_.covered = covered;
}

double Agent::random_action(int k) {
  const double Lb = act_b_(k, 0), Ub = act_b_(k, 1);
  if (p_.action_levels >= 2) {
    const int i = static_cast<int>(rng_.below(p_.action_levels));
    return i == p_.action_levels - 1 ? Ub : Lb + i * (Ub - Lb) / (p_.action_levels - 1);
  }
  return rng_.uniform(Lb, Ub);
}

// ---- clustering and prediction array -----------------------------------------------

void Agent::rule_action(int s, const double* x, double* out) const {
  const double* a = act_.data() + static_cast<std::size_t>(s) * na_;
  if (static_cast<ActionModel>(p_.action_model) == ActionModel::Constant) {
    std::copy(a, a + na_, out);
    return;
  }
  const double* w = W_.data() + static_cast<std::size_t>(s) * na_ * d_;
  for (int k = 0; k < na_; ++k) {
    double v = a[k];
    for (int i = 0; i < d_; ++i) v += w[k * d_ + i] * centred_input(s, x, i);
    out[k] = std::min(act_b_(k, 1), std::max(act_b_(k, 0), v));
  }
}

void Agent::cluster() {
  const int n = static_cast<int>(M_.size());
  Mact_.resize(static_cast<std::size_t>(n) * na_);
  Mraw_.resize(static_cast<std::size_t>(n) * na_);
  Mw_.resize(n);
  for (int j = 0; j < n; ++j) {
    const int s = M_[j];
    rule_action(s, x_.data(), &Mraw_[j * na_]);
    for (int k = 0; k < na_; ++k)
      Mact_[j * na_ + k] = (Mraw_[j * na_ + k] - act_b_(k, 0)) / (act_b_(k, 1) - act_b_(k, 0));
    Mw_[j] = num_[s];
  }
  double thr = p_.cluster_threshold;
  if (p_.action_levels >= 2)
    thr = 0.0;  // discrete actions: one action set per distinct action (XCS)
  else if (static_cast<Threshold>(p_.threshold_mode) == Threshold::Adaptive)
    thr = adaptive_threshold(Mact_.data(), Mw_.data(), n, na_, p_.cluster_threshold, p_.adaptive_k);
  last_.threshold = thr;
  nclusters_ = clusterer_.cut(Mact_.data(), n, na_, Mw_.data(), thr, link_, labels_.data());
}

void Agent::build_prediction_array() {
  pa_.assign(nclusters_, 0.0);
  pa_fsum_.assign(nclusters_, 0.0);
  scratch_.assign(nclusters_, 0.0);  // plain prediction sums, for clusters of zero fitness
  for (std::size_t j = 0; j < M_.size(); ++j) {
    const int s = M_[j], c = labels_[j];
    pa_[c] += pred_[s] * fit_[s];
    pa_fsum_[c] += fit_[s];
    scratch_[c] += pred_[s];
  }
  // Eq. 1; the unweighted mean where every fitness in the cluster is zero.
  for (int c = 0; c < nclusters_; ++c) {
    if (pa_fsum_[c] > 0.0) {
      pa_[c] /= pa_fsum_[c];
    } else {
      int members = 0;
      for (std::size_t j = 0; j < M_.size(); ++j) members += labels_[j] == c;
      pa_[c] = scratch_[c] / members;
    }
  }
}

int Agent::select_cluster(bool explore, Rng& rng) {
  if (nclusters_ == 1) return 0;
  const auto mode = static_cast<Exploration>(p_.exploration);
  if (explore && mode == Exploration::Epsilon && rng.uniform() < p_.epsilon)
    return static_cast<int>(rng.below(nclusters_));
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
  int best = 0;
  for (int c = 1; c < nclusters_; ++c)
    if (pa_[c] > pa_[best]) best = c;
  return best;
}

void Agent::apply_action(int c) {
  // Eq. 2, numerosity-weighted for macro-classifiers (or fitness-weighted).
  const bool by_fitness = static_cast<ActionWeight>(p_.action_weight) == ActionWeight::Fitness;
  A_.clear();
  std::fill(applied_.begin(), applied_.end(), 0.0);
  auto mean = [&](bool fitness) {
    std::fill(applied_.begin(), applied_.end(), 0.0);
    double w = 0.0;
    for (std::size_t j = 0; j < M_.size(); ++j) {
      if (labels_[j] != c) continue;
      const int s = M_[j];
      const double ws = fitness ? fit_[s] : num_[s];
      for (int k = 0; k < na_; ++k) applied_[k] += ws * Mraw_[j * na_ + k];
      w += ws;
    }
    if (w > 0.0)
      for (int k = 0; k < na_; ++k) applied_[k] /= w;
    return w > 0.0;
  };
  for (std::size_t j = 0; j < M_.size(); ++j)
    if (labels_[j] == c) A_.push_back(M_[j]);
  // Zero total fitness: the numerosity-weighted mean.
  if (!mean(by_fitness)) mean(false);
}

// ---- the step ----------------------------------------------------------------------

const double* Agent::act(const double* xin, bool explore, bool learn) {
  // Inputs are clipped to their declared bounds.
  double* x = x_.data();
  for (int i = 0; i < d_; ++i) x[i] = std::min(in_b_(i, 1), std::max(in_b_(i, 0), xin[i]));
  last_ = StepStats{};
  if (learn) ++t_;
  match(x);
  if (learn) {
    cover(x);
  } else if (M_.empty()) {
    nearest_match(x);
    last_.fallback = true;
  }
  if (M_.empty()) {
    // Only on an empty population at a test step: the centre of the action bounds.
    for (int k = 0; k < na_; ++k) applied_[k] = 0.5 * (act_b_(k, 0) + act_b_(k, 1));
    A_.clear();
    return applied_.data();
  }
  cluster();
  build_prediction_array();
  const int c = select_cluster(explore, learn ? rng_ : test_rng_);
  apply_action(c);
  if (explore && p_.action_noise > 0.0 && p_.action_levels < 2) {
    // Exploration around the chosen cluster's action, clipped to the bounds.
    Rng& r = learn ? rng_ : test_rng_;
    for (int k = 0; k < na_; ++k) {
      const double Lb = act_b_(k, 0), Ub = act_b_(k, 1);
      applied_[k] = std::min(Ub, std::max(Lb, applied_[k] + r.normal() * p_.action_noise * (Ub - Lb)));
    }
  }
  last_.match_size = static_cast<int>(M_.size());
  for (int s : M_) last_.match_numerosity += num_[s];
  last_.clusters = nclusters_;
  last_.action_set_size = static_cast<int>(A_.size());
  if (!learn) return applied_.data();

  // The current action set awaits reward(); keep it with slot generations.
  cur_.assign(A_.begin(), A_.end());
  cur_gen_.resize(cur_.size());
  for (std::size_t i = 0; i < cur_.size(); ++i) cur_gen_[i] = gen_[cur_[i]];
  has_cur_ = true;
  std::copy(applied_.begin(), applied_.end(), cur_applied_.begin());
  std::copy(x_.begin(), x_.end(), cur_x_.begin());
  if (static_cast<FitnessNiche>(p_.fitness_niche) == FitnessNiche::MatchSet) {
    cur_M_.assign(M_.begin(), M_.end());
    cur_M_gen_.resize(cur_M_.size());
    for (std::size_t i = 0; i < cur_M_.size(); ++i) cur_M_gen_[i] = gen_[cur_M_[i]];
  }
  // Multi-step credit of the previous action set: P = r_{-1} + gamma max PA.
  if (has_prev_) {
    double mx = pa_[0];
    for (int k = 1; k < nclusters_; ++k) mx = std::max(mx, pa_[k]);
    filter_valid(prev_, prev_gen_);
    credit(prev_, prev_reward_ + p_.gamma * mx, prev_applied_, prev_x_, prev_M_, prev_M_gen_);
    has_prev_ = false;
    prev_.clear();
    prev_gen_.clear();
  }
  return applied_.data();
}

void Agent::reward(double r, bool done) {
  if (!has_cur_) throw std::logic_error("reward() needs a preceding act(..., learn=True)");
  if (!std::isfinite(r)) throw std::invalid_argument("reward must be finite");
  filter_valid(cur_, cur_gen_);
  if (done || p_.gamma == 0.0) {
    credit(cur_, r, cur_applied_, cur_x_, cur_M_, cur_M_gen_);
    has_prev_ = false;
    prev_.clear();
    prev_gen_.clear();
  } else {
    prev_.assign(cur_.begin(), cur_.end());
    prev_gen_.resize(prev_.size());
    for (std::size_t i = 0; i < prev_.size(); ++i) prev_gen_[i] = gen_[prev_[i]];
    prev_reward_ = r;
    prev_applied_ = cur_applied_;
    prev_x_ = cur_x_;
    prev_M_.assign(cur_M_.begin(), cur_M_.end());
    prev_M_gen_.assign(cur_M_gen_.begin(), cur_M_gen_.end());
    has_prev_ = true;
  }
  has_cur_ = false;
  cur_.clear();
  cur_gen_.clear();
}

void Agent::predict(const double* X, int n, double* out) {
  for (int i = 0; i < n; ++i) {
    const double* a = act(X + static_cast<std::size_t>(i) * d_, false, false);
    std::copy(a, a + na_, out + static_cast<std::size_t>(i) * na_);
  }
}

// ---- credit: update, subsumption, GA -----------------------------------------------

void Agent::credit(std::vector<int>& set, double payoff, const std::vector<double>& applied,
                   const std::vector<double>& x, std::vector<int>& niche,
                   const std::vector<std::uint32_t>& niche_gen) {
  if (set.empty()) return;
  const bool by_match = static_cast<FitnessNiche>(p_.fitness_niche) == FitnessNiche::MatchSet;
  if (by_match) filter_valid(niche, niche_gen);
  // Discrete actions (XCSR) stay on their levels: no action update.
  const bool cacla = static_cast<ActionUpdate>(p_.action_update) == ActionUpdate::Cacla &&
                     p_.action_levels < 2;
  if (cacla) {
    pre_pred_.resize(set.size());
    for (std::size_t j = 0; j < set.size(); ++j) pre_pred_[j] = pred_[set[j]];
  }
  update_set(set, payoff, by_match ? &niche : nullptr);
  if (cacla) move_actions(set, payoff, applied, x);
  if (p_.set_subsumption) do_action_set_subsumption(set);
  run_ga(set);
}

double Agent::accuracy(int s) const {
  if (err_[s] < p_.epsilon_0) return 1.0;
  if (static_cast<Table2>(p_.table2) == Table2::Paper)
    return p_.beta * std::pow(err_[s] / p_.epsilon_0, -p_.gamma);
  return p_.alpha * std::pow(err_[s] / p_.epsilon_0, -p_.nu);
}

void Agent::update_set(const std::vector<int>& set, double P, const std::vector<int>* niche) {
  const bool paper = static_cast<Table2>(p_.table2) == Table2::Paper;
  double ns = 0.0;
  for (int s : set) ns += num_[s];
  // Prediction, then error (with the updated prediction), then the set-size estimate;
  // learning rate 1/exp while exp < 1/beta (MAM), beta afterwards.
  for (int s : set) {
    exp_[s] += 1.0;
    const double lr = exp_[s] < 1.0 / p_.beta ? 1.0 / exp_[s] : p_.beta;
    pred_[s] += lr * (P - pred_[s]);
    const double dev = paper ? (P - pred_[s]) : std::fabs(P - pred_[s]);
    err_[s] += lr * (dev - err_[s]);
    as_[s] += lr * (ns - as_[s]);
  }
  // Accuracy and fitness sharing (no MAM for fitness), over the set or its match set.
  auto share_weight = [&](int s) { return paper ? accuracy(s) : accuracy(s) * num_[s]; };
  double ksum = 0.0;
  scratch_.resize(set.size());
  for (std::size_t j = 0; j < set.size(); ++j) {
    scratch_[j] = share_weight(set[j]);
    if (!niche) ksum += scratch_[j];
  }
  if (niche)
    for (int s : *niche) ksum += share_weight(s);
  // Accuracies that all underflow to 0 share equally (fitness stays finite).
  const bool flat = !(ksum > 0.0);
  for (std::size_t j = 0; j < set.size(); ++j) {
    const int s = set[j];
    const double share = flat ? 1.0 / static_cast<double>(set.size()) : scratch_[j] / ksum;
    fit_[s] += p_.beta * (share - fit_[s]);
  }
}

void Agent::move_actions(const std::vector<int>& set, double payoff,
                         const std::vector<double>& applied, const std::vector<double>& x) {
  // CACLA: a rule whose prediction the payoff beat moves its action at x toward the
  // applied one; linear actions by normalised least mean squares on z = (1, x - c).
  // Re-indexed, since the gene index hashes actions.
  const bool linear = static_cast<ActionModel>(p_.action_model) == ActionModel::Linear;
  double* out = genes1_.data();  // scratch, n_actions values
  for (std::size_t j = 0; j < set.size(); ++j) {
    const int s = set[j];
    if (!(payoff > pre_pred_[j])) continue;
    rule_action(s, x.data(), out);
    double zz = 1.0;
    if (linear)
      for (int i = 0; i < d_; ++i) zz += centred_input(s, x.data(), i) * centred_input(s, x.data(), i);
    index_remove(s);
    for (int k = 0; k < na_; ++k) {
      const double step = p_.beta_action * (applied[k] - out[k]) / zz;
      double& a = act_[s * na_ + k];
      a = std::min(act_b_(k, 1), std::max(act_b_(k, 0), a + step));
      if (linear)
        for (int i = 0; i < d_; ++i)
          W_[(static_cast<std::size_t>(s) * na_ + k) * d_ + i] += step * centred_input(s, x.data(), i);
    }
    index_add(s);
  }
}

bool Agent::ga_due() const { return ga_due_for(A_); }

bool Agent::ga_due_for(const std::vector<int>& set) const {
  if (set.empty()) return false;
  if (static_cast<GaTrigger>(p_.ga_trigger) == GaTrigger::Periodic)
    return static_cast<double>(t_ - last_ga_) >= p_.theta_ga;
  double tsn = 0.0, n = 0.0;
  for (int s : set) {
    tsn += ts_[s] * num_[s];
    n += num_[s];
  }
  return static_cast<double>(t_) - tsn / n > p_.theta_ga;
}

void Agent::gene_vector(int s, double* g) const {
  for (int i = 0; i < d_; ++i) {
    g[2 * i] = g1_[i * cap_ + s];
    g[2 * i + 1] = g2_[i * cap_ + s];
  }
  for (int k = 0; k < na_; ++k) g[2 * d_ + k] = act_[s * na_ + k];
}

void Agent::run_ga(std::vector<int>& set) {
  // Trigger: XCS time stamps (default) or every theta_ga steps (the paper's wording).
  if (!ga_due_for(set)) return;
  last_ga_ = t_;
  ++last_.ga_runs;
  for (int s : set) ts_[s] = static_cast<double>(t_);

  // Parent selection.
  auto pick = [&]() -> int {
    if (static_cast<Selection>(p_.selection) == Selection::Tournament) {
      // Each micro-classifier enters with probability tau; best fitness per micro wins.
      int best = -1;
      double bf = -1.0;
      while (best < 0) {
        for (int s : set) {
          bool in = false;
          for (int k = 0; k < num_[s] && !in; ++k) in = rng_.uniform() < p_.tau;
          if (in && fit_[s] / num_[s] > bf) {
            bf = fit_[s] / num_[s];
            best = s;
          }
        }
      }
      return best;
    }
    double total = 0.0;
    for (int s : set) total += fit_[s];
    if (total <= 0.0) return set[rng_.below(set.size())];
    double r = rng_.uniform() * total;
    for (int s : set) {
      r -= fit_[s];
      if (r < 0.0) return s;
    }
    return set.back();
  };
  const int p1 = pick(), p2 = pick();
  const std::size_t nw = static_cast<std::size_t>(na_) * d_;
  std::copy_n(W_.begin() + p1 * nw, nw, wbuf1_.begin());
  std::copy_n(W_.begin() + p2 * nw, nw, wbuf2_.begin());
  const int L = 2 * d_ + na_;
  double* c1 = genes1_.data();
  double* c2 = genes2_.data();
  gene_vector(p1, c1);
  gene_vector(p2, c2);
  double pr1 = pred_[p1], pr2 = pred_[p2];
  double er1 = err_[p1], er2 = err_[p2];
  double f1 = fit_[p1] / num_[p1], f2 = fit_[p2] / num_[p2];
  // Two-point crossover over condition and action genes.
  if (rng_.uniform() < p_.chi) {
    std::uint64_t a = rng_.below(L + 1), b = rng_.below(L + 1);
    if (a > b) std::swap(a, b);
    for (std::uint64_t g = a; g < b; ++g) std::swap(c1[g], c2[g]);
    pr1 = pr2 = 0.5 * (pred_[p1] + pred_[p2]);
    er1 = er2 = 0.5 * (err_[p1] + err_[p2]);
    f1 = f2 = 0.5 * (fit_[p1] / num_[p1] + fit_[p2] / num_[p2]);
  }
  // Mutation: each gene moves by U(-m, m) of its range with probability mu, clamped.
  auto mutate = [&](double* g) {
    for (int i = 0; i < d_; ++i) {
      const double Lb = in_b_(i, 0), Ub = in_b_(i, 1), R = Ub - Lb;
      for (int h = 0; h < 2; ++h) {
        if (rng_.uniform() >= p_.mu) continue;
        double& v = g[2 * i + h];
        v += rng_.uniform(-p_.m, p_.m) * R;
        if (cond_ == Condition::CenterSpread && h == 1)
          v = std::min(R, std::max(0.0, v));
        else
          v = std::min(Ub, std::max(Lb, v));
      }
    }
    for (int k = 0; k < na_; ++k) {
      if (rng_.uniform() >= p_.mu) continue;
      const double Lb = act_b_(k, 0), Ub = act_b_(k, 1);
      double& v = g[2 * d_ + k];
      if (p_.action_levels >= 2) {
        // Discrete actions: another level, uniformly.
        const double step = (Ub - Lb) / (p_.action_levels - 1);
        const int cur = static_cast<int>(std::lround((v - Lb) / step));
        int nxt = static_cast<int>(rng_.below(p_.action_levels - 1));
        if (nxt >= cur) ++nxt;
        v = nxt == p_.action_levels - 1 ? Ub : Lb + nxt * step;
      } else {
        v = std::min(Ub, std::max(Lb, v + rng_.uniform(-p_.m_action, p_.m_action) * (Ub - Lb)));
      }
    }
  };
  mutate(c1);
  mutate(c2);
  double* kids[2] = {c1, c2};
  const double kp[2] = {pr1, pr2}, ke[2] = {er1, er2}, kf[2] = {0.1 * f1, 0.1 * f2};
  for (int c = 0; c < 2; ++c) {
    double* g = kids[c];
    for (int i = 0; i < d_; ++i) {
      child_cond1_[i] = g[2 * i];
      child_cond2_[i] = g[2 * i + 1];
    }
    insert_child(child_cond1_.data(), child_cond2_.data(), g + 2 * d_,
                 c == 0 ? wbuf1_.data() : wbuf2_.data(), kp[c], ke[c], kf[c]);
  }
  delete_until_fits();
}

int Agent::insert_child(const double* g1, const double* g2, const double* a, const double* w,
                        double p, double e, double f) {
  // Stage the child in a free slot to compare it with the population.
  const int s = alloc_slot();
  set_genes(s, g1, g2);
  for (int k = 0; k < na_; ++k) act_[s * na_ + k] = a[k];
  std::copy_n(w, na_ * d_, W_.begin() + static_cast<std::size_t>(s) * na_ * d_);
  index_add(s);
  pred_[s] = p;
  err_[s] = e;
  fit_[s] = f;
  exp_[s] = 0.0;
  ts_[s] = static_cast<double>(t_);
  as_[s] = 1.0;
  num_[s] = 1;
  ++micro_;
  // The staged child is dropped and q gains a micro-classifier instead.
  auto absorb = [&](int q) {
    --micro_;
    num_[s] = 0;
    free_slot(s);
    ++num_[q];
    ++micro_;
    return q;
  };
  // GA subsumption: an accurate, experienced, more general rule of the same action
  // cluster in the credited set absorbs the child.
  if (p_.ga_subsumption) {
    int best = -1;
    for (int q : A_) {
      if (q == s || !alive_[q]) continue;
      if (could_subsume(q) && more_general(q, s) && same_action(q, s)) {
        best = q;
        break;
      }
    }
    if (best >= 0) return absorb(best);
  }
  // An identical macro-classifier (the lowest such slot) gains numerosity instead.
  int same = -1;
  for (int q = hhead_[hval_[s] & (hhead_.size() - 1)]; q >= 0; q = hnext_[q])
    if (q != s && hval_[q] == hval_[s] && same_genes(q, s) && (same < 0 || q < same)) same = q;
  if (same >= 0) return absorb(same);
  return s;
}

bool Agent::could_subsume(int s) const {
  return exp_[s] > p_.theta_sub && err_[s] < p_.epsilon_0;
}

bool Agent::more_general(int g, int s) const {
  bool strictly = false;
  for (int i = 0; i < d_; ++i) {
    const double lg = lo_[i * cap_ + g], hg = hi_[i * cap_ + g];
    const double ls = lo_[i * cap_ + s], hs = hi_[i * cap_ + s];
    if (lg > ls || hg < hs) return false;
    if (lg < ls || hg > hs) strictly = true;
  }
  return strictly;
}

double Agent::scaled_action_distance(int a, int b) const {
  double d2 = 0.0;
  for (int k = 0; k < na_; ++k) {
    const double e = (act_[a * na_ + k] - act_[b * na_ + k]) / (act_b_(k, 1) - act_b_(k, 0));
    d2 += e * e;
  }
  return std::sqrt(d2);
}

bool Agent::same_action(int a, int b) const {
  return scaled_action_distance(a, b) <= p_.cluster_threshold;
}

void Agent::do_action_set_subsumption(std::vector<int>& set) {
  // The most general accurate, experienced rule absorbs every more specific one.
  int best = -1;
  double best_vol = -1.0;
  for (int s : set) {
    if (!could_subsume(s)) continue;
    double vol = 0.0;
    for (int i = 0; i < d_; ++i)
      vol += (hi_[i * cap_ + s] - lo_[i * cap_ + s]) / (in_b_(i, 1) - in_b_(i, 0));
    if (vol > best_vol) {
      best_vol = vol;
      best = s;
    }
  }
  if (best < 0) return;
  std::size_t w = 0;
  for (std::size_t j = 0; j < set.size(); ++j) {
    const int s = set[j];
    if (s != best && more_general(best, s)) {
      num_[best] += num_[s];
      num_[s] = 0;
      free_slot(s);
    } else {
      set[w++] = s;
    }
  }
  set.resize(w);
}

// ---- deletion ----------------------------------------------------------------------

double Agent::mean_fitness() const {
  double fsum = 0.0;
  for (int q = 0; q < hw_; ++q) fsum += fit_[q];  // 0 in free slots
  return fsum / micro_;
}

double Agent::vote(int q, double fbar, bool experienced_only) const {
  const double fm = fit_[q] / num_[q];
  if (static_cast<Deletion>(p_.deletion) == Deletion::Paper) {
    // The paper's variant: low fitness, among exp > theta_del when there are such rules.
    if (experienced_only && !(exp_[q] > p_.theta_del)) return 0.0;
    return num_[q] / std::max(fm, 1e-12);
  }
  double v = as_[q] * num_[q];
  if (exp_[q] > p_.theta_del && fm < p_.delta * fbar) v *= fbar / std::max(fm, 1e-300);
  return v;
}

double Agent::deletion_vote(int s) const {
  if (!alive_[s]) return 0.0;
  return vote(s, mean_fitness(), false);
}

void Agent::delete_until_fits() {
  const bool paper = static_cast<Deletion>(p_.deletion) == Deletion::Paper;
  while (micro_ > p_.N) {
    const double fbar = mean_fitness();
    bool experienced_only = false;
    if (paper)
      for (int q = 0; q < hw_ && !experienced_only; ++q)
        experienced_only = alive_[q] && exp_[q] > p_.theta_del;
    // The rule just inserted by covering is spared, unless it is the only one.
    const int spared = protect_ >= 0 && alive_count_ > 1 ? protect_ : -1;
    double total = 0.0;
    scratch_.resize(cap_);
    double* v = scratch_.data();
    if (paper) {
      for (int q = 0; q < hw_; ++q) {
        v[q] = alive_[q] && q != spared ? vote(q, fbar, experienced_only) : 0.0;
        total += v[q];
      }
    } else {
      // vote() inlined: dead slots have numerosity 0, so as * n is 0 there; the
      // fitness factor needs a division only for experienced rules.
      const double dfbar = p_.delta * fbar;
      for (int q = 0; q < hw_; ++q) {
        double vq = as_[q] * num_[q];
        if (exp_[q] > p_.theta_del && num_[q] > 0) {
          const double fm = fit_[q] / num_[q];
          if (fm < dfbar) vq *= fbar / std::max(fm, 1e-300);
        }
        v[q] = q != spared ? vq : 0.0;
        total += v[q];
      }
    }
    int victim = -1;
    if (total > 0.0) {
      double r = rng_.uniform() * total;
      for (int q = 0; q < hw_; ++q) {
        if (v[q] <= 0.0) continue;
        victim = q;
        r -= v[q];
        if (r < 0.0) break;
      }
    } else {
      for (int q = 0; q < hw_ && victim < 0; ++q)
        if (alive_[q] && q != protect_) victim = q;
      if (victim < 0) victim = protect_;
    }
    remove_micro(victim);
    ++last_.deleted;
  }
}

}  // namespace xcsrr
