// SPDX-License-Identifier: MIT
// The agent's saved format: magic "XCSRRAG\0", u32 version, u64 payload size, payload,
// u32 CRC-32 of the payload. All integers and doubles little-endian, doubles as IEEE-754
// bit patterns, so files are portable across machines.
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "xcsrr/agent.hpp"

namespace xcsrr {

namespace {

constexpr char kMagic[8] = {'X', 'C', 'S', 'R', 'R', 'A', 'G', '\0'};
constexpr std::uint32_t kVersion = 9;
// Dimensions as int indexes hold them; memory, not the format, limits them further.
constexpr std::uint32_t kMaxDim = 1u << 30;
// Predictions are means of payoffs (|r| <= 1e100, discounted, or summed over an episode
// with gamma = 1): no legitimate one comes near this, and sums of it over [P] stay finite.
constexpr double kMaxPrediction = 1e300;

std::uint32_t crc32(const unsigned char* data, std::size_t n) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

class Writer {
 public:
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void i32(int v) { u32(static_cast<std::uint32_t>(v)); }
  void f64(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, 8);
    u64(b);
  }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_.append(s);
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const unsigned char* p, std::size_t n) : p_(p), n_(n) {}
  void need(std::size_t k) {
    if (n_ - pos_ < k) throw std::invalid_argument("saved agent is truncated or damaged");
  }
  std::uint8_t u8() {
    need(1);
    return p_[pos_++];
  }
  std::uint32_t u32() {
    need(4);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p_[pos_++]) << (8 * i);
    return v;
  }
  std::uint64_t u64() {
    need(8);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p_[pos_++]) << (8 * i);
    return v;
  }
  int i32() { return static_cast<int>(u32()); }
  double f64() {
    const std::uint64_t b = u64();
    double v;
    std::memcpy(&v, &b, 8);
    return v;
  }
  std::string str() {
    const std::uint32_t n = u32();
    need(n);
    std::string s(reinterpret_cast<const char*>(p_ + pos_), n);
    pos_ += n;
    return s;
  }
  std::size_t count(std::size_t limit) {
    const std::uint32_t n = u32();
    if (n > limit) throw std::invalid_argument("saved agent has an implausible array size");
    return n;
  }
  bool done() const { return pos_ == n_; }

 private:
  const unsigned char* p_;
  std::size_t n_, pos_ = 0;
};

[[noreturn]] void damaged(const std::string& why) {
  throw std::invalid_argument("saved agent is damaged: " + why);
}

}  // namespace

// The pieces of Agent::serialize, in file order (the sections AgentLoader reads).
struct AgentWriter {
  Writer& w;
  const Agent& a;

  // The parameters by name, the dimensions and the bounds.
  void params() {
    const auto& specs = param_specs();
    w.u32(static_cast<std::uint32_t>(specs.size()));
    for (const auto& s : specs) {
      w.str(s.name);
      w.f64(get_param(a.p_, s.name));
    }
    w.u32(a.d_);
    w.u32(a.na_);
    for (int i = 0; i < a.d_; ++i) {
      w.f64(a.in_b_(i, 0));
      w.f64(a.in_b_(i, 1));
    }
    for (int k = 0; k < a.na_; ++k) {
      w.f64(a.act_b_(k, 0));
      w.f64(a.act_b_(k, 1));
    }
  }

  // The clock, the payoff range and the random states.
  void counters() {
    w.u64(a.seed_);
    w.u64(a.t_);
    w.u64(a.last_ga_);
    // 0: no payoff yet; 1: payoffs of more than two values; 2: of two values at most; plus
    // 4 once a payoff has bootstrapped (edge_step).
    w.u8((a.payoff_seen_ ? (a.payoff_two_ ? 2 : 1) : 0) | (a.bootstrap_seen_ ? 4 : 0));
    w.f64(a.payoff_lo_);
    w.f64(a.payoff_hi_);
    for (auto v : a.rng_.state()) w.u64(v);
    for (auto v : a.test_rng_.state()) w.u64(v);
  }

