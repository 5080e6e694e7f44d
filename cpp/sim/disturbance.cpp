// SPDX-License-Identifier: MIT
#include "sim/disturbance.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace xcsrr::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;
}

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t axis) {
  std::uint64_t z = seed ^ (0xd1b54a32d192ed03ULL * (axis + 1));
  Rng::splitmix64(z);
  return Rng::splitmix64(z);
}

void check_disturbance(const DisturbanceParams& p, const std::string& prefix) {
  auto range = [&](const char* name, double v, double lo, double hi, const char* unit) {
    if (std::isfinite(v) && v >= lo && v <= hi) return;
    std::ostringstream m;
    m << prefix << name << " must be in [" << lo << ", " << hi << "]" << unit << ", got " << v;
    throw std::invalid_argument(m.str());
  };
  if (p.mode != DisturbanceParams::Steps && p.mode != DisturbanceParams::Cycles)
    throw std::invalid_argument(prefix + "mode must be 0 (steps) or 1 (cycles), got " +
                                std::to_string(p.mode));
  range("max", p.max, 0.0, 1e6, " N");
  range("hold", p.hold, 1e-3, 1e12, " s");
  range("smooth", p.smooth, 0.0, 1e6, " s");
  range("f_lo", p.f_lo, 1e-3, 1e3, " Hz");
  range("f_hi", p.f_hi, std::isfinite(p.f_lo) ? p.f_lo : 1e-3, 1e3, " Hz (from f_lo)");
  range("scale", p.scale, -1e6, 1e6, "");
}

double Disturbance::exponential(double mean) {
  double u = rng_.uniform();
  return -mean * std::log1p(-u);
}

void Disturbance::reset(const DisturbanceParams& p, std::uint64_t seed) {
  check_disturbance(p, "disturbance parameter ");
  p_ = p;
  rng_.reseed(seed);
  t_ = 0.0;
  lag_ = 0.0;
  out_ = 0.0;
  omega_ = 0.0;
  start_ = 0.0;
  // Steps start with a drawn level; cycles start with a rest.
  if (p_.mode == DisturbanceParams::Steps) {
    level_ = p_.symmetric ? rng_.uniform(-p_.max, p_.max) : rng_.uniform(0.0, p_.max);
    lag_ = 0.0;
    change_ = exponential(p_.hold);
  } else {
    level_ = 0.0;
    change_ = exponential(p_.hold);
  }
}

double Disturbance::next(double dt) {
  if (!(dt > 0.0 && dt <= 1e6)) {
    std::ostringstream m;
    m << "dt must be in (0, 1e6] s, got " << dt;
    throw std::invalid_argument(m.str());
  }
  double f = 0.0;
  if (p_.mode == DisturbanceParams::Steps) {
    // Redraw the level at each change time passed; bounded, so that no state (a huge
    // time, lost precision) can make it spin.
    for (int k = 0; t_ >= change_; ++k) {
      level_ = p_.symmetric ? rng_.uniform(-p_.max, p_.max) : rng_.uniform(0.0, p_.max);
      if (k + 1 >= kMaxRedraws) {
        change_ = t_ + exponential(p_.hold);
        if (!(change_ > t_)) change_ = t_ + dt;
        break;
      }
      change_ += exponential(p_.hold);
    }
    // Exact first-order lag over dt for a constant input.
    if (p_.smooth > 0.0) {
      const double a = std::exp(-dt / p_.smooth);
      lag_ = level_ + (lag_ - level_) * a;
    } else {
      lag_ = level_;
    }
    f = lag_;
  } else {
    // Start a cycle once the rest is over; end it after one period.
    if (omega_ == 0.0 && t_ >= change_) {
      const double fr = rng_.uniform(p_.f_lo, p_.f_hi);
      omega_ = kTwoPi * fr;
      const double a = rng_.uniform(0.0, p_.max);
      level_ = (rng_.uniform() < 0.5) ? -a : a;
      start_ = t_;
    }
    if (omega_ != 0.0) {
      // Sampled at the middle of the interval.
      const double tau = t_ + 0.5 * dt - start_;
      if (tau * omega_ >= kTwoPi) {
        omega_ = 0.0;
        change_ = t_ + exponential(p_.hold);
      } else {
        f = level_ * 0.5 * (std::cos(omega_ * tau) - std::cos(2.0 * omega_ * tau));
      }
    }
  }
  t_ += dt;
  out_ = p_.scale * f;
  return out_;
}

}  // namespace xcsrr::sim
