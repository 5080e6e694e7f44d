// SPDX-License-Identifier: MIT
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "cluster/cluster.hpp"
#include "common/rng.hpp"
#include "xcsrr/params.hpp"
#include "xcsrr/population.hpp"
#include "xcsrr/ring.hpp"

namespace xcsrr {

// Throws std::invalid_argument unless every row has low < high within [-kMaxBound,
// kMaxBound].
void check_bounds(const Eigen::MatrixX2d& bounds, const char* what);

// Input and action bounds are at most this large in magnitude, so that widths, sums of
// actions over [P] and their products with slopes stay finite (bounds near DBL_MAX
// overflowed into non-finite slopes that the agent's own save file then carried).
constexpr double kMaxBound = 1e100;

// Rewards (and the initial prediction) are bounded so that every prediction, error and
// fitness stays finite: payoffs r + gamma max PA stay below 2e100 and their squares and
// accuracy powers below DBL_MAX or at zero.
constexpr double kMaxReward = 1e100;

// Per-step statistics of the last act().
struct StepStats {
  int match_size = 0;  // macro-classifiers in [M]
  double match_numerosity = 0;
  int clusters = 0;         // action clusters of [M]
  int action_set_size = 0;  // macro-classifiers in the chosen cluster
  int covered = 0;          // covering insertions this step
  int ga_runs = 0;          // GA events since act() (in act() and the following reward())
  int deleted = 0;          // micro-classifiers deleted since act()
  bool fallback = false;    // [M] was empty on a test step (nearest rules used)
  double threshold = 0;     // clustering threshold used (scaled units)
};

// The XCSRR learner: XCS with interval conditions, real action vectors and action sets
// formed by clustering the matched actions. Population storage is a fixed set of slots
// (structure of arrays, capacity fixed at construction), so a step allocates nothing.
class Agent {
 public:
  // bounds: rows of [low, high], one per input / action dimension.
  Agent(const Params& params, const Eigen::MatrixX2d& input_bounds,
        const Eigen::MatrixX2d& action_bounds, std::uint64_t seed);

  int n_inputs() const { return d_; }
  int n_actions() const { return na_; }
  const Params& params() const { return p_; }
  const Eigen::MatrixX2d& input_bounds() const { return in_b_; }
  const Eigen::MatrixX2d& action_bounds() const { return act_b_; }

