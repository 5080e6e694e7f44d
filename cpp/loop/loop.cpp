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
  hip_force.assign(s * 3, 0.0);
  hip_torque.assign(s * 3, 0.0);
  disturbance.assign(s * 3, 0.0);
  q.assign(s * n_joints, 0.0);
  qd.assign(s * n_joints, 0.0);
}

void Trace::record(int k, const Plant& p, const double* o, const double* a) {
  const std::size_t i = static_cast<std::size_t>(k);
  std::copy(o, o + n_obs, obs.begin() + i * n_obs);
  for (int j = 0; j < n_act; ++j) action[i * n_act + j] = std::min(1.0, std::max(-1.0, a[j]));
  reward[i] = p.last_reward();
  std::copy(p.hip_force(), p.hip_force() + 3, hip_force.begin() + i * 3);
  std::copy(p.hip_torque(), p.hip_torque() + 3, hip_torque.begin() + i * 3);
  std::copy(p.disturbance(), p.disturbance() + 3, disturbance.begin() + i * 3);
  p.joint_positions(q.data() + i * n_joints);
  p.joint_velocities(qd.data() + i * n_joints);
}

Trace run_agent(Agent& agent, Plant& plant, int steps, const LoopOptions& opt) {
  const bool by_estimate = opt.input == LoopOptions::Input::Disturbance;
  const int na = plant.n_act();
  std::vector<double> est(na, 0.0), est_sum(na, 0.0), step_est(na, 0.0);
  const bool by_force = opt.drive == LoopOptions::Drive::Force;
  const bool counterfactual = opt.reward == LoopOptions::Reward::Counterfactual;
  const bool hindsight = opt.reward == LoopOptions::Reward::Hindsight || counterfactual;
  // The payoff model: the plant's own unless one is given.
  const bool modelled = by_estimate || hindsight;
  PlantModel own(&plant);
  PayoffModel* model = opt.model ? opt.model : &own;
  if (!opt.model && by_estimate && !plant.estimate_disturbance(est.data()))
    throw std::invalid_argument("the " + plant.name() + " plant has no disturbance estimate");
  std::vector<double> applied(na, 0.0);
  if (by_force && !plant.force_drive(applied.data(), applied.data()))
    throw std::invalid_argument("the " + plant.name() + " plant has no force drive");
  std::vector<double> now(na, 0.0);
  double rh = 0.0;
  if (!opt.model && hindsight) {
    if (!(plant.estimate_disturbance(now.data()) &&
          plant.hindsight_reward(applied.data(), now.data(), &rh)))
      throw std::invalid_argument("the " + plant.name() + " plant has no hindsight reward");
    // A plant with a force drive reads a hindsight command as a force.
    if (!by_force && plant.force_drive(applied.data(), now.data()))
      throw std::invalid_argument(
          "the " + plant.name() +
          " plant's hindsight reward reads forces: it needs the force drive");
  }
  if (agent.n_inputs() != (by_estimate ? na : plant.n_obs()) || agent.n_actions() != na)
    throw std::invalid_argument("agent and plant dimensions differ");
  if (opt.episode < 1) throw std::invalid_argument("episode must be >= 1");
  Trace tr;
  tr.allocate(plant, steps);
  tr.n_input = agent.n_inputs();
  tr.input.assign(static_cast<std::size_t>(steps) * tr.n_input, 0.0);
  tr.command.assign(static_cast<std::size_t>(steps) * na, 0.0);
  std::vector<double> decided(tr.n_input, 0.0);
  if (!(opt.smooth >= 1.0) || !std::isfinite(opt.smooth))
    throw std::invalid_argument("smooth must be a finite number >= 1");
  if (!opt.u0.empty() && static_cast<int>(opt.u0.size()) != na)
    throw std::invalid_argument("u0 must have n_act values");
  std::vector<double> o(plant.n_obs()), u(na, 0.0), excited(na, 0.0);
  if (!opt.u0.empty()) {
    check_finite(opt.u0.data(), na, "u0");
    u = opt.u0;
  }
  // (The plant's own model was checked above, its estimate written.)
  if (modelled && opt.model) opt.model->begin(plant, by_force, u.data(), opt.learn, est.data());
  if (opt.decision < 1) throw std::invalid_argument("decision must be >= 1");
  // Counterfactual credit: the look-ahead weights and the ring of open steps.
  const int ni = tr.n_input, row = ni + na;
  int H = 1, head = 0, open = 0, phase = opt.phase;
  std::vector<double> w, ring, dbar(na, 0.0), plain, probe;
  if (counterfactual) {
    if (opt.decision != 1) throw std::invalid_argument("counterfactual credit needs decision 1");
    if (opt.learn && (agent.params().gamma != 0.0 || agent.params().credit_window > 1))
      throw std::invalid_argument(
          "counterfactual credit needs an agent with gamma = 0 and credit_window 1");
    if (opt.stride < 1 || opt.stride > 1000 || opt.phase < 0 || opt.phase >= opt.stride)
      throw std::invalid_argument("stride must be in [1, 1000] and phase in [0, stride)");
    if (!(opt.ahead >= 1.0 && opt.ahead <= 1e4))
      throw std::invalid_argument("ahead must be a number in [1, 1e4] (steps)");
    H = static_cast<int>(std::ceil(3.0 * opt.ahead - 1e-9));
    w.resize(H);
    double sum = 0.0;
    for (int i = 0; i < H; ++i) sum += (w[i] = std::pow(1.0 - 1.0 / opt.ahead, i));
    for (double& v : w) v /= sum;
    ring.assign(static_cast<std::size_t>(H) * row, 0.0);
    if (opt.pending.size() % row != 0 || static_cast<int>(opt.pending.size() / row) >= H)
      throw std::invalid_argument(
          "pending must hold fewer than ceil(3 ahead) rows of n_input + "
          "n_act values");
    check_finite(opt.pending.data(), static_cast<int>(opt.pending.size()), "pending");
    open = static_cast<int>(opt.pending.size() / row);
    std::copy(opt.pending.begin(), opt.pending.end(), ring.begin());
  } else if (!opt.pending.empty()) {
    throw std::invalid_argument("pending needs counterfactual credit");
  }
  // Row i of the open ones (oldest first) waits for credit when its step learned: the
  // stride's count at its push was 0.
  auto waits = [&](int i) {
    return ((phase - open + i) % opt.stride + opt.stride) % opt.stride == 0;
  };
  if (counterfactual && opt.learn) {
    int n = 0;
    for (int i = 0; i < open; ++i) n += waits(i);
    if (n != agent.hindsight_pending())
      throw std::invalid_argument(
          "pending rows and the agent's decisions awaiting credit differ (" + std::to_string(n) +
          " against " + std::to_string(agent.hindsight_pending()) + ")");
  }
  const bool greedy = counterfactual && opt.learn;  // the plant gets the greedy map
  const double g = 1.0 / opt.smooth;
  const double* seen = by_estimate ? est.data() : o.data();
  std::vector<double> a(na, 0.0);
  double racc = 0.0;
  int held = 0, decisions = 0;
  for (int k = 0; k < steps; ++k) {
    if (opt.stop && k % kStopPoll == 0 && k > 0 && opt.stop()) {
      // The open look-ahead rows are lost with the run: so are their decisions, and the
      // agent can start the next run afresh (no pending rows).
      if (counterfactual && opt.learn) agent.hindsight_cancel();
      throw Stopped();
    }
    // Observe, decide every `decision` steps, lag the command, step, credit.
    plant.observe(o.data());
    if (k % opt.decision == 0) {
      if (by_estimate && held > 0)
        for (int j = 0; j < na; ++j) est[j] = est_sum[j] / held;
      const double* d;
      if (greedy && phase == 0) {  // a learning step: its clusters wait for their credit
        const int before = agent.hindsight_pending();
        agent.hindsight_act(seen, H, false);  // its actions: refreshed at its credit
        if (agent.hindsight_pending() != before + 1)
          throw std::logic_error("a learning decision left no clusters to credit");
        d = agent.applied();
      } else {
        d = greedy ? agent.act(seen, false, false) : agent.act(seen, opt.explore, opt.learn);
      }
      std::copy(d, d + na, a.begin());
      std::copy(seen, seen + tr.n_input, decided.begin());
      racc = 0.0;
      held = 0;
      std::fill(est_sum.begin(), est_sum.end(), 0.0);
    }
    for (int j = 0; j < na; ++j) u[j] = g == 1.0 ? a[j] : u[j] + g * (a[j] - u[j]);
    const double* cmd = u.data();
    if (opt.model && modelled && opt.learn) {  // the model's identification dither, if any
      excited = u;
      opt.model->excite(excited.data());
      cmd = excited.data();
    }
    const double* act = cmd;
    if (by_force) {
      plant.force_drive(cmd, applied.data());
      act = applied.data();
    }
    const double r = plant.step(act);
    ++held;
    if (modelled) model->update(plant, cmd, r, opt.learn, step_est.data());
    if (by_estimate) {
      est = step_est;
      for (int j = 0; j < na; ++j) est_sum[j] += est[j];
    }
    if (greedy) {
      // The step joins the ring; the oldest open step, its look-ahead complete, learns if
      // it waits for credit (every stride-th step).
      double* r = ring.data() + static_cast<std::size_t>((head + open) % H) * row;
      std::copy(decided.begin(), decided.end(), r);
      std::copy(step_est.begin(), step_est.end(), r + ni);
      ++open;
      phase = (phase + 1) % opt.stride;
      if (open == H) {
        if (waits(0)) {
          // The weighted mean over the ring from head on, oldest first (two runs, no modulo).
          std::fill(dbar.begin(), dbar.end(), 0.0);
          const double* e = ring.data() + static_cast<std::size_t>(head) * row + ni;
          for (int i = 0; i < H; ++i, e += row) {
            if (i == H - head) e = ring.data() + ni;
            for (int j = 0; j < na; ++j) dbar[j] += w[i] * e[j];
          }
          const int K = agent.refresh_hindsight();  // its clusters as they are now
          const double *ca = agent.pending_actions(0), *cp = agent.pending_probes(0);
          plain.resize(K);
          probe.resize(K);
          model->payoff(ca, K, dbar.data(), plain.data());
          model->payoff(cp, K, dbar.data(), probe.data());
          agent.reward_hindsight(plain.data(), probe.data());
        }
        head = (head + 1) % H;
        --open;
      }
    } else if (hindsight && opt.learn) {  // the credit only: a test needs no hindsight
      model->payoff(a.data(), 1, step_est.data(), &rh);
      racc += rh;
    } else {
      racc += r;
    }
    if (opt.learn && !greedy && ((k + 1) % opt.decision == 0 || k + 1 == steps)) {
      ++decisions;
      agent.reward(racc / held, decisions % opt.episode == 0 || k + 1 == steps);
    }
    tr.record(k, plant, o.data(), act);
    std::copy(u.begin(), u.end(), tr.command.begin() + static_cast<std::size_t>(k) * na);
    std::copy(decided.begin(), decided.end(),
              tr.input.begin() + static_cast<std::size_t>(k) * tr.n_input);
  }
  if (greedy) {
    tr.phase = phase;
    tr.n_pending = open;
    tr.pending.resize(static_cast<std::size_t>(open) * row);
    for (int i = 0; i < open; ++i)
      std::copy_n(ring.begin() + static_cast<std::size_t>((head + i) % H) * row, row,
                  tr.pending.begin() + static_cast<std::size_t>(i) * row);
  }
  return tr;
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
  for (int j = 0; j < 3; ++j) z[i++] = p.hip_force()[j];
  for (int j = 0; j < 3; ++j) z[i++] = p.hip_torque()[j];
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
