// SPDX-License-Identifier: MIT
#include "sim/torso.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/ode_init.hpp"
#include "sim/scene_util.hpp"

namespace xcsrr::sim {

const std::vector<ParamField<TorsoParams>>& TorsoParams::fields() {
  using P = TorsoParams;
  // The fields in the struct's order, packed.
  // clang-format off
  static const std::vector<ParamField<P>> f = {
      XCSRR_FIELD(dt), XCSRR_FIELD(substeps), XCSRR_FIELD(iterations), XCSRR_FIELD(gravity),
      XCSRR_FIELD(base_mass), XCSRR_FIELD(base_height), XCSRR_FIELD(column_mass),
      XCSRR_FIELD(column_height), XCSRR_FIELD(mass_x), XCSRR_FIELD(height_x), XCSRR_FIELD(stroke_x),
      XCSRR_FIELD(mass_y), XCSRR_FIELD(height_y), XCSRR_FIELD(stroke_y), XCSRR_FIELD(mass_z),
      XCSRR_FIELD(height_z), XCSRR_FIELD(stroke_z), XCSRR_FIELD(motor_kp), XCSRR_FIELD(motor_vmax),
      XCSRR_FIELD(motor_fmax), XCSRR_FIELD(yaw), XCSRR_FIELD(yaw_kp), XCSRR_FIELD(yaw_vmax),
      XCSRR_FIELD(yaw_tmax), XCSRR_FIELD(drive_z), XCSRR_FIELD(weld_idle),
      XCSRR_FIELD(shoulder_height), XCSRR_FIELD(disturbance), XCSRR_FIELD(disturb_x),
      XCSRR_FIELD(disturb_z), XCSRR_FIELD(reward_scale), XCSRR_FIELD(moment_ref),
      XCSRR_FIELD(force_ref), XCSRR_FIELD(force_weight)};
  // clang-format on
  return f;
}

const std::vector<PlantReadout<Torso>>& Torso::readouts() {
  static const std::vector<PlantReadout<Torso>> r = {
      {"moment_ref", 1, [](const Torso& t, double* o) { o[0] = t.moment_ref(); }},
      {"targets", 4, [](const Torso& t, double* o) { std::copy_n(t.targets(), 4, o); }}};
  return r;
}

namespace {

double clampd(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

}  // namespace

void check_params(const TorsoParams& p) {
  check_ranges("torso", {{"dt", p.dt, 1e-5, 1.0},
                         {"substeps", double(p.substeps), 1, 1000},
                         {"iterations", double(p.iterations), 0, 10000},
                         {"gravity", p.gravity, 1e-3, 1e3},
                         {"base_mass", p.base_mass, 1e-3, 1e4},
                         {"column_mass", p.column_mass, 1e-3, 1e4},
                         {"mass_x", p.mass_x, 1e-3, 1e4},
                         {"mass_y", p.mass_y, 1e-3, 1e4},
                         {"mass_z", p.mass_z, 1e-3, 1e4},
                         {"base_height", p.base_height, -100, 100},
                         {"column_height", p.column_height, -100, 100},
                         {"height_x", p.height_x, -100, 100},
                         {"height_y", p.height_y, -100, 100},
                         {"height_z", p.height_z, -100, 100},
                         {"stroke_x", p.stroke_x, 1e-4, 10},
                         {"stroke_y", p.stroke_y, 1e-4, 10},
                         {"stroke_z", p.stroke_z, 1e-4, 10},
                         {"motor_kp", p.motor_kp, 1e-3, 1e6},
                         {"motor_vmax", p.motor_vmax, 1e-6, 1e3},
                         {"motor_fmax", p.motor_fmax, 1e-3, 1e7},
                         {"yaw", p.yaw, -1e3, 1e3},
                         {"yaw_kp", p.yaw_kp, 1e-3, 1e6},
                         {"yaw_vmax", p.yaw_vmax, 1e-6, 1e3},
                         {"yaw_tmax", p.yaw_tmax, 1e-3, 1e7},
                         {"shoulder_height", p.shoulder_height, -100, 100},
                         {"reward_scale", p.reward_scale, 1e-6, 1e6},
                         {"moment_ref", p.moment_ref, -1e9, 1e9},
                         {"force_ref", p.force_ref, 1e-6, 1e9},
                         {"force_weight", p.force_weight, 0, 1e6}});
  check_disturbance(p.disturbance, "torso parameter disturbance.");
}

Torso::Torso(const TorsoParams& p, std::uint64_t seed) : p_(p) {
  check_params(p_);
  dt_ = p_.dt;
  na_ = p_.drive_z ? 2 : 1;
  // Observation bounds: static moment range (mass at a stroke end plus the largest
  // disturbance moment) and force range, doubled; mass positions within the strokes.
  const double dmax = p_.disturbance.max * std::max(1.0, std::fabs(p_.disturbance.scale));
  for (int k = 0; k < na_; ++k) {
    const bool z = (k == 1);
    const double m = z ? p_.mass_z : p_.mass_x, s = z ? p_.stroke_z : p_.stroke_x;
    const double mb = 2.0 * (m * p_.gravity * s + std::fabs(p_.shoulder_height) * dmax);
    const double fb = 2.0 * std::max(dmax, 1.0);
    lo_[3 * k] = -mb, hi_[3 * k] = mb;
    lo_[3 * k + 1] = -fb, hi_[3 * k + 1] = fb;
    lo_[3 * k + 2] = -s, hi_[3 * k + 2] = s;
  }
  reset(seed);
}

Torso::~Torso() { destroy(); }

void Torso::destroy() { destroy_world(world_, threading_); }

double Torso::moment_ref() const {
  return p_.moment_ref > 0.0 ? p_.moment_ref
                             : std::max(1e-9, std::fabs(p_.shoulder_height) * p_.disturbance.max);
}

// One rigid trunk: frame, column (at its yaw) and the idle masses at their centres.
void Torso::build_welded_trunk(const double* masses, const double* heights, const double* Ry) {
  dMass total, part;
  dMassSetZero(&total);
  auto add = [&](double m, double y, double lx, double ly, double lz, const double* R) {
    dMassSetBoxTotal(&part, m, lx, ly, lz);
    if (R) {
      dMatrix3 r = {R[0], R[1], R[2], 0, R[3], R[4], R[5], 0, R[6], R[7], R[8], 0};
      dMassRotate(&part, r);
    }
    dMassTranslate(&part, 0, y, 0);
    dMassAdd(&total, &part);
  };
  add(p_.base_mass, p_.base_height, 0.30, 0.20, 0.20, nullptr);
  add(p_.column_mass, p_.column_height, 0.08, 0.30, 0.08, Ry);
  for (int i = 0; i < 3; ++i)
    if (welded_[i + 1]) add(masses[i], heights[i], 0.08, 0.08, 0.08, nullptr);
  const double c[3] = {total.c[0], total.c[1], total.c[2]};
  dMassTranslate(&total, -c[0], -c[1], -c[2]);
  base_ = dBodyCreate(world_);
  dBodySetMass(base_, &total);
  dBodySetPosition(base_, c[0], c[1], c[2]);
  column_ = base_;
}

// The hip sensor, the column's hinge and the masses' sliders (of the column's frame when
// welded) with their stroke stops.
void Torso::build_joints(const double* strokes, const double* Ry) {
  // Hip sensor: fixed joint between the trunk frame and the world, with feedback.
  hip_ = dJointCreateFixed(world_, nullptr);
  dJointAttach(hip_, base_, nullptr);
  dJointSetFixed(hip_);
  dJointSetFeedback(hip_, &fb_);
  // Column rotation about the vertical axis.
  yaw_ = nullptr;
  if (!welded_[0]) {
    yaw_ = dJointCreateHinge(world_, nullptr);
    dJointAttach(yaw_, column_, base_);
    dJointSetHingeAnchor(yaw_, 0, p_.column_height, 0);
    dJointSetHingeAxis(yaw_, 0, 1, 0);
    dJointSetHingeParam(yaw_, dParamFMax, p_.yaw_tmax);
  }
  // Prismatic joints along X, Y, Z (of the column's frame when welded) with stroke stops.
  for (int i = 0; i < 3; ++i) {
    slider_[i] = nullptr;
    if (welded_[i + 1]) continue;
    slider_[i] = dJointCreateSlider(world_, nullptr);
    dJointAttach(slider_[i], mass_[i], column_);
    if (welded_[0])
      dJointSetSliderAxis(slider_[i], Ry[0 + i], Ry[3 + i], Ry[6 + i]);
    else
      dJointSetSliderAxis(slider_[i], i == 0, i == 1, i == 2);
    dJointSetSliderParam(slider_[i], dParamLoStop, -strokes[i]);
    dJointSetSliderParam(slider_[i], dParamHiStop, strokes[i]);
    dJointSetSliderParam(slider_[i], dParamBounce, 0.0);
    dJointSetSliderParam(slider_[i], dParamStopERP, 0.9);
    dJointSetSliderParam(slider_[i], dParamFMax, p_.motor_fmax);
  }
}

void Torso::build() {
  ensure_ode();
  destroy();
  world_ = create_world(threading_);
  dWorldSetGravity(world_, 0, -p_.gravity, 0);
  if (p_.iterations > 0) dWorldSetQuickStepNumIterations(world_, p_.iterations);
  // Bodies: point-like masses with small box inertias.
  auto body = [&](double m, double y, double lx, double ly, double lz) {
    dBodyID b = dBodyCreate(world_);
    dMass ms;
    dMassSetBoxTotal(&ms, m, lx, ly, lz);
    dBodySetMass(b, &ms);
    dBodySetPosition(b, 0, y, 0);
    return b;
  };
  const double masses[3] = {p_.mass_x, p_.mass_y, p_.mass_z};
  const double heights[3] = {p_.height_x, p_.height_y, p_.height_z};
  const double strokes[3] = {p_.stroke_x, p_.stroke_y, p_.stroke_z};
  const bool driven[3] = {true, false, p_.drive_z};
  for (int j = 0; j < 4; ++j) welded_[j] = p_.weld_idle && (j == 0 || !driven[j - 1]);
  const double cy = std::cos(p_.yaw), sy = std::sin(p_.yaw);
  const double Ry[9] = {cy, 0, sy, 0, 1, 0, -sy, 0, cy};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) yaw_rot_[4 * r + c] = c < 3 ? Ry[3 * r + c] : 0.0;
  if (p_.weld_idle) {
    build_welded_trunk(masses, heights, Ry);
  } else {
    base_ = body(p_.base_mass, p_.base_height, 0.30, 0.20, 0.20);
    column_ = body(p_.column_mass, p_.column_height, 0.08, 0.30, 0.08);
  }
  for (int i = 0; i < 3; ++i)
    mass_[i] = welded_[i + 1] ? nullptr : body(masses[i], heights[i], 0.08, 0.08, 0.08);
  build_joints(strokes, Ry);
}

void Torso::reset(std::uint64_t seed) {
  build();
  dx_.reset(p_.disturbance, stream_seed(seed, 0));
  dz_.reset(p_.disturbance, stream_seed(seed, 2));
  target_[0] = p_.yaw;
  target_[1] = target_[2] = target_[3] = 0.0;
  t_ = 0.0;
  k_ = 0;
  reward_ = 0.0;
  for (int i = 0; i < 3; ++i) dist_[i] = 0.0;
  // Sensor at rest: the weight and the moments of the masses at their positions.
  double m = p_.base_mass + p_.column_mass + p_.mass_x + p_.mass_y + p_.mass_z;
  force_[0] = 0.0, force_[1] = -m * p_.gravity, force_[2] = 0.0;
  torque_[0] = torque_[1] = torque_[2] = 0.0;
  reward_ = reward_of(force_, torque_);
}

void Torso::servo() {
  // Column yaw servo, then the three linear motors' position servos.
  if (yaw_) {
    const double yerr = target_[0] - dJointGetHingeAngle(yaw_);
    dJointSetHingeParam(yaw_, dParamVel, clampd(p_.yaw_kp * yerr, -p_.yaw_vmax, p_.yaw_vmax));
  }
  for (int i = 0; i < 3; ++i) {
    if (!slider_[i]) continue;
    const double err = target_[i + 1] - dJointGetSliderPosition(slider_[i]);
    dJointSetSliderParam(slider_[i], dParamVel,
                         clampd(p_.motor_kp * err, -p_.motor_vmax, p_.motor_vmax));
  }
}

double Torso::reward_of(const double* f, const double* tq) const {
  const double mref = moment_ref();
  double e2 = 0.0;
  // X drives the moment about Z; Z drives the moment about X.
  e2 += (tq[2] / mref) * (tq[2] / mref) +
        p_.force_weight * (f[0] / p_.force_ref) * (f[0] / p_.force_ref);
  if (na_ == 2)
    e2 += (tq[0] / mref) * (tq[0] / mref) +
          p_.force_weight * (f[2] / p_.force_ref) * (f[2] / p_.force_ref);
  return p_.reward_scale * std::max(0.0, 1.0 - std::sqrt(e2));
}

double Torso::step(const double* action) {
  check_finite(action, na_, "action");
  ensure_ode();
  const double strokes[4] = {0.0, p_.stroke_x, p_.stroke_y, p_.stroke_z};
  for (int k = 0; k < na_; ++k) {
    const int j = active_[k];
    target_[j] = clampd(action[k], -1.0, 1.0) * strokes[j];
  }
  // The disturbance is held over the control step.
  const double fx = p_.disturb_x ? dx_.next(dt_) : 0.0;
  const double fz = p_.disturb_z ? dz_.next(dt_) : 0.0;
  const double h = dt_ / p_.substeps;
  const double* c = dBodyGetPosition(base_);
  double f[3] = {0, 0, 0}, tq[3] = {0, 0, 0};
  for (int s = 0; s < p_.substeps; ++s) {
    servo();
    dBodyAddForceAtPos(column_, fx, 0, fz, 0, p_.shoulder_height, 0);
    if (p_.iterations > 0)
      dWorldQuickStep(world_, h);
    else
      dWorldStep(world_, h);
    // Load on the support: minus the joint's force on the frame, and minus its torque
    // moved from the frame's centre of mass to the hip point (the origin).
    const double* F = fb_.f1;
    const double* T = fb_.t1;
    const double th[3] = {T[0] + c[1] * F[2] - c[2] * F[1], T[1] + c[2] * F[0] - c[0] * F[2],
                          T[2] + c[0] * F[1] - c[1] * F[0]};
    for (int i = 0; i < 3; ++i) f[i] -= F[i], tq[i] -= th[i];
  }
  for (int i = 0; i < 3; ++i) {
    force_[i] = f[i] / p_.substeps;
    torque_[i] = tq[i] / p_.substeps;
  }
  check_finite(force_, 3, "hip force");
  check_finite(torque_, 3, "hip torque");
  dist_[0] = fx, dist_[1] = 0.0, dist_[2] = fz;
  t_ += dt_;
  ++k_;
  reward_ = reward_of(force_, torque_);
  return reward_;
}

void Torso::observe(double* out) const {
  for (int k = 0; k < na_; ++k) {
    const bool z = (k == 1);
    double v[3] = {z ? torque_[0] : torque_[2], z ? force_[2] : force_[0],
                   dJointGetSliderPosition(slider_[z ? 2 : 0])};
    for (int i = 0; i < 3; ++i) out[3 * k + i] = clampd(v[i], lo_[3 * k + i], hi_[3 * k + i]);
  }
}

bool Torso::estimate_disturbance(double* out) const {
  // The sensor's balance of each axis (docs/physics.md): X: M_z = -m g x - h F_d + m y x''
  // and F_x = F_d - m x'', so F_d = (M_z + m g x + y F_x) / (y - h); Z: M_x = m g z + h F_d
  // - m y z'' and F_z = F_d - m z'', so F_d = (M_x - m g z - y F_z) / (h - y).
  const double h = p_.shoulder_height, g = p_.gravity;
  for (int k = 0; k < na_; ++k) {
    const bool z = (k == 1);
    const double m = z ? p_.mass_z : p_.mass_x, y = z ? p_.height_z : p_.height_x;
    const double M = z ? -torque_[0] : torque_[2], F = z ? force_[2] : force_[0];
    const double q = dJointGetSliderPosition(slider_[z ? 2 : 0]);
    out[k] = (M + m * g * q + y * F) / (y - h);
  }
  return true;
}

bool Torso::hindsight_reward(const double* command, const double* disturbance, double* out) const {
  // Each driven mass at rest at its command: along X (Z with M = -M_x) the sensor reads
  // M = -m g x - h F_d and F = F_d (docs/physics.md), the load the reward weighs.
  check_finite(command, na_, "command");
  check_finite(disturbance, na_, "disturbance");
  const double mref = moment_ref(), h = p_.shoulder_height, g = p_.gravity;
  double e2 = 0.0;
  for (int k = 0; k < na_; ++k) {
    const bool z = (k == 1);
    const double m = z ? p_.mass_z : p_.mass_x, stroke = z ? p_.stroke_z : p_.stroke_x;
    const double M = -m * g * clampd(command[k], -1.0, 1.0) * stroke - h * disturbance[k];
    const double F = disturbance[k] / p_.force_ref;
    e2 += (M / mref) * (M / mref) + p_.force_weight * F * F;
  }
  *out = p_.reward_scale * std::max(0.0, 1.0 - std::sqrt(e2));
  return true;
}

void Torso::joint_positions(double* out) const {
  // Welded joints sit at their targets (the yaw at p.yaw, idle sliders at 0).
  out[0] = yaw_ ? dJointGetHingeAngle(yaw_) : p_.yaw;
  for (int i = 0; i < 3; ++i) out[i + 1] = slider_[i] ? dJointGetSliderPosition(slider_[i]) : 0.0;
}

void Torso::joint_velocities(double* out) const {
  out[0] = yaw_ ? dJointGetHingeAngleRate(yaw_) : 0.0;
  for (int i = 0; i < 3; ++i)
    out[i + 1] = slider_[i] ? dJointGetSliderPositionRate(slider_[i]) : 0.0;
}

Scene Torso::scene() const {
  Scene s;
  const float frame[4] = {0.55f, 0.57f, 0.62f, 1.0f};
  const float rail[4] = {0.35f, 0.36f, 0.40f, 1.0f};
  const float colors[3][4] = {
      {0.85f, 0.25f, 0.20f, 1.0f}, {0.25f, 0.65f, 0.30f, 1.0f}, {0.20f, 0.40f, 0.85f, 1.0f}};
  // Hip sensor disc right under the trunk plate (the sensor joins them), and the plate.
  const double frame_at[3] = {0.0, p_.base_height, 0.0};
  const double* fp = p_.weld_idle ? frame_at : dBodyGetPosition(base_);
  const double plate_h = 0.05, disc_h = 0.03;
  s.push_back(make_cylinder(0, fp[1] - 0.5 * plate_h - 0.5 * disc_h, 0, 1, 0.09, disc_h, rail));
  s.push_back(make_box(fp, dBodyGetRotation(base_), 0.30, plate_h, 0.22, frame));
  // Rotating column up to the shoulder.
  const double* cp = dBodyGetPosition(column_);
  s.push_back(make_cylinder(cp[0], 0.5 * (p_.base_height + p_.shoulder_height), cp[2], 1, 0.03,
                            p_.shoulder_height - p_.base_height, frame));
  // Rails (the strokes) and the sliding masses.
  const double strokes[3] = {p_.stroke_x, p_.stroke_y, p_.stroke_z};
  const double heights[3] = {p_.height_x, p_.height_y, p_.height_z};
  const double* R = welded_[0] ? yaw_rot_ : dBodyGetRotation(column_);
  for (int i = 0; i < 3; ++i) {
    double ext[3] = {0.015, 0.015, 0.015};
    ext[i] = 2.0 * strokes[i] + 0.08;
    const double pc[3] = {cp[0], heights[i], cp[2]};
    s.push_back(make_box(pc, R, ext[0], ext[1], ext[2], rail));
    const double idle[3] = {cp[0], heights[i], cp[2]};
    const double* mp = mass_[i] ? dBodyGetPosition(mass_[i]) : idle;
    s.push_back(make_sphere(mp, 0.04, colors[i]));
  }
  // Shoulder bar and the disturbance arrow ending at the shoulder point (0.04 m per N).
  const double sp[3] = {cp[0], p_.shoulder_height, cp[2]};
  s.push_back(make_box(sp, R, 0.34, 0.03, 0.05, frame));
  const float red[4] = {0.95f, 0.55f, 0.05f, 1.0f};
  if (dist_[0] != 0.0 || dist_[2] != 0.0) {
    const double k = 0.04;
    const double tail[3] = {sp[0] - k * dist_[0], sp[1], sp[2] - k * dist_[2]};
    s.push_back(make_arrow(tail, k * dist_[0], 0.0, k * dist_[2], red));
  }
  return s;
}

}  // namespace xcsrr::sim