  // One decision for input x (n_inputs values). explore: Params::exploration (epsilon:
  // a uniformly random cluster with probability epsilon, the default; roulette on the
  // prediction array, the paper's; greedy); otherwise argmax. learn=false: no covering,
  // no update, no GA, no draw from the training stream (explore draws from a separate
  // test stream). Returns the applied action (n_actions values, valid until the next
  // call).
  const double* act(const double* x, bool explore, bool learn);
  // Reward for the last learning act(); done ends the episode (single-step credit).
  void reward(double r, bool done);
  // Reward for the last learning act() when a time limit cut the episode at next_x
  // (n_inputs values): credited with r + gamma max PA(next_x), PA as a test step sees it.
  void reward_truncated(double r, const double* next_x);
  // Counterfactual credit, for payoffs that can be computed for any action (a model's, in
  // hindsight): a learning decision for x (covering, the clusters, the greedy choice) that
  // keeps every cluster of [M]: its action (Eq. 2) and a probe, that action with the
  // exploration noise (action_noise; the action itself when 0). The decision waits for
  // reward_counterfactual with its clusters' rules (slot generations) and its input; at most
  // `keep` decisions wait (the oldest is dropped when `keep` already do). Returns the number
  // of clusters K; applied() is the greedy choice's action. actions = false leaves the
  // clusters' actions and probes to refresh_counterfactual (for a caller that credits later
  // and refreshes then: the same draws, less work). Needs gamma = 0 and credit_window 1.
  int counterfactual_act(const double* x, int keep = 1, bool actions = true);
  // Decisions awaiting reward_counterfactual; decision i of them (0: the oldest, which
  // reward_counterfactual credits next): its number of clusters, their actions and probes
  // (K x n_actions, row-major, valid until the next counterfactual_act or reward_counterfactual).
  int counterfactual_waiting() const { return cf_.waiting.size(); }
  // Cancels every decision awaiting reward_counterfactual (a run cut short: their rows are
  // lost with it).
  void counterfactual_cancel() { cf_.waiting.clear(); }
  int waiting_clusters(int i) const { return waiting_at(i).K; }
  int waiting_choice(int i) const { return waiting_at(i).chosen; }  // the greedy choice's cluster
  const double* waiting_actions(int i) const { return waiting_at(i).act.data(); }
  const double* waiting_probes(int i) const { return waiting_at(i).probe.data(); }
  // The oldest waiting decision's clusters as they are now: the rules still alive, each
  // cluster's action (Eq. 2) recomputed from their actions at its input and its probe
  // with the noise drawn at the decision (a cluster without rules keeps its action).
  // Returns its number of clusters.
  int refresh_counterfactual();
  // Credits every cluster of the oldest waiting decision with the payoff of its action,
  // plain[k] (prediction, error and fitness shared within the cluster); each cluster's
  // rules move toward its probe when the probe's payoff, probe[k], beats plain[k] (the
  // action update with common noise: the comparison is the action's own effect, which a
  // noisy payoff hides from a comparison with a prediction); subsumption and the GA in
  // the chosen cluster (its surviving rules). A learning act() cancels every waiting
  // decision (reward_counterfactual then throws logic_error), as does a decision whose
  // actions were left to refresh_counterfactual and not refreshed.
  void reward_counterfactual(const double* plain, const double* probe);
  // The action of the last act() or counterfactual_act().
  const double* applied() const { return applied_.data(); }
  // Batch exploit: n inputs (row-major) to n actions, learn=false semantics.
  void predict(const double* X, int n, double* out);
  // Supervised trial (XCSF's function approximation) on input x and target y (n_actions
  // values): covering (new rules act y), then every rule of [M] learns y as the action set
  // [A] = [M]: its error of the action at x before the update, in units of the action
  // ranges, its linear action by fit_update, its fitness shared over [M]; subsumption and
  // the GA in [M]. Cancels pending reinforcement credit. A split of the data into
  // training and held-out inputs (role Train, Evaluate) trains the actions on the one and
  // measures the errors on the other only (no covering on a held-out input).
  enum class FitRole { Both = 0, Train = 1, Evaluate = 2 };
  void fit(const double* x, const double* y, FitRole role = FitRole::Both);
  // Batch estimate of the target: per input (row-major) the fitness-weighted mean of the
  // matched rules' actions at x (the nearest rules when none matches); no learning.
  void estimate(const double* X, int n, double* out);

  const StepStats& last_stats() const { return last_; }
  std::uint64_t time() const { return t_; }
  std::uint64_t seed() const { return seed_; }

  // Population access (alive macro-classifiers, in slot order).
  int macro_size() const { return pop_.alive_count; }
  int micro_size() const { return pop_.micro; }
  int capacity() const { return pop_.cap; }
  bool alive(int slot) const { return pop_.alive[slot] != 0; }
  // Gene and parameter arrays by slot.
  double g1(int slot, int i) const { return pop_.g1[i * pop_.cap + slot]; }
  double g2(int slot, int i) const { return pop_.g2[i * pop_.cap + slot]; }
  double lower(int slot, int i) const { return pop_.lo[i * pop_.cap + slot]; }
  double upper(int slot, int i) const { return pop_.hi[i * pop_.cap + slot]; }
  double action(int slot, int k) const { return pop_.act[slot * na_ + k]; }
  // Slope of action k along input i (ActionModel::Linear; 0 otherwise).
  double slope(int slot, int k, int i) const { return pop_.W[(slot * na_ + k) * d_ + i]; }
  // The linear prediction q + v (x - c) (PredictionModel::Linear and Xcsf).
  double prediction_offset(int slot) const { return pop_.Q[slot]; }
  double best_action(int slot) const { return pop_.best[slot]; }
  // The condition mutation step of a slot's children (m unless m_adapt > 0).
  double mutation_step(int slot) const { return pop_.mstep.empty() ? p_.m : pop_.mstep[slot]; }
  double prediction_slope(int slot, int i) const { return pop_.V[slot * d_ + i]; }
  double prediction(int slot) const { return pop_.pred[slot]; }
  double error(int slot) const { return pop_.err[slot]; }
  double fitness(int slot) const { return pop_.fit[slot]; }
  double experience(int slot) const { return pop_.exp[slot]; }
  double time_stamp(int slot) const { return pop_.ts[slot]; }
  double set_size(int slot) const { return pop_.as[slot]; }
  double accuracy(int slot) const;  // XCS accuracy k of a slot (Table 2 reading as set)
  double accuracy_at(int slot, double e0) const;  // ... with the error threshold e0 given
  // The error threshold in payoff units: epsilon_0, or (epsilon_units = range) epsilon_0
  // times the range of the payoffs credited so far, once it is positive.
  double epsilon_threshold() const;
  // The threshold of a credited set: e0, or with epsilon_niche > 0 the set's own (own: the
  // set's local-credit trusts are in own_trust_).
  double set_threshold(const std::vector<int>& set, bool own) const;
  int numerosity(int slot) const { return pop_.num[slot]; }