  // The slot arrays and the free list.
  void slots() {
    w.u32(a.pop_.cap);
    for (double v : a.pop_.g1) w.f64(v);
    for (double v : a.pop_.g2) w.f64(v);
    for (double v : a.pop_.act) w.f64(v);
    for (const auto* arr :
         {&a.pop_.pred, &a.pop_.err, &a.pop_.fit, &a.pop_.exp, &a.pop_.ts, &a.pop_.as})
      for (double v : *arr) w.f64(v);
    for (int v : a.pop_.num) w.i32(v);
    for (auto v : a.pop_.alive) w.u8(v);
    for (auto v : a.pop_.gen) w.u32(v);
    w.u32(static_cast<std::uint32_t>(a.pop_.free.size()));
    for (int v : a.pop_.free) w.i32(v);
  }

  // A slot list and its generations.
  void write_set(const std::vector<int>& set, const std::vector<std::uint32_t>& gens) {
    w.u32(static_cast<std::uint32_t>(set.size()));
    for (std::size_t i = 0; i < set.size(); ++i) {
      w.i32(set[i]);
      w.u32(gens[i]);
    }
  }

  // The pending single- and multi-step credit, the slopes and the best-action shares.
  void pending() {
    w.u8(a.pending_.has_prev);
    w.f64(a.pending_.prev_reward);
    write_set(a.pending_.prev, a.pending_.prev_gen);
    w.u8(a.pending_.has_cur);
    write_set(a.pending_.cur, a.pending_.cur_gen);
    for (double v : a.pending_.prev_applied) w.f64(v);
    for (double v : a.pending_.cur_applied) w.f64(v);
    for (double v : a.pending_.prev_x) w.f64(v);
    for (double v : a.pending_.cur_x) w.f64(v);
    for (double v : a.pop_.W) w.f64(v);
    for (double v : a.pop_.V) w.f64(v);
    for (double v : a.pop_.Q) w.f64(v);
    for (double v : a.pop_.best) w.f64(v);
    write_set(a.pending_.prev_M, a.pending_.prev_M_gen);
    write_set(a.pending_.cur_M, a.pending_.cur_M_gen);
  }

  // Pending n-step credit and the noisy-step flags.
  void window() {
    w.u32(static_cast<std::uint32_t>(a.pending_.window.size()));
    for (int i = 0; i < a.pending_.window.size(); ++i) {
      const Agent::WindowSet& e = a.pending_.window[i];
      write_set(e.set, e.gen);
      write_set(e.M, e.M_gen);
      for (double v : e.applied) w.f64(v);
      for (double v : e.x) w.f64(v);
      w.f64(e.sum);
      w.i32(e.count);
    }
    // noise_share < 1: whether each pending set comes from a noisy step (files without the
    // option hold none of these bytes).
    if (a.p_.noise_share < 1.0) {
      w.u8(a.pending_.prev_noisy ? 1 : 0);
      w.u8(a.pending_.cur_noisy ? 1 : 0);
      for (int i = 0; i < a.pending_.window.size(); ++i) w.u8(a.pending_.window[i].noisy);
    }
    // explore_ipw > 0: each pending set's error weight (files without the option hold none).
    if (a.p_.explore_ipw > 0.0) {
      w.f64(a.pending_.prev_weight);
      w.f64(a.pending_.cur_weight);
      for (int i = 0; i < a.pending_.window.size(); ++i) w.f64(a.pending_.window[i].weight);
    }
    // advantage > 0: each pending set's action gap (files without the option hold none).
    if (a.p_.advantage > 0.0) {
      w.f64(a.pending_.prev_gap);
      w.f64(a.pending_.cur_gap);
      for (int i = 0; i < a.pending_.window.size(); ++i) w.f64(a.pending_.window[i].gap);
    }
  }

