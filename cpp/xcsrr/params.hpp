// SPDX-License-Identifier: MIT
#pragma once
#include <string>
#include <vector>

namespace xcsrr {

// How a condition gene pair (g1, g2) encodes an interval.
enum class Condition { LowerUpper = 0, Unordered = 1, CenterSpread = 2 };
// When covering stops: matched numerosity >= theta_mna (Table 1), or clusters >= theta_mna.
enum class MnaMode { Numerosity = 0, Clusters = 1 };
enum class Deletion { Xcs = 0, Paper = 1 };
enum class Selection { Roulette = 0, Tournament = 1 };
enum class GaTrigger { Timestamp = 0, Periodic = 1 };
enum class Table2 { Standard = 0, Paper = 1 };
// How an explore step picks a cluster: roulette on the prediction array (the paper),
// the best one (greedy), or a uniformly random one with probability epsilon.
enum class Exploration { Roulette = 0, Greedy = 1, Epsilon = 2 };
// How credit moves the actions of the credited rules: not at all (the paper), or toward
// the applied action when the payoff beat the rule's prediction (continuous actor-critic
// learning automaton, CACLA).
enum class ActionUpdate { None = 0, Cacla = 1 };
// The niche of fitness sharing: the credited action set (XCS), or the whole match set it
// came from (accuracy then competes across the clusters of [M]).
enum class FitnessNiche { ActionSet = 0, MatchSet = 1 };
// A rule's action: a constant vector (the paper), or linear in the input around the
// centre of its condition, a + W (x - c), inputs scaled to [0, 1] (computed actions).
enum class ActionModel { Constant = 0, Linear = 1 };
// The covering spread r0: per input (each interval spans ~r0 of its range), or by volume
// (per-input spread r0^(1/d), so a covering rule matches ~r0 of the input space).
enum class CoverSpread { PerInput = 0, Volume = 1 };
enum class Threshold { Fixed = 0, Adaptive = 1 };
// Weights of the applied mean action of a cluster (Eq. 2): numerosity (the paper, for
// macro-classifiers) or fitness (accurate rules dominate the applied action).
enum class ActionWeight { Numerosity = 0, Fitness = 1 };

// Every parameter, with its default: Table 1's values, and for what the paper leaves open
// the settings that did best on the learning suite (docs/algorithm.md: every departure
// from the paper with its figures). This struct is the single source of defaults for C++
// and Python; Python's Params.table1() is the paper's configuration.
struct Params {
  // Table 1
  int N = 7000;               // population bound (micro-classifiers)
  double beta = 0.15;         // learning rate
  double alpha = 0.1;         // accuracy fall-off
  double nu = 5.0;            // accuracy exponent
  double epsilon_0 = 0.2;     // error tolerance
  double gamma = 0.71;        // discount of multi-step payoff
  double theta_ga = 60.0;     // GA threshold (steps)
  double chi = 1.0;           // crossover probability
  double mu = 0.03;           // mutation probability per gene
  double theta_del = 20.0;    // deletion experience threshold
  double p_hash = 0.08;       // don't-care probability in covering
  double p_init = 3.0;        // initial prediction
  double epsilon_init = 0.02; // initial error
  double f_init = 0.01;       // initial fitness
  int theta_mna = 25;         // covering threshold
  // XCS literature
  double delta = 0.1;         // deletion fitness fraction
  double theta_sub = 20.0;    // subsumption experience threshold
  bool ga_subsumption = false;
  bool set_subsumption = false;
  double tau = 0.4;           // tournament size as a fraction of [A]
  // XCSR / XCSRR representation
  int condition = static_cast<int>(Condition::LowerUpper);
  double r0 = 0.2;            // covering spread (by volume: fraction of the input space)
  double m = 0.1;             // condition mutation step, fraction of the input range
  double m_action = 0.1;      // action mutation step, fraction of the action range
  double cluster_threshold = 0.1;  // in action units scaled to [0, 1] per dimension
  int linkage = 0;            // Linkage::Median
  int threshold_mode = static_cast<int>(Threshold::Fixed);
  double adaptive_k = 1.0;    // adaptive threshold scale
  int action_weight = static_cast<int>(ActionWeight::Fitness);
  int action_levels = 0;      // 0: real actions; k >= 2: k levels per dimension (XCSR)
  // Variants
  int mna_mode = static_cast<int>(MnaMode::Numerosity);
  int max_cover = 32;         // covering insertions per step at most
  int deletion = static_cast<int>(Deletion::Xcs);
  int selection = static_cast<int>(Selection::Roulette);
  int ga_trigger = static_cast<int>(GaTrigger::Timestamp);
  int table2 = static_cast<int>(Table2::Standard);
  int exploration = static_cast<int>(Exploration::Roulette);
  double epsilon = 0.1;       // Exploration::Epsilon: probability of a random cluster
  double action_noise = 0.02; // explore steps: Gaussian noise on the applied action (range)
  int action_update = static_cast<int>(ActionUpdate::Cacla);
  double beta_action = 0.15;  // ActionUpdate::Cacla: step toward the applied action
  int fitness_niche = static_cast<int>(FitnessNiche::ActionSet);
  int action_model = static_cast<int>(ActionModel::Constant);
  int cover_spread = static_cast<int>(CoverSpread::Volume);

  // Throws std::invalid_argument naming the first bad parameter.
  void validate() const;
};

enum class ParamKind { Int, Real, Bool, Choice };

struct ParamSpec {
  const char* name;
  ParamKind kind;
  const char* doc;
  std::vector<std::string> choices;  // for Choice
};

const std::vector<ParamSpec>& param_specs();
// Generic access by name (for bindings and serialization); throw on unknown names.
double get_param(const Params& p, const std::string& name);
void set_param(Params& p, const std::string& name, double value);
int choice_index(const std::string& param, const std::string& value);  // throws

}  // namespace xcsrr
