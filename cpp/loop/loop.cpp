// SPDX-License-Identifier: MIT
#include "loop/loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "xcsrr/agent.hpp"

namespace xcsrr::loop {

using sim::check_finite;

void Trace::allocate(const Plant& p, int n) {
  if (n < 0) throw std::invalid_argument("steps must be >= 0");
  steps = n, n_obs = p.n_obs(), n_act = p.n_act(), n_joints = p.n_joints();
  const std::size_t s = static_cast<std::size_t>(n);
  obs.assign(s * n_obs, 0.0);
  action.assign(s * n_act, 0.0);
  reward.assign(s, 0.0);
  sensor_force.assign(s * 3, 0.0);
  sensor_torque.assign(s * 3, 0.0);
  disturbance.assign(s * 3, 0.0);
  q.assign(s * n_joints, 0.0);
  qd.assign(s * n_joints, 0.0);
}

void Trace::record(int k, const Plant& p, const double* o, const double* a) {
  const std::size_t i = static_cast<std::size_t>(k);
  std::copy(o, o + n_obs, obs.begin() + i * n_obs);
  for (int j = 0; j < n_act; ++j) action[i * n_act + j] = std::min(1.0, std::max(-1.0, a[j]));
  reward[i] = p.last_reward();
  std::copy(p.sensor_force(), p.sensor_force() + 3, sensor_force.begin() + i * 3);
  std::copy(p.sensor_torque(), p.sensor_torque() + 3, sensor_torque.begin() + i * 3);
  std::copy(p.disturbance(), p.disturbance() + 3, disturbance.begin() + i * 3);
  p.joint_positions(q.data() + i * n_joints);
  p.joint_velocities(qd.data() + i * n_joints);
}

void LoopOptions::check() const {
  if (episode < 1) throw std::invalid_argument("episode must be >= 1");
  if (!(smooth >= 1.0) || !std::isfinite(smooth))
    throw std::invalid_argument("smooth must be a finite number >= 1");
  check_finite(u0.data(), static_cast<int>(u0.size()), "u0");
  if (decision < 1) throw std::invalid_argument("decision must be >= 1");
  if (reward == Reward::Counterfactual && decision != 1)
    throw std::invalid_argument("counterfactual credit needs decision 1");
  if (credit && reward != Reward::Counterfactual)
    throw std::invalid_argument("a credit object needs counterfactual credit");
}

namespace {

// One run of run_agent: the checks of the plant and the agent against the options, then
// every step's decision, command, plant step and credit.
class AgentRun {
 public:
  AgentRun(Agent& agent, Plant& plant, const LoopOptions& opt)
      : agent_(agent), plant_(plant), opt_(opt), na_(plant.n_act()) {}

  Trace run(int steps) {
    opt_.check();
    check_plant();
    tr_.allocate(plant_, steps);
    tr_.n_input = agent_.n_inputs();
    tr_.input.assign(static_cast<std::size_t>(steps) * tr_.n_input, 0.0);
    tr_.command.assign(static_cast<std::size_t>(steps) * na_, 0.0);
    decided_.assign(tr_.n_input, 0.0);
    if (!opt_.u0.empty() && static_cast<int>(opt_.u0.size()) != na_)
      throw std::invalid_argument("u0 must have n_act values");
    o_.assign(plant_.n_obs(), 0.0);
    u_.assign(na_, 0.0);
    excited_.assign(na_, 0.0);
    if (!opt_.u0.empty()) u_ = opt_.u0;
    check_credit();
    // (The plant's own model was checked above, its estimate written.)
    if (modelled_ && opt_.model)
      opt_.model->begin(plant_, by_force_, u_.data(), opt_.learn, est_.data());
    a_.assign(na_, 0.0);
    try {
      for (int k = 0; k < steps; ++k) {
        if (opt_.stop && k % kStopPoll == 0 && k > 0 && opt_.stop()) throw Stopped();
        // Observe, decide every `decision` steps, lag the command, step, credit.
        plant_.observe(o_.data());
        if (k % opt_.decision == 0) decide();
        const double* act = step_plant();
        credit(k, steps);
        tr_.record(k, plant_, o_.data(), act);
        std::copy(u_.begin(), u_.end(), tr_.command.begin() + static_cast<std::size_t>(k) * na_);
        std::copy(decided_.begin(), decided_.end(),
                  tr_.input.begin() + static_cast<std::size_t>(k) * tr_.n_input);
      }
    } catch (...) {
      // A run stopped or failed: the open look-ahead rows are lost with it, so are their
      // decisions, and the agent and the credit start the next run afresh.
      if (greedy_) opt_.credit->cancel(agent_);
      throw;
    }
    return std::move(tr_);
  }

