// SPDX-License-Identifier: MIT
#pragma once
#include <ode/ode.h>

#include "sim/disturbance.hpp"
#include "sim/plant.hpp"
#include "sim/plant_table.hpp"

namespace xcsrr::sim {

// Parameters of the ball-screw rig (docs/physics.md gives each one's source or
// assumption). SI units; the axis is X (horizontal), Y is vertical.
struct BallScrewParams {
  static constexpr const char* kDoc = "Parameters of the ball-screw rig (docs/physics.md).";
  static const std::vector<ParamField<BallScrewParams>>& fields();
  double dt = 0.005;  // control step
  int substeps = 1;   // ODE steps per control step
  double gravity = 9.81;
  double carriage_mass = 2.0, frame_mass = 5.0;
  double carriage_height = 0.08;  // above the sensor point
  double stroke = 0.10;           // +- from the centre
  // 12 V brushed DC motor and screw.
  double voltage = 12.0;            // supply (action 1 = +voltage)
  double resistance = 2.3;          // ohm
  double inductance = 0.24e-3;      // H
  double torque_constant = 0.0235;  // N m / A
  double emf_constant = 0.0235;     // V s / rad
  double rotor_inertia = 1.07e-6;   // kg m^2
  double lead = 0.010;              // m per revolution
  double efficiency = 0.9;
  double coulomb = 2.0;  // N, at the nut
  double viscous = 5.0;  // N s / m
  // Disturbance force along X on the frame at the carriage height.
  DisturbanceParams disturbance{DisturbanceParams::Cycles, 10.0, 0.5, 0.0, false, 1.5, 3.0, 1.0};
  // Force-mode driver (BallScrew::force_drive): a centring spring and damper of this
  // natural frequency (Hz, damping ratio 0.7), the command at rest below which friction
  // is compensated in proportion (N), and the guard zone before each stroke stop (m).
  double drive_centring = 0.4, drive_breakaway = 0.5, drive_guard = 0.02;
  // Reward: scale * max(0, 1 - |F_x| / force_ref).
  double reward_scale = 10.0, force_ref = 10.0;
};

// Throws std::invalid_argument naming the first field of p outside its range (the ranges
// are in the .cpp: positive masses, lengths and gains, dt in [1e-5, 1] s, every value
// finite and bounded; the disturbance as check_disturbance).
void check_params(const BallScrewParams& p);

// One-axis rig: a frame on a force sensor (fixed joint with feedback) carrying a
// carriage on a slider, driven through a ball screw by a DC motor whose voltage is the
// action. Joint 0: carriage position (m). Observation: total sensor force along X (N),
// carriage position (m), carriage speed (m/s).
class BallScrew final : public Plant {
 public:
  static constexpr const char* kDoc = "The one-axis ball-screw rig on a force sensor.";
  static const std::vector<PlantReadout<BallScrew>>& readouts();
  explicit BallScrew(const BallScrewParams& p = BallScrewParams(), std::uint64_t seed = 0);
  ~BallScrew() override;
  BallScrew(const BallScrew&) = delete;
  BallScrew& operator=(const BallScrew&) = delete;

  void reset(std::uint64_t seed) override;
  double step(const double* action) override;
  int n_obs() const override { return 3; }
  int n_act() const override { return 1; }
  void observe(double* out) const override;
  const double* obs_low() const override { return lo_; }
  const double* obs_high() const override { return hi_; }
  int n_joints() const override { return 1; }
  void joint_positions(double* out) const override;
  void joint_velocities(double* out) const override;
  const int* active_joints() const override { return active_; }
  // The sensor's balance F_x = F_d - m_c x'' (docs/physics.md) with the carriage's mean
  // acceleration over the last step: exact while the frame holds still.
  bool estimate_disturbance(double* out) const override;
  bool hindsight_reward(const double* command, const double* disturbance,
                        double* out) const override;
  // The voltage (normalised) that makes the nut push the carriage with `force` (N): the
  // motor's back-EMF and the viscous friction compensated, Coulomb friction compensated
  // by the sign of the speed (at rest, of the command: in proportion below
  // drive_breakaway), plus a centring spring and damper and, inside the guard zone, a
  // spring and (moving outward) a damper toward the centre, clipped to [-1, 1]
  // (docs/physics.md).
  bool force_drive(const double* force, double* out) const override;
  Scene scene() const override;
  std::string name() const override { return "ballscrew"; }

  const BallScrewParams& params() const { return p_; }
  double current() const { return i_; }
  double voltage() const { return v_; }
  // Screw ratio (rad/m), rotor mass reflected to the nut (kg), no-load speed (m/s).
  double ratio() const;
  double reflected_mass() const;
  double no_load_speed() const;
  // The motor's force on the nut at stall, eta k Kt V / R (N), and the back-EMF's speed
  // damping at the nut, eta k Kt Ke k / R (N s/m).
  double stall_force() const;
  double emf_damping() const;
  // m / (m + h c): the step's linearly implicit factor of the speed damping c (back-EMF
  // and viscous) over a sub-step h (docs/physics.md).
  double implicit_gain() const;

 private:
  void build();
  void destroy();
  BallScrewParams p_;
  int active_[1] = {0};
  double lo_[3], hi_[3];
  Disturbance dist_x_;
  double i_ = 0.0, v_ = 0.0;
  dWorldID world_ = nullptr;
  dThreadingImplementationID threading_ = nullptr;  // the world's own (ode_init.hpp)
  dBodyID frame_ = nullptr, carriage_ = nullptr;
  dJointID sensor_ = nullptr, slider_ = nullptr;
  dJointFeedback fb_{}, sfb_{};
  double axial_ = 0.0;  // last slider constraint force on the carriage along X
  double acc_ = 0.0;    // the carriage's mean acceleration over the last step
};

}  // namespace xcsrr::sim

XCSRR_PLANT(BallScrew, BallScrewParams)