  // Decisions awaiting counterfactual credit, oldest first.
  void counterfactual() {
    w.u32(static_cast<std::uint32_t>(a.cf_.waiting.size()));
    for (int i = 0; i < a.cf_.waiting.size(); ++i) {
      const Agent::Waiting& e = a.waiting_at(i);
      w.i32(e.K);
      w.i32(e.chosen);
      w.u8(e.ready ? 1 : 0);
      for (double v : e.x) w.f64(v);
      for (auto* v : {&e.act, &e.probe, &e.noise})
        for (double x : *v) w.f64(x);
      for (int c = 0; c < e.K; ++c) write_set(e.sets[c], e.gen[c]);
      write_set(e.M, e.M_gen);
    }
  }

  // Supervised trials with recursive least squares: the gain matrices (an optional last
  // section, present once a trial allocated them).
  void gains() {
    if (!a.pop_.gain.empty()) {
      w.u8(1);
      for (double v : a.pop_.gain) w.f64(v);
    }
  }

  // Local credit: the payoff models around the rules' actions (an optional last section,
  // present with action_credit = local).
  void payoff_models() {
    if (!a.pop_.pgrad.empty()) {
      w.u8(2);
      for (double v : a.pop_.pgrad) w.f64(v);
    }
  }

  // Self-adaptive mutation: each slot's mutation step (an optional last section, present
  // with m_adapt > 0).
  void mutation_steps() {
    if (!a.pop_.mstep.empty()) {
      w.u8(3);
      for (double v : a.pop_.mstep) w.f64(v);
    }
  }
};

std::string Agent::serialize() const {
  Writer w;
  AgentWriter out{w, *this};
  out.params();
  out.counters();
  out.slots();
  out.pending();
  out.window();
  out.counterfactual();
  out.gains();
  out.payoff_models();
  out.mutation_steps();
  const std::string& payload = w.bytes();
  Writer h;
  for (char c : kMagic) h.u8(static_cast<std::uint8_t>(c));
  h.u32(kVersion);
  h.u64(payload.size());
  h.bytes().append(payload);
  h.u32(crc32(reinterpret_cast<const unsigned char*>(payload.data()), payload.size()));
  return std::move(h.bytes());
}

// The pieces of Agent::deserialize, in file order: each reads its section into the
// agent and refuses what a saved agent cannot hold.
struct AgentLoader {
  Reader& r;
  Agent& a;
  std::size_t size;    // of the payload
  std::size_t nf = 0;  // free slots listed

  // The parameters, validated as a whole. A parameter the file does not list (written
  // before the parameter existed) takes its Table 1 value: the mechanisms added since are
  // off there, so the agent decides and learns as the version that wrote it did.
  void params() {
    a.p_ = table1_params();
    const std::size_t np = r.count(1000);
    for (std::size_t i = 0; i < np; ++i) {
      const std::string name = r.str();
      const double v = r.f64();
      // A name this build does not know: most likely a parameter added since (the format
      // is the same), so say so rather than only "damaged".
      bool known = false;
      for (const auto& spec : param_specs()) known = known || name == spec.name;
      if (!known)
        throw std::invalid_argument("saved agent lists parameter '" + name.substr(0, 64) +
                                    "', which this build does not know (written by a newer "
                                    "xcsrr, or damaged)");
      try {
        set_param(a.p_, name, v);
      } catch (const std::invalid_argument& e) {
        damaged(e.what());
      }
    }
    try {
      a.p_.validate();
    } catch (const std::invalid_argument& e) {
      damaged(e.what());
    }
  }

  // The dimensions and the input and action bounds.
  void bounds() {
    const std::uint32_t d = r.u32(), na = r.u32();
    if (d < 1 || na < 1 || d > kMaxDim || na > kMaxDim) damaged("bad dimensions");
    a.d_ = static_cast<int>(d);
    a.na_ = static_cast<int>(na);
    r.need(16 * (static_cast<std::size_t>(d) + na));  // the bounds, before they are allocated
    a.in_b_.resize(a.d_, 2);
    a.act_b_.resize(a.na_, 2);
    for (int i = 0; i < a.d_; ++i) {
      a.in_b_(i, 0) = r.f64();
      a.in_b_(i, 1) = r.f64();
    }
    for (int k = 0; k < a.na_; ++k) {
      a.act_b_(k, 0) = r.f64();
      a.act_b_(k, 1) = r.f64();
    }
    try {
      check_bounds(a.in_b_, "input_bounds");
      check_bounds(a.act_b_, "action_bounds");
    } catch (const std::invalid_argument& e) {
      damaged(e.what());
    }
  }

