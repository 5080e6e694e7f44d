// SPDX-License-Identifier: MIT
// Supervised trials (XCSF's function approximation): every rule of [M] learns the target
// itself, [A] = [M]; and the estimate, the fitness-weighted mean of [M]'s linear actions.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "xcsrr/agent.hpp"

namespace xcsrr {

namespace {
// Gain matrices of recursive least squares above this many bytes are refused.
constexpr double kMaxGainBytes = 2.0 * 1024 * 1024 * 1024;

}  // namespace

void Agent::reset_gain(int s) {
  if (pop_.gain.empty()) return;
  const int n = d_ + 1;
  double* P = pop_.gain.data() + static_cast<std::size_t>(s) * n * n;
  std::fill(P, P + n * n, 0.0);
  for (int i = 0; i < n; ++i) P[i * n + i] = p_.rls_delta;
}

void Agent::fit(const double* xin, const double* y, FitRole role) {
  for (int k = 0; k < na_; ++k)
    if (!(std::fabs(y[k]) <= kMaxReward))
      throw std::invalid_argument("target must be finite with |y| <= 1e100");
  if (p_.fit_update == FitUpdate::Rls && pop_.gain.empty()) {
    const double bytes = static_cast<double>(pop_.cap) * (d_ + 1.0) * (d_ + 1.0) * 8.0;
    if (bytes > kMaxGainBytes)
      throw std::invalid_argument("fit_update = rls needs " + std::to_string(bytes / 1e9) +
                                  " GB of gain matrices at this N and n_inputs; use "
                                  "fit_update = nlms");
    pop_.allocate_gains();
    for (int s = 0; s < pop_.hw; ++s)
      if (pop_.alive[s]) reset_gain(s);
  }
  // A supervised trial replaces any pending reinforcement credit.
  pending_.has_cur = pending_.has_prev = false;
  pending_.cur.clear();
  pending_.prev.clear();
  cf_.waiting.clear();
  pending_.window.clear();
  double* x = x_.data();
  for (int i = 0; i < d_; ++i) x[i] = std::min(in_b_(i, 1), std::max(in_b_(i, 0), xin[i]));
  last_ = StepStats{};
  ++t_;
  // A held-out input (FitRole::Evaluate) measures the rules that match it (error,
  // fitness) and trains none; a training input of a split (FitRole::Train) trains the
  // actions and leaves the errors alone, so that every error is measured on inputs its
  // rule never learnt.
  const bool evaluate = role != FitRole::Train, train = role != FitRole::Evaluate;
  fitting_ = true;
  fit_target_ = y;
  match(x);
  if (train) cover(x);
  fit_target_ = nullptr;
  if (M_.empty()) {  // a held-out input that no rule matches: nothing to evaluate
    fitting_ = false;
    return;
  }
  last_.match_size = static_cast<int>(M_.size());
  for (int s : M_) last_.match_numerosity += pop_.num[s];
  last_.clusters = 1;
  last_.action_set_size = last_.match_size;
  update_fit(M_, x, y, evaluate, train);
  if (p_.set_subsumption) do_action_set_subsumption(M_);
  run_ga(M_);
  fitting_ = false;
}

void Agent::update_fit(const std::vector<int>& set, const double* x, const double* y, bool evaluate,
                       bool train) {
  double ns = 0.0;
  for (int s : set) ns += pop_.num[s];
  double* out = rule_act_.data();
  double* z = nlms_z_.data();
  double* gain = nlms_gain_.data();
  const int n = d_ + 1;
  for (int s : set) {
    rule_action(s, x, out, false);
    if (evaluate) {
      pop_.exp[s] += 1.0;
      const double lr = pop_.exp[s] < 1.0 / p_.beta ? 1.0 / pop_.exp[s] : p_.beta;
      // The error of the prediction before the update (XCSF), in units of each target's
      // range (epsilon_0 is then a fraction of it).
      double e = 0.0;
      for (int k = 0; k < na_; ++k) e += std::fabs(y[k] - out[k]) / (act_b_(k, 1) - act_b_(k, 0));
      e /= na_;
      pop_.err[s] += lr * (e - pop_.err[s]);
      pop_.as[s] += lr * (ns - pop_.as[s]);
    }
    if (!train) continue;
    // The linear action a + W (x - c) / R on z = (1, (x - c) / h): slopes in units of R,
    // dW = dtheta R / h.
    const double zz = regressors(s, x, z, gain);
    pop_.index_remove(s);
    if (p_.fit_update == FitUpdate::Rls) {
      // k = P z / (1 + z'P z); theta += k (y - a(x)); P -= k z'P (forgetting factor 1).
      double* P = pop_.gain.data() + static_cast<std::size_t>(s) * n * n;
      double* Pz = rls_work_.data();
      double* kg = Pz + n;
      double zPz = 0.0;
      for (int i = 0; i < n; ++i) {
        double v = P[i * n];
        for (int j = 1; j < n; ++j) v += P[i * n + j] * z[j - 1];
        Pz[i] = v;
        zPz += (i == 0 ? 1.0 : z[i - 1]) * v;
      }
      const double den = 1.0 + zPz;
      for (int i = 0; i < n; ++i) kg[i] = Pz[i] / den;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) P[i * n + j] -= kg[i] * Pz[j];
      for (int k = 0; k < na_; ++k) {
        const double r = y[k] - out[k];
        pop_.act[s * na_ + k] += kg[0] * r;
        for (int i = 0; i < d_; ++i)
          pop_.W[(static_cast<std::size_t>(s) * na_ + k) * d_ + i] += kg[i + 1] * r * gain[i];
      }
    } else {
      for (int k = 0; k < na_; ++k) {
        const double step = p_.eta * (y[k] - out[k]) / zz;
        pop_.act[s * na_ + k] += step;
        for (int i = 0; i < d_; ++i)
          pop_.W[(static_cast<std::size_t>(s) * na_ + k) * d_ + i] += step * z[i] * gain[i];
      }
    }
    // Offsets stay within the action bounds (a diverging model cannot run away).
    for (int k = 0; k < na_; ++k) {
      double& a = pop_.act[s * na_ + k];
      a = std::min(act_b_(k, 1), std::max(act_b_(k, 0), a));
    }
    pop_.index_add(s);
  }
  if (!evaluate) return;
  // Accuracy and fitness sharing over [M], the threshold epsilon_0 in target ranges.
  double ksum = 0.0;
  share_.resize(set.size());
  for (std::size_t j = 0; j < set.size(); ++j) {
    share_[j] = accuracy_at(set[j], p_.epsilon_0) * pop_.num[set[j]];
    ksum += share_[j];
  }
  const bool flat = !(ksum > 0.0);
  for (std::size_t j = 0; j < set.size(); ++j) {
    const int s = set[j];
    const double share = flat ? 1.0 / static_cast<double>(set.size()) : share_[j] / ksum;
    pop_.fit[s] += p_.beta * (share - pop_.fit[s]);
  }
}

