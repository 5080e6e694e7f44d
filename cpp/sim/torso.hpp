// SPDX-License-Identifier: MIT
#pragma once
#include <ode/ode.h>

#include "sim/disturbance.hpp"
#include "sim/plant.hpp"
#include "sim/plant_table.hpp"

namespace xcsrr::sim {

// Parameters of the R3P torso (docs/physics.md gives each one's source or assumption).
// Lengths in m, masses in kg, forces in N, times in s. Heights are above the hip point,
// which is the world origin; Y is vertical.
struct TorsoParams {
  static constexpr const char* kDoc = "Parameters of the torso (docs/physics.md).";
  static const std::vector<ParamField<TorsoParams>>& fields();
  double dt = 0.005;   // control step
  int substeps = 1;    // ODE steps per control step
  int iterations = 0;  // 0: exact solver (dWorldStep); > 0: dWorldQuickStep iterations
  double gravity = 9.81;
  // Five mass points: trunk frame, rotating column, and the X, Y, Z sliding masses.
  double base_mass = 8.0, base_height = 0.15;
  double column_mass = 4.0, column_height = 0.30;
  double mass_x = 6.0, height_x = 0.40, stroke_x = 0.10;
  double mass_y = 2.0, height_y = 0.25, stroke_y = 0.05;
  double mass_z = 6.0, height_z = 0.35, stroke_z = 0.10;
  // Linear motors: position servo (rate gain kp, 1/s) with speed and force limits.
  double motor_kp = 40.0, motor_vmax = 0.5, motor_fmax = 200.0;
  // Column rotation about Y: held at yaw (rad) by its own servo.
  double yaw = 0.0, yaw_kp = 40.0, yaw_vmax = 2.0, yaw_tmax = 100.0;
  // Driven motors: X only (the paper) or X and Z.
  bool drive_z = false;
  // Disturbance forces along X and Z at the shoulder point (0, shoulder_height, 0).
  double shoulder_height = 0.45;
  DisturbanceParams disturbance{};
  bool disturb_x = true, disturb_z = true;
  // Reward: scale * max(0, 1 - e), e = sqrt(sum over driven axes of (M/moment_ref)^2
  // + force_weight * (F/force_ref)^2); moment_ref <= 0 means shoulder_height * max.
  double reward_scale = 10.0, moment_ref = 0.0, force_ref = 10.0, force_weight = 0.0;
  // Joints no action drives (yaw, the Y slider, and Z with X alone) held rigid: their
  // bodies merge into the trunk, so the solver carries only the hip sensor and the driven
  // sliders (about 3x faster). false: every joint is a servo-held ODE joint.
  bool weld_idle = true;
};

// Throws std::invalid_argument naming the first field of p outside its range (the ranges
// are in the .cpp: positive masses, lengths and gains, dt in [1e-5, 1] s, every value
// finite and bounded; the disturbance as check_disturbance).
void check_params(const TorsoParams& p);

// The ROBIAN-like torso: a trunk frame fixed to the world through the 6-axis hip sensor
// (a fixed joint with feedback), a column rotating about Y on it, and three prismatic
// joints on the column carrying masses along X, Y and Z.
// Joints: 0 yaw (rad), 1 X slider, 2 Y slider, 3 Z slider (m).
// Observation per driven axis (X, then Z): the tipping moment about the perpendicular
// horizontal axis (M_z for X, M_x for Z; N m), the hip force along the axis (N) and the
// mass position (m).
class Torso final : public Plant {
 public:
  static constexpr const char* kDoc = "The R3P torso on the 6-axis hip sensor.";
  static const std::vector<PlantReadout<Torso>>& readouts();
  explicit Torso(const TorsoParams& p = TorsoParams(), std::uint64_t seed = 0);
  ~Torso() override;
  Torso(const Torso&) = delete;
  Torso& operator=(const Torso&) = delete;

  void reset(std::uint64_t seed) override;
  double step(const double* action) override;
  int n_obs() const override { return 3 * na_; }
  int n_act() const override { return na_; }
  void observe(double* out) const override;
  bool estimate_disturbance(double* out) const override;
  bool hindsight_reward(const double* command, const double* disturbance,
                        double* out) const override;
  const double* obs_low() const override { return lo_; }
  const double* obs_high() const override { return hi_; }
  int n_joints() const override { return 4; }
  void joint_positions(double* out) const override;
  void joint_velocities(double* out) const override;
  const int* active_joints() const override { return active_; }
  Scene scene() const override;
  std::string name() const override { return "torso"; }

  const TorsoParams& params() const { return p_; }
  // Servo targets of the four joints (rad, m).
  const double* targets() const { return target_; }
  // The reward of a sensor load (force, torque) under these parameters.
  double reward_of(const double* force, const double* torque) const;
  // Moment reference used by the reward (N m).
  double moment_ref() const;

 private:
  void build();
  void build_welded_trunk(const double* masses, const double* heights, const double* Ry);
  void build_joints(const double* strokes, const double* Ry);
  void destroy();
  void servo();
  TorsoParams p_;
  int na_ = 1;
  int active_[2] = {1, 3};
  double lo_[6], hi_[6];
  double target_[4] = {0, 0, 0, 0};
  Disturbance dx_, dz_;
  dWorldID world_ = nullptr;
  dThreadingImplementationID threading_ = nullptr;  // the world's own (ode_init.hpp)
  dBodyID base_ = nullptr, column_ = nullptr, mass_[3] = {nullptr, nullptr, nullptr};
  dJointID hip_ = nullptr, yaw_ = nullptr, slider_[3] = {nullptr, nullptr, nullptr};
  dJointFeedback fb_{};
  bool welded_[4] = {false, false, false, false};            // per joint: merged into the trunk
  dMatrix3 yaw_rot_ = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};  // column rotation (ODE 3x4)
};

}  // namespace xcsrr::sim

XCSRR_PLANT(Torso, TorsoParams)
