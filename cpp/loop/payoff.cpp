// SPDX-License-Identifier: MIT
#include "loop/payoff.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace xcsrr::loop {

void PlantModel::begin(const Plant& plant, bool force_drive, const double* command, bool learn,
                       double* estimate) {
  (void)command, (void)learn;
  const int na = plant.n_act();
  std::vector<double> zero(na, 0.0), d(na, 0.0);
  double r = 0.0;
  if (!(plant.estimate_disturbance(estimate) && plant.hindsight_reward(zero.data(), d.data(), &r)))
    throw std::invalid_argument("the " + plant.name() + " plant has no hindsight reward");
  if (!force_drive && plant.force_drive(zero.data(), d.data()))
    throw std::invalid_argument("the " + plant.name() +
                                " plant's hindsight reward reads forces: it needs the force drive");
  plant_ = &plant;
  na_ = na;
}

void PlantModel::update(const Plant& plant, const double* command, double reward, bool learn,
                        double* estimate) {
  (void)command, (void)reward, (void)learn;
  plant.estimate_disturbance(estimate);
}

void PlantModel::payoff(const double* commands, int K, const double* estimate, double* payoffs) {
  if (!plant_) throw std::logic_error("PlantModel::payoff before begin()");
  for (int c = 0; c < K; ++c) plant_->hindsight_reward(commands + c * na_, estimate, &payoffs[c]);
}

IdentifiedModel::IdentifiedModel(const Options& o) : o_(o) {
  if (o.bins < 2 || o.bins > 1 << 20) throw std::invalid_argument("bins must be in [2, 2^20]");
  if (!(o.forgetting > 0.0 && o.forgetting <= 1.0))
    throw std::invalid_argument("forgetting must be in (0, 1]");
  if (!(o.limit > 0.0 && std::isfinite(o.limit)))
    throw std::invalid_argument("limit must be a positive finite number");
  if (o.warmup < 0) throw std::invalid_argument("warmup must be >= 0");
  if (!(o.prior > 0.0 && std::isfinite(o.prior)))
    throw std::invalid_argument("prior must be a positive finite number");
  if (!(o.dither >= 0.0 && std::isfinite(o.dither)))
    throw std::invalid_argument("dither must be a finite number >= 0");
  rng_.reseed(o.seed);
  if (o.load < 0 || o.actuation < 0 || o.actuation == o.load)
    throw std::invalid_argument("load and actuation must be two observation channels (>= 0)");
  for (std::size_t i = 0; i < o.others.size(); ++i) {
    const int c = o.others[i];
    if (c < 0 || c == o.load || c == o.actuation ||
        std::find(o.others.begin(), o.others.begin() + i, c) != o.others.begin() + i)
      throw std::invalid_argument(
          "others must be distinct observation channels besides the load and the actuation");
  }
}

void IdentifiedModel::begin(const Plant& plant, bool force_drive, const double* command, bool learn,
                            double* estimate) {
  (void)force_drive;
  if (plant.n_act() != 1)
    throw std::invalid_argument("the identified model takes one driven axis, the " + plant.name() +
                                " plant has " + std::to_string(plant.n_act()));
  const int no = plant.n_obs();
  int top = std::max(o_.load, o_.actuation);
  for (int c : o_.others) top = std::max(top, c);
  if (top >= no)
    throw std::invalid_argument("the identified model's channels exceed the " + plant.name() +
                                " plant's " + std::to_string(no) + " observation values");
  std::vector<double> o(no);
  plant.observe(o.data());
  const bool given = std::isfinite(o_.low) && std::isfinite(o_.high);
  begin_obs(no, given ? o_.low : plant.obs_low()[o_.load],
            given ? o_.high : plant.obs_high()[o_.load], std::isfinite(o_.dt) ? o_.dt : plant.dt(),
            o.data(), command, learn, estimate);
}

void IdentifiedModel::update(const Plant& plant, const double* command, double reward, bool learn,
                             double* estimate) {
  plant.observe(prev_obs_.data());  // (swapped into place by update_obs)
  prev_obs_.swap(obs_);
  update_obs(nullptr, command, reward, learn, estimate);
}