  // Insert a classifier explicitly (tests, seeding). Returns its slot. Checks nothing but
  // shapes; deletes to keep the population within N.
  int insert(const double* g1, const double* g2, const double* action, double prediction,
             double error, double fitness, double experience, double time_stamp, double set_size,
             int numerosity);
  // Slope of action k along input i of a slot's linear action (tests, seeding).
  void set_slope(int slot, int k, int i, double value) {
    pop_.W[(slot * na_ + k) * d_ + i] = value;
  }
  // Slope of the linear prediction along input i of a slot (tests, seeding).
  void set_prediction_slope(int slot, int i, double value) { pop_.V[slot * d_ + i] = value; }
  // Empties the population and forgets pending credit and the payoff range (the clock and
  // the random streams go on).
  void clear();

  // Deletion vote of a slot under the current population (standard XCS formula).
  double deletion_vote(int slot) const;

  // Versioned, checksummed, portable byte image of the complete state.
  std::string serialize() const;
  static Agent deserialize(const std::string& bytes);  // throws std::invalid_argument
  friend struct AgentWriter;                           // serialize's pieces (serialize.cpp)
  friend struct AgentLoader;                           // deserialize's

  // Fast path of serialization for copies.
  Agent(const Agent&) = default;
  Agent& operator=(const Agent&) = default;

