// SPDX-License-Identifier: MIT
#pragma once
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "common/rng.hpp"
#include "sim/plant.hpp"

// The payoff model behind the loop's estimate input and its hindsight and
// counterfactual credit: what the agent sees of the disturbance, and what a command would
// have earned against it.
namespace xcsrr::loop {

using sim::Plant;

// One interface any plant can fill. The loop calls begin() once before its first step,
// update() after every plant step, and payoff() for the commands to credit.
//  - estimate: n_act values the agent sees (Input::Disturbance) and the look-ahead averages;
//  - payoff(command, estimate): what the command would have earned against it.
class PayoffModel {
 public:
  virtual ~PayoffModel() = default;
  // Checks that the model serves this plant (throws std::invalid_argument naming what is
  // missing) and writes the estimate at the plant's current state, before any step.
  // force_drive: whether the loop's commands are forces through the plant's driver.
  // command: the loop's lagged command at the start (n_act values); learn: whether the
  // run learns (a model may keep a test run's step history apart from training's).
  virtual void begin(const Plant& plant, bool force_drive, const double* command, bool learn,
                     double* estimate) = 0;
  // After a plant step under `command` (the loop's lagged command, n_act values: the
  // forces with the force drive) that returned `reward`: the estimate of the step. With
  // learn the model may learn from the step (the identified model does); without, its
  // state stays as it was.
  virtual void update(const Plant& plant, const double* command, double reward, bool learn,
                      double* estimate) = 0;
  // payoffs[c] for the commands c < K (K x n_act, row-major) against `estimate`.
  virtual void payoff(const double* commands, int K, const double* estimate, double* payoffs) = 0;
  // In learning runs, before each step: the model may perturb the command the plant gets
  // (an identification dither; the loop's lagged command itself stays as it was). The
  // perturbed command is the one update() then receives. Default: none.
  virtual void excite(double* command) { (void)command; }
};

// The plant's own model: Plant::estimate_disturbance and Plant::hindsight_reward (the
// loop's behaviour before the interface, bit for bit).
class PlantModel final : public PayoffModel {
 public:
  // plant: the plant payoff() reads until begin() names one.
  explicit PlantModel(const Plant* plant = nullptr)
      : plant_(plant), na_(plant ? plant->n_act() : 0) {}
  void begin(const Plant& plant, bool force_drive, const double* command, bool learn,
             double* estimate) override;
  void update(const Plant& plant, const double* command, double reward, bool learn,
              double* estimate) override;
  void payoff(const double* commands, int K, const double* estimate, double* payoffs) override;

 private:
  const Plant* plant_ = nullptr;
  int na_ = 0;
};

// The identified model's options (IdentifiedModel below).
struct IdentifiedOptions {
  int load = 0;               // observation channel of the load
  int actuation = 2;          // observation channel of the driven joint's position
  std::vector<int> others;    // observation channels regressed beside the actuation
  bool acceleration = false;  // the command sets the actuation's acceleration, not its position
  int bins = 256;             // of the reward map over the load's bounds
  double forgetting = 1.0;    // of the least-squares fits, per step, in (0, 1]
  double limit = 1.5;         // of the estimate, in command units
  int warmup = 50;            // identified steps before the estimate leaves 0
  double prior = 1e3;         // initial covariance (identity times it)
  // Identification dither: +-dither (command units, random signs) on the plant's command in
  // learning runs, the instrument of the load's fit in place of the acceleration (its fit
  // then unbiased in closed loop without another channel that carries the disturbance);
  // 0: none, ordinary least squares.
  double dither = 0.0;
  std::uint64_t seed = 0;  // of the dither's signs
  // The control step (s) the position differences are divided by; NaN: the plant's.
  double dt = std::numeric_limits<double>::quiet_NaN();
  // The load's range for the reward map; NaN: the plant's observation bounds of the load.
  double low = std::numeric_limits<double>::quiet_NaN();
  double high = std::numeric_limits<double>::quiet_NaN();
};

// A payoff model identified online from the measured data alone (no plant parameter) for
// one driven axis, from the observation, the loop's command u and the measured reward:
// the load y (an observation channel: the torso's tipping moment, the rig's sensor
// force), the driven joint's observed position a (another channel), its rate a' (its
// change over the step over dt) and acceleration a'' (the rate's change over dt).
//  1. Recursive least squares of y = theta_a a + theta_acc a'' + theta_o . o + c, o the
//     `others` channels (the torso's hip force, which carries the disturbance and keeps
//     the fit unbiased in closed loop), and of each other channel's change on the
//     acceleration's, dO = phi dA'' (the step's change leaves a slow disturbance out): the
//     load's total response to the acceleration, G = theta_acc + theta_o . phi.
//  2. The command's response: the joint's position a = kappa u + a0 (a position servo,
//     the torso), or with `acceleration` its acceleration a'' = kappa u + k_a a + k_v a' + c
//     at the step's start (a force drive, the rig).
//  3. The counterfactual load of a command u: position: y(u) = y - G a'' - theta_a a +
//     theta_a (kappa u + a0) (the joint at rest at u); acceleration: y(u) = y - G a'' +
//     G kappa u (the joint accelerated by u alone). Linear in u: y(u) = gain (u - u*); the
//     estimate is u*, the command that zeroes it, clipped to [-limit, limit] (0 until
//     `warmup` steps are identified).
//  4. The reward as a function of the load, g(y), from the measured (load, reward)
//     pairs: `bins` bins over the load channel's bounds, each a knot at its samples' mean
//     load and mean reward, linear between knots (constant beyond the outer ones).
//  5. payoff(u, u*) = g(gain (u - u*)).
// The observation-level methods (begin_obs, update_obs) serve any plant, a Python one
// too; the Plant methods observe the plant and call them.
class IdentifiedModel final : public PayoffModel {
 public:
  using Options = IdentifiedOptions;
  explicit IdentifiedModel(const Options& o);