void IdentifiedModel::begin_obs(int no, double lo, double hi, double dt, const double* obs,
                                const double* command, bool learn, double* estimate) {
  int top = std::max(o_.load, o_.actuation);
  for (int c : o_.others) top = std::max(top, c);
  if (top >= no)
    throw std::invalid_argument("the identified model's channels exceed the " + std::to_string(no) +
                                " observation values");
  if (n_obs_ >= 0 && no != n_obs_)
    throw std::invalid_argument("the identified model was begun on " + std::to_string(n_obs_) +
                                " observation values, not " + std::to_string(no));
  sim::check_finite(obs, no, "observation");
  sim::check_finite(command, 1, "command");
  if (n_obs_ < 0) {
    if (!(hi > lo) || !std::isfinite(hi - lo))
      throw std::invalid_argument("the load channel's bounds must be finite with lo < hi");
    if (!(dt > 0.0 && std::isfinite(dt)))
      throw std::invalid_argument("dt must be a positive finite number");
    dt_ = dt;
    const int p = 3 + static_cast<int>(o_.others.size());  // a, a'', others, 1
    th_.assign(p, 0.0);
    P_.assign(static_cast<std::size_t>(p) * p, 0.0);
    for (int i = 0; i < p; ++i) P_[i * p + i] = o_.prior;
    phi_o_.assign(o_.others.size(), 0.0);
    Pphi_.assign(o_.others.size(), o_.prior);
    const int q = o_.acceleration ? 4 : 2;  // kappa, (k_a, k_v,) offset
    k_.assign(q, 0.0);
    Pk_.assign(static_cast<std::size_t>(q) * q, 0.0);
    for (int i = 0; i < q; ++i) Pk_[i * q + i] = o_.prior;
    x_.assign(std::max(p, q), 0.0);
    tmp_.assign(std::max(p, q), 0.0);
    z_.assign(p, 0.0);
    xP_.assign(std::max(p, q), 0.0);
    lo_ = lo, hi_ = hi;
    cnt_.assign(o_.bins, 0.0);
    ysum_.assign(o_.bins, 0.0);
    rsum_.assign(o_.bins, 0.0);
    obs_.assign(no, 0.0);
    prev_obs_.assign(no, 0.0);
    other_.obs.assign(no, 0.0);
    other_.prev_obs.assign(no, 0.0);
    n_obs_ = no;
  }
  if (learn != learning_) {  // the other kind of run: swap the step histories
    obs_.swap(other_.obs), prev_obs_.swap(other_.prev_obs);
    std::swap(a_, other_.a), std::swap(a1_, other_.a1), std::swap(a2_, other_.a2);
    std::swap(acc_prev_, other_.acc_prev), std::swap(fresh_, other_.fresh);
    learning_ = learn;
  }
  if (fresh_ || obs[o_.actuation] != a_) {  // not where the last step left it: at rest there
    a_ = a1_ = a2_ = obs[o_.actuation];
    acc_prev_ = 0.0;
    fresh_ = false;
  }
  std::copy(obs, obs + no, obs_.begin());
  estimate[0] = cancel(command[0]);
}

void IdentifiedModel::rls(std::vector<double>& th, std::vector<double>& P, const double* x,
                          double y) {
  // k = P x / (lambda + x' P x), theta += k e, P = (P - k x' P) / lambda.
  const int p = static_cast<int>(th.size());
  const double lam = o_.forgetting;
  double s = lam, e = y;
  for (int i = 0; i < p; ++i) {
    double v = 0.0;
    for (int j = 0; j < p; ++j) v += P[i * p + j] * x[j];
    tmp_[i] = v;
    s += x[i] * v;
    e -= th[i] * x[i];
  }
  for (int i = 0; i < p; ++i) th[i] += tmp_[i] / s * e;
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < p; ++j) P[i * p + j] = (P[i * p + j] - tmp_[i] * tmp_[j] / s) / lam;
}

