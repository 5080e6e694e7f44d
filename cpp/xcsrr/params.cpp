// SPDX-License-Identifier: MIT
#include "xcsrr/params.hpp"

#include <charconv>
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
#define XCSRR_SPEC(type, name, value, table1, range, doc) {#name, kind_of<type>(), doc, {}, range},
#define XCSRR_SPEC_CHOICE(type, name, value, table1, choices, doc) \
  {#name, ParamKind::Choice, doc, split_choices(choices), Range::any()},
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
      // As Params writes it: 0 or 1 (another value is a forgery, not a choice).
      if (value != 0.0 && value != 1.0) bad(name, "must be 0 or 1 (a bool)");
      v = value != 0.0;
    } else if constexpr (std::is_same_v<T, int>) {
      if (value != std::floor(value)) bad(name, "must be an integer");
      if (std::fabs(value) > 2e9) bad(name, "is out of the integer range [-2e9, 2e9]");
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

namespace {

// v in the fewest digits that read back as v (1e-07, 0.5, 1e+300, nan): std::to_string's
// six fixed decimals wrote 1e-7 as 0.000000 and 1e300 in 301 digits.
std::string number(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

// Throws unless v lies in r (the messages Params::validate gives).
void check_range(const char* n, double v, const Range& r) {
  auto bounds = [&](char open) {
    if (r.text) return std::string(r.text);
    return std::string(1, open) + number(r.lo) + ", " + number(r.hi) + "]";
  };
  auto int_bounds = [&](const char* before) {
    return before + std::to_string(static_cast<long long>(r.lo)) + ", " +
           std::to_string(static_cast<long long>(r.hi)) + "], got " +
           std::to_string(static_cast<long long>(v));
  };
  switch (r.kind) {
    case Range::Kind::Any:
      return;
    case Range::Kind::Closed:
      if (!(v >= r.lo && v <= r.hi)) bad(n, "must be in " + bounds('[') + ", got " + number(v));
      return;
    case Range::Kind::OpenClosed:
      if (!(v > r.lo && v <= r.hi)) bad(n, "must be in " + bounds('(') + ", got " + number(v));
      return;
    case Range::Kind::Positive:
      if (!(v > 0.0) || !std::isfinite(v)) bad(n, "must be positive and finite, got " + number(v));
      return;
    case Range::Kind::NonNegative:
      if (!(v >= 0.0) || !std::isfinite(v))
        bad(n, "must be non-negative and finite, got " + number(v));
      return;
    case Range::Kind::Ints:
      if (v < r.lo || v > r.hi) bad(n, int_bounds("must be in ["));
      return;
    case Range::Kind::Levels:
      if (v < 0 || (v > 0 && v < r.lo) || v > r.hi) bad(n, int_bounds("must be 0 or in ["));
      return;
    case Range::Kind::Magnitude:
      if (!(std::fabs(v) <= r.hi))
        bad(n, std::string("must be finite with |") + n + "| <= " + (r.text ? r.text : ""));
      return;
  }
}

}  // namespace

void Params::validate() const {
#define XCSRR_CHECK(type, name, value, table1, range, doc) \
  check_range(#name, static_cast<double>(name), range);
#define XCSRR_NO_CHECK(...)
  XCSRR_PARAMS(XCSRR_CHECK, XCSRR_NO_CHECK)
#undef XCSRR_CHECK
#undef XCSRR_NO_CHECK
  visit(*this, [](const char* n, const auto& v, int n_choices) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_enum_v<T>)
      if (static_cast<int>(v) < 0 || static_cast<int>(v) >= n_choices)
        bad(n, "has an invalid choice index");
  });
  if (epsilon_units == EpsilonUnits::Range && !(epsilon_0 <= 1.0))
    bad("epsilon_0", "with epsilon_units = range is a fraction of the payoff range, in (0, 1]");
  if (beta_action_min > beta_action)
    bad("beta_action_min", "must not exceed beta_action, got " + number(beta_action_min));
}

}  // namespace xcsrr