  void begin(const Plant& plant, bool force_drive, const double* command, bool learn,
             double* estimate) override;
  void update(const Plant& plant, const double* command, double reward, bool learn,
              double* estimate) override;
  void payoff(const double* commands, int K, const double* estimate, double* payoffs) override;
  void excite(double* command) override;

  // The same from the observation (n_obs values; the load channel's bounds lo, hi fix
  // the reward map's range and dt the step at the first begin). Learning and test runs
  // keep their step histories (the last observation and positions) apart, so a test
  // between training runs changes nothing of the training; a begin whose actuation
  // differs from its history's last step (a plant reset) restarts the history at rest
  // there.
  void begin_obs(int n_obs, double lo, double hi, double dt, const double* obs,
                 const double* command, bool learn, double* estimate);
  void update_obs(const double* obs, const double* command, double reward, bool learn,
                  double* estimate);

  const Options& options() const { return o_; }
  // The load's fit (theta_a, theta_acc, theta_o..., c), the others' acceleration
  // responses phi, the command's fit (kappa, then a0 or k_a, k_v, c), the steps identified.
  const std::vector<double>& theta() const { return th_; }
  const std::vector<double>& phi() const { return phi_o_; }
  const std::vector<double>& command_fit() const { return k_; }
  std::int64_t samples() const { return n_; }
  int n_obs() const { return n_obs_; }
  // The load's total response to the acceleration (G), and the load per unit command.
  double acceleration_response() const;
  double gain() const;
  // The learnt reward of a load, g(y) (0 before any sample).
  double reward_of(double load) const;
  // Every state value, for saving and comparing (the options and the test runs' step
  // history not included).
  std::vector<double> state() const;

 private:
  // One step of recursive least squares of y on x (n values) with forgetting; with the
  // instruments z (n values), of instrumental-variable least squares.
  void rls(std::vector<double>& th, std::vector<double>& P, const double* x, double y);
  void rls_iv(std::vector<double>& th, std::vector<double>& P, const double* x, const double* z,
              double y);
  double cancel(double command) const;
  Options o_;
  int n_obs_ = -1;
  double lo_ = 0.0, hi_ = 0.0, dt_ = 1.0;
  std::vector<double> th_, P_, k_, Pk_, phi_o_, Pphi_, x_, tmp_, obs_, prev_obs_;
  double a_ = 0.0, a1_ = 0.0, a2_ = 0.0, acc_prev_ = 0.0;  // positions now, 1 and 2 steps back
  // The other kind of run's step history (test when learning, training when testing).
  struct History {
    std::vector<double> obs, prev_obs;
    double a = 0.0, a1 = 0.0, a2 = 0.0, acc_prev = 0.0;
    bool fresh = true;
  };
  History other_;
  bool learning_ = true, fresh_ = true;  // the current history's kind; never begun
  std::int64_t n_ = 0;
  Rng rng_;
  double dither_now_ = 0.0;  // the dither of the step under way
  std::int64_t dithers_ = 0;
  std::vector<double> z_, xP_;
  // Reward map: per bin, sample count, load sum and reward sum; the filled bins ascending.
  std::vector<double> cnt_, ysum_, rsum_;
  std::vector<int> filled_;
};

}  // namespace xcsrr::loop