void IdentifiedModel::rls_iv(std::vector<double>& th, std::vector<double>& P, const double* x,
                             const double* z, double y) {
  // k = P z / (lambda + x' P z), theta += k e, P = (P - k x' P) / lambda.
  const int p = static_cast<int>(th.size());
  const double lam = o_.forgetting;
  double s = lam, e = y;
  for (int i = 0; i < p; ++i) {
    double v = 0.0, w = 0.0;
    for (int j = 0; j < p; ++j) v += P[i * p + j] * z[j], w += x[j] * P[j * p + i];
    tmp_[i] = v, xP_[i] = w;
    s += x[i] * v;
    e -= th[i] * x[i];
  }
  for (int i = 0; i < p; ++i) th[i] += tmp_[i] / s * e;
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < p; ++j) P[i * p + j] = (P[i * p + j] - tmp_[i] * xP_[j] / s) / lam;
}

void IdentifiedModel::excite(double* command) {
  if (!(o_.dither > 0.0)) return;
  dither_now_ = (rng_.next() >> 63) ? o_.dither : -o_.dither;
  ++dithers_;
  command[0] += dither_now_;
}

double IdentifiedModel::acceleration_response() const {
  if (th_.empty()) return 0.0;
  double G = th_[1];
  for (std::size_t i = 0; i < phi_o_.size(); ++i) G += th_[2 + i] * phi_o_[i];
  return G;
}

double IdentifiedModel::gain() const {
  if (th_.empty()) return 0.0;
  return (o_.acceleration ? acceleration_response() : th_[0]) * k_[0];
}

double IdentifiedModel::cancel(double command) const {
  const double g = gain();
  if (n_ < o_.warmup || !(std::fabs(g) > 1e-12)) return 0.0;
  (void)command;
  // The load with the acceleration's part taken out: what it would be with the joint at
  // rest (the rig: the disturbance), then (torso) without the joint's position either.
  const double acc = (a_ - 2.0 * a1_ + a2_) / (dt_ * dt_);
  const double rest = obs_[o_.load] - acceleration_response() * acc;
  double u;
  if (o_.acceleration) {
    u = -rest / g;
  } else {
    u = -(rest - th_[0] * a_ + th_[0] * k_[1]) / g;
  }
  return std::min(o_.limit, std::max(-o_.limit, u));
}

void IdentifiedModel::update_obs(const double* obs, const double* command, double reward,
                                 bool learn, double* estimate) {
  if (n_obs_ < 0) throw std::logic_error("IdentifiedModel: update before begin");
  if (learn && !learning_)
    throw std::logic_error("IdentifiedModel: a learning update in a test run");
  if (obs) {  // (the Plant path has put the observation in place already)
    sim::check_finite(obs, n_obs_, "observation");
    prev_obs_.swap(obs_);
    std::copy(obs, obs + n_obs_, obs_.begin());
  }
  sim::check_finite(command, 1, "command");
  const double* o = obs_.data();
  const double a_prev = a_, v_prev = (a_ - a1_) / dt_;  // the step's start state
  a2_ = a1_, a1_ = a_, a_ = o[o_.actuation];
  const double acc = (a_ - 2.0 * a1_ + a2_) / (dt_ * dt_);
  if (learn) {
    sim::check_finite(&reward, 1, "reward");
    const int m = static_cast<int>(o_.others.size());
    // The load's fit.
    x_[0] = a_, x_[1] = acc;
    for (int i = 0; i < m; ++i) x_[2 + i] = o[o_.others[i]];
    x_[2 + m] = 1.0;
    if (o_.dither > 0.0) {  // the step's dither instruments the acceleration
      std::copy(x_.begin(), x_.begin() + 3 + m, z_.begin());
      z_[1] = dither_now_;
      rls_iv(th_, P_, x_.data(), z_.data(), o[o_.load]);
    } else {
      rls(th_, P_, x_.data(), o[o_.load]);
    }
    // Each other channel's change on the acceleration's (scalar, through the origin).
    const double da = acc - acc_prev_;
    for (int i = 0; i < m; ++i) {
      const double dz = o[o_.others[i]] - prev_obs_[o_.others[i]];
      const double P = Pphi_[i], s = o_.forgetting + da * P * da;
      phi_o_[i] += P * da / s * (dz - phi_o_[i] * da);
      Pphi_[i] = (P - P * da * da * P / s) / o_.forgetting;
    }
    // The command's fit.
    if (o_.acceleration) {
      const double xk[4] = {command[0], a_prev, v_prev, 1.0};
      if (o_.dither > 0.0) {  // the dither instruments the command here too
        const double zk[4] = {dither_now_, a_prev, v_prev, 1.0};
        rls_iv(k_, Pk_, xk, zk, acc);
      } else {
        rls(k_, Pk_, xk, acc);
      }
    } else {
      const double xk[2] = {command[0], 1.0};
      rls(k_, Pk_, xk, a_);
    }
    // The reward map.
    const double y = o[o_.load];
    const int b = std::min(
        o_.bins - 1, std::max(0, static_cast<int>(std::floor((y - lo_) / (hi_ - lo_) * o_.bins))));
    if (cnt_[b] == 0.0) filled_.insert(std::upper_bound(filled_.begin(), filled_.end(), b), b);
    cnt_[b] += 1.0, ysum_[b] += y, rsum_[b] += reward;
    ++n_;
  }
  acc_prev_ = acc;
  dither_now_ = 0.0;
  estimate[0] = cancel(command[0]);
}

