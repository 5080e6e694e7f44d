// SPDX-License-Identifier: MIT
// Credit of an action set: prediction, error and set-size updates, accuracy and fitness
// sharing (Table 2), the action update, then subsumption and the GA.
#include <algorithm>
#include <cmath>

#include "xcsrr/agent.hpp"

namespace xcsrr {

void Agent::credit(bool noisy, std::vector<int>& set, double payoff,
                   const std::vector<double>& applied, const std::vector<double>& x,
                   std::vector<int>& niche, const std::vector<std::uint32_t>& niche_gen,
                   const double* baseline) {
  if (set.empty()) {
    credit_bootstrap_ = false;
    return;
  }
  see_payoff(payoff);
  const bool by_match = p_.fitness_niche == FitnessNiche::MatchSet;
  if (by_match || p_.mate_trust > 0.0) pop_.filter_valid(niche, niche_gen);
  // Discrete actions (XCSR) stay on their levels: no action update.
  const bool cacla = p_.action_update == ActionUpdate::Cacla && p_.action_levels < 2;
  // The regressors of the set's rules once, for the stages below.
  const bool linear = p_.prediction_model != PredictionModel::Constant;
  const SetInputs* in = nullptr;
  if (cacla || linear) {
    fill_set_inputs(set, x.data(), set_in_);
    in = &set_in_;
  }
  if (cacla) {
    pre_pred_.resize(set.size());
    const int d = d_;
    for (std::size_t j = 0; j < set.size(); ++j) {
      // rule_prediction(s, x) from the centred inputs.
      const int s = set[j];
      double p = pop_.pred[s];
      if (linear) {
        p = pop_.Q[s];
        const double* c = in->c.data() + j * d;
        for (int i = 0; i < d; ++i) p += pop_.V[static_cast<std::size_t>(s) * d + i] * c[i];
      }
      pre_pred_[j] = p;
    }
  }
  // noise_share < 1: the error (and with it accuracy and fitness) learns only from the
  // explore steps without action noise, so that the spread of payoffs the noise itself
  // makes does not set the accuracy floor.
  const bool learn_error = !(noisy && p_.noise_share < 1.0);
  // explore_ipw: the weight of this set's choice (1 unless the option is on), read once.
  const double weight = credit_weight_;
  credit_weight_ = 1.0;
  const bool local = cacla && p_.action_credit == ActionCredit::Local;
  if (local) local_credit(set, payoff, applied, *in);
  update_set(set, payoff, x, by_match ? &niche : nullptr, learn_error,
             local ? own_pay_.data() : nullptr, in, weight);
  if (cacla) move_actions(set, payoff, applied, x, baseline, in);
  if (p_.set_subsumption) do_action_set_subsumption(set);
  run_ga(set, local && mates_from_match_set(set) ? &niche : nullptr);
  credit_bootstrap_ = false;
}

bool Agent::trust_at_least(const std::vector<int>& set, double k) const {
  // The set's numerosity-weighted mean trust in its payoff models (own_trust_, which
  // local_credit just computed for it) at least k.
  double tn = 0.0, nn = 0.0;
  for (std::size_t j = 0; j < set.size(); ++j) {
    tn += pop_.num[set[j]] * own_trust_[j];
    nn += pop_.num[set[j]];
  }
  return tn >= k * nn;
}

bool Agent::mates_from_match_set(const std::vector<int>& set) const {
  // mate_trust: the set's mean trust below mate_trust: the payoff does not follow the
  // action smoothly there (a 0/1 step), so the clusters of [M] are levels of one choice,
  // and a condition that tells the payoff apart under one of them does under the others.
  // mate_binary: the gate opens only while every payoff credited so far is one of two.
  if (!mates_possible() || own_trust_.size() != set.size()) return false;
  return !trust_at_least(set, p_.mate_trust);
}

double Agent::regressors(int s, const double* x, double* z, double* gain) const {
  // The NLMS regressors of a rule at x: z_i = (x_i - c_i) / h_i, h_i the half-width of
  // its interval within the bounds (floored at 1e-6 of the range), gain_i = R_i / h_i;
  // returns z.z with the constant regressor, 1 + sum z_i^2.
  double zz = 1.0;
  for (int i = 0; i < d_; ++i) {
    const double R = in_b_(i, 1) - in_b_(i, 0);
    double lo, hi;
    bounded_interval(s, i, lo, hi);
    const double h = std::max(0.5 * (hi - lo), 1e-6 * R);
    gain[i] = R / h;
    // centred_input(s, x, i), from the interval just bounded (kept in centred_).
    centred_[i] = (x[i] - 0.5 * (lo + hi)) / (in_b_(i, 1) - in_b_(i, 0));
    z[i] = centred_[i] * gain[i];
    zz += z[i] * z[i];
  }
  return zz;
}

void Agent::SetInputs::reserve(std::size_t n, int d) {
  for (auto* v : {&c, &z, &gain}) v->reserve(n * static_cast<std::size_t>(d));
  zz.reserve(n);
}

void Agent::fill_set_inputs(const std::vector<int>& set, const double* x, SetInputs& in) const {
  const std::size_t n = set.size(), d = static_cast<std::size_t>(d_);
  in.c.resize(n * d);
  in.z.resize(n * d);
  in.gain.resize(n * d);
  in.zz.resize(n);
  // regressors' arithmetic, through local pointers and the bounds read once.
  constexpr int kInputs = 8;
  if (d_ > kInputs) {
    for (std::size_t j = 0; j < n; ++j) {
      in.zz[j] = regressors(set[j], x, &in.z[j * d], &in.gain[j * d]);
      std::copy(centred_.begin(), centred_.end(),
                in.c.begin() + static_cast<std::ptrdiff_t>(j * d));
    }
    return;
  }
  double L[kInputs], U[kInputs], R[kInputs];
  for (int i = 0; i < d_; ++i) {
    L[i] = in_b_(i, 0), R[i] = in_b_(i, 1) - in_b_(i, 0);
    U[i] = L[i] + (in_b_(i, 1) - L[i]);
  }
  const std::size_t cap = static_cast<std::size_t>(pop_.cap);
  const double *lo_p = pop_.lo.data(), *hi_p = pop_.hi.data();
  double *c = in.c.data(), *z = in.z.data(), *gain = in.gain.data(), *zzp = in.zz.data();
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t s = static_cast<std::size_t>(set[j]);
    double zz = 1.0;
    for (std::size_t i = 0; i < d; ++i) {
      const double lo = std::max(L[i], lo_p[i * cap + s]), hi = std::min(U[i], hi_p[i * cap + s]);
      const double h = std::max(0.5 * (hi - lo), 1e-6 * R[i]);
      const double g = R[i] / h, ci = (x[i] - 0.5 * (lo + hi)) / R[i];
      gain[j * d + i] = g;
      c[j * d + i] = ci;
      z[j * d + i] = ci * g;
      zz += (ci * g) * (ci * g);
    }
    zzp[j] = zz;
  }
}