 private:
  // A set's regressors at its input, by member j (rows of n_inputs): the centred inputs c,
  // z and the gains of regressors, and 1 + z.z.
  struct SetInputs {
    std::vector<double> c, z, gain, zz;
    void reserve(std::size_t n, int d);
  };
  Agent() = default;
  void allocate();
  void match(const double* x);
  void nearest_match(const double* x);
  void cover(const double* x);
  double cover_cluster_target() const;  // the clusters covering aims at (MnaMode::Clusters)
  // A covering rule's condition around x (into cover_.g1 / cover_.g2), r0 per input.
  void cover_condition(const double* x, double r0);
  // cover_spread = shares: widths whose product is r0, intervals shifted inside the bounds.
  void cover_condition_shares(const double* x);
  // cover_spread = shifted: volume's sides, capped and shifted inside the bounds; the side
  // r whose mean covered volume in d inputs is r0.
  void cover_condition_shifted(const double* x, double r);
  static double shifted_spread(double r0, int d);
  // Genes of an interval of width w from lo, shifted inside input i's bounds, holding xi.
  void place_interval(int i, double xi, double lo, double w, double& a, double& b);
  // A center-spread interval (a, b) widened by ulps until it holds x in floating point.
  static void hold(double x, double a, double& b);
  // The whole range of input i as genes (a, b): a don't-care interval.
  void whole_range(int i, double& a, double& b) const;
  // A covering rule's action into a (n_actions values); by_clusters: away from [M]'s.
  void cover_action(bool by_clusters, double* a);
  double random_action(int k);
  void cluster();
  // test: a test decision's array (clip_test clips its predictions as clip_prediction does).
  void build_prediction_array(bool test = false);
  // cluster_merge > 0: joins neighbouring accurate clusters of equal payoff (after the
  // prediction array, which it then rebuilds for the joined clusters).
  void merge_clusters(bool test);
  // merge_clusters' candidates: each cluster's centroid and vouched payoff (merge_buf_),
  // the neighbouring vouched pairs within tol (merge_edges_), the payoffs as the spans
  // the groups begin with (merge_span_: lows, then highs).
  void merge_candidates(double e0, double tol);
  // Its sums over [M]: D inputs unrolled (1-3), 0 for the linear loop over d_ (up to 8), -1
  // for rule_prediction (constant predictions, or more inputs).
  template <int D>
  void prediction_sums(bool clamp, bool opt, double kexp);
  int select_cluster(bool explore, Rng& rng);
  int select_cluster_draw(bool explore, Rng& rng);  // the draw of select_cluster
  int greedy_cluster() const;                       // the choice's best cluster
  // explore_thin's draw: [M]'s fitness summed over the clusters, a cluster's weight (its
  // share of that sum + 0.01)^-explore_thin, and its chance among the clusters.
  double thin_fsum() const;
  double thin_weight(int c, double fsum) const;
  double thin_share(int c) const;
  void apply_action(int cluster);
  void edge_step(int best);  // edge_step: beyond the outermost best cluster
  // Eq. 2 over a cluster's rules, which each(f) visits in order as f(slot, its action at
  // x): the action_weight-weighted mean (numerosity, or fitness), the numerosity-weighted
  // mean when the weights sum to zero (the sums themselves when both do).
  template <class Each>
  void eq2_action(Each&& each, double* out) {
    const bool by_fitness = p_.action_weight == ActionWeight::Fitness;
    double* num = eq2_num_.data();
    std::fill(out, out + na_, 0.0);
    std::fill(num, num + na_, 0.0);
    double wf = 0.0, wn = 0.0;
    each([&](int s, const double* a) {
      const double n = pop_.num[s], f = by_fitness ? pop_.fit[s] : n;
      for (int k = 0; k < na_; ++k) {
        out[k] += f * a[k];
        num[k] += n * a[k];
      }
      wf += f;
      wn += n;
    });
    for (int k = 0; k < na_; ++k) out[k] = wf > 0.0 ? out[k] / wf : wn > 0.0 ? num[k] / wn : num[k];
  }
  // Widens the range of the payoffs credited so far (epsilon_units = range) to hold P.
  // payoff_two_: every payoff so far is payoff_lo_ or payoff_hi_ (mate_binary).
  void see_payoff(double P) {
    if (!payoff_seen_)
      payoff_two_ = true;
    else if (P != payoff_lo_ && P != payoff_hi_ && payoff_lo_ != payoff_hi_)
      payoff_two_ = false;
    if (!payoff_seen_ || P < payoff_lo_) payoff_lo_ = P;
    if (!payoff_seen_ || P > payoff_hi_) payoff_hi_ = P;
    payoff_seen_ = true;
  }
  // niche: the set relative accuracy is shared over (nullptr: the credited set itself).
  // learn_error false: prediction, set size and fitness, not the error (a noisy step with
  // noise_share < 1).
  // own: each rule's payoff (set order; nullptr: payoff for every rule).
  // in: the set's regressors at x (fill_set_inputs), else each is computed where needed.
  void update_set(const std::vector<int>& set, double payoff, const std::vector<double>& x,
                  const std::vector<int>* niche, bool learn_error = true,
                  const double* own = nullptr, const SetInputs* in = nullptr, double weight = 1.0);
  // action_credit = local: each rule's payoff carried to its own action (own_pay_), its
  // model of the payoff around that action updated on the way (pre_pred_ filled).
  void local_credit(const std::vector<int>& set, double payoff, const std::vector<double>& applied,
                    const SetInputs& in);
  // NLMS regressors z and gains R / h of a rule at x (its centred inputs in centred_);
  // returns 1 + z.z.
  double regressors(int s, const double* x, double* z, double* gain) const;
  // Every rule's regressors at x once for a set's credit, whose stages read them several
  // times (the conditions do not change until subsumption and the GA): the values of
  // regressors, rule_action and rule_prediction, the same arithmetic.
  void fill_set_inputs(const std::vector<int>& set, const double* x, SetInputs& in) const;
  // rule_action's value from the slot's centred inputs c (rule_action_any's arithmetic).
  void action_from_centred(int s, const double* c, double* out, bool clip) const;
  // The GA on an action set: two parents (select_parent), copied (copy_parents), crossed
  // (cross_over, probability chi), mutated (mutate_genes), their linear models re-anchored
  // (recentre_children, ga_recentre), inserted (insert_child), then deletion. The
  // children's genes are in ga_.genes1 / ga_.genes2, their slopes in ga_.wbuf1 / ga_.wbuf2.
  // mates: where the second parent is selected (nullptr: set, XCS).
  void run_ga(std::vector<int>& set, const std::vector<int>* mates = nullptr);
  // mate_trust: whether the GA of the set just credited takes its mates from [M].
  bool mates_from_match_set(const std::vector<int>& set) const;
  // mate_trust > 0 and, with mate_binary, no third payoff value seen yet: the mates' gate
  // can open (the pending sets keep their match sets for it).
  bool mates_possible() const {
    return p_.mate_trust > 0.0 && (!p_.mate_binary || !payoff_seen_ || payoff_two_);
  }
  // Whether the set just credited trusts its payoff models at least k on average.
  bool trust_at_least(const std::vector<int>& set, double k) const;
  // The two children's inherited values beside their genes: parents, prediction, error
  // and fitness per micro-classifier (before the child's 0.1 factor), the swapped genes.
  struct Offspring {
    int parent[2] = {-1, -1};
    double pred[2] = {0.0, 0.0}, err[2] = {0.0, 0.0}, fit[2] = {0.0, 0.0};
    double step[2] = {0.0, 0.0};  // the children's condition mutation steps
    bool crossed = false;
    std::uint64_t xa = 0, xb = 0;  // the swapped genes [xa, xb)
  };
  int select_parent(const std::vector<int>& set);      // Params::selection
  int tournament_parent(const std::vector<int>& set);  // Selection::Tournament
  Offspring copy_parents(int p1, int p2);
  void cross_over(Offspring& o);
  void mutate_genes(double* genes, double m);  // m: the condition step (Params::m)
  // A child's self-adaptive step from its parent's (m_adapt > 0).
  double adapt_step(double parent_step);
  void recentre_children(const Offspring& o);
  void update_fit(const std::vector<int>& set, const double* x, const double* y, bool evaluate,
                  bool train);
  void reset_gain(int slot);          // a slot's RLS gain matrix to rls_delta I (if allocated)
  void reset_payoff_model(int slot);  // a slot's local payoff model to 0 (if allocated)
  void do_action_set_subsumption(std::vector<int>& set);
  int insert_child(const double* g1, const double* g2, const double* a, const double* w, double p,
                   double e, double f, double step, const std::vector<int>& set);
  // The rule of set nearest to slot s within absorb_radius (interval bounds in widths of the
  // rule's intervals, the action in s's cluster), or -1.
  int near_rule(int s, const std::vector<int>& set, double radius) const;
  void delete_until_fits();
  double mean_fitness() const;  // per micro-classifier, over [P]
  void update_best_action();    // the best-action shares of [M] (best_action_deletion > 0)
  double vote(int slot, double fbar, bool experienced_only) const;
  bool ga_due_for(const std::vector<int>& set) const;
  bool could_subsume(int slot) const;
  bool same_action(int a, int b) const;
  // baseline (reward_counterfactual): what the action update compares the payoff with, instead
  // of each rule's prediction (nullptr).
  void credit(bool noisy, std::vector<int>& set, double payoff, const std::vector<double>& applied,
              const std::vector<double>& x, std::vector<int>& niche,
              const std::vector<std::uint32_t>& niche_gen, const double* baseline = nullptr);
  void move_actions(const std::vector<int>& set, double payoff, const std::vector<double>& applied,
                    const std::vector<double>& x, const double* baseline,
                    const SetInputs* in = nullptr);
  // The action of a slot at input x (constant, or linear around its condition's centre),
  // clipped to the action bounds unless clip is false (the linear model's raw value,
  // which its least-mean-squares update reads).
  void rule_action(int slot, const double* x, double* out, bool clip = true) const {
    if (d_ == 1 && na_ == 1 && p_.action_model == ActionModel::Linear) {
      // One input, one action (the torso's and the rig's formulation), inline: the
      // general loop's arithmetic in its order (bounded_interval, centred_input).
      const double L = in_b_(0, 0), R = in_b_(0, 1) - L;
      const double lo = std::max(L, pop_.lo[slot]), hi = std::min(L + R, pop_.hi[slot]);
      const double v =
          pop_.act[slot] + pop_.W[slot] * ((x[0] - 0.5 * (lo + hi)) / (in_b_(0, 1) - in_b_(0, 0)));
      out[0] = clip ? std::min(act_b_(0, 1), std::max(act_b_(0, 0), v)) : v;
      return;
    }
    rule_action_any(slot, x, out, clip);
  }
  void rule_action_any(int slot, const double* x, double* out, bool clip) const;
  // A slot's interval on input i within the input bounds [L, L + R].
  void bounded_interval(int slot, int i, double& lo, double& hi) const {
    const double L = in_b_(i, 0), R = in_b_(i, 1) - L;
    lo = std::max(L, pop_.lo[i * pop_.cap + slot]);
    hi = std::min(L + R, pop_.hi[i * pop_.cap + slot]);
  }
  // Input i of x relative to the centre of a slot's interval, scaled by the input range.
  double centred_input(int slot, const double* x, int i) const {
    double lo, hi;
    bounded_interval(slot, i, lo, hi);
    return (x[i] - 0.5 * (lo + hi)) / (in_b_(i, 1) - in_b_(i, 0));
  }
  // The distance of two rules' actions in units of the action ranges (Euclidean).
  double scaled_action_distance(int a, int b) const;
  // Component k of an action in units of its range: 0 at the lower bound, 1 at the upper
  // (what the clustering of [M] reads), held within +-1e150 so that it and the squared
  // distances of the cut stay finite (an action far outside a tiny range: a raw linear
  // action, a loaded file's).
  double scaled_action(int k, double v) const {
    const double u = (v - act_b_(k, 0)) / (act_b_(k, 1) - act_b_(k, 0));
    return std::max(-1e150, std::min(1e150, u));
  }
  // The rule's payoff prediction at x: p (constant), or q + v (x - c) (linear, xcsf).
  double rule_prediction(int s, const double* x) const {
    if (p_.prediction_model == PredictionModel::Constant) return pop_.pred[s];
    double p = pop_.Q[s];
    for (int i = 0; i < d_; ++i)
      p += pop_.V[static_cast<std::size_t>(s) * d_ + i] * centred_input(s, x, i);
    return p;
  }
  void gene_vector(int slot, double* genes) const;
  // Centre of the interval that genes (g1, g2) of input i encode, clipped to the input
  // bounds as centred_input clips it.
  double gene_centre(double g1, double g2, int i) const;

