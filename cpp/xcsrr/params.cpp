// SPDX-License-Identifier: MIT
#include "xcsrr/params.hpp"

#include <cmath>
#include <stdexcept>

namespace xcsrr {

namespace {

// Member access table, in the order of param_specs().
template <class P, class F>
void visit(P& p, F&& f) {
  f("N", p.N); f("beta", p.beta); f("alpha", p.alpha); f("nu", p.nu);
  f("epsilon_0", p.epsilon_0); f("gamma", p.gamma); f("theta_ga", p.theta_ga);
  f("chi", p.chi); f("mu", p.mu); f("theta_del", p.theta_del); f("p_hash", p.p_hash);
  f("p_init", p.p_init); f("epsilon_init", p.epsilon_init); f("f_init", p.f_init);
  f("theta_mna", p.theta_mna); f("delta", p.delta); f("theta_sub", p.theta_sub);
  f("ga_subsumption", p.ga_subsumption); f("set_subsumption", p.set_subsumption);
  f("tau", p.tau); f("condition", p.condition); f("r0", p.r0); f("m", p.m);
  f("m_action", p.m_action); f("cluster_threshold", p.cluster_threshold);
  f("linkage", p.linkage); f("threshold_mode", p.threshold_mode);
  f("adaptive_k", p.adaptive_k); f("action_levels", p.action_levels);
  f("action_weight", p.action_weight); f("mna_mode", p.mna_mode); f("max_cover", p.max_cover);
  f("deletion", p.deletion); f("selection", p.selection); f("ga_trigger", p.ga_trigger);
  f("table2", p.table2); f("exploration", p.exploration); f("epsilon", p.epsilon);
  f("action_noise", p.action_noise); f("action_update", p.action_update);
  f("beta_action", p.beta_action); f("fitness_niche", p.fitness_niche);
  f("action_model", p.action_model); f("cover_spread", p.cover_spread);
}

[[noreturn]] void bad(const std::string& name, const std::string& why) {
  throw std::invalid_argument("parameter " + name + " " + why);
}

}  // namespace

const std::vector<ParamSpec>& param_specs() {
  using K = ParamKind;
  static const std::vector<ParamSpec> specs = {
      {"N", K::Int, "maximum population size in micro-classifiers (Table 1: N)", {}},
      {"beta", K::Real, "learning rate of prediction, error, fitness (Table 1: beta)", {}},
      {"alpha", K::Real, "accuracy fall-off (Table 1: alpha)", {}},
      {"nu", K::Real, "accuracy exponent (Table 1: nu)", {}},
      {"epsilon_0", K::Real, "error below which a classifier is accurate (Table 1: epsilon_0)", {}},
      {"gamma", K::Real, "discount factor of multi-step payoff (Table 1: gamma)", {}},
      {"theta_ga", K::Real, "GA threshold in steps (Table 1: theta_GA)", {}},
      {"chi", K::Real, "crossover probability (Table 1: chi)", {}},
      {"mu", K::Real, "mutation probability per gene (Table 1: mu)", {}},
      {"theta_del", K::Real, "deletion experience threshold (Table 1: theta_del)", {}},
      {"p_hash", K::Real, "probability of a don't-care interval in covering (Table 1: P#)", {}},
      {"p_init", K::Real, "initial prediction (Table 1: p_I)", {}},
      {"epsilon_init", K::Real, "initial error (Table 1: epsilon_I)", {}},
      {"f_init", K::Real, "initial fitness (Table 1: F_I)", {}},
      {"theta_mna", K::Int, "covering threshold (Table 1: theta_mna)", {}},
      {"delta", K::Real, "deletion: fitness fraction below which the vote grows", {}},
      {"theta_sub", K::Real, "subsumption experience threshold", {}},
      {"ga_subsumption", K::Bool, "GA subsumption (off in the paper)", {}},
      {"set_subsumption", K::Bool, "action-set subsumption (off in the paper)", {}},
      {"tau", K::Real, "tournament size as a fraction of the action set", {}},
      {"condition", K::Choice, "interval encoding", {"lower_upper", "unordered", "center_spread"}},
      {"r0", K::Real, "covering spread, fraction of each input range", {}},
      {"m", K::Real, "condition mutation step, fraction of each input range", {}},
      {"m_action", K::Real, "action mutation step, fraction of each action range", {}},
      {"cluster_threshold", K::Real, "clustering distance threshold, actions scaled to [0, 1]", {}},
      {"linkage", K::Choice, "linkage method of the action clustering",
       {"median", "centroid", "single", "complete", "average"}},
      {"threshold_mode", K::Choice, "fixed threshold (paper) or adaptive", {"fixed", "adaptive"}},
      {"adaptive_k", K::Real, "scale of the adaptive threshold", {}},
      {"action_levels", K::Int,
       "0: real-valued actions (XCSRR); k >= 2: k discrete levels per action dimension, "
       "action sets of identical actions (XCSR with a discretised action set)", {}},
      {"action_weight", K::Choice,
       "weights of the applied mean action of the chosen cluster (Eq. 2)",
       {"numerosity", "fitness"}},
      {"mna_mode", K::Choice, "what theta_mna counts", {"numerosity", "clusters"}},
      {"max_cover", K::Int, "covering insertions per step at most", {}},
      {"deletion", K::Choice, "deletion vote: standard XCS or the paper's", {"xcs", "paper"}},
      {"selection", K::Choice, "GA parent selection", {"roulette", "tournament"}},
      {"ga_trigger", K::Choice, "GA trigger: XCS time stamps or every theta_ga steps",
       {"timestamp", "periodic"}},
      {"table2", K::Choice, "update formulas: standard XCS or Table 2 as printed",
       {"standard", "paper"}},
      {"exploration", K::Choice,
       "explore steps: roulette on the prediction array (paper), the best cluster, or a "
       "random cluster with probability epsilon", {"roulette", "greedy", "epsilon"}},
      {"epsilon", K::Real, "exploration=epsilon: probability of a uniformly random cluster", {}},
      {"action_noise", K::Real,
       "explore steps: standard deviation of Gaussian noise on the applied action, as a "
       "fraction of each action range (0: none; never with action_levels >= 2)", {}},
      {"action_update", K::Choice,
       "credit moves the credited rules' actions toward the applied action when the payoff "
       "beats their prediction (cacla) or leaves them (none, the paper); discrete actions "
       "(action_levels >= 2) are never moved", {"none", "cacla"}},
      {"beta_action", K::Real, "action_update=cacla: step toward the applied action", {}},
      {"fitness_niche", K::Choice,
       "the set over which relative accuracy is shared: the credited action set (XCS) or "
       "the match set it came from", {"action_set", "match_set"}},
      {"action_model", K::Choice,
       "a rule's action: constant (the paper) or linear in the input around its condition's "
       "centre (computed actions, trained by action_update)", {"constant", "linear"}},
      {"cover_spread", K::Choice,
       "r0 per input, or by volume (per-input spread r0^(1/n_inputs): a covering rule "
       "matches about r0 of the input space in any dimension)", {"per_input", "volume"}},
  };
  return specs;
}

double get_param(const Params& p, const std::string& name) {
  double out = 0.0;
  bool found = false;
  visit(p, [&](const char* n, const auto& v) {
    if (name == n) { out = static_cast<double>(v); found = true; }
  });
  if (!found) throw std::invalid_argument("unknown parameter '" + name + "'");
  return out;
}

void set_param(Params& p, const std::string& name, double value) {
  bool found = false;
  visit(p, [&](const char* n, auto& v) {
    using T = std::decay_t<decltype(v)>;
    if (name != n) return;
    found = true;
    if (!std::isfinite(value)) bad(name, "must be finite");
    if constexpr (std::is_same_v<T, bool>) {
      v = value != 0.0;
    } else if constexpr (std::is_same_v<T, int>) {
      if (value != std::floor(value) || std::fabs(value) > 2e9) bad(name, "must be an integer");
      v = static_cast<int>(value);
    } else {
      v = value;
    }
  });
  if (!found) throw std::invalid_argument("unknown parameter '" + name + "'");
}

int choice_index(const std::string& param, const std::string& value) {
  for (const auto& s : param_specs()) {
    if (param != s.name) continue;
    for (std::size_t i = 0; i < s.choices.size(); ++i)
      if (s.choices[i] == value) return static_cast<int>(i);
    std::string all;
    for (const auto& c : s.choices) all += (all.empty() ? "" : ", ") + c;
    bad(param, "has no choice '" + value + "' (expected one of " + all + ")");
  }
  throw std::invalid_argument("unknown parameter '" + param + "'");
}

void Params::validate() const {
  auto in_open_closed = [](const char* n, double v, double lo, double hi) {
    if (!(v > lo && v <= hi)) bad(n, "must be in (" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
  };
  auto in_closed = [](const char* n, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) bad(n, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
  };
  auto positive = [](const char* n, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) bad(n, "must be positive and finite, got " + std::to_string(v));
  };
  auto nonneg = [](const char* n, double v) {
    if (!(v >= 0.0) || !std::isfinite(v)) bad(n, "must be non-negative and finite, got " + std::to_string(v));
  };
  if (N < 1 || N > 10000000) bad("N", "must be in [1, 10000000], got " + std::to_string(N));
  in_open_closed("beta", beta, 0.0, 1.0);
  in_open_closed("alpha", alpha, 0.0, 1.0);
  positive("nu", nu);
  positive("epsilon_0", epsilon_0);
  in_closed("gamma", gamma, 0.0, 1.0);
  nonneg("theta_ga", theta_ga);
  in_closed("chi", chi, 0.0, 1.0);
  in_closed("mu", mu, 0.0, 1.0);
  nonneg("theta_del", theta_del);
  in_closed("p_hash", p_hash, 0.0, 1.0);
  if (!std::isfinite(p_init)) bad("p_init", "must be finite");
  nonneg("epsilon_init", epsilon_init);
  in_closed("f_init", f_init, 0.0, 1.0);
  if (theta_mna < 1 || theta_mna > 100000) bad("theta_mna", "must be in [1, 100000], got " + std::to_string(theta_mna));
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
  if (max_cover < 1 || max_cover > 100000) bad("max_cover", "must be in [1, 100000], got " + std::to_string(max_cover));
  for (const auto& s : param_specs()) {
    if (s.kind != ParamKind::Choice) continue;
    const int v = static_cast<int>(get_param(*this, s.name));
    if (v < 0 || v >= static_cast<int>(s.choices.size())) bad(s.name, "has an invalid choice index");
  }
}

}  // namespace xcsrr