void Agent::action_from_centred(int s, const double* c, double* out, bool clip) const {
  const int na = na_, d = d_;
  const double* a = pop_.act.data() + static_cast<std::size_t>(s) * na;
  if (p_.action_model == ActionModel::Constant) {
    std::copy(a, a + na, out);
    return;
  }
  const double* w = pop_.W.data() + static_cast<std::size_t>(s) * na * d;
  for (int k = 0; k < na; ++k) {
    const double* wk = w + k * d;
    double v = a[k];
    for (int i = 0; i < d; ++i) v += wk[i] * c[i];
    out[k] = clip ? std::min(act_b_(k, 1), std::max(act_b_(k, 0), v)) : v;
  }
}

double Agent::epsilon_threshold() const {
  const double range = payoff_hi_ - payoff_lo_;
  if (p_.epsilon_units == EpsilonUnits::Range && range > 0.0) return p_.epsilon_0 * range;
  return p_.epsilon_0;
}

double Agent::accuracy(int s) const { return accuracy_at(s, epsilon_threshold()); }

double Agent::accuracy_at(int s, double e0) const {
  if (pop_.err[s] < e0) return 1.0;
  if (p_.table2 == Table2::Paper) return p_.beta * std::pow(pop_.err[s] / e0, -p_.gamma);
  return p_.alpha * std::pow(pop_.err[s] / e0, -p_.nu);
}