 private:
  // The plant's disturbance estimate, force drive and hindsight reward where the options
  // need them (the plant's own payoff model), and the agent's dimensions.
  void check_plant() {
    est_.assign(na_, 0.0), est_sum_.assign(na_, 0.0), step_est_.assign(na_, 0.0);
    model_ = opt_.model ? opt_.model : &own_;
    if (!opt_.model && by_estimate_ && !plant_.estimate_disturbance(est_.data()))
      throw std::invalid_argument("the " + plant_.name() + " plant has no disturbance estimate");
    applied_.assign(na_, 0.0);
    if (by_force_ && !plant_.force_drive(applied_.data(), applied_.data()))
      throw std::invalid_argument("the " + plant_.name() + " plant has no force drive");
    std::vector<double> now(na_, 0.0);
    if (!opt_.model && by_payoff_) {
      if (!(plant_.estimate_disturbance(now.data()) &&
            plant_.hindsight_reward(applied_.data(), now.data(), &rh_)))
        throw std::invalid_argument("the " + plant_.name() + " plant has no hindsight reward");
      // A plant with a force drive reads a hindsight command as a force.
      if (!by_force_ && plant_.force_drive(applied_.data(), now.data()))
        throw std::invalid_argument(
            "the " + plant_.name() +
            " plant's hindsight reward reads forces: it needs the force drive");
    }
    if (agent_.n_inputs() != (by_estimate_ ? na_ : plant_.n_obs()) || agent_.n_actions() != na_)
      throw std::invalid_argument("agent and plant dimensions differ");
  }

  // A learning counterfactual run: the agent's credit settings and the credit object's
  // state against the agent's waiting decisions.
  void check_credit() {
    if (!greedy_) return;
    if (agent_.params().gamma != 0.0 || agent_.params().credit_window > 1)
      throw std::invalid_argument(
          "counterfactual credit needs an agent with gamma = 0 and credit_window 1");
    if (!opt_.credit)
      throw std::invalid_argument(
          "counterfactual credit needs a credit object (loop.CounterfactualCredit), which "
          "carries its look-ahead from run to run");
    opt_.credit->start(agent_, tr_.n_input, na_);
  }

  void decide() {
    if (by_estimate_ && held_ > 0)
      for (int j = 0; j < na_; ++j) est_[j] = est_sum_[j] / held_;
    const double* seen = by_estimate_ ? est_.data() : o_.data();
    const double* d =
        greedy_ ? opt_.credit->decide(agent_, seen) : agent_.act(seen, opt_.explore, opt_.learn);
    std::copy(d, d + na_, a_.begin());
    std::copy(seen, seen + tr_.n_input, decided_.begin());
    racc_ = 0.0;
    held_ = 0;
    std::fill(est_sum_.begin(), est_sum_.end(), 0.0);
  }

  // The lagged command, the model's dither, the force drive and the plant's step; returns
  // the plant's action.
  const double* step_plant() {
    const double g = 1.0 / opt_.smooth;
    for (int j = 0; j < na_; ++j) u_[j] = g == 1.0 ? a_[j] : u_[j] + g * (a_[j] - u_[j]);
    cmd_ = u_.data();
    if (opt_.model && modelled_ && opt_.learn) {  // the model's identification dither, if any
      excited_ = u_;
      opt_.model->excite(excited_.data());
      cmd_ = excited_.data();
    }
    const double* act = cmd_;
    if (by_force_) {
      plant_.force_drive(cmd_, applied_.data());
      act = applied_.data();
    }
    r_ = plant_.step(act);
    ++held_;
    if (modelled_) model_->update(plant_, cmd_, r_, opt_.learn, step_est_.data());
    if (by_estimate_) {
      est_ = step_est_;
      for (int j = 0; j < na_; ++j) est_sum_[j] += est_[j];
    }
    return act;
  }

  void credit(int k, int steps) {
    if (greedy_) {
      opt_.credit->step(agent_, *model_, decided_.data(), step_est_.data());
    } else if (hindsight_ && opt_.learn) {  // the credit only: a test needs no hindsight
      model_->payoff(a_.data(), 1, step_est_.data(), &rh_);
      racc_ += rh_;
    } else {
      racc_ += r_;
    }
    if (opt_.learn && !greedy_ && ((k + 1) % opt_.decision == 0 || k + 1 == steps)) {
      ++decisions_;
      agent_.reward(racc_ / held_, decisions_ % opt_.episode == 0 || k + 1 == steps);
    }
  }

