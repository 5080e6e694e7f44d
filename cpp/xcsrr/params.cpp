// SPDX-License-Identifier: MIT
#include "xcsrr/params.hpp"

#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace xcsrr {

namespace {

template <class T>
constexpr ParamKind kind_of() {
  if constexpr (std::is_same_v<T, bool>) return ParamKind::Bool;
  if constexpr (std::is_same_v<T, int>) return ParamKind::Int;
  if constexpr (std::is_same_v<T, double>) return ParamKind::Real;
  return ParamKind::Choice;
}

// Number of space-separated names in a choice list.
constexpr int count_choices(const char* names) {
  int n = 0;
  for (bool in_word = false; *names; ++names) {
    if (*names != ' ' && !in_word) ++n;
    in_word = *names != ' ';
  }
  return n;
}

// Calls f(name, field, n_choices) for every parameter, in the table's order.
template <class P, class F>
void visit(P& p, F&& f) {
#define XCSRR_VISIT(type, name, ...) f(#name, p.name, 0);
#define XCSRR_VISIT_CHOICE(type, name, value, table1, choices, ...) \
  f(#name, p.name, count_choices(choices));
  XCSRR_PARAMS(XCSRR_VISIT, XCSRR_VISIT_CHOICE)
#undef XCSRR_VISIT
#undef XCSRR_VISIT_CHOICE
}

[[noreturn]] void bad(const std::string& name, const std::string& why) {
  throw std::invalid_argument("parameter " + name + " " + why);
}

}  // namespace

std::vector<std::string> split_choices(const char* names) {
  std::vector<std::string> out;
  std::string cur;
  for (const char* c = names; *c; ++c) {
    if (*c == ' ') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += *c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

const std::vector<ParamSpec>& param_specs() {
  static const std::vector<ParamSpec> specs = {
#define XCSRR_SPEC(type, name, value, table1, doc) {#name, kind_of<type>(), doc, {}},
#define XCSRR_SPEC_CHOICE(type, name, value, table1, choices, doc) \
  {#name, ParamKind::Choice, doc, split_choices(choices)},
      XCSRR_PARAMS(XCSRR_SPEC, XCSRR_SPEC_CHOICE)
#undef XCSRR_SPEC
#undef XCSRR_SPEC_CHOICE
  };
  return specs;
}

double get_param(const Params& p, const std::string& name) {
  double out = 0.0;
  bool found = false;
  visit(p, [&](const char* n, const auto& v, int) {
    if (name != n) return;
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_enum_v<T>)
      out = static_cast<double>(static_cast<int>(v));
    else
      out = static_cast<double>(v);
    found = true;
  });
  if (!found) throw std::invalid_argument("unknown parameter '" + name + "'");
  return out;
}

void set_param(Params& p, const std::string& name, double value) {
  bool found = false;
  visit(p, [&](const char* n, auto& v, int n_choices) {
    using T = std::decay_t<decltype(v)>;
    if (name != n) return;
    found = true;
    if (!std::isfinite(value)) bad(name, "must be finite");
    if constexpr (std::is_same_v<T, bool>) {
      v = value != 0.0;
    } else if constexpr (std::is_same_v<T, int>) {
      if (value != std::floor(value) || std::fabs(value) > 2e9) bad(name, "must be an integer");
      v = static_cast<int>(value);
    } else if constexpr (std::is_enum_v<T>) {
      if (value != std::floor(value) || value < 0 || value >= n_choices)
        bad(name, "has an invalid choice index");
      v = static_cast<T>(static_cast<int>(value));
    } else {
      v = value;
    }
  });
  if (!found) throw std::invalid_argument("unknown parameter '" + name + "'");
}

Params table1_params() {
  Params p;
#define XCSRR_TABLE1(type, name, value, table1, ...) p.name = table1;
  XCSRR_PARAMS(XCSRR_TABLE1, XCSRR_TABLE1)
#undef XCSRR_TABLE1
  return p;
}

int choice_index(const std::string& param, const std::string& value) {
  for (const auto& s : param_specs()) {
    if (param != s.name) continue;
    for (std::size_t i = 0; i < s.choices.size(); ++i)
      if (s.choices[i] == value) return static_cast<int>(i);
    std::string all;
    for (const auto& c : s.choices) all += (all.empty() ? "" : ", ") + c;
    if (s.choices.empty()) bad(param, "is not a choice");
    bad(param, "has no choice '" + value + "' (expected one of " + all + ")");
  }
  throw std::invalid_argument("unknown parameter '" + param + "'");
}

void Params::validate() const {
  auto in_open_closed = [](const char* n, double v, double lo, double hi) {
    if (!(v > lo && v <= hi))
      bad(n, "must be in (" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                 std::to_string(v));
  };
  auto in_closed = [](const char* n, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
      bad(n, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                 std::to_string(v));
  };
  auto positive = [](const char* n, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      bad(n, "must be positive and finite, got " + std::to_string(v));
  };
  auto nonneg = [](const char* n, double v) {
    if (!(v >= 0.0) || !std::isfinite(v))
      bad(n, "must be non-negative and finite, got " + std::to_string(v));
  };
  if (N < 1 || N > 10000000) bad("N", "must be in [1, 10000000], got " + std::to_string(N));
  in_open_closed("beta", beta, 0.0, 1.0);
  in_open_closed("alpha", alpha, 0.0, 1.0);
  positive("nu", nu);
  positive("epsilon_0", epsilon_0);
  if (epsilon_units == EpsilonUnits::Range && !(epsilon_0 <= 1.0))
    bad("epsilon_0", "with epsilon_units = range is a fraction of the payoff range, in (0, 1]");
  in_closed("epsilon_niche", epsilon_niche, 0.0, 100.0);
  in_open_closed("epsilon_niche_floor", epsilon_niche_floor, 0.0, 1.0);
  in_closed("gamma", gamma, 0.0, 1.0);
  if (credit_window < 1 || credit_window > kMaxCreditWindow)
    bad("credit_window", "must be in [1, " + std::to_string(kMaxCreditWindow) + "], got " +
                             std::to_string(credit_window));
  if (credit_window > 1 && gamma != 0.0)
    bad("credit_window", "> 1 needs gamma = 0 (n-step credit replaces the discounted payoff)");
  nonneg("theta_ga", theta_ga);
  in_closed("chi", chi, 0.0, 1.0);
  in_closed("absorb_radius", absorb_radius, 0.0, 1.0);
  in_closed("support_margin", support_margin, 0.0, 100.0);
  in_closed("pessimism", pessimism, 0.0, 100.0);
  in_closed("support_prior", support_prior, 0.0, 100.0);
  in_closed("mu", mu, 0.0, 1.0);
  nonneg("theta_del", theta_del);
  in_closed("p_hash", p_hash, 0.0, 1.0);
  if (!(std::fabs(p_init) <= 1e100)) bad("p_init", "must be finite with |p_init| <= 1e100");
  nonneg("epsilon_init", epsilon_init);
  in_closed("f_init", f_init, 0.0, 1.0);
  if (theta_mna < 1 || theta_mna > 100000)
    bad("theta_mna", "must be in [1, 100000], got " + std::to_string(theta_mna));
  in_closed("delta", delta, 0.0, 1.0);
  nonneg("theta_sub", theta_sub);
  in_open_closed("tau", tau, 0.0, 1.0);
  in_open_closed("r0", r0, 0.0, 1.0);
  in_closed("m", m, 0.0, 1.0);
  in_closed("m_action", m_action, 0.0, 1.0);
  nonneg("cluster_threshold", cluster_threshold);
  positive("adaptive_k", adaptive_k);
  if (action_levels < 0 || action_levels == 1 || action_levels > 1000000)
    bad("action_levels", "must be 0 or in [2, 1000000], got " + std::to_string(action_levels));
  in_closed("epsilon", epsilon, 0.0, 1.0);
  in_closed("action_noise", action_noise, 0.0, 1.0);
  in_open_closed("beta_action", beta_action, 0.0, 1.0);
  in_closed("beta_action_min", beta_action_min, 0.0, 1.0);
  if (beta_action_min > beta_action)
    bad("beta_action_min", "must not exceed beta_action, got " + std::to_string(beta_action_min));
  in_open_closed("noise_share", noise_share, 0.0, 1.0);
  in_closed("best_action_deletion", best_action_deletion, 0.0, 1e6);
  nonneg("best_action_margin", best_action_margin);
  in_open_closed("best_action_rate", best_action_rate, 0.0, 1.0);
  in_open_closed("eta", eta, 0.0, 1.0);
  if (!(rls_delta >= 1e-6 && rls_delta <= 1e12))
    bad("rls_delta", "must be in [1e-6, 1e12], got " + std::to_string(rls_delta));
  if (max_cover < 1 || max_cover > 100000)
    bad("max_cover", "must be in [1, 100000], got " + std::to_string(max_cover));
  visit(*this, [](const char* n, const auto& v, int n_choices) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_enum_v<T>)
      if (static_cast<int>(v) < 0 || static_cast<int>(v) >= n_choices)
        bad(n, "has an invalid choice index");
  });
}

}  // namespace xcsrr
