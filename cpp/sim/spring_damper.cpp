// SPDX-License-Identifier: MIT
#include "sim/spring_damper.hpp"

#include <algorithm>
#include <cmath>

#include "sim/scene_util.hpp"

namespace xcsrr::sim {

const std::vector<ParamField<SpringDamperParams>>& SpringDamperParams::fields() {
  using P = SpringDamperParams;
  // The fields in the struct's order, packed.
  // clang-format off
  static const std::vector<ParamField<P>> f = {
      XCSRR_FIELD(dt), XCSRR_FIELD(mass), XCSRR_FIELD(stiffness), XCSRR_FIELD(damping),
      XCSRR_FIELD(force_max), XCSRR_FIELD(stroke), XCSRR_FIELD(speed_max),
      XCSRR_FIELD(reward_scale), XCSRR_FIELD(force_ref), XCSRR_FIELD(disturbance)};
  // clang-format on
  return f;
}

const std::vector<PlantReadout<SpringDamper>>& SpringDamper::readouts() {
  static const std::vector<PlantReadout<SpringDamper>> none;
  return none;
}

void check_params(const SpringDamperParams& p) {
  const char* w = "spring-damper";
  check_ranges(w, {{"dt", p.dt, 1e-5, 1.0},
                   {"mass", p.mass, 1e-3, 1e4},
                   {"stiffness", p.stiffness, 0.0, 1e8},
                   {"damping", p.damping, 0.0, 1e6},
                   {"force_max", p.force_max, 1e-6, 1e6},
                   {"stroke", p.stroke, 1e-6, 1e3},
                   {"speed_max", p.speed_max, 1e-6, 1e3},
                   {"reward_scale", p.reward_scale, 1e-6, 1e6},
                   {"force_ref", p.force_ref, 1e-6, 1e9}});
  check_disturbance(p.disturbance, "spring-damper parameter disturbance.");
}

SpringDamper::SpringDamper(const SpringDamperParams& p, std::uint64_t seed) : p_(p) {
  check_params(p_);
  dt_ = p_.dt;
  const double f = p_.stiffness * p_.stroke + p_.damping * p_.speed_max;
  const double lo[3] = {-f, -p_.stroke, -p_.speed_max};
  for (int i = 0; i < 3; ++i) lo_[i] = lo[i], hi_[i] = -lo[i];
  reset(seed);
}

void SpringDamper::reset(std::uint64_t seed) {
  dist_x_.reset(p_.disturbance, stream_seed(seed, 0));
  x_ = v_ = x0_ = v0_ = applied_ = 0.0;
  for (int i = 0; i < 3; ++i) force_[i] = torque_[i] = dist_[i] = 0.0;
  reward_ = p_.reward_scale;
  t_ = 0.0;
  k_ = 0;
}

double SpringDamper::reward_of(double force) const {
  return p_.reward_scale * std::max(0.0, 1.0 - std::fabs(force) / p_.force_ref);
}

double SpringDamper::step(const double* action) {
  check_finite(action, 1, "action");
  const double d = dist_x_.next(dt_) * p_.disturbance.scale;
  applied_ = std::min(1.0, std::max(-1.0, action[0])) * p_.force_max;
  x0_ = x_, v0_ = v_;
  const double a = (d + applied_ - p_.stiffness * x_ - p_.damping * v_) / p_.mass;
  v_ += dt_ * a;
  x_ += dt_ * v_;
  force_[0] = p_.stiffness * x_ + p_.damping * v_;
  dist_[0] = d;
  reward_ = reward_of(force_[0]);
  t_ += dt_;
  ++k_;
  return reward_;
}

void SpringDamper::observe(double* out) const {
  const double v[3] = {force_[0], x_, v_};
  for (int i = 0; i < 3; ++i) out[i] = std::min(hi_[i], std::max(lo_[i], v[i]));
}

bool SpringDamper::estimate_disturbance(double* out) const {
  out[0] = p_.mass * (v_ - v0_) / dt_ + p_.stiffness * x0_ + p_.damping * v0_ - applied_;
  return true;
}

bool SpringDamper::hindsight_reward(const double* command, const double* disturbance,
                                    double* out) const {
  check_finite(command, 1, "command");
  check_finite(disturbance, 1, "disturbance");
  const double u = std::min(1.0, std::max(-1.0, command[0]));
  *out = reward_of(disturbance[0] + u * p_.force_max);
  return true;
}

Scene SpringDamper::scene() const {
  const float frame[4] = {0.5f, 0.5f, 0.55f, 1.0f}, mass[4] = {0.8f, 0.3f, 0.2f, 1.0f};
  const float spring[4] = {0.2f, 0.6f, 0.3f, 1.0f};
  const double base[3] = {-0.3, 0.05, 0.0}, at[3] = {x_, 0.05, 0.0};
  Scene s;
  s.push_back(make_box(base, nullptr, 0.05, 0.1, 0.1, frame));
  s.push_back(make_cylinder(0.5 * (base[0] + x_), 0.05, 0.0, 0, 0.01, x_ - base[0], spring));
  s.push_back(make_box(at, nullptr, 0.08, 0.08, 0.08, mass));
  return s;
}

}  // namespace xcsrr::sim