  // The clock, the payoff range and the random states.
  void counters() {
    a.seed_ = r.u64();
    a.t_ = r.u64();
    a.last_ga_ = r.u64();
    const std::uint8_t seen = r.u8();
    a.payoff_lo_ = r.f64();
    a.payoff_hi_ = r.f64();
    // A bootstrapped payoff (4) is a credited one (1 or 2).
    if (seen != 0 && seen != 1 && seen != 2 && seen != 5 && seen != 6)
      damaged("payoff-range flag is not 0, 1, 2, 5 or 6");
    a.payoff_seen_ = (seen & 3) >= 1;
    a.payoff_two_ = (seen & 3) == 2;
    a.bootstrap_seen_ = (seen & 4) != 0;
    if (!(std::isfinite(a.payoff_lo_) && std::isfinite(a.payoff_hi_) &&
          a.payoff_lo_ <= a.payoff_hi_))
      damaged("payoff range is not finite and ordered");
    if (!a.payoff_seen_ && (a.payoff_lo_ != 0.0 || a.payoff_hi_ != 0.0))
      damaged("payoff range without a credited payoff");
    std::array<std::uint64_t, 4> st;
    for (auto& v : st) v = r.u64();
    auto nonzero = [](const std::array<std::uint64_t, 4>& v) {
      return (v[0] | v[1] | v[2] | v[3]) != 0;  // xoshiro's all-zero state is a fixed point
    };
    if (!nonzero(st)) damaged("zero random state");
    a.rng_.set_state(st);
    for (auto& v : st) v = r.u64();
    if (!nonzero(st)) damaged("zero random state");
    a.test_rng_.set_state(st);
  }

  // The slot arrays, their sizes checked against the file before allocation.
  void slots() {
    const std::uint32_t cap = r.u32();
    if (cap != static_cast<std::uint32_t>(Population::capacity_for(a.p_.N)))
      damaged("capacity does not match N");
    // The slot arrays (and the action slopes, further on) must be in the file before they
    // are allocated, so a forged size cannot make the loader allocate more than the file.
    // Sizes in 128 bits: forged dimensions and N cannot wrap the sum around.
    const unsigned __int128 slots = cap, dd = static_cast<std::uint32_t>(a.d_),
                            nn = static_cast<std::uint32_t>(a.na_);
    const unsigned __int128 want =
        slots * (8 * (2 * dd + nn + 6) + 9) + slots * nn * dd * 8 + slots * 8;
    if (want > static_cast<unsigned __int128>(size))
      throw std::invalid_argument("saved agent is truncated or damaged");
    r.need(static_cast<std::size_t>(want));
    a.allocate();
    for (auto& v : a.pop_.g1) v = r.f64();
    for (auto& v : a.pop_.g2) v = r.f64();
    for (auto& v : a.pop_.act) v = r.f64();
    for (auto* arr : {&a.pop_.pred, &a.pop_.err, &a.pop_.fit, &a.pop_.exp, &a.pop_.ts, &a.pop_.as})
      for (auto& v : *arr) v = r.f64();
    for (auto& v : a.pop_.num) v = r.i32();
    for (auto& v : a.pop_.alive) v = r.u8();
    for (auto& v : a.pop_.gen) v = r.u32();
    nf = r.count(a.pop_.cap);
    a.pop_.free.resize(nf);
    // The free list is a permutation of the free slots (each once: the slot chains and the
    // gene index rely on it).
    std::vector<std::uint8_t> listed(a.pop_.cap, 0);
    for (auto& v : a.pop_.free) {
      v = r.i32();
      if (v < 0 || v >= a.pop_.cap || a.pop_.alive[v] || listed[v]) damaged("bad free-slot list");
      listed[v] = 1;
    }
  }