double IdentifiedModel::reward_of(double y) const {
  if (filled_.empty()) return 0.0;
  auto knot = [&](int b, double* ky) {
    *ky = ysum_[b] / cnt_[b];
    return rsum_[b] / cnt_[b];
  };
  const int b = std::min(
      o_.bins - 1, std::max(0, static_cast<int>(std::floor((y - lo_) / (hi_ - lo_) * o_.bins))));
  // The knots either side of y: the filled bins around b, b's own knot on its side.
  auto it = std::lower_bound(filled_.begin(), filled_.end(), b);
  int left = -1, right = -1;
  if (it != filled_.end() && *it == b) {
    double kb;
    knot(b, &kb);
    if (y >= kb) {
      left = b;
      right = it + 1 != filled_.end() ? *(it + 1) : -1;
    } else {
      right = b;
      left = it != filled_.begin() ? *(it - 1) : -1;
    }
  } else {
    right = it != filled_.end() ? *it : -1;
    left = it != filled_.begin() ? *(it - 1) : -1;
  }
  double yl = 0.0, yr = 0.0;
  if (left < 0) return knot(right, &yr);
  if (right < 0) return knot(left, &yl);
  const double rl = knot(left, &yl), rr = knot(right, &yr);
  if (!(yr > yl)) return 0.5 * (rl + rr);
  const double t = std::min(1.0, std::max(0.0, (y - yl) / (yr - yl)));
  return rl + t * (rr - rl);
}

void IdentifiedModel::payoff(const double* commands, int K, const double* estimate,
                             double* payoffs) {
  const double g = gain();
  for (int c = 0; c < K; ++c) payoffs[c] = reward_of(g * (commands[c] - estimate[0]));
}

std::vector<double> IdentifiedModel::state() const {
  std::vector<double> s = th_;
  for (const auto* v : {&P_, &phi_o_, &Pphi_, &k_, &Pk_, &cnt_, &ysum_, &rsum_})
    s.insert(s.end(), v->begin(), v->end());
  // The training history: the current one, or the one kept aside during a test.
  if (learning_) {
    s.insert(s.end(), obs_.begin(), obs_.end());
    s.insert(s.end(), {a_, a1_, a2_, acc_prev_});
  } else {
    s.insert(s.end(), other_.obs.begin(), other_.obs.end());
    s.insert(s.end(), {other_.a, other_.a1, other_.a2, other_.acc_prev});
  }
  s.push_back(static_cast<double>(n_));
  s.push_back(static_cast<double>(dithers_));
  return s;
}

}  // namespace xcsrr::loop