  Params p_;
  Eigen::MatrixX2d in_b_, act_b_;
  int d_ = 0, na_ = 0;
  Population pop_;
  int protect_ = -1;  // slot spared by deletion during covering

  // Per-step work buffers (sized at construction).
  std::vector<int> M_;        // matched slots
  std::vector<double> Mact_;  // scaled actions of [M], row-major
  std::vector<double> Mraw_;  // actions of [M] at x, row-major
  bool mraw_full_ = false;    // Mraw_ holds every row (else apply_action's cluster's alone)
  bool all_actions_ = false;  // cluster() fills every row of Mraw_ (counterfactual_act)
  std::vector<double> Mw_;    // numerosities of [M]
  std::vector<int> labels_;   // cluster of each [M] member
  int nclusters_ = 0;
  std::vector<double> pa_, pa_fsum_;  // prediction array
  std::vector<double> choice_;        // what the best cluster is chosen by (pessimism)
  std::vector<int> A_;                // chosen action set (slots)
  std::vector<double> applied_;       // applied action
  std::vector<double> x_;             // clipped input
  std::vector<int> mbuf_;             // match(): the slots that pass, compacted (capacity)
  // merge_clusters' buffers: per cluster its centroid and sums, the union-find's parents and
  // new labels, its groups' payoff spans, and the candidate pairs.
  struct MergeEdge {
    double gap;
    int a, b;
  };
  std::vector<double> merge_buf_, merge_span_;
  std::vector<int> merge_ibuf_;
  std::vector<MergeEdge> merge_edges_;
  std::vector<double> pa_plain_;         // the prediction array's plain sums (zero fitness)
  std::vector<double> share_;            // fitness sharing: each credited rule's weight
  std::vector<double> votes_;            // deletion's votes, one per slot
  mutable std::vector<double> centred_;  // regressors(): the centred inputs, n_inputs
  // A rule's NLMS regressors (x - c) / h and gains R / h (regressors(), n_inputs each)
  // and its action at x (n_actions), for the action and prediction updates and estimate.
  std::vector<double> nlms_z_, nlms_gain_, rule_act_;
  Clusterer clusterer_;
  // Supervised trials: whether one runs (subsumption and absorption then ignore actions:
  // [A] = [M] is one niche), the target covering gives its rules, the RLS work buffer.
  bool fitting_ = false;
  const double* fit_target_ = nullptr;
  std::vector<double> rls_work_;  // P z, then the gain k: 2 (n_inputs + 1)