  // Every slot as the agent leaves it; the population's counts and derived bounds.
  void check_slots() {
    a.pop_.alive_count = 0;
    std::int64_t micro = 0;
    for (int s = 0; s < a.pop_.cap; ++s) {
      if (a.pop_.alive[s] > 1) damaged("bad slot flag");
      // A free slot is as free_slot() leaves it: the deletion vote and the mean fitness
      // read these of every slot, so a numerosity there would be deleted from (and freed
      // again) as if it held a rule.
      if (!a.pop_.alive[s]) {
        if (a.pop_.num[s] != 0 || a.pop_.fit[s] != 0.0 || a.pop_.as[s] != 0.0)
          damaged("a free slot holds a numerosity, fitness or set size");
        continue;
      }
      ++a.pop_.alive_count;
      if (a.pop_.num[s] < 1 || a.pop_.num[s] > a.p_.N) damaged("numerosity outside [1, N]");
      micro += a.pop_.num[s];
      for (double v : {a.pop_.pred[s], a.pop_.err[s], a.pop_.fit[s], a.pop_.exp[s], a.pop_.ts[s],
                       a.pop_.as[s]})
        if (!std::isfinite(v)) damaged("non-finite classifier parameter");
      if (!(a.pop_.fit[s] >= 0.0 && a.pop_.fit[s] <= 1.0)) damaged("fitness outside [0, 1]");
      if (!(std::fabs(a.pop_.pred[s]) <= kMaxPrediction)) damaged("prediction outside +-1e300");
      // Errors are means of |P - p| (signed P - p with Table 2 as the paper prints it).
      if (!(std::fabs(a.pop_.err[s]) <= 2 * kMaxPrediction) ||
          (a.p_.table2 != Table2::Paper && a.pop_.err[s] < 0.0))
        damaged("negative or implausible prediction error");
      if (!(a.pop_.exp[s] >= 0.0 && a.pop_.as[s] >= 0.0))
        damaged("negative experience or set size");
      for (int i = 0; i < a.d_; ++i) {
        if (!std::isfinite(a.pop_.g1[i * a.pop_.cap + s]) ||
            !std::isfinite(a.pop_.g2[i * a.pop_.cap + s]))
          damaged("non-finite condition");
      }
      for (int k = 0; k < a.na_; ++k)
        if (!std::isfinite(a.pop_.act[s * a.na_ + k])) damaged("non-finite action");
    }
    if (a.pop_.alive_count + static_cast<int>(nf) != a.pop_.cap) damaged("slot count mismatch");
    if (micro > a.p_.N) damaged("population exceeds N");
    a.pop_.micro = static_cast<int>(micro);
    // Derived interval bounds.
    std::vector<double> c1(a.d_), c2(a.d_);
    for (int s = 0; s < a.pop_.cap; ++s) {
      if (!a.pop_.alive[s]) continue;
      for (int i = 0; i < a.d_; ++i) {
        c1[i] = a.pop_.g1[i * a.pop_.cap + s];
        c2[i] = a.pop_.g2[i * a.pop_.cap + s];
      }
      a.pop_.set_genes(s, c1.data(), c2.data());
    }
    a.pop_.rebuild_index();
  }

