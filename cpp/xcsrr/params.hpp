// SPDX-License-Identifier: MIT
#pragma once
#include <string>
#include <vector>

#include "cluster/cluster.hpp"  // Linkage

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
// The payoff each rule of a credited set learns its prediction and error from: the payoff of
// the applied action (XCS: every rule of the set the same), or (local) that payoff carried
// to the rule's own action by a local model of the payoff in the action around it.
enum class ActionCredit { Shared = 0, Local = 1 };
// A rule's action: a constant vector (the paper), or linear in the input around the
// centre of its condition, a + W (x - c), inputs scaled to [0, 1] (computed actions).
enum class ActionModel { Constant = 0, Linear = 1 };
// What the clustering of [M] reads of a linear action: the action at the input (a + W (x -
// c)), or its offset a, the action at the centre of the rule's condition (so that a rule's
// cluster does not move with x). The applied action (Eq. 2) is the mean of the actions
// at x either way; constant actions are the same under both.
enum class ClusterBy { Action = 0, Offset = 1 };
// A rule's payoff prediction: a constant (XCS); or a linear model of the input around the
// centre of its condition, q + v (x - c), inputs scaled to [0, 1], trained by normalised
// least mean squares, for the prediction array and CACLA, while the error (so accuracy
// and fitness) stays that of XCS's average payoff p (linear); or the linear model for the
// error too (xcsf, XCSF's computed prediction).
enum class PredictionModel { Constant = 0, Linear = 1, Xcsf = 2 };
// The covering spread r0: per input (each side U(0, r0) of the range, clipped), by volume
// (each side U(0, r0^(1/d)), clipped: ~r0 of the space in 1-2 inputs only), or by shares
// (widths r0^(s_i), s from a flat Dirichlet, intervals shifted inside the bounds: exactly
// r0 of the space in any dimension), or shifted (each side U(0, r) as volume's, the width
// capped at the range and the interval shifted, not clipped, inside the bounds, r set so
// that the mean covered volume is r0 in any dimension).
enum class CoverSpread { PerInput = 0, Volume = 1, Shares = 2, Shifted = 3 };
enum class Threshold { Fixed = 0, Adaptive = 1 };
// The units of epsilon_0: payoff units (Table 1), or a fraction of the range of the
// payoffs credited so far (XCS's "1% of the maximum payoff", invariant to the reward's
// scale; until two different payoffs have been credited, payoff units).
enum class EpsilonUnits { Payoff = 0, Range = 1 };
// Weights of the applied mean action of a cluster (Eq. 2): numerosity (the paper, for
// macro-classifiers) or fitness (accurate rules dominate the applied action).
enum class ActionWeight { Numerosity = 0, Fitness = 1 };
// How a supervised trial (Agent::fit) moves a rule's linear action toward the target:
// normalised least mean squares (rate eta), or recursive least squares (a gain matrix per
// rule, XCSF's rls_linear).
enum class FitUpdate { Nlms = 0, Rls = 1 };
// Where support_prior and test_support_prior shrink a cluster's value: toward the lowest
// payoff credited so far, or toward the mean value of the match set (its fitness-weighted
// choice values over every cluster at x).
enum class SupportTarget { Lowest = 0, Mean = 1 };
// Which explore steps carry the action noise: every one, or only those that take the best
// cluster (a random draw of another cluster applies its mean as it is).
enum class NoiseSteps { All = 0, Greedy = 1 };

// The values a number parameter may take (Params::validate checks them, naming the
// parameter, the range and the value). Bounds are written in the fewest digits that
// read back as them unless `text` gives them.
struct Range {
  enum class Kind {
    Any,          // every value (bools)
    Closed,       // [lo, hi]
    OpenClosed,   // (lo, hi]
    Positive,     // > 0 and finite
    NonNegative,  // >= 0 and finite
    Ints,         // an int in [lo, hi]
    Levels,       // 0 or an int in [2, hi] (action_levels)
    Magnitude,    // finite with |v| <= hi
  };
  Kind kind = Kind::Any;
  double lo = 0.0, hi = 0.0;
  const char* text = nullptr;
  static constexpr Range any() { return {}; }
  static constexpr Range closed(double lo, double hi, const char* text = nullptr) {
    return {Kind::Closed, lo, hi, text};
  }
  static constexpr Range open_closed(double lo, double hi) { return {Kind::OpenClosed, lo, hi}; }
  static constexpr Range positive() { return {Kind::Positive}; }
  static constexpr Range non_negative() { return {Kind::NonNegative}; }
  static constexpr Range ints(int lo, int hi) { return {Kind::Ints, double(lo), double(hi)}; }
  static constexpr Range levels(int hi) { return {Kind::Levels, 2.0, double(hi)}; }
  static constexpr Range magnitude(double hi, const char* text) {
    return {Kind::Magnitude, -hi, hi, text};
  }
};

