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
enum class Threshold { Fixed = 0, Adaptive = 1 };
// Weights of the applied mean action of a cluster (Eq. 2): numerosity (the paper, for
// macro-classifiers) or fitness (accurate rules dominate the applied action).
enum class ActionWeight { Numerosity = 0, Fitness = 1 };

// Every parameter, with its default. The defaults are the paper's Table 1 where it gives
// one; this struct is the single source of defaults for C++ and Python.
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
  double r0 = 0.5;            // covering spread, fraction of the input range
  double m = 0.1;             // condition mutation step, fraction of the input range
  double m_action = 0.1;      // action mutation step, fraction of the action range
  double cluster_threshold = 0.1;  // in action units scaled to [0, 1] per dimension
  int linkage = 0;            // Linkage::Median
  int threshold_mode = static_cast<int>(Threshold::Fixed);
  double adaptive_k = 1.0;    // adaptive threshold scale
  int action_weight = static_cast<int>(ActionWeight::Numerosity);
  int action_levels = 0;      // 0: real actions; k >= 2: k levels per dimension (XCSR)
  // Variants
  int mna_mode = static_cast<int>(MnaMode::Numerosity);
  int max_cover = 32;         // covering insertions per step at most
  int deletion = static_cast<int>(Deletion::Xcs);
  int selection = static_cast<int>(Selection::Roulette);
  int ga_trigger = static_cast<int>(GaTrigger::Timestamp);
  int table2 = static_cast<int>(Table2::Standard);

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
