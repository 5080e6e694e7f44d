// SPDX-License-Identifier: MIT
#include "loop/credit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "xcsrr/agent.hpp"

namespace xcsrr::loop {

CounterfactualCredit::CounterfactualCredit(double ahead, int stride)
    : ahead_(ahead), stride_(stride) {
  if (!(ahead >= 1.0 && ahead <= 1e4))
    throw std::invalid_argument("ahead must be a number in [1, 1e4] (steps)");
  if (stride < 1 || stride > 1000) throw std::invalid_argument("stride must be in [1, 1000]");
  const int H = static_cast<int>(std::ceil(3.0 * ahead - 1e-9));
  weights_.resize(H);
  double sum = 0.0;
  for (int i = 0; i < H; ++i) sum += (weights_[i] = std::pow(1.0 - 1.0 / ahead, i));
  for (double& v : weights_) v /= sum;
}

std::vector<double> CounterfactualCredit::rows() const {
  std::vector<double> out(static_cast<std::size_t>(open_) * width_);
  const int H = horizon();
  for (int i = 0; i < open_; ++i)
    std::copy_n(ring_.begin() + static_cast<std::size_t>((head_ + i) % H) * width_, width_,
                out.begin() + static_cast<std::size_t>(i) * width_);
  return out;
}

void CounterfactualCredit::restore(const std::vector<double>& rows, int width, int phase) {
  if (phase < 0 || phase >= stride_) throw std::invalid_argument("phase must be in [0, stride)");
  if (width < 0 || (width == 0 && !rows.empty()) || (width > 0 && rows.size() % width != 0) ||
      (width > 0 && static_cast<int>(rows.size() / width) >= horizon()))
    throw std::invalid_argument(
        "the open rows must be fewer than ceil(3 ahead) rows of n_input + n_act values");
  for (double v : rows)
    if (!std::isfinite(v)) throw std::invalid_argument("the open rows must be finite");
  width_ = width;
  ring_.assign(static_cast<std::size_t>(horizon()) * width_, 0.0);
  std::copy(rows.begin(), rows.end(), ring_.begin());
  head_ = 0;
  open_ = width_ > 0 ? static_cast<int>(rows.size() / width_) : 0;
  phase_ = phase;
}

void CounterfactualCredit::clear() { head_ = open_ = phase_ = 0; }

// Row i of the open ones (oldest first) waits for credit when its step learned: the
// count at its push was 0.
bool CounterfactualCredit::waits(int i) const {
  return ((phase_ - open_ + i) % stride_ + stride_) % stride_ == 0;
}

int CounterfactualCredit::waiting() const {
  int n = 0;
  for (int i = 0; i < open_; ++i) n += waits(i);
  return n;
}

bool CounterfactualCredit::push(const double* input, int n_input, const double* estimate,
                                int n_act) {
  const int row = n_input + n_act, H = horizon();
  if (open_ > 0 && row != width_)
    throw std::invalid_argument("the open rows have " + std::to_string(width_) +
                                " values, not n_input + n_act = " + std::to_string(row));
  if (row != width_ || ring_.empty()) {
    width_ = row;
    ring_.assign(static_cast<std::size_t>(H) * row, 0.0);
    head_ = 0;
  }
  double* r = ring_.data() + static_cast<std::size_t>((head_ + open_) % H) * row;
  std::copy(input, input + n_input, r);
  std::copy(estimate, estimate + n_act, r + n_input);
  ++open_;
  phase_ = (phase_ + 1) % stride_;
  if (open_ < H) return false;
  const bool credit = waits(0);
  if (credit) {
    // The weighted mean over the ring from head on, oldest first (two runs, no modulo).
    mean_.assign(n_act, 0.0);
    const double* e = ring_.data() + static_cast<std::size_t>(head_) * row + n_input;
    for (int i = 0; i < H; ++i, e += row) {
      if (i == H - head_) e = ring_.data() + n_input;
      for (int j = 0; j < n_act; ++j) mean_[j] += weights_[i] * e[j];
    }
  }
  head_ = (head_ + 1) % H;
  --open_;
  return credit;
}

void CounterfactualCredit::start(const Agent& agent, int n_input, int n_act) const {
  if (open_ > 0 && width_ != n_input + n_act)
    throw std::invalid_argument(
        "the credit's open rows have " + std::to_string(width_) +
        " values, not the run's n_input + n_act = " + std::to_string(n_input + n_act));
  const int n = waiting();
  if (n != agent.counterfactual_waiting())
    throw std::invalid_argument(
        "the credit's open rows and the agent's decisions awaiting credit differ (" +
        std::to_string(n) + " against " + std::to_string(agent.counterfactual_waiting()) +
        "): one credit object goes with one agent");
}

const double* CounterfactualCredit::decide(Agent& agent, const double* x) {
  if (!learns_next()) return agent.act(x, false, false);
  const int before = agent.counterfactual_waiting();
  agent.counterfactual_act(x, horizon(), false);  // its actions: refreshed at its credit
  if (agent.counterfactual_waiting() != before + 1)
    throw std::logic_error("a learning decision left no clusters to credit");
  return agent.applied();
}

void CounterfactualCredit::step(Agent& agent, PayoffModel& model, const double* input,
                                const double* estimate) {
  if (!push(input, agent.n_inputs(), estimate, agent.n_actions())) return;
  const int K = agent.refresh_counterfactual();  // its clusters as they are now
  const double *ca = agent.waiting_actions(0), *cp = agent.waiting_probes(0);
  plain_.resize(K);
  probe_.resize(K);
  model.payoff(ca, K, mean_.data(), plain_.data());
  model.payoff(cp, K, mean_.data(), probe_.data());
  agent.reward_counterfactual(plain_.data(), probe_.data());
}

void CounterfactualCredit::cancel(Agent& agent) {
  agent.counterfactual_cancel();
  clear();
}

namespace {

constexpr char kCreditMagic[8] = {'X', 'C', 'S', 'R', 'R', 'C', 'F', '1'};

template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

// Reads the saved image front to back; a short image is damaged.
struct CreditReader {
  const std::string& s;
  std::size_t at = 0;
  template <class T>
  T get() {
    if (s.size() - at < sizeof(T)) damaged();
    T v;
    std::memcpy(&v, s.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  [[noreturn]] static void damaged() {
    throw std::invalid_argument("a damaged saved counterfactual credit (too short)");
  }
};

}  // namespace

std::string CounterfactualCredit::save(const Agent& agent) const {
  start(agent, agent.n_inputs(), agent.n_actions());
  std::string out(kCreditMagic, sizeof(kCreditMagic));
  put(out, ahead_);
  put<std::int32_t>(out, stride_);
  put<std::int32_t>(out, phase_);
  put<std::int32_t>(out, width_);
  put<std::int32_t>(out, open_);
  for (double v : rows()) put(out, v);
  const std::string a = agent.serialize();
  put<std::uint64_t>(out, a.size());
  return out + a;
}

CounterfactualCredit CounterfactualCredit::resume(const std::string& bytes,
                                                  std::string& agent_bytes) {
  if (bytes.size() < sizeof(kCreditMagic) ||
      std::memcmp(bytes.data(), kCreditMagic, sizeof(kCreditMagic)) != 0)
    throw std::invalid_argument("not a saved counterfactual credit (bad magic)");
  CreditReader r{bytes, sizeof(kCreditMagic)};
  const double ahead = r.get<double>();
  const int stride = r.get<std::int32_t>(), phase = r.get<std::int32_t>();
  const int width = r.get<std::int32_t>(), open = r.get<std::int32_t>();
  CounterfactualCredit c(ahead, stride);  // its own checks of ahead and stride
  if (width < 0 || open < 0 || open >= c.horizon() || (width == 0 && open > 0))
    throw std::invalid_argument("a damaged saved counterfactual credit (bad open rows)");
  std::vector<double> rows(static_cast<std::size_t>(open) * width);
  for (double& v : rows) v = r.get<double>();
  c.restore(rows, width, phase);
  const std::uint64_t n = r.get<std::uint64_t>();
  if (n != bytes.size() - r.at)
    throw std::invalid_argument("a damaged saved counterfactual credit (agent size)");
  agent_bytes.assign(bytes, r.at, std::string::npos);
  return c;
}

}  // namespace xcsrr::loop
