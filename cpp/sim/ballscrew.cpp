// SPDX-License-Identifier: MIT
#include "sim/ballscrew.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/ode_init.hpp"
#include "sim/scene_util.hpp"

namespace xcsrr::sim {

const std::vector<ParamField<BallScrewParams>>& BallScrewParams::fields() {
  using P = BallScrewParams;
  // The fields in the struct's order, packed.
  // clang-format off
  static const std::vector<ParamField<P>> f = {
      XCSRR_FIELD(dt), XCSRR_FIELD(substeps), XCSRR_FIELD(gravity), XCSRR_FIELD(carriage_mass),
      XCSRR_FIELD(frame_mass), XCSRR_FIELD(carriage_height), XCSRR_FIELD(stroke),
      XCSRR_FIELD(voltage), XCSRR_FIELD(resistance), XCSRR_FIELD(inductance),
      XCSRR_FIELD(torque_constant), XCSRR_FIELD(emf_constant), XCSRR_FIELD(rotor_inertia),
      XCSRR_FIELD(lead), XCSRR_FIELD(efficiency), XCSRR_FIELD(coulomb), XCSRR_FIELD(viscous),
      XCSRR_FIELD(drive_centring), XCSRR_FIELD(drive_breakaway), XCSRR_FIELD(drive_guard),
      XCSRR_FIELD(disturbance), XCSRR_FIELD(reward_scale), XCSRR_FIELD(force_ref)};
  // clang-format on
  return f;
}

const std::vector<PlantReadout<BallScrew>>& BallScrew::readouts() {
  using B = BallScrew;
  static const std::vector<PlantReadout<B>> r = {
      {"current", 1, [](const B& b, double* o) { o[0] = b.current(); }},
      {"voltage", 1, [](const B& b, double* o) { o[0] = b.voltage(); }},
      {"ratio", 1, [](const B& b, double* o) { o[0] = b.ratio(); }},
      {"reflected_mass", 1, [](const B& b, double* o) { o[0] = b.reflected_mass(); }},
      {"no_load_speed", 1, [](const B& b, double* o) { o[0] = b.no_load_speed(); }},
      {"implicit_gain", 1, [](const B& b, double* o) { o[0] = b.implicit_gain(); }}};
  return r;
}

namespace {

constexpr double kTwoPi = 6.283185307179586;
// Force-mode driver: damping ratio of the centring, the speed (m/s) above which Coulomb
// friction is compensated by the speed's sign alone.
constexpr double kDriveDamping = 0.7, kDriveSpeed = 0.01;

double clampd(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

}  // namespace

void check_params(const BallScrewParams& p) {
  check_ranges("ball-screw", {{"dt", p.dt, 1e-5, 1.0},
                              {"substeps", double(p.substeps), 1, 1000},
                              {"gravity", p.gravity, 1e-3, 1e3},
                              {"carriage_mass", p.carriage_mass, 1e-3, 1e4},
                              {"frame_mass", p.frame_mass, 1e-3, 1e4},
                              {"carriage_height", p.carriage_height, 0, 100},
                              {"stroke", p.stroke, 1e-4, 10},
                              {"voltage", p.voltage, 1e-3, 1e4},
                              {"resistance", p.resistance, 1e-6, 1e6},
                              {"inductance", p.inductance, 1e-9, 1e3},
                              {"torque_constant", p.torque_constant, 1e-6, 1e3},
                              {"emf_constant", p.emf_constant, 1e-6, 1e3},
                              {"rotor_inertia", p.rotor_inertia, 1e-12, 1e3},
                              {"lead", p.lead, 1e-6, 10},
                              {"efficiency", p.efficiency, 1e-3, 1},
                              {"coulomb", p.coulomb, 0, 1e6},
                              {"viscous", p.viscous, 0, 1e6},
                              {"drive_centring", p.drive_centring, 0, 1e3},
                              {"drive_breakaway", p.drive_breakaway, 1e-6, 1e6},
                              {"drive_guard", p.drive_guard, 0, 10},
                              {"reward_scale", p.reward_scale, 1e-6, 1e6},
                              {"force_ref", p.force_ref, 1e-6, 1e9}});
  check_disturbance(p.disturbance, "ball-screw parameter disturbance.");
}

BallScrew::BallScrew(const BallScrewParams& p, std::uint64_t seed) : p_(p) {
  check_params(p_);
  dt_ = p_.dt;
  const double dmax = p_.disturbance.max * std::max(1.0, std::fabs(p_.disturbance.scale));
  const double fb = 2.0 * std::max(dmax, 1.0), vb = 1.2 * no_load_speed();
  lo_[0] = -fb, hi_[0] = fb;
  lo_[1] = -p_.stroke, hi_[1] = p_.stroke;
  lo_[2] = -vb, hi_[2] = vb;
  reset(seed);
}

BallScrew::~BallScrew() { destroy(); }

void BallScrew::destroy() { destroy_world(world_, threading_); }

double BallScrew::ratio() const { return kTwoPi / p_.lead; }

double BallScrew::stall_force() const {
  return p_.efficiency * ratio() * p_.torque_constant * p_.voltage / p_.resistance;
}

double BallScrew::emf_damping() const {
  return p_.efficiency * ratio() * p_.torque_constant * p_.emf_constant * ratio() / p_.resistance;
}

double BallScrew::implicit_gain() const {
  // The sub-step's speed damping c = -dF/dv (back-EMF over the current's mean, viscous).
  const double h = dt_ / p_.substeps, R = p_.resistance, L = p_.inductance;
  const double avg = (L / (R * h)) * (1.0 - std::exp(-h * R / L));
  const double me = p_.carriage_mass + reflected_mass();
  return me / (me + h * (emf_damping() * (1.0 - avg) + p_.viscous));
}
double BallScrew::reflected_mass() const { return p_.rotor_inertia * ratio() * ratio(); }
double BallScrew::no_load_speed() const { return p_.voltage / p_.emf_constant / ratio(); }

void BallScrew::build() {
  ensure_ode();
  destroy();
  world_ = create_world(threading_);
  dWorldSetGravity(world_, 0, -p_.gravity, 0);
  dMass m;
  frame_ = dBodyCreate(world_);
  dMassSetBoxTotal(&m, p_.frame_mass, 2.0 * p_.stroke + 0.2, 0.04, 0.12);
  dBodySetMass(frame_, &m);
  dBodySetPosition(frame_, 0, 0.02, 0);
  // The carriage carries the rotor's reflected mass for the dynamics (see step()).
  carriage_ = dBodyCreate(world_);
  dMassSetBoxTotal(&m, p_.carriage_mass + reflected_mass(), 0.08, 0.06, 0.08);
  dBodySetMass(carriage_, &m);
  dBodySetPosition(carriage_, 0, p_.carriage_height, 0);
  sensor_ = dJointCreateFixed(world_, nullptr);
  dJointAttach(sensor_, frame_, nullptr);
  dJointSetFixed(sensor_);
  dJointSetFeedback(sensor_, &fb_);
  slider_ = dJointCreateSlider(world_, nullptr);
  dJointAttach(slider_, carriage_, frame_);
  dJointSetSliderAxis(slider_, 1, 0, 0);
  dJointSetSliderParam(slider_, dParamLoStop, -p_.stroke);
  dJointSetSliderParam(slider_, dParamHiStop, p_.stroke);
  dJointSetSliderParam(slider_, dParamBounce, 0.0);
  dJointSetSliderParam(slider_, dParamStopERP, 0.9);
  dJointSetFeedback(slider_, &sfb_);
  // Coulomb friction of the screw: a zero-speed motor limited to the friction force.
  dJointSetSliderParam(slider_, dParamVel, 0.0);
  dJointSetSliderParam(slider_, dParamFMax, p_.coulomb);
}

void BallScrew::reset(std::uint64_t seed) {
  build();
  dist_x_.reset(p_.disturbance, stream_seed(seed, 0));
  i_ = v_ = axial_ = acc_ = 0.0;
  t_ = 0.0;
  k_ = 0;
  for (int i = 0; i < 3; ++i) dist_[i] = torque_[i] = force_[i] = 0.0;
  force_[1] = -(p_.frame_mass + p_.carriage_mass) * p_.gravity;
  torque_[2] = 0.0;
  reward_ = p_.reward_scale;
}

double BallScrew::step(const double* action) {
  check_finite(action, 1, "action");
  ensure_ode();
  v_ = clampd(action[0], -1.0, 1.0) * p_.voltage;
  const double fd = dist_x_.next(dt_);
  const double h = dt_ / p_.substeps, k = ratio(), mr = reflected_mass();
  const double R = p_.resistance, L = p_.inductance;
  const double e = std::exp(-h * R / L), avg = (L / (R * h)) * (1.0 - e);
  const double gain = implicit_gain();
  const double* c = dBodyGetPosition(frame_);
  const double speed0 = dJointGetSliderPositionRate(slider_);
  double f[3] = {0, 0, 0}, tq[3] = {0, 0, 0};
  for (int s = 0; s < p_.substeps; ++s) {
    // Armature current exact over the sub-step at frozen speed; its mean drives the nut.
    const double speed = dJointGetSliderPositionRate(slider_);
    const double iinf = (v_ - p_.emf_constant * k * speed) / R;
    const double imean = iinf + (i_ - iinf) * avg;
    i_ = iinf + (i_ - iinf) * e;
    // Linearly implicit in speed (c = -dF/dv, gain = m / (m + h c)): stable for any c.
    // With G the last constraint force along the axis (friction, stops), applying
    // gain F + (gain - 1) G is linearly implicit Euler for m v' = F(v) + G.
    const double drive = p_.efficiency * k * p_.torque_constant * imean - p_.viscous * speed;
    const double force = gain * drive + (gain - 1.0) * axial_;
    dJointAddSliderForce(slider_, force);
    dBodyAddForceAtPos(frame_, fd, 0, 0, 0, p_.carriage_height, 0);
    // The reflected mass has no weight.
    dBodyAddForce(carriage_, 0, mr * p_.gravity, 0);
    dWorldStep(world_, h);
    axial_ = sfb_.f1[0];
    // Load on the sensor about its point (origin); the rotor's reflected mass is no
    // linear momentum, so its inertial force is removed from the reading.
    const double acc = (dJointGetSliderPositionRate(slider_) - speed) / h;
    const double* F = fb_.f1;
    const double* T = fb_.t1;
    const double th[3] = {T[0] + c[1] * F[2] - c[2] * F[1], T[1] + c[2] * F[0] - c[0] * F[2],
                          T[2] + c[0] * F[1] - c[1] * F[0]};
    const double* cp = dBodyGetPosition(carriage_);
    const double corr = mr * acc;
    f[0] -= F[0] - corr, f[1] -= F[1], f[2] -= F[2];
    tq[0] -= th[0];
    tq[1] -= th[1] - cp[2] * corr;
    tq[2] -= th[2] + cp[1] * corr;
  }
  for (int i = 0; i < 3; ++i) {
    force_[i] = f[i] / p_.substeps;
    torque_[i] = tq[i] / p_.substeps;
  }
  check_finite(force_, 3, "sensor force");
  check_finite(torque_, 3, "sensor torque");
  dist_[0] = fd, dist_[1] = 0.0, dist_[2] = 0.0;
  acc_ = (dJointGetSliderPositionRate(slider_) - speed0) / dt_;
  t_ += dt_;
  ++k_;
  reward_ = p_.reward_scale * std::max(0.0, 1.0 - std::fabs(force_[0]) / p_.force_ref);
  return reward_;
}

void BallScrew::observe(double* out) const {
  const double v[3] = {force_[0], dJointGetSliderPosition(slider_),
                       dJointGetSliderPositionRate(slider_)};
  for (int i = 0; i < 3; ++i) out[i] = clampd(v[i], lo_[i], hi_[i]);
}

bool BallScrew::estimate_disturbance(double* out) const {
  out[0] = force_[0] + p_.carriage_mass * acc_;
  return true;
}

bool BallScrew::hindsight_reward(const double* command, const double* disturbance,
                                 double* out) const {
  // The nut force f accelerates carriage and rotor, (m_c + m_r) x'' = f, and the sensor
  // reads F_x = F_d - m_c x'' (docs/physics.md).
  check_finite(command, 1, "command");
  check_finite(disturbance, 1, "disturbance");
  const double mc = p_.carriage_mass;
  const double F = disturbance[0] - mc * command[0] / (mc + reflected_mass());
  *out = p_.reward_scale * std::max(0.0, 1.0 - std::fabs(F) / p_.force_ref);
  return true;
}

bool BallScrew::force_drive(const double* force, double* out) const {
  check_finite(force, 1, "force");
  const double x = dJointGetSliderPosition(slider_), v = dJointGetSliderPositionRate(slider_);
  const double me = p_.carriage_mass + reflected_mass();
  const double stall = stall_force(), emf = emf_damping();
  const double wn = kTwoPi * p_.drive_centring;
  // The net force wanted on the carriage: the command, the centring spring and damper,
  // and in the guard zone a spring of half the stall force over the zone's depth and a
  // critically damped damper while moving outward.
  double f = force[0] - me * wn * wn * x - 2.0 * kDriveDamping * me * wn * v;
  const double over = std::fabs(x) - (p_.stroke - p_.drive_guard);
  if (p_.drive_guard > 0.0 && over > 0.0) {
    const double kg = 0.5 * stall / p_.drive_guard;
    f -= std::copysign(kg * over, x);
    if (v * x > 0.0) f -= 2.0 * std::sqrt(kg * me) * v;
  }
  // The voltage is held over the step while the back-EMF rises with the speed: the step's
  // net force is the implicit gain times the drive's less friction (the step's own
  // discretisation), so the wanted net force is divided by it. Coulomb friction is
  // compensated by the speed's sign above kDriveSpeed; below it blended with the
  // command's (in proportion below drive_breakaway), continuous in both.
  const double s = v / kDriveSpeed;
  const double coulomb =
      std::fabs(s) >= 1.0
          ? std::copysign(p_.coulomb, v)
          : p_.coulomb *
                clampd(s + (1.0 - std::fabs(s)) * force[0] / p_.drive_breakaway, -1.0, 1.0);
  out[0] = clampd((f / implicit_gain() + coulomb + (emf + p_.viscous) * v) / stall, -1.0, 1.0);
  return true;
}

void BallScrew::joint_positions(double* out) const { out[0] = dJointGetSliderPosition(slider_); }
void BallScrew::joint_velocities(double* out) const {
  out[0] = dJointGetSliderPositionRate(slider_);
}

Scene BallScrew::scene() const {
  Scene s;
  const float plate[4] = {0.35f, 0.36f, 0.40f, 1.0f};
  const float frame[4] = {0.55f, 0.57f, 0.62f, 1.0f};
  const float screw[4] = {0.75f, 0.75f, 0.70f, 1.0f};
  const float cart[4] = {0.85f, 0.25f, 0.20f, 1.0f};
  const float motor[4] = {0.20f, 0.40f, 0.85f, 1.0f};
  const float arrow[4] = {0.95f, 0.55f, 0.05f, 1.0f};
  // Sensor plate, frame, screw, motor at the -X end, carriage.
  s.push_back(make_cylinder(0, -0.01, 0, 1, 0.06, 0.02, plate));
  s.push_back(
      make_box(dBodyGetPosition(frame_), nullptr, 2.0 * p_.stroke + 0.2, 0.04, 0.12, frame));
  const double len = 2.0 * p_.stroke + 0.12;
  s.push_back(make_cylinder(0, p_.carriage_height, 0, 0, 0.008, len, screw));
  s.push_back(make_cylinder(-0.5 * len - 0.04, p_.carriage_height, 0, 0, 0.03, 0.08, motor));
  s.push_back(make_box(dBodyGetPosition(carriage_), nullptr, 0.08, 0.06, 0.08, cart));
  // Disturbance arrow at the carriage height (0.01 m per N), ending at the frame end.
  if (dist_[0] != 0.0) {
    const double kx = 0.01 * dist_[0];
    const double tail[3] = {0.5 * len + 0.06 - kx, p_.carriage_height + 0.06, 0};
    s.push_back(make_arrow(tail, kx, 0, 0, arrow));
  }
  return s;
}

}  // namespace xcsrr::sim