void Agent::reset_payoff_model(int s) {
  if (pop_.pgrad.empty()) return;
  const std::size_t w = static_cast<std::size_t>(na_ + 1) * (d_ + 1) + 3;
  std::fill_n(pop_.pgrad.begin() + static_cast<std::size_t>(s) * w, w, 0.0);
}

// Each rule's model of the payoff around the set's mean action m at x (Eq. 2): P(a) = P0
// + g.v - c |v|^2, v = (a - m) / (sigma R) per action (sigma the action noise, R the
// range), P0 and g linear in the rule's regressors (1, z), trained by normalised LMS on
// (1, z) x (1, v) and -|v|^2 at the applied action; the rule is credited with the model's
// payoff of its own action a_j, P + t (g.(v_j - v) - c (|v_j|^2 - |v|^2)), so that its
// prediction and error measure its action rather than the applied one. t = max(0, 1 -
// r / r0), r and r0 the running mean squared residuals of the model and of its offset
// alone: the shift counts as far as the action terms explain the payoff's spread (a
// payoff not smooth in the action, a 0/1 step, leaves them noise and t near 0).
// With local_first, a rule's first payoff fits the offset alone (the prediction's first
// payoff does too): a model started at 0 would spread a payoff far from 0 over the action
// terms, and its residuals (which set t) would remember that first error for long.
void Agent::local_credit(const std::vector<int>& set, double payoff,
                         const std::vector<double>& applied, const SetInputs& in) {
  const double sigma = std::max(p_.action_noise, 0.01);
  const std::size_t n = set.size();
  own_pay_.resize(n);
  own_trust_.resize(n);
  own_act_.resize(n * na_);
  const std::size_t dn = static_cast<std::size_t>(d_);
  for (std::size_t j = 0; j < n; ++j)
    action_from_centred(set[j], &in.c[j * dn], &own_act_[j * na_], true);
  double* m = local_m_.data();
  eq2_action(
      [&](auto&& f) {
        for (std::size_t j = 0; j < n; ++j) f(set[j], &own_act_[j * na_]);
      },
      m);
  double* v = local_u_.data();
  double vv = 0.0;
  for (int k = 0; k < na_; ++k) {
    v[k] = (applied[k] - m[k]) / (sigma * (act_b_(k, 1) - act_b_(k, 0)));
    vv += v[k] * v[k];
  }
  // The offset and the gradient are linear in the rule's regressors b = (1, z) at x; then
  // the curvature, r and r0.
  const int b1 = d_ + 1, w = (na_ + 1) * b1 + 3;
  double* gx = local_g_.data();
  for (std::size_t j = 0; j < n; ++j) {
    const int s = set[j];
    double* g = pop_.pgrad.data() + static_cast<std::size_t>(s) * w;
    const double* z = &in.z[j * dn];
    const double zz = in.zz[j];
    // The offset (row 0) and the gradient (rows 1..na) at x.
    for (int k = 0; k <= na_; ++k) {
      const double* row = g + k * b1;
      double a = row[0];
      for (int i = 0; i < d_; ++i) a += row[1 + i] * z[i];
      gx[k] = a;
    }
    if (p_.local_first && pop_.exp[s] <= 0.0) {  // the first payoff: the offset alone
      g[0] += payoff - gx[0];
      own_pay_[j] = payoff;
      own_trust_[j] = 0.0;
      continue;
    }
    const double c = g[w - 3];
    double model = gx[0] - c * vv;
    for (int k = 0; k < na_; ++k) model += gx[1 + k] * v[k];
    const double e = payoff - model, eb = payoff - gx[0];
    const double ne = pop_.exp[s] + 1.0;
    const double lr = ne < 1.0 / p_.beta ? 1.0 / ne : p_.beta;
    const double step = lr * e / (zz * (1.0 + vv) + vv * vv);
    for (int k = 0; k <= na_; ++k) {
      const double vk = k == 0 ? 1.0 : v[k - 1];
      double* row = g + k * b1;
      row[0] += step * vk;
      for (int i = 0; i < d_; ++i) row[1 + i] += step * vk * z[i];
      if (k > 0) gx[k] += step * vk * zz;
    }
    g[w - 3] -= step * vv;
    g[w - 2] += lr * (e * e - g[w - 2]);
    g[w - 1] += lr * (eb * eb - g[w - 1]);
    const double trust = g[w - 1] > 0.0 ? std::max(0.0, 1.0 - g[w - 2] / g[w - 1]) : 0.0;
    double jj = 0.0, shift = 0.0;
    for (int k = 0; k < na_; ++k) {
      const double vj = (own_act_[j * na_ + k] - m[k]) / (sigma * (act_b_(k, 1) - act_b_(k, 0)));
      jj += vj * vj;
      shift += gx[1 + k] * (vj - v[k]);
    }
    own_pay_[j] = payoff + trust * (shift - g[w - 3] * (jj - vv));
    own_trust_[j] = trust;
  }
}