  // A slot list and its generations (each slot within [P]'s capacity).
  void read_set(std::vector<int>& set, std::vector<std::uint32_t>& gens) {
    const std::size_t n = r.count(a.pop_.cap);
    set.resize(n);
    gens.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      set[i] = r.i32();
      gens[i] = r.u32();
      if (set[i] < 0 || set[i] >= a.pop_.cap) damaged("bad action-set slot");
    }
  }

  // The pending single- and multi-step credit, the slopes and the best-action shares.
  void pending() {
    a.pending_.has_prev = r.u8() != 0;
    a.pending_.prev_reward = r.f64();
    if (!std::isfinite(a.pending_.prev_reward)) damaged("non-finite pending reward");
    read_set(a.pending_.prev, a.pending_.prev_gen);
    a.pending_.has_cur = r.u8() != 0;
    read_set(a.pending_.cur, a.pending_.cur_gen);
    for (auto* v :
         {&a.pending_.prev_applied, &a.pending_.cur_applied, &a.pending_.prev_x, &a.pending_.cur_x})
      for (double& x : *v) {
        x = r.f64();
        if (!std::isfinite(x)) damaged("non-finite pending action or input");
      }
    for (double& x : a.pop_.W) {
      x = r.f64();
      if (!std::isfinite(x)) damaged("non-finite action slope");
    }
    for (double& x : a.pop_.V) {
      x = r.f64();
      if (!std::isfinite(x)) damaged("non-finite prediction slope");
    }
    for (double& x : a.pop_.Q) {
      x = r.f64();
      if (!std::isfinite(x)) damaged("non-finite prediction offset");
    }
    for (double& x : a.pop_.best) {
      x = r.f64();
      if (!(x >= 0.0 && x <= 1.0)) damaged("best-action share outside [0, 1]");
    }
    read_set(a.pending_.prev_M, a.pending_.prev_M_gen);
    read_set(a.pending_.cur_M, a.pending_.cur_M_gen);
  }

  // Pending n-step credit and the noisy-step flags.
  void window() {
    // Pending n-step credit, oldest first: fewer than credit_window sets (gamma > 0: as
    // many, the oldest awaiting the next state's max PA), the i-th oldest with n - i rewards.
    const int cap = a.pending_.window.capacity();
    const int n = static_cast<int>(r.count(cap == 0 ? 0 : a.p_.gamma != 0.0 ? cap : cap - 1));
    a.pending_.window.clear();
    for (int i = 0; i < n; ++i) {
      Agent::WindowSet& e = a.pending_.window.push_back();
      read_set(e.set, e.gen);
      read_set(e.M, e.M_gen);
      for (auto* v : {&e.applied, &e.x})
        for (double& x : *v) {
          x = r.f64();
          if (!std::isfinite(x)) damaged("non-finite pending action or input");
        }
      e.sum = r.f64();
      e.count = r.i32();
      if (e.count != n - i) damaged("inconsistent pending credit counts");
      // Discounted rewards (each |r| <= kMaxReward); with advantage also the gaps of the
      // decisions the window ran on through (each within twice the predictions' bound).
      const double gaps = a.p_.advantage > 0.0 ? 2.0 * kMaxPrediction : 0.0;
      if (!(std::fabs(e.sum) <= (kMaxReward + gaps) * e.count)) damaged("bad pending reward sum");
    }
    if (a.p_.noise_share < 1.0) {
      auto flag = [&]() {
        const std::uint8_t v = r.u8();
        if (v > 1) damaged("bad noisy-step flag");
        return v != 0;
      };
      a.pending_.prev_noisy = flag();
      a.pending_.cur_noisy = flag();
      for (int i = 0; i < a.pending_.window.size(); ++i) a.pending_.window[i].noisy = flag();
    }
    if (a.p_.explore_ipw > 0.0) {
      // (pr / pc)^q lies in [0, 1]: 0 where a random draw cannot take the cluster
      // (epsilon 0, or pr / pc underflowing).
      auto weight = [&]() {
        const double v = r.f64();
        if (!(v >= 0.0 && v <= 1.0)) damaged("bad pending error weight");
        return v;
      };
      a.pending_.prev_weight = weight();
      a.pending_.cur_weight = weight();
      for (int i = 0; i < a.pending_.window.size(); ++i) a.pending_.window[i].weight = weight();
    }
    if (a.p_.advantage > 0.0) {
      // max PA less the chosen cluster's PA: never negative, within twice the predictions'
      // bound.
      auto gap = [&]() {
        const double v = r.f64();
        if (!(v >= 0.0 && v <= 2.0 * kMaxPrediction)) damaged("bad pending action gap");
        return v;
      };
      a.pending_.prev_gap = gap();
      a.pending_.cur_gap = gap();
      for (int i = 0; i < a.pending_.window.size(); ++i) a.pending_.window[i].gap = gap();
    }
  }

  // Decisions awaiting counterfactual credit (only with gamma = 0 and no credit window),
  // each with 1 to [P]'s capacity clusters and its chosen cluster among them.
  void counterfactual() {
    const bool counterfactual = a.pending_.window.capacity() == 0 && a.p_.gamma == 0.0;
    const int waiting = static_cast<int>(r.count(counterfactual ? 1u << 20 : 0));
    a.cf_.waiting.assign(0);
    for (int i = 0; i < waiting; ++i) {  // entries as the bytes hold them (bounded memory)
      Agent::Waiting& e = a.cf_.waiting.push_back();
      e.K = r.i32();
      e.chosen = r.i32();
      if (e.K < 1 || e.K > a.pop_.cap) damaged("bad number of waiting clusters");
      if (e.chosen < 0 || e.chosen >= e.K) damaged("bad waiting chosen cluster");
      const std::uint8_t ready = r.u8();
      if (ready > 1) damaged("bad waiting-actions flag");
      e.ready = ready != 0;
      e.x.resize(a.d_);
      for (double& x : e.x) {
        x = r.f64();
        if (!std::isfinite(x)) damaged("non-finite waiting input");
      }
      for (auto* v : {&e.act, &e.probe, &e.noise}) {
        v->resize(static_cast<std::size_t>(e.K) * a.na_);
        for (double& x : *v) {
          x = r.f64();
          if (!std::isfinite(x)) damaged("non-finite waiting cluster action");
        }
      }
      e.sets.resize(e.K);
      e.gen.resize(e.K);
      for (int c = 0; c < e.K; ++c) read_set(e.sets[c], e.gen[c]);
      read_set(e.M, e.M_gen);
    }
  }

  // The optional last sections, each after a tag, in this order: the recursive
  // least-squares gains (1), the local payoff models (2) and the self-adaptive mutation
  // steps (3), these two allocated with the parameters that call for them.
  void gains() {
    if (r.done()) return;
    std::uint8_t tag = r.u8();
    if (tag == 1) {
      const double n = static_cast<double>(a.pop_.cap) * (a.d_ + 1.0) * (a.d_ + 1.0);
      r.need(static_cast<std::size_t>(std::min(n * 8.0, 1e18)));
      a.pop_.allocate_gains();
      for (double& x : a.pop_.gain) {
        x = r.f64();
        if (!std::isfinite(x)) damaged("non-finite gain matrix");
      }
      if (r.done()) return;
      tag = r.u8();
    }
    if (tag == 2) {
      if (a.pop_.pgrad.empty()) damaged("trailing bytes");
      r.need(a.pop_.pgrad.size() * 8);
      for (double& x : a.pop_.pgrad) {
        x = r.f64();
        if (!std::isfinite(x)) damaged("non-finite payoff model");
      }
      if (r.done()) return;
      tag = r.u8();
    }
    if (tag != 3 || a.pop_.mstep.empty()) damaged("trailing bytes");
    r.need(a.pop_.mstep.size() * 8);
    for (double& x : a.pop_.mstep) {
      x = r.f64();
      if (!(x >= std::min(a.p_.m_adapt_min, a.p_.m) && x <= a.p_.m))
        damaged("mutation step out of range");
    }
  }
};

Agent Agent::deserialize(const std::string& bytes) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 24 || std::memcmp(p, kMagic, 8) != 0)
    throw std::invalid_argument("not a saved xcsrr agent (bad magic)");
  Reader head(p + 8, 12);
  const std::uint32_t version = head.u32();
  if (version != kVersion)
    throw std::invalid_argument("saved agent has format version " + std::to_string(version) +
                                ", this build reads version " + std::to_string(kVersion));
  const std::uint64_t size = head.u64();
  if (size != bytes.size() - 24) damaged("payload size does not match the file size");
  const unsigned char* payload = p + 20;
  Reader tail(payload + size, 4);
  if (tail.u32() != crc32(payload, size)) damaged("checksum mismatch");

  Reader r(payload, size);
  Agent a;
  AgentLoader load{r, a, static_cast<std::size_t>(size)};
  load.params();
  load.bounds();
  load.counters();
  load.slots();
  load.check_slots();
  load.pending();
  load.window();
  load.counterfactual();
  load.gains();
  if (!r.done()) damaged("trailing bytes");
  return a;
}

}  // namespace xcsrr