// Largest credit_window (the pending action sets are kept in a ring of that many).
constexpr int kMaxCreditWindow = 64;

// The parameter table, the single source of every parameter: its type, name, default,
// its value in the paper's configuration, (for numbers) its range, (for choices) the names
// of the enum's values in order, and its documentation. The struct's fields, the specs,
// get/set by name, the paper's configuration (table1_params), validation and the saved
// format (in this order) are all generated from it.
//   X(type, name, default, table1, range, doc)    int, double or bool
//   C(Enum, name, default, table1, "a b c", doc)  a choice among the enum's values, in order
// Defaults: Table 1's values, and for what the paper leaves open the settings that did
// best on the learning suite (docs/algorithm.md: every departure from the paper with its
// figures). table1: Table 1's values and the paper's readings of what it leaves to the text
// (Python's Params.table1()); XCSR's covering spread r0 = 0.5 where the paper gives none,
// and the default where a mechanism is not the paper's at all.
// clang-format off
#define XCSRR_PARAMS(X, C)                                                                         \
  X(int, N, 7000, 7000, Range::ints(1, 10000000),                                                  \
    "maximum population size in micro-classifiers (Table 1: N)")                                   \
  X(double, beta, 0.15, 0.15, Range::open_closed(0, 1),                                            \
    "learning rate of prediction, error, fitness (Table 1: beta)")                                 \
  X(double, alpha, 0.1, 0.1, Range::open_closed(0, 1),                                             \
    "accuracy fall-off (Table 1: alpha)")                                                          \
  X(double, nu, 5.0, 5.0, Range::positive(),                                                       \
    "accuracy exponent (Table 1: nu)")                                                             \
  X(double, epsilon_0, 0.02, 0.2, Range::positive(),                                               \
    "error below which a classifier is accurate (Table 1: epsilon_0 = 0.2 in payoff units), in "   \
    "epsilon_units")                                                                               \
  C(EpsilonUnits, epsilon_units, EpsilonUnits::Range, EpsilonUnits::Payoff, "payoff range",        \
    "units of epsilon_0: payoff units (Table 1) or a fraction of the range of the payoffs "        \
    "credited so far (payoff units until two different payoffs were credited)")                    \
  X(double, epsilon_niche, 2.0, 0.0, Range::closed(0, 100),                                        \
    "accuracy and fitness of an action set against its own threshold: this times the lowest "    \
    "error of its experienced rules (exp >= 1/beta) where that is below the threshold e0, "      \
    "floored at epsilon_niche_floor e0 (0: off, e0 for every set)")                              \
  X(double, epsilon_niche_floor, 0.1, 0.1, Range::open_closed(0, 1),                               \
    "epsilon_niche > 0: the set's threshold is at least this fraction of e0")                    \
  X(double, epsilon_niche_trust, 0.2, 0.0, Range::closed(0, 1),                                    \
    "epsilon_niche > 0 with action_credit=local: a set takes its own threshold only where the "   \
    "mean trust t of its rules' payoff models (numerosity-weighted) is at least this, e0 "         \
    "elsewhere (0: every set; a payoff not smooth in the action leaves t near 0)")               \
  X(bool, epsilon_niche_bootstrap, false, true, Range::any(),                                     \
    "epsilon_niche > 0: a set credited with a bootstrapped payoff (r + gamma max PA) takes its "  \
    "own threshold too (off: such a set keeps e0; its payoff moves with the estimates it reads, " \
    "so its rules' lowest error is no noise floor)")                                              \
  X(double, gamma, 0.95, 0.71, Range::closed(0, 1),                                                \
    "discount factor of multi-step payoff (Table 1: gamma)")                                       \
  X(int, credit_window, 1, 1, Range::ints(1, kMaxCreditWindow),                                    \
    "n-step credit over the credit_window decisions starting with a set's own (1: one-step "     \
    "credit): gamma = 0 the mean of their rewards; gamma > 0 their discounted sum plus gamma^W " \
    "max PA where the window ends (n-step Q-learning); done credits every pending set with "     \
    "the rewards it has")                                                                          \
  X(int, q_window, 2, 1, Range::ints(1, kMaxCreditWindow),                                         \
    "gamma > 0 and credit_window 1: the n-step window of the bootstrapped credit (the "          \
    "discounted sum of q_window rewards plus gamma^q_window max PA where it ends), run "         \
    "through exploration (credit_cut not read); 1: one-step Q; gamma = 0 reads credit_window")    \
  X(double, credit_cut, 0.0, 0.0, Range::non_negative(),                                         \
    "n-step credit with gamma > 0: a decision whose cluster's prediction is more than "          \
    "credit_cut error thresholds below the best ends the windows of the pending sets, which "    \
    "bootstrap on its state's max PA (0: any decision other than the greedy one, Watkins's Q)")  \
  X(double, advantage, 0.8, 0.0, Range::closed(0, 0.99, "[0, 0.99]"),                            \
    "gamma > 0: advantage learning (Baird 1999; Bellemare et al. 2016): a payoff that "          \
    "bootstraps on max PA less advantage times its decision's action gap, max PA less the "     \
    "chosen cluster's PA there, so that a choice below its state's value is priced below it "  \
    "(0: off; a final payoff, done, takes none)")                                                 \
  X(double, mate_trust, 0.1, 0.0, Range::closed(0, 1),                                            \
    "action_credit=local: where the credited set's payoff models explain less than this share "   \
    "of the payoff's spread (its mean trust), the GA's second parent is selected in the set's "    \
    "match set, so that conditions found under one action reach the others, as on a 0/1 step "   \
    "(0: in the action set, XCS; counterfactual credit keeps the action set)")                    \
  X(bool, mate_binary, true, false, Range::any(),                                                 \
    "mate_trust's gate opens only while every payoff credited so far is one of two values (a "    \
    "0/1 reward, whose step in the action the payoff models cannot fit): a smooth payoff's "      \
    "young sets, whose trust is low for want of data, keep their mates in the action set")        \
  X(double, theta_ga, 60.0, 60.0, Range::non_negative(),                                           \
    "GA threshold in steps (Table 1: theta_GA)")                                                   \
  X(double, chi, 1.0, 1.0, Range::closed(0, 1),                                                    \
    "crossover probability (Table 1: chi)")                                                        \
  X(double, mu, 0.03, 0.03, Range::closed(0, 1),                                                   \
    "mutation probability per gene (Table 1: mu)")                                                 \
  X(double, theta_del, 20.0, 20.0, Range::non_negative(),                                          \
    "deletion experience threshold (Table 1: theta_del)")                                          \
  X(double, p_hash, 0.08, 0.08, Range::closed(0, 1),                                               \
    "probability of a don't-care interval in covering (Table 1: P#)")                              \
  X(double, p_init, 3.0, 3.0, Range::magnitude(1e100, "1e100"),                                    \
    "initial prediction (Table 1: p_I)")                                                           \
  X(double, epsilon_init, 0.02, 0.02, Range::non_negative(),                                       \
    "initial error (Table 1: epsilon_I)")                                                          \
  X(double, f_init, 0.01, 0.01, Range::closed(0, 1),                                               \
    "initial fitness (Table 1: F_I)")                                                              \
  X(int, theta_mna, 25, 25, Range::ints(1, 100000),                                                \
    "covering threshold (Table 1: theta_mna)")                                                     \
  X(double, delta, 0.1, 0.1, Range::closed(0, 1),                                                  \
    "deletion: fitness fraction below which the vote grows")                                       \
  X(double, theta_sub, 20.0, 20.0, Range::non_negative(),                                          \
    "subsumption experience threshold")                                                            \
  X(bool, ga_subsumption, false, false, Range::any(),                                              \
    "GA subsumption (off in the paper)")                                                           \
  X(bool, set_subsumption, false, false, Range::any(),                                             \
    "action-set subsumption (off in the paper)")                                                   \
  X(double, tau, 0.4, 0.4, Range::open_closed(0, 1),                                               \
    "tournament size as a fraction of the action set")                                             \
  C(Condition, condition, Condition::LowerUpper, Condition::LowerUpper, "lower_upper unordered center_spread",\
    "interval encoding")                                                                           \
  X(double, r0, 0.1, 0.5, Range::open_closed(0, 1),                                                \
    "covering spread: the share of the input space a new rule matches (cover_spread shifted, "  \
    "on average; shares, exactly); per_input: each side's largest fraction of its range; "      \
    "volume: r0^(1/n_inputs) of it")                                                                \
  X(double, m, 0.1, 0.1, Range::closed(0, 1),                                                      \
    "condition mutation step, fraction of each input range")                                       \
  X(double, m_decades, 0.0, 0.0, Range::closed(0, 6),                                             \
    "0: a condition gene moves by U(-m, m); D > 0: by m 10^(-D u) with u ~ U(0, 1) and a random " \
    "sign, as many steps in each decade below m (boundaries refined at every scale)")             \
  X(double, m_adapt, 0.5, 0.0, Range::closed(0, 4),                                              \
    "0: every rule's condition genes mutate by steps of m; tau > 0: self-adaptive steps, each "   \
    "rule carries its own step s (covering: m), a GA child takes its parent's times "              \
    "exp(tau N(0, 1)), clipped to [m_adapt_min, m], and mutates by s in m's place")              \
  X(double, m_adapt_min, 0.001, 0.001, Range::open_closed(0, 1),                                   \
    "m_adapt > 0: the smallest self-adaptive mutation step, fraction of each input range")       \
  X(bool, m_adapt_absorb, true, false, Range::any(),                                               \
    "m_adapt > 0: a child's absorption radius is absorb_radius times min(1, s / m), s its own "  \
    "step, so that the refinements of fine-step lineages enter")                                  \
  X(double, m_action, 0.0, 0.1, Range::closed(0, 1),                                               \
    "action mutation step, fraction of each action range")                                         \
  X(double, absorb_radius, 0.05, 0.0, Range::closed(0, 1),                                         \
    "GA children: a child whose interval bounds lie within this fraction of a rule's interval "  \
    "widths of that rule's, the rule in the GA's action set with an action in the child's "      \
    "cluster (discrete actions: the same), raises the nearest such rule's numerosity instead "   \
    "of entering (0: only an identical rule does, XCS)")                                          \
  X(bool, absorb_accurate, false, false, Range::any(),                                             \
    "absorb_radius > 0: only an accurate, experienced rule (as a subsumer: exp > theta_sub, "     \
    "error < e0) absorbs a near child; the near children of inaccurate rules enter")              \
  X(bool, ga_recentre, false, false, Range::any(),                                                 \
    "GA children re-centre the linear action and prediction they inherit on their own "          \
    "interval (the parent's functions of x; off: the parent's offsets at the child's centre)")    \
  X(double, cluster_threshold, 0.1, 0.1, Range::non_negative(),                                    \
    "clustering distance threshold, actions scaled to [0, 1]")                                     \
  X(double, cluster_merge, 0.0, 0.0, Range::non_negative(),                                        \
    "K > 0: neighbouring clusters of [M] (no other cluster's centroid in the ball on the two "    \
    "centroids' segment) whose accurate experienced rules' predictions at x lie within K error " \
    "thresholds e0 of each other form one action set (0: off; with action_levels, none)")        \
  C(Linkage, linkage, Linkage::Median, Linkage::Median, "median centroid single complete average", \
    "linkage method of the action clustering")                                                     \
  C(Threshold, threshold_mode, Threshold::Fixed, Threshold::Fixed, "fixed adaptive",               \
    "fixed threshold (paper) or adaptive")                                                         \
  X(double, adaptive_k, 1.0, 1.0, Range::positive(),                                               \
    "scale of the adaptive threshold")                                                             \
  X(int, action_levels, 0, 0, Range::levels(1000000),                                              \
    "0: real-valued actions (XCSRR); k >= 2: k discrete levels per action dimension, "             \
    "action sets of identical actions (XCSR with a discretised action set)")                       \
  C(ActionWeight, action_weight, ActionWeight::Fitness, ActionWeight::Numerosity, "numerosity fitness",\
    "weights of the applied mean action of the chosen cluster (Eq. 2)")                            \
  C(MnaMode, mna_mode, MnaMode::Numerosity, MnaMode::Numerosity, "numerosity clusters",            \
    "what theta_mna counts")                                                                       \
  X(int, max_cover, 32, 32, Range::ints(1, 100000),                                                \
    "covering insertions per step at most")                                                        \
  C(Deletion, deletion, Deletion::Xcs, Deletion::Paper, "xcs paper",                               \
    "deletion vote: standard XCS or the paper's")                                                  \
  C(Selection, selection, Selection::Tournament, Selection::Roulette, "roulette tournament",       \
    "GA parent selection")                                                                         \
  C(GaTrigger, ga_trigger, GaTrigger::Timestamp, GaTrigger::Periodic, "timestamp periodic",        \
    "GA trigger: XCS time stamps or every theta_ga steps")                                         \
  C(Table2, table2, Table2::Standard, Table2::Standard, "standard paper",                          \
    "update formulas: standard XCS or Table 2 as printed")                                         \
  C(Exploration, exploration, Exploration::Epsilon, Exploration::Roulette, "roulette greedy epsilon",\
    "explore steps: roulette on the prediction array (paper), the best cluster, or a "             \
    "random cluster with probability epsilon and the best one otherwise")                          \
  X(double, epsilon, 0.4, 0.4, Range::closed(0, 1),                                                \
    "exploration=epsilon: probability of a uniformly random cluster")                              \
  X(double, explore_thin, 0.0, 0.0, Range::closed(0, 8),                                          \
    "exploration=epsilon: the random cluster drawn in proportion to (its share of [M]'s "       \
    "fitness + 0.01)^-q, q this value: the clusters of little support at x, credited least "   \
    "there, are credited more often (0: uniform)")                                                \
  X(double, explore_ipw, 0.0, 0.0, Range::closed(0, 1),                                          \
    "exploration=epsilon: each credited rule's error learns at its rate times (pr / pc)^q, q "    \
    "this value, pc the probability with which the explore step chose the cluster and pr "      \
    "that of the random draw alone (epsilon / clusters; with explore_thin epsilon times the "   \
    "cluster's share of that draw): a rule's error weighs the inputs of "                        \
    "its interval alike rather than where its cluster wins the choice (0: off)")                 \
  X(bool, clip_prediction, false, false, Range::any(),                                             \
    "the prediction array reads each rule's prediction at x clipped into the range of the "      \
    "payoffs credited so far (a linear prediction can extrapolate beyond it)")                     \
  X(bool, clip_test, true, false, Range::any(),                                                   \
    "test decisions (learn = false: predict, act(learn=False)) read each rule's prediction at "  \
    "x clipped into the range of the payoffs credited so far, as clip_prediction does for "      \
    "every decision: an extrapolating linear prediction does not outbid at test; learning is "   \
    "unchanged")                                                                                   \
  X(double, test_experience, 400.0, 0.0, Range::closed(0, 1e6),                                   \
    "test decisions (learn = false): each rule's fitness in the prediction array times min(1, "  \
    "(exp + 1) / K), K this value, so that young rules, which have had few trials to err, "       \
    "weigh less; learning is unchanged (K <= 1: off)")                                            \
  X(bool, test_experience_optimism, false, false, Range::any(),                                   \
    "test_experience's discount scaled by the place of the rule's prediction at x in the "      \
    "range of the payoffs credited so far, 1 - (1 - d) u: a young rule that predicts the "       \
    "lowest payoff keeps its whole vote, one that predicts the highest is discounted fully")    \
  X(double, pessimism, 1.0, 0.0, Range::closed(0, 100),                                            \
    "the prediction array reads each rule's prediction minus this multiple of its error (a "     \
    "lower bound: an inaccurate rule alone in its cluster does not outbid accurate ones; 0: "   \
    "XCS)")                                                                                        \
  X(double, support_prior, 0.0, 0.0, Range::closed(0, 100),                                        \
    "the best cluster: each cluster's value is shrunk toward support_target (the lowest "      \
    "payoff credited so far, or [M]'s mean value at x), as if it held a further support_prior " \
    "of [M]'s fitness there (a cluster of little fitness cannot outbid on its prediction "       \
    "alone; 0: XCS)")                                                                              \
  X(double, edge_step, 1.0, 0.0, Range::closed(0, 10),                                            \
    "learning decisions that take the best cluster, once a payoff has bootstrapped (multi-step "  \
    "credit): along each action dimension where that cluster is the outermost of [M] at x, "      \
    "the applied action steps beyond it by edge_step times its gap to the next cluster (the "     \
    "clipped noise at a bound explores inward only; 0: off)")                                     \
  X(double, test_support_prior, 0.003, 0.0, Range::closed(0, 100),                                 \
    "test decisions (learn = false): a further support prior, added to support_prior (the "      \
    "fitness as test_experience discounts it): a cluster of little such fitness, few trials "    \
    "behind it, does not outbid an established one at test; learning is unchanged (0: off)")     \
  C(SupportTarget, support_target, SupportTarget::Mean, SupportTarget::Lowest, "lowest mean",     \
    "where the support priors shrink a cluster's value: toward the lowest payoff credited so "   \
    "far, or toward the match set's mean value at x (its fitness-weighted choice values over "   \
    "every cluster): a thin cluster reads as the state's average action, not its worst")        \
  X(double, support_margin, 0.0, 0.0, Range::closed(0, 100),                                       \
    "the best cluster: among the clusters whose prediction lies within this multiple of the "    \
    "error threshold of the highest, the one of the largest fitness sum (0: the highest "        \
    "prediction, XCS)")                                                                            \
  X(double, action_noise, 0.05, 0.0, Range::closed(0, 1),                                          \
    "explore steps: standard deviation of Gaussian noise on the applied action, as a "             \
    "fraction of each action range (0: none; never with action_levels >= 2)")                      \
  X(double, noise_share, 1.0, 1.0, Range::open_closed(0, 1),                                       \
    "fraction of explore steps with action noise (1: every one); below 1 the error, and with "   \
    "it accuracy and fitness, learns only from the explore steps without noise")                 \
  C(NoiseSteps, noise_steps, NoiseSteps::All, NoiseSteps::All, "all greedy",                  \
    "which explore steps carry the action noise: every one (all), or only those that take the "  \
    "best cluster (greedy): a random draw of another cluster applies its mean as it is, so that " \
    "its payoff measures its own action, and the noise searches around the best")               \
  C(ActionUpdate, action_update, ActionUpdate::Cacla, ActionUpdate::None, "none cacla",            \
    "credit moves the credited rules' actions toward the applied action when the payoff "          \
    "beats their prediction (cacla) or leaves them (none, the paper); discrete actions "           \
    "(action_levels >= 2) are never moved")                                                        \
  X(double, beta_action, 0.15, 0.15, Range::open_closed(0, 1),                                     \
    "action_update=cacla: step toward the applied action")                                         \
  X(double, beta_action_min, 0.0, 0.0, Range::closed(0, 1),                                       \
    "action_update=cacla, > 0: the step of a rule of experience exp is max(beta_action_min, "     \
    "min(beta_action, 1 / exp)), falling as the rule averages more applied actions (0: "         \
    "beta_action always)")                                                                         \
  C(ActionCredit, action_credit, ActionCredit::Local, ActionCredit::Shared, "shared local",        \
    "action_update=cacla: each credited rule learns its prediction and error from the payoff "   \
    "of the applied action (shared, XCS) or (local) from its own model's payoff of its own "      \
    "action: P + t (g.(v_j - v) - c (|v_j|^2 - |v|^2)), v and v_j the applied and its own "       \
    "action less the set's mean in units of action_noise, g and c fitted to the applied "          \
    "payoffs, t the share of the payoff's spread the action terms explain")                       \
  X(bool, local_first, true, false, Range::any(),                                                  \
    "action_credit=local: a rule's first credit (experience 0) sets its payoff model's offset "   \
    "to the payoff, as the linear prediction's first payoff does (off: the model starts at 0, "   \
    "so a payoff far from 0 enters the action terms and the residuals that judge them)")         \
  C(FitnessNiche, fitness_niche, FitnessNiche::ActionSet, FitnessNiche::ActionSet, "action_set match_set",\
    "the set over which relative accuracy is shared: the credited action set (XCS) or the "        \
    "match set it came from")                                                                      \
  C(ActionModel, action_model, ActionModel::Linear, ActionModel::Constant, "constant linear",      \
    "a rule's action: constant (the paper) or linear in the input around its condition's "         \
    "centre (computed actions, trained by action_update)")                                         \
  C(ClusterBy, cluster_by, ClusterBy::Offset, ClusterBy::Action, "action offset",                  \
    "linear actions: the clustering of [M] reads each rule's action at x (action) or at its "      \
    "condition's centre (offset); the applied action is the mean of the actions at x")             \
  C(CoverSpread, cover_spread, CoverSpread::Shifted, CoverSpread::PerInput, "per_input volume shares shifted",\
    "covering: each side U(0, r) of the range, clipped, r = r0 (per_input) or r0^(1/n_inputs) " \
    "(volume: about r0 of the input space in 1-2 inputs, far less in more); or (shares) widths " \
    "r0^(s_i) of the ranges, s a flat Dirichlet over the inputs that are not don't care, each " \
    "interval holding x at a uniform place and shifted inside the bounds: r0 of the space; or "  \
    "(shifted) volume's sides U(0, r), the width capped at the range, the interval shifted "    \
    "inside the bounds, r such that the mean covered volume is r0")                            \
  X(double, cover_shape, 0.1, 0.1, Range::closed(0.01, 100),                                      \
    "cover_spread=shares: the Dirichlet's concentration (1: flat; below 1 the volume "          \
    "concentrates on few inputs, the others near their whole range; above 1 even shares)")     \
  C(PredictionModel, prediction_model, PredictionModel::Linear, PredictionModel::Constant, "constant linear xcsf",\
    "a rule's payoff prediction at x: constant (XCS); linear in the input around its "             \
    "condition's centre for the prediction array and CACLA, with the error of the average "        \
    "payoff (linear); or linear for the error too (xcsf, XCSF's computed prediction)")            \
  X(double, best_action_deletion, 4.0, 0.0, Range::closed(0, 1e6),                                 \
    "best-action map deletion: an experienced rule's XCS deletion vote times 1 + this x (1 - "     \
    "b), b its running share of steps its cluster was within best_action_margin of the best "      \
    "prediction of [M] (0: off, XCS's complete map, Table 1)")                                     \
  X(double, best_action_margin, 5.0, 5.0, Range::non_negative(),                                   \
    "best-action map: a cluster counts as best when its prediction is within this many error "     \
    "thresholds of [M]'s best")                                                                    \
  X(double, best_action_rate, 0.1, 0.1, Range::open_closed(0, 1),                                  \
    "best-action map: learning rate of each matched rule's share b")                               \
  C(FitUpdate, fit_update, FitUpdate::Rls, FitUpdate::Rls, "nlms rls",                             \
    "supervised trials (fit): each matched rule's linear action moves toward the target by "     \
    "normalised least mean squares (rate eta) or recursive least squares (XCSF's rls_linear)")    \
  X(double, eta, 0.1, 0.1, Range::open_closed(0, 1),                                               \
    "supervised trials, fit_update=nlms: the learning rate of the linear action")                  \
  X(double, rls_delta, 1000.0, 1000.0, Range::closed(1e-6, 1e12, "[1e-6, 1e12]"),                  \
    "supervised trials, fit_update=rls: the initial gain matrix, rls_delta times the identity")