double Agent::set_threshold(const std::vector<int>& set, bool own) const {
  double e0 = epsilon_threshold();
  if (!(p_.epsilon_niche > 0.0)) return e0;
  // A bootstrapped payoff (r + gamma max PA) moves as the estimates it reads learn: the
  // lowest error of its set measures how still they have been, not the payoff's noise, and
  // a threshold below e0 there makes the rules that last saw a moving target inaccurate.
  if (credit_bootstrap_ && !p_.epsilon_niche_bootstrap) return e0;
  // The set's own threshold: epsilon_niche times the lowest error of its experienced
  // rules, when that is below e0, floored at epsilon_niche_floor e0 (a payoff flat near
  // its top puts every rule of a niche far below e0, and the step accuracy then tells
  // none of them apart). With local credit and epsilon_niche_trust > 0, only where the
  // set's payoff models explain the payoff's spread (their mean trust at least that): a
  // payoff not smooth in the action (a 0/1 step) leaves them noise and the set e0.
  double emin = -1.0;
  for (int s : set)
    if (pop_.exp[s] >= 1.0 / p_.beta && (emin < 0.0 || pop_.err[s] < emin)) emin = pop_.err[s];
  if (own && p_.epsilon_niche_trust > 0.0 && emin >= 0.0 &&
      !trust_at_least(set, p_.epsilon_niche_trust))
    emin = -1.0;
  if (emin >= 0.0)
    e0 = std::max(p_.epsilon_niche_floor * e0, std::min(e0, p_.epsilon_niche * emin));
  return e0;
}

void Agent::update_set(const std::vector<int>& set, double payoff, const std::vector<double>& x,
                       const std::vector<int>* niche, bool learn_error, const double* own,
                       const SetInputs* in, double weight) {
  const bool paper = p_.table2 == Table2::Paper;
  double ns = 0.0;
  for (int s : set) ns += pop_.num[s];
  // Prediction (and the linear model), then error (with the updated prediction), then the
  // set-size estimate; learning rate 1/exp while exp < 1/beta (MAM), beta afterwards.
  for (std::size_t j = 0; j < set.size(); ++j) {
    const int s = set[j];
    const double P = own ? own[j] : payoff;
    pop_.exp[s] += 1.0;
    const double lr = pop_.exp[s] < 1.0 / p_.beta ? 1.0 / pop_.exp[s] : p_.beta;
    pop_.pred[s] += lr * (P - pop_.pred[s]);
    const bool lin = p_.prediction_model != PredictionModel::Constant;
    if (lin && pop_.exp[s] <= 1.0) {
      // The first payoff fits the offset alone (a slope needs two inputs to be measured).
      pop_.Q[s] += P - rule_prediction(s, x.data());
    } else if (lin) {
      // Normalised LMS on z = (1, (x - c) / h), h the half-width of the interval, with the
      // slopes kept per input range: v (x - c) / R = theta z, so dv = dtheta R / h.
      const double *z = nlms_z_.data(), *gain = nlms_gain_.data(), *c = centred_.data();
      double zz;
      if (in) {
        const std::size_t o = j * static_cast<std::size_t>(d_);
        z = &in->z[o], gain = &in->gain[o], c = &in->c[o], zz = in->zz[j];
      } else {
        zz = regressors(s, x.data(), nlms_z_.data(), nlms_gain_.data());
      }
      // rule_prediction(s, x), from the centred inputs z_i / gain_i the regressors held.
      double pred = pop_.Q[s];
      for (int i = 0; i < d_; ++i) pred += pop_.V[static_cast<std::size_t>(s) * d_ + i] * c[i];
      const double step = lr * (P - pred) / zz;
      pop_.Q[s] += step;
      for (int i = 0; i < d_; ++i)
        pop_.V[static_cast<std::size_t>(s) * d_ + i] += step * z[i] * gain[i];
    }
    // The error of the average payoff (XCS), or of the linear model (XCSF).
    const double pe =
        p_.prediction_model == PredictionModel::Xcsf ? rule_prediction(s, x.data()) : pop_.pred[s];
    const double dev = paper ? (P - pe) : std::fabs(P - pe);
    // explore_ipw: weight = (pr / pc)^q, 1 when off (the same bytes).
    if (learn_error) pop_.err[s] += lr * weight * (dev - pop_.err[s]);
    pop_.as[s] += lr * (ns - pop_.as[s]);
  }
  // Accuracy and fitness sharing (no MAM for fitness), over the set or its match set.
  const double e0 = paper ? epsilon_threshold() : set_threshold(set, own != nullptr);
  auto share_weight = [&](int s) {
    return paper ? accuracy_at(s, e0) : accuracy_at(s, e0) * pop_.num[s];
  };
  double ksum = 0.0;
  share_.resize(set.size());
  for (std::size_t j = 0; j < set.size(); ++j) {
    share_[j] = share_weight(set[j]);
    if (!niche) ksum += share_[j];
  }
  if (niche)
    for (int s : *niche) ksum += share_weight(s);
  // Accuracies that all underflow to 0 share equally (fitness stays finite).
  const bool flat = !(ksum > 0.0);
  for (std::size_t j = 0; j < set.size(); ++j) {
    const int s = set[j];
    const double share = flat ? 1.0 / static_cast<double>(set.size()) : share_[j] / ksum;
    pop_.fit[s] += p_.beta * (share - pop_.fit[s]);
  }
}