  std::vector<double> eq2_num_;  // eq2_action's numerosity-weighted sums, n_actions
  // A decision awaiting reward_counterfactual: its clusters' actions and probes, their
  // rules with slot generations, the chosen cluster (where the GA runs), the input and
  // (FitnessNiche::MatchSet) [M].
  struct Waiting {
    int K = 0, chosen = -1;
    bool ready = false;  // act and probe computed (counterfactual_act with actions, or refresh)
    std::vector<double> act, probe, noise, x;
    std::vector<std::vector<int>> sets;
    std::vector<std::vector<std::uint32_t>> gen;
    std::vector<int> M;
    std::vector<std::uint32_t> M_gen;
  };
  // The counterfactual credit's state: the decisions awaiting it, oldest first (entries
  // keep their buffers); the probe being credited (reward_counterfactual); the rules'
  // actions at x cluster by cluster (counterfactual_act, refresh_counterfactual) and each
  // cluster's next row in them (counterfactual_act).
  struct Counterfactual {
    Ring<Waiting> waiting;
    std::vector<double> probe, rule_acts;
    std::vector<int> start;
  };
  Counterfactual cf_;
  const Waiting& waiting_at(int i) const { return cf_.waiting.at(i, "no such waiting decision"); }
  // A waiting decision's cluster actions (Eq. 2 over its rules' actions at its input)
  // and probes; the rules' actions at x are in ea (one row per rule, cluster by cluster).
  void counterfactual_actions(Waiting& e, const double* ea);
  // The decision act() and counterfactual_act() share (act() also cancels waiting credit).
  const double* decide(const double* x, bool explore, bool learn);
  std::vector<double> edge_u_;     // edge_step: the clusters' Eq. 2 actions at x
  int window_ = 1;                 // the n-step window: credit_window, or q_window (gamma > 0)
  bool window_cut_ = false;        // credit_cut ends windows (credit_window > 1)
  bool bootstrap_seen_ = false;    // a payoff has bootstrapped (r + gamma max PA): edge_step
  int chosen_ = -1;                // the cluster the last act() chose
  double choice_weight_ = 1.0;     // explore_ipw: (pr / pc)^q of the last choice
  double credit_weight_ = 1.0;     // explore_ipw: the weight of the set being credited
  bool credit_bootstrap_ = false;  // the set being credited has r + gamma max PA
  std::vector<double> pre_pred_;   // predictions of a credited set before its update
  // The GA's work: the two children's genes (g1, g2 per input, then the actions), a
  // child's g1 and g2 (n_inputs each), the interval centres of the parents and a child,
  // the children's slopes (actions', predictions', then the offset).
  struct GaWork {
    std::vector<double> genes1, genes2, child_cond1, child_cond2, cen1, cen2, cenc, wbuf1, wbuf2;
    void allocate(int d, int na);
  };
  GaWork ga_;
  // Covering's work: the new rule's g1 and g2 (n_inputs each), its action and a
  // candidate action (n_actions each).
  struct CoverWork {
    std::vector<double> g1, g2, act, cand;
    void allocate(int d, int na);
  };
  CoverWork cover_;
  std::vector<double> own_pay_;            // action_credit = local: each rule's own payoff
  std::vector<double> own_trust_;          // action_credit = local: each rule's model's trust
  std::vector<double> local_u_, local_m_;  // action_credit = local: v of the applied action, m
  std::vector<double> local_g_;            // action_credit = local: a model's offset, gradient
  std::vector<double> own_act_;            // action_credit = local: the set's own actions at x
  SetInputs set_in_;                       // credit: the set's regressors at x
  // The range of the payoffs credited so far (epsilon_units = range), and whether any was.
  double payoff_lo_ = 0.0, payoff_hi_ = 0.0;
  bool payoff_seen_ = false, payoff_two_ = false;
  // An action set of n-step credit (credit_window > 1) awaiting the rest of its window.
  struct WindowSet {
    std::vector<int> set, M;
    std::vector<std::uint32_t> gen, M_gen;
    std::vector<double> applied, x;
    double sum = 0.0;  // rewards received so far
    bool noisy = false;
    double weight = 1.0;  // explore_ipw: the error's weight
    double gap = 0.0;     // advantage: max PA less the chosen cluster's PA at its decision
    int count = 0;
  };
  // The reinforcement credit pending: the current (last learning) action set awaiting
  // reward() and the previous one awaiting the discounted payoff (multi-step), each with
  // slot generations, the action applied, the input and (FitnessNiche::MatchSet) its
  // match set; n-step credit's sets, oldest first, in a ring of credit_window slots
  // (none: single-step credit).
  struct PendingCredit {
    std::vector<int> prev, cur;
    std::vector<std::uint32_t> prev_gen, cur_gen;
    std::vector<double> prev_applied, cur_applied;
    std::vector<double> prev_x, cur_x;
    std::vector<int> prev_M, cur_M;
    std::vector<std::uint32_t> prev_M_gen, cur_M_gen;
    double prev_reward = 0.0;
    bool prev_noisy = false, cur_noisy = false;  // noise_share < 1: a noisy step's set
    double prev_weight = 1.0, cur_weight = 1.0;  // explore_ipw: the error's weight
    double prev_gap = 0.0, cur_gap = 0.0;        // advantage: each decision's action gap
    bool has_prev = false, has_cur = false;
    Ring<WindowSet> window;
    void allocate(int d, int na, int cap, int credit_window, bool by_match);
    void clear();  // no set pending (the buffers kept)
  };
  PendingCredit pending_;
  void push_window_set();
  // A learning decision's tail: the chosen set held for reward(); the sets whose credit
  // waited for this state's max PA (multi-step, n-step Q) credited.
  void hold_pending();
  void add_window_reward(double r);  // the current set joins the window; each set gets r
  // The oldest window set credited: gamma = 0 its mean reward, else its discounted sum
  // plus gamma^count *value (max PA where it bootstraps; nullptr: the episode ended).
  void credit_oldest(const double* value);
  double value_at(const double* next_x);  // max PA at next_x (0 with no rule there)

  std::uint64_t t_ = 0;
  std::uint64_t last_ga_ = 0;  // GaTrigger::Periodic
  std::uint64_t seed_ = 0;
  Rng rng_;       // training stream
  Rng test_rng_;  // test (learn=false) stream
  StepStats last_;
};

}  // namespace xcsrr