// clang-format on

struct Params {
#define XCSRR_FIELD(type, name, value, ...) type name = value;
#define XCSRR_CHOICE_FIELD(type, name, value, ...) type name = value;
  XCSRR_PARAMS(XCSRR_FIELD, XCSRR_CHOICE_FIELD)
#undef XCSRR_FIELD
#undef XCSRR_CHOICE_FIELD

  // Throws std::invalid_argument naming the first bad parameter: each number against its
  // range in the table's order, then the choices, then what depends on two parameters.
  void validate() const;
};

enum class ParamKind { Int, Real, Bool, Choice };

struct ParamSpec {
  const char* name;
  ParamKind kind;
  const char* doc;
  std::vector<std::string> choices;  // for Choice
  Range range;                       // for Int and Real (Any for Bool and Choice)
};

// In the table's order (the order of the saved format).
const std::vector<ParamSpec>& param_specs();
// Generic access by name (bindings and serialization), choices as their index; throw
// std::invalid_argument on unknown names and on values the field cannot hold.
double get_param(const Params& p, const std::string& name);
void set_param(Params& p, const std::string& name, double value);
int choice_index(const std::string& param, const std::string& value);  // throws
// The paper's configuration: every parameter at the table's table1 column.
Params table1_params();
// The choice names of a table entry ("a b c" -> {a, b, c}).
std::vector<std::string> split_choices(const char* names);

}  // namespace xcsrr
