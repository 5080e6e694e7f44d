// SPDX-License-Identifier: MIT
#pragma once
#include <cstdint>
#include <string>

#include "common/rng.hpp"

namespace xcsrr::sim {

// The law of one scalar disturbance force (N).
// Steps: piecewise-constant levels drawn uniformly in [0, max] (in [-max, max] when
//   symmetric), held for exponentially distributed times of mean `hold` seconds, then
//   passed through a first-order lag of time constant `smooth` seconds (0: none).
// Cycles: zero-impulse, zero-displacement force cycles
//   F(t) = s A (cos wt - cos 2wt) / 2 over one period 1/f, with A uniform in [0, max],
//   f uniform in [f_lo, f_hi] Hz and a random sign s, separated by rests (F = 0) of
//   exponential length with mean `hold` seconds; a mass m cancels one exactly by moving
//   at most A / (m w^2) from where it started and ending at rest there.
// Ranges (check_disturbance): mode 0 or 1; max in [0, 1e6] N; hold in [1e-3, 1e12] s;
// smooth in [0, 1e6] s; f_lo in [1e-3, 1e3] Hz; f_hi in [f_lo, 1e3] Hz; scale in
// [-1e6, 1e6]. All must be finite.
struct DisturbanceParams {
  enum Mode { Steps = 0, Cycles = 1 };
  int mode = Steps;
  double max = 10.0;     // N
  double hold = 1.0;     // s
  double smooth = 0.05;  // s
  bool symmetric = false;
  double f_lo = 1.5;   // Hz (cycles)
  double f_hi = 3.0;   // Hz (cycles)
  double scale = 1.0;  // multiplies the output (0 disables the disturbance)
};

// Throws std::invalid_argument naming the first field of p outside its range (the name
// is prefixed by `prefix`, e.g. "disturbance.").
void check_disturbance(const DisturbanceParams& p, const std::string& prefix = "");

// One seeded disturbance stream, advanced in steps of dt.
class Disturbance {
 public:
  Disturbance() = default;
  Disturbance(const DisturbanceParams& p, std::uint64_t seed) { reset(p, seed); }
  // Throws std::invalid_argument (check_disturbance) for parameters out of range.
  void reset(const DisturbanceParams& p, std::uint64_t seed);
  // Value over the next interval of length dt, then advances the time by dt. Throws
  // std::invalid_argument unless dt is finite and in (0, 1e6] s. Runs in bounded time:
  // at most kMaxRedraws level changes per call, after which the next change is drawn
  // from the current time.
  double next(double dt);
  static constexpr int kMaxRedraws = 1 << 16;
  double value() const { return out_; }

 private:
  double exponential(double mean);
  DisturbanceParams p_;
  Rng rng_;
  double t_ = 0.0;
  double change_ = 0.0;  // time of the next level change or cycle start
  double level_ = 0.0;   // steps: held level; cycles: signed amplitude
  double omega_ = 0.0;   // cycles: angular frequency of the running cycle (0: resting)
  double start_ = 0.0;   // cycles: start time of the running cycle
  double lag_ = 0.0;
  double out_ = 0.0;
};

// Seed of one disturbance stream for a plant seed and axis, decorrelated by splitmix64.
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t axis);

}  // namespace xcsrr::sim
