// SPDX-License-Identifier: MIT
#pragma once
#include <string>
#include <vector>

#include "loop/payoff.hpp"

namespace xcsrr {
class Agent;
}

namespace xcsrr::loop {

// The counterfactual credit's state between steps and between runs: its look-ahead, the
// rows of the steps whose look-ahead is still open, and the count of steps to the next
// learning one. One object goes with one agent from run to run: the decisions of the open
// rows that wait for credit are the agent's rules (Agent::counterfactual_act), so the two
// are saved and resumed as one thing (save, resume).
//
// Every stride-th step is a learning decision. A step's row (the agent's input, the
// disturbance estimate after the step) joins the open rows; once `horizon() =
// ceil(3 ahead)` rows are open the oldest completes: when its step learned, its
// decision is credited against the estimates of the horizon's steps from it on,
// averaged with the weights (1 - 1/ahead)^i (normalised): the impulse response of a lag
// of `ahead` steps, so that the credit weighs how long a disturbance lasts against how
// long the command takes.
class CounterfactualCredit {
 public:
  // ahead in [1, 1e4] (steps), stride in [1, 1000]; std::invalid_argument otherwise.
  explicit CounterfactualCredit(double ahead = 1.0, int stride = 1);

  double ahead() const { return ahead_; }
  int stride() const { return stride_; }
  int horizon() const { return static_cast<int>(weights_.size()); }
  const std::vector<double>& weights() const { return weights_; }
  int phase() const { return phase_; }
  // Open rows, their width (n_input + n_act; 0 before the first row) and the rows oldest
  // first (open() x width(), row-major).
  int open() const { return open_; }
  int width() const { return width_; }
  std::vector<double> rows() const;
  // Replaces the open rows (oldest first; fewer than horizon(), finite) and the phase (in
  // [0, stride)); std::invalid_argument otherwise, the state unchanged.
  void restore(const std::vector<double>& rows, int width, int phase);
  // Drops the open rows and restarts the count (a run cut short).
  void clear();
  // The open rows whose step learned: the decisions the agent must hold.
  int waiting() const;
  // Whether the next step is a learning decision.
  bool learns_next() const { return phase_ == 0; }

  // A step's row joins the open rows and the count advances. Returns true when the
  // oldest row, its look-ahead complete, waits for credit: mean() then holds the
  // weighted mean of its horizon's estimates (n_act values). Throws
  // std::invalid_argument for a width other than the open rows'.
  bool push(const double* input, int n_input, const double* estimate, int n_act);
  const double* mean() const { return mean_.data(); }

  // The loop's use. start: before a learning run, the row width and a check that the
  // agent holds one decision per waiting row. decide: the step's decision for input x (a
  // learning one on every stride-th step, the greedy map's test act otherwise); returns
  // the action. step: the step's row joins, and the oldest waiting one is credited
  // through the model (its clusters refreshed, their actions' and probes' payoffs against
  // mean()). cancel: the open rows and the agent's waiting decisions dropped.
  void start(const Agent& agent, int n_input, int n_act) const;
  const double* decide(Agent& agent, const double* x);
  void step(Agent& agent, PayoffModel& model, const double* input, const double* estimate);
  void cancel(Agent& agent);

  // The credit and its agent (the agent's waiting decisions with it) as one saved image:
  // the credit's look-ahead, open rows and phase, then Agent::serialize(). start()'s
  // check first (std::invalid_argument when the two are not in step).
  std::string save(const Agent& agent) const;
  // The credit of a saved image; the agent's bytes go to agent_bytes (Agent::deserialize
  // reads them). std::invalid_argument for bytes that are not such an image or are damaged.
  static CounterfactualCredit resume(const std::string& bytes, std::string& agent_bytes);

 private:
  double ahead_;
  int stride_;
  std::vector<double> weights_;
  // A ring of horizon() rows of width_ values: open_ of them from head_.
  std::vector<double> ring_;
  int width_ = 0, head_ = 0, open_ = 0, phase_ = 0;
  std::vector<double> mean_, plain_, probe_;
  bool waits(int i) const;
};

}  // namespace xcsrr::loop
