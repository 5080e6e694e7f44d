// SPDX-License-Identifier: MIT
#include "xcsrr/agent.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace xcsrr {

void check_bounds(const Eigen::MatrixX2d& b, const char* what) {
  if (b.rows() < 1) throw std::invalid_argument(std::string(what) + " must have at least one row");
  for (int i = 0; i < b.rows(); ++i) {
    if (!std::isfinite(b(i, 0)) || !std::isfinite(b(i, 1)))
      throw std::invalid_argument(std::string(what) + " must be finite (row " + std::to_string(i) +
                                  ")");
    if (!(std::fabs(b(i, 0)) <= kMaxBound && std::fabs(b(i, 1)) <= kMaxBound))
      throw std::invalid_argument(std::string(what) + " must lie within [-1e100, 1e100] (row " +
                                  std::to_string(i) + ")");
    if (!(b(i, 0) < b(i, 1)))
      throw std::invalid_argument(std::string(what) + " need low < high (row " + std::to_string(i) +
                                  ")");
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
  rng_.reseed(seed);
  std::uint64_t z = seed ^ 0x5deece66dULL;
  test_rng_.reseed(Rng::splitmix64(z));
  allocate();
  clear();
}

void Agent::GaWork::allocate(int d, int na) {
  for (auto* v : {&genes1, &genes2}) v->assign(2 * d + na, 0.0);
  for (auto* v : {&child_cond1, &child_cond2, &cen1, &cen2, &cenc}) v->assign(d, 0.0);
  for (auto* v : {&wbuf1, &wbuf2}) v->assign(static_cast<std::size_t>(na + 1) * d + 1, 0.0);
}

void Agent::CoverWork::allocate(int d, int na) {
  for (auto* v : {&g1, &g2}) v->assign(d, 0.0);
  for (auto* v : {&act, &cand}) v->assign(na, 0.0);
}

void Agent::PendingCredit::allocate(int d, int na, int cap, int credit_window, bool by_match) {
  for (auto* v : {&prev_x, &cur_x}) v->assign(d, 0.0);
  for (auto* v : {&prev_applied, &cur_applied}) v->assign(na, 0.0);
  for (auto* v : {&prev, &cur, &prev_M, &cur_M}) v->reserve(cap);
  for (auto* v : {&prev_gen, &cur_gen, &prev_M_gen, &cur_M_gen}) v->reserve(cap);
  window.assign(credit_window > 1 ? credit_window : 0);
  for (WindowSet& e : window.slots()) {
    e.set.reserve(cap);
    e.gen.reserve(cap);
    e.applied.assign(na, 0.0);
    e.x.assign(d, 0.0);
    if (by_match) {
      e.M.reserve(cap);
      e.M_gen.reserve(cap);
    }
  }
}

void Agent::PendingCredit::clear() {
  for (auto* v : {&prev, &cur, &prev_M, &cur_M}) v->clear();
  for (auto* v : {&prev_gen, &cur_gen, &prev_M_gen, &cur_M_gen}) v->clear();
  has_prev = has_cur = false;
  window.clear();
}

void Agent::allocate() {
  pop_.allocate(Population::capacity_for(p_.N), d_, na_, p_.condition);
  // Work buffers: every per-step set fits in the capacity, so a step allocates nothing.
  Mraw_.reserve(static_cast<std::size_t>(pop_.cap) * na_);
  centred_.assign(d_, 0.0);
  rls_work_.assign(2 * static_cast<std::size_t>(d_ + 1), 0.0);
  nlms_z_.assign(d_, 0.0);
  nlms_gain_.assign(d_, 0.0);
  rule_act_.assign(na_, 0.0);
  eq2_num_.assign(na_, 0.0);
  M_.reserve(pop_.cap);
  Mact_.reserve(static_cast<std::size_t>(pop_.cap) * na_);
  Mw_.reserve(pop_.cap);
  labels_.assign(pop_.cap, 0);
  pa_.reserve(pop_.cap);
  pa_fsum_.reserve(pop_.cap);
  choice_.reserve(pop_.cap);
  A_.reserve(pop_.cap);
  applied_.assign(na_, 0.0);
  pre_pred_.reserve(pop_.cap);
  own_pay_.reserve(pop_.cap);
  own_trust_.reserve(pop_.cap);
  local_u_.assign(na_, 0.0);
  local_m_.assign(na_, 0.0);
  local_g_.assign(na_ + 1, 0.0);
  own_act_.reserve(static_cast<std::size_t>(pop_.cap) * na_);
  set_in_.reserve(pop_.cap, d_);
  if (p_.action_credit == ActionCredit::Local)
    pop_.pgrad.assign(static_cast<std::size_t>(pop_.cap) * ((na_ + 1) * (d_ + 1) + 3), 0.0);
  if (p_.m_adapt > 0.0) pop_.mstep.assign(pop_.cap, p_.m);
  x_.assign(d_, 0.0);
  mbuf_.assign(pop_.cap, 0);
  clusterer_.reserve(pop_.cap, na_);
  pa_plain_.reserve(pop_.cap);
  share_.reserve(pop_.cap);
  cf_.rule_acts.reserve(static_cast<std::size_t>(pop_.cap) * na_);
  votes_.assign(pop_.cap, 0.0);
  ga_.allocate(d_, na_);
  cover_.allocate(d_, na_);
  // The n-step window: credit_window, or where gamma > 0 and it is 1, q_window (run through
  // exploration: no cut).
  window_ = p_.credit_window > 1 ? p_.credit_window : (p_.gamma != 0.0 ? p_.q_window : 1);
  window_cut_ = p_.credit_window > 1;
  pending_.allocate(d_, na_, pop_.cap, window_, p_.fitness_niche == FitnessNiche::MatchSet);
}

void Agent::clear() {
  pop_.clear();
  pending_.clear();
  cf_.waiting.clear();
  payoff_seen_ = payoff_two_ = false;  // the payoff range is learned with the rules
  bootstrap_seen_ = false;
  payoff_lo_ = payoff_hi_ = 0.0;
  M_.clear();
  A_.clear();
  nclusters_ = 0;
}

int Agent::insert(const double* g1, const double* g2, const double* action, double prediction,
                  double error, double fitness, double experience, double time_stamp,
                  double set_size, int numerosity) {
  if (numerosity < 1) throw std::invalid_argument("numerosity must be >= 1");
  if (numerosity > p_.N) throw std::invalid_argument("numerosity must be <= N");
  const int s = pop_.alloc_slot();
  if (protect_ == -2) protect_ = s;
  pop_.set_genes(s, g1, g2);
  for (int k = 0; k < na_; ++k)
    pop_.act[s * na_ + k] = std::min(act_b_(k, 1), std::max(act_b_(k, 0), action[k]));
  std::fill_n(pop_.W.begin() + static_cast<std::size_t>(s) * na_ * d_, na_ * d_, 0.0);
  std::fill_n(pop_.V.begin() + static_cast<std::size_t>(s) * d_, d_, 0.0);
  reset_gain(s);
  reset_payoff_model(s);
  pop_.index_add(s);
  pop_.pred[s] = prediction;
  pop_.Q[s] = prediction;
  pop_.best[s] = 1.0;
  if (!pop_.mstep.empty()) pop_.mstep[s] = p_.m;
  pop_.err[s] = error;
  pop_.fit[s] = fitness;
  pop_.exp[s] = experience;
  pop_.ts[s] = time_stamp;
  pop_.as[s] = set_size;
  pop_.num[s] = numerosity;
  pop_.micro += numerosity;
  // Keep the population within N; the new rule may itself be the victim.
  delete_until_fits();
  return pop_.alive[s] ? s : -1;
}

// ---- the step ----------------------------------------------------------------------

const double* Agent::act(const double* xin, bool explore, bool learn) {
  if (learn)
    cf_.waiting.clear();  // a learning act cancels the decisions awaiting counterfactual credit
  return decide(xin, explore, learn);
}

const double* Agent::decide(const double* xin, bool explore, bool learn) {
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
  build_prediction_array(!learn);
  if (p_.cluster_merge > 0.0) merge_clusters(!learn);
  if (learn && p_.best_action_deletion > 0.0) update_best_action();
  const int c = select_cluster(explore, learn ? rng_ : test_rng_);
  chosen_ = c;
  apply_action(c);
  // edge_step: only where payoffs bootstrap (multi-step credit), at learning decisions
  // that take the best cluster, for continuous actions (discrete ones stay on their levels).
  if (p_.edge_step > 0.0 && learn && bootstrap_seen_ && p_.action_levels < 2 && nclusters_ > 1 &&
      c == greedy_cluster())
    edge_step(c);
  bool noisy = explore && p_.action_noise > 0.0 && p_.action_levels < 2;
  if (noisy && p_.noise_share < 1.0) noisy = (learn ? rng_ : test_rng_).uniform() < p_.noise_share;
  // noise_steps = greedy: a random explore draw other than the best cluster applies that
  // cluster's mean as it is, so that its payoff measures its own action.
  if (noisy && p_.noise_steps == NoiseSteps::Greedy) noisy = c == greedy_cluster();
  if (learn) pending_.cur_noisy = noisy;
  if (learn) pending_.cur_weight = choice_weight_;
  if (noisy) {
    // Exploration around the chosen cluster's action, clipped to the bounds.
    Rng& r = learn ? rng_ : test_rng_;
    for (int k = 0; k < na_; ++k) {
      const double Lb = act_b_(k, 0), Ub = act_b_(k, 1);
      applied_[k] =
          std::min(Ub, std::max(Lb, applied_[k] + r.normal() * p_.action_noise * (Ub - Lb)));
    }
  }
  last_.match_size = static_cast<int>(M_.size());
  for (int s : M_) last_.match_numerosity += pop_.num[s];
  last_.clusters = nclusters_;
  last_.action_set_size = static_cast<int>(A_.size());
  if (!learn) return applied_.data();

  hold_pending();
  return applied_.data();
}

void Agent::hold_pending() {
  // The current action set awaits reward(); keep it with slot generations.
  pending_.cur.assign(A_.begin(), A_.end());
  pending_.cur_gen.resize(pending_.cur.size());
  for (std::size_t i = 0; i < pending_.cur.size(); ++i)
    pending_.cur_gen[i] = pop_.gen[pending_.cur[i]];
  pending_.has_cur = true;
  std::copy(applied_.begin(), applied_.end(), pending_.cur_applied.begin());
  std::copy(x_.begin(), x_.end(), pending_.cur_x.begin());
  // The set's match set: the niche of fitness sharing (fitness_niche = match_set) or the
  // GA's mates (mate_trust; with mate_binary only while the payoff is binary: it stays not
  // binary once a third value was seen).
  if (p_.fitness_niche == FitnessNiche::MatchSet || mates_possible()) {
    pending_.cur_M.assign(M_.begin(), M_.end());
    pending_.cur_M_gen.resize(pending_.cur_M.size());
    for (std::size_t i = 0; i < pending_.cur_M.size(); ++i)
      pending_.cur_M_gen[i] = pop_.gen[pending_.cur_M[i]];
  } else {
    pending_.cur_M.clear();
    pending_.cur_M_gen.clear();
  }
  // n-step credit with gamma > 0: a set with credit_window rewards bootstraps on this
  // state's max PA, and every pending set does where this decision's cluster predicts
  // more than credit_cut error thresholds below the best (0: any non-greedy decision,
  // Watkins's n-step Q, whose returns are the greedy policy's).
  const double mx = *std::max_element(pa_.begin(), pa_.begin() + nclusters_);  // max PA
  pending_.cur_gap = mx - pa_[chosen_];
  if (pending_.window.capacity() > 0 && p_.gamma != 0.0) {
    const bool cut = window_cut_ && pa_[chosen_] < mx - p_.credit_cut * epsilon_threshold();
    while (pending_.window.size() > 0 && (cut || pending_.window[0].count >= window_))
      credit_oldest(&mx);
    // advantage: a window that runs on through this decision adds gamma^k (1 - advantage)
    // times its gap (k the window's rewards so far), so that its return is the one the
    // one-step payoff r + gamma max PA - advantage gap unrolls to along the decisions taken.
    if (p_.advantage > 0.0)
      for (int i = 0; i < pending_.window.size(); ++i) {
        WindowSet& e = pending_.window[i];
        e.sum += std::pow(p_.gamma, e.count) * (1.0 - p_.advantage) * pending_.cur_gap;
      }
  }
  // Multi-step credit of the previous action set: P = r_{-1} + gamma max PA.
  if (pending_.has_prev) {
    pop_.filter_valid(pending_.prev, pending_.prev_gen);
    credit_weight_ = pending_.prev_weight;
    bootstrap_seen_ = true;
    credit_bootstrap_ = true;
    credit(pending_.prev_noisy, pending_.prev,
           pending_.prev_reward + p_.gamma * mx - p_.advantage * pending_.prev_gap,
           pending_.prev_applied, pending_.prev_x, pending_.prev_M, pending_.prev_M_gen);
    pending_.has_prev = false;
    pending_.prev.clear();
    pending_.prev_gen.clear();
  }
}

void Agent::reward(double r, bool done) {
  if (!pending_.has_cur) throw std::logic_error("reward() needs a preceding act(..., learn=True)");
  if (!(std::fabs(r) <= kMaxReward))
    throw std::invalid_argument("reward must be finite with |r| <= 1e100");
  pop_.filter_valid(pending_.cur, pending_.cur_gen);
  if (pending_.window.capacity() > 0) {
    // n-step credit: the new set joins the window; every pending set receives r (gamma >
    // 0: discounted by its age); a set with credit_window rewards is credited with their
    // mean (gamma = 0) or, at the next act, with their discounted sum plus gamma^W max PA
    // there; when the episode ends every set is credited with what it has, oldest first.
    add_window_reward(r);
    while (pending_.window.size() > 0 &&
           (done || (p_.gamma == 0.0 && pending_.window[0].count >= window_)))
      credit_oldest(nullptr);
  } else if (done || p_.gamma == 0.0) {
    credit_weight_ = pending_.cur_weight;
    credit(pending_.cur_noisy, pending_.cur, r, pending_.cur_applied, pending_.cur_x,
           pending_.cur_M, pending_.cur_M_gen);
    pending_.has_prev = false;
    pending_.prev.clear();
    pending_.prev_gen.clear();
  } else {
    pending_.prev.assign(pending_.cur.begin(), pending_.cur.end());
    pending_.prev_gen.resize(pending_.prev.size());
    for (std::size_t i = 0; i < pending_.prev.size(); ++i)
      pending_.prev_gen[i] = pop_.gen[pending_.prev[i]];
    pending_.prev_reward = r;
    pending_.prev_noisy = pending_.cur_noisy;
    pending_.prev_weight = pending_.cur_weight;
    pending_.prev_gap = pending_.cur_gap;
    pending_.prev_applied = pending_.cur_applied;
    pending_.prev_x = pending_.cur_x;
    pending_.prev_M.assign(pending_.cur_M.begin(), pending_.cur_M.end());
    pending_.prev_M_gen.assign(pending_.cur_M_gen.begin(), pending_.cur_M_gen.end());
    pending_.has_prev = true;
  }
  pending_.has_cur = false;
  pending_.cur.clear();
  pending_.cur_gen.clear();
}

int Agent::counterfactual_act(const double* xin, int keep, bool actions) {
  if (pending_.window.capacity() > 0 || p_.gamma != 0.0)
    throw std::invalid_argument("counterfactual credit needs gamma = 0 and credit_window 1");
  if (keep < 1) throw std::invalid_argument("keep must be >= 1");
  all_actions_ = true;       // every rule's action at x, for the clusters' actions below
  decide(xin, false, true);  // covering, the clusters, the greedy choice; pending_.has_cur is set
  all_actions_ = false;
  pending_.has_cur = false;
  const int K = nclusters_;
  if (K == 0) return 0;
  while (cf_.waiting.size() >= keep)
    cf_.waiting.pop_front();  // the oldest waiting ones are dropped
  Waiting& e = cf_.waiting.push_back();
  e.K = K;
  e.ready = false;
  e.act.assign(static_cast<std::size_t>(K) * na_, 0.0);
  e.probe.assign(static_cast<std::size_t>(K) * na_, 0.0);
  if (static_cast<int>(e.sets.size()) < K) {
    e.sets.resize(K);
    e.gen.resize(K);
  }
  for (int c = 0; c < K; ++c) {
    e.sets[c].clear();
    e.gen[c].clear();
  }
  for (std::size_t j = 0; j < M_.size(); ++j) {
    e.sets[labels_[j]].push_back(M_[j]);
    e.gen[labels_[j]].push_back(pop_.gen[M_[j]]);
  }
  // The exploration noise of each probe; the rules' actions at x, cluster by cluster.
  e.noise.resize(static_cast<std::size_t>(K) * na_);
  for (double& v : e.noise) v = p_.action_noise > 0.0 ? rng_.normal() : 0.0;
  e.x.assign(x_.begin(), x_.end());
  if (actions) {
    cf_.rule_acts.resize(M_.size() * na_);
    std::vector<int>& at = cf_.start;
    at.assign(K + 1, 0);
    for (std::size_t j = 0; j < M_.size(); ++j) ++at[labels_[j] + 1];
    for (int c = 0; c < K; ++c) at[c + 1] += at[c];
    for (std::size_t j = 0; j < M_.size(); ++j)
      std::copy_n(&Mraw_[j * na_], na_, &cf_.rule_acts[(at[labels_[j]]++) * na_]);
    counterfactual_actions(e, cf_.rule_acts.data());
  }
  e.chosen = chosen_;
  if (p_.fitness_niche == FitnessNiche::MatchSet) {
    e.M.assign(pending_.cur_M.begin(), pending_.cur_M.end());
    e.M_gen.assign(pending_.cur_M_gen.begin(), pending_.cur_M_gen.end());
  }
  return K;
}

void Agent::counterfactual_actions(Waiting& e, const double* ea) {
  // Each cluster's action (Eq. 2 over its rules' actions, the rows of ea in order), then
  // its probe.
  const double* r = ea;
  for (int c = 0; c < e.K; ++c) {
    const std::vector<int>& set = e.sets[c];
    if (set.empty()) continue;
    double* a = &e.act[static_cast<std::size_t>(c) * na_];
    eq2_action(
        [&](auto&& f) {
          for (int s : set) {
            f(s, r);
            r += na_;
          }
        },
        a);
    for (int k = 0; k < na_; ++k) {
      const double Lb = act_b_(k, 0), Ub = act_b_(k, 1);
      e.probe[c * na_ + k] =
          p_.action_noise > 0.0
              ? std::min(Ub,
                         std::max(Lb, a[k] + e.noise[c * na_ + k] * p_.action_noise * (Ub - Lb)))
              : a[k];
    }
  }
  e.ready = true;
}

int Agent::refresh_counterfactual() {
  if (cf_.waiting.size() == 0)
    throw std::logic_error("refresh_counterfactual() needs a waiting counterfactual_act()");
  Waiting& e = cf_.waiting[0];
  std::size_t n = 0;
  for (int c = 0; c < e.K; ++c) {
    pop_.filter_valid(e.sets[c], e.gen[c]);
    n += e.sets[c].size();
  }
  cf_.rule_acts.resize(n * na_);
  double* r = cf_.rule_acts.data();
  for (int c = 0; c < e.K; ++c)
    for (int s : e.sets[c]) {
      rule_action(s, e.x.data(), r);
      r += na_;
    }
  counterfactual_actions(e, cf_.rule_acts.data());
  return e.K;
}

void Agent::reward_counterfactual(const double* plain, const double* probe) {
  if (cf_.waiting.size() == 0)
    throw std::logic_error("reward_counterfactual() needs a preceding counterfactual_act()");
  Waiting& e = cf_.waiting[0];
  if (!e.ready)
    throw std::logic_error("the waiting decision's actions were left to refresh_counterfactual()");
  const int K = e.K;
  for (int c = 0; c < K; ++c)
    if (!(std::fabs(plain[c]) <= kMaxReward) || !(std::fabs(probe[c]) <= kMaxReward))
      throw std::invalid_argument("payoffs must be finite with |r| <= 1e100");
  cf_.waiting.pop_front();
  const bool cacla = p_.action_update == ActionUpdate::Cacla && p_.action_levels < 2;
  const bool by_match = p_.fitness_niche == FitnessNiche::MatchSet;
  if (by_match) pop_.filter_valid(e.M, e.M_gen);
  std::vector<double>& probe_a = cf_.probe;
  for (int c = 0; c < K; ++c) {
    std::vector<int>& set = e.sets[c];
    pop_.filter_valid(set, e.gen[c]);
    if (set.empty()) continue;
    const double P = plain[c];
    see_payoff(P);
    update_set(set, P, e.x, by_match ? &e.M : nullptr, true);
    if (cacla) {
      probe_a.assign(e.probe.begin() + c * na_, e.probe.begin() + (c + 1) * na_);
      move_actions(set, probe[c], probe_a, e.x, &plain[c]);
    }
  }
  if (e.chosen >= 0 && e.chosen < K && !e.sets[e.chosen].empty()) {
    std::vector<int>& set = e.sets[e.chosen];
    if (p_.set_subsumption) do_action_set_subsumption(set);
    run_ga(set);
  }
  pending_.has_prev = false;
  pending_.prev.clear();
  pending_.prev_gen.clear();
  pending_.cur.clear();
  pending_.cur_gen.clear();
}

void Agent::push_window_set() {
  WindowSet& e = pending_.window.push_back();
  e.set.assign(pending_.cur.begin(), pending_.cur.end());
  e.gen.assign(pending_.cur_gen.begin(), pending_.cur_gen.end());
  e.M.assign(pending_.cur_M.begin(), pending_.cur_M.end());
  e.M_gen.assign(pending_.cur_M_gen.begin(), pending_.cur_M_gen.end());
  // assign: a slot the ring grew is empty (the others keep their buffers' capacity).
  e.applied.assign(pending_.cur_applied.begin(), pending_.cur_applied.end());
  e.x.assign(pending_.cur_x.begin(), pending_.cur_x.end());
  e.sum = 0.0;
  e.count = 0;
  e.noisy = pending_.cur_noisy;
  e.weight = pending_.cur_weight;
  e.gap = pending_.cur_gap;
}

void Agent::add_window_reward(double r) {
  push_window_set();
  for (int i = 0; i < pending_.window.size(); ++i) {
    WindowSet& e = pending_.window[i];
    e.sum += p_.gamma == 0.0 ? r : std::pow(p_.gamma, e.count) * r;
    ++e.count;
  }
}

void Agent::credit_oldest(const double* value) {
  WindowSet& e = pending_.window[0];
  pending_.window.pop_front();
  // Rules deleted (or their slots reused) since the set was formed are skipped.
  pop_.filter_valid(e.set, e.gen);
  credit_weight_ = e.weight;
  double payoff = e.sum / e.count;  // gamma = 0: the window's mean reward
  if (p_.gamma != 0.0) {
    payoff = e.sum;  // the episode ended: the discounted rewards alone
    if (value) {
      payoff += std::pow(p_.gamma, e.count) * *value - p_.advantage * e.gap;
      bootstrap_seen_ = true;
      credit_bootstrap_ = true;
    }
  }
  credit(e.noisy, e.set, payoff, e.applied, e.x, e.M, e.M_gen);
}

void Agent::reward_truncated(double r, const double* next_x) {
  if (!pending_.has_cur) throw std::logic_error("reward() needs a preceding act(..., learn=True)");
  if (!(std::fabs(r) <= kMaxReward))
    throw std::invalid_argument("reward must be finite with |r| <= 1e100");
  // n-step credit with gamma = 0: nothing to bootstrap on; the window is flushed.
  if (pending_.window.capacity() > 0 && p_.gamma == 0.0) return reward(r, true);
  // The episode was cut (a time limit), not ended: the payoff bootstraps on the value of
  // the state it was cut at, max PA there (no covering, no draw; unclipped, as learning
  // reads it; over the action sets a learning step there would choose from).
  const double mx = value_at(next_x);
  if (pending_.window.capacity() > 0) {
    pop_.filter_valid(pending_.cur, pending_.cur_gen);
    add_window_reward(r);
    while (pending_.window.size() > 0) credit_oldest(&mx);
    pending_.has_cur = false;
    pending_.cur.clear();
    pending_.cur_gen.clear();
    return;
  }
  pop_.filter_valid(pending_.cur, pending_.cur_gen);
  credit_weight_ = pending_.cur_weight;
  bootstrap_seen_ = true;
  credit_bootstrap_ = true;
  credit(pending_.cur_noisy, pending_.cur, r + p_.gamma * mx - p_.advantage * pending_.cur_gap,
         pending_.cur_applied, pending_.cur_x, pending_.cur_M, pending_.cur_M_gen);
  pending_.has_prev = false;
  pending_.prev.clear();
  pending_.prev_gen.clear();
  pending_.has_cur = false;
  pending_.cur.clear();
  pending_.cur_gen.clear();
}

double Agent::value_at(const double* next_x) {
  // max PA at next_x as learning reads it, without covering or a draw; the step's
  // statistics kept.
  const StepStats kept = last_;
  double* x = x_.data();
  for (int i = 0; i < d_; ++i) x[i] = std::min(in_b_(i, 1), std::max(in_b_(i, 0), next_x[i]));
  match(x);
  if (M_.empty()) nearest_match(x);
  double mx = 0.0;
  if (!M_.empty()) {
    cluster();
    build_prediction_array();
    if (p_.cluster_merge > 0.0) merge_clusters(false);
    mx = *std::max_element(pa_.begin(), pa_.end());
  }
  last_ = kept;
  return mx;
}

void Agent::update_best_action() {
  // Best-action map: each matched rule's share of steps in which its cluster's prediction
  // was within best_action_margin error thresholds of the best of [M].
  double mx = pa_[0];
  for (int k = 1; k < nclusters_; ++k) mx = std::max(mx, pa_[k]);
  const double floor = mx - p_.best_action_margin * epsilon_threshold();
  for (std::size_t j = 0; j < M_.size(); ++j) {
    double& b = pop_.best[M_[j]];
    b += p_.best_action_rate * ((pa_[labels_[j]] >= floor ? 1.0 : 0.0) - b);
  }
}

void Agent::predict(const double* X, int n, double* out) {
  for (int i = 0; i < n; ++i) {
    const double* a = act(X + static_cast<std::size_t>(i) * d_, false, false);
    std::copy(a, a + na_, out + static_cast<std::size_t>(i) * na_);
  }
}

}  // namespace xcsrr
