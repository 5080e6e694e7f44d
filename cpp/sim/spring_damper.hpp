// SPDX-License-Identifier: MIT
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sim/disturbance.hpp"
#include "sim/plant.hpp"
#include "sim/plant_table.hpp"

namespace xcsrr::sim {

// A one-mass spring-damper on a force sensor: the mass m slides along X on a spring k
// and a damper c to a frame fixed to the sensor; a force actuator (action u in [-1, 1],
// u f_max N) and the disturbance force act on the mass. The sensor reads what the
// spring and the damper pass to the frame, F = k x + c x'. Stepped in closed form
// (semi-implicit Euler, one step per control step): no ODE. The example of a new plant
// (docs/usage.md, "A new plant").
struct SpringDamperParams {
  static constexpr const char* kDoc = "Parameters of the spring-damper (spring_damper.hpp).";
  static const std::vector<ParamField<SpringDamperParams>>& fields();
  double dt = 0.005;         // s
  double mass = 1.0;         // kg
  double stiffness = 400.0;  // N/m (20 rad/s with the 1 kg mass)
  double damping = 8.0;      // N s/m (damping ratio 0.2)
  double force_max = 20.0;   // N, the actuator's force at |u| = 1
  double stroke = 0.1;       // m, the observation's bound on x
  double speed_max = 2.0;    // m/s, the observation's bound on x'
  double reward_scale = 1.0;
  double force_ref = 10.0;  // N: reward = scale max(0, 1 - |F| / force_ref)
  DisturbanceParams disturbance;
};

// Throws std::invalid_argument naming the first field out of its range.
void check_params(const SpringDamperParams& p);

class SpringDamper final : public Plant {
 public:
  static constexpr const char* kDoc = "A one-mass spring-damper on a force sensor.";
  static const std::vector<PlantReadout<SpringDamper>>& readouts();
  explicit SpringDamper(const SpringDamperParams& p = {}, std::uint64_t seed = 0);

  void reset(std::uint64_t seed) override;
  double step(const double* action) override;
  // Observation: the sensor force (N), the mass's position (m) and speed (m/s).
  int n_obs() const override { return 3; }
  int n_act() const override { return 1; }
  void observe(double* out) const override;
  const double* obs_low() const override { return lo_; }
  const double* obs_high() const override { return hi_; }
  int n_joints() const override { return 1; }
  void joint_positions(double* out) const override { out[0] = x_; }
  void joint_velocities(double* out) const override { out[0] = v_; }
  const int* active_joints() const override { return &joint_; }
  // The disturbance of the last step from its motion: m (x'_1 - x'_0) / dt + k x_0 + c x'_0
  // - u f_max (exact: the step's own equations).
  bool estimate_disturbance(double* out) const override;
  // The reward of command u (normalised) against disturbance d with the mass at rest:
  // the sensor then reads k x = d + u f_max.
  bool hindsight_reward(const double* command, const double* disturbance,
                        double* out) const override;
  Scene scene() const override;
  std::string name() const override { return "spring-damper"; }
  const SpringDamperParams& params() const { return p_; }

 private:
  double reward_of(double force) const;
  SpringDamperParams p_;
  Disturbance dist_x_;
  double x_ = 0.0, v_ = 0.0, x0_ = 0.0, v0_ = 0.0, applied_ = 0.0;
  double lo_[3], hi_[3];
  int joint_ = 0;
};

}  // namespace xcsrr::sim

XCSRR_PLANT(SpringDamper, SpringDamperParams)