void Agent::estimate(const double* X, int n, double* out) {
  // The fitness-weighted mean of the matched rules' linear actions (XCSF's system
  // prediction); the nearest rules when nothing matches.
  const StepStats kept = last_;
  double* x = x_.data();
  double* a = rule_act_.data();
  for (int r = 0; r < n; ++r) {
    const double* xr = X + static_cast<std::size_t>(r) * d_;
    double* o = out + static_cast<std::size_t>(r) * na_;
    for (int i = 0; i < d_; ++i) x[i] = std::min(in_b_(i, 1), std::max(in_b_(i, 0), xr[i]));
    match(x);
    if (M_.empty()) nearest_match(x);
    if (M_.empty()) {
      for (int k = 0; k < na_; ++k) o[k] = 0.5 * (act_b_(k, 0) + act_b_(k, 1));
      continue;
    }
    double wf = 0.0, wn = 0.0;
    std::fill(o, o + na_, 0.0);
    std::fill(eq2_num_.begin(), eq2_num_.end(), 0.0);
    for (int s : M_) {
      rule_action(s, x, a);
      for (int k = 0; k < na_; ++k) {
        o[k] += pop_.fit[s] * a[k];
        eq2_num_[k] += pop_.num[s] * a[k];
      }
      wf += pop_.fit[s];
      wn += pop_.num[s];
    }
    for (int k = 0; k < na_; ++k) o[k] = wf > 0.0 ? o[k] / wf : eq2_num_[k] / wn;
  }
  last_ = kept;
}

}  // namespace xcsrr