void Agent::move_actions(const std::vector<int>& set, double payoff,
                         const std::vector<double>& applied, const std::vector<double>& x,
                         const double* baseline, const SetInputs* in) {
  // CACLA: a rule whose prediction the payoff beat moves its action at x toward the
  // applied one. Linear actions a + W (x - c) / R by normalised least mean squares on
  // z = (1, (x - c) / h), h the half-width of the rule's interval: each regressor of
  // order 1, so slopes learn as fast as offsets (in units of R, dW = dtheta R / h).
  // Re-indexed, since the gene index hashes actions.
  const bool linear = p_.action_model == ActionModel::Linear;
  double* out = rule_act_.data();
  const std::size_t dn = static_cast<std::size_t>(d_);
  for (std::size_t j = 0; j < set.size(); ++j) {
    const int s = set[j];
    if (!(payoff > (baseline ? *baseline : pre_pred_[j]))) continue;
    const double *z = nlms_z_.data(), *gain = nlms_gain_.data();
    double zz = 1.0;
    if (in) {
      action_from_centred(s, &in->c[j * dn], out, false);
      z = &in->z[j * dn], gain = &in->gain[j * dn];
      if (linear) zz = in->zz[j];
    } else {
      rule_action(s, x.data(), out, false);
      if (linear) zz = regressors(s, x.data(), nlms_z_.data(), nlms_gain_.data());
    }
    // beta_action_min > 0: the rate falls as 1 / exp to the floor, so that an experienced
    // rule averages many applied actions and their noise, rather than following the last.
    const double rate =
        p_.beta_action_min > 0.0
            ? std::max(p_.beta_action_min, std::min(p_.beta_action, 1.0 / pop_.exp[s]))
            : p_.beta_action;
    pop_.index_remove(s);
    for (int k = 0; k < na_; ++k) {
      const double step = rate * (applied[k] - out[k]) / zz;
      double& a = pop_.act[s * na_ + k];
      a = std::min(act_b_(k, 1), std::max(act_b_(k, 0), a + step));
      if (linear)
        for (int i = 0; i < d_; ++i)
          pop_.W[(static_cast<std::size_t>(s) * na_ + k) * d_ + i] += step * z[i] * gain[i];
    }
    pop_.index_add(s);
  }
}

}  // namespace xcsrr