  Agent& agent_;
  Plant& plant_;
  const LoopOptions& opt_;
  const int na_;
  const bool by_estimate_ = opt_.input == LoopOptions::Input::Disturbance;
  const bool by_force_ = opt_.drive == LoopOptions::Drive::Force;
  const bool counterfactual_ = opt_.reward == LoopOptions::Reward::Counterfactual;
  const bool hindsight_ = opt_.reward == LoopOptions::Reward::Hindsight;
  // Credit through the payoff model (hindsight or counterfactual); the model: the plant's
  // own unless one is given.
  const bool by_payoff_ = hindsight_ || counterfactual_;
  const bool modelled_ = by_estimate_ || by_payoff_;
  const bool greedy_ = counterfactual_ && opt_.learn;  // the plant gets the greedy map
  PlantModel own_{&plant_};
  PayoffModel* model_ = nullptr;
  Trace tr_;
  std::vector<double> est_, est_sum_, step_est_, applied_, decided_, o_, u_, excited_, a_;
  const double* cmd_ = nullptr;
  double rh_ = 0.0, r_ = 0.0, racc_ = 0.0;
  int held_ = 0, decisions_ = 0;
};

}  // namespace

Trace run_agent(Agent& agent, Plant& plant, int steps, const LoopOptions& options) {
  return AgentRun(agent, plant, options).run(steps);
}

Trace run_actions(Plant& plant, const double* actions, int steps) {
  Trace tr;
  tr.allocate(plant, steps);
  check_finite(actions, steps * plant.n_act(), "actions");
  std::vector<double> o(plant.n_obs());
  for (int k = 0; k < steps; ++k) {
    const double* a = actions + static_cast<std::size_t>(k) * plant.n_act();
    plant.observe(o.data());
    plant.step(a);
    tr.record(k, plant, o.data(), a);
  }
  return tr;
}

int n_features(const Plant& p) { return 3 + 3 + 2 * p.n_joints() + p.n_act() + 3 + 1; }

std::vector<std::string> feature_names(const Plant& p) {
  std::vector<std::string> n = {"force_x",  "force_y",  "force_z",
                                "torque_x", "torque_y", "torque_z"};
  for (int j = 0; j < p.n_joints(); ++j) n.push_back("q" + std::to_string(j));
  for (int j = 0; j < p.n_joints(); ++j) n.push_back("qd" + std::to_string(j));
  for (int j = 0; j < p.n_act(); ++j) n.push_back("u" + std::to_string(j));
  n.insert(n.end(), {"disturbance_x", "disturbance_y", "disturbance_z", "one"});
  return n;
}

void features(const Plant& p, const double* prev, double* z) {
  int i = 0;
  for (int j = 0; j < 3; ++j) z[i++] = p.sensor_force()[j];
  for (int j = 0; j < 3; ++j) z[i++] = p.sensor_torque()[j];
  p.joint_positions(z + i);
  i += p.n_joints();
  p.joint_velocities(z + i);
  i += p.n_joints();
  for (int j = 0; j < p.n_act(); ++j) z[i++] = prev[j];
  for (int j = 0; j < 3; ++j) z[i++] = p.disturbance()[j];
  z[i] = 1.0;
}

Trace run_linear(Plant& plant, const double* K, int steps, const std::function<bool()>& stop) {
  const int nz = n_features(plant), na = plant.n_act();
  check_finite(K, nz * na, "gain");
  Trace tr;
  tr.allocate(plant, steps);
  std::vector<double> o(plant.n_obs()), z(nz), u(na, 0.0);
  for (int k = 0; k < steps; ++k) {
    if (stop && k % kStopPoll == 0 && k > 0 && stop()) throw Stopped();
    // u = clip(-K z) on the features after the previous step.
    features(plant, u.data(), z.data());
    for (int a = 0; a < na; ++a) {
      double s = 0.0;
      for (int j = 0; j < nz; ++j) s -= K[a * nz + j] * z[j];
      u[a] = std::min(1.0, std::max(-1.0, s));
    }
    plant.observe(o.data());
    plant.step(u.data());
    tr.record(k, plant, o.data(), u.data());
  }
  return tr;
}

}  // namespace xcsrr::loop
